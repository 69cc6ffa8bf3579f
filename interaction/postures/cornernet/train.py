"""Training of CornerNet-Squeeze on the synthetic train split plus the hands-dataset train
photos (and user captures), within a wall-clock budget.

Reproducible from the seed: data order, augmentation and initialisation come from it (the
amount of training from the budget). Horizontal flips are label-preserving in this domain once
the hand is swapped and the posture mirrored (1Left <-> 1Right), so they double the data.
"""
from __future__ import annotations

import json
import time
from pathlib import Path
from typing import Optional

import numpy as np
import torch

from interaction.postures import vocab
from interaction.postures.cornernet.decode import letterbox
from interaction.postures.cornernet.losses import build_targets, corner_loss
from interaction.postures.cornernet.model import CONFIGS, STRIDE, CornerNetConfig, CornerNetSqueeze

HAND_CODE = {"right": 1.0, "left": 0.0, None: -1.0}


def model_path(config: str) -> Path:
    return vocab.MODELS_DIR / f"cornernet_{config}.pt"


def _load_rgb(path: Path) -> np.ndarray:
    from PIL import Image

    return np.asarray(Image.open(path).convert("RGB"))


def synthetic_samples(root: Path, split: str, keypoints: bool = False):
    """(path, [(posture, box, hand)]) of a synthetic split; with ``keypoints``, an object whose
    set records its joints is (posture, box, hand, box, joints) (see ``refine.CropSet``)."""
    out = []
    with open(Path(root) / f"{split}.jsonl", encoding="utf-8") as f:
        for line in f:
            r = json.loads(line)
            out.append((Path(root) / r["file"], [
                (o["posture"], o["box"], o["hand"], o["box"], o["keypoints"]) if keypoints and "keypoints" in o
                else (o["posture"], o["box"], o["hand"]) for o in r["objects"]]))
    return out


def hands_dataset_samples(split: str = "train"):
    """hands-dataset photos with boxes; one-finger hands take their direction (and every hand its
    side) from the MediaPipe landmarks matched to the box, when there are any."""
    from interaction.postures import mpcache, realdata
    from interaction.postures.landmarks import DEFAULT_BOX_MARGIN
    from interaction.postures.train_landmarks import match_hands, pointing_label

    photos = realdata.hands_dataset(split)
    lms = mpcache.photo_landmarks(photos, "hands-dataset", complexity=mpcache.TRAIN_COMPLEXITY,
                                  zoom_out=mpcache.TRAIN_ZOOM_OUT)
    out = []
    for ph in photos:
        found = lms[str(ph.path)]
        objs = [[o.posture, o.box, None] for o in ph.objects]
        for i, j, _ in match_hands(found, [o.box for o in ph.objects], DEFAULT_BOX_MARGIN):
            p = pointing_label(objs[j][0], found[i].keypoints)
            objs[j] = [p, objs[j][1], found[i].hand]
        objs = [tuple(o) for o in objs if o[0] is not None]
        if objs:
            out.append((ph.path, objs))
    return out


def capture_samples(dataset_dir: Path):
    """User captures, boxed by MediaPipe (captures carry a label, not a box)."""
    from interaction.postures import capture
    from interaction.postures.landmarks import MediaPipeHands, keypoint_box
    from interaction.postures.mpcache import CAPTURE_ZOOM_OUT, TRAIN_COMPLEXITY

    hands = MediaPipeHands(model_complexity=TRAIN_COMPLEXITY, zoom_out=CAPTURE_ZOOM_OUT)
    out = []
    for item in capture.read_dataset(dataset_dir):
        rgb = _load_rgb(item["path"])
        found = hands.process(rgb)
        if found:
            h = max(found, key=lambda v: v.hand_score)
            box = keypoint_box(h.keypoints, size=(rgb.shape[1], rgb.shape[0]))
            out.append((item["path"], [(item["posture"], box, item.get("hand") or h.hand)]))
    return out


