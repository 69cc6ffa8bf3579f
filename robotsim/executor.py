"""The action executor: spec/robot.md actions → controller goals, run by physics, with results.

:class:`Robot` owns the MuJoCo model and data. :meth:`Robot.execute` runs one action in the
calling thread (physics paced to ``realtime_factor`` × real time), reports progress and returns
measured results; :meth:`Robot.stop` and :meth:`Robot.telemetry` are safe from other threads.
"""
from __future__ import annotations

import logging
import math
import threading
import time
from typing import Any, Callable, Optional

import numpy as np

from . import gaits, stability
from .controller import LIFTED_POSE, TOOL_CTRL, TOOL_REACH, Controller
from .gaits import Gait, GaitError, IKError
from .model import LEG_IDS, LIMB_LEGS, HexapodDimensions, WorldScene, build_mjcf, joint_names
from .world import load_world

log = logging.getLogger(__name__)

ACTION_TYPES = ("walk", "turn", "set_gait", "body_height", "body_rotate", "limb_lift", "limb_lower",
                "limb_reach", "tool", "observe", "follow_path", "wait", "stop")
SPEED_LIMITS_MM_S = (0.0, 200.0)
DEFAULT_SPEED_MM_S = 60.0
MAX_BODY_ROTATE_DEG = 15.0
TURN_RATE = {Gait.TRIPOD: 0.45, Gait.TETRAPOD: 0.4, Gait.WAVE: 0.35, Gait.CRAWL: 0.15}
# The fastest each stance walks: beyond it the swing legs cannot keep up (mm/s).
MAX_SPEED_BY_LEGS = {6: 200.0, 5: 100.0, 4: 40.0}
PROGRESS_PERIOD_S = 0.25


class ActionRefused(Exception):
    """An action the robot will not start; ``reason`` says why (unstable, limits, unknown, params)."""

    def __init__(self, reason: str):
        super().__init__(reason)
        self.reason = reason


class _Stopped(Exception):
    """Raised inside an action loop when stop() or the cancel event asks it to end."""


def _num(action: dict, key: str, default: Any = None, *, required: bool = False) -> Optional[float]:
    v = action.get(key, default)
    if v is None:
        if required:
            raise ActionRefused(f"{action.get('type')}: missing parameter {key!r}")
        return None
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(float(v)):
        raise ActionRefused(f"{action.get('type')}: parameter {key!r} must be a number, got {v!r}")
    return float(v)


def _wrap_deg(a: float) -> float:
    return (a + 180.0) % 360.0 - 180.0


