"""Training data and fitting of the landmark backend's keypoint classifier.

Sources (never a source's test split):
- synthetic keypoint samples of the kinematic hand model, all 25 postures, both hands;
- shared/data/hand-keypoints train rows, as recorded and mirrored, since that set does not
  record the hand (``hand_keypoint_targets``: Close -> Fist; Pointer -> 1Up, 1Left or 1Right by
  the way the forefinger points, none when it points down; Open -> the all-fingers-straight
  postures its direction allows, learned as a set);
- MediaPipe landmarks of sign-language-digits train persons (digits 3, 7, 8 -> none);
- MediaPipe landmarks of hands-dataset train photos, matched to the annotated boxes;
- user captures (capture.py layout) when a dataset folder is given.
"""
from __future__ import annotations

from pathlib import Path
from typing import Optional

import numpy as np

from interaction.postures import handmodel, keypoints, vocab
from interaction.postures.keypoints import CLASSES, NONE
from interaction.postures.landmarks import HandLandmarks

CLASS_INDEX = {c: i for i, c in enumerate(CLASSES)}
SPLIT_SEEDS = {"train": 0, "val": 1, "test": 2}


def iou(a, b) -> float:
    ix = max(0.0, min(a[2], b[2]) - max(a[0], b[0]))
    iy = max(0.0, min(a[3], b[3]) - max(a[1], b[1]))
    inter = ix * iy
    ua = (a[2] - a[0]) * (a[3] - a[1]) + (b[2] - b[0]) * (b[3] - b[1]) - inter
    return inter / ua if ua > 0 else 0.0


def synthetic_keypoints(split: str, per_class_hand: int, seed: int = 0, view: float = 1.0):
    """(features, labels, raw keypoints, hands) of synthetic samples, canonical labels (the
    posture of the mirrored right hand for left hands, as the classifier sees them); ``view``
    scales the out-of-plane rotation ranges (``handmodel.pose_hand``), and a set drawn with
    another ``view`` draws from another random stream."""
    stream = [seed, SPLIT_SEEDS[split]] + ([] if view == 1.0 else [int(round(view * 100))])
    rng = np.random.default_rng(stream)
    xs, ys, kps, hands = [], [], [], []
    for p in vocab.POSTURES:
        for hand in ("right", "left"):
            for _ in range(per_class_hand):
                kp = handmodel.sample_keypoints(p, hand, rng, view=view)
                xs.append(keypoints.features(kp, hand))
                ys.append(CLASS_INDEX[p if hand == "right" else vocab.mirror(p)])
                kps.append(kp)
                hands.append(hand)
    return np.stack(xs), np.array(ys), np.stack(kps), hands


def _mirrored(kp: np.ndarray) -> np.ndarray:
    m = kp.copy()
    m[:, 0] = -m[:, 0]
    return m


def _rotated(kp: np.ndarray, deg: float) -> np.ndarray:
    """Keypoints rotated in the image plane about the wrist (positive = clockwise on screen)."""
    a = np.radians(deg)
    r = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
    return (kp - kp[0]) @ r.T + kp[0]


POINTING = ("1Up", "1Left", "1Right")


def augment_real(samples, rng: np.random.Generator, copies: int = 2):
    """Real samples (keypoints, hand, posture in operator terms) plus in-plane rotated copies:
    +-25 deg for every sample, and for pointing hands also +-90 deg, relabelled by the direction
    the forefinger then points (real pointing left/right hands are rare in the sources)."""
    out = []
    for kp, hand, posture in samples:
        out.append((kp, hand, posture))
        for _ in range(copies):
            out.append((_rotated(kp, rng.uniform(-25, 25)), hand, posture))
        if posture in POINTING:
            for base in (90, -90):
                v = _rotated(kp, base + rng.uniform(-25, 25))
                p = pointing_label("1Up", v)
                if p is not None:
                    out.append((v, hand, p))
    return out


def target_mask(posture, hand: Optional[str]) -> np.ndarray:
    """A boolean row over CLASSES: the canonical class of ``posture`` (None: none), or of each
    posture of a tuple, a target learned as a set (the class is one of them)."""
    m = np.zeros(len(CLASSES), bool)
    for p in (posture if isinstance(posture, tuple) else (posture,)):
        m[CLASS_INDEX[canonical_label(p, hand)]] = True
    return m


