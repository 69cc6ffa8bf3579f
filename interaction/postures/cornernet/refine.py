"""The crop classifier that re-reads each CornerNet box at the frame's own resolution.

CornerNet-Squeeze finds hands well (≥ 99 % of synthetic and real test hands at IoU ≥ 0.5) but
its class comes from corner heatmaps of a 192 × 160 input, where a hand is ~25 px wide and
Stop differs from BackUp by the shade of the palm and OK from Three by one fingertip. So each
grouped box is cropped from the full frame (a square around the box, 96 × 96) and classified
by a small SqueezeNet of fire modules; its posture and hand replace the corner class, and the
detection score becomes the geometric mean of the box score and the crop's class probability.

Training: synthetic train split, hands-dataset train photos (finger counts, hands with their
side where MediaPipe matched one) and user captures, each crop seen with jittered boxes (the
detector's boxes are never exact) and mirrored (posture mirrored, hand swapped). A fixed
number of epochs from a seed, so the same command writes the same model.
"""
from __future__ import annotations

import time
from pathlib import Path
from typing import Optional

import numpy as np
import torch
import torch.nn as nn
import torch.nn.functional as F

from interaction.postures import vocab

CROP = 96           # classifier input (square): a 320 x 240 frame's hand at about its own resolution
BASE = 160          # stored crop, wide enough to jitter inside (box side 100 px)
BASE_SPAN = 1.6     # stored crop side / box's longer side
TIGHT_SPAN = 1.15   # crop side / box's longer side at inference
BOX_WEIGHT = 2.0    # box loss (smooth L1 in crop sides) beside the class loss
JOINTS = 21         # the hand model's joints, which a rendered hand's crop also learns to place
JOINT_WEIGHT = 1.0  # their loss (smooth L1 in crop sides), where the sample has them
NORMS = ("fixed", "crop")  # input scaling: one for every crop, or each crop's own mean and contrast
WIDTHS = (32, 64, 128, 256)  # wide late stages: at 12 x 12 and 6 x 6 they add capacity for ~10 % more time
_BOX_PRIOR = torch.tensor([0.5 - 0.5 / TIGHT_SPAN, 0.5 - 0.5 / TIGHT_SPAN, 0.5 + 0.5 / TIGHT_SPAN, 0.5 + 0.5 / TIGHT_SPAN])
HAND_CODE = {"right": 1.0, "left": 0.0, None: -1.0}
_MIRROR = np.array([vocab.INDEX[vocab.mirror(p)] for p in vocab.POSTURES])  # class id of each id's mirror image


def refiner_path() -> Path:
    return vocab.MODELS_DIR / "cornernet_refine.pt"


def square_crop(rgb: np.ndarray, box, span: float, size: int, jitter: Optional[tuple] = None) -> np.ndarray:
    """A ``size`` × ``size`` crop of the square of side ``span`` × the box's longer side around
    its centre (``jitter``: scale factor and centre shift in units of that side); the frame's
    edge pixels are repeated past its border."""
    import cv2

    x0, y0, x1, y1 = (float(v) for v in box)
    cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
    side = max(x1 - x0, y1 - y0, 2.0) * span
    if jitter is not None:
        k, dx, dy = jitter
        cx, cy, side = cx + dx * side, cy + dy * side, side * k
    scale = size / side
    # Box coordinates are pixel edges, warpAffine's are pixel centres: map edge to edge, so a
    # mirrored frame with its mirrored box gives exactly the mirrored crop.
    m = np.float32([[scale, 0, (0.5 - cx) * scale + size / 2 - 0.5],
                    [0, scale, (0.5 - cy) * scale + size / 2 - 0.5]])
    interp = cv2.INTER_AREA if scale < 1 else cv2.INTER_LINEAR
    return cv2.warpAffine(np.ascontiguousarray(rgb), m, (size, size), flags=interp, borderMode=cv2.BORDER_REPLICATE)


