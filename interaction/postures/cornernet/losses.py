"""CornerNet training targets and losses: penalty-reduced focal loss on the corner heatmaps
(Gaussian bumps of radius from the box size), pull/push on the embeddings, smooth-L1 on the
sub-cell offsets, and binary cross-entropy for the hand head."""
from __future__ import annotations

import math

import numpy as np
import torch
import torch.nn.functional as F

from interaction.postures.cornernet.model import STRIDE

MAX_OBJECTS = 8


def gaussian_radius(h: float, w: float, min_overlap: float = 0.3) -> float:
    """CornerNet's radius: corners within it still give a box of IoU >= ``min_overlap``."""
    a1, b1, c1 = 1, (h + w), w * h * (1 - min_overlap) / (1 + min_overlap)
    r1 = (b1 + math.sqrt(b1 ** 2 - 4 * a1 * c1)) / 2
    a2, b2, c2 = 4, 2 * (h + w), (1 - min_overlap) * w * h
    r2 = (b2 + math.sqrt(b2 ** 2 - 4 * a2 * c2)) / 2
    a3, b3, c3 = 4 * min_overlap, -2 * min_overlap * (h + w), (min_overlap - 1) * w * h
    r3 = (b3 + math.sqrt(b3 ** 2 - 4 * a3 * c3)) / 2
    return min(r1, r2, r3)


def _draw_gaussian(heat: np.ndarray, cx: int, cy: int, radius: int) -> None:
    d = 2 * radius + 1
    sigma = d / 6
    ys, xs = np.ogrid[-radius:radius + 1, -radius:radius + 1]
    g = np.exp(-(xs * xs + ys * ys) / (2 * sigma * sigma))
    h, w = heat.shape
    l, r = min(cx, radius), min(w - cx, radius + 1)
    t, b = min(cy, radius), min(h - cy, radius + 1)
    np.maximum(heat[cy - t:cy + b, cx - l:cx + r], g[radius - t:radius + b, radius - l:radius + r],
               out=heat[cy - t:cy + b, cx - l:cx + r])


def build_targets(objects, out_w: int, out_h: int, num_classes: int) -> dict:
    """Targets of one image from ``objects`` [(class, box in input pixels, hand 0/1/-1)]."""
    heat = np.zeros((2, num_classes, out_h, out_w), np.float32)
    idx = np.zeros((2, MAX_OBJECTS), np.int64)
    off = np.zeros((2, MAX_OBJECTS, 2), np.float32)
    hand = np.full((MAX_OBJECTS,), -1.0, np.float32)
    mask = np.zeros((MAX_OBJECTS,), np.float32)
    for k, (c, box, hd) in enumerate(objects[:MAX_OBJECTS]):
        x0, y0, x1, y1 = (v / STRIDE for v in box)
        w, h = x1 - x0, y1 - y0
        if w <= 0 or h <= 0:
            continue
        r = max(0, int(gaussian_radius(math.ceil(h), math.ceil(w))))
        for j, (x, y) in enumerate(((x0, y0), (x1, y1))):
            xi = int(min(max(x, 0), out_w - 1e-3))
            yi = int(min(max(y, 0), out_h - 1e-3))
            _draw_gaussian(heat[j, c], xi, yi, r)
            idx[j, k] = yi * out_w + xi
            off[j, k] = (x - xi, y - yi)
        hand[k] = hd
        mask[k] = 1.0
    return {"heat": heat, "idx": idx, "off": off, "hand": hand, "mask": mask}


def focal_loss(logits: torch.Tensor, gt: torch.Tensor) -> torch.Tensor:
    pred = torch.sigmoid(logits).clamp(1e-4, 1 - 1e-4)
    pos = gt.eq(1).float()
    neg = 1 - pos
    pos_loss = torch.log(pred) * (1 - pred) ** 2 * pos
    neg_loss = torch.log(1 - pred) * pred ** 2 * (1 - gt) ** 4 * neg
    n = pos.sum()
    return -(pos_loss.sum() + neg_loss.sum()) / n.clamp(min=1)


def _gather(feat: torch.Tensor, idx: torch.Tensor) -> torch.Tensor:
    """feat (N, C, H, W), idx (N, K) -> (N, K, C)."""
    n, c = feat.shape[:2]
    f = feat.view(n, c, -1).permute(0, 2, 1)
    return f.gather(1, idx.unsqueeze(-1).expand(-1, -1, c))


def pull_push(e_tl: torch.Tensor, e_br: torch.Tensor, mask: torch.Tensor):
    """Associative embedding losses: pull the two corners of a box together, push boxes apart."""
    e_tl, e_br = e_tl.squeeze(-1), e_br.squeeze(-1)
    num = mask.sum(1, keepdim=True).clamp(min=1)
    mean = (e_tl + e_br) / 2
    pull = ((((e_tl - mean) ** 2 + (e_br - mean) ** 2) / num) * mask).sum()
    m2 = mask.unsqueeze(1) * mask.unsqueeze(2)
    eye = torch.eye(mask.shape[1], device=mask.device).unsqueeze(0)
    m2 = m2 * (1 - eye)
    dist = F.relu(1 - (mean.unsqueeze(1) - mean.unsqueeze(2)).abs())
    denom = (num * (num - 1)).clamp(min=1).unsqueeze(-1)
    push = (dist * m2 / denom).sum()
    n_img = max(1, int((mask.sum(1) > 0).sum()))
    return pull / n_img, push / n_img


def corner_loss(outs, targets: dict) -> tuple[torch.Tensor, dict]:
    """Sum over stacks of focal + 0.1 (pull + push) + offset + 0.2 hand losses."""
    total = 0.0
    parts = {"focal": 0.0, "pull": 0.0, "push": 0.0, "off": 0.0, "hand": 0.0}
    mask = targets["mask"]
    msum = mask.sum().clamp(min=1)
    for tl, br in outs:
        focal = focal_loss(tl["heat"], targets["heat"][:, 0]) + focal_loss(br["heat"], targets["heat"][:, 1])
        e_tl = _gather(tl["emb"], targets["idx"][:, 0])
        e_br = _gather(br["emb"], targets["idx"][:, 1])
        pull, push = pull_push(e_tl, e_br, mask)
        off = 0.0
        hand = 0.0
        hmask = mask * (targets["hand"] >= 0).float()
        for j, head in enumerate((tl, br)):
            o = _gather(head["off"], targets["idx"][:, j])
            off = off + (F.smooth_l1_loss(o, targets["off"][:, j], reduction="none").sum(-1) * mask).sum() / msum
            hl = _gather(head["hand"], targets["idx"][:, j]).squeeze(-1)
            hand = hand + (F.binary_cross_entropy_with_logits(hl, targets["hand"].clamp(min=0), reduction="none")
                           * hmask).sum() / hmask.sum().clamp(min=1)
        total = total + focal + 0.1 * (pull + push) + off + 0.2 * hand
        for k, v in (("focal", focal), ("pull", pull), ("push", push), ("off", off), ("hand", hand)):
            parts[k] += float(v.detach()) if torch.is_tensor(v) else float(v)
    return total, parts