def to_xy(samples):
    """(features (N, N_FEATURES), target masks (N, len(CLASSES))) of (keypoints, hand, posture)
    samples; ``posture`` may be a tuple of postures (a set target)."""
    xs = [keypoints.features(kp, hand) for kp, hand, _ in samples]
    return np.stack(xs), np.stack([target_mask(p, hand) for _, hand, p in samples])


def hand_keypoint_samples(split: str):
    """hand-keypoints rows as recorded and mirrored, as (keypoints, "right", targets): a single
    posture, or a tuple of them learned as a set (``hand_keypoint_targets``)."""
    from interaction.postures import realdata

    kp, labels = realdata.hand_keypoints(split)
    out = []
    for k, lab in zip(kp, labels):
        for v in (k, _mirrored(k)):
            t = hand_keypoint_targets(lab, v)
            out.append((v, "right", t if len(t) > 1 else t[0]))
    return out


def _angle(v: np.ndarray) -> float:
    """Degrees from image up towards image right (the operator's left in a raw frame)."""
    return float(np.degrees(np.arctan2(v[0], -v[1])))


def direction(v: np.ndarray) -> str:
    """"up", "left", "right" or "down": where the image vector ``v`` points, in the operator's
    terms (raw frame: image right = operator's left), each a 90-degree sector."""
    ang = _angle(v)
    if abs(ang) <= 45:
        return "up"
    if 45 < ang <= 135:
        return "left"
    if -135 <= ang < -45:
        return "right"
    return "down"


_SECTOR_CENTRES = {"up": 0.0, "left": 90.0, "right": -90.0, "down": 180.0}
# A hand pointing within this many degrees of a sector's edge (a diagonal) may be read as either
# neighbour: which one a real diagonal hand is, is a coin toss, so evaluation takes both.
DIAGONAL_TOLERANCE = 15.0


def directions(v: np.ndarray, tolerance: float = DIAGONAL_TOLERANCE) -> tuple[str, ...]:
    """The sectors of ``direction`` within ``tolerance`` degrees of where ``v`` points: one,
    or two near a diagonal (``direction(v)`` first)."""
    if tolerance <= 0:
        return (direction(v),)
    ang = _angle(v)
    near = [d for d, c in _SECTOR_CENTRES.items() if abs((ang - c + 180) % 360 - 180) <= 45 + tolerance]
    first = direction(v)
    return (first,) + tuple(d for d in near if d != first)


_POINTING_BY_DIRECTION = {"up": "1Up", "left": "1Left", "right": "1Right", "down": None}


def pointing_label(posture: Optional[str], kp: np.ndarray) -> Optional[str]:
    """Real sources label a one-finger hand "1Up" whatever way it points; read the direction off
    the forefinger (MCP -> tip) in the frame the keypoints are in, in the operator's terms (raw
    frame: image right = operator's left). A finger pointing down is none of the 25 (None)."""
    if posture != "1Up":
        return posture
    return _POINTING_BY_DIRECTION[direction(kp[8] - kp[5])]


# An open hand (hand-keypoints "Open": all fingers straight, spread or not, palm or back to the
# camera, any direction) is one of these, by the way the hand points (wrist -> middle knuckle).
# The set holds both palm and back postures because that source does not record the hand, so
# each row is learned as recorded and mirrored; a hand hanging down with its palm forward is
# none of the 25.
OPEN_HAND = {"up": ("Stop", "BackUp", "Spread"), "left": ("PalmLeft", "Spread"),
             "right": ("PalmRight", "Spread"), "down": ("BackDown", "Spread", None)}


