"""Corner grouping at decode time and the letterbox that fits frames to the network input."""
from __future__ import annotations

import numpy as np
import torch
import torch.nn.functional as F
from PIL import Image

from interaction.postures.cornernet.model import STRIDE


def letterbox(rgb: np.ndarray, size: tuple[int, int]) -> tuple[np.ndarray, float, tuple[int, int]]:
    """Resize keeping aspect into ``size`` (w, h), pad bottom/right with grey; returns the
    image, the scale (input px per frame px) and the pad origin (always (0, 0))."""
    w, h = size
    fh, fw = rgb.shape[:2]
    s = min(w / fw, h / fh)
    nw, nh = max(1, round(fw * s)), max(1, round(fh * s))
    im = np.asarray(Image.fromarray(rgb).resize((nw, nh), Image.BILINEAR))
    out = np.full((h, w, 3), 114, np.uint8)
    out[:nh, :nw] = im
    return out, s, (0, 0)


def _topk(heat: torch.Tensor, k: int):
    """heat (C, H, W) sigmoid scores after 3x3 max-pool NMS -> scores, classes, ys, xs."""
    c, h, w = heat.shape
    keep = F.max_pool2d(heat[None], 3, stride=1, padding=1)[0] == heat
    flat = (heat * keep).view(-1)
    k = min(k, flat.numel())
    scores, idx = flat.topk(k)
    cls = idx // (h * w)
    rem = idx % (h * w)
    return scores, cls, rem // w, rem % w


def box_iou(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    ix = np.maximum(0, np.minimum(a[:, None, 2], b[None, :, 2]) - np.maximum(a[:, None, 0], b[None, :, 0]))
    iy = np.maximum(0, np.minimum(a[:, None, 3], b[None, :, 3]) - np.maximum(a[:, None, 1], b[None, :, 1]))
    inter = ix * iy
    area = lambda x: (x[:, 2] - x[:, 0]) * (x[:, 3] - x[:, 1])  # noqa: E731
    return inter / np.maximum(area(a)[:, None] + area(b)[None, :] - inter, 1e-9)


def suppress(boxes: np.ndarray, order, iou: float) -> list[int]:
    """Greedy non-maximum suppression: the indices of ``order`` (best first) whose box overlaps
    no box kept before it by more than ``iou``."""
    keep: list[int] = []
    for o in order:
        if keep and box_iou(boxes[[o]], boxes[keep]).max() > iou:
            continue
        keep.append(int(o))
    return keep


def decode(tl: dict, br: dict, k: int = 20, emb_threshold: float = 0.5, nms_iou: float = 0.5,
           min_score: float = 0.05, agnostic: bool = False) -> list[tuple[int, float, list[float], float]]:
    """Group corners of one image into boxes: (class, score, box in input px, p(right hand)).

    Top-k corners of each heatmap are paired when they have the same class, the bottom-right
    lies below and right of the top-left, and their embeddings are within ``emb_threshold``;
    a pair's score is the mean of its corners'. Overlapping boxes are suppressed across
    classes (one hand shows one posture). With ``agnostic`` the 25 heatmaps are merged (the
    strongest class at each pixel) and every box has class 0: a hand whose corners the network
    spreads over confusable classes still scores as a hand, for a classifier that names it later.
    """
    ht, hb = torch.sigmoid(tl["heat"][0]), torch.sigmoid(br["heat"][0])
    if agnostic:
        ht, hb = ht.max(0, keepdim=True).values, hb.max(0, keepdim=True).values
    st, ct, yt, xt = _topk(ht, k)
    sb, cb, yb, xb = _topk(hb, k)
    ot = tl["off"][0][:, yt, xt].T
    ob = br["off"][0][:, yb, xb].T
    et = tl["emb"][0][0, yt, xt]
    eb = br["emb"][0][0, yb, xb]
    pt = torch.sigmoid(tl["hand"][0][0, yt, xt])
    pb = torch.sigmoid(br["hand"][0][0, yb, xb])
    x0 = (xt.float() + ot[:, 0]) * STRIDE
    y0 = (yt.float() + ot[:, 1]) * STRIDE
    x1 = (xb.float() + ob[:, 0]) * STRIDE
    y1 = (yb.float() + ob[:, 1]) * STRIDE
    ok = ((ct[:, None] == cb[None, :]) & (x1[None, :] > x0[:, None]) & (y1[None, :] > y0[:, None])
          & ((et[:, None] - eb[None, :]).abs() < emb_threshold))
    score = (st[:, None] + sb[None, :]) / 2
    score = torch.where(ok, score, torch.zeros_like(score))
    i, j = torch.nonzero(score > min_score, as_tuple=True)
    if len(i) == 0:
        return []
    s = score[i, j].numpy()
    boxes = torch.stack([x0[i], y0[i], x1[j], y1[j]], 1).numpy()
    cls = ct[i].numpy()
    hand = ((pt[i] + pb[j]) / 2).numpy()
    keep = suppress(boxes, np.argsort(-s), nms_iou)
    return [(int(cls[o]), float(s[o]), boxes[o].tolist(), float(hand[o])) for o in keep]
