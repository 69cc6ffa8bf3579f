"""``detect(frame) -> [PostureDetection]`` over the configured backend.

Backends: ``landmarks`` (MediaPipe + keypoint classifier, the default) and ``cornernet``
(CornerNet-Squeeze, config from ``HEX_POSTURE_CORNERNET_CONFIG``, default ``cpu``;
``HEX_POSTURE_CORNERNET_REREAD=1`` reads each box twice, see cornernet/detector.py). The backend
comes from the ``backend`` argument, else ``HEX_POSTURE_BACKEND``. Detectors are built once per
process and reused.
"""
from __future__ import annotations

import os
import threading
from typing import Optional

from interaction.postures.detection import PostureDetection
from interaction.postures.errors import PostureError
from interaction.postures.image import decode_frame

BACKENDS = ("landmarks", "cornernet")
_detectors: dict = {}
_lock = threading.Lock()


def default_backend() -> str:
    return os.environ.get("HEX_POSTURE_BACKEND", "landmarks")


def get_detector(backend: Optional[str] = None):
    """The process-wide detector of ``backend`` (built on first use)."""
    name = backend or default_backend()
    if name not in BACKENDS:
        raise PostureError(f"unknown posture backend {name!r} (choose from {', '.join(BACKENDS)})")
    with _lock:
        det = _detectors.get(name)
        if det is None:
            if name == "landmarks":
                from interaction.postures.landmarks import LandmarkDetector
                det = LandmarkDetector()
            else:
                from interaction.postures.cornernet.detector import CornerNetDetector
                det = CornerNetDetector.load(os.environ.get("HEX_POSTURE_CORNERNET_CONFIG", "cpu"),
                                             reread=os.environ.get("HEX_POSTURE_CORNERNET_REREAD", "0") == "1")
            _detectors[name] = det
    return det


def detect(frame, backend: Optional[str] = None) -> list[PostureDetection]:
    """Postures in one frame, best first.

    ``frame``: encoded JPEG/PNG bytes or an (H, W, 3) RGB uint8 array. Boxes are in the
    frame's own pixel coordinates. Raises PostureError for input that is not a usable image.
    """
    f = decode_frame(frame)
    dets = get_detector(backend).detect(f.rgb)
    if f.scale != 1.0:
        for d in dets:
            d.box = [v * f.scale for v in d.box]
    return dets