class Fire(nn.Module):
    """SqueezeNet's fire module: 1×1 squeeze, then 1×1 and 3×3 expands side by side."""

    def __init__(self, cin: int, cout: int):
        super().__init__()
        sq = max(8, cout // 4)
        self.squeeze = nn.Sequential(nn.Conv2d(cin, sq, 1, bias=False), nn.BatchNorm2d(sq), nn.ReLU(inplace=True))
        self.e1 = nn.Conv2d(sq, cout // 2, 1, bias=False)
        self.e3 = nn.Conv2d(sq, cout - cout // 2, 3, padding=1, bias=False)
        self.bn = nn.BatchNorm2d(cout)

    def forward(self, x):
        s = self.squeeze(x)
        return F.relu(self.bn(torch.cat([self.e1(s), self.e3(s)], 1)), inplace=True)


class CropNet(nn.Module):
    """``crop`` × ``crop`` RGB crop → 25 posture logits, one hand logit (right) and the hand's
    box (x0, y0, x1, y1) in units of the crop's side, measured from its top-left corner.

    The box head is a second stage after the corners: a grouped box a corner or two off (IoU
    0.3-0.5 with the hand, counted as a miss) still crops most of the hand, and the crop shows
    where its edges are. Models trained before the head existed load with ``has_box`` False.

    ``joint_head``: a training-only head that places the hand's 21 joints from the same pooled
    features (``forward(x, joints=True)``); a rendered crop knows where its fingertips are, and
    learning them makes the features say which fingers are out, the difference between Victory
    and Three. It is not saved: reading a posture does not use it.

    ``norm``: ``fixed`` scales every crop alike; ``crop`` takes away each crop's own mean colour
    and divides by its own contrast, so a dark hand before a dark shirt reaches the first layer
    as a well-lit one does."""

    def __init__(self, widths=WIDTHS, num_classes: int = len(vocab.POSTURES), crop: int = CROP,
                 joint_head: bool = False, norm: str = "fixed"):
        super().__init__()
        if norm not in NORMS:
            raise ValueError(f"crop normalisation {norm!r}: one of {', '.join(NORMS)}")
        w0, w1, w2, w3 = widths
        self.crop = crop
        self.norm = norm
        self.features = nn.Sequential(
            nn.Conv2d(3, w0, 3, stride=2, padding=1, bias=False), nn.BatchNorm2d(w0), nn.ReLU(inplace=True),  # 1/2
            Fire(w0, w1), nn.MaxPool2d(2),                 # 1/4
            Fire(w1, w1), Fire(w1, w2), nn.MaxPool2d(2),   # 1/8
            Fire(w2, w2), Fire(w2, w3), nn.MaxPool2d(2),   # 1/16
            Fire(w3, w3))
        self.drop = nn.Dropout(0.2)
        self.cls = nn.Linear(w3, num_classes)
        self.hand = nn.Linear(w3, 1)
        self.box = nn.Linear(w3, 4)
        self.joints = nn.Linear(w3, 2 * JOINTS) if joint_head else None
        self.has_box = True
        self.widths = tuple(widths)

    def normalise(self, x):
        """The first layer's input from 0-255 crops."""
        if self.norm == "crop":
            # contrast floored at 8 grey levels: a flat crop is not blown up into its noise
            x = x - x.mean((2, 3), keepdim=True)
            return x / x.pow(2).mean((1, 2, 3), keepdim=True).sqrt().clamp_min(8.0)
        return (x - 128.0) / 64.0

    def forward(self, x, joints: bool = False):
        x = self.normalise(x)
        f = self.features(x)
        f = self.drop(F.adaptive_avg_pool2d(f, 1).flatten(1))
        out = self.cls(f), self.hand(f)[:, 0], self.box(f) + _BOX_PRIOR
        if joints:
            return (*out, self.joints(f).view(-1, JOINTS, 2) + 0.5)
        return out


def crop_window(box, span: float = TIGHT_SPAN) -> tuple[float, float, float]:
    """(left, top, side) in frame px of the square ``square_crop`` reads around ``box``."""
    x0, y0, x1, y1 = (float(v) for v in box)
    side = max(x1 - x0, y1 - y0, 2.0) * span
    return (x0 + x1) / 2 - side / 2, (y0 + y1) / 2 - side / 2, side


class Refiner:
    """The trained CropNet(s) behind ``classify(rgb, boxes)``: one network, or several trained
    from different seeds and data whose probabilities are averaged (``ensemble``)."""

    def __init__(self, nets, meta: Optional[dict] = None):
        self.nets = [n.eval() for n in (nets if isinstance(nets, (list, tuple)) else [nets])]
        if len({n.crop for n in self.nets}) != 1:
            raise ValueError("the members of a crop-classifier ensemble must read the same crop size")
        self.net = self.nets[0]
        self.meta = meta or {}

    @staticmethod
    def _net(member: dict) -> CropNet:
        net = CropNet(tuple(member["widths"]), crop=int(member.get("crop", 80)), norm=member.get("norm", "fixed"))
        state = {k: v.float() if v.is_floating_point() else v for k, v in member["state_dict"].items()}
        missing, unexpected = net.load_state_dict(state, strict=False)
        if unexpected or set(missing) - {"box.weight", "box.bias"}:
            raise ValueError(f"not a crop classifier of this shape: missing {missing}, unexpected {unexpected}")
        net.has_box = not missing
        return net

    @property
    def has_box(self) -> bool:
        return any(n.has_box for n in self.nets)

    @classmethod
    def load(cls, path: Optional[Path] = None) -> "Refiner":
        ck = torch.load(path or refiner_path(), map_location="cpu", weights_only=True)
        members = ck["members"] if "members" in ck else [ck]
        return cls([cls._net(m) for m in members], ck.get("meta", {}))

    def classify(self, rgb: np.ndarray, boxes, mirror: bool = True) -> tuple[np.ndarray, np.ndarray]:
        """(class probabilities (n, 25), p(right hand) (n,)) for the boxes of one frame."""
        probs, right, _ = self.read(rgb, boxes, mirror)
        return probs, right

    def read(self, rgb: np.ndarray, boxes, mirror: bool = True) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(class probabilities (n, 25), p(right hand) (n,), hand boxes (n, 4) in frame px) for
        the boxes of one frame; the boxes are the given ones where no member has a box head.

        With ``mirror`` each crop is also read flipped, its posture mirrored back and its hand
        swapped back, and the two readings averaged: one more crop per hand (about a
        millisecond) for a point of accuracy on the synthetic validation split. An ensemble's
        members read the same crops and their outputs are averaged."""
        if not len(boxes):
            return (np.zeros((0, len(vocab.POSTURES)), np.float32), np.zeros(0, np.float32),
                    np.zeros((0, 4), np.float32))
        crops = np.stack([square_crop(rgb, b, TIGHT_SPAN, self.net.crop) for b in boxes])
        if mirror:
            crops = np.concatenate([crops, crops[:, :, ::-1]])
        x = torch.from_numpy(np.ascontiguousarray(crops)).permute(0, 3, 1, 2).float()
        probs, right, rel, n_box = 0.0, 0.0, 0.0, 0
        with torch.no_grad():
            for net in self.nets:
                logits, hand, box = net(x)
                probs = probs + torch.softmax(logits, 1).numpy() / len(self.nets)
                right = right + torch.sigmoid(hand).numpy() / len(self.nets)
                if net.has_box:
                    rel, n_box = rel + box.numpy(), n_box + 1
        n = len(boxes)
        if mirror:
            probs = (probs[:n] + probs[n:][:, _MIRROR]) / 2
            right = (right[:n] + 1.0 - right[n:]) / 2
        out = np.array([[float(v) for v in b] for b in boxes], np.float32)
        if n_box:
            rel = rel / n_box
            if mirror:   # the flipped crop's box, flipped back: x -> 1 - x, left and right swap
                rel = (rel[:n] + np.stack([1 - rel[n:, 2], rel[n:, 1], 1 - rel[n:, 0], rel[n:, 3]], 1)) / 2
            win = np.array([crop_window(b) for b in boxes], np.float32)
            h, w = rgb.shape[:2]
            out = np.stack([win[:, 0] + rel[:, 0] * win[:, 2], win[:, 1] + rel[:, 1] * win[:, 2],
                            win[:, 0] + rel[:, 2] * win[:, 2], win[:, 1] + rel[:, 3] * win[:, 2]], 1)
            out = np.clip(out, 0, [w, h, w, h]).astype(np.float32)
            bad = (out[:, 2] - out[:, 0] < 2) | (out[:, 3] - out[:, 1] < 2)
            out[bad] = np.array([[float(v) for v in b] for b in boxes], np.float32)[bad]
        return probs, right, out


def _member(net: CropNet, meta: dict) -> dict:
    """The saved form of a trained net: half-precision weights, without the training-only joint head."""
    return {"widths": list(net.widths), "crop": net.crop, "norm": net.norm, "meta": meta,
            "state_dict": {k: (v.half() if v.is_floating_point() else v) for k, v in net.state_dict().items()
                           if not k.startswith("joints.")}}


def _write(obj: dict, path: Path) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(".part")
    torch.save(obj, tmp)
    tmp.replace(path)


def save(net: CropNet, path: Path, meta: dict) -> None:
    _write(_member(net, meta), path)


def ensemble(paths, out: Optional[Path] = None, log=print) -> Refiner:
    """Join trained crop classifiers (``train --stage refine --seed N --out ...``) into one model
    file whose probabilities are the members' mean; writes ``out`` (default: the shipped model)."""
    members = []
    for p in paths:
        ck = torch.load(p, map_location="cpu", weights_only=True)
        members += ck["members"] if "members" in ck else [ck]
    if not members:
        raise ValueError("an ensemble needs at least one trained crop classifier")
    out = Path(out) if out else refiner_path()
    _write({"members": members, "meta": {"ensemble": [m.get("meta", {}) for m in members]}}, out)
    log(f"saved {out} ({out.stat().st_size // 1024} KB): {len(members)} members")
    return Refiner.load(out)


class CropSet:
    """Every object of the samples as a stored BASE × BASE crop around its box, with its class,
    hand code, true box and joints (NaN where unknown) in the stored crop's pixels. An object
    is (posture, box, hand), (posture, box, hand, true box) for a box that is not the labelled
    one (the corner network's), or (posture, box, hand, true box, 21 joints in frame px)."""

    def __init__(self, samples, log=print):
        from interaction.postures.cornernet.train import _load_rgb

        # One array filled in place: a list of crops stacked at the end would hold every crop
        # twice at the peak (13 GB for 85 k crops instead of 6.5 GB).
        crops = np.empty((sum(len(objs) for _, objs in samples), BASE, BASE, 3), np.uint8)
        cls, hands, truth, joints = [], [], [], []
        for n, (path, objs) in enumerate(samples):
            rgb = _load_rgb(path)
            for posture, box, hand, *gt in objs:
                crops[len(cls)] = square_crop(rgb, box, BASE_SPAN, BASE)
                cls.append(vocab.INDEX[posture])
                hands.append(HAND_CODE[hand])
                left, top, side = crop_window(box, BASE_SPAN)
                g = np.asarray(gt[0] if gt else box, np.float32)
                truth.append((g - [left, top, left, top]) * (BASE / side))
                j = np.asarray(gt[1], np.float32) if len(gt) > 1 else np.full((JOINTS, 2), np.nan, np.float32)
                joints.append((j - [left, top]) * (BASE / side))
            if n and n % 2000 == 0:
                log(f"  cropped {n}/{len(samples)}")
        self.crops = crops
        self.cls = np.array(cls, np.int64)
        self.hands = np.array(hands, np.float32)
        self.truth = np.array(truth, np.float32).reshape(-1, 4)
        self.joints = np.array(joints, np.float32).reshape(-1, JOINTS, 2)
        self.mirror = _MIRROR

    def __len__(self):
        return len(self.crops)

    def batch(self, idx, rng: Optional[np.random.Generator]):
        """Crops for ``idx``: jittered, mirrored and re-lit when ``rng`` is given, else the
        inference crop (TIGHT_SPAN around the stored box); with classes, hand codes, and the
        true boxes and joints (NaN where unknown) in units of each crop's side."""
        import cv2

        centre = BASE / 2
        box_side = BASE / BASE_SPAN
        box = (centre - box_side / 2, centre - box_side / 2, centre + box_side / 2, centre + box_side / 2)
        xs, ys, hs = [], self.cls[idx].copy(), self.hands[idx].copy()
        bs = np.zeros((len(idx), 4), np.float32)
        js = np.zeros((len(idx), JOINTS, 2), np.float32)
        for n, i in enumerate(idx):
            base = self.crops[i]
            jit = None if rng is None else (rng.uniform(0.85, 1.25), rng.uniform(-0.08, 0.08), rng.uniform(-0.08, 0.08))
            side = box_side * TIGHT_SPAN
            left = top = centre - side / 2
            if jit is not None:
                k, dx, dy = jit
                left, top = left + dx * side, top + dy * side
                left, top, side = left + side * (1 - k) / 2, top + side * (1 - k) / 2, side * k
            bs[n] = (self.truth[i] - [left, top, left, top]) / side
            js[n] = (self.joints[i] - [left, top]) / side
            if rng is None:
                xs.append(square_crop(base, box, TIGHT_SPAN, CROP))
                continue
            im = square_crop(base, box, TIGHT_SPAN, CROP, jitter=jit).astype(np.float32)
            if rng.random() < 0.5:
                im = im[:, ::-1]
                ys[n] = self.mirror[ys[n]]
                hs[n] = 1.0 - hs[n] if hs[n] >= 0 else hs[n]
                bs[n] = (1 - bs[n, 2], bs[n, 1], 1 - bs[n, 0], bs[n, 3])
                js[n, :, 0] = 1 - js[n, :, 0]     # the same joints, seen mirrored
            im = im * rng.uniform(0.7, 1.3) + rng.uniform(-25, 25)
            im = im * rng.uniform(0.85, 1.15, size=3)  # colour cast
            if rng.random() < 0.2:
                im = cv2.GaussianBlur(im, (3, 3), rng.uniform(0.3, 1.2))
            xs.append(np.clip(im, 0, 255))
        x = torch.from_numpy(np.ascontiguousarray(np.stack(xs))).permute(0, 3, 1, 2).float()
        return x, torch.from_numpy(ys), torch.from_numpy(hs), torch.from_numpy(bs), torch.from_numpy(js)


def accuracy(net: CropNet, data: CropSet, batch: int = 256) -> float:
    net.eval()
    right = 0
    with torch.no_grad():
        for s in range(0, len(data), batch):
            idx = np.arange(s, min(len(data), s + batch))
            x, y, *_ = data.batch(idx, None)
            right += int((net(x)[0].argmax(1) == y).sum())
    return right / max(1, len(data))


def detector_samples(samples, per_hand: int = 2, config: str = "cpu", min_iou: float = 0.3, log=print):
    """The corner network's own boxes on labelled images: for each hand, its ``per_hand``
    best-scoring class-agnostic boxes at IoU >= ``min_iou``, labelled with that hand and its
    true box. Inference crops come from these boxes, which are off in ways the random jitter
    only imitates, and the box head learns to move the near misses onto the hand."""
    from interaction.postures.cornernet import train as cn_train
    from interaction.postures.cornernet.detector import CornerNetDetector
    from interaction.postures.train_landmarks import iou

    det = CornerNetDetector.load(config, refine=False)
    out, n_boxes = [], 0
    for n, (path, objs) in enumerate(samples):
        found = det.boxes(cn_train._load_rgb(path), min_score=0.05)
        extra = []
        for posture, box, hand, *known in objs:
            near = [b for _, _, b, _ in found if iou(b, box) >= min_iou][:per_hand]   # best first
            extra += [(posture, b, hand, list(box), *known[1:]) for b in near]      # the hand's joints, if known
        if extra:
            out.append((path, extra))
            n_boxes += len(extra)
        if n and n % 2000 == 0:
            log(f"  corner boxes {n}/{len(samples)}")
    log(f"corner network's boxes: {n_boxes} on {len(out)} of {len(samples)} images")
    return out


def train(synth_dir: Path, seed: int = 0, epochs: int = 30, batch: int = 64, lr: float = 3e-3,
          dataset_dir: Optional[Path] = None, use_real: bool = True, out: Optional[Path] = None,
          extra_synth: tuple = (), widths: tuple = WIDTHS, detector_boxes: int = 0,
          init: Optional[Path] = None, resume: bool = False, joints: bool = False, norm: str = "fixed",
          log=print) -> Refiner:
    """Train the crop classifier for ``epochs`` epochs; writes models/cornernet_refine.pt.

    ``extra_synth``: more synthetic sets rendered with other seeds (``generate --seed 1``);
    all their splits train, since none of their images is in the test split of ``synth_dir``.
    ``detector_boxes``: also crop that many of the corner network's own boxes per synthetic
    hand (``detector_samples``). ``init``: start from a trained crop classifier (its widths)
    instead of random weights, to fine-tune it. ``joints``: also learn to place the joints of the
    rendered hands (the sets' ``keypoints``; ``CropNet``'s training-only joint head). ``norm``:
    the input scaling of a net trained from scratch (``CropNet``); a fine-tuned one keeps its own.

    After every epoch the whole training state (weights, optimiser, schedule, both random
    generators) is written beside ``out`` as ``<out>.ckpt``; ``resume`` continues from it, so an
    interrupted run of the same command ends with the same model as an uninterrupted one. The
    checkpoint is removed once the model is saved."""
    from interaction.postures.cornernet import train as cn_train

    out = Path(out) if out else refiner_path()
    ckpt_path = checkpoint_path(out)
    torch.manual_seed(seed)
    rng = np.random.default_rng(seed)
    samples = cn_train.synthetic_samples(synth_dir, "train", keypoints=joints)
    for extra in extra_synth:
        for split in ("train", "val", "test"):
            samples += cn_train.synthetic_samples(Path(extra), split, keypoints=joints)
    n_synth = len(samples)
    if detector_boxes:
        # The renders only: the same boxes on the real photos too (tried) found more real
        # hands but named fewer of them right.
        samples += detector_samples(samples, detector_boxes, log=log)
    n_corner = len(samples) - n_synth
    if use_real:
        samples += cn_train.hands_dataset_samples("train")
    if dataset_dir is not None:
        samples += cn_train.capture_samples(Path(dataset_dir))
    data = CropSet(samples, log)
    val = CropSet(cn_train.synthetic_samples(synth_dir, "val"), log)
    log(f"refiner: {len(data)} training crops ({n_synth} synthetic images, {n_corner} of them again with "
        f"corner-network boxes, + {len(samples) - n_synth - n_corner} real/captured), {len(val)} synthetic val crops")
    if init is not None:
        start = Refiner.load(Path(init))
        if len(start.nets) != 1:
            raise ValueError("fine-tune one crop classifier, not an ensemble")
        net = start.net
        net.has_box = True      # a model from before the box head starts it from scratch
        widths = net.widths
        if joints:
            net.joints = nn.Linear(net.widths[-1], 2 * JOINTS)
    else:
        net = CropNet(tuple(widths), joint_head=joints, norm=norm)
    opt = torch.optim.AdamW(net.parameters(), lr=lr, weight_decay=5e-4)
    steps = epochs * (len(data) // batch)
    sched = torch.optim.lr_scheduler.OneCycleLR(opt, max_lr=lr, total_steps=steps, pct_start=0.1)
    t0, first = time.time(), 0
    run = {"seed": seed, "widths": list(net.widths), "epochs": epochs, "batch": batch, "lr": lr, "crops": len(data)}
    if net.norm != "fixed":
        run["norm"] = net.norm
    with_joints = int(np.isfinite(data.joints[:, 0, 0]).sum())
    if joints:
        if not with_joints:
            raise ValueError("--joints: no training image records its hand's joints; sets generated before "
                             "they were recorded need `generate` again (the images come out the same)")
        run["joints"] = True
        log(f"  joints known for {with_joints} of {len(data)} crops")
    if resume and ckpt_path.exists():
        first, spent = _restore(ckpt_path, net, opt, sched, rng, run)
        t0 -= spent
        log(f"  resumed {ckpt_path} after epoch {first}/{epochs}")
    elif resume:
        log(f"  no checkpoint at {ckpt_path}: training from the start")
    for epoch in range(first, epochs):
        net.train()
        order = rng.permutation(len(data))
        total = 0.0
        for s in range(0, len(order) - batch + 1, batch):
            x, y, hand, box, where = data.batch(order[s:s + batch], rng)
            logits, hl, bl, *jl = net(x, joints=joints)
            loss = F.cross_entropy(logits, y, label_smoothing=0.05)
            loss = loss + BOX_WEIGHT * F.smooth_l1_loss(bl, box, beta=0.05)
            if joints:
                seen = torch.isfinite(where[:, 0, 0])
                if seen.any():
                    loss = loss + JOINT_WEIGHT * F.smooth_l1_loss(jl[0][seen], where[seen], beta=0.05)
            known = hand >= 0
            if known.any():
                loss = loss + 0.3 * F.binary_cross_entropy_with_logits(hl[known], hand[known])
            opt.zero_grad()
            loss.backward()
            opt.step()
            sched.step()
            total += loss.item()
        _write({**run, "epoch": epoch + 1, "seconds": time.time() - t0, "net": net.state_dict(), "opt": opt.state_dict(),
                "sched": sched.state_dict(), "rng": rng.bit_generator.state, "torch_rng": torch.get_rng_state()},
               ckpt_path)
        line = f"  epoch {epoch + 1}/{epochs} {time.time() - t0:.0f}s loss {total / max(1, len(order) // batch):.3f}"
        if epoch % 5 == 4 or epoch == epochs - 1:
            line += f" val acc {accuracy(net, val):.4f}"
        log(line)
    meta = {"seed": seed, "epochs": epochs, "batch": batch, "lr": lr, "train_crops": len(data),
            "synthetic_images": n_synth, "extra_synth": [Path(e).name for e in extra_synth], "detector_boxes": detector_boxes,
            "norm": net.norm,
            "joints": {"weight": JOINT_WEIGHT, "crops": with_joints} if joints else None,
            "init": (start.meta if init is not None else None), "val_accuracy": round(accuracy(net, val), 4),
            "seconds": round(time.time() - t0)}
    net.eval()
    save(net, out, meta)
    ckpt_path.unlink(missing_ok=True)
    log(f"saved {out} ({out.stat().st_size // 1024} KB): {meta}")
    return Refiner(net, meta)


def checkpoint_path(out: Path) -> Path:
    """Where ``train`` keeps the state of a run that writes ``out``."""
    return Path(out).with_name(Path(out).name + ".ckpt")


def _restore(path: Path, net: CropNet, opt, sched, rng: np.random.Generator, run: dict) -> tuple[int, float]:
    """Load a checkpoint of this same ``run`` (seed, widths, epochs, batch, lr, crop count) into
    the training objects; (epochs done, seconds spent)."""
    ck = torch.load(path, map_location="cpu", weights_only=True)
    theirs = {k: ck.get(k) for k in run}
    if theirs != run:
        raise ValueError(f"{path} is the checkpoint of another run ({theirs}, this one is {run}); "
                         f"delete it or run without --resume")
    net.load_state_dict(ck["net"])
    opt.load_state_dict(ck["opt"])
    sched.load_state_dict(ck["sched"])
    rng.bit_generator.state = ck["rng"]
    torch.set_rng_state(ck["torch_rng"])
    return int(ck["epoch"]), float(ck["seconds"])
