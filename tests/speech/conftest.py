"""Speech test helpers: the committed fixtures, and encoders that turn samples into real containers."""
import io
import json
from pathlib import Path

import av
import numpy as np
import pytest

FIXTURES = Path(__file__).resolve().parent / "fixtures"


def load_manifest() -> list[dict]:
    return [json.loads(line) for line in (FIXTURES / "manifest.jsonl").read_text(encoding="utf-8").splitlines()
            if line.strip()]


def encode(x: np.ndarray, container: str, codec: str, rate: int = 48000) -> bytes:
    """Encode 16 kHz float32 mono samples as ``container``/``codec`` at ``rate`` with PyAV."""
    from interaction.speech.audio import resample

    y = resample(x, 16000, rate)
    buf = io.BytesIO()
    with av.open(buf, "w", format=container) as out:
        st = out.add_stream(codec, rate=rate)
        st.layout = "mono"
        size = st.codec_context.frame_size or 1024
        pts = 0
        for i in range(0, len(y), size):
            chunk = y[i:i + size]
            fr = av.AudioFrame.from_ndarray(chunk.reshape(1, -1).astype(np.float32), format="flt", layout="mono")
            fr.sample_rate = rate
            fr.pts = pts
            pts += len(chunk)
            for p in st.encode(fr):
                out.mux(p)
        for p in st.encode(None):
            out.mux(p)
    return buf.getvalue()


@pytest.fixture(scope="session")
def fixtures_dir() -> Path:
    return FIXTURES


@pytest.fixture(scope="session")
def encoder():
    """``encoder(x, container, codec, rate=48000) -> bytes``."""
    return encode


@pytest.fixture(scope="session")
def manifest() -> list[dict]:
    return load_manifest()


@pytest.fixture(scope="session")
def fixture_audio():
    """Read a committed fixture's samples by file name."""
    from interaction.speech import decode_audio

    def read(name: str) -> np.ndarray:
        return decode_audio((FIXTURES / name).read_bytes())

    return read