def hand_keypoint_targets(label: str, kp: np.ndarray, tolerance: float = 0.0) -> tuple:
    """The postures (None: no posture) a hand-keypoints row of source label ``label`` (its
    real_sources.json mapping: a posture or "open") may be, read as a right hand: those of each
    direction in ``directions(.., tolerance)``. Training teaches the sectors' edges where they
    are (0); evaluation takes either neighbour of a diagonal hand (``DIAGONAL_TOLERANCE``)."""
    if label == "open":
        sets = [OPEN_HAND[d] for d in directions(kp[9] - kp[0], tolerance)]
    elif label == "1Up":
        sets = [(_POINTING_BY_DIRECTION[d],) for d in directions(kp[8] - kp[5], tolerance)]
    else:
        return (label,)
    return tuple(dict.fromkeys(p for s in sets for p in s))


def canonical_label(posture: Optional[str], hand: Optional[str]) -> str:
    if posture is None:
        return NONE
    return vocab.mirror(posture) if hand == "left" else posture


def match_hands(found: list[HandLandmarks], boxes: list[list[float]], margin) -> list[tuple[int, int, float]]:
    """Greedy IoU matching of MediaPipe hands to annotated boxes: (hand i, box j, iou)."""
    from interaction.postures.landmarks import keypoint_box

    pairs = sorted(((iou(keypoint_box(h.keypoints, margin), b), i, j) for i, h in enumerate(found)
                    for j, b in enumerate(boxes)), reverse=True)
    used_i, used_j, out = set(), set(), []
    for v, i, j in pairs:
        if v < 0.2 or i in used_i or j in used_j:
            continue
        used_i.add(i)
        used_j.add(j)
        out.append((i, j, v))
    return out


def fit_box_margin(photos, lms) -> tuple[float, float, float, float]:
    """Median margins (fractions of the keypoint box side) that turn keypoint boxes into the
    annotated boxes of the hands-dataset train split."""
    from interaction.postures.landmarks import DEFAULT_BOX_MARGIN

    rows = []
    for ph in photos:
        found = lms[str(ph.path)]
        for i, j, _ in match_hands(found, [o.box for o in ph.objects], DEFAULT_BOX_MARGIN):
            kp = found[i].keypoints
            x0, y0 = kp.min(axis=0)
            x1, y1 = kp.max(axis=0)
            side = max(x1 - x0, y1 - y0)
            b = ph.objects[j].box
            rows.append([(x0 - b[0]) / side, (y0 - b[1]) / side, (b[2] - x1) / side, (b[3] - y1) / side])
    if not rows:
        return DEFAULT_BOX_MARGIN
    return tuple(float(round(v, 4)) for v in np.median(np.array(rows), axis=0))


def real_photo_samples(split: str, margin):
    """(keypoints, hand, posture) from MediaPipe on sign-language-digits persons and
    hands-dataset photos of ``split``."""
    from interaction.postures import mpcache, realdata

    out = []
    digits = realdata.sign_digits(split)
    lms = mpcache.photo_landmarks(digits, "sign-language-digits", complexity=mpcache.TRAIN_COMPLEXITY,
                                  zoom_out=mpcache.TRAIN_ZOOM_OUT)
    for ph in digits:
        found = lms[str(ph.path)]
        if len(found) >= 1:
            h = max(found, key=lambda v: v.hand_score)
            posture = pointing_label(ph.objects[0].posture, h.keypoints)
            if posture is None and ph.objects[0].posture is not None:
                continue
            out.append((h.keypoints, h.hand, posture))
    photos = realdata.hands_dataset(split)
    lms = mpcache.photo_landmarks(photos, "hands-dataset", complexity=mpcache.TRAIN_COMPLEXITY,
                                  zoom_out=mpcache.TRAIN_ZOOM_OUT)
    for ph in photos:
        found = lms[str(ph.path)]
        for i, j, _ in match_hands(found, [o.box for o in ph.objects], margin):
            posture = pointing_label(ph.objects[j].posture, found[i].keypoints)
            if posture is None:
                continue
            out.append((found[i].keypoints, found[i].hand, posture))
    return out


def capture_samples(dataset_dir: Path, log=None):
    """Features/labels of user captures: MediaPipe on every labelled frame of the dataset folder
    (zoomed out where no hand is found at first, as detection does); frames with no hand are
    left out, and ``log`` hears how many."""
    from interaction.postures import capture
    from interaction.postures.landmarks import MediaPipeHands
    from interaction.postures.mpcache import CAPTURE_ZOOM_OUT, TRAIN_COMPLEXITY
    from interaction.postures.image import decode_frame

    hands = None
    xs, ys = [], []
    missed = 0
    for item in capture.read_dataset(dataset_dir):
        if hands is None:
            hands = MediaPipeHands(model_complexity=TRAIN_COMPLEXITY, zoom_out=CAPTURE_ZOOM_OUT)
        frame = decode_frame(Path(item["path"]).read_bytes())
        found = hands.process(frame.rgb)
        if not found:
            missed += 1
            continue
        h = max(found, key=lambda v: v.hand_score)
        hand = item.get("hand") or h.hand
        xs.append(keypoints.features(h.keypoints, hand))
        ys.append(CLASS_INDEX[canonical_label(item["posture"], hand)])
    if missed and log is not None:
        log(f"  captures {dataset_dir}: {missed} frame(s) with no hand found, left out")
    if not xs:
        return np.zeros((0, keypoints.N_FEATURES), np.float32), np.zeros(0, int)
    return np.stack(xs), np.array(ys)


WIDE_VIEW = 2.0      # out-of-plane range scale of the second set of hand-model draws


def train(seed: int = 0, per_class_hand: int = 2000, synthetic_weight: float = 0.25, use_real: bool = True,
          dataset_dir: Optional[Path] = None, out: Path = keypoints.SHIPPED_MODEL,
          wide_view: float = WIDE_VIEW, per_class_hand_wide: int = 2000,
          log=print) -> keypoints.KeypointClassifier:
    """Build the training set and fit the classifier; saves it to ``out`` and returns it.

    The hand model is drawn twice: ``per_class_hand`` draws per posture and hand with the poses'
    own ranges, and ``per_class_hand_wide`` more turned up to ``wide_view`` times as far out of
    the image plane (yaw and pitch). Real webcams see hands turned further than the poses'
    ranges, and without the wide draws the classifier misread 2.9 % of the hand model's draws
    turned twice as far (README)."""
    from interaction.postures import mpcache, realdata

    x, y, _, _ = synthetic_keypoints("train", per_class_hand, seed)
    parts = [(x, y, synthetic_weight, "synthetic")]
    if per_class_hand_wide:
        xw, yw, _, _ = synthetic_keypoints("train", per_class_hand_wide, seed, view=wide_view)
        parts.append((xw, yw, synthetic_weight, f"synthetic, out-of-plane x{wide_view:g}"))
    margin = None
    if use_real:
        photos = realdata.hands_dataset("train")
        lms = mpcache.photo_landmarks(photos, "hands-dataset", complexity=mpcache.TRAIN_COMPLEXITY,
                                      zoom_out=mpcache.TRAIN_ZOOM_OUT)
        margin = fit_box_margin(photos, lms)
        rng = np.random.default_rng([seed, 7])
        xk, yk = to_xy(augment_real(hand_keypoint_samples("train"), rng, copies=0))
        parts.append((xk, yk, 0.5, "hand-keypoints"))
        xr, yr = to_xy(augment_real(real_photo_samples("train", margin), rng))
        parts.append((xr, yr, 1.5, "real photos (MediaPipe)"))
    if dataset_dir is not None:
        xc, yc = capture_samples(Path(dataset_dir), log)
        if len(yc):
            parts.append((xc, yc, 5.0, f"captures {dataset_dir}"))
    for px, py, w, name in parts:
        log(f"  {name}: {len(py)} samples (weight {w})")
    xa = np.concatenate([p[0] for p in parts])
    ya = np.concatenate([keypoints.target_masks(p[1]) for p in parts])
    wa = np.concatenate([np.full(len(p[1]), p[2]) for p in parts])
    meta = {"sources": {name: int(len(py)) for _, py, _, name in parts}, "per_class_hand": per_class_hand,
            "per_class_hand_wide": per_class_hand_wide, "wide_view": wide_view}
    if margin is not None:
        meta["box_margin"] = list(margin)
    clf = keypoints.train_classifier(xa, ya, seed=seed, weights=wa, meta=meta)
    clf.save(out)
    log(f"  saved {out} ({Path(out).stat().st_size // 1024} KB)")
    return clf
