"""Gaits as pure functions (phase → foot targets) and the leg inverse kinematics.

A gait is a :class:`GaitSpec`: which legs walk, the order in which groups of legs swing, and
how much of each slot the body spends swaying its centre of mass over the next support polygon
before the swing (only the four-legged crawl needs that). :func:`foot_targets` maps a cycle phase
in [0, 1), a body twist and the stance to foot positions in the body frame (x forward, y left,
z up, origin at the hip plane's centre). Everything here is a function of its arguments: the
controller keeps the phase and the filtered twist.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum
from functools import lru_cache
from types import MappingProxyType
from typing import Iterable, Mapping, Optional

import numpy as np

from .model import HIP_ANGLE_DEG, LEG_IDS, LIMB_LEGS, HexapodDimensions

Vec3 = tuple[float, float, float]


class Gait(str, Enum):
    """The gaits the controller runs; values are the names used in commands and telemetry."""

    TRIPOD = "3+3"
    TETRAPOD = "2+4"
    WAVE = "1+5"
    CRAWL = "crawl"


@dataclass(frozen=True)
class GaitSpec:
    """One gait on a given set of legs: ``sequence`` lists the leg groups in swing order."""

    gait: Gait
    legs: tuple[int, ...]
    sequence: tuple[tuple[int, ...], ...]
    sway: float = 0.0               # fraction of each slot spent shifting the body, feet down
    sway_margin: float = 0.0        # how far inside each support triangle the sway puts the COM (m)
    stride: float = 0.08            # nominal stride of the fastest foot (m)
    t_min: float = 0.6              # shortest cycle period (s)

    @property
    def duty(self) -> float:
        """Stance fraction of each leg over one cycle."""
        return 1.0 - (1.0 - self.sway) / len(self.sequence)

    def slot_of(self, leg: int) -> int:
        for k, group in enumerate(self.sequence):
            if leg in group:
                return k
        raise KeyError(leg)


class GaitError(ValueError):
    """A gait that cannot run with the legs that are down (e.g. a tripod with a limb lifted)."""


@dataclass(frozen=True)
class Stance:
    """Neutral foot positions (body frame xy, metres) of the legs that stand, and the body height."""

    feet: Mapping[int, tuple[float, float]]
    height: float
    com: tuple[float, float] = (0.0, 0.0)      # centre of mass (body frame xy) the sway aims with


def legs_down(lifted: Iterable[str]) -> tuple[int, ...]:
    """Legs that stand, given the names of the lifted integrated limbs."""
    up = {LIMB_LEGS[name] for name in lifted}
    return tuple(i for i in LEG_IDS if i not in up)


def gait_spec(gait: Gait | str, down: tuple[int, ...]) -> GaitSpec:
    """The spec of ``gait`` on the legs ``down``; raises :class:`GaitError` where it is unstable.

    Six legs run any gait; five legs (one integrated limb lifted) only the wave; four legs (both
    lifted) only the crawl, which ``"1+5"`` also names then.
    """
    gait = Gait(gait)
    n = len(down)
    if n == 6:
        if gait is Gait.TRIPOD:
            return GaitSpec(gait, down, ((1, 3, 5), (2, 4, 6)))
        if gait is Gait.TETRAPOD:
            return GaitSpec(gait, down, ((4, 6), (1, 3), (2, 5)))
        if gait is Gait.WAVE:
            return GaitSpec(gait, down, ((4,), (3,), (2,), (5,), (6,), (1,)))
        raise GaitError("the crawl is for four legs; with six legs use 3+3, 2+4 or 1+5")
    if n == 5:
        if gait is not Gait.WAVE:
            raise GaitError(f"gait {gait.value} is not statically stable on five legs; only 1+5 (wave) is")
        # The right-limb-up stance mirrors the left-limb-up one, and so does its swing order.
        order = (4, 3, 2, 5, 6) if 1 not in down else (5, 6, 1, 4, 3)
        # Shorter strides than on six legs: the pentagon of feet leaves less margin.
        return GaitSpec(gait, down, tuple((i,) for i in order), stride=0.05)
    if n == 4:
        if gait not in (Gait.WAVE, Gait.CRAWL):
            raise GaitError(f"gait {gait.value} is not statically stable on four legs; only the crawl is")
        return GaitSpec(Gait.CRAWL, down, ((5,), (6,), (4,), (3,)), sway=0.5, sway_margin=0.045,
                        stride=0.04, t_min=2.5)
    raise GaitError(f"cannot walk on {n} legs")


# Neutral hip yaw (radians) and reach (metres beyond the coxa, horizontally) for each stance:
# with fewer legs the remaining ones spread so that every support polygon left when one leg
# swings still holds the centre of mass.
_NEUTRAL_YAW = {
    6: {1: 0.17, 2: -0.17, 3: 0.0, 4: 0.17, 5: -0.17, 6: 0.0},
    5: {2: 0.8, 3: 0.525, 4: 0.1, 5: -0.4, 6: -0.7},
}
# On four legs the feet stand as a rectangle centred a little ahead of the body centre, where
# the centre of mass is with both limbs raised forward, so that the crawl's sway stays small.
_NEUTRAL_FEET_4 = {3: (0.145, -0.25), 4: (-0.1, -0.25), 5: (-0.1, 0.25), 6: (0.145, 0.25)}
_NEUTRAL_YAW_5_RIGHT_UP = {1: -0.8, 6: -0.525, 5: -0.1, 4: 0.4, 3: 0.7}
NEUTRAL_REACH = {6: 0.105, 5: 0.105}
HEIGHTS = {"stand": 0.11, "hunker": 0.07}


@lru_cache(maxsize=64)
def hip_position(leg: int, dims: HexapodDimensions) -> tuple[float, float]:
    """Hip (yaw axis) position of ``leg`` in the body frame."""
    a = math.radians(HIP_ANGLE_DEG[leg])
    return dims.body_radius * math.cos(a), dims.body_radius * math.sin(a)


def neutral_stance(down: tuple[int, ...], height: float, dims: HexapodDimensions,
                   com: tuple[float, float] = (0.0, 0.0)) -> Stance:
    """The neutral feet of the legs ``down`` at body ``height`` (hip plane above the foot centres)."""
    return Stance(_neutral_feet(tuple(down), dims), height, (float(com[0]), float(com[1])))


@lru_cache(maxsize=64)
def _neutral_feet(down: tuple[int, ...], dims: HexapodDimensions) -> Mapping[int, tuple[float, float]]:
    if len(down) == 4:
        return MappingProxyType(dict(_NEUTRAL_FEET_4))
    if len(down) == 5 and 2 not in down:
        yaw = _NEUTRAL_YAW_5_RIGHT_UP
    else:
        yaw = _NEUTRAL_YAW[len(down)]
    feet = {}
    for i in down:
        hx, hy = hip_position(i, dims)
        a = math.radians(HIP_ANGLE_DEG[i]) + yaw[i]
        r = dims.coxa_length + NEUTRAL_REACH[len(down)]
        feet[i] = (hx + r * math.cos(a), hy + r * math.sin(a))
    return MappingProxyType(feet)


def stance_displacement(p: tuple[float, float], twist: Vec3, duration: float) -> np.ndarray:
    """How far the body moves over a foot at ``p`` during ``duration`` at ``twist`` (vx, vy, wz)."""
    vx, vy, wz = twist
    return np.array([vx - wz * p[1], vy + wz * p[0]]) * duration


def cycle_period(spec: GaitSpec, twist: Vec3, stance: Stance, t_max: float = 4.0) -> float:
    """Cycle period (s) that keeps the stride of the fastest-moving foot near ``spec.stride`` metres."""
    stride, t_min = spec.stride, spec.t_min
    t_max = max(t_max, t_min)
    vx, vy, wz = twist
    fastest = max(math.hypot(vx - wz * p[1], vy + wz * p[0]) for p in stance.feet.values())
    if fastest < 1e-6:
        return t_max
    return float(min(t_max, max(t_min, stride / (fastest * spec.duty))))


def _smooth(u: float) -> float:
    u = min(1.0, max(0.0, u))
    return u * u * (3.0 - 2.0 * u)


def leg_phase(spec: GaitSpec, leg: int, phase: float) -> tuple[bool, float]:
    """(in_swing, progress in [0, 1]) of ``leg`` at cycle ``phase``."""
    n = len(spec.sequence)
    k = spec.slot_of(leg)
    start = (k + spec.sway) / n
    swing_len = (1.0 - spec.sway) / n
    rel = (phase - start) % 1.0
    if rel < swing_len:
        return True, rel / swing_len
    return False, (rel - swing_len) / (1.0 - swing_len)


def sway_offset(spec: GaitSpec, phase: float, stance: Stance) -> np.ndarray:
    """Body shift (body frame xy) at ``phase``: the COM moved inside each coming support triangle.

    Before each swing the body eases over so that the centre of mass lies ``spec.sway_margin``
    inside the polygon of the feet that stay down (the smallest move that does it).
    """
    if spec.sway <= 0.0:
        return np.zeros(2)
    n = len(spec.sequence)
    slot = int(math.floor((phase % 1.0) * n)) % n
    u = (phase % 1.0) * n - math.floor((phase % 1.0) * n)
    com = np.array(stance.com)

    def target(k: int) -> np.ndarray:
        support = [np.array(stance.feet[i]) for i in spec.legs if i not in spec.sequence[k % n]]
        centre = np.mean(support, axis=0)
        support.sort(key=lambda p: math.atan2(p[1] - centre[1], p[0] - centre[0]))
        shift = np.zeros(2)
        for _ in range(3):
            worst, normal = math.inf, None
            for a, b in zip(support, support[1:] + support[:1]):
                e = b - a
                nrm = np.array([-e[1], e[0]]) / np.linalg.norm(e)
                d = float((com + shift - a) @ nrm)
                if d < worst:
                    worst, normal = d, nrm
            if worst >= spec.sway_margin - 1e-9:
                break
            shift = shift + (spec.sway_margin - worst) * normal
        return shift

    a, b = target(slot - 1), target(slot)
    return a + (b - a) * _smooth(u / spec.sway)


def foot_targets(spec: GaitSpec, phase: float, twist: Vec3, period: float, stance: Stance,
                 lift: float = 0.035) -> dict[int, Vec3]:
    """Foot targets (body frame) of the walking legs at ``phase`` of a cycle of ``period`` seconds.

    In stance a foot moves back linearly by the body's displacement over the stance time; in
    swing it travels forward along a smooth arc of height ``lift``. With a zero twist and
    ``lift=0`` every foot rests on its neutral point (a stand).
    """
    shift = sway_offset(spec, phase, stance)
    out: dict[int, Vec3] = {}
    for leg in spec.legs:
        p0 = np.array(stance.feet[leg])
        disp = stance_displacement(stance.feet[leg], twist, period * spec.duty)
        swing, s = leg_phase(spec, leg, phase)
        if swing:
            e = s - math.sin(2 * math.pi * s) / (2 * math.pi)
            xy = p0 - disp / 2 + disp * e
            z = -stance.height + lift * (1 - math.cos(2 * math.pi * s)) / 2
        else:
            xy = p0 + disp / 2 - disp * s
            z = -stance.height
        xy = xy - shift
        out[leg] = (float(xy[0]), float(xy[1]), float(z))
    return out


def rotate_feet(feet: Mapping[int, Vec3], angle: float) -> dict[int, Vec3]:
    """Feet targets seen from a body turned by ``angle`` (rad, about z) over them."""
    c, s = math.cos(-angle), math.sin(-angle)
    return {i: (c * x - s * y, s * x + c * y, z) for i, (x, y, z) in feet.items()}


def reposition_targets(start: Mapping[int, Vec3], goal: Mapping[int, Vec3], u: float,
                       order: tuple[int, ...], lift: float = 0.035) -> dict[int, Vec3]:
    """Step the feet from ``start`` to ``goal`` one leg at a time in ``order``; ``u`` in [0, 1].

    Legs whose start and goal are within 5 mm do not step. Used for smooth gait changes and for
    respreading the feet before a limb lifts, so at most one foot is ever in the air.
    """
    movers = [i for i in order if np.linalg.norm(np.subtract(start[i], goal[i])) > 0.005]
    out = {i: tuple(goal[i]) if i not in movers else tuple(start[i]) for i in start}
    if not movers:
        return {i: tuple(goal[i]) for i in start}
    n = len(movers)
    for k, i in enumerate(movers):
        s = u * n - k
        if s >= 1.0:
            out[i] = tuple(goal[i])
        elif s > 0.0:
            a, b = np.array(start[i]), np.array(goal[i])
            e = _smooth(s)
            p = a + (b - a) * e
            p[2] += lift * math.sin(math.pi * s)
            out[i] = (float(p[0]), float(p[1]), float(p[2]))
    return out


# The steepest a standing tibia may point: just past vertical, never folded back under the hip.
MAX_TIBIA_TUCK = math.radians(105)


class IKError(ValueError):
    """A foot or tool target outside the leg's workspace or joint ranges."""


