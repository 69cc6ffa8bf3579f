"""Recogniser engines behind one interface; the engine and its model are chosen in settings.

Each engine is loaded lazily, once per (engine, model path, threads, compute type),
under a lock, and shared by every caller: the host's worker threads, the CLI, the
tests. ``HEX_ASR_ENGINE`` picks the engine by name, ``HEX_ASR_MODEL_PATH`` a
model folder (a stronger CTranslate2 Whisper, e.g. small or medium, plugs in here).
"""
from __future__ import annotations

import json
import math
import threading
from abc import ABC, abstractmethod
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .errors import SpeechError
from .settings import DATA_DIR, SpeechSettings


@dataclass(frozen=True)
class Recognition:
    """What an engine heard: raw text, the language it decoded in and a confidence in [0, 1]."""

    text: str
    language: str
    confidence: float


class Recognizer(ABC):
    """An ASR engine: 16 kHz mono float32 in, raw text out. Implementations must be thread-safe."""

    name: str

    @abstractmethod
    def recognize(self, audio: np.ndarray) -> Recognition:
        """Transcribe one utterance."""


class FasterWhisperRecognizer(Recognizer):
    """Whisper through CTranslate2 (faster-whisper), on CPU, int8, a fixed number of threads."""

    name = "faster-whisper"

    def __init__(self, settings: SpeechSettings):
        from faster_whisper import WhisperModel

        self.settings = settings
        path = Path(settings.model_path) if settings.model_path else None
        if path is None:
            from .model import prepare_model

            path = prepare_model()
        if not (path / "model.bin").exists():
            raise SpeechError("model_missing", f"no CTranslate2 model.bin in {path} (HEX_ASR_MODEL_PATH)")
        self.model_path = path
        self.model = WhisperModel(str(path), device="cpu", compute_type=settings.compute_type,
                                  cpu_threads=settings.cpu_threads, num_workers=1)
        self.prompt = settings.prompt or json.loads((DATA_DIR / "asr.json").read_text(encoding="utf-8"))["prompt"]

    def recognize(self, audio: np.ndarray) -> Recognition:
        s = self.settings
        segments, info = self.model.transcribe(
            audio, language=s.language or None, task="transcribe", beam_size=s.beam_size,
            initial_prompt=self.prompt, condition_on_previous_text=False,
            without_timestamps=True, max_new_tokens=s.max_new_tokens, vad_filter=False,
            temperature=(0.0, 0.4, 0.8), compression_ratio_threshold=2.4,
            log_prob_threshold=-1.0, no_speech_threshold=0.6)
        texts, scores = [], []
        for seg in segments:
            # A segment Whisper itself judges silent and unsure is not speech.
            if seg.no_speech_prob > 0.6 and seg.avg_logprob < -1.0:
                continue
            texts.append(seg.text.strip())
            scores.append(math.exp(seg.avg_logprob) * (1.0 - seg.no_speech_prob))
        conf = float(np.mean(scores)) if scores else 0.0
        return Recognition(text="".join(texts), language=info.language, confidence=round(conf, 4))


ENGINES: dict[str, type[Recognizer]] = {
    FasterWhisperRecognizer.name: FasterWhisperRecognizer,
}

_loaded: dict[tuple, Recognizer] = {}
_lock = threading.Lock()


def get_recognizer(settings: SpeechSettings | None = None) -> Recognizer:
    """The shared engine for ``settings`` (default: from the environment), loaded on first use."""
    s = settings or SpeechSettings.from_env()
    if s.engine not in ENGINES:
        raise SpeechError("engine_unknown", f"HEX_ASR_ENGINE={s.engine!r}; known engines: {sorted(ENGINES)}")
    key = (s.engine, s.model_path, s.cpu_threads, s.compute_type, s.beam_size, s.max_new_tokens, s.language, s.prompt)
    with _lock:
        if key not in _loaded:
            _loaded[key] = ENGINES[s.engine](s)
        return _loaded[key]
