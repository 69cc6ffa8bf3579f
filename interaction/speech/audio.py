"""Audio in: any accepted container or raw PCM → float32 16 kHz mono, with size and duration caps."""
from __future__ import annotations

import io
import re
from dataclasses import dataclass
from math import gcd
from typing import Optional

import av
import numpy as np
from scipy.signal import resample_poly

from .errors import SpeechError
from .settings import SAMPLE_RATE, SpeechSettings

# Container formats accepted by name, MIME type or file extension → PyAV demuxer name.
_CONTAINERS = {
    "wav": "wav", "wave": "wav", "x-wav": "wav", "vnd.wave": "wav",
    "flac": "flac", "x-flac": "flac",
    "webm": "matroska", "mkv": "matroska", "matroska": "matroska", "x-matroska": "matroska",
    "ogg": "ogg", "oga": "ogg", "opus": "ogg",
    "mp3": "mp3", "mpeg": "mp3",
}
# Raw PCM sample formats → numpy dtype.
_PCM = {"s16le": "<i2", "pcm_s16le": "<i2", "l16": ">i2", "f32le": "<f4", "pcm_f32le": "<f4"}
_MAGIC = ((b"RIFF", "wav"), (b"fLaC", "flac"), (b"\x1a\x45\xdf\xa3", "webm"), (b"OggS", "ogg"),
          (b"ID3", "mp3"))


@dataclass(frozen=True)
class AudioFormat:
    """A parsed format: either a container (demuxed by PyAV) or raw PCM with rate and channels."""

    container: Optional[str] = None
    pcm_dtype: Optional[str] = None
    rate: int = SAMPLE_RATE
    channels: int = 1

    @property
    def is_pcm(self) -> bool:
        return self.pcm_dtype is not None


def parse_format(fmt: Optional[str]) -> Optional[AudioFormat]:
    """Read a format name, file extension or MIME type (``audio/webm;codecs=opus``,
    ``audio/L16;rate=48000;channels=1``, ``pcm_s16le``, ``.flac``); None when ``fmt`` is None.
    Raises SpeechError(unsupported_format) for anything else."""
    if fmt is None:
        return None
    text = fmt.strip().lower()
    main, *params = [p.strip() for p in text.split(";")]
    main = main.lstrip(".")
    if "/" in main:
        main = main.split("/", 1)[1]
    opts = dict(p.split("=", 1) for p in params if "=" in p)
    if main in _PCM:
        rate = int(opts.get("rate", SAMPLE_RATE))
        channels = int(opts.get("channels", 1))
        if not (4000 <= rate <= 192000 and 1 <= channels <= 8):
            raise SpeechError("unsupported_format", f"raw PCM rate {rate} / channels {channels} out of range")
        return AudioFormat(pcm_dtype=_PCM[main], rate=rate, channels=channels)
    if main in _CONTAINERS:
        return AudioFormat(container=_CONTAINERS[main])
    raise SpeechError("unsupported_format", f"format {fmt!r} is not one of WAV, FLAC, webm/opus, "
                                            f"ogg, mp3 or raw PCM (s16le, f32le, audio/L16)")


def sniff_format(data: bytes) -> AudioFormat:
    """The container named by the first bytes; SpeechError(unsupported_format) when unknown."""
    for magic, name in _MAGIC:
        if data.startswith(magic):
            if name == "wav" and data[8:12] != b"WAVE":
                break
            return AudioFormat(container=_CONTAINERS[name])
    if len(data) > 2 and data[0] == 0xFF and (data[1] & 0xE0) == 0xE0:
        return AudioFormat(container="mp3")
    raise SpeechError("unsupported_format", "not a WAV, FLAC, webm, ogg or mp3 file "
                                            "(raw PCM needs an explicit format such as 'pcm_s16le')")


