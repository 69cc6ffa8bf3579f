"""The ``landmarks`` backend: MediaPipe Hands (legacy solutions API, models inside the
mediapipe wheel) -> 21 keypoints + handedness per hand -> the keypoint posture classifier.

Handedness: MediaPipe labels hands as if the image were a mirrored selfie. Frames here are raw
camera frames (the operator's left is the image's right), so its label is swapped to give the
hand the operator actually uses. A frame that is already mirrored (``HEX_POSTURE_MIRRORED=1``)
is flipped back first, so deictic postures always come out in the operator's directions.
"""
from __future__ import annotations

import os
import threading
import warnings
from dataclasses import dataclass
from typing import Optional

import numpy as np

from interaction.postures.detection import PostureDetection
from interaction.postures.errors import PostureError
from interaction.postures.keypoints import NONE, KeypointClassifier

# Box calibration: MediaPipe keypoints span the fingers and palm; annotated hand boxes (the
# hands-dataset convention) add a margin and part of the wrist. Fractions of the keypoint box
# side (left, top, right, bottom), fitted on the hands-dataset train split by `train`.
DEFAULT_BOX_MARGIN = (0.12, 0.12, 0.12, 0.12)


@dataclass
class HandLandmarks:
    """One hand found by MediaPipe: 21x2 pixel keypoints, the operator's hand, its confidence."""
    keypoints: np.ndarray
    hand: Optional[str]
    hand_score: float


def landmark_complexity() -> int:
    """``HEX_POSTURE_LANDMARKS_COMPLEXITY``: MediaPipe's hand landmark model, 1 (full, the
    default) or 0 (lite). The lite graph takes about two thirds of the full one's time; it finds
    a few fewer of the hands-dataset hands and more of the sign-digit ones
    (interaction/postures/README.md has both measured): the choice for a machine where the full
    one is too slow."""
    raw = os.environ.get("HEX_POSTURE_LANDMARKS_COMPLEXITY", "1").strip()
    if raw not in ("0", "1"):
        raise PostureError(f"HEX_POSTURE_LANDMARKS_COMPLEXITY must be 0 (lite) or 1 (full), not {raw!r}")
    return int(raw)


MAX_DEFAULT_THREADS = 4   # a cap so a many-core host keeps its other cores (measured: one and two threads)


def landmark_threads() -> int:
    """``HEX_POSTURE_LANDMARKS_THREADS``: threads each of MediaPipe's two networks (palm
    detector, hand landmarks) runs on. Default: the cores this process may use, at most
    ``MAX_DEFAULT_THREADS``. MediaPipe's own default on Linux is one thread, which leaves a
    second core idle while a frame waits: two threads take a 640 x 480 frame from about 53 to
    29 ms on two cores, with the same keypoints (bench/postures.py has both)."""
    raw = os.environ.get("HEX_POSTURE_LANDMARKS_THREADS", "").strip()
    if not raw:
        try:
            cores = len(os.sched_getaffinity(0))
        except (AttributeError, OSError):
            cores = os.cpu_count() or 1
        return max(1, min(MAX_DEFAULT_THREADS, cores))
    if not raw.isdigit() or not 1 <= int(raw) <= 64:
        raise PostureError(f"HEX_POSTURE_LANDMARKS_THREADS must be a whole number of threads from 1 to 64, not {raw!r}")
    return int(raw)


DEFAULT_ZOOM_OUT = 0.5   # border added on each side, as a fraction of the frame's longer side
ZOOM_OUT_MAX_SIDE = 1280  # a padded frame larger than this is scaled down to it (memory bound)


def landmark_zoom_out() -> float:
    """``HEX_POSTURE_LANDMARKS_ZOOM_OUT``: when MediaPipe finds no hand in a frame, it is read
    once more with a border of this fraction of its longer side on every side (the frame's edge
    pixels repeated), and the keypoints mapped back. MediaPipe's palm detector misses hands that
    fill the frame: a hand held close to the webcam, a close-up photo. Default 0.5; 0 turns the
    second reading off (then a frame without a hand costs one reading, not two)."""
    raw = os.environ.get("HEX_POSTURE_LANDMARKS_ZOOM_OUT", "").strip()
    if not raw:
        return DEFAULT_ZOOM_OUT
    try:
        value = float(raw)
    except ValueError:
        value = float("nan")
    if not 0.0 <= value <= 2.0:
        raise PostureError(f"HEX_POSTURE_LANDMARKS_ZOOM_OUT must be a fraction of the frame from 0 (off) to 2, not {raw!r}")
    return value


