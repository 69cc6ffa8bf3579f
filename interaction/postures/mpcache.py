"""MediaPipe landmarks of the real photos, computed once and cached under var/postures/ (the
photos are read-only data; the landmarks feed the classifier's training and evaluation)."""
from __future__ import annotations

import json
from pathlib import Path
from typing import Iterable, Optional

import numpy as np
from PIL import Image

from interaction.postures.landmarks import (DEFAULT_ZOOM_OUT, HandLandmarks, MediaPipeHands, landmark_complexity,
                                            landmark_zoom_out)
from interaction.postures.realdata import CACHE_DIR, Photo


TRAIN_COMPLEXITY = 1   # the full hand model: its keypoints are the more exact ones to learn from
# Training reads each photo once, not zoomed out, whatever the runtime setting. Zoomed-out
# readings of the train photos add 751 samples to 8932; trained with them, the classifier scored
# the same on the real test splits and worse on the hand-keypoints open hands (63.8 against
# 68.4 % read as Stop or Spread, on that source's earlier every-fifth-row split), so training
# stays as it was.
TRAIN_ZOOM_OUT = 0.0
# A user's captures are read as detection reads a frame, zoomed out when no hand is found: a
# posture recorded close to the webcam would otherwise be left out of the retrained model.
CAPTURE_ZOOM_OUT = DEFAULT_ZOOM_OUT


def _cache_file(source: str, complexity: int, zoom_out: float) -> Path:
    zoom = f"-zoom{zoom_out:g}" if zoom_out > 0 else ""
    return CACHE_DIR / "mediapipe" / f"{source}-{('lite', 'full')[complexity]}{zoom}.json"


def photo_landmarks(photos: Iterable[Photo], source: str,
                    complexity: Optional[int] = None,
                    zoom_out: Optional[float] = None) -> dict[str, list[HandLandmarks]]:
    """{photo path: hands MediaPipe finds in it}, cached per source and hand landmark model:
    ``complexity`` 0 (lite) or 1 (full), None for the one detection runs with
    (``HEX_POSTURE_LANDMARKS_COMPLEXITY``). Training reads the full model's keypoints
    (``TRAIN_COMPLEXITY``), so a trained model does not depend on the runtime setting; the same
    for ``zoom_out``, the second reading of a photo where no hand was found (None: the runtime
    ``HEX_POSTURE_LANDMARKS_ZOOM_OUT``; training reads ``TRAIN_ZOOM_OUT``)."""
    complexity = landmark_complexity() if complexity is None else int(complexity)
    zoom_out = landmark_zoom_out() if zoom_out is None else float(zoom_out)
    f = _cache_file(source, complexity, zoom_out)
    cache = json.loads(f.read_text()) if f.exists() else {}
    hands = None
    dirty = 0
    photos = list(photos)
    for ph in photos:
        key = str(ph.path)
        if key in cache:
            continue
        if hands is None:
            hands = MediaPipeHands(model_complexity=complexity, zoom_out=zoom_out)
        rgb = np.asarray(Image.open(ph.path).convert("RGB"))
        cache[key] = [{"kp": h.keypoints.round(2).tolist(), "hand": h.hand, "score": round(h.hand_score, 3)}
                      for h in hands.process(rgb)]
        dirty += 1
        if dirty % 200 == 0:
            _save(f, cache)
    if dirty:
        _save(f, cache)
    return {str(ph.path): [HandLandmarks(np.array(h["kp"]), h["hand"], h["score"]) for h in cache[str(ph.path)]]
            for ph in photos}


def _save(f: Path, cache: dict) -> None:
    f.parent.mkdir(parents=True, exist_ok=True)
    tmp = f.with_suffix(".tmp")
    tmp.write_text(json.dumps(cache))
    tmp.replace(f)
