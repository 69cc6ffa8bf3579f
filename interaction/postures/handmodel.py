"""A kinematic 3D hand: posture -> 21 keypoints (MediaPipe order) in camera coordinates.

The hand is built in its own frame (X toward the thumb side, Y along the fingers, Z out of the
palm), posed by the data in ``data/hand_poses.json`` with random jitter, rotated into the
camera frame (x right, y down, z away from the camera) and projected with a pinhole camera.
Only right hands are built; a left hand is the mirror image (x -> -x) of the right hand making
the mirrored posture (``vocab.mirror``), which is how the generator makes both hands.

Keypoint order (MediaPipe Hands): 0 wrist; 1-4 thumb CMC, MCP, IP, tip; 5-8 index MCP, PIP,
DIP, tip; 9-12 middle; 13-16 ring; 17-20 pinky.
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from interaction.postures import vocab

# Bone lengths (cm) of an adult hand: proximal, middle, distal phalanx; MCP positions in the palm.
FINGER_MCP = np.array([[2.4, 9.0, 0.0], [0.6, 9.4, 0.0], [-1.2, 8.9, 0.0], [-2.8, 8.0, 0.0]])
FINGER_BONES = np.array([[4.0, 2.5, 2.0], [4.5, 2.9, 2.1], [4.2, 2.7, 2.0], [3.3, 2.0, 1.9]])
FINGER_ABDUCTION = np.radians([9.0, 1.0, -8.0, -17.0])   # natural spread, + toward the thumb
THUMB_CMC = np.array([2.3, 2.3, 0.6])
THUMB_BONES = np.array([3.8, 3.0, 2.5])
# Bone directions (hand frame) per thumb state: metacarpal, proximal, distal.
THUMB_STATES = {
    "out": [(0.8, 0.55, 0.25), (0.95, 0.3, 0.05), (0.97, 0.2, 0.0)],
    "side": [(0.35, 0.92, 0.2), (0.15, 1.0, 0.15), (0.1, 1.0, 0.1)],
    "tucked": [(0.3, 0.75, 0.6), (-0.6, 0.5, 0.6), (-0.9, 0.1, 0.4)],
}
THUMB_TOUCH_METACARPAL = (0.45, 0.6, 0.55)

# Operator's directions in camera coordinates (raw frame: operator's left = image right = +x).
DIRECTIONS = {
    "up": (0.0, -1.0, 0.0), "down": (0.0, 1.0, 0.0), "left": (1.0, 0.0, 0.0),
    "right": (-1.0, 0.0, 0.0), "camera": (0.0, 0.0, -1.0), "away": (0.0, 0.0, 1.0),
}
# Thickness (cm) of each segment, used by the renderer.
FINGER_WIDTH = np.array([1.8, 1.85, 1.7, 1.5])
THUMB_WIDTH = 2.0


@lru_cache(maxsize=1)
def pose_table() -> dict:
    with open(vocab.DATA_DIR / "hand_poses.json", encoding="utf-8") as f:
        return json.load(f)


def defining_fingers(posture: str) -> list[int]:
    """The fingers (0 = thumb .. 4 = pinky) a right hand making ``posture`` must show for the
    posture to be told from its neighbours: the thumb when it sticks out, and each straight
    finger when the fingers are spread (ILY vs Rock vs Shaka vs L, Three vs Victory vs Four).
    Two straight fingers held together (TwoTogether) must both show: with one behind the other
    the hand is a 1Up. Four held together (Stop, PalmLeft) read as one flat hand even edge-on,
    so none of them is required on its own."""
    spec = {**pose_table()["defaults"], **pose_table()["poses"][posture]}
    out = [0] if spec["thumb"] == "out" else []
    straight = [k + 1 for k, shape in enumerate(spec["fingers"]) if shape == "straight"]
    if spec["spread"] > 0.2 or len(straight) == 2:
        out += straight
    return out


def shows_in_image(posture: str, joints) -> bool:
    """Whether a right hand making ``posture`` whose 21 joints project to ``joints`` (image px,
    MediaPipe's order) shows the angle between two fingers that tells the posture from its
    neighbour (the pose's ``in_image``; True for a pose without one). The angle is the image's,
    not the hand's: a Victory turned edge-on to the camera shows two fingers nearly together
    and is a TwoTogether to anyone looking, and a TwoTogether whose fingers part a little,
    seen foreshortened, shows a narrow V. Each class keeps its own side of a margin."""
    rule = {**pose_table()["defaults"], **pose_table()["poses"][posture]}.get("in_image")
    if not rule:
        return True
    j = np.asarray(joints, dtype=float)
    a, b = (j[4 * f + 4] - j[4 * f + 1] for f in rule["fingers"])     # knuckle (MCP) to tip
    cos = float(np.dot(a, b) / max(np.linalg.norm(a) * np.linalg.norm(b), 1e-9))
    deg = float(np.degrees(np.arccos(np.clip(cos, -1.0, 1.0))))
    return rule.get("min_deg", 0.0) <= deg <= rule.get("max_deg", 180.0)


def _unit(v) -> np.ndarray:
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)


def _rot(axis, angle: float) -> np.ndarray:
    """Rotation matrix about ``axis`` by ``angle`` radians (Rodrigues)."""
    k = _unit(axis)
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(angle) * kx + (1 - np.cos(angle)) * kx @ kx


def _two_bone(base: np.ndarray, target: np.ndarray, l1: float, l2: float, pole: np.ndarray) -> np.ndarray:
    """Middle joint of a two-bone chain from ``base`` reaching ``target``, bending toward ``pole``."""
    d = target - base
    dist = float(np.clip(np.linalg.norm(d), abs(l1 - l2) + 1e-3, l1 + l2 - 1e-3))
    u = _unit(d)
    w = pole - u * float(pole @ u)
    w = _unit(w) if np.linalg.norm(w) > 1e-6 else _unit(np.cross(u, [0, 0, 1.0]))
    cos_a = (l1 * l1 + dist * dist - l2 * l2) / (2 * l1 * dist)
    a = np.arccos(np.clip(cos_a, -1, 1))
    return base + l1 * (u * np.cos(a) + w * np.sin(a))


@dataclass
class HandPose:
    """One posed right hand: ``local`` 21x3 keypoints in the hand frame (cm), ``rotation`` hand->camera."""
    posture: str
    local: np.ndarray
    rotation: np.ndarray


def _jitter(rng: np.random.Generator, lo_hi, scale: float = 1.0) -> float:
    lo, hi = lo_hi
    return float(rng.uniform(lo, hi)) * scale


def pose_hand(posture: str, rng: np.random.Generator, jitter: float = 1.0, view: float = 1.0) -> HandPose:
    """Pose a right hand for ``posture`` with random anatomy, joint and orientation jitter
    (``jitter`` scales it; 0 gives the canonical pose); ``view`` further scales the out-of-plane
    ranges alone (yaw and pitch), for hands turned further from the camera than the poses say."""
    table = pose_table()
    spec = {**table["defaults"], **table["poses"][posture]}
    shapes = table["shapes"]
    size = 1.0 + jitter * rng.uniform(-0.12, 0.12)
    pts = np.zeros((21, 3))
    spread = spec["spread"] + jitter * rng.uniform(-0.15, 0.15)
    z_axis = np.array([0.0, 0.0, 1.0])
    for i, shape in enumerate(spec["fingers"]):
        flex = np.radians(np.array(shapes[shape] if isinstance(shape, str) else shape, dtype=float))
        straight = isinstance(shape, str) and shape == "straight"
        flex = flex + np.radians(jitter * (rng.uniform(-8, 4, 3) if straight else rng.uniform(-12, 12, 3)))
        a = FINGER_ABDUCTION[i] * spread + jitter * np.radians(rng.uniform(-2, 2))
        if spread <= 0.2 and not straight:
            a = FINGER_ABDUCTION[i] * max(spread, 0.0)
        d0 = np.array([np.sin(a), np.cos(a), 0.0])
        axis = np.cross(d0, z_axis)
        p = FINGER_MCP[i] * (1 + jitter * rng.uniform(-0.04, 0.04, 3) * [1, 1, 0])
        pts[5 + 4 * i] = p
        bones = FINGER_BONES[i] * (1 + jitter * rng.uniform(-0.06, 0.06, 3))
        cum = 0.0
        for j in range(3):
            cum += flex[j]
            p = p + bones[j] * (_rot(axis, cum) @ d0)
            pts[6 + 4 * i + j] = p
    pts[1] = THUMB_CMC
    tb = THUMB_BONES * (1 + jitter * rng.uniform(-0.06, 0.06, 3))
    thumb = spec["thumb"]
    if thumb in THUMB_STATES:
        p = THUMB_CMC.copy()
        for j, d in enumerate(THUMB_STATES[thumb]):
            dv = _unit(np.asarray(d) + jitter * rng.uniform(-0.12, 0.12, 3))
            if thumb == "out" and spread > 1.2:
                dv = _unit(dv + np.array([0.35, -0.1, -0.1]))
            p = p + tb[j] * dv
            pts[2 + j] = p
    else:
        target = pts[8].copy() if thumb == "touch_index" else pts[[8, 12, 16, 20]].mean(axis=0)
        target = target + jitter * rng.uniform(-0.3, 0.3, 3) + np.array([0.3, 0.0, 0.4])
        pts[2] = THUMB_CMC + tb[0] * _unit(np.asarray(THUMB_TOUCH_METACARPAL) + jitter * rng.uniform(-0.08, 0.08, 3))
        pts[3] = _two_bone(pts[2], target, tb[1], tb[2], np.array([1.0, 0.0, -0.4]))
        pts[4] = pts[3] + tb[2] * _unit(target - pts[3])
    pts *= size

    fingers_dir = _unit(DIRECTIONS[spec["fingers_dir"]])
    palm = _unit(DIRECTIONS[spec["palm"]])
    x_axis = np.cross(fingers_dir, palm)
    r0 = np.stack([x_axis, fingers_dir, palm], axis=1)
    roll = np.radians(_jitter(rng, spec["roll"], jitter))
    yaw = np.radians(_jitter(rng, spec["yaw"], jitter * view))
    pitch = np.radians(_jitter(rng, spec["pitch"], jitter * view))
    inplane = np.radians(_jitter(rng, spec["inplane"], jitter))
    r = (_rot([0, 0, 1], inplane) @ _rot([1, 0, 0], pitch) @ _rot([0, 1, 0], yaw)
         @ _rot(fingers_dir, roll) @ r0)
    return HandPose(posture, pts, r)


def to_camera(pose: HandPose, wrist_cam: np.ndarray, mirror: bool = False) -> np.ndarray:
    """21x3 camera-frame points (metres) of the posed hand with its wrist at ``wrist_cam``;
    ``mirror`` reflects x (a left hand)."""
    pts = (pose.rotation @ (pose.local / 100.0).T).T + np.asarray(wrist_cam)
    if mirror:
        pts[:, 0] = 2 * wrist_cam[0] - pts[:, 0]
    return pts


def project(points: np.ndarray, f: float, cx: float, cy: float) -> np.ndarray:
    """Pinhole projection of Nx3 camera points to Nx2 pixels."""
    z = np.maximum(points[:, 2], 1e-3)
    return np.stack([cx + f * points[:, 0] / z, cy + f * points[:, 1] / z], axis=1)


def sample_keypoints(posture: str, hand: str, rng: np.random.Generator, width: int = 640,
                     height: int = 480, noise: float = 0.025, view: float = 1.0) -> np.ndarray:
    """21x2 image keypoints (pixels) of ``hand`` ("left"/"right") making ``posture`` at a random
    distance and position, with MediaPipe-like landmark noise (``noise`` x hand size); ``view``
    scales the out-of-plane rotation ranges (``pose_hand``)."""
    src = posture if hand == "right" else vocab.mirror(posture)
    pose = pose_hand(src, rng, view=view)
    dist = rng.uniform(0.3, 1.3)
    f = width * rng.uniform(0.8, 1.1)
    wrist = np.array([rng.uniform(-0.25, 0.25) * dist, rng.uniform(-0.1, 0.25) * dist, dist])
    pts3 = to_camera(pose, wrist, mirror=(hand == "left"))
    kp = project(pts3, f, width / 2, height / 2)
    span = np.ptp(kp, axis=0).max()
    return kp + rng.normal(0, noise * span, kp.shape)