def zoomed_out(rgb: np.ndarray, fraction: float) -> tuple[np.ndarray, float, float]:
    """``rgb`` with a border of ``fraction`` × its longer side on each side (edge pixels
    repeated), scaled down to at most ``ZOOM_OUT_MAX_SIDE``; with the pad and the scale, so
    a point (x, y) in it is ((x / scale) - pad, (y / scale) - pad) in ``rgb``."""
    import cv2

    h, w = rgb.shape[:2]
    pad = int(round(max(h, w) * fraction))
    scale = min(1.0, ZOOM_OUT_MAX_SIDE / (max(h, w) + 2 * pad))
    img = cv2.copyMakeBorder(np.ascontiguousarray(rgb), pad, pad, pad, pad, cv2.BORDER_REPLICATE)
    if scale < 1.0:
        img = cv2.resize(img, (max(1, round(img.shape[1] * scale)), max(1, round(img.shape[0] * scale))),
                         interpolation=cv2.INTER_AREA)
    return img, float(pad), scale


def _hands_graph(threads: int, **kw):
    """MediaPipe's Hands solution with ``threads`` XNNPACK threads in each inference node. The
    legacy API has no option for it, so the node options are set where the solution applies its
    own (``_modify_calculator_options``, while the graph is built); ``inference_nodes`` counts
    the nodes changed, so a MediaPipe whose graph no longer has them shows as 0, not as slow."""
    # mediapipe 0.10.14 reads every result packet through protobuf's deprecated
    # SymbolDatabase.GetPrototype, which warns again on each frame once any code has touched the
    # warning filters: a line of noise per image in `detect` and in the server's log.
    warnings.filterwarnings("ignore", message=r"SymbolDatabase\.GetPrototype\(\) is deprecated",
                            category=UserWarning, module=r"google\.protobuf\.symbol_database")
    import mediapipe as mp
    from mediapipe.calculators.tensor import inference_calculator_pb2

    class Hands(mp.solutions.hands.Hands):
        def _modify_calculator_options(self, config, params):
            super()._modify_calculator_options(config, params)
            self.inference_nodes = 0
            for node in config.node:
                if node.calculator.startswith("InferenceCalculator") and node.HasField("options"):
                    opts = node.options.Extensions[inference_calculator_pb2.InferenceCalculatorOptions.ext]
                    if opts.delegate.HasField("xnnpack"):
                        opts.delegate.xnnpack.num_threads = threads
                        self.inference_nodes += 1

    return Hands(**kw)


