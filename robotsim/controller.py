"""The controller: goals (twist, gait, body pose, limb poses, tool states) → actuator commands.

It owns the gait phase and the filtered twist, evaluates the pure gait functions each control
step, solves the leg inverse kinematics and writes position targets to ``data.ctrl``. It knows
nothing of actions: :mod:`robotsim.executor` sets its goals.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable, Optional

import numpy as np

from . import gaits
from .gaits import Gait, GaitSpec, Stance, Vec3
from .model import LEG_IDS, HexapodDimensions, joint_names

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
    lift: Optional[int] = None      # the limb to lift when the feet have spread

    @property
    def done(self) -> bool:
        return self.t >= self.duration


class Controller:
    """Turns locomotion and limb goals into joint position targets, one control step at a time."""

    MAX_ACCEL = 0.4         # m/s^2
    MAX_ANG_ACCEL = 2.0     # rad/s^2
    LIFT = 0.035            # swing foot height (m)
    LIFT_DT = 0.01          # a transition with no foot to move still takes one control step
    SWAY_RAMP_S = 1.0       # time to ease the body into (or out of) a swaying gait
    SWING_MARGIN = 0.012    # measured margin (m) a swaying gait needs before it lifts a leg
    HALT_DROP_S = 0.15      # time for a foot in the air to come down on a halt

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
        self.sway_on = 0.0                  # how far a swaying gait's body shift is eased in
        self.body_shift = (0.0, 0.0)        # the sway's body offset over the feet now (body frame)
        self.stepping_time = 0.0            # time left stepping after the twist went to zero
        self.transition: Optional[Transition] = None
        self.halted = False                 # stopped where the feet are (after a stop)
        self.com_xy = (0.0, 0.0)            # measured centre of mass, body frame (set each step)
        # Measured static margin over the given standing legs (set by whoever owns the physics).
        self.support_margin: Optional[Callable[[tuple[int, ...]], float]] = None
        self.feet: dict[int, Vec3] = {}
        self._spec_key: Optional[tuple] = None
        self._spec_cache: Optional[GaitSpec] = None
        self.feet = self._gait_feet()

    # --- goals -----------------------------------------------------------------------------
    def down(self) -> tuple[int, ...]:
        return tuple(i for i in LEG_IDS if not (i in self.limbs and self.limbs[i].lifted))

    @property
    def _spec(self) -> GaitSpec:
        """The running gait on the legs down now; falls back to the wave where the gait cannot run."""
        key = (self.gait, self.down())
        if key != self._spec_key:
            try:
                spec = gaits.gait_spec(*key)
            except gaits.GaitError:
                self.gait = Gait.WAVE
                spec = gaits.gait_spec(Gait.WAVE, key[1])
                self.gait = spec.gait
            self._spec_key, self._spec_cache = (self.gait, key[1]), spec
        return self._spec_cache

    def stance(self, down: Optional[tuple[int, ...]] = None, height: Optional[float] = None) -> Stance:
        return gaits.neutral_stance(down or self.down(), self.height if height is None else height, self.dims,
                                    self.com_xy)

    def set_twist(self, vx: float, vy: float, wz: float) -> None:
        self.twist_goal = np.array([vx, vy, wz], dtype=float)

    @property
    def standing(self) -> bool:
        """True when the feet are still: no twist, no stepping, no transition."""
        if self.halted:
            return all(abs(z + self.height) < 1e-4 for _, _, z in self.feet.values()) and \
                abs(self.height - self.height_goal) < 1e-4 and abs(self.rotate - self.rotate_goal) < 1e-4
        return (not np.any(np.abs(self.twist) > 1e-4) and self.lift <= 1e-4 and self.transition is None
                and self.sway_on <= 0.0
                and abs(self.height - self.height_goal) < 1e-4 and abs(self.rotate - self.rotate_goal) < 1e-4)

    def halt(self) -> None:
        """Stop now: every foot stays where it is and any foot in the air comes straight down.

        The body stops within a control step; the next motion first steps the feet back to the
        neutral stance (see :meth:`begin_transition`).
        """
        self.halted = True
        self.transition = None
        self.twist = np.zeros(3)
        self.twist_goal = np.zeros(3)
        self.lift = 0.0
        self.stepping_time = 0.0
        self.sway_on = 0.0
        self.body_shift = (0.0, 0.0)

    def begin_transition(self, gait: Gait, down: tuple[int, ...], duration_per_leg: float = 0.5,
                         first: tuple[int, ...] = (), lift: Optional[int] = None) -> None:
        """Step the feet to the neutral stance of ``gait`` on ``down`` one leg at a time, then use it.

        Feet not in ``down`` stay where they are; ``first`` step first. With ``lift`` (an integrated
        limb's leg, not in ``down``) that limb is lifted when the others have spread, so a stop in
        between still ends on a stance that matches the legs down.
        """
        self.halted = False
        start = dict(self.feet)
        goal = self._neutral_feet(down)
        for i in start:
            goal.setdefault(i, start[i])
        order = tuple(first) + tuple(i for i in gaits.swing_order(tuple(start)) if i not in first)
        self.gait = gait
        movers = [i for i in order if np.linalg.norm(np.subtract(start[i], goal[i])) > 0.005]
        self.transition = Transition(start, goal, order, duration_per_leg * len(movers) or self.LIFT_DT, lift=lift)

    def _lift_limb(self, leg: int) -> None:
        """Hand ``leg`` from the gait to the limb controller, starting from where its foot stands."""
        limb = self.limbs[leg]
        foot = self.feet.get(leg)
        try:
            y, p, k = gaits.leg_ik(leg, foot, self.dims) if foot is not None else LIFTED_POSE[:3]
        except gaits.IKError:
            y, p, k = LIFTED_POSE[:3]
        limb.joints = (y, p, k, float(np.clip(-(p + k) + 0.6, *self.dims.wrist_range)))
        limb.goal = LIFTED_POSE
        limb.lifted = True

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
        if self.halted and np.any(np.abs(self.twist_goal) > 1e-4):
            self.begin_transition(self.gait, self.down())
        if self.halted:
            drop = dt * self.LIFT / self.HALT_DROP_S
            self.feet = {i: (x, y, max(-self.height, min(z - drop, -self.height + self.LIFT * 1.5))
                             if z > -self.height else -self.height) for i, (x, y, z) in self.feet.items()}
            return self.feet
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
                if tr.lift is not None:
                    self._lift_limb(tr.lift)
                    feet.pop(tr.lift, None)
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
        stepping = moving or self.stepping_time > 0
        if spec.sway > 0:
            # A swaying gait first eases the body over its first support triangle, feet still,
            # and eases it back only once the feet are down again.
            if stepping or self.lift > 1e-4:
                self.sway_on = min(1.0, self.sway_on + dt / self.SWAY_RAMP_S)
            else:
                self.sway_on = max(0.0, self.sway_on - dt / self.SWAY_RAMP_S)
            if self.sway_on < 1.0:
                self.twist = np.zeros(3)
                stepping = False
        else:
            self.sway_on = 0.0
        lift_goal = self.LIFT if stepping else 0.0
        self.lift += float(np.clip(lift_goal - self.lift, -dt * self.LIFT / 0.25, dt * self.LIFT / 0.25))
        if (self.lift > 1e-4 or stepping) and not self._hold_swing(spec, dt / period):
            self.phase = (self.phase + dt / period) % 1.0
        self.feet = self._gait_feet(period)
        return self.feet

    def _hold_swing(self, spec: GaitSpec, dphase: float) -> bool:
        """True to hold a swaying gait's phase before a leg lifts, until the measured COM is over the
        feet that stay down (the sway is open loop; the body may lag it)."""
        if spec.sway <= 0.0 or self.support_margin is None:
            return False
        n = len(spec.sequence)
        k = int(math.floor(self.phase * n)) % n
        u = self.phase * n - math.floor(self.phase * n)
        if not u < spec.sway <= u + dphase * n:
            return False
        staying = tuple(i for i in spec.legs if i not in spec.sequence[k])
        return self.support_margin(staying) < self.SWING_MARGIN

    def _gait_feet(self, period: Optional[float] = None) -> dict[int, Vec3]:
        spec, st = self._spec, self.stance()
        period = period or gaits.cycle_period(spec, tuple(self.twist), st)
        feet = gaits.foot_targets(spec, self.phase, tuple(self.twist), period, st, self.lift)
        self.body_shift = (0.0, 0.0)
        if spec.sway > 0:
            eased = gaits._smooth(self.sway_on)
            shift = gaits.sway_offset(spec, self.phase, st)
            if eased < 1.0:
                back = shift * (1.0 - eased)
                feet = {i: (x + back[0], y + back[1], z) for i, (x, y, z) in feet.items()}
            self.body_shift = (float(shift[0] * eased), float(shift[1] * eased))
        return feet

    def _ramp(self, dt: float) -> None:
        dv = self.twist_goal - self.twist
        lim = np.array([self.MAX_ACCEL, self.MAX_ACCEL, self.MAX_ANG_ACCEL]) * dt
        self.twist = self.twist + np.clip(dv, -lim, lim)
        self.height += min(0.04 * dt, max(-0.04 * dt, self.height_goal - self.height))
        self.rotate += min(0.3 * dt, max(-0.3 * dt, self.rotate_goal - self.rotate))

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
                lo, hi = self.dims.wrist_range
                out[f"leg{leg}_wrist"] = min(hi, max(lo, 0.6 - (pitch + knee)))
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