class Robot:
    """The simulated integrated leg–arm hexapod (see the module docstring for threading rules)."""

    CONTROL_DT = 0.01

    def __init__(self, world=None, *, render: bool = True, realtime_factor: float = 1.0, seed: int = 0):
        import mujoco
        self._mj = mujoco
        self.dims = HexapodDimensions()
        self.world: WorldScene = load_world(world)
        self.model = mujoco.MjModel.from_xml_string(build_mjcf(self.dims, self.world))
        self.data = mujoco.MjData(self.model)
        self.realtime_factor = float(realtime_factor)
        self._rng = np.random.default_rng(seed)
        self._lock = threading.RLock()
        self._busy = threading.Lock()
        self._stop = threading.Event()
        self._n_sub = max(1, int(round(self.CONTROL_DT / self.model.opt.timestep)))
        self.ctl = Controller(self.model, self.dims)
        self.monitor = stability.StabilityMonitor(self.model, self.dims)
        self._body = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, "body")
        self._jnt_qpos = {n: int(self.model.jnt_qposadr[mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_JOINT, n)])
                          for n in joint_names()}
        self._sites = {n: mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_SITE, n)
                       for n in ("clamp", "scissors", "speculum", "leg1_foot", "leg2_foot")}
        self._objects = [(o, mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, f"obj{k}"))
                         for k, o in enumerate(self.world.objects)]
        self.holding: Optional[str] = None
        self._held_offset: Optional[np.ndarray] = None
        self._speed_mm_s = DEFAULT_SPEED_MM_S
        self._current: Optional[str] = None
        self._report = stability.StabilityReport(True, 0.0, (0.0, 0.0, 0.0))
        self._pace_wall = time.perf_counter()
        self._pace_sim = 0.0
        self._place_standing()
        self.camera = None
        if render:
            from .camera import Camera
            self.camera = Camera(self)
            self.camera.start()

    # --- set-up ------------------------------------------------------------------------------
    def _place_standing(self) -> None:
        """Put the robot in its neutral stand on the floor at the world's start, then let it settle."""
        m, d = self.model, self.data
        feet = self.ctl.step(0.0)
        targets = self.ctl.joint_targets(feet)
        for name, v in targets.items():
            d.qpos[self._jnt_qpos[name]] = v
        self.ctl.apply(d, targets)
        d.qpos[2] = self.ctl.height + self.dims.foot_radius + 0.002
        self._mj.mj_forward(m, d)
        for _ in range(int(0.4 / self.CONTROL_DT)):
            self._control_step(pace=False)
        self._pace_sim = d.time

    # --- the control loop --------------------------------------------------------------------
    def _control_step(self, pace: bool = True) -> None:
        with self._lock:
            feet = self.ctl.step(self.CONTROL_DT)
            self.ctl.apply(self.data, self.ctl.joint_targets(feet))
            for _ in range(self._n_sub):
                self._mj.mj_step(self.model, self.data)
            if self.holding is not None:
                self._carry_held()
            self._report = self.monitor.measure(self.data)
        if pace and self.realtime_factor > 0:
            self._pace_sim += self.CONTROL_DT
            ahead = self._pace_sim / self.realtime_factor - (time.perf_counter() - self._pace_wall)
            if ahead > 0:
                time.sleep(ahead)
            elif ahead < -0.2:
                self._reset_pace()

    def _reset_pace(self) -> None:
        self._pace_wall = time.perf_counter()
        self._pace_sim = 0.0

    def _check_stop(self, cancel: Optional[threading.Event]) -> None:
        if self._stop.is_set() or (cancel is not None and cancel.is_set()):
            raise _Stopped()

    def _run(self, until: Callable[[], bool], timeout_s: float, cancel, progress, fraction: Callable[[], float],
             info: Callable[[], dict]) -> bool:
        """Step until ``until()`` is true (True) or ``timeout_s`` of sim time passes (False)."""
        t_end = self.data.time + timeout_s
        last_sim, last_wall = -1e9, 0.0
        while True:
            self._check_stop(cancel)
            if until():
                return True
            if self.data.time >= t_end:
                return False
            self._control_step()
            if progress is not None and self.data.time - last_sim >= PROGRESS_PERIOD_S and \
                    time.perf_counter() - last_wall >= 0.1:
                last_sim, last_wall = self.data.time, time.perf_counter()
                progress(float(min(1.0, max(0.0, fraction()))), info())

    def _settle(self, cancel, timeout_s: float = 3.0) -> bool:
        """Zero the twist and step until the feet are still."""
        self.ctl.set_twist(0.0, 0.0, 0.0)
        return self._run(lambda: self.ctl.standing, timeout_s, cancel, None, lambda: 1.0, dict)

    def _safe_stand(self) -> None:
        """Bring the robot to a stand quickly (after a stop); ignores further stop requests."""
        self.ctl.set_twist(0.0, 0.0, 0.0)
        saved = (self.ctl.MAX_ACCEL, self.ctl.MAX_ANG_ACCEL)
        self.ctl.MAX_ACCEL, self.ctl.MAX_ANG_ACCEL = 1.0, 4.0
        try:
            t_end = self.data.time + 2.0
            while not self.ctl.standing and self.data.time < t_end:
                self._control_step()
        finally:
            self.ctl.MAX_ACCEL, self.ctl.MAX_ANG_ACCEL = saved

    # --- pose --------------------------------------------------------------------------------
    def _pose(self) -> tuple[float, float, float, float]:
        """(x, y, z, yaw_deg) of the body in the map frame."""
        q = self.data.qpos[3:7]
        yaw = math.degrees(math.atan2(2 * (q[0] * q[3] + q[1] * q[2]), 1 - 2 * (q[2] ** 2 + q[3] ** 2)))
        return float(self.data.qpos[0]), float(self.data.qpos[1]), float(self.data.qpos[2]), yaw

    # --- public API --------------------------------------------------------------------------
    def execute(self, action: dict, progress=None, cancel: Optional[threading.Event] = None) -> dict:
        """Run ``action`` (spec/robot.md) to completion; see the package docs for the contract."""
        if not isinstance(action, dict):
            raise ActionRefused(f"an action must be a dict, got {type(action).__name__}")
        kind = action.get("type")
        if kind not in ACTION_TYPES:
            raise ActionRefused(f"unknown action type {kind!r}; known: {', '.join(ACTION_TYPES)}")
        if kind == "stop":
            self.stop()
            if not self._busy.acquire(timeout=5.0):
                return {"status": "done", "reason": None}
            try:
                self._stop.clear()
                self._safe_stand()
                return {"status": "done", "reason": None, **self._pose_result()}
            finally:
                self._busy.release()
        handler = getattr(self, f"_do_{kind}")
        plan = handler(action, None, None, prepare=True)
        if not self._busy.acquire(blocking=False):
            raise ActionRefused(f"busy executing {self._current}")
        try:
            self._stop.clear()
            self._current = action.get("id") or kind
            self._reset_pace()
            try:
                result = plan(progress, cancel)
            except _Stopped:
                self._safe_stand()
                result = {"status": "stopped", "reason": "stop requested", **self._pose_result()}
            self._stop.clear()
            if progress is not None and result.get("status") == "done":
                progress(1.0, {k: v for k, v in result.items() if k not in ("status", "reason")})
            return result
        finally:
            self._current = None
            self._busy.release()

    def stop(self) -> None:
        """Ask the running action to stop now (thread-safe); the robot comes to a safe stand."""
        self._stop.set()

    def idle(self, seconds: float) -> None:
        """Keep physics running, standing, for ``seconds`` of sim time (no-op while an action runs)."""
        if not self._busy.acquire(blocking=False):
            return
        try:
            self._reset_pace()
            self.ctl.set_twist(0.0, 0.0, 0.0)
            t_end = self.data.time + float(seconds)
            while self.data.time < t_end:
                self._control_step()
        finally:
            self._busy.release()

    def telemetry(self) -> dict:
        """A snapshot of the robot's state (thread-safe, see the package docs for the keys)."""
        with self._lock:
            x, y, z, yaw = self._pose()
            joints = {n: round(float(self.data.qpos[a]), 4) for n, a in self._jnt_qpos.items()}
            rep = self._report
            t = float(self.data.time)
            twist = self.ctl.twist.copy()
        return {
            "t": round(t, 3),
            "pose": {"x": round(x, 4), "y": round(y, 4), "z": round(z, 4), "yaw": round(yaw, 2)},
            "gait": self.ctl.gait.value,
            "speed_mm_s": self._speed_mm_s,
            "velocity_mm_s": round(float(math.hypot(twist[0], twist[1]) * 1000), 1),
            "joints": joints,
            "limbs": {name: ("lifted" if self.ctl.limbs[leg].lifted else "down") for name, leg in LIMB_LEGS.items()},
            "tools": dict(self.ctl.tools),
            "holding": self.holding,
            "body": {"height": self._height_level(), "rotate_deg": round(math.degrees(self.ctl.rotate), 2)},
            "stability": {"stable": bool(rep.stable), "margin_m": round(rep.margin_m, 4),
                          "feet_down": list(rep.feet_down), "tilt_deg": round(rep.tilt_deg, 2)},
            "busy": self._current is not None,
            "action": self._current,
        }

    def camera_jpeg(self, quality: int = 70) -> Optional[bytes]:
        """The latest rendered RGB frame as JPEG, or None when rendering is off or failed."""
        return self.camera.jpeg(quality) if self.camera is not None else None

    def depth(self) -> Optional[np.ndarray]:
        """The latest depth image (metres, float32 H×W), or None when rendering is off or failed."""
        return self.camera.depth() if self.camera is not None else None

    def close(self) -> None:
        """Stop the camera thread."""
        if self.camera is not None:
            self.camera.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    # --- helpers for results -----------------------------------------------------------------
    def _height_level(self) -> str:
        return "hunker" if self.ctl.height_goal <= (gaits.HEIGHTS["stand"] + gaits.HEIGHTS["hunker"]) / 2 else "stand"

    def _pose_result(self) -> dict:
        x, y, z, yaw = self._pose()
        return {"pose": {"x": round(x, 4), "y": round(y, 4), "z": round(z, 4), "yaw": round(yaw, 2)}}

    def _check_gait(self, name: Optional[str], down: Optional[tuple[int, ...]] = None) -> Gait:
        try:
            gait = gaits.parse_gait(name) or self.ctl.gait
            down = down or self.ctl.down()
            if len(down) == 4 and gait is Gait.WAVE:
                gait = Gait.CRAWL
            gaits.gait_spec(gait, down)
        except GaitError as e:
            lifted = [n for n, leg in LIMB_LEGS.items() if leg not in (down or self.ctl.down())]
            raise ActionRefused(f"unstable: {e}" + (f" (lifted: {', '.join(lifted)})" if lifted else "")) from None
        return gait

    def _check_margin(self, gait: Gait, twist, what: str) -> None:
        spec = gaits.gait_spec(gait, self.ctl.down())
        m = stability.gait_margin(spec, twist, self.ctl.stance(), self._com_body_xy())
        if m < stability.MIN_MARGIN:
            raise ActionRefused(f"unstable: {what} with gait {gait.value} would leave a static margin of "
                                f"{m * 1000:.0f} mm (< {stability.MIN_MARGIN * 1000:.0f} mm)")

    def _com_body_xy(self) -> tuple[float, float]:
        with self._lock:
            com = self.data.subtree_com[self._body] - self.data.xpos[self._body]
            yaw = math.radians(self._pose()[3])
        c, s = math.cos(-yaw), math.sin(-yaw)
        return (c * com[0] - s * com[1], s * com[0] + c * com[1])

    def _change_gait(self, gait: Gait, cancel) -> None:
        """Switch the controller to ``gait`` smoothly: stop stepping, re-centre the feet, restart."""
        if gait is self.ctl.gait and self.ctl.transition is None:
            return
        self._settle(cancel)
        self.ctl.begin_transition(gait, self.ctl.down())
        self._run(lambda: self.ctl.transition is None, 10.0, cancel, None, lambda: 1.0, dict)

    # --- actions ---------------------------------------------------------------------------------
    # Each _do_<type>(action, ..., prepare=True) validates the action (raising ActionRefused) and
    # returns a callable (progress, cancel) -> result that runs it.

    def _speed(self, action: dict) -> float:
        v = _num(action, "speed_mm_s", self._speed_mm_s)
        lo, hi = SPEED_LIMITS_MM_S
        if not lo <= v <= hi:
            raise ActionRefused(f"over limits: speed {v:g} mm/s is outside {lo:g}–{hi:g} mm/s")
        cap = MAX_SPEED_BY_LEGS[len(self.ctl.down())]
        if v > cap:
            raise ActionRefused(f"over limits: with {len(self.ctl.down())} legs down the robot walks at most "
                                f"{cap:g} mm/s, asked {v:g}")
        return v

    def _do_walk(self, action: dict, progress, cancel, prepare: bool = False):
        heading = _num(action, "heading_deg", 0.0)
        dist = _num(action, "distance_m", required=True)
        if dist < 0:
            raise ActionRefused("bad params: distance_m must be ≥ 0")
        speed = self._speed(action)
        gait = self._check_gait(action.get("gait"))
        v = speed / 1000.0
        h = math.radians(heading)
        self._check_margin(gait, (v * math.cos(h), v * math.sin(h), 0.0), f"walking at {speed:g} mm/s")

        def run(progress, cancel):
            self._speed_mm_s = speed
            self._change_gait(gait, cancel)
            x0, y0, _, yaw0 = self._pose()
            res = self._walk_line(np.array([x0, y0]), math.radians(yaw0 + heading), dist, v, math.radians(yaw0),
                                  progress, cancel)
            return res
        return run

    def _walk_line(self, p0: np.ndarray, direction: float, dist: float, v: float, yaw_hold: float,
                   progress, cancel, yaw_goal: Optional[float] = None) -> dict:
        """Walk ``dist`` metres from ``p0`` along map bearing ``direction`` at ``v`` m/s, holding yaw."""
        u = np.array([math.cos(direction), math.sin(direction)])
        n = np.array([-u[1], u[0]])
        a_ref = 0.25
        t0 = self.data.time
        t_acc = v / a_ref
        d_acc = 0.5 * a_ref * t_acc ** 2
        if 2 * d_acc > dist:
            t_acc = math.sqrt(dist / a_ref)
            d_acc = dist / 2
        v_peak = a_ref * t_acc
        t_cruise = (dist - 2 * d_acc) / v_peak if v_peak > 0 else 0.0
        t_total = 2 * t_acc + t_cruise

        def s_ref(t: float) -> tuple[float, float]:
            if t <= 0:
                return 0.0, 0.0
            if t < t_acc:
                return 0.5 * a_ref * t * t, a_ref * t
            if t < t_acc + t_cruise:
                return d_acc + v_peak * (t - t_acc), v_peak
            if t < t_total:
                r = t_total - t
                return dist - 0.5 * a_ref * r * r, a_ref * r
            return dist, 0.0

        state = {"s": 0.0, "lat": 0.0}
        speed_cap = min(0.25, max(1.6 * v, v + 0.03))

        def done() -> bool:
            x, y, _, yaw = self._pose()
            rel = np.array([x, y]) - p0
            s, lat = float(rel @ u), float(rel @ n)
            state["s"], state["lat"] = s, lat
            t = self.data.time - t0
            sr, vr = s_ref(t)
            if t >= t_total and (abs(dist - s) < 0.01 or t > t_total + 4.0):
                return True
            v_along = float(np.clip(vr + 1.5 * (sr - s), -0.05, speed_cap))
            v_lat = float(np.clip(-1.5 * lat, -0.05, 0.05))
            target_yaw = yaw_hold if yaw_goal is None else yaw_goal
            wz = float(np.clip(2.0 * _wrap_rad(target_yaw - math.radians(yaw)), -0.3, 0.3))
            world_v = v_along * u + v_lat * n
            c, s_ = math.cos(-math.radians(yaw)), math.sin(-math.radians(yaw))
            self.ctl.set_twist(c * world_v[0] - s_ * world_v[1], s_ * world_v[0] + c * world_v[1], wz)
            return False

        def info() -> dict:
            return {"distance_m": round(state["s"], 3)}

        ok = self._run(done, t_total + 8.0, cancel, progress, lambda: state["s"] / dist if dist > 0 else 1.0, info)
        self._settle(cancel)
        done()
        x, y, _, yaw = self._pose()
        moved = float(np.hypot(x - p0[0], y - p0[1]))
        err = abs(dist - state["s"])
        status = "done" if ok and err <= max(0.05, 0.05 * dist) else "failed"
        return {"status": status, "reason": None if status == "done" else f"walked {state['s']:.3f} m of {dist:.3f} m",
                "distance_m": round(moved, 4), "along_m": round(state["s"], 4), "lateral_m": round(state["lat"], 4),
                "speed_mm_s": round(self._speed_mm_s, 1), "gait": self.ctl.gait.value, **self._pose_result()}

    def _do_turn(self, action: dict, progress, cancel, prepare: bool = False):
        angle = _num(action, "angle_deg", required=True)
        gait = self._check_gait(action.get("gait"))
        rate = TURN_RATE[gait]
        self._check_margin(gait, (0.0, 0.0, math.copysign(rate, angle or 1.0)), "turning")

        def run(progress, cancel):
            self._change_gait(gait, cancel)
            x0, y0, _, yaw0 = self._pose()
            goal = math.radians(yaw0 + angle)
            state = {"turned": 0.0, "last": yaw0}

            def done() -> bool:
                x, y, _, yaw = self._pose()
                state["turned"] += _wrap_deg(yaw - state["last"])
                state["last"] = yaw
                err = math.radians(angle - state["turned"])
                if abs(err) < math.radians(0.8) and abs(self.ctl.twist[2]) < 0.05:
                    return True
                # Decelerate so the ramp-limited twist stops on the goal.
                w = math.copysign(min(rate, math.sqrt(2 * 0.8 * self.ctl.MAX_ANG_ACCEL * abs(err)), 3.0 * abs(err)), err)
                c, s = math.cos(-math.radians(yaw)), math.sin(-math.radians(yaw))
                ex, ey = -1.0 * (x - x0), -1.0 * (y - y0)
                self.ctl.set_twist(float(np.clip(c * ex - s * ey, -0.03, 0.03)),
                                   float(np.clip(s * ex + c * ey, -0.03, 0.03)), w)
                return False

            ok = self._run(done, abs(angle) / math.degrees(rate) * 1.5 + 8.0, cancel, progress,
                           lambda: state["turned"] / angle if angle else 1.0,
                           lambda: {"angle_deg": round(state["turned"], 2)})
            self._settle(cancel)
            done()
            self.ctl.set_twist(0.0, 0.0, 0.0)
            err = abs(angle - state["turned"])
            status = "done" if ok and err <= 3.0 else "failed"
            return {"status": status, "reason": None if status == "done" else f"turned {state['turned']:.1f}° of {angle:.1f}°",
                    "angle_deg": round(state["turned"], 2), "gait": self.ctl.gait.value, **self._pose_result()}
        return run

    def _do_set_gait(self, action: dict, progress, cancel, prepare: bool = False):
        if action.get("gait") is None:
            raise ActionRefused("bad params: set_gait needs 'gait'")
        gait = self._check_gait(action.get("gait"))

        def run(progress, cancel):
            self._change_gait(gait, cancel)
            return {"status": "done", "reason": None, "gait": self.ctl.gait.value}
        return run

    def _do_wait(self, action: dict, progress, cancel, prepare: bool = False):
        dur = _num(action, "duration_s", required=True)
        if dur < 0 or dur > 3600:
            raise ActionRefused("bad params: duration_s must be within 0–3600 s")

        def run(progress, cancel):
            self._settle(cancel)
            t0 = self.data.time
            self._run(lambda: self.data.time - t0 >= dur, dur + 1.0, cancel, progress,
                      lambda: (self.data.time - t0) / dur if dur > 0 else 1.0,
                      lambda: {"waited_s": round(self.data.time - t0, 2)})
            return {"status": "done", "reason": None, "waited_s": round(self.data.time - t0, 3)}
        return run


def _wrap_rad(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi
