"""Synthetic Mandarin voicings of instructions: the text as a speaker says it, espeak-ng's pinyin voice,
speed/pitch/noise variation. The committed fixtures (tests/speech/make_fixtures.py), the tuning sets
(tests/speech/make_devset.py) and the decoder adapter's training clips (adapt.py) are all voiced here."""
from __future__ import annotations

import re
import subprocess
from fractions import Fraction
from pathlib import Path

DIGITS = "零一二三四五六七八九"


def say_integer(n: int) -> str:
    """An integer below 10000 as spoken in Mandarin (60 → 六十, 150 → 一百五十, 105 → 一百零五)."""
    if n < 10:
        return DIGITS[n]
    out, zero = "", False
    for value, unit in ((1000, "千"), (100, "百"), (10, "十"), (1, "")):
        d = n // value % 10
        if d:
            if zero:
                out += "零"
            out += ("" if (value == 10 and n < 20) else DIGITS[d]) + unit
            zero = False
        elif out:
            zero = True
    return out


def spoken(text: str, letter: str = "诶") -> str:
    """The instruction as a speaker says it: numbers in words, room codes digit by digit
    (a506 → 诶五零六), gaits with 加 (3+3 → 三加三)."""
    text = re.sub(r"([a-zA-Z])(\d{3,4})", lambda m: letter + "".join(DIGITS[int(c)] for c in m.group(2)), text)
    text = re.sub(r"(\d)\+(\d)", lambda m: DIGITS[int(m.group(1))] + "加" + DIGITS[int(m.group(2))], text)
    return re.sub(r"\d+", lambda m: say_integer(int(m.group(0))), text)


def filter_voice(x, rate: int, speed: float, pitch: float):
    """Shift pitch by ``pitch`` and tempo by ``speed`` (independently); returns 16 kHz float32."""
    import av
    import numpy as np

    graph = av.filter.Graph()
    src = graph.add_abuffer(format="flt", sample_rate=rate, layout="mono", time_base=f"1/{rate}")
    chain = [src,
             graph.add("asetrate", str(int(rate * pitch))),
             graph.add("aresample", "16000"),
             graph.add("atempo", f"{speed / pitch:.4f}"),
             graph.add("abuffersink")]
    for a, b in zip(chain, chain[1:]):
        a.link_to(b)
    graph.configure()
    frame = av.AudioFrame.from_ndarray(x.reshape(1, -1).astype(np.float32), format="flt", layout="mono")
    frame.sample_rate = rate
    frame.pts = 0
    frame.time_base = Fraction(1, rate)
    graph.push(frame)
    graph.push(None)
    out = []
    while True:
        try:
            out.append(graph.pull().to_ndarray().reshape(-1))
        except (av.BlockingIOError, av.EOFError):
            break
    return np.concatenate(out)


def trim(x, pad_s: float = 0.25):
    """Cut leading/trailing silence down to ``pad_s`` seconds, keeping the fixtures small."""
    import numpy as np

    level = np.abs(x) > 0.01 * max(float(np.abs(x).max()), 1e-6)
    idx = np.flatnonzero(level)
    if idx.size == 0:
        return x
    pad = int(pad_s * 16000)
    return x[max(0, idx[0] - pad): idx[-1] + pad]


def espeak(text: str, speed: int, pitch: int) -> tuple:
    import io

    import av
    import numpy as np
    from pypinyin import Style, lazy_pinyin

    words = lazy_pinyin(spoken(text, letter="A"), style=Style.TONE3, neutral_tone_with_five=True)
    pinyin = " ".join("ei1" if w.upper() == "A" else ("," if w in "，,。" else w) for w in words)
    wav = subprocess.run(["espeak-ng", "-v", "cmn-latn-pinyin", "-s", str(speed), "-p", str(pitch),
                          "--stdout", pinyin], check=True, capture_output=True).stdout
    with av.open(io.BytesIO(wav)) as box:
        st = box.streams.audio[0]
        rate = st.rate
        x = np.concatenate([f.to_ndarray().reshape(-1) for f in box.decode(st)]).astype(np.float32)
    if x.dtype.kind == "i" or np.abs(x).max() > 1.5:
        x = x / 32768.0
    return x, rate, pinyin


def espeak_16k(text: str, speed: int, pitch: int) -> tuple:
    """``espeak`` resampled to 16 kHz and trimmed: (float32 samples, the pinyin it was given)."""
    from math import gcd

    import numpy as np
    from scipy.signal import resample_poly

    x, rate, pinyin = espeak(text, speed, pitch)
    g = gcd(rate, 16000)
    return trim(resample_poly(x, 16000 // g, rate // g).astype(np.float32)), pinyin


def read_audio(path: Path):
    import av
    import numpy as np

    with av.open(str(path)) as box:
        st = box.streams.audio[0]
        frames = [f.to_ndarray() for f in box.decode(st)]
        rate = st.rate
    x = np.concatenate([f.reshape(-1) for f in frames]).astype(np.float32)
    if np.abs(x).max() > 1.5:          # integer samples
        x = x / 32768.0
    return x, rate


def write_wav(path: Path, x) -> None:
    import wave

    import numpy as np

    peak = float(np.abs(x).max()) or 1.0
    pcm = (np.clip(x / max(peak, 1e-6) * 0.7, -1, 1) * 32767).astype("<i2")
    with wave.open(str(path), "wb") as w:
        w.setnchannels(1)
        w.setsampwidth(2)
        w.setframerate(16000)
        w.writeframes(pcm.tobytes())


def add_noise(y, snr_db: float, rng):
    """``y`` with noise at ``snr_db``: speech-shaped rather than white (a first-order low-pass,
    like room and fan noise), drawn from ``rng``."""
    import numpy as np

    noise = np.convolve(rng.standard_normal(y.size).astype(np.float32), np.ones(4) / 4, mode="same")
    return y + np.sqrt(np.mean(y ** 2) / np.mean(noise ** 2) / 10 ** (snr_db / 10)) * noise
