"""Synthetic posture images: the kinematic hand rendered into procedural scenes.

The paper's protocol (section 5.1): 25 postures x 3 scenes (conference room, lab, corridor) x
2 hands x ``per_cell`` images (50: 7500 in all), split 30/10/10 per cell into train/val/test
(4500/1500/1500). Each image varies skin tone, sleeve (short/long), hand position, in-plane
and out-of-plane rotation and distance, lighting, blur and noise; a person (face, torso)
stands behind the hand as a skin-coloured distractor. A draw whose rotation hides a finger that
defines the posture (ILY's pinkie behind the palm, a Four's pinkie behind its ring finger, one
of TwoTogether's two fingers behind the other) is drawn again: the label says what the camera
is shown, as an operator shows it (about 1.5 % of draws, 13 % of TwoTogether's; ``render_sample``).
So is a Victory whose V shows narrower than 10° in the image, or a TwoTogether whose fingers show
more than 6° apart: turned or foreshortened, each is the other posture to anyone looking
(``handmodel.shows_in_image``; about 2 % of Victory's draws and 5 % of TwoTogether's).

Output folder::

    OUT/images/<split>/<posture>_<scene>_<hand>_<n>.jpg
    OUT/{train,val,test}.jsonl     {"file", "scene", "objects": [{"posture", "hand", "box", "keypoints"}]}
                                   (keypoints: the hand's 21 joints in image px, hidden ones too)
    OUT/keypoints.npz              keypoint-space samples of the same hand model (all splits)
"""
from __future__ import annotations

import json
from pathlib import Path
from typing import Optional

import cv2
import numpy as np

from interaction.postures import handmodel, vocab

SCENES = ("conference", "lab", "corridor")
HANDS = ("left", "right")
SKIN = np.array([[255, 224, 196], [241, 194, 150], [224, 172, 125], [198, 140, 100],
                 [160, 105, 70], [110, 70, 45]], dtype=float)
