"""The controller: goals (twist, gait, body pose, limb poses, tool states) → actuator commands.

It owns the gait phase and the filtered twist, evaluates the pure gait functions each control
step, solves the leg inverse kinematics and writes position targets to ``data.ctrl``. It knows
nothing of actions: :mod:`robotsim.executor` sets its goals.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Optional

import numpy as np

from . import gaits
from .gaits import Gait, GaitSpec, Stance, Vec3
from .model import LEG_IDS, LIMB_LEGS, HexapodDimensions, joint_names

TOOL_CTRL = {
    "clamp": {"open": 0.9, "closed": 0.0},
    "scissors": {"open": -0.7, "closed": 0.0},
    "speculum": {"extended": 0.08, "retracted": 0.0},
}
# Tool tip distance beyond the wrist joint, for reaching with an integrated limb.
TOOL_REACH = {1: 0.065, 2: 0.06}
# Joint angles (yaw, pitch, knee, wrist) of a lifted integrated limb: raised forward, tool level.
LIFTED_POSE = (0.35, 0.75, -1.35, 0.6)


@dataclass
class LimbState:
    """An integrated limb: down (walking) or lifted; when lifted, its commanded and goal joints."""

    lifted: bool = False
    joints: tuple[float, float, float, float] = LIFTED_POSE      # commanded now (ramped)
    goal: tuple[float, float, float, float] = LIFTED_POSE
    rate: float = 1.2                                            # rad/s

    def ramp(self, dt: float) -> None:
        step = self.rate * dt
        self.joints = tuple(j + float(np.clip(g - j, -step, step)) for j, g in zip(self.joints, self.goal))

    @property
    def settled(self) -> bool:
        return max(abs(g - j) for j, g in zip(self.joints, self.goal)) < 1e-4


@dataclass
class Transition:
    """Feet stepping one at a time from ``start`` to ``goal`` over ``duration`` seconds."""

    start: dict[int, Vec3]
    goal: dict[int, Vec3]
    order: tuple[int, ...]
    duration: float
    t: float = 0.0

    @property
    def done(self) -> bool:
        return self.t >= self.duration


class Controller:
    """Turns locomotion and limb goals into joint position targets, one control step at a time."""

    MAX_ACCEL = 0.4         # m/s^2
    MAX_ANG_ACCEL = 2.0     # rad/s^2
    LIFT = 0.035            # swing foot height (m)

    def __init__(self, model, dims: HexapodDimensions):
        import mujoco
        self.dims = dims
        names = joint_names()
        self._act = {n: mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, n) for n in names}
        self.gait = Gait.TRIPOD
        self.limbs = {1: LimbState(), 2: LimbState()}
        self.height = gaits.HEIGHTS["stand"]
        self.height_goal = self.height
        self.rotate = 0.0                   # body yaw relative to the feet (rad)
        self.rotate_goal = 0.0
        self.tools = {"clamp": "closed", "scissors": "closed", "speculum": "retracted"}
        self.twist_goal = np.zeros(3)
        self.twist = np.zeros(3)
        self.phase = 0.0
        self.lift = 0.0
        self.stepping_time = 0.0            # time left stepping after the twist went to zero
        self.transition: Optional[Transition] = None
        self.feet: dict[int, Vec3] = {}
        self._spec = self.spec()
        self.feet = self._gait_feet()

    # --- goals -----------------------------------------------------------------------------
    def down(self) -> tuple[int, ...]:
        return tuple(i for i in LEG_IDS if not (i in self.limbs and self.limbs[i].lifted))

    def spec(self, gait: Optional[Gait] = None, down: Optional[tuple[int, ...]] = None) -> GaitSpec:
        return gaits.gait_spec(gait or self.gait, down or self.down())

    def stance(self, down: Optional[tuple[int, ...]] = None, height: Optional[float] = None) -> Stance:
        return gaits.neutral_stance(down or self.down(), self.height if height is None else height, self.dims)

    def set_twist(self, vx: float, vy: float, wz: float) -> None:
        self.twist_goal = np.array([vx, vy, wz], dtype=float)

    @property
    def standing(self) -> bool:
        """True when the feet are still: no twist, no stepping, no transition."""
        return (not np.any(np.abs(self.twist) > 1e-4) and self.lift <= 1e-4 and self.transition is None
                and abs(self.height - self.height_goal) < 1e-4 and abs(self.rotate - self.rotate_goal) < 1e-4)

    def begin_transition(self, gait: Gait, down: tuple[int, ...], duration_per_leg: float = 0.5,
                         first: tuple[int, ...] = ()) -> None:
        """Step the feet to the neutral stance of ``gait`` on ``down`` one leg at a time, then use it.

        Feet not in ``down`` (a limb about to lift) stay where they are; ``first`` step first.
        """
        start = dict(self.feet)
        goal = self._neutral_feet(down)
        for i in start:
            goal.setdefault(i, start[i])
        order = tuple(first) + tuple(i for i in gaits.swing_order(tuple(start)) if i not in first)
        self.gait = gait
        self._spec = gaits.gait_spec(gait, down)
        movers = [i for i in order if np.linalg.norm(np.subtract(start[i], goal[i])) > 0.005]
        self.transition = Transition(start, goal, order, duration_per_leg * max(1, len(movers)))

    def _neutral_feet(self, down: tuple[int, ...]) -> dict[int, Vec3]:
        st = self.stance(down)
        return {i: (x, y, -st.height) for i, (x, y) in st.feet.items()}

    # --- one control step --------------------------------------------------------------------
    def step(self, dt: float) -> dict[int, Vec3]:
        """Advance the gait by ``dt`` and return the body-frame foot targets of the standing legs."""
        self._ramp(dt)
        for limb in self.limbs.values():
            if limb.lifted:
                limb.ramp(dt)
        if self.transition is not None:
            tr = self.transition
            tr.t += dt
            u = min(1.0, tr.t / tr.duration)
            feet = gaits.reposition_targets(tr.start, tr.goal, u, tr.order, self.LIFT)
            for i in list(feet):
                base = tr.goal[i][2] if i in tr.order else feet[i][2]
                feet[i] = (feet[i][0], feet[i][1], feet[i][2] - base - self.height)
            if tr.done:
                self.transition = None
                self.phase = 0.0
            self.feet = feet
            return feet
        moving = bool(np.any(np.abs(self.twist) > 1e-4) or np.any(np.abs(self.twist_goal) > 1e-4))
        spec = self._spec
        st = self.stance()
        period = gaits.cycle_period(spec, tuple(self.twist), st)
        if moving:
            self.stepping_time = 0.5 * period
        else:
            self.stepping_time = max(0.0, self.stepping_time - dt)
        lift_goal = self.LIFT if (moving or self.stepping_time > 0) else 0.0
        self.lift += float(np.clip(lift_goal - self.lift, -dt * self.LIFT / 0.25, dt * self.LIFT / 0.25))
        if self.lift > 1e-4 or moving or spec.sway > 0 and self.stepping_time > 0:
            self.phase = (self.phase + dt / period) % 1.0
        self.feet = self._gait_feet(period)
        return self.feet

    def _gait_feet(self, period: Optional[float] = None) -> dict[int, Vec3]:
        spec, st = self._spec, self.stance()
        period = period or gaits.cycle_period(spec, tuple(self.twist), st)
        sway_on = self.lift / self.LIFT if self.LIFT > 0 else 0.0
        feet = gaits.foot_targets(spec, self.phase, tuple(self.twist), period, st, self.lift)
        if spec.sway > 0 and sway_on < 1.0:
            shift = gaits.sway_offset(spec, self.phase, st) * (1.0 - sway_on)
            feet = {i: (x + shift[0], y + shift[1], z) for i, (x, y, z) in feet.items()}
        return feet

    def _ramp(self, dt: float) -> None:
        dv = self.twist_goal - self.twist
        lim = np.array([self.MAX_ACCEL, self.MAX_ACCEL, self.MAX_ANG_ACCEL]) * dt
        self.twist = self.twist + np.clip(dv, -lim, lim)
        self.height += float(np.clip(self.height_goal - self.height, -0.04 * dt, 0.04 * dt))
        self.rotate += float(np.clip(self.rotate_goal - self.rotate, -0.3 * dt, 0.3 * dt))

    def joint_targets(self, feet: dict[int, Vec3]) -> dict[str, float]:
        """Joint position targets for ``feet`` (body frame), the lifted limbs and the tools."""
        out: dict[str, float] = {}
        body_feet = gaits.rotate_feet(feet, self.rotate) if abs(self.rotate) > 1e-6 else feet
        for leg, target in body_feet.items():
            try:
                yaw, pitch, knee = gaits.leg_ik(leg, target, self.dims)
            except gaits.IKError:
                yaw, pitch, knee = self._clamped_ik(leg, target)
            out[f"leg{leg}_yaw"], out[f"leg{leg}_pitch"], out[f"leg{leg}_knee"] = yaw, pitch, knee
            if leg in self.limbs:
                out[f"leg{leg}_wrist"] = float(np.clip(-(pitch + knee) + 0.6, *self.dims.wrist_range))
        for leg, limb in self.limbs.items():
            if limb.lifted:
                y, p, k, w = limb.joints
                out[f"leg{leg}_yaw"], out[f"leg{leg}_pitch"], out[f"leg{leg}_knee"] = y, p, k
                out[f"leg{leg}_wrist"] = w
        for tool, state in self.tools.items():
            out[tool] = TOOL_CTRL[tool][state]
        return out

    def _clamped_ik(self, leg: int, target: Vec3) -> tuple[float, float, float]:
        """IK for the nearest reachable point towards the leg's hip (a target slightly out of reach)."""
        hx, hy = gaits.hip_position(leg, self.dims)
        t = np.array(target, dtype=float)
        hip = np.array([hx, hy, 0.0])
        for scale in np.linspace(0.98, 0.5, 25):
            try:
                return gaits.leg_ik(leg, tuple(hip + (t - hip) * scale), self.dims)
            except gaits.IKError:
                continue
        return (0.0, 0.6, -1.6)

    def apply(self, data, targets: dict[str, float]) -> None:
        """Write ``targets`` (joint name → position) into ``data.ctrl``."""
        for name, v in targets.items():
            data.ctrl[self._act[name]] = v