class Preloaded:
    """Letterboxed input images (uint8) and their objects, held in memory for fast epochs."""

    def __init__(self, samples, cfg: CornerNetConfig, log=print):
        self.cfg = cfg
        w, h = cfg.input_size
        self.images = np.zeros((len(samples), h, w, 3), np.uint8)
        self.objects = []
        for n, (path, objs) in enumerate(samples):
            img, s, _ = letterbox(_load_rgb(path), cfg.input_size)
            self.images[n] = img
            self.objects.append([(vocab.INDEX[p], [v * s for v in box], HAND_CODE[hand]) for p, box, hand in objs])
            if n and n % 2000 == 0:
                log(f"  loaded {n}/{len(samples)}")

    def __len__(self):
        return len(self.images)

    def batch(self, idx, rng: np.random.Generator, augment: bool = True):
        w, h = self.cfg.input_size
        out_w, out_h = w // STRIDE, h // STRIDE
        imgs = self.images[idx].astype(np.float32)
        tg = []
        for b, i in enumerate(idx):
            objs = list(self.objects[i])
            if augment and rng.random() < 0.5:
                imgs[b] = imgs[b, :, ::-1]
                objs = [(vocab.INDEX[vocab.mirror(vocab.POSTURES[c])], [w - box[2], box[1], w - box[0], box[3]],
                         (1.0 - hd) if hd >= 0 else hd) for c, box, hd in objs]
            if augment:
                imgs[b] = np.clip(imgs[b] * rng.uniform(0.7, 1.3) + rng.uniform(-25, 25), 0, 255)
            tg.append(build_targets(objs, out_w, out_h, self.cfg.num_classes))
        x = torch.from_numpy(imgs).permute(0, 3, 1, 2).contiguous()
        targets = {k: torch.from_numpy(np.stack([t[k] for t in tg])) for k in tg[0]}
        return x, targets


def save(model: CornerNetSqueeze, path: Path, meta: dict) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    state = {k: (v.half() if v.is_floating_point() else v) for k, v in model.state_dict().items()}
    tmp = path.with_suffix(".part")
    torch.save({"config": model.cfg.to_json(), "state_dict": state, "meta": meta}, tmp)
    tmp.replace(path)


def load(path: Path) -> CornerNetSqueeze:
    ck = torch.load(path, map_location="cpu", weights_only=True)
    model = CornerNetSqueeze(CornerNetConfig.from_json(ck["config"]))
    model.load_state_dict({k: v.float() if v.is_floating_point() else v for k, v in ck["state_dict"].items()})
    model.meta = ck.get("meta", {})
    return model.eval()


def train(config: str, synth_dir: Path, seed: int = 0, budget_s: float = 1800.0, batch: int = 16,
          lr: float = 2.5e-3, dataset_dir: Optional[Path] = None, use_real: bool = True,
          out: Optional[Path] = None, resume: bool = False, log=print) -> CornerNetSqueeze:
    """Train ``config`` for ``budget_s`` seconds of wall clock; saves to models/cornernet_<config>.pt."""
    cfg = CONFIGS[config]
    out = Path(out) if out else model_path(config)
    torch.manual_seed(seed)
    rng = np.random.default_rng(seed)
    samples = synthetic_samples(synth_dir, "train")
    n_synth = len(samples)
    if use_real:
        samples += hands_dataset_samples("train")
    if dataset_dir is not None:
        samples += capture_samples(Path(dataset_dir))
    log(f"cornernet {config}: {n_synth} synthetic + {len(samples) - n_synth} real/captured training images")
    data = Preloaded(samples, cfg, log)
    model = load(out) if resume and out.exists() else CornerNetSqueeze(cfg)
    model.train()
    opt = torch.optim.AdamW(model.parameters(), lr=lr, weight_decay=1e-4)
    t0 = time.time()
    step, epoch, last_save = 0, 0, t0
    meta = {"seed": seed, "budget_s": budget_s, "batch": batch, "lr": lr, "train_images": len(samples),
            "synthetic": n_synth}
    if resume and getattr(model, "meta", None):
        meta["resumed_from"] = model.meta
    while time.time() - t0 < budget_s:
        order = rng.permutation(len(data))
        for s in range(0, len(order) - batch + 1, batch):
            frac = (time.time() - t0) / budget_s
            if frac >= 1:
                break
            for g in opt.param_groups:
                g["lr"] = lr * (min(1.0, step / 100) * 0.5 * (1 + np.cos(np.pi * frac)) + 0.01)
            x, tg = data.batch(order[s:s + batch], rng)
            loss, parts = corner_loss(model(x, all_stacks=True), tg)
            opt.zero_grad()
            loss.backward()
            torch.nn.utils.clip_grad_norm_(model.parameters(), 10.0)
            opt.step()
            step += 1
            if step % 50 == 0:
                log(f"  epoch {epoch} step {step} {time.time() - t0:.0f}s loss {float(loss):.3f} "
                    + " ".join(f"{k} {v:.3f}" for k, v in parts.items()))
            if time.time() - last_save > 300:
                save(model, out, dict(meta, steps=step, epochs=epoch))
                last_save = time.time()
        epoch += 1
    meta.update(steps=step, epochs=epoch, seconds=round(time.time() - t0))
    model.eval()
    save(model, out, meta)
    log(f"saved {out} ({out.stat().st_size // 1024} KB) after {step} steps, {epoch} epochs")
    return model
