"""The ``cornernet`` backend: a trained CornerNet-Squeeze behind ``detect(rgb)``; its boxes are
re-read by the crop classifier (refine.py) when that model ships beside it."""
from __future__ import annotations

import threading
from pathlib import Path

import numpy as np
import torch

from interaction.postures import vocab
from interaction.postures.cornernet.decode import decode, letterbox, suppress
from interaction.postures.cornernet.refine import Refiner, refiner_path
from interaction.postures.cornernet.train import load, model_path
from interaction.postures.detection import PostureDetection
from interaction.postures.errors import PostureError

DEDUPE_IOU = 0.7    # refined boxes of one hand: above this overlap only the best one stays


class CornerNetDetector:
    def __init__(self, model, score_threshold: float | None = None, refiner: Refiner | None = None):
        self.model = model.eval()
        self.cfg = model.cfg
        self.refiner = refiner
        self.score_threshold = self.cfg.score_threshold if score_threshold is None else score_threshold
        self._lock = threading.Lock()

    @classmethod
    def load(cls, config: str = "cpu", refine: bool = True, refiner_file=None, **kw) -> "CornerNetDetector":
        """The shipped model of ``config``; with ``refine``, its crop classifier too when trained
        (``refiner_file``: another trained crop classifier or ensemble instead of the shipped one)."""
        path = model_path(config)
        if not path.exists():
            raise PostureError(f"no trained cornernet model for config {config!r} ({path}); "
                               f"run `python -m interaction.postures train --backend cornernet --config {config}`")
        refiner = None
        if refine and refiner_file is not None:
            if not Path(refiner_file).is_file():
                raise PostureError(f"no crop classifier at {refiner_file}")
            try:
                refiner = Refiner.load(Path(refiner_file))
            except Exception as e:     # not a torch file, or not a crop classifier's
                raise PostureError(f"cannot read a crop classifier from {refiner_file}: {type(e).__name__}") from e
        elif refine and refiner_path().exists():
            refiner = Refiner.load()
        return cls(load(path), refiner=refiner, **kw)

    def boxes(self, rgb: np.ndarray, min_score: float = 0.05,
              agnostic: bool = True) -> list[tuple[int, float, list[float], float]]:
        """The corner network alone: (class, score, box in frame px, p(right)) for every grouped
        box above ``min_score``; ``agnostic`` groups corners of any class (the crop classifier
        names the posture), else only corners of one class."""
        img, s, _ = letterbox(rgb, self.cfg.input_size)
        x = torch.from_numpy(img).permute(2, 0, 1)[None].float()
        with self._lock, torch.no_grad():
            tl, br = self.model(x)[-1]
        out = []
        h, w = rgb.shape[:2]
        for c, score, box, p_right in decode(tl, br, k=self.cfg.top_k, min_score=min_score, agnostic=agnostic):
            b = [min(max(box[0] / s, 0), w), min(max(box[1] / s, 0), h), min(max(box[2] / s, 0), w),
                 min(max(box[3] / s, 0), h)]
            if b[2] > b[0] and b[3] > b[1]:
                out.append((c, score, b, p_right))
        return out

    def raw(self, rgb: np.ndarray, min_score: float = 0.05) -> list[tuple[int, float, list[float], float]]:
        """(class, score, box in frame px, p(right)) for every grouped box above ``min_score``."""
        out = self.boxes(rgb, min_score, agnostic=self.refiner is not None)
        if self.refiner is not None and out:
            # The crop names the posture and the hand; the score keeps the box's confidence
            # that a hand is there and the crop's confidence in what it shows.
            # With a box head, the crop also puts the box on the hand's edges.
            with self._lock:
                probs, right, boxes = self.refiner.read(rgb, [b for _, _, b, _ in out])
            out = [(int(p.argmax()), float(np.sqrt(score * p.max())), [float(v) for v in b], float(r))
                   for (_, score, _, _), p, r, b in zip(out, probs, right, boxes)]
            out.sort(key=lambda d: -d[1])
            if self.refiner.has_box:
                # the box head moves the several grouped boxes of one hand onto the same place
                out = [out[k] for k in suppress(np.array([d[2] for d in out]), range(len(out)), DEDUPE_IOU)]
        return out

    def detect(self, rgb: np.ndarray, min_score: float | None = None) -> list[PostureDetection]:
        thr = self.score_threshold if min_score is None else min_score
        return [PostureDetection(vocab.POSTURES[c], s, b, "right" if p >= 0.5 else "left")
                for c, s, b, p in self.raw(rgb, min_score=thr)]
