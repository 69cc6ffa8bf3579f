"""Voice-activity detection: cut utterances, with their start and end times, out of a PCM stream.

An energy detector with an adaptive noise floor and a spectral-flatness check:
a 20 ms frame is voiced when it is well above the recent noise floor, above an
absolute level, and not flat like broadband noise. Onset needs a run of voiced
frames; an utterance ends after a stretch of silence (long enough to bridge the
pause at a comma), or when it reaches the length cap. Pure numpy on 20 ms
frames, far faster than real time.
"""
from __future__ import annotations

from collections import deque
from dataclasses import dataclass
from typing import Optional

import numpy as np

from .settings import SAMPLE_RATE

Utterance = tuple[np.ndarray, float, float]


@dataclass(frozen=True)
class VadConfig:
    frame_s: float = 0.02
    margin_db: float = 9.0          # above the noise floor
    min_level_db: float = -50.0     # dBFS; quieter is never speech
    max_flatness: float = 0.45      # white/pink noise frames are flatter than voiced speech
    floor_window_s: float = 3.0     # noise floor = low percentile of this trailing window
    floor_percentile: float = 10.0
    onset_frames: int = 4           # voiced frames within the onset window to open an utterance
    onset_window: int = 6
    end_silence_s: float = 0.65     # bridges a comma pause, ends before the next command
    pad_s: float = 0.2              # audio kept before onset and after the end
    min_speech_s: float = 0.2
    max_utterance_s: float = 20.0


def frame_features(frames: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Level in dBFS and spectral flatness (0 tonal … 1 white) of each row of ``frames``."""
    energy = np.mean(frames.astype(np.float64) ** 2, axis=1)
    level = 10.0 * np.log10(energy + 1e-12)
    window = np.hanning(frames.shape[1])
    power = np.abs(np.fft.rfft(frames * window, axis=1)) ** 2 + 1e-12
    # Speech band only: below 100 Hz is hum, above 4 kHz is mostly noise in either case.
    n = frames.shape[1]
    lo, hi = int(100 * n / SAMPLE_RATE), int(4000 * n / SAMPLE_RATE)
    band = power[:, lo:hi]
    flatness = np.exp(np.mean(np.log(band), axis=1)) / np.mean(band, axis=1)
    return level, flatness


class UtteranceSegmenter:
    """Streaming VAD. ``feed(chunk, t_start)`` returns the utterances completed by that chunk as
    ``(audio float32 16 kHz, t0, t1)``, where t0/t1 are the times (in the caller's clock, from
    ``t_start``) of the first and last voiced frame; the audio carries ``pad_s`` either side.
    ``flush()`` closes an utterance still open at the end of the stream."""

    def __init__(self, sample_rate: int = SAMPLE_RATE, config: Optional[VadConfig] = None):
        if sample_rate != SAMPLE_RATE:
            raise ValueError(f"UtteranceSegmenter runs at {SAMPLE_RATE} Hz; resample first "
                             f"(interaction.speech.audio.resample)")
        self.sample_rate = sample_rate
        self.config = config or VadConfig()
        c = self.config
        self._n = int(round(c.frame_s * sample_rate))
        self._pending = np.zeros(0, dtype=np.float32)
        self._pending_t: Optional[float] = None
        self._levels: deque[float] = deque(maxlen=max(1, int(c.floor_window_s / c.frame_s)))
        self._recent: deque[bool] = deque(maxlen=c.onset_window)
        self._pre: deque[tuple[float, np.ndarray]] = deque(maxlen=max(1, int(c.pad_s / c.frame_s)))
        self._active: list[tuple[float, np.ndarray]] = []
        self._first_voiced: Optional[float] = None
        self._last_voiced: Optional[float] = None
        self._silent_run = 0
        self._tail_left = 0

    @property
    def in_speech(self) -> bool:
        """True while an utterance is open."""
        return self._first_voiced is not None

    def feed(self, chunk: np.ndarray, t_start: float) -> list[Utterance]:
        """Push float32 mono samples whose first sample is at ``t_start`` seconds."""
        x = np.asarray(chunk, dtype=np.float32).reshape(-1)
        if self._pending.size == 0 or self._pending_t is None:
            self._pending_t = float(t_start)
            self._pending = x
        else:
            self._pending = np.concatenate([self._pending, x])
        usable = self._pending.size - self._pending.size % self._n
        if usable == 0:
            return []
        frames = self._pending[:usable].reshape(-1, self._n)
        t0 = self._pending_t
        self._pending = self._pending[usable:]
        self._pending_t = t0 + usable / self.sample_rate
        level, flat = frame_features(frames)
        out: list[Utterance] = []
        for i in range(frames.shape[0]):
            done = self._step(t0 + i * self._n / self.sample_rate, frames[i], float(level[i]), float(flat[i]))
            if done is not None:
                out.append(done)
        return out

    def flush(self) -> list[Utterance]:
        """Close the open utterance, if any (end of stream); resets the detector's state."""
        done = self._close() if self.in_speech else None
        self._pending = np.zeros(0, dtype=np.float32)
        self._pending_t = None
        self._recent.clear()
        self._pre.clear()
        return [done] if done is not None else []

    def _floor(self) -> float:
        if not self._levels:
            return -90.0
        return float(np.percentile(np.fromiter(self._levels, float), self.config.floor_percentile))

    def _step(self, t: float, frame: np.ndarray, level: float, flat: float) -> Optional[Utterance]:
        c = self.config
        floor = self._floor()
        voiced = level > c.min_level_db and level > floor + c.margin_db and flat < c.max_flatness
        # The floor learns only from frames that are not speech, so a long command
        # does not raise it; noise that never stops is learnt and stops triggering.
        if not voiced or not self.in_speech:
            self._levels.append(level)
        self._recent.append(voiced)
        if not self.in_speech:
            self._pre.append((t, frame))
            if sum(self._recent) >= c.onset_frames:
                onset_back = len(self._recent) - list(self._recent).index(True)
                self._first_voiced = t - (onset_back - 1) * c.frame_s
                self._last_voiced = t + c.frame_s
                self._active = list(self._pre)
                self._pre.clear()
                self._silent_run = 0
            return None
        self._active.append((t, frame))
        if voiced:
            self._last_voiced = t + c.frame_s
            self._silent_run = 0
        else:
            self._silent_run += 1
        if self._silent_run * c.frame_s >= c.end_silence_s:
            return self._close()
        if self._last_voiced - self._first_voiced >= c.max_utterance_s:
            return self._close()
        return None

    def _close(self) -> Optional[Utterance]:
        c = self.config
        t0, t1 = self._first_voiced, self._last_voiced
        keep_until = t1 + c.pad_s
        frames = [f for (t, f) in self._active if t < keep_until]
        self._active = []
        self._first_voiced = None
        self._last_voiced = None
        self._silent_run = 0
        self._recent.clear()
        if t1 - t0 < c.min_speech_s or not frames:
            return None
        return np.concatenate(frames).astype(np.float32), float(t0), float(t1)


def speech_spans(x: np.ndarray, config: Optional[VadConfig] = None) -> list[Utterance]:
    """Run the segmenter over a whole signal (times from 0); the utterances it finds."""
    seg = UtteranceSegmenter(SAMPLE_RATE, config)
    return seg.feed(x, 0.0) + seg.flush()
