"""The action executor: spec/robot.md actions → controller goals, run by physics, with results.

:class:`Robot` owns the MuJoCo model and data. :meth:`Robot.execute` runs one action in the
calling thread (physics paced to ``realtime_factor`` × real time), reports progress and returns
measured results; :meth:`Robot.stop` and :meth:`Robot.telemetry` are safe from other threads
(a lock guards the MuJoCo data; each control step holds it briefly).

``python -m robotsim.executor [--world W] ACTION_JSON ...`` runs actions and prints the results.
"""
from __future__ import annotations

import dataclasses
import logging
import math
import threading
import time
from typing import Any, Callable, Optional

import numpy as np

from . import gaits, stability
from .controller import TOOL_CTRL, TOOL_REACH, Controller
from .gaits import Gait, GaitError, IKError
from .model import LIMB_LEGS, Debris, HexapodDimensions, WorldScene, build_mjcf, joint_names
from .world import load_world, scene_exists

log = logging.getLogger(__name__)

ACTION_TYPES = ("walk", "turn", "set_gait", "set_speed", "body_height", "body_rotate", "limb_lift", "limb_lower",
                "limb_reach", "tool", "observe", "follow_path", "wait", "stop")
SPEED_LIMITS_MM_S = (0.0, 200.0)
DEFAULT_SPEED_MM_S = 60.0
MAX_BODY_ROTATE_DEG = 15.0
# Bounds on what one action may ask for: beyond them an action would run for hours (or forever)
# of sim time, so it is refused before anything moves.
MAX_WALK_M = 1000.0
MAX_TURN_DEG = 3600.0
MAX_PATH_M = 10000.0
MAX_REACH_M = 2.0
AIM_MAX_M = 0.15          # a limb_reach's aim further than this from its planned point is not taken
PUT_BACK_M = 0.3          # set down within this of where it lay: back in its place, not moved
TURN_RATE = {Gait.TRIPOD: 0.45, Gait.TETRAPOD: 0.4, Gait.WAVE: 0.35, Gait.CRAWL: 0.03}
# The fastest each stance walks: beyond it the swing legs cannot keep up (mm/s).
MAX_SPEED_BY_LEGS = {6: 200.0, 5: 100.0, 4: 20.0}
PROGRESS_PERIOD_S = 0.25
# Actions whose result says how long (sim time) they took.
TIMED_ACTIONS = ("walk", "turn", "follow_path")
# A route on which the robot makes less headway than STALL_M in STALL_S of sim time is blocked: it
# fails there (rather than pushing at the obstacle until its time is up) and says what it met.
STALL_S = 6.0
STALL_M = 0.03
# What the robot senses when blocked: rays at body height, a fan this wide either side of its way,
# this long (m), a ray every SENSE_STEP_DEG; their hits are the result's ``blocked`` points.
SENSE_FAN_DEG = 60.0
SENSE_STEP_DEG = 4.0
SENSE_RANGE_M = 1.2
# What the robot watches for the host (``watch``: the blockages on its map): as it moves, every
# WATCH_PERIOD_S of sim time, a ray to each of their points within WATCH_RANGE_M and the fan
# above. A ray that passes the point by more than WATCH_TOL_M sees it free; one that ends within
# WATCH_TOL_M of it sees the thing still there; one that ends short of it, something in front.
WATCH_PERIOD_S = 0.5
WATCH_RANGE_M = 1.5
WATCH_TOL_M = 0.1
# A blockage is seen gone when at least this share of its points was last seen free, and at most
# WATCH_THERE_SHARE still there (a point at the fan's edge, seen before and out of view since).
WATCH_CLEAR_SHARE = 0.5
WATCH_THERE_SHARE = 0.1


class _Headway:
    """Whether a walk or a route still gets on: less than STALL_M (or, walking slowly, 30 % of what
    its speed covers) in STALL_S of sim time, short of the last 0.1 m, is being blocked."""

    def __init__(self, t: float, v: float):
        self.need = min(STALL_M, 0.3 * v * STALL_S)
        self.t, self.s = t, 0.0

    def blocked(self, t: float, s: float, left: float) -> bool:
        if s - self.s >= self.need or left < 0.1:
            self.t, self.s = t, max(s, self.s)
            return False
        return t - self.t > STALL_S


class ActionRefused(Exception):
    """An action the robot will not start; ``reason`` says why (unstable, limits, unknown, params)."""

    def __init__(self, reason: str):
        super().__init__(reason)
        self.reason = reason


class _Stopped(Exception):
    """Raised inside an action loop when stop() or the cancel event asks it to end."""


class _Unsafe(Exception):
    """Raised inside an action loop when the measured body height or tilt leaves its limits."""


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

    def __init__(self, world=None, *, render: bool = True, realtime_factor: float = 1.0, seed: int = 0,
                 debris: tuple[Debris, ...] = ()):
        import mujoco
        self._mj = mujoco
        self.dims = HexapodDimensions()
        # things the clamp set down away from where they lay, by (floor, object index) as the world
        # first has them: a floor's scene built again (riding back to it) has them where they were
        # left, on whichever floor; _spawn: each such thing as the world first has it
        self.moved: dict[tuple[Optional[int], int], dict] = {}
        self._spawn: dict[tuple[Optional[int], int], Any] = {}
        scene = load_world(world)
        # rubble said for no floor is on the floor the robot starts on, and on no other
        self.debris = tuple(d if d.floor is not None else dataclasses.replace(d, floor=scene.floor) for d in debris)
        self._load_scene(scene)
        self.realtime_factor = float(realtime_factor)
        self._seed = int(seed)
        self._rng = np.random.default_rng(seed)
        self._lock = threading.RLock()
        self._busy = threading.Lock()
        self._stop = threading.Event()
        self._n_sub = max(1, int(round(self.CONTROL_DT / self.model.opt.timestep)))
        self.ctl = Controller(self.model, self.dims)
        self.ctl.support_margin = self._support_margin
        self.holding: Optional[str] = None
        self.holding_from: Optional[dict] = None     # where the held thing lay when the clamp took it
        self.cut: set[str] = set()
        self._speed_mm_s = DEFAULT_SPEED_MM_S
        self._current: Optional[str] = None
        self._report = stability.StabilityReport(True, 0.0, (0.0, 0.0, 0.0))
        self._pace_wall = time.perf_counter()
        self._pace_sim = 0.0
        self._watched: dict[int, dict] = {}    # blockage id -> {"floor", "points", "seen"} (see watch)
        self._watch_lock = threading.Lock()
        self._place_standing()
        self.camera = None
        if render:
            from .camera import Camera
            self.camera = Camera(self)
            self.camera.start()

    # --- set-up ------------------------------------------------------------------------------
    def _load_scene(self, scene: WorldScene) -> None:
        """Build the MuJoCo model and data of the robot in ``scene`` (a floor as the world first has
        it) and index what we read. The things moved (``self.moved``) are where they were left:
        off this floor when carried to another, on it when carried here."""
        mujoco = self._mj
        objects, self._origin = [], []
        for k, o in enumerate(scene.objects):
            key = (scene.floor, k)
            self._spawn.setdefault(key, o)
            m = self.moved.get(key)
            if m is None or m["to"]["floor"] == scene.floor:
                objects.append(o if m is None else dataclasses.replace(o, x=m["to"]["x"], y=m["to"]["y"]))
                self._origin.append(key)
        for key, m in self.moved.items():
            if key[0] != scene.floor and m["to"]["floor"] == scene.floor:
                objects.append(dataclasses.replace(self._spawn[key], x=m["to"]["x"], y=m["to"]["y"]))
                self._origin.append(key)
        for i, d in enumerate(self.debris):     # on this floor, and on no map the host plans with
            if d.floor is None or d.floor == scene.floor:
                objects.append(d.scene_object())
                self._origin.append(("debris", i))
        scene = dataclasses.replace(scene, objects=objects)
        self.world = scene
        self.model = mujoco.MjModel.from_xml_string(build_mjcf(self.dims, scene))
        self.data = mujoco.MjData(self.model)
        self.monitor = stability.StabilityMonitor(self.model, self.dims)
        self._body = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, "body")
        self._jnt_qpos = {n: int(self.model.jnt_qposadr[mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_JOINT, n)])
                          for n in joint_names()}
        self._sites = {n: mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_SITE, n)
                       for n in ("clamp", "scissors", "speculum", "leg1_foot", "leg2_foot")}
        self._objects = [(o, mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, f"obj{k}"))
                         for k, o in enumerate(scene.objects)]
        self._held = None
        self._dropped: Optional[int] = None     # what the clamp just let go, until it moves

    def _place_standing(self) -> None:
        """Put the robot in its neutral stand on the floor at the world's start, then let it settle."""
        m, d = self.model, self.data
        feet = self.ctl.step(0.0)
        targets = self.ctl.joint_targets(feet)
        for name, v in targets.items():
            d.qpos[self._jnt_qpos[name]] = v
        self.ctl.apply(d, targets)
        d.qpos[2] = self.ctl.height + self.dims.foot_radius + 0.002
        # The seed places the robot a few millimetres and a fraction of a degree off the
        # nominal start, so runs with different seeds differ as real trials would.
        if self._seed:
            d.qpos[0:2] += self._rng.uniform(-0.005, 0.005, 2)
            half = math.radians(self._rng.uniform(-0.5, 0.5)) / 2
            w, z = d.qpos[3], d.qpos[6]
            d.qpos[3], d.qpos[6] = w * math.cos(half) - z * math.sin(half), z * math.cos(half) + w * math.sin(half)
        self._mj.mj_forward(m, d)
        for _ in range(int(0.4 / self.CONTROL_DT)):
            self._control_step(pace=False)
        self._pace_sim = d.time

    # --- the control loop --------------------------------------------------------------------
    def _control_step(self, pace: bool = True) -> None:
        with self._lock:
            self.ctl.com_xy = self._com_body_xy()
            feet = self.ctl.step(self.CONTROL_DT)
            self.ctl.apply(self.data, self.ctl.joint_targets(feet))
            for _ in range(self._n_sub):
                self._mj.mj_step(self.model, self.data)
            if self._held is not None:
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
        last_sim, last_wall, last_look = -1e9, 0.0, self.data.time
        while True:
            try:
                self._check_stop(cancel)
            except _Stopped as stop:
                # how far the action had got: a stopped walk or turn reports it (继续 plans the rest)
                stop.done = {"progress": round(float(min(1.0, max(0.0, fraction()))), 4), **info()}
                raise
            if until():
                return True
            if self.data.time >= t_end:
                return False
            self._control_step()
            rep = self._report
            if rep.tilt_deg > stability.MAX_TILT_DEG or rep.body_height < stability.MIN_BODY_HEIGHT:
                raise _Unsafe(f"unstable: body tilt {rep.tilt_deg:.1f}° / height {rep.body_height:.3f} m "
                              f"out of limits (±{stability.MAX_TILT_DEG:g}°, ≥ {stability.MIN_BODY_HEIGHT} m)")
            # A few calls a second of sim time, and never more than ten a second of wall time
            # when paced (as fast as possible, the sim-time rate alone keeps them few per action).
            if progress is not None and self.data.time - last_sim >= PROGRESS_PERIOD_S and \
                    (self.realtime_factor == 0 or time.perf_counter() - last_wall >= 0.1):
                last_sim, last_wall = self.data.time, time.perf_counter()
                progress(float(min(1.0, max(0.0, fraction()))), info())
            if self._watched and self.data.time - last_look >= WATCH_PERIOD_S:
                last_look = self.data.time
                self._look_at_watched()

    def _settle(self, cancel, timeout_s: float = 3.0) -> bool:
        """Zero the twist and step until the feet are still."""
        self.ctl.set_twist(0.0, 0.0, 0.0)
        return self._run(lambda: self.ctl.standing, timeout_s, cancel, None, lambda: 1.0, dict)

    def _safe_stand(self) -> None:
        """Stand at once (after a stop): feet stay put, any foot in the air comes down; ignores
        further stop requests. The next motion re-centres the feet first."""
        with self._lock:
            self.ctl.halt()
        t_end = self.data.time + 1.0
        while not self.ctl.standing and self.data.time < t_end:
            self._control_step()
        for _ in range(int(0.2 / self.CONTROL_DT)):
            self._control_step()

    # --- pose --------------------------------------------------------------------------------
    def _pose(self) -> tuple[float, float, float, float]:
        """(x, y, z, yaw_deg) of the body in the map frame."""
        q = self.data.qpos[3:7]
        yaw = math.degrees(math.atan2(2 * (q[0] * q[3] + q[1] * q[2]), 1 - 2 * (q[2] ** 2 + q[3] ** 2)))
        return float(self.data.qpos[0]), float(self.data.qpos[1]), float(self.data.qpos[2]), yaw

    def _gait_pose(self) -> tuple[float, float, float]:
        """(x, y, yaw_deg) of the body less the crawl's sway: where the walk has got to."""
        x, y, _, yaw = self._pose()
        sx, sy = self.ctl.body_shift
        c, s = math.cos(math.radians(yaw)), math.sin(math.radians(yaw))
        return x - (c * sx - s * sy), y - (s * sx + c * sy), yaw

    # --- public API --------------------------------------------------------------------------
    def execute(self, action: dict, progress=None, cancel: Optional[threading.Event] = None) -> dict:
        """Run ``action`` (spec/robot.md) to completion in the calling thread and return its result.

        ``action`` is ``{"id", "type", ...params flat as in spec/robot.md}``. Physics runs paced to
        ``realtime_factor`` × real time (0: as fast as possible); ``progress(fraction, info)`` is
        called a few times a second. Returns ``{"status": "done"|"failed"|"stopped", "reason",
        ...measured results}`` (``distance_m``, ``angle_deg``, ``limb_pose``, ``detections`` …).
        Raises :class:`ActionRefused` before anything moves when the action is unknown, has bad
        parameters, exceeds a limit or would be statically unstable. When ``cancel`` is set or
        :meth:`stop` is called the robot halts where it stands and the result is "stopped".
        """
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
        plan = handler(action)
        if kind != "tool":
            self._dropped = None        # the jaws have moved since they let a thing go
        if not self._busy.acquire(blocking=False):
            raise ActionRefused(f"busy executing {self._current}")
        try:
            self._stop.clear()
            self._current = action.get("id") or kind
            self._reset_pace()
            t0 = float(self.data.time)
            try:
                result = plan(progress, cancel)
            except _Stopped as stop:
                self._safe_stand()
                result = {"status": "stopped", "reason": "stop requested", **getattr(stop, "done", {}),
                          **self._pose_result()}
            except _Unsafe as e:
                log.warning("action %s: %s", self._current, e)
                self._safe_stand()
                result = {"status": "failed", "reason": str(e), **self._pose_result()}
            self._stop.clear()
            if kind in TIMED_ACTIONS:
                result["duration_s"] = round(float(self.data.time) - t0, 3)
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
        """A snapshot of the robot's state (thread-safe).

        Keys: ``t`` (sim s), ``pose`` {x, y, z, yaw} (map frame, m and deg, yaw 0 = +x, CCW +),
        ``gait``, ``speed_mm_s`` (set), ``velocity_mm_s`` (measured), ``joints`` {name: rad},
        ``limbs`` {left_limb, right_limb: down|lifted}, ``tools``, ``holding`` (with ``holding_from``
        {x, y, z, floor}: where it lay when the clamp took it; 放回原处 goes there), ``moved``
        [{name, from {x, y, floor}, to {x, y, z, floor}}] (the world's things the clamp set down
        away from where they lay, so the host plans with them where they are), ``body``
        {height: stand|hunker, rotate_deg}, ``stability`` {stable, margin_m, feet_down, tilt_deg},
        ``busy``, ``action`` (id running), ``floor`` and ``world``; ``reach`` {left_limb,
        right_limb: [x, y, z] of the tool tip in the body frame while lifted, else null} (what a
        nudge of a limb, 右臂往左移一点, starts from).
        """
        with self._lock:
            x, y, z, yaw = self._pose()
            joints = {n: round(float(self.data.qpos[a]), 4) for n, a in self._jnt_qpos.items()}
            rep = self._report
            t = float(self.data.time)
            moved = [{k: v for k, v in self.moved[key].items() if k != "carried"}
                     for key in sorted(self.moved, key=lambda k: (k[0] or 0, k[1])) if not self.moved[key].get("carried")]
            speed = float(math.hypot(self.data.qvel[0], self.data.qvel[1]))
        return {
            "t": round(t, 3),
            "pose": {"x": round(x, 4), "y": round(y, 4), "z": round(z, 4), "yaw": round(yaw, 2)},
            "gait": self.ctl.gait.value,
            "speed_mm_s": self._speed_mm_s,
            "velocity_mm_s": round(speed * 1000, 1),
            "joints": joints,
            "limbs": {name: ("lifted" if self.ctl.limbs[leg].lifted else "down") for name, leg in LIMB_LEGS.items()},
            "tools": dict(self.ctl.tools),
            "holding": self.holding,
            "holding_from": self.holding_from,
            "moved": moved,
            "body": {"height": self._height_level(), "rotate_deg": round(math.degrees(self.ctl.rotate), 2)},
            "stability": {"stable": bool(rep.stable), "margin_m": round(rep.margin_m, 4),
                          "feet_down": list(rep.feet_down), "tilt_deg": round(rep.tilt_deg, 2)},
            "busy": self._current is not None,
            "action": self._current,
            "floor": self.world.floor,
            "world": self.world.name,
            "reach": {name: (self._limb_pose(leg)["tip"] if self.ctl.limbs[leg].lifted else None)
                      for name, leg in LIMB_LEGS.items()},
        }

    def camera_jpeg(self, quality: int = 70) -> Optional[bytes]:
        """The latest rendered RGB frame as JPEG, or None when rendering is off or failed."""
        return self.camera.jpeg(quality) if self.camera is not None else None

    def depth(self) -> Optional[np.ndarray]:
        """The latest depth image (metres, float32 H×W), or None when rendering is off or failed."""
        return self.camera.depth() if self.camera is not None else None

    def camera_frame(self) -> Optional[dict]:
        """The latest RGB-D frame with its camera pose and intrinsics (see ``Camera.frame``), or None."""
        return self.camera.frame() if self.camera is not None else None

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
        m = stability.gait_margin(spec, twist, self.ctl.stance())
        if m < stability.MIN_MARGIN:
            raise ActionRefused(f"unstable: {what} with gait {gait.value} would leave a static margin of "
                                f"{m * 1000:.0f} mm (< {stability.MIN_MARGIN * 1000:.0f} mm)")

    def _support_margin(self, legs: tuple[int, ...]) -> float:
        """Measured static margin (m) of the COM over the feet of ``legs`` (call under the lock)."""
        feet = [self.data.site_xpos[self.monitor.foot_site(i)][:2] for i in legs]
        return stability.stance_margin(feet, self.data.subtree_com[self._body][:2])

    def _com_body_xy(self) -> tuple[float, float]:
        """The centre of mass in the body frame (xy), from the last forward pass."""
        with self._lock:
            com = self.data.subtree_com[self._body] - self.data.xpos[self._body]
            m = self.data.xmat[self._body]
        # Body x and y axes are the first two columns of xmat (row-major 3x3).
        return (float(m[0] * com[0] + m[3] * com[1] + m[6] * com[2]),
                float(m[1] * com[0] + m[4] * com[1] + m[7] * com[2]))

    def _change_gait(self, gait: Gait, cancel) -> None:
        """Switch the controller to ``gait`` smoothly: stop stepping, re-centre the feet, restart."""
        if gait is self.ctl.gait and self.ctl.transition is None and self._at_neutral():
            return
        self._settle(cancel)
        self.ctl.begin_transition(gait, self.ctl.down())
        self._run(lambda: self.ctl.transition is None, 10.0, cancel, None, lambda: 1.0, dict)

    def _at_neutral(self) -> bool:
        """True when every standing foot's target is on its neutral point (or stepping will bring it)."""
        st = self.ctl.stance()
        if set(self.ctl.feet) != set(st.feet):
            return False
        if not self.ctl.standing:
            return True
        return all(math.hypot(self.ctl.feet[i][0] - x, self.ctl.feet[i][1] - y) < 0.005 for i, (x, y) in st.feet.items())

    # --- actions ---------------------------------------------------------------------------------
    # Each _do_<type>(action) validates the action (raising ActionRefused) before anything moves and
    # returns a callable (progress, cancel) -> result that runs it.

    def _speed(self, action: dict) -> float:
        cap = MAX_SPEED_BY_LEGS[len(self.ctl.down())]
        # An action without a speed walks at the set speed, or as fast as the stance allows.
        v = _num(action, "speed_mm_s", min(self._speed_mm_s, cap))
        lo, hi = SPEED_LIMITS_MM_S
        if not lo <= v <= hi:
            raise ActionRefused(f"over limits: speed {v:g} mm/s is outside {lo:g}–{hi:g} mm/s")
        if v > cap:
            raise ActionRefused(f"over limits: with {len(self.ctl.down())} legs down the robot walks at most "
                                f"{cap:g} mm/s, asked {v:g}")
        return v

    def _do_walk(self, action: dict) -> Callable:
        heading = _num(action, "heading_deg", 0.0)
        dist = _num(action, "distance_m", required=True)
        if dist < 0:
            raise ActionRefused("bad params: distance_m must be ≥ 0")
        if dist > MAX_WALK_M:
            raise ActionRefused(f"over limits: walk distance {dist:g} m exceeds {MAX_WALK_M:g} m")
        if abs(heading) > MAX_TURN_DEG:
            raise ActionRefused(f"over limits: heading {heading:g}° exceeds ±{MAX_TURN_DEG:g}°")
        speed = self._speed(action)
        if dist > 0 and speed <= 0:
            raise ActionRefused("bad params: a walk at 0 mm/s never arrives; speed_mm_s must be > 0")
        gait = self._check_gait(action.get("gait"))
        v = speed / 1000.0
        h = math.radians(heading)
        self._check_margin(gait, (v * math.cos(h), v * math.sin(h), 0.0), f"walking at {speed:g} mm/s")

        def run(progress, cancel):
            self._speed_mm_s = speed
            self._reset_body_rotation(cancel)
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

        # (t, s) at the first and last control step of the cruise phase, for the measured speed.
        state = {"s": 0.0, "lat": 0.0, "cruise": None, "t_end": None}
        # Time to close the remaining gap after the reference ends: two gait cycles at least.
        t_extra = max(4.0, 2.0 * gaits.cycle_period(self.ctl._spec, (v, 0.0, 0.0), self.ctl.stance()))
        # Feedback may ask for a little more than v to make up for slip, within what the gait can do.
        v_max = MAX_SPEED_BY_LEGS[len(self.ctl.down())] / 1000.0
        speed_cap = min(1.25 * v_max, max(1.4 * v, v + 0.1 * v_max))
        lat_cap = max(0.3 * v, 0.1 * v_max)
        w_cap = min(0.3, 0.5 * TURN_RATE[self.ctl.gait])
        if self.ctl.gait is Gait.CRAWL:
            # The crawl's sway uses up the legs' reach: no overspeed, hardly any steering.
            speed_cap, lat_cap, w_cap = v_max, 0.1 * v_max, TURN_RATE[Gait.CRAWL]

        headway = _Headway(float(self.data.time), v)

        def done() -> bool:
            x, y, yaw = self._gait_pose()
            rel = np.array([x, y]) - p0
            s, lat = float(rel @ u), float(rel @ n)
            state["s"], state["lat"] = s, lat
            if headway.blocked(float(self.data.time), s, dist - s):
                state["stalled"] = True         # pushing at something: blocked here
                return True
            t = self.data.time - t0
            if t_acc <= t <= t_acc + t_cruise:
                first = state["cruise"][0] if state["cruise"] else (t, s)
                state["cruise"] = (first, (t, s))
            sr, vr = s_ref(t)
            # Done on the goal once nearly stopped: the feet then settle by a tiny stride only.
            slow = float(np.hypot(self.ctl.twist[0], self.ctl.twist[1])) < 0.006
            if (abs(dist - s) < 0.004 and slow) or t > t_total + t_extra:
                if state["t_end"] is None:
                    state["t_end"] = t
                return True
            # Never faster than lets the ramp-limited twist stop on the goal.
            v_stop = math.sqrt(2 * 0.6 * self.ctl.MAX_ACCEL * max(0.0, dist - s))
            v_along = float(np.clip(min(vr + 1.5 * (sr - s), v_stop), -lat_cap, speed_cap))
            v_lat = float(np.clip(-1.5 * lat, -lat_cap, lat_cap))
            target_yaw = yaw_hold if yaw_goal is None else yaw_goal
            wz = float(np.clip(2.0 * _wrap_rad(target_yaw - math.radians(yaw)), -w_cap, w_cap))
            world_v = v_along * u + v_lat * n
            c, s_ = math.cos(-math.radians(yaw)), math.sin(-math.radians(yaw))
            self.ctl.set_twist(c * world_v[0] - s_ * world_v[1], s_ * world_v[0] + c * world_v[1], wz)
            return False

        def info() -> dict:
            return {"distance_m": round(state["s"], 3)}

        ok = self._run(done, t_total + t_extra + 4.0, cancel, progress, lambda: state["s"] / dist if dist > 0 else 1.0, info)
        t_moving = state["t_end"] if state["t_end"] is not None else self.data.time - t0
        self._settle(cancel)
        done()
        x, y, _, yaw = self._pose()
        moved = float(np.hypot(x - p0[0], y - p0[1]))
        err = abs(dist - state["s"])
        status = "done" if ok and err <= max(0.015, 0.05 * dist) and not state.get("stalled") else "failed"
        reason = None if status == "done" else f"walked {state['s']:.3f} m of {dist:.3f} m"
        blocked = {}
        if state.get("stalled"):
            reason = f"blocked: no headway for {STALL_S:g} s, {reason}"
            blocked = {"blocked": {"floor": self.world.floor, "points": self._sense(direction)}}
        return {"status": status, "reason": reason, **blocked,
                "distance_m": round(moved, 4), "along_m": round(state["s"], 4), "lateral_m": round(state["lat"], 4),
                "speed_mm_s": round(1000 * _measured_speed(state["cruise"], state["s"], t_moving), 1),
                "commanded_speed_mm_s": round(v * 1000, 1), "gait": self.ctl.gait.value, **self._pose_result()}

    def _do_turn(self, action: dict) -> Callable:
        angle = _num(action, "angle_deg", required=True)
        if abs(angle) > MAX_TURN_DEG:
            raise ActionRefused(f"over limits: turn angle {angle:g}° exceeds ±{MAX_TURN_DEG:g}°")
        gait = self._check_gait(action.get("gait"))
        rate = TURN_RATE[gait]
        self._check_margin(gait, (0.0, 0.0, math.copysign(rate, angle or 1.0)), "turning")

        def run(progress, cancel):
            self._reset_body_rotation(cancel)
            self._change_gait(gait, cancel)
            x0, y0, _, yaw0 = self._pose()
            goal = math.radians(yaw0 + angle)
            state = {"turned": 0.0, "last": yaw0}

            def done() -> bool:
                x, y, _, yaw = self._pose()
                state["turned"] += _wrap_deg(yaw - state["last"])
                state["last"] = yaw
                err = math.radians(angle - state["turned"])
                # Done once nearly still on the goal: the feet then settle by a tiny stride only.
                if abs(err) < math.radians(0.5) and abs(self.ctl.twist[2]) < 0.01:
                    return True
                self._turn_twist(err, rate, x0 - x, y0 - y, yaw)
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

    def _do_set_gait(self, action: dict) -> Callable:
        if action.get("gait") is None:
            raise ActionRefused("bad params: set_gait needs 'gait'")
        gait = self._check_gait(action.get("gait"))

        def run(progress, cancel):
            self._change_gait(gait, cancel)
            return {"status": "done", "reason": None, "gait": self.ctl.gait.value}
        return run

    def _do_set_speed(self, action: dict) -> Callable:
        if action.get("speed_mm_s") is None:
            raise ActionRefused("bad params: set_speed needs 'speed_mm_s'")
        speed = self._speed(action)

        def run(progress, cancel):
            self._speed_mm_s = speed
            return {"status": "done", "reason": None, "speed_mm_s": speed}
        return run

    def _do_wait(self, action: dict) -> Callable:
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

    # --- body ----------------------------------------------------------------------------------
    def _do_body_height(self, action: dict) -> Callable:
        level = action.get("level")
        if level not in gaits.HEIGHTS:
            raise ActionRefused(f"bad params: body_height level must be one of {', '.join(gaits.HEIGHTS)}, got {level!r}")
        goal = gaits.HEIGHTS[level]
        self._check_reach(height=goal)

        def run(progress, cancel):
            self._settle(cancel)
            z0 = self._pose()[2]
            self.ctl.height_goal = goal
            ok = self._run(lambda: self.ctl.standing and abs(self.ctl.height - goal) < 1e-4, 5.0, cancel, progress,
                           lambda: 1.0 - abs(self.ctl.height - goal) / max(1e-6, abs(goal - gaits.HEIGHTS["stand"]) or 1.0),
                           lambda: {"height_m": round(self._pose()[2], 4)})
            self._run(lambda: False, 0.3, cancel, None, lambda: 1.0, dict)
            z1 = self._pose()[2]
            return {"status": "done" if ok else "failed", "reason": None if ok else "height not reached",
                    "level": level, "height_m": round(z1 - self.dims.foot_radius, 4),
                    "height_change_m": round(z1 - z0, 4), **self._pose_result()}
        return run

    def _do_body_rotate(self, action: dict) -> Callable:
        angle = _num(action, "angle_deg", required=True)
        if abs(angle) > MAX_BODY_ROTATE_DEG:
            raise ActionRefused(f"over limits: body rotation {angle:g}° exceeds ±{MAX_BODY_ROTATE_DEG:g}°")
        goal = math.radians(angle)
        self._check_reach(rotate=goal)

        def run(progress, cancel):
            self._settle(cancel)
            yaw0 = self._pose()[3]
            start = self.ctl.rotate
            self.ctl.rotate_goal = goal
            ok = self._run(lambda: abs(self.ctl.rotate - goal) < 1e-4, 5.0, cancel, progress,
                           lambda: (self.ctl.rotate - start) / (goal - start) if goal != start else 1.0,
                           lambda: {"rotate_deg": round(math.degrees(self.ctl.rotate), 2)})
            self._run(lambda: False, 0.3, cancel, None, lambda: 1.0, dict)
            turned = _wrap_deg(self._pose()[3] - yaw0)
            return {"status": "done" if ok else "failed", "reason": None if ok else "rotation not reached",
                    "rotate_deg": round(math.degrees(self.ctl.rotate), 2), "angle_deg": round(turned, 2),
                    **self._pose_result()}
        return run

    def _check_reach(self, height: Optional[float] = None, rotate: Optional[float] = None) -> None:
        """Refuse a body pose whose feet (at the current stance) the legs cannot reach."""
        st = self.ctl.stance(height=height)
        feet = {i: (x, y, -st.height) for i, (x, y) in st.feet.items()}
        feet = gaits.rotate_feet(feet, self.ctl.rotate if rotate is None else rotate)
        for leg, p in feet.items():
            try:
                gaits.leg_ik(leg, p, self.dims)
            except IKError as e:
                raise ActionRefused(f"over limits: {e}") from None
        m = stability.stance_margin(feet.values(), self.ctl.com_xy)
        if m < stability.MIN_MARGIN:
            raise ActionRefused(f"unstable: that body pose leaves a static margin of {m * 1000:.0f} mm")

    def _reset_body_rotation(self, cancel) -> None:
        """Walking starts from an unrotated body: rotate back to the feet first."""
        if abs(self.ctl.rotate_goal) > 1e-6 or abs(self.ctl.rotate) > 1e-6:
            self._settle(cancel)
            self.ctl.rotate_goal = 0.0
            self._run(lambda: abs(self.ctl.rotate) < 1e-4, 5.0, cancel, None, lambda: 1.0, dict)

    # --- limbs and tools -----------------------------------------------------------------------
    def _limb(self, action: dict) -> tuple[str, int]:
        name = action.get("limb")
        if name not in LIMB_LEGS:
            raise ActionRefused(f"bad params: limb must be left_limb or right_limb, got {name!r}")
        return name, LIMB_LEGS[name]

    def _limb_pose(self, leg: int) -> dict:
        """Measured pose of an integrated limb: joint angles and tool tip (body frame)."""
        with self._lock:
            names = [f"leg{leg}_yaw", f"leg{leg}_pitch", f"leg{leg}_knee", f"leg{leg}_wrist"]
            joints = {n: round(float(self.data.qpos[self._jnt_qpos[n]]), 4) for n in names}
            site = self._sites["clamp" if leg == 1 else "scissors"]
            tip = self._to_body(self.data.site_xpos[site])
        return {"joints": joints, "tip": [round(float(v), 4) for v in tip],
                "state": "lifted" if self.ctl.limbs[leg].lifted else "down"}

    def _to_body(self, p) -> np.ndarray:
        """A map-frame point in the body frame (yaw only: the body stays level)."""
        rel = np.asarray(p, dtype=float) - self.data.xpos[self._body]
        x, y, z, yaw = self._pose()
        c, s = math.cos(-math.radians(yaw)), math.sin(-math.radians(yaw))
        return np.array([c * rel[0] - s * rel[1], s * rel[0] + c * rel[1], rel[2]])

    def _do_limb_lift(self, action: dict) -> Callable:
        name, leg = self._limb(action)
        if self.ctl.limbs[leg].lifted:
            return lambda progress, cancel: {"status": "done", "reason": None, "limb": name,
                                             "limb_pose": self._limb_pose(leg)}
        new_down = tuple(i for i in self.ctl.down() if i != leg)
        if self.ctl.gait not in (Gait.WAVE, Gait.CRAWL):
            raise ActionRefused(f"unstable: lifting {name} leaves {len(new_down)} legs, on which gait "
                                f"{self.ctl.gait.value} is not statically stable; set_gait 1+5 first")
        gait = Gait.WAVE if len(new_down) == 5 else Gait.CRAWL
        st = self.ctl.stance(new_down)
        m = stability.stance_margin(st.feet.values(), self.ctl.com_xy)
        if m < stability.MIN_MARGIN:
            raise ActionRefused(f"unstable: standing on {len(new_down)} legs leaves a margin of {m * 1000:.0f} mm")

        def run(progress, cancel):
            self._reset_body_rotation(cancel)
            self._settle(cancel)
            self.ctl.begin_transition(gait, new_down, lift=leg)
            self._run(lambda: self.ctl.transition is None, 10.0, cancel, progress, lambda: 0.5 *
                      (self.ctl.transition.t / self.ctl.transition.duration if self.ctl.transition else 1.0), dict)
            limb = self.ctl.limbs[leg]
            ok = self._run(lambda: limb.settled, 6.0, cancel, progress, lambda: 0.9, dict)
            self._run(lambda: False, 0.3, cancel, None, lambda: 1.0, dict)
            rep = self._report
            status = "done" if ok and rep.stable else "failed"
            return {"status": status, "reason": None if status == "done" else "limb did not reach its lifted pose",
                    "limb": name, "limb_pose": self._limb_pose(leg), "gait": self.ctl.gait.value,
                    "stability": rep.to_json()}
        return run

    def _do_limb_lower(self, action: dict) -> Callable:
        name, leg = self._limb(action)
        if not self.ctl.limbs[leg].lifted:
            return lambda progress, cancel: {"status": "done", "reason": None, "limb": name,
                                             "limb_pose": self._limb_pose(leg)}
        if self.holding is not None and leg == 1:
            raise ActionRefused(f"bad params: the clamp holds {self.holding}; open it before lowering {name}")
        new_down = tuple(sorted(self.ctl.down() + (leg,)))
        gait = Gait.WAVE

        def run(progress, cancel):
            self._reset_body_rotation(cancel)
            self._settle(cancel)
            st = self.ctl.stance(new_down)
            x, y = st.feet[leg]
            above = (x, y, -st.height + 0.03)
            limb = self.ctl.limbs[leg]
            limb.goal = gaits.leg_ik(leg, above, self.dims) + (0.0,)
            self._run(lambda: limb.settled, 6.0, cancel, progress, lambda: 0.4, dict)
            self._run(lambda: False, 0.2, cancel, None, lambda: 1.0, dict)
            limb.lifted = False
            self.ctl.feet[leg] = above
            self.ctl.begin_transition(gait, new_down, first=(leg,))
            self._run(lambda: self.ctl.transition is None, 10.0, cancel, progress, lambda: 0.8, dict)
            self._run(lambda: False, 0.3, cancel, None, lambda: 1.0, dict)
            rep = self._report
            status = "done" if leg in rep.feet_down else "failed"
            return {"status": status, "reason": None if status == "done" else f"{name} is not on the ground",
                    "limb": name, "limb_pose": self._limb_pose(leg), "gait": self.ctl.gait.value,
                    "stability": rep.to_json()}
        return run

    def _do_limb_reach(self, action: dict) -> Callable:
        name, leg = self._limb(action)
        target = tuple(_num(action, k, required=True) for k in ("x", "y", "z"))
        planned, aim = target, self._aim(action, target)
        if aim is not None:
            target = aim
        if max(abs(c) for c in target) > MAX_REACH_M:
            raise ActionRefused(f"over limits: {name} cannot reach {target}: beyond {MAX_REACH_M:g} m of the body")
        # The tools have no contacts: a target under the floor is reached at the floor instead.
        floor_z = self._reach_floor_z()
        clamped = target[2] < floor_z
        target = (target[0], target[1], max(target[2], floor_z))
        if not self.ctl.limbs[leg].lifted:
            raise ActionRefused(f"bad params: {name} is down (walking); limb_lift {name} first")
        try:
            goal = gaits.leg_ik(leg, target, self.dims, tool=TOOL_REACH[leg])
        except IKError as e:
            raise ActionRefused(f"over limits: {name} cannot reach {target}: {e}") from None

        def run(progress, cancel):
            limb = self.ctl.limbs[leg]
            limb.goal = goal
            ok = self._run(lambda: limb.settled, 8.0, cancel, progress, lambda: 0.5, dict)
            self._run(lambda: False, 0.4, cancel, None, lambda: 1.0, dict)
            pose = self._limb_pose(leg)
            err = float(np.linalg.norm(np.subtract(pose["tip"], target)))
            status = "done" if ok and err < 0.03 else "failed"
            result = {"status": status, "reason": None if status == "done" else f"tool tip {err * 1000:.0f} mm from target",
                      "limb": name, "limb_pose": pose, "target": list(target), "at_floor": clamped,
                      "error_m": round(err, 4)}
            if aim is not None:     # how far the robot stood off where the plan had it
                result["aimed_m"] = round(math.hypot(target[0] - planned[0], target[1] - planned[1]), 4)
            return result
        return run

    def _reach_floor_z(self) -> float:
        """The lowest a tool tip goes (body frame): just above the floor."""
        return -(self.ctl.height + self.dims.foot_radius) + 0.015

    def _aim(self, action: dict, planned: tuple) -> Optional[tuple]:
        """A reach with ``aim`` (the map-frame point the plan means the tip to go to, on the thing
        it works on): the body-frame point it is from where the robot stands now, at the height
        planned. The planner's x and y are from where it expected the robot to stand, and a walk
        ends a few centimetres off that, enough for the clamp to miss a small parcel. None when
        there is no aim, or when the point aimed at is out of the limb's reach or more than
        ``AIM_MAX_M`` off the planned one (the plan's point is reached then)."""
        aim = action.get("aim")
        if aim is None:
            return None
        if not (isinstance(aim, (list, tuple)) and len(aim) == 2 and all(
                isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(float(v)) for v in aim)):
            raise ActionRefused(f"bad params: aim must be a map point [x, y] in metres, got {aim!r}")
        x, y, _, yaw = self._pose()
        c, s = math.cos(math.radians(yaw)), math.sin(math.radians(yaw))
        dx, dy = float(aim[0]) - x, float(aim[1]) - y
        point = (dx * c + dy * s, -dx * s + dy * c, planned[2])
        if math.hypot(point[0] - planned[0], point[1] - planned[1]) > AIM_MAX_M:
            return None
        leg = self._limb(action)[1]
        try:
            gaits.leg_ik(leg, (point[0], point[1], max(point[2], self._reach_floor_z())), self.dims,
                         tool=TOOL_REACH[leg])
        except IKError:
            return None
        return point

    def _do_tool(self, action: dict) -> Callable:
        tool, op = action.get("tool"), action.get("op")
        ops = {"clamp": {"open": "open", "close": "closed"}, "scissors": {"open": "open", "close": "closed"},
               "speculum": {"extend": "extended", "retract": "retracted", "open": "extended", "close": "retracted"}}
        if tool not in ops:
            raise ActionRefused(f"bad params: tool must be clamp, scissors or speculum, got {tool!r}")
        if op not in ops[tool]:
            raise ActionRefused(f"bad params: {tool} cannot {op!r}; it can {', '.join(ops[tool])}")
        leg = 1 if tool == "clamp" else 2
        limb = "left_limb" if leg == 1 else "right_limb"
        if not self.ctl.limbs[leg].lifted:
            raise ActionRefused(f"bad params: the {tool} is on {limb}, which is down (walking); limb_lift {limb} first")
        state = ops[tool][op]

        def run(progress, cancel):
            self.ctl.tools[tool] = state
            jid = self._jnt_qpos[tool]
            goal = TOOL_CTRL[tool][state]
            ok = self._run(lambda: abs(float(self.data.qpos[jid]) - goal) < 0.02 * (1 if tool != "speculum" else 0.1),
                           3.0, cancel, progress, lambda: 0.5, dict)
            result = {"status": "done", "reason": None, "tool": tool, "state": state,
                      "position": round(float(self.data.qpos[jid]), 4)}
            if tool == "clamp" and state == "closed":
                result["holding"] = self._grasp()
            elif tool == "clamp" and state == "open" and self.holding is not None:
                result["released"] = self._release()
            elif tool == "scissors" and state == "closed":
                result["cut"] = self._cut()
            if not ok:
                result.update(status="failed", reason=f"{tool} did not reach {state}")
            return result
        return run

    def _near_tool(self, site: str, reach: float) -> Optional[int]:
        """Index of the nearest object within ``reach`` metres of the tool site, or None."""
        p = self.data.site_xpos[self._sites[site]]
        best, best_d = None, reach
        for k, (obj, bid) in enumerate(self._objects):
            d = self._surface_distance(p, k)
            if d <= best_d:
                best, best_d = k, d
        return best

    def _surface_distance(self, p, k: int) -> float:
        obj, bid = self._objects[k]
        rel = np.abs(np.asarray(p) - self.data.xpos[bid]) - np.array([obj.hx, obj.hy, obj.hz])
        return float(np.linalg.norm(np.maximum(rel, 0.0)))

    def _grasp(self) -> Optional[str]:
        """Take hold of the nearest thing whose surface is within 4 cm of the clamp: the jaw grips
        its edge, whatever its size (a parcel, the 危险品), but not furniture (an obstacle) nor what
        is only looked at (a fire, a gap: ``look_only``). Jaws
        closed right after they let a thing go, not moved since, close on the air it fell from,
        even where another thing was set down before it (把所有易燃物搬到a301 took the first one
        again when it closed after setting down the second)."""
        if self._dropped is not None:
            return None
        k = self._near_tool("clamp", 0.04)
        if k is None:
            return None
        obj, bid = self._objects[k]
        if obj.obstacle or obj.look_only:
            return None
        with self._lock:
            mocap = int(self.model.body_mocapid[bid])
            self.holding = obj.name
            self._held = (k, mocap)
            px, py, _ = (float(v) for v in self.data.mocap_pos[mocap])
            self.holding_from = {"x": round(px, 4), "y": round(py, 4), "z": round(float(obj.z), 4),
                                 "floor": self.world.floor}
        return obj.name

    def _carry_held(self) -> None:
        """Keep the held object at the clamp (called under the lock each control step)."""
        k, mocap = self._held
        self.data.mocap_pos[mocap] = self.data.site_xpos[self._sites["clamp"]]

    def _release(self) -> Optional[str]:
        if self.holding is None:
            return None
        with self._lock:
            if self._held is not None:
                k, mocap = self._held
                o = self._objects[k][0]
                self.data.mocap_pos[mocap][2] = o.z + o.hz
                px, py = (float(v) for v in self.data.mocap_pos[mocap][:2])
                key, floor = self._origin[k], self.world.floor
                home = self._spawn[key]
                self._dropped = k
                if floor == key[0] and math.hypot(px - home.x, py - home.y) <= PUT_BACK_M:
                    self.moved.pop(key, None)
                else:
                    self.moved[key] = {"name": o.name, "from": {"x": home.x, "y": home.y, "floor": key[0]},
                                       "to": {"x": round(px, 4), "y": round(py, 4), "z": o.z, "floor": floor}}
            name, self.holding, self._held, self.holding_from = self.holding, None, None, None
        return name

    def _cut(self) -> Optional[str]:
        """Cut the nearest thing within 4 cm of the blade: a wire through, a parcel's wrapping
        open; furniture (an obstacle) and what is only looked at (``look_only``) are not cut."""
        k = self._near_tool("scissors", 0.04)
        if k is None:
            return None
        obj, bid = self._objects[k]
        if obj.obstacle or obj.look_only:
            return None
        self.cut.add(obj.name)
        return obj.name

    # --- perception ----------------------------------------------------------------------------
    def _do_observe(self, action: dict) -> Callable:
        what = action.get("object")
        if what is not None and not isinstance(what, str):
            raise ActionRefused(f"bad params: object must be a name, got {what!r}")

        def run(progress, cancel):
            self._settle(cancel)
            from .camera import detect_objects
            with self._lock:
                dets = detect_objects(self.model, self.data, self.world, "head")
            found = [d for d in dets if what is None or _matches(d, what)]
            result = {"status": "done", "reason": None, "object": what, "detections": dets,
                      "found": bool(found), "matches": found}
            if what is not None and not found:
                result.update(status="failed", reason=f"no {what} in view")
            return result
        return run

    # --- paths ---------------------------------------------------------------------------------
    def _do_follow_path(self, action: dict) -> Callable:
        pts = action.get("waypoints")
        if not isinstance(pts, (list, tuple)):
            raise ActionRefused("bad params: waypoints must be a list of [x, y], [x, y, floor] or "
                                "{x, y[, floor]} (map frame, m)")
        try:
            wps = [_waypoint(p) for p in pts]
        except (TypeError, KeyError, IndexError, ValueError) as e:
            raise ActionRefused("bad params: waypoints must be a list of [x, y], [x, y, floor] or "
                                f"{{x, y[, floor]}} (map frame, m): {e}") from None
        if not wps:
            raise ActionRefused("bad params: follow_path needs at least one waypoint")
        x0, y0 = self._pose()[:2]
        far = [(x, y) for x, y, _ in wps if max(abs(x), abs(y)) > MAX_PATH_M]
        if far:
            raise ActionRefused(f"over limits: waypoint {far[0]} is beyond ±{MAX_PATH_M:g} m of the map origin")
        path_len = sum(math.hypot(b[0] - a[0], b[1] - a[1])
                       for a, b in zip([(x0, y0)] + [w[:2] for w in wps], [w[:2] for w in wps]))
        if path_len > MAX_PATH_M:
            raise ActionRefused(f"over limits: the path is {path_len / 1000:.1f} km long, more than "
                                f"{MAX_PATH_M / 1000:g} km")
        floors = {f for _, _, f in wps if f is not None}
        if floors - {self.world.floor} and self.world.floor is None:
            raise ActionRefused(f"bad params: the {self.world.name} world has no floors to ride to")
        for f in floors - {self.world.floor}:
            if not scene_exists(f):
                raise ActionRefused(f"bad params: there is no floor {f} in the world")
        speed = self._speed(action)
        if speed <= 0:
            raise ActionRefused("bad params: a path at 0 mm/s never arrives; speed_mm_s must be > 0")
        gait = self._check_gait(action.get("gait"))
        v = speed / 1000.0
        self._check_margin(gait, (v, 0.0, 0.0), f"walking at {speed:g} mm/s")
        self._check_margin(gait, (v * 0.7, 0.0, min(0.3, TURN_RATE[gait])), "turning while walking")

        def run(progress, cancel):
            self._speed_mm_s = speed
            self._reset_body_rotation(cancel)
            self._change_gait(gait, cancel)
            # One run of waypoints per floor; between runs the robot rides the elevator (or goes
            # out of the door) into that floor's scene.
            runs: list[tuple[Optional[int], list[tuple[float, float]]]] = []
            for x, y, f in wps:
                f = self.world.floor if f is None else f
                if runs and runs[-1][0] == f:
                    runs[-1][1].append((x, y))
                else:
                    runs.append((f, [(x, y)]))
            lengths = []
            here = np.array(self._pose()[:2])
            for _, pts_ in runs:
                path = [here] + [np.array(p) for p in pts_]
                lengths.append(sum(float(np.linalg.norm(b - a)) for a, b in zip(path, path[1:])))
                here = path[-1]
            total = sum(lengths) or 1.0
            walked, moving, done_len, result = 0.0, 0.0, 0.0, None
            for k, ((floor, pts_), length) in enumerate(zip(runs, lengths)):
                if floor != self.world.floor:
                    self._settle(cancel)
                    self._ride_to(floor, pts_[0])
                result = self._follow(pts_, v, progress, cancel, done_len / total, length / total,
                                      face_end=k == len(runs) - 1)
                walked += result["distance_m"]
                moving += result.pop("moving_s")
                done_len += length
                if result["status"] != "done":
                    break
            result["distance_m"] = round(walked, 4)
            # Measured: the distance walked over the time spent walking (not riding or settling).
            result["speed_mm_s"] = round(1000 * walked / moving, 1) if moving > 0 else 0.0
            result["commanded_speed_mm_s"] = round(speed, 1)
            result["waypoints"] = len(wps)
            result["floor"] = self.world.floor
            return result
        return run

    def _ride_to(self, floor: int, first: tuple[float, float]) -> None:
        """Take the elevator (or the door outside) to ``floor``: the scene becomes that floor's.

        The robot keeps its joints and heading; it stands where it is on the new floor, or at the
        route's first point there when that is elsewhere (leaving the building by the door).
        """
        scene = load_world("outdoor" if floor == 0 else f"floor{floor}")
        x, y, z, yaw = self._pose()
        if math.hypot(first[0] - x, first[1] - y) > 0.5:
            x, y = first
        if self.camera is not None:
            self.camera.close()
        with self._lock:
            joints = {n: float(self.data.qpos[a]) for n, a in self._jnt_qpos.items()}
            quat = self.data.qpos[3:7].copy()
            carried = None
            if self._held is not None:
                # the thing in the clamp rides along: on the new floor where the robot stands,
                # in the clamp, until it is let go
                carried = self._origin[self._held[0]]
                home = self._spawn[carried]
                self.moved[carried] = {"name": home.name, "from": {"x": home.x, "y": home.y, "floor": carried[0]},
                                       "to": {"x": x, "y": y, "z": home.z, "floor": scene.floor}, "carried": True}
            self._load_scene(scene)
            if carried is not None:
                k = self._origin.index(carried)
                self._held = (k, int(self.model.body_mocapid[self._objects[k][1]]))
            for n, v in joints.items():
                self.data.qpos[self._jnt_qpos[n]] = v
            self.data.qpos[0:3] = (x, y, z)
            self.data.qpos[3:7] = quat
            self._mj.mj_forward(self.model, self.data)
        log.info("rode to floor %s (%s)", floor, scene.name)
        if self.camera is not None:
            from .camera import Camera
            self.camera = Camera(self)
            self.camera.start()

    def _follow(self, wps: list[tuple[float, float]], v: float, progress, cancel,
                frac0: float = 0.0, frac_span: float = 1.0, face_end: bool = False) -> dict:
        """Pure pursuit along ``wps``: walk towards a look-ahead point, turning the body into the path;
        with ``face_end``, then turn on the spot to face along the last leg (a short last leg is
        walked sideways before the body has turned into it), which is where task planning
        expects a path to leave the robot facing."""
        x0, y0, _, _ = self._pose()
        path = [np.array([x0, y0])] + [np.array(p) for p in wps]
        seg_len = [float(np.linalg.norm(b - a)) for a, b in zip(path, path[1:])]
        total = sum(seg_len)
        state = {"seg": 0, "walked": 0.0, "last": np.array([x0, y0]), "progress": 0.0, "stalled": False}
        headway = _Headway(float(self.data.time), v)
        look = 0.25

        def done() -> bool:
            x, y, _, yaw = self._pose()
            p = np.array([x, y])
            if headway.blocked(float(self.data.time), state["progress"] * total,
                               float(np.linalg.norm(path[-1] - p))):
                state["stalled"] = True         # pushing at something: blocked here
                return True
            state["walked"] += float(np.linalg.norm(p - state["last"]))
            state["last"] = p
            # Advance past waypoints whose segment we have run to the end of.
            while state["seg"] < len(seg_len) - 1:
                a, b = path[state["seg"]], path[state["seg"] + 1]
                d = b - a
                if seg_len[state["seg"]] < 1e-6 or float((p - a) @ d) / seg_len[state["seg"]] ** 2 >= 1.0 \
                        or np.linalg.norm(p - b) < look:
                    state["seg"] += 1
                else:
                    break
            a, b = path[state["seg"]], path[state["seg"] + 1]
            d = b - a
            L = max(seg_len[state["seg"]], 1e-6)
            t = float(np.clip((p - a) @ d / L ** 2, 0.0, 1.0))
            state["progress"] = (sum(seg_len[:state["seg"]]) + t * L) / total if total > 0 else 1.0
            goal = path[-1]
            to_goal = float(np.linalg.norm(goal - p))
            slow = float(np.hypot(self.ctl.twist[0], self.ctl.twist[1])) < 0.006
            if state["seg"] == len(seg_len) - 1 and to_goal < 0.01 and slow:
                return True
            tl = min(1.0, t + look / L)
            aim = a + d * tl
            if state["seg"] == len(seg_len) - 1 and to_goal < look:
                aim = goal
            vec = aim - p
            bearing = math.atan2(vec[1], vec[0])
            if state["seg"] == len(seg_len) - 1:
                speed = min(v, math.sqrt(2 * 0.6 * self.ctl.MAX_ACCEL * to_goal), 1.5 * to_goal)
            else:
                speed = v
            yaw_r = math.radians(yaw)
            err = _wrap_rad(math.atan2(d[1], d[0]) - yaw_r)
            wz = float(np.clip(1.5 * err, -TURN_RATE[self.ctl.gait], TURN_RATE[self.ctl.gait]))
            rel = _wrap_rad(bearing - yaw_r)
            self.ctl.set_twist(speed * math.cos(rel), speed * math.sin(rel), wz if to_goal > 0.1 else 0.0)
            return False

        t_budget = total / max(v, 0.01) * 2.0 + 10.0
        t0 = self.data.time
        ok = self._run(done, t_budget, cancel, progress, lambda: frac0 + frac_span * state["progress"],
                       lambda: {"distance_m": round(state["walked"], 3), "waypoint": state["seg"]})
        t_moving = self.data.time - t0
        self._settle(cancel)
        legs = [b - a for a, b in zip(path, path[1:]) if float(np.linalg.norm(b - a)) > 1e-6]
        if ok and face_end and legs and not state["stalled"]:
            self._face(math.atan2(legs[-1][1], legs[-1][0]), cancel, progress, lambda: frac0 + frac_span)
        x, y, _, _ = self._pose()
        err = float(np.linalg.norm(path[-1] - np.array([x, y])))
        status = "done" if ok and err < 0.1 and not state["stalled"] else "failed"
        reason = None if status == "done" else f"ended {err:.2f} m from the last waypoint"
        blocked = None
        if state["stalled"]:
            reason = f"blocked: no headway for {STALL_S:g} s, {err:.2f} m from the last waypoint"
            a, b = path[state["seg"]], path[state["seg"] + 1]
            blocked = {"floor": self.world.floor, "points": self._sense(math.atan2(b[1] - a[1], b[0] - a[0]))}
        return {"status": status, "reason": reason, "distance_m": round(state["walked"], 4),
                "error_m": round(err, 4), "waypoints": len(wps), "moving_s": t_moving,
                **({"blocked": blocked} if blocked else {}), **self._pose_result()}

    def _sense(self, heading_rad: float) -> list[list[float]]:
        """Where rays from the body, at its height, along ``heading_rad`` and SENSE_FAN_DEG either
        side of it, first meet the world (walls, furniture, rubble; not the robot nor the floor):
        map-frame points, at most SENSE_RANGE_M away (a range finder's view of what blocks it)."""
        mujoco = self._mj
        x, y, z, _ = self._pose()
        groups = np.array([1, 0, 0, 0, 0, 0], dtype=np.uint8)      # the world's geoms; the robot's are group 1
        gid = np.zeros(1, dtype=np.int32)
        points = []
        n = int(SENSE_FAN_DEG // SENSE_STEP_DEG)
        for k in range(-n, n + 1):
            a = heading_rad + math.radians(k * SENSE_STEP_DEG)
            vec = np.array([math.cos(a), math.sin(a), 0.0])
            with self._lock:
                d = mujoco.mj_ray(self.model, self.data, np.array([x, y, z]), vec, groups, 1, -1, gid)
            if 0 <= d <= SENSE_RANGE_M and gid[0] >= 0:
                points.append([round(float(x + d * vec[0]), 3), round(float(y + d * vec[1]), 3)])
        return points

    # --- what the host's map has in the way ----------------------------------------------------
    def watch(self, blockages) -> int:
        """The blockages on the host's map (robotsim.link: a plan's ``watch``, each ``{"id", "floor",
        "points"}``), to look at while moving: they replace those watched before (what was seen of
        one kept stays). Returns how many are watched; malformed entries are left out."""
        fresh: dict[int, dict] = {}
        for b in blockages if isinstance(blockages, list) else []:
            if not isinstance(b, dict) or isinstance(b.get("id"), bool) or not isinstance(b.get("id"), int) \
                    or isinstance(b.get("floor"), bool) or not isinstance(b.get("floor"), int):
                continue
            pts = [p for p in b.get("points") or [] if isinstance(p, (list, tuple)) and len(p) == 2 and all(
                isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) for v in p)]
            if pts:
                fresh[b["id"]] = {"floor": b["floor"], "points": np.array(pts[:400], dtype=float),
                                  "seen": np.zeros(min(len(pts), 400), dtype=np.int8)}
        with self._watch_lock:
            for bid, w in fresh.items():
                old = self._watched.get(bid)
                if old is not None and old["points"].shape == w["points"].shape \
                        and np.array_equal(old["points"], w["points"]):
                    w["seen"] = old["seen"]
            self._watched = fresh
            return len(fresh)

    def _look_at_watched(self) -> None:
        """Cast a ray to each watched point near enough and inside the fan ahead; note what it saw
        (1 free, -1 still there; a ray stopped short of the point notes nothing)."""
        mujoco = self._mj
        x, y, z, yaw = self._pose()
        here = np.array([x, y])
        groups = np.array([1, 0, 0, 0, 0, 0], dtype=np.uint8)
        gid = np.zeros(1, dtype=np.int32)
        with self._watch_lock:
            watched = [w for w in self._watched.values() if w["floor"] == self.world.floor]
        for w in watched:
            rel = w["points"] - here
            dist = np.hypot(rel[:, 0], rel[:, 1])
            off = np.abs((np.degrees(np.arctan2(rel[:, 1], rel[:, 0])) - yaw + 180.0) % 360.0 - 180.0)
            for k in np.nonzero((dist <= WATCH_RANGE_M) & (dist > 0.05) & (off <= SENSE_FAN_DEG))[0]:
                vec = np.array([rel[k, 0] / dist[k], rel[k, 1] / dist[k], 0.0])
                with self._lock:
                    d = mujoco.mj_ray(self.model, self.data, np.array([x, y, z]), vec, groups, 1, -1, gid)
                if d < 0 or d > dist[k] + WATCH_TOL_M:
                    w["seen"][k] = 1
                elif d >= dist[k] - WATCH_TOL_M:
                    w["seen"][k] = -1

    def take_seen_clear(self) -> list[int]:
        """The watched blockages seen gone (WATCH_CLEAR_SHARE of their points last seen free, at most
        WATCH_THERE_SHARE still there), each once: they are watched no more."""
        with self._watch_lock:
            gone = [bid for bid, w in self._watched.items()
                    if (w["seen"] < 0).sum() <= WATCH_THERE_SHARE * len(w["seen"])
                    and (w["seen"] > 0).sum() >= max(1.0, WATCH_CLEAR_SHARE * len(w["seen"]))]
            for bid in gone:
                del self._watched[bid]
        return gone

    def clear_debris(self) -> int:
        """The rubble of ``debris`` is taken away (a rehearsal: the agent does this on SIGUSR1): out
        of the scene now, and out of every floor built again. Returns how many boxes left the scene."""
        n = 0
        with self._lock:
            for k, key in enumerate(self._origin):
                if isinstance(key, tuple) and key[0] == "debris":
                    mocap = int(self.model.body_mocapid[self._objects[k][1]])
                    self.data.mocap_pos[mocap][2] = -10.0      # under the floor: no ray, contact or camera meets it
                    n += 1
            self.debris = ()
            self._mj.mj_forward(self.model, self.data)
        return n

    def _turn_twist(self, err: float, rate: float, ex: float, ey: float, yaw_deg: float) -> None:
        """Turn by the ``err`` rad left, decelerating so the ramp-limited twist stops on it, while
        stepping back by (ex, ey) (map frame, m) to where the turn began."""
        w = math.copysign(min(rate, math.sqrt(2 * 0.8 * self.ctl.MAX_ANG_ACCEL * abs(err)), 3.0 * abs(err)), err)
        c, s = math.cos(-math.radians(yaw_deg)), math.sin(-math.radians(yaw_deg))
        hold = 0.15 * MAX_SPEED_BY_LEGS[len(self.ctl.down())] / 1000.0
        self.ctl.set_twist(float(np.clip(c * ex - s * ey, -hold, hold)),
                           float(np.clip(s * ex + c * ey, -hold, hold)), w)

    def _face(self, goal: float, cancel, progress, fraction: Callable[[], float]) -> None:
        """Turn on the spot to map heading ``goal`` (rad), holding the position; nothing when the
        body already faces within 1°. At most the rate the path's turning margin was checked at."""
        x0, y0, _, yaw0 = self._pose()
        if abs(_wrap_rad(goal - math.radians(yaw0))) < math.radians(1.0):
            return
        rate = min(0.3, TURN_RATE[self.ctl.gait])

        def done() -> bool:
            x, y, _, yaw = self._pose()
            err = _wrap_rad(goal - math.radians(yaw))
            if abs(err) < math.radians(0.5) and abs(self.ctl.twist[2]) < 0.01:
                return True
            self._turn_twist(err, rate, x0 - x, y0 - y, yaw)
            return False

        err0 = abs(_wrap_rad(goal - math.radians(yaw0)))
        self._run(done, err0 / rate * 1.5 + 8.0, cancel, progress, fraction, dict)
        self.ctl.set_twist(0.0, 0.0, 0.0)
        self._settle(cancel)