def leg_ik(leg: int, target: Vec3, dims: HexapodDimensions, tool: float = 0.0) -> tuple[float, ...]:
    """Joint angles (yaw, pitch, knee) that put the foot of ``leg`` at ``target`` (body frame).

    With ``tool`` > 0 the target is the tool tip of an integrated limb, ``tool`` metres beyond
    the wrist, and a fourth angle (wrist) is returned: the tool is held level where it can be,
    else tilted as little as it takes. Raises :class:`IKError`.
    """
    if tool <= 0.0:
        return _leg_ik(leg, target, dims, 0.0, 0.0)
    error: Optional[IKError] = None
    for tilt in (0.0, -0.3, 0.3, -0.6, 0.6, -0.9, 0.9, -1.2, 1.2, -1.5, 1.5, 1.8, 2.1):
        try:
            return _leg_ik(leg, target, dims, tool, tilt)
        except IKError as e:
            error = error or e
    raise error


def _leg_ik(leg: int, target: Vec3, dims: HexapodDimensions, tool: float, tilt: float) -> tuple[float, ...]:
    hx, hy = hip_position(leg, dims)
    dx, dy, dz = target[0] - hx, target[1] - hy, target[2]
    a_abs = math.atan2(dy, dx)
    if tool > 0.0:
        dx -= tool * math.cos(tilt) * math.cos(a_abs)
        dy -= tool * math.cos(tilt) * math.sin(a_abs)
        dz -= tool * math.sin(tilt)
    yaw = _wrap(a_abs - math.radians(HIP_ANGLE_DEG[leg]))
    r = math.hypot(dx, dy) - dims.coxa_length
    l1, l2 = dims.femur_length, dims.tibia_length
    dist2 = r * r + dz * dz
    c = (dist2 - l1 * l1 - l2 * l2) / (2 * l1 * l2)
    if c > 1.0 or c < -1.0:
        raise IKError(f"leg {leg}: target {tuple(round(float(v), 3) for v in target)} is out of reach")
    knee = -math.acos(c)
    pitch = math.atan2(dz, r) - math.atan2(l2 * math.sin(knee), l1 + l2 * math.cos(knee))
    angles = [yaw, pitch, knee]
    ranges = [dims.yaw_range, dims.pitch_range, dims.knee_range]
    if tool <= 0.0 and pitch + knee < -MAX_TIBIA_TUCK:
        # A tibia folded in under the hip cannot carry the body.
        raise IKError(f"leg {leg}: target {tuple(round(float(v), 3) for v in target)} is tucked under the hip")
    if tool > 0.0:
        angles.append(tilt - (pitch + knee))
        ranges.append(dims.wrist_range)
    for name, v, (lo, hi) in zip(("yaw", "pitch", "knee", "wrist"), angles, ranges):
        if not lo - 1e-6 <= v <= hi + 1e-6:
            raise IKError(f"leg {leg}: {name} {v:.2f} rad is outside its range [{lo}, {hi}]")
    return tuple(angles)


