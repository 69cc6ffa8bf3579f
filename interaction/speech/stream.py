"""A live audio stream (the console's WebSocket binary frames) → utterances with start/end times.

Raw PCM frames go straight to the segmenter. Container streams (MediaRecorder's
webm/opus, ogg/opus) are one continuous file cut into pieces with the header
only in the first, so a decoder thread reads them through a blocking pipe and
decodes as bytes arrive: linear time, no re-decoding. One SpeechStream per
recording (a new MediaRecorder start sends a new header: open a new stream).
"""
from __future__ import annotations

import io
import threading
from typing import Optional

import av
import numpy as np

from .audio import AudioFormat, planar_to_mono, parse_format, pcm_to_float
from .errors import SpeechError
from .settings import SAMPLE_RATE
from .vad import Utterance, UtteranceSegmenter, VadConfig

MAX_BUFFERED_BYTES = 4 * 1024 * 1024  # bytes written but not yet read by the decoder


class _Pipe(io.RawIOBase):
    """Bytes written by ``feed`` and read by the decoder thread; reads block until data or close."""

    def __init__(self):
        super().__init__()
        self._buf = bytearray()
        self._eof = False
        self._cond = threading.Condition()
        self.starved = threading.Event()

    def readable(self) -> bool:
        return True

    def seekable(self) -> bool:
        return False

    def put(self, data: bytes) -> None:
        with self._cond:
            if len(self._buf) + len(data) > MAX_BUFFERED_BYTES:
                raise SpeechError("too_large", "the audio stream is arriving faster than it decodes")
            self._buf.extend(data)
            self.starved.clear()
            self._cond.notify_all()

    def finish(self) -> None:
        with self._cond:
            self._eof = True
            self._cond.notify_all()

    def readinto(self, b) -> int:
        with self._cond:
            while not self._buf and not self._eof:
                self.starved.set()
                self._cond.wait()
            n = min(len(b), len(self._buf))
            b[:n] = self._buf[:n]
            del self._buf[:n]
            return n


class SpeechStream:
    """Feed binary frames, get completed utterances ``(audio, t0, t1)``.

    ``fmt``: ``webm`` / ``ogg`` (or ``audio/webm;codecs=opus``) for MediaRecorder output, or raw PCM
    (``pcm_s16le;rate=48000``, ``f32le``, ``audio/L16;rate=16000``). ``t_origin``: the caller's time of
    the first sample (e.g. the recording's start in epoch seconds), so t0/t1 line up with posture
    timestamps for the fusion window.
    """

    def __init__(self, fmt: str = "webm", t_origin: float = 0.0, vad: Optional[VadConfig] = None):
        self.format: AudioFormat = parse_format(fmt)
        self.t_origin = float(t_origin)
        self.segmenter = UtteranceSegmenter(SAMPLE_RATE, vad)
        self.samples_in = 0
        self._leftover = b""
        self._decoded: list[np.ndarray] = []
        self._lock = threading.Lock()
        self._error: Optional[BaseException] = None
        self._pipe: Optional[_Pipe] = None
        self._thread: Optional[threading.Thread] = None
        if not self.format.is_pcm:
            self._pipe = _Pipe()
            self._thread = threading.Thread(target=self._decode_loop, name="speech-stream-decoder", daemon=True)
            self._thread.start()

    @property
    def seconds(self) -> float:
        """Audio time consumed so far."""
        return self.samples_in / SAMPLE_RATE

    def _decode_loop(self) -> None:
        try:
            with av.open(self._pipe, mode="r", format=self.format.container) as box:
                stream = next((s for s in box.streams if s.type == "audio"), None)
                if stream is None:
                    raise SpeechError("no_audio_stream", "the stream holds no audio track")
                resampler = av.AudioResampler(format="fltp", rate=SAMPLE_RATE)
                for frame in box.decode(stream):
                    for out in resampler.resample(frame):
                        with self._lock:
                            self._decoded.append(planar_to_mono(out))
                for out in resampler.resample(None):
                    with self._lock:
                        self._decoded.append(planar_to_mono(out))
        except SpeechError as exc:
            self._error = exc
        except (av.FFmpegError, ValueError, OSError) as exc:
            self._error = SpeechError("undecodable", f"cannot decode the {self.format.container} stream: {exc}")
        finally:
            self._pipe.starved.set()

    def _drain(self) -> list[Utterance]:
        with self._lock:
            chunks, self._decoded = self._decoded, []
        out: list[Utterance] = []
        for x in chunks:
            out += self.segmenter.feed(x, self.t_origin + self.samples_in / SAMPLE_RATE)
            self.samples_in += x.size
        return out

    def feed(self, data: bytes) -> list[Utterance]:
        """Push one binary frame; returns the utterances it completed. Raises SpeechError when the
        stream cannot be decoded."""
        if self._error is not None:
            raise self._error
        if self.format.is_pcm:
            data = self._leftover + bytes(data)
            frame = np.dtype(self.format.pcm_dtype).itemsize * self.format.channels
            cut = len(data) - len(data) % frame
            self._leftover = data[cut:]
            x = pcm_to_float(data[:cut], self.format)
            out = self.segmenter.feed(x, self.t_origin + self.samples_in / SAMPLE_RATE)
            self.samples_in += x.size
            return out
        self._pipe.put(bytes(data))
        # Give the decoder a moment to eat what was just written, so an utterance is
        # returned by the frame that ends it rather than by the next one.
        self._pipe.starved.wait(timeout=0.25)
        out = self._drain()
        if self._error is not None and not out:
            raise self._error
        return out

    def close(self) -> list[Utterance]:
        """End of stream: decode what is left and close the open utterance."""
        out: list[Utterance] = []
        if self._pipe is not None:
            self._pipe.finish()
            self._thread.join(timeout=5.0)
            out += self._drain()
        return out + self.segmenter.flush()
