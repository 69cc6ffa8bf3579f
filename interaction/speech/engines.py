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
from dataclasses import dataclass, field
from typing import Optional
from pathlib import Path

import numpy as np

from .errors import SpeechError
from .settings import DATA_DIR, SpeechSettings


@dataclass(frozen=True)
class Hypothesis:
    """One decoding of the utterance and the engine's mean log-probability per token for it."""

    text: str
    avg_logprob: float


@dataclass(frozen=True)
class Recognition:
    """What an engine heard: raw text (its best hypothesis), the language it decoded in, a
    confidence in [0, 1], its n-best list (best first) for domain rescoring, and the encoder output."""

    text: str
    language: str
    confidence: float
    hypotheses: tuple[Hypothesis, ...] = ()
    # Whisper's encoder output (1, 1500, dim) when the utterance fit one window: the
    # constrained second pass reads it instead of encoding the audio again.
    encoded: Optional[np.ndarray] = field(default=None, compare=False, repr=False)


class Recognizer(ABC):
    """An ASR engine: 16 kHz mono float32 in, raw text out. Implementations must be thread-safe."""

    name: str

    @abstractmethod
    def recognize(self, audio: np.ndarray, n_best: int = 1,
                  settings: SpeechSettings | None = None) -> Recognition:
        """Transcribe one utterance; with ``n_best`` > 1 also return up to that many hypotheses.
        ``settings`` carries the decoding options (beam, prompt, caps); default: the engine's own."""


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
        for name in ("model.bin", "tokenizer.json", "config.json"):
            # Without tokenizer.json faster-whisper would fetch one from the network.
            if not (path / name).exists():
                raise SpeechError("model_missing", f"no {name} in {path} (HEX_ASR_MODEL_PATH must be a "
                                                   f"CTranslate2 Whisper folder)")
        self.model_path = path
        try:
            self.model = WhisperModel(str(path), device="cpu", compute_type=settings.compute_type,
                                      cpu_threads=settings.cpu_threads, num_workers=1)
        except (RuntimeError, ValueError, OSError) as e:
            # A truncated or foreign model.bin (the PyPI whisper-small wheels hold 180 MiB of a
            # larger file) fails deep in CTranslate2; say which folder and why.
            raise SpeechError("model_corrupt", f"{path} is not a loadable CTranslate2 Whisper model: {e}") from e
        self.default_prompt = json.loads((DATA_DIR / "asr.json").read_text(encoding="utf-8"))["prompt"]

    def recognize(self, audio: np.ndarray, n_best: int = 1,
                  settings: SpeechSettings | None = None) -> Recognition:
        s = settings or self.settings
        # An utterance that fits one 30 s Whisper window is decoded directly, so the beam's
        # n-best list comes back; longer audio (an uploaded file) takes the windowed path.
        if n_best > 1 and audio.size <= 30 * 16000:
            return self._recognize_window(audio, n_best, s)
        return self._recognize_long(audio, s)

    def _recognize_window(self, audio: np.ndarray, n_best: int, s: SpeechSettings) -> Recognition:
        from faster_whisper.audio import pad_or_trim
        from faster_whisper.tokenizer import Tokenizer
        from faster_whisper.transcribe import get_suppressed_tokens

        m = self.model
        tokenizer = Tokenizer(m.hf_tokenizer, m.model.is_multilingual, task="transcribe",
                              language=s.language or "zh")
        features = pad_or_trim(m.feature_extractor(audio)[..., : m.feature_extractor.nb_max_frames])
        encoded = m.encode(features)
        prompt = m.get_prompt(tokenizer, tokenizer.encode(" " + (s.prompt or self.default_prompt).strip()),
                              without_timestamps=True)
        beam = max(s.beam_size, n_best)
        result = m.model.generate(
            encoded, [prompt], beam_size=beam, num_hypotheses=n_best, length_penalty=1.0,
            repetition_penalty=1.0, no_repeat_ngram_size=0, max_length=len(prompt) + s.max_new_tokens,
            return_scores=True, return_no_speech_prob=True, suppress_blank=True,
            suppress_tokens=get_suppressed_tokens(tokenizer, [-1]))[0]
        enc = np.asarray(encoded, dtype=np.float32)
        hyps = []
        for ids, score in zip(result.sequences_ids, result.scores):
            # ctranslate2 returns the cumulative log-probability over the length (penalty 1).
            avg = score * len(ids) / (len(ids) + 1)
            hyps.append(Hypothesis(tokenizer.decode(ids).strip(), float(avg)))
        if not hyps:
            return Recognition(text="", language=s.language, confidence=0.0, encoded=enc)
        no_speech = float(result.no_speech_prob)
        if no_speech > 0.6 and hyps[0].avg_logprob < -1.0:
            return Recognition(text="", language=s.language, confidence=0.0, encoded=enc)
        best = hyps[0]
        conf = math.exp(best.avg_logprob) * (1.0 - no_speech)
        return Recognition(text=best.text, language=s.language, confidence=round(conf, 4),
                           hypotheses=tuple(hyps), encoded=enc)

    def _recognize_long(self, audio: np.ndarray, s: SpeechSettings) -> Recognition:
        segments, info = self.model.transcribe(
            audio, language=s.language or None, task="transcribe", beam_size=s.beam_size,
            initial_prompt=s.prompt or self.default_prompt, condition_on_previous_text=False,
            without_timestamps=True, max_new_tokens=s.max_new_tokens, vad_filter=False,
            # One fallback, two samples: enough to escape a decoder loop, and it bounds the
            # time spent on audio that is not speech to a couple of decodes.
            temperature=(0.0, 0.6), best_of=2, compression_ratio_threshold=2.4,
            log_prob_threshold=-1.0, no_speech_threshold=0.6)
        texts, scores = [], []
        for seg in segments:
            # A segment Whisper itself judges silent and unsure is not speech.
            if seg.no_speech_prob > 0.6 and seg.avg_logprob < -1.0:
                continue
            texts.append(seg.text.strip())
            scores.append(math.exp(seg.avg_logprob) * (1.0 - seg.no_speech_prob))
        conf = float(np.mean(scores)) if scores else 0.0
        text = "".join(texts)
        return Recognition(text=text, language=info.language, confidence=round(conf, 4),
                           hypotheses=(Hypothesis(text, math.log(max(conf, 1e-6))),))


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
    # One model per weights and threading; decoding options travel with each call.
    key = (s.engine, s.model_path, s.cpu_threads, s.compute_type)
    with _lock:
        if key not in _loaded:
            _loaded[key] = ENGINES[s.engine](s)
        return _loaded[key]
