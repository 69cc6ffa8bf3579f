"""Keypoint posture classifier: 21 image keypoints + handedness -> one of the 25 postures or none.

Features keep orientation (1Up, 1Left and 1Right differ only in direction): keypoints relative
to the wrist in image axes, scaled by their largest absolute value (the normalisation of
shared/data/hand-keypoints), plus fingertip distances. A left hand is mirrored into a right
hand first and its mirrored label read back, so one model serves both hands and the deictic
postures come out in the operator's directions.

The model is a small MLP trained with torch and run with numpy; its weights and feature config
are one ``.npz`` file.
"""
from __future__ import annotations

import json
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Optional

import numpy as np

from interaction.postures import vocab
from interaction.postures.errors import PostureError

NONE = "none"
CLASSES: tuple[str, ...] = vocab.POSTURES + (NONE,)
TIPS = (4, 8, 12, 16, 20)
PAIRS = tuple((a, b) for i, a in enumerate(TIPS) for b in TIPS[i + 1:])
FEATURE_VERSION = 1
N_FEATURES = 42 + len(PAIRS) + len(TIPS) + 4
SHIPPED_MODEL = vocab.MODELS_DIR / "landmarks_classifier.npz"


def default_model_path() -> Path:
    """``HEX_POSTURE_LANDMARKS_MODEL`` (a model retrained with user captures) or the shipped one."""
    return Path(os.environ.get("HEX_POSTURE_LANDMARKS_MODEL") or SHIPPED_MODEL)


def canonical(kp: np.ndarray, hand: Optional[str]) -> np.ndarray:
    """21x2 pixel keypoints -> wrist-relative, mirrored to a right hand when ``hand`` is "left"."""
    kp = np.asarray(kp, dtype=np.float64).reshape(21, 2)
    rel = kp - kp[0]
    if hand == "left":
        rel[:, 0] = -rel[:, 0]
    return rel


def features(kp: np.ndarray, hand: Optional[str]) -> np.ndarray:
    """The feature vector of one hand (float32, N_FEATURES)."""
    rel = canonical(kp, hand)
    s = np.abs(rel).max()
    if not np.isfinite(s) or s <= 1e-9:
        raise PostureError("degenerate keypoints")
    rel = rel / s
    tip_d = [np.linalg.norm(rel[a] - rel[b]) for a, b in PAIRS]
    tip_w = [np.linalg.norm(rel[t]) for t in TIPS]
    palm = rel[9]                               # wrist -> middle MCP: the hand's own axis
    pn = np.linalg.norm(palm) + 1e-9
    # signed area of the palm quad: its sign is the chirality that tells palm from back
    quad = rel[[0, 5, 17]]
    area = 0.5 * ((quad[1, 0] - quad[0, 0]) * (quad[2, 1] - quad[0, 1])
                  - (quad[2, 0] - quad[0, 0]) * (quad[1, 1] - quad[0, 1]))
    extra = [palm[0] / pn, palm[1] / pn, area, np.linalg.norm(rel[5] - rel[17])]
    return np.concatenate([rel.reshape(-1), tip_d, tip_w, extra]).astype(np.float32)


def features_batch(kps: np.ndarray, hands) -> np.ndarray:
    return np.stack([features(k, h) for k, h in zip(kps, hands)])