class MediaPipeHands:
    """A MediaPipe Hands graph in static-image mode (every frame is detected afresh, so frames
    from different sessions can share one instance). Not thread-safe: calls are serialised.
    ``model_complexity``, ``threads`` and ``zoom_out`` None read the settings
    (``landmark_complexity()``, ``landmark_threads()``, ``landmark_zoom_out()``); the thread
    count does not change the keypoints. A frame with no hand found is read again zoomed out
    (``zoom_out`` > 0, see ``landmark_zoom_out``)."""

    def __init__(self, max_hands: int = 2, min_confidence: float = 0.4, model_complexity: Optional[int] = None,
                 threads: Optional[int] = None, zoom_out: Optional[float] = None):
        self.model_complexity = landmark_complexity() if model_complexity is None else int(model_complexity)
        self.threads = landmark_threads() if threads is None else int(threads)
        if self.threads < 1:
            raise PostureError(f"MediaPipe needs at least one thread, not {self.threads}")
        self.zoom_out = landmark_zoom_out() if zoom_out is None else float(zoom_out)
        if not 0.0 <= self.zoom_out <= 2.0:
            raise PostureError(f"zoom_out must be a fraction of the frame from 0 (off) to 2, not {zoom_out!r}")
        self._hands = _hands_graph(self.threads, static_image_mode=True, max_num_hands=max_hands,
                                   model_complexity=self.model_complexity,
                                   min_detection_confidence=min_confidence)
        self.inference_nodes = getattr(self._hands, "inference_nodes", 0)   # 0: the hook never ran
        self._lock = threading.Lock()

    def process(self, rgb: np.ndarray) -> list[HandLandmarks]:
        found = self._read(rgb)
        if not found and self.zoom_out > 0:
            h, w = rgb.shape[:2]
            img, pad, scale = zoomed_out(rgb, self.zoom_out)
            for hl in self._read(img):
                hl.keypoints = hl.keypoints / scale - pad
                cx, cy = hl.keypoints.mean(axis=0)
                if 0 <= cx <= w and 0 <= cy <= h:     # a "hand" in the repeated border is none
                    found.append(hl)
        return found

    def _read(self, rgb: np.ndarray) -> list[HandLandmarks]:
        h, w = rgb.shape[:2]
        with self._lock:
            res = self._hands.process(np.ascontiguousarray(rgb))
        out = []
        for lm, hd in zip(res.multi_hand_landmarks or [], res.multi_handedness or []):
            kp = np.array([[p.x * w, p.y * h] for p in lm.landmark], dtype=np.float64)
            c = hd.classification[0]
            hand = {"Left": "right", "Right": "left"}.get(c.label)
            out.append(HandLandmarks(kp, hand, float(c.score)))
        return out


def keypoint_box(kp: np.ndarray, margin=DEFAULT_BOX_MARGIN, size: Optional[tuple[int, int]] = None) -> list[float]:
    """The hand box from 21 keypoints, widened by ``margin`` (fractions of the longer side)."""
    x0, y0 = kp.min(axis=0)
    x1, y1 = kp.max(axis=0)
    side = max(x1 - x0, y1 - y0)
    b = [x0 - margin[0] * side, y0 - margin[1] * side, x1 + margin[2] * side, y1 + margin[3] * side]
    if size is not None:
        w, h = size
        b = [max(0.0, b[0]), max(0.0, b[1]), min(float(w), b[2]), min(float(h), b[3])]
    return b


class LandmarkDetector:
    """MediaPipe + keypoint classifier behind ``detect(rgb) -> [PostureDetection]``."""

    def __init__(self, classifier: Optional[KeypointClassifier] = None, hands: Optional[MediaPipeHands] = None,
                 mirrored: Optional[bool] = None, lazy_hands: bool = False):
        self.classifier = classifier or KeypointClassifier.load()
        self._hands = hands
        if self._hands is None and not lazy_hands:
            self._hands = MediaPipeHands()
        self.margin = tuple(self.classifier.meta.get("box_margin", DEFAULT_BOX_MARGIN))
        if mirrored is None:
            mirrored = os.environ.get("HEX_POSTURE_MIRRORED", "0").lower() in ("1", "true", "yes")
        self.mirrored = mirrored

    @property
    def hands(self) -> MediaPipeHands:
        if self._hands is None:
            self._hands = MediaPipeHands()
        return self._hands

    def detect(self, rgb: np.ndarray) -> list[PostureDetection]:
        h, w = rgb.shape[:2]
        img = rgb[:, ::-1] if self.mirrored else rgb
        return self.from_landmarks(self.hands.process(img), w, h)

    def from_landmarks(self, hands: list[HandLandmarks], w: int, h: int) -> list[PostureDetection]:
        """Classify hands MediaPipe found in a (w x h) frame into detections, best first."""
        out = []
        for hl in hands:
            name, p, _ = self.classifier.predict_canonical(hl.keypoints, hl.hand)
            if name == NONE:
                continue
            box = keypoint_box(hl.keypoints, self.margin, (w, h))
            if self.mirrored:
                box = [w - box[2], box[1], w - box[0], box[3]]
            out.append(PostureDetection(name, p * (0.5 + 0.5 * hl.hand_score), box, hl.hand))
        out.sort(key=lambda d: -d.score)
        return out
