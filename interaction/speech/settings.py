"""Speech settings, read from the environment once per call so tests and the host can override them."""
from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

PACKAGE_DIR = Path(__file__).resolve().parent
DATA_DIR = PACKAGE_DIR / "data"
MODELS_DIR = PACKAGE_DIR / "models"
SAMPLE_RATE = 16000


def _float(name: str, default: float) -> float:
    raw = os.environ.get(name)
    return float(raw) if raw not in (None, "") else default


def _int(name: str, default: int) -> int:
    raw = os.environ.get(name)
    return int(raw) if raw not in (None, "") else default


@dataclass(frozen=True)
class SpeechSettings:
    """What the recogniser runs and how much input it accepts.

    engine: ``HEX_ASR_ENGINE`` (default ``faster-whisper``).
    model_path: ``HEX_ASR_MODEL_PATH``; empty means the bundled Whisper base
    prepared by ``prepare_model()`` under ``interaction/speech/models/whisper-base``.
    constrained: ``HEX_ASR_CONSTRAINED`` (default on; ``0`` turns the grammar-constrained
    second pass off).
    adapter: ``HEX_ASR_ADAPTER``, the second pass's decoder adapter (adapt.py); empty means the
    shipped ``models/decoder-adapter.pt`` with the bundled model (none with another model),
    ``0`` none, otherwise the path of an adapter file.
    """

    engine: str = "faster-whisper"
    model_path: str = ""
    language: str = "zh"
    cpu_threads: int = 2
    compute_type: str = "int8"
    beam_size: int = 5
    n_best: int = 5                   # hypotheses rescored against the lexicon (1: engine's best only)
    max_new_tokens: int = 96          # commands are short; a cap stops runaway hallucination
    max_text_chars: int = 120
    max_seconds: float = 120.0        # longest accepted input
    max_bytes: int = 32 * 1024 * 1024  # 120 s of 48 kHz stereo 16-bit WAV fits
    correction: bool = True
    prompt: str = ""                  # empty: the prompt in data/asr.json
    constrained: bool = True          # second pass through the command grammar when the first yields no command
    adapter: str = ""

    def adapter_file(self) -> Path | None:
        """The decoder adapter the second pass loads, or None."""
        from .errors import SpeechError

        if self.adapter in ("0", "none", "off", "false", "no"):
            return None
        if not self.adapter:
            shipped = MODELS_DIR / "decoder-adapter.pt"
            return shipped if not self.model_path and shipped.exists() else None
        path = Path(self.adapter)
        if not path.is_file():
            raise SpeechError("model_missing", f"HEX_ASR_ADAPTER: no adapter file {path}")
        return path

    @classmethod
    def from_env(cls) -> "SpeechSettings":
        return cls(
            engine=os.environ.get("HEX_ASR_ENGINE", "") or "faster-whisper",
            model_path=os.environ.get("HEX_ASR_MODEL_PATH", ""),
            language=os.environ.get("HEX_ASR_LANGUAGE", "") or "zh",
            cpu_threads=_int("HEX_ASR_THREADS", 2),
            compute_type=os.environ.get("HEX_ASR_COMPUTE_TYPE", "") or "int8",
            beam_size=_int("HEX_ASR_BEAM_SIZE", 5),
            n_best=_int("HEX_ASR_N_BEST", 5),
            max_new_tokens=_int("HEX_ASR_MAX_TOKENS", 96),
            max_text_chars=_int("HEX_ASR_MAX_CHARS", 120),
            max_seconds=_float("HEX_ASR_MAX_SECONDS", 120.0),
            max_bytes=_int("HEX_ASR_MAX_BYTES", 32 * 1024 * 1024),
            correction=os.environ.get("HEX_ASR_CORRECTION", "1") not in ("0", "false", "no"),
            prompt=os.environ.get("HEX_ASR_PROMPT", ""),
            constrained=os.environ.get("HEX_ASR_CONSTRAINED", "1") not in ("0", "false", "no"),
            adapter=os.environ.get("HEX_ASR_ADAPTER", ""),
        )
