"""Evaluation helpers: the paper's Table 10 (per-class accuracy), confusion matrices, box AP."""
from __future__ import annotations

from typing import Sequence

import numpy as np


def confusion(y_true: Sequence[int], y_pred: Sequence[int], n: int) -> np.ndarray:
    """n x n counts, rows = true class, columns = predicted (a prediction of n+1 columns' last =
    missed/none is allowed when ``y_pred`` holds n)."""
    m = np.zeros((n, n + 1), dtype=int)
    for t, p in zip(y_true, y_pred):
        m[t, p] += 1
    return m


def per_class_accuracy(m: np.ndarray) -> np.ndarray:
    tot = m.sum(axis=1)
    return np.where(tot > 0, np.diag(m[:, :m.shape[0]]) / np.maximum(tot, 1), np.nan)


def table10(names: Sequence[str], m: np.ndarray) -> str:
    """The per-class accuracy row of the paper's Table 10, with the class ids above it."""
    acc = per_class_accuracy(m)
    cols = [f"{i + 1:>4}" for i in range(len(names))]
    vals = ["   -" if np.isnan(a) else f"{100 * a:4.0f}" for a in acc]
    legend = "  ".join(f"{i + 1}={n}" for i, n in enumerate(names))
    return ("Types        " + " ".join(cols) + "\nAccuracy (%) " + " ".join(vals) + "\n" + legend)


def confusion_text(names: Sequence[str], m: np.ndarray, extra: str = "miss") -> str:
    """The confusion matrix as text: rows true, columns predicted, last column ``extra``."""
    w = max(4, max(len(str(v)) for v in m.flat) + 1)
    head = " " * 12 + "".join(f"{i + 1:>{w}}" for i in range(len(names))) + f"{extra:>{w + 1}}"
    lines = [head]
    for i, n in enumerate(names):
        lines.append(f"{i + 1:>2} {n:<9}" + "".join(f"{v:>{w}}" for v in m[i, :len(names)]) + f"{m[i, -1]:>{w + 1}}")
    return "\n".join(lines)


def average_precision(scores: Sequence[float], hits: Sequence[bool], n_gt: int) -> float:
    """VOC-style AP (all-point interpolation) of detections with ``scores`` that are true
    positives where ``hits``, against ``n_gt`` ground-truth boxes."""
    if n_gt == 0:
        return float("nan")
    order = np.argsort(-np.asarray(scores, dtype=float))
    tp = np.asarray(hits, dtype=float)[order]
    if len(tp) == 0:
        return 0.0
    ctp = np.cumsum(tp)
    recall = ctp / n_gt
    precision = ctp / np.arange(1, len(tp) + 1)
    r = np.concatenate([[0.0], recall, [1.0]])
    p = np.concatenate([[0.0], precision, [0.0]])
    for i in range(len(p) - 2, -1, -1):
        p[i] = max(p[i], p[i + 1])
    idx = np.where(r[1:] != r[:-1])[0]
    return float(np.sum((r[idx + 1] - r[idx]) * p[idx + 1]))


def match_detections(dets: Sequence[tuple], gts: Sequence[list], iou_fn, thr: float = 0.5):
    """Greedy matching by score of ``dets`` [(score, box, ...)] to ``gts`` [box]: per detection
    the ground-truth index it hits (or -1)."""
    used = set()
    out = []
    for d in sorted(range(len(dets)), key=lambda i: -dets[i][0]):
        best, bj = thr, -1
        for j, g in enumerate(gts):
            if j in used:
                continue
            v = iou_fn(dets[d][1], g)
            if v >= best:
                best, bj = v, j
        if bj >= 0:
            used.add(bj)
        out.append((d, bj))
    out.sort()
    return [j for _, j in out]