def leg_fk(leg: int, angles: tuple[float, float, float], dims: HexapodDimensions) -> Vec3:
    """Foot position (body frame) of ``leg`` at joint ``angles`` (yaw, pitch, knee)."""
    yaw, pitch, knee = angles[:3]
    hx, hy = hip_position(leg, dims)
    a = math.radians(HIP_ANGLE_DEG[leg]) + yaw
    r = dims.coxa_length + dims.femur_length * math.cos(pitch) + dims.tibia_length * math.cos(pitch + knee)
    z = dims.femur_length * math.sin(pitch) + dims.tibia_length * math.sin(pitch + knee)
    return (hx + r * math.cos(a), hy + r * math.sin(a), z)


def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


def swing_order(down: tuple[int, ...]) -> tuple[int, ...]:
    """A safe one-at-a-time stepping order for repositioning (rear to front, alternating sides)."""
    return tuple(i for i in (4, 6, 3, 5, 2, 1) if i in down)


def gait_names() -> tuple[str, ...]:
    return tuple(g.value for g in Gait)


def parse_gait(name: Optional[str]) -> Optional[Gait]:
    """The :class:`Gait` called ``name`` (None stays None); raises :class:`GaitError` if unknown."""
    if name is None:
        return None
    try:
        return Gait(str(name))
    except ValueError:
        raise GaitError(f"unknown gait {name!r}; known: {', '.join(gait_names())}") from None