def resample(x: np.ndarray, rate: int, target: int = SAMPLE_RATE) -> np.ndarray:
    """Polyphase resampling of a mono float32 signal."""
    if rate == target or x.size == 0:
        return x.astype(np.float32, copy=False)
    g = gcd(rate, target)
    return resample_poly(x, target // g, rate // g).astype(np.float32)


def pcm_to_float(data: bytes, fmt: AudioFormat) -> np.ndarray:
    """Raw interleaved PCM bytes → float32 mono at 16 kHz (trailing partial sample dropped)."""
    dtype = np.dtype(fmt.pcm_dtype)
    frame = dtype.itemsize * fmt.channels
    usable = len(data) - len(data) % frame
    x = np.frombuffer(data[:usable], dtype=dtype)
    x = x.astype(np.float32) / 32768.0 if dtype.kind == "i" else x.astype(np.float32)
    if fmt.channels > 1:
        x = x.reshape(-1, fmt.channels).mean(axis=1)
    x = np.nan_to_num(np.clip(x, -1.0, 1.0))
    return resample(x, fmt.rate)


def decode_audio(data: bytes, fmt: str | None = None, *, max_seconds: float | None = None,
                 settings: SpeechSettings | None = None) -> np.ndarray:
    """Decode ``data`` (WAV, FLAC, webm/opus, ogg/opus/vorbis, mp3, or raw PCM when ``fmt`` says so)
    to a float32 numpy array at 16 kHz mono in [-1, 1].

    ``fmt`` is a name, extension or MIME type; None sniffs the container from the
    first bytes. Input over ``settings.max_bytes`` or longer than ``max_seconds``
    (default ``settings.max_seconds``, 120 s) is refused before it is fully decoded,
    so time and memory stay bounded. Raises SpeechError with reason ``empty``,
    ``too_large``, ``too_long``, ``unsupported_format``, ``undecodable`` or ``no_audio_stream``.
    """
    s = settings or SpeechSettings.from_env()
    limit_s = s.max_seconds if max_seconds is None else max_seconds
    if not data:
        raise SpeechError("empty", "the audio is 0 bytes")
    if len(data) > s.max_bytes:
        raise SpeechError("too_large", f"the audio is {len(data)} bytes; the limit is {s.max_bytes}")
    af = parse_format(fmt) or sniff_format(data)
    if not af.is_pcm and af.container != "mp3":
        # The bytes decide: a client's label (file extension, Content-Type) is often wrong,
        # and WAV, FLAC, ogg and webm all open with a signature.
        try:
            af = sniff_format(data)
        except SpeechError:
            raise SpeechError("unsupported_format", f"the data is not a {fmt or af.container} file "
                                                    f"(no WAV, FLAC, ogg or webm signature)") from None
    if af.is_pcm:
        seconds = len(data) / (np.dtype(af.pcm_dtype).itemsize * af.channels * af.rate)
        if seconds > limit_s:
            raise SpeechError("too_long", f"the audio lasts {seconds:.1f} s; the limit is {limit_s:g} s")
        return pcm_to_float(data, af)
    return _decode_container(data, af.container, limit_s)


def planar_to_mono(frame: "av.AudioFrame") -> np.ndarray:
    """A planar float frame as one channel: the mean of its channels (ffmpeg's own downmix
    scales by -3 dB per channel and can clip when both channels are loud)."""
    planes = frame.to_ndarray()
    return planes.mean(axis=0) if planes.shape[0] > 1 else planes[0].copy()


def _decode_container(data: bytes, container: str, limit_s: float) -> np.ndarray:
    max_samples = int(limit_s * SAMPLE_RATE)
    try:
        with av.open(io.BytesIO(data), mode="r", format=container) as box:
            streams = [st for st in box.streams if st.type == "audio"]
            if not streams:
                raise SpeechError("no_audio_stream", "the file holds no audio stream")
            stream = streams[0]
            # The header's duration refuses a long file without decoding it; the sample
            # count below catches files whose header lies or has no duration.
            if box.duration is not None and box.duration / av.time_base > limit_s + 0.5:
                raise SpeechError("too_long", f"the audio lasts {box.duration / av.time_base:.1f} s; "
                                              f"the limit is {limit_s:g} s")
            resampler = av.AudioResampler(format="fltp", rate=SAMPLE_RATE)
            chunks: list[np.ndarray] = []
            total = 0
            for frame in box.decode(stream):
                for out in resampler.resample(frame):
                    arr = planar_to_mono(out)
                    chunks.append(arr)
                    total += arr.size
                if total > max_samples + SAMPLE_RATE // 2:
                    raise SpeechError("too_long", f"the audio lasts more than {limit_s:g} s")
            for out in resampler.resample(None):
                chunks.append(planar_to_mono(out))
    except SpeechError:
        raise
    except (av.FFmpegError, ValueError, OSError) as exc:
        raise SpeechError("undecodable", f"cannot decode the {container} audio: {exc}") from exc
    if not chunks:
        raise SpeechError("undecodable", f"the {container} audio holds no decodable samples")
    x = np.concatenate(chunks).astype(np.float32, copy=False)
    return np.nan_to_num(np.clip(x, -1.0, 1.0))


def encode_wav(x: np.ndarray, rate: int = SAMPLE_RATE) -> bytes:
    """float32 mono → 16-bit PCM WAV bytes (for fixtures, tests and the console's replay)."""
    import wave

    pcm = (np.clip(x, -1.0, 1.0) * 32767.0).astype("<i2").tobytes()
    buf = io.BytesIO()
    with wave.open(buf, "wb") as w:
        w.setnchannels(1)
        w.setsampwidth(2)
        w.setframerate(rate)
        w.writeframes(pcm)
    return buf.getvalue()


_EXT = re.compile(r"\.([a-z0-9]+)$")


def format_from_name(name: str) -> Optional[str]:
    """A file name's extension as a format hint, or None."""
    m = _EXT.search(name.lower())
    return m.group(1) if m and (m.group(1) in _CONTAINERS or m.group(1) in _PCM) else None