@dataclass
class KeypointClassifier:
    """MLP weights (list of (W, b)), feature standardisation and class names."""
    layers: list
    mean: np.ndarray
    std: np.ndarray
    classes: tuple[str, ...]
    meta: dict

    def logits(self, x: np.ndarray) -> np.ndarray:
        h = (np.asarray(x, dtype=np.float32) - self.mean) / self.std
        for i, (w, b) in enumerate(self.layers):
            h = h @ w + b
            if i < len(self.layers) - 1:
                h = np.maximum(h, 0)
        return h

    def proba(self, x: np.ndarray) -> np.ndarray:
        z = self.logits(x)
        z = z - z.max(axis=-1, keepdims=True)
        e = np.exp(z)
        return e / e.sum(axis=-1, keepdims=True)

    def predict_canonical(self, kp: np.ndarray, hand: Optional[str]) -> tuple[str, float, np.ndarray]:
        """(posture in the operator's terms, its probability, the full probability vector over
        ``classes`` in the canonical right-hand terms)."""
        p = self.proba(features(kp, hand)[None])[0]
        i = int(p.argmax())
        name = self.classes[i]
        if hand == "left" and name != NONE:
            name = vocab.mirror(name)
        return name, float(p[i]), p

    def save(self, path: Path) -> None:
        arrays = {"mean": self.mean, "std": self.std}
        for i, (w, b) in enumerate(self.layers):
            arrays[f"w{i}"] = w
            arrays[f"b{i}"] = b
        meta = dict(self.meta, classes=list(self.classes), n_layers=len(self.layers),
                    feature_version=FEATURE_VERSION)
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        with open(path, "wb") as f:   # through a file, so numpy does not add ".npz" to another name
            np.savez_compressed(f, meta=np.array(json.dumps(meta)), **arrays)

    @classmethod
    def load(cls, path: Optional[Path] = None) -> "KeypointClassifier":
        path = Path(path) if path is not None else default_model_path()
        if not path.exists():
            raise PostureError(f"keypoint classifier model {path} not found (run `python -m interaction.postures train --backend landmarks`)")
        z = np.load(path, allow_pickle=False)
        meta = json.loads(str(z["meta"]))
        if meta.get("feature_version") != FEATURE_VERSION:
            raise PostureError(f"{path}: feature version {meta.get('feature_version')} != {FEATURE_VERSION}")
        layers = [(z[f"w{i}"], z[f"b{i}"]) for i in range(meta["n_layers"])]
        return cls(layers, z["mean"], z["std"], tuple(meta["classes"]), meta)


def target_masks(y) -> np.ndarray:
    """Targets as boolean masks (N, len(CLASSES)): class indices (N,) become one-class rows,
    masks pass through."""
    y = np.asarray(y)
    return np.eye(len(CLASSES), dtype=bool)[y] if y.ndim == 1 else y.astype(bool)


def train_classifier(x: np.ndarray, y: np.ndarray, seed: int = 0, hidden: int = 128, epochs: int = 60,
                     weights: Optional[np.ndarray] = None, meta: Optional[dict] = None,
                     smoothing: float = 0.05) -> KeypointClassifier:
    """Fit the MLP on features ``x`` (N, N_FEATURES) and targets ``y``: class indices into
    CLASSES (N,), or boolean masks (N, len(CLASSES)) where a row with several classes is a set
    target, learned as "one of these" (the loss is -log of their summed probability). With
    ``smoothing`` e, the loss is (1 - e) of that plus e of the mean -log p over all classes (for
    one class, torch's label smoothing)."""
    import torch

    torch.manual_seed(seed)
    rng = np.random.default_rng(seed)
    n_cls = len(CLASSES)
    y = target_masks(y)
    if y.shape[1] != n_cls or not y.any(axis=1).all():
        raise ValueError("every target needs at least one of the classes")
    mean = x.mean(axis=0).astype(np.float32)
    std = (x.std(axis=0) + 1e-3).astype(np.float32)
    xt = torch.tensor((x - mean) / std, dtype=torch.float32)
    mt = torch.tensor(y, dtype=torch.bool)
    wt = torch.tensor(weights if weights is not None else np.ones(len(y)), dtype=torch.float32)
    net = torch.nn.Sequential(torch.nn.Linear(x.shape[1], hidden), torch.nn.ReLU(),
                              torch.nn.Linear(hidden, hidden), torch.nn.ReLU(),
                              torch.nn.Linear(hidden, n_cls))
    opt = torch.optim.AdamW(net.parameters(), lr=3e-3, weight_decay=1e-4)
    sched = torch.optim.lr_scheduler.CosineAnnealingLR(opt, epochs)
    batch = 256
    for _ in range(epochs):
        order = torch.tensor(rng.permutation(len(y)))
        for s in range(0, len(y), batch):
            idx = order[s:s + batch]
            xb = xt[idx] + 0.03 * torch.randn(len(idx), xt.shape[1])
            logp = torch.log_softmax(net(xb), dim=1)
            in_set = torch.logsumexp(logp.masked_fill(~mt[idx], float("-inf")), dim=1)
            loss = -(1 - smoothing) * in_set - smoothing * logp.mean(dim=1)
            loss = (loss * wt[idx]).mean()
            opt.zero_grad()
            loss.backward()
            opt.step()
        sched.step()
    layers = [(m.weight.detach().numpy().T.copy(), m.bias.detach().numpy().copy())
              for m in net if isinstance(m, torch.nn.Linear)]
    return KeypointClassifier(layers, mean, std, CLASSES, dict(meta or {}, seed=seed, hidden=hidden, epochs=epochs))
