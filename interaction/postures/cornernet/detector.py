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
    def __init__(self, model, score_threshold: float | None = None, refiner: Refiner | None = None,
                 reread: bool = False):
        self.model = model.eval()
        self.cfg = model.cfg
        self.refiner = refiner
        self.reread = reread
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
        return self.name(rgb, out) if self.refiner is not None else out

    def name(self, rgb: np.ndarray, found) -> list[tuple[int, float, list[float], float]]:
        """The crop classifier's reading of the corner network's boxes ``found`` (as ``boxes``
        gives them): (class, score, box, p(right)), best first, one per hand."""
        if not found:
            return []
        # The crop names the posture and the hand; the score keeps the box's confidence that a
        # hand is there and the crop's confidence in what it shows. With a box head, the crop
        # also puts the box on the hand's edges.
        with self._lock:
            probs, right, boxes = self.refiner.read(rgb, [b for _, _, b, _ in found])
        score = np.array([s for _, s, _, _ in found], np.float64)
        keep = list(np.argsort(-np.sqrt(score * probs.max(1)), kind="stable"))
        if self.refiner.has_box:
            # the box head moves the several grouped boxes of one hand onto the same place
            keep = suppress(boxes, keep, DEDUPE_IOU)
            if self.reread:
                # A corner box off the hand (a corner on the face behind it) gives a crop unlike
                # those the classifier learned from, and the box head's box is on the hand: each
                # kept box is read again there and the two readings averaged. Fewer errors for
                # nearly twice the crop reading, and a lower box AP: off by default (README).
                with self._lock:
                    p2, r2, _ = self.refiner.read(rgb, boxes[keep])
                probs[keep], right[keep] = (probs[keep] + p2) / 2, (right[keep] + r2) / 2
        out = [(int(probs[k].argmax()), float(np.sqrt(score[k] * probs[k].max())), [float(v) for v in boxes[k]],
                float(right[k])) for k in keep]
        return sorted(out, key=lambda d: -d[1])

    def detect(self, rgb: np.ndarray, min_score: float | None = None) -> list[PostureDetection]:
        thr = self.score_threshold if min_score is None else min_score
        return [PostureDetection(vocab.POSTURES[c], s, b, "right" if p >= 0.5 else "left")
                for c, s, b, p in self.raw(rgb, min_score=thr)]