def _waypoint(p) -> tuple[float, float, Optional[int]]:
    """(x, y, floor or None) of a waypoint given as [x, y], [x, y, floor] or {x, y[, floor]}.

    Raises ValueError for coordinates that are not finite numbers (strings, booleans, NaN, inf)
    and floors that are not integers."""
    if isinstance(p, dict):
        x, y, f = p["x"], p["y"], p.get("floor")
    elif isinstance(p, (list, tuple)) and 2 <= len(p) <= 3:
        x, y, f = p[0], p[1], (p[2] if len(p) > 2 else None)
    else:
        raise ValueError(f"a waypoint has 2 or 3 parts, got {p!r}")
    for c in (x, y):
        if isinstance(c, bool) or not isinstance(c, (int, float)) or not math.isfinite(c):
            raise ValueError(f"coordinate {c!r} is not a finite number")
    if f is not None and (isinstance(f, bool) or not isinstance(f, (int, float)) or not float(f).is_integer()):
        raise ValueError(f"floor {f!r} is not an integer")
    return float(x), float(y), None if f is None else int(f)


def _measured_speed(cruise, along: float, t_moving: float) -> float:
    """Average speed (m/s) over the cruise window ``((t0, s0), (t1, s1))`` when it lasts at least
    half a second; otherwise (a short walk that never cruises) the distance over the time moving."""
    if cruise is not None:
        (ta, sa), (tb, sb) = cruise
        if tb - ta >= 0.5:
            return (sb - sa) / (tb - ta)
    return along / t_moving if t_moving > 0 else 0.0