SPLIT_OF = (["train"] * 30 + ["val"] * 10 + ["test"] * 10)
MIN_VISIBLE = 0.5   # of a defining finger's outer two segments, or the draw is rendered again
_FINGER_OF_PART = np.array([-1] + [k // 3 for k in range(15)] + [-1])   # part id (render_hand) -> finger


def _jit(rng, c, d=18):
    return np.clip(np.asarray(c, float) + rng.uniform(-d, d, 3), 0, 255)


def _rect(img, rng, x0, y0, x1, y1, color):
    cv2.rectangle(img, (int(x0), int(y0)), (int(x1), int(y1)), tuple(float(v) for v in color), -1)


def background(scene: str, w: int, h: int, rng: np.random.Generator) -> np.ndarray:
    """A procedural room of ``scene`` type, RGB uint8 (h, w, 3)."""
    img = np.zeros((h, w, 3), np.float32)
    if scene == "conference":
        wall = _jit(rng, rng.choice([[225, 215, 195], [200, 200, 205], [235, 230, 225], [190, 170, 150]]), 15)
        img[:] = wall
        horizon = int(h * rng.uniform(0.55, 0.7))
        if rng.random() < 0.7:   # window or screen
            x0 = rng.uniform(0, w * 0.6)
            _rect(img, rng, x0, h * 0.08, x0 + w * rng.uniform(0.2, 0.4), h * 0.45,
                  _jit(rng, [235, 240, 250] if rng.random() < 0.5 else [60, 70, 90], 20))
        for _ in range(rng.integers(2, 5)):   # chairs
            cx = rng.uniform(0, w)
            _rect(img, rng, cx - w * 0.05, horizon - h * 0.2, cx + w * 0.05, horizon + h * 0.05,
                  _jit(rng, [40, 40, 50], 20))
        table = _jit(rng, rng.choice([[120, 80, 50], [160, 120, 80], [90, 60, 40], [200, 195, 185]]), 15)
        pts = np.array([[w * rng.uniform(-0.2, 0.2), h], [w * rng.uniform(0.1, 0.3), horizon],
                        [w * rng.uniform(0.7, 0.9), horizon], [w * rng.uniform(0.8, 1.2), h]], np.int32)
        cv2.fillPoly(img, [pts], tuple(float(v) for v in table))
    elif scene == "lab":
        img[:] = _jit(rng, [230, 232, 228], 15)
        bench_y = int(h * rng.uniform(0.55, 0.75))
        for _ in range(rng.integers(1, 3)):   # shelves with equipment
            sy = rng.uniform(0.05, 0.4) * h
            _rect(img, rng, 0, sy, w, sy + 3, _jit(rng, [120, 120, 120]))
            x = 0.0
            while x < w:
                bw = rng.uniform(0.03, 0.1) * w
                bh = rng.uniform(0.05, 0.15) * h
                _rect(img, rng, x, sy - bh, x + bw, sy, rng.uniform(30, 230, 3))
                x += bw + rng.uniform(0, 0.05) * w
        _rect(img, rng, 0, bench_y, w, h, _jit(rng, [90, 95, 100], 25))
        for _ in range(rng.integers(2, 6)):   # instruments on the bench
            x = rng.uniform(0, w)
            bh = rng.uniform(0.08, 0.25) * h
            _rect(img, rng, x, bench_y - bh, x + rng.uniform(0.05, 0.15) * w, bench_y,
                  _jit(rng, rng.choice([[200, 200, 200], [40, 40, 40], [60, 90, 140], [180, 60, 50]]), 25))
    else:   # corridor with a vanishing point
        vx, vy = w * rng.uniform(0.35, 0.65), h * rng.uniform(0.35, 0.5)
        img[:] = _jit(rng, [200, 200, 190], 20)
        floor = _jit(rng, rng.choice([[150, 140, 120], [110, 110, 115], [170, 160, 150]]), 15)
        cv2.fillPoly(img, [np.array([[0, h], [vx - w * 0.08, vy + h * 0.08], [vx + w * 0.08, vy + h * 0.08], [w, h]], np.int32)],
                     tuple(float(v) for v in floor))
        ceil = _jit(rng, [235, 235, 230], 10)
        cv2.fillPoly(img, [np.array([[0, 0], [vx - w * 0.08, vy - h * 0.1], [vx + w * 0.08, vy - h * 0.1], [w, 0]], np.int32)],
                     tuple(float(v) for v in ceil))
        _rect(img, rng, vx - w * 0.08, vy - h * 0.1, vx + w * 0.08, vy + h * 0.08, _jit(rng, [120, 120, 110], 20))
        for side in (-1, 1):   # doors along the walls
            for t in rng.uniform(0.1, 0.8, rng.integers(1, 4)):
                x = vx + side * (w * 0.5) * (1 - t)
                dh = h * 0.6 * (1 - t) + 8
                _rect(img, rng, x - 0.06 * w * (1 - t) - 2, vy + h * 0.08 - dh * 0.9, x + 2, vy + h * 0.08 + dh * 0.1,
                      _jit(rng, [130, 90, 60], 30))
        for t in np.linspace(0.1, 0.9, 4):   # ceiling lights
            y = vy - (vy) * (1 - t) * 0.9 - h * 0.1 * t
            _rect(img, rng, vx - w * 0.15 * (1 - t) - 2, y - 2, vx + w * 0.15 * (1 - t) + 2, y + 2, [255, 255, 250])
    # a little texture, so flat colours are not a giveaway
    img += rng.normal(0, 4, img.shape).astype(np.float32)
    return np.clip(img, 0, 255).astype(np.uint8)


def _person(img: np.ndarray, rng: np.random.Generator, skin, shirt) -> None:
    h, w = img.shape[:2]
    cx = w * rng.uniform(0.25, 0.75)
    s = h * rng.uniform(0.22, 0.4)
    cy = h * rng.uniform(0.15, 0.4)
    cv2.ellipse(img, (int(cx), int(cy + 2.2 * s)), (int(1.3 * s), int(1.6 * s)), 0, 0, 360,
                tuple(float(v) for v in shirt), -1)
    cv2.ellipse(img, (int(cx), int(cy)), (int(0.42 * s), int(0.55 * s)), 0, 0, 360,
                tuple(float(v) for v in skin * 0.95), -1)
    hair = _jit(rng, [40, 30, 25], 20)
    cv2.ellipse(img, (int(cx), int(cy - 0.25 * s)), (int(0.44 * s), int(0.35 * s)), 0, 180, 360,
                tuple(float(v) for v in hair), -1)


def render_hand(img: np.ndarray, posture: str, hand: str, rng: np.random.Generator, skin, sleeve,
                long_sleeve: bool, visibility: Optional[dict] = None, joints: Optional[list] = None) -> list[float]:
    """Draw ``hand`` making ``posture`` into ``img`` (in place); returns its box [x0, y0, x1, y1]
    (fingers, palm and wrist; not the forearm). With ``visibility`` (a dict), fills it with the
    fraction of each finger's outer two segments (0 = thumb .. 4 = pinky) left in sight once
    nearer parts are drawn over it. With ``joints`` (a list), puts the 21 joints in image px in
    it (MediaPipe's order, hidden ones too)."""
    h, w = img.shape[:2]
    src = posture if hand == "right" else vocab.mirror(posture)
    pose = handmodel.pose_hand(src, rng)
    f = w * rng.uniform(0.85, 1.05)
    dist = rng.uniform(0.35, 1.0)
    wrist = np.array([rng.uniform(-0.32, 0.32) * dist * w / f * 1.4, rng.uniform(-0.22, 0.28) * dist * h / f * 1.4, dist])
    pts = handmodel.to_camera(pose, wrist, mirror=(hand == "left"))
    fore_dir = -pose.rotation[:, 1]
    if hand == "left":
        fore_dir = fore_dir * np.array([-1, 1, 1])
    # forearm reaches down and back toward the body, not straight through the hand
    fore_dir = fore_dir + np.array([0, 0.6, 0.4])
    fore_dir /= np.linalg.norm(fore_dir)
    elbow = wrist + 0.28 * fore_dir
    cuff = wrist + (0.02 if long_sleeve else 0.16) * fore_dir
    proj = lambda p: handmodel.project(np.atleast_2d(p), f, w / 2, h / 2)  # noqa: E731
    kp = proj(pts)
    if joints is not None:
        joints[:] = kp.tolist()
    px_per_m = f / np.maximum(pts[:, 2], 0.05)
    mask = np.zeros((h, w), np.uint8)

    light = _jit(rng, [1, 1, 1], 0.0) * rng.uniform(0.85, 1.1)
    skin_c = np.clip(skin * light, 0, 255)
    dark = skin_c * 0.62

    # which part shows at each pixel (painter's order, like the image): finger segments 1..15
    # (3 a finger, 1 + 3 * finger + segment), the palm 16; and where each finger's outer two
    # segments were drawn
    parts = np.zeros((h, w), np.uint8) if visibility is not None else None
    outer = [np.zeros((h, w), bool) for _ in range(5)] if visibility is not None else None

    def seg(a2, b2, width_px, color, outline=True, to_mask=True, part=0):
        a = tuple(int(round(v)) for v in a2)
        b = tuple(int(round(v)) for v in b2)
        t = max(1, int(round(width_px)))
        if outline:
            cv2.line(img, a, b, tuple(float(v) for v in dark), t + 2, cv2.LINE_AA)
        cv2.line(img, a, b, tuple(float(v) for v in color), t, cv2.LINE_AA)
        if to_mask:
            cv2.line(mask, a, b, 255, t + 2)
        if part and parts is not None:
            own = np.zeros_like(parts)
            cv2.line(own, a, b, 1, t + 2)
            cv2.circle(own, b, max(1, int(width_px / 2)), 1, -1)
            own = own > 0
            parts[own] = part
            if (part - 1) % 3:
                outer[(part - 1) // 3] |= own

    # forearm: skin part then sleeve
    wr2, cuff2, el2 = proj(wrist)[0], proj(cuff)[0], proj(elbow)[0]
    arm_w = 0.065 * f / dist
    seg(wr2, cuff2, arm_w, skin_c * 0.95, to_mask=False)
    seg(cuff2, el2, arm_w * 1.25, sleeve, outline=False, to_mask=False)
    seg(wr2, wr2 + 0.35 * (cuff2 - wr2), arm_w, skin_c * 0.95, to_mask=True)

    palm_idx = [0, 1, 2, 5, 9, 13, 17]
    palm_z = float(pts[palm_idx, 2].mean())
    normal = pose.rotation[:, 2] * (np.array([-1, 1, 1]) if hand == "left" else 1)
    facing = float(-normal[2])           # 1 = palm to the camera
    palm_c = np.clip(skin_c * (0.92 + 0.08 * facing) + (12 if facing > 0 else -8), 0, 255)
    items = []
    for i in range(5):
        chain = [1, 2, 3, 4] if i == 0 else [5 + 4 * (i - 1) + j for j in range(4)]
        wid = handmodel.THUMB_WIDTH if i == 0 else handmodel.FINGER_WIDTH[i - 1]
        for j, (a, b) in enumerate(zip(chain[:-1], chain[1:])):
            z = (pts[a, 2] + pts[b, 2]) / 2
            width = wid * (1 - 0.08 * j) / 100 * (px_per_m[a] + px_per_m[b]) / 2
            items.append((z, a, b, width, 1 + 3 * i + j))
    items.append((palm_z + 0.004, -1, -1, 0, 0))
    for z, a, b, width, part in sorted(items, key=lambda t: -t[0]):
        if a < 0:
            hull = cv2.convexHull(kp[palm_idx].astype(np.float32)).astype(np.int32)
            cv2.fillPoly(img, [hull], tuple(float(v) for v in palm_c), cv2.LINE_AA)
            cv2.polylines(img, [hull], True, tuple(float(v) for v in dark), 1, cv2.LINE_AA)
            cv2.fillPoly(mask, [hull], 255)
            if parts is not None:
                cv2.fillPoly(parts, [hull], 16)
                cv2.polylines(parts, [hull], True, 16, 1)
            continue
        shade = np.clip(skin_c * rng.uniform(0.93, 1.05), 0, 255)
        seg(kp[a], kp[b], width, shade, part=part)
        cv2.circle(img, tuple(int(round(v)) for v in kp[b]), max(1, int(width / 2)),
                   tuple(float(v) for v in shade), -1, cv2.LINE_AA)
    if parts is not None:
        finger = _FINGER_OF_PART[parts]   # the finger in sight at each pixel, -1 none
        for i in range(5):
            visibility[i] = float((finger[outer[i]] == i).sum() / max(1, outer[i].sum()))
    ys, xs = np.nonzero(mask)
    if len(xs) == 0:
        return []
    return [float(xs.min()), float(ys.min()), float(xs.max() + 1), float(ys.max() + 1)]


def photometric(img: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """Lighting (gain, colour cast, gamma, gradient), blur and sensor noise."""
    x = img.astype(np.float32) / 255.0
    h, w = img.shape[:2]
    x = x * rng.uniform(0.6, 1.3) * rng.uniform(0.9, 1.1, 3)
    gx = np.linspace(-1, 1, w)[None, :, None] * rng.uniform(-0.2, 0.2)
    gy = np.linspace(-1, 1, h)[:, None, None] * rng.uniform(-0.2, 0.2)
    x = np.clip(x * (1 + gx + gy), 0, 1) ** rng.uniform(0.75, 1.3)
    x = (x * 255).astype(np.float32)
    r = rng.random()
    if r < 0.4:
        s = rng.uniform(0.4, 1.3)
        x = cv2.GaussianBlur(x, (0, 0), s)
    elif r < 0.55:
        k = int(rng.integers(3, 7))
        ker = np.zeros((k, k), np.float32)
        ker[k // 2] = 1.0 / k
        m = cv2.getRotationMatrix2D((k / 2 - 0.5, k / 2 - 0.5), float(rng.uniform(0, 180)), 1.0)
        ker = cv2.warpAffine(ker, m, (k, k))
        x = cv2.filter2D(x, -1, ker / max(ker.sum(), 1e-6))
    x = x + rng.normal(0, rng.uniform(1, 8), x.shape).astype(np.float32)
    return np.clip(x, 0, 255).astype(np.uint8)


def render_sample(posture: str, scene: str, hand: str, rng: np.random.Generator, width: int = 320,
                  height: int = 240, min_visible: Optional[float] = MIN_VISIBLE,
                  info: Optional[dict] = None, joints: Optional[list] = None) -> tuple[np.ndarray, list[float]]:
    """One synthetic RGB frame with one hand, and its box.

    A draw is rendered again when the hand leaves the frame or is too small, and when a finger
    that defines the posture (``handmodel.defining_fingers``) shows less than ``min_visible`` of
    its outer two segments: an ILY whose pinkie is behind the palm is an L to anyone looking,
    and a Three seen edge-on shows two fingers. It is drawn again too when the image does not
    show the angle between two fingers that tells the posture from its neighbour
    (``handmodel.shows_in_image``: a Victory's V at least 10°, a TwoTogether's fingers at most
    6° apart). ``None`` keeps every draw; ``info`` gets the kept draw's ``visibility`` per
    finger; ``joints`` (a list) its 21 joints in image px."""
    src = posture if hand == "right" else vocab.mirror(posture)
    needed = handmodel.defining_fingers(src)
    while True:
        img = background(scene, width, height, rng)
        skin = np.clip(SKIN[rng.integers(len(SKIN))] + rng.uniform(-12, 12, 3), 0, 255)
        sleeve = rng.uniform(10, 240, 3)
        if rng.random() < 0.85:
            _person(img, rng, skin, rng.uniform(10, 240, 3))
        # the part buffer only where a finger is required or the caller asks
        vis = {} if (needed and min_visible is not None) or info is not None else None
        kp = joints if joints is not None else []
        box = render_hand(img, posture, hand, rng, skin, sleeve, long_sleeve=bool(rng.random() < 0.5),
                          visibility=vis, joints=kp)
        if box and box[0] > 1 and box[1] > 1 and box[2] < width - 1 and box[3] < height - 1 \
                and (box[2] - box[0]) > 12 and (box[3] - box[1]) > 12 \
                and (min_visible is None or (all(vis[i] >= min_visible for i in needed)
                                             and handmodel.shows_in_image(src, kp))):
            if info is not None:
                info["visibility"] = vis
            return photometric(img, rng), box


def generate(out: Path, per_cell: int = 50, seed: int = 0, width: int = 320, height: int = 240,
             keypoint_samples: int = 300, postures=None, log=print) -> dict:
    """Write the synthetic data set to ``out`` (see module doc); returns counts per split.

    ``postures``: render only these (a closer look at a few postures); each posture's cells draw
    from the same generators as in a full set of that seed, so its images are the same."""
    if postures is not None:
        unknown = sorted(set(postures) - set(vocab.POSTURES))
        if unknown:
            raise ValueError(f"unknown postures {unknown}: the 25 are {', '.join(vocab.POSTURES)}")
    out = Path(out)
    counts = {"train": 0, "val": 0, "test": 0}
    out.mkdir(parents=True, exist_ok=True)
    files = {s: open(out / f"{s}.jsonl", "w", encoding="utf-8") for s in counts}
    split_of = [SPLIT_OF[int(i * len(SPLIT_OF) / per_cell)] for i in range(per_cell)]
    try:
        for ci, posture in enumerate(vocab.POSTURES):
            if postures is not None and posture not in postures:
                continue
            for si, scene in enumerate(SCENES):
                for hi, hand in enumerate(HANDS):
                    rng = np.random.default_rng([seed, ci, si, hi])
                    for n in range(per_cell):
                        split = split_of[n]
                        joints: list = []
                        img, box = render_sample(posture, scene, hand, rng, width, height, joints=joints)
                        rel = f"images/{split}/{posture}_{scene}_{hand}_{n:03d}.jpg"
                        p = out / rel
                        p.parent.mkdir(parents=True, exist_ok=True)
                        cv2.imwrite(str(p), img[:, :, ::-1], [cv2.IMWRITE_JPEG_QUALITY, int(rng.integers(70, 95))])
                        files[split].write(json.dumps({"file": rel, "scene": scene, "objects": [
                            {"posture": posture, "hand": hand, "box": [round(v, 1) for v in box],
                             "keypoints": [[round(v, 1) for v in xy] for xy in joints]}]}) + "\n")
                        counts[split] += 1
            log(f"  {posture}: {sum(counts.values())} images")
    finally:
        for f in files.values():
            f.close()
    if keypoint_samples:
        from interaction.postures.train_landmarks import synthetic_keypoints

        arrays = {}
        for split, n in (("train", keypoint_samples), ("val", keypoint_samples // 3), ("test", keypoint_samples // 3)):
            _, y, kp, hands = synthetic_keypoints(split, n, seed)
            arrays[f"{split}_keypoints"] = kp.astype(np.float32)
            arrays[f"{split}_labels"] = np.array([vocab.POSTURES[i] if hd == "right" else vocab.mirror(vocab.POSTURES[i])
                                                  for i, hd in zip(y, hands)])
            arrays[f"{split}_hands"] = np.array(hands)
        np.savez_compressed(out / "keypoints.npz", **arrays)
    log(f"wrote {counts} to {out}")
    return counts