# a thing of no kind said (看看有没有东西): any that the clamp could take, as the planner reads it
ANY_THING = ("东西", "物品", "物体", "那个东西", "物件")


def _matches(detection: dict, what: str) -> bool:
    """True when a detection is the object ``what``: by its name, a word it is part of (包裹 for
    可疑包裹) or one it contains, by category (危险品), or any thing for 东西 but furniture and what
    is only looked at (火焰, 门缝): the planner's reading of a thing word (planning names_thing).
    It was the name alone: 看看有没有包裹 failed with the parcel in view."""
    name = detection["object"]
    if what == name or what in detection.get("categories", ()) or (what in name or name in what):
        return True
    return what in ANY_THING and not detection.get("obstacle") and not detection.get("look_only")


def _wrap_rad(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


def main(argv=None) -> int:
    """Command line: run actions (JSON objects, one per argument or per stdin line) and print results."""
    import argparse
    import json
    import sys
    p = argparse.ArgumentParser(prog="python -m robotsim.executor",
                                description="Run spec/robot.md actions on the simulated hexapod.")
    p.add_argument("actions", nargs="*", help='e.g. \'{"type": "walk", "distance_m": 1.0}\' (default: stdin lines)')
    p.add_argument("--world", default=None, help="flat, indoor, floorN or outdoor (default: the indoor start floor)")
    p.add_argument("--realtime-factor", type=float, default=0.0, help="0 = as fast as possible")
    p.add_argument("--render", action="store_true", help="run the head camera and save the last frame")
    p.add_argument("--frame", default="var/robotsim_frame.jpg", help="where --render saves the last JPEG")
    args = p.parse_args(argv)
    logging.basicConfig(level=logging.WARNING)
    lines = args.actions or [line for line in sys.stdin if line.strip()]
    # Every action is parsed before the robot is built: a bad line is a usage error, nothing runs.
    actions = []
    for k, line in enumerate(lines):
        try:
            action = json.loads(line)
        except json.JSONDecodeError as e:
            p.error(f"action {k + 1} is not JSON ({e}): {line.strip()[:80]!r}")
        if not isinstance(action, dict):
            p.error(f"action {k + 1} must be a JSON object, got {line.strip()[:80]!r}")
        action.setdefault("id", f"a{k + 1}")
        actions.append(action)
    try:
        robot = Robot(args.world, render=args.render, realtime_factor=args.realtime_factor)
    except ValueError as e:
        p.error(str(e))
    rc = 0
    try:
        for action in actions:
            try:
                result = robot.execute(action)
            except ActionRefused as e:
                result, rc = {"status": "refused", "reason": e.reason}, 1
            print(json.dumps({"id": action["id"], "type": action.get("type"), **result}, ensure_ascii=False))
        print(json.dumps({"telemetry": robot.telemetry()}, ensure_ascii=False))
        if args.render and robot.camera is not None and robot.camera.wait_frame(10.0):
            from pathlib import Path
            Path(args.frame).parent.mkdir(parents=True, exist_ok=True)
            Path(args.frame).write_bytes(robot.camera_jpeg())
    finally:
        robot.close()
    return rc


if __name__ == "__main__":
    raise SystemExit(main())
