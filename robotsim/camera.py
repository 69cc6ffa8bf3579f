"""The head RGB-D camera: offscreen rendering in its own thread, and object detection in view.

:class:`Camera` renders RGB and depth from a private copy of the simulation state at
``fps`` (wall clock), so rendering never holds the physics lock for long and never crashes the
robot: if no OpenGL backend (``MUJOCO_GL=egl``, or ``osmesa`` with libosmesa6) works, frames stay
None and the reason is logged and kept in ``Camera.error``. :func:`detect_objects` reports the
world objects the head camera sees, from the scene geometry (field of view and line of sight).
"""
from __future__ import annotations

import io
import logging
import math
import threading
import time
from typing import Optional

import numpy as np

log = logging.getLogger(__name__)

WIDTH, HEIGHT = 320, 240
MAX_RANGE_M = 8.0


class Camera:
    """Renders the head camera at ``fps`` Hz into a latest-wins buffer (JPEG on demand)."""

    def __init__(self, robot, fps: float = 6.0, width: int = WIDTH, height: int = HEIGHT, camera: str = "head"):
        import mujoco
        self._mj = mujoco
        self._robot = robot
        self.fps = float(fps)
        self.width, self.height = width, height
        self.camera = camera
        self._data = mujoco.MjData(robot.model)
        self._rgb: Optional[np.ndarray] = None
        self._depth: Optional[np.ndarray] = None
        self._jpeg: dict[int, bytes] = {}
        self._pose: Optional[tuple[np.ndarray, np.ndarray]] = None
        self._frame_lock = threading.Lock()
        self._closed = threading.Event()
        self._thread: Optional[threading.Thread] = None
        self.error: Optional[str] = None
        self.frames = 0
        self.render_ms = 0.0
        self.frame_time: Optional[float] = None     # sim time of the latest frame

    def start(self) -> None:
        self._thread = threading.Thread(target=self._loop, name="robotsim-camera", daemon=True)
        self._thread.start()

    def close(self) -> None:
        self._closed.set()
        if self._thread is not None:
            self._thread.join(timeout=2.0)

    def _loop(self) -> None:
        try:
            renderer = self._mj.Renderer(self._robot.model, self.height, self.width)
        except Exception as e:  # any backend failure: the robot runs on without a camera
            self.error = f"offscreen rendering unavailable ({type(e).__name__}: {e})"
            log.warning("camera off: %s", self.error)
            return
        try:
            period = 1.0 / self.fps
            while not self._closed.is_set():
                t0 = time.perf_counter()
                try:
                    self.render_once(renderer)
                except Exception as e:
                    self.error = f"rendering failed ({type(e).__name__}: {e})"
                    log.warning("camera off: %s", self.error)
                    return
                self.render_ms = (time.perf_counter() - t0) * 1000.0
                self._closed.wait(max(0.0, period - (time.perf_counter() - t0)))
        finally:
            renderer.close()

    def render_once(self, renderer) -> None:
        """Copy the state under the robot's lock, then render RGB and depth outside it."""
        robot, d = self._robot, self._data
        with robot._lock:
            d.qpos[:] = robot.data.qpos
            d.mocap_pos[:] = robot.data.mocap_pos
            d.mocap_quat[:] = robot.data.mocap_quat
            d.time = robot.data.time
        self._mj.mj_kinematics(robot.model, d)
        self._mj.mj_camlight(robot.model, d)
        cid = self._mj.mj_name2id(robot.model, self._mj.mjtObj.mjOBJ_CAMERA, self.camera)
        cam_pos, cam_mat = d.cam_xpos[cid].copy(), d.cam_xmat[cid].reshape(3, 3).copy()
        renderer.update_scene(d, camera=self.camera)
        rgb = renderer.render().copy()
        renderer.enable_depth_rendering()
        renderer.update_scene(d, camera=self.camera)
        depth = renderer.render().copy()
        renderer.disable_depth_rendering()
        with self._frame_lock:
            self._rgb, self._depth, self._jpeg = rgb, depth, {}
            self._pose = (cam_pos, cam_mat)
            self.frames += 1
            self.frame_time = float(d.time)

    def intrinsics(self) -> dict:
        """Pinhole intrinsics of the rendered images (pixels): fx, fy, cx, cy, width, height."""
        fovy = math.radians(float(self._robot.model.cam_fovy[
            self._mj.mj_name2id(self._robot.model, self._mj.mjtObj.mjOBJ_CAMERA, self.camera)]))
        f = self.height / 2 / math.tan(fovy / 2)
        return {"fx": f, "fy": f, "cx": (self.width - 1) / 2, "cy": (self.height - 1) / 2,
                "width": self.width, "height": self.height}

    def frame(self) -> Optional[dict]:
        """The latest RGB-D frame with the camera pose it was taken from, for mapping (or None).

        Keys: ``t`` (sim time), ``rgb`` (H×W×3 uint8), ``depth`` (H×W float32, metres along the
        optical axis), ``position`` (map frame), ``rotation`` (3×3, columns = camera x right,
        y up, z backwards, the OpenGL convention MuJoCo uses) and the ``intrinsics``.
        """
        with self._frame_lock:
            if self._rgb is None:
                return None
            rgb, depth, (pos, mat), t = self._rgb, self._depth, self._pose, self.frame_time
        return {"t": t, "rgb": rgb, "depth": depth, "position": pos, "rotation": mat,
                "intrinsics": self.intrinsics()}

    def rgb(self) -> Optional[np.ndarray]:
        with self._frame_lock:
            return self._rgb

    def depth(self) -> Optional[np.ndarray]:
        with self._frame_lock:
            return self._depth

    def jpeg(self, quality: int = 70) -> Optional[bytes]:
        """The latest RGB frame as JPEG bytes (encoded once per frame and quality), or None."""
        with self._frame_lock:
            rgb, cached = self._rgb, self._jpeg.get(quality)
        if rgb is None:
            return None
        if cached is not None:
            return cached
        from PIL import Image
        buf = io.BytesIO()
        Image.fromarray(rgb).save(buf, format="JPEG", quality=int(quality))
        data = buf.getvalue()
        with self._frame_lock:
            if self._rgb is rgb:
                self._jpeg[quality] = data
        return data

    def wait_frame(self, timeout: float = 10.0) -> bool:
        """Block until a first frame exists (or rendering failed); True when there is one."""
        t_end = time.perf_counter() + timeout
        while time.perf_counter() < t_end:
            if self.rgb() is not None:
                return True
            if self.error is not None or (self._thread is not None and not self._thread.is_alive()):
                return False
            time.sleep(0.02)
        return False


def detect_objects(model, data, world, camera: str = "head", max_range: float = MAX_RANGE_M) -> list[dict]:
    """World objects in the camera's field of view with a clear line of sight.

    Each detection: ``object`` (name), ``categories``, ``distance_m`` (from the camera to the
    object's centre), ``bearing_deg`` (counterclockwise from the camera's axis, + = left),
    ``elevation_deg``, ``position`` (map frame x, y, z) and ``pixel`` (its centre in the
    rendered image, u right and v down from the top-left, always inside the image: an object only
    partly in view gets the nearest point of its visible part) and ``bbox`` [u0, v0, u1, v1] (its
    visible part). Objects no part of which falls inside the image are left out. Call under the
    simulation lock.
    """
    import mujoco
    cid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, camera)
    cam_pos = data.cam_xpos[cid].copy()
    cam_mat = data.cam_xmat[cid].reshape(3, 3)
    fovy = math.radians(model.cam_fovy[cid])
    aspect = WIDTH / HEIGHT
    half_h = math.atan(math.tan(fovy / 2) * aspect)
    half_v = fovy / 2
    # MuJoCo cameras look along -z with +x right and +y up.
    fwd, right, up = -cam_mat[:, 2], cam_mat[:, 0], cam_mat[:, 1]
    world_only = np.array([1, 0, 0, 0, 0, 0], dtype=np.uint8)
    geomid = np.zeros(1, dtype=np.int32)
    out = []
    for k, obj in enumerate(world.objects):
        bid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, f"obj{k}")
        gid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, f"obj{k}")
        centre = data.xpos[bid].copy()
        rel = centre - cam_pos
        dist = float(np.linalg.norm(rel))
        if dist < 1e-6 or dist > max_range:
            continue
        ahead = float(rel @ fwd)
        if ahead <= 0:
            continue
        bearing = math.atan2(-float(rel @ right), ahead)
        elev = math.atan2(float(rel @ up), ahead)
        # Allow for the object's size: it is in view if part of it is inside the frustum.
        slack = math.atan2(max(obj.hx, obj.hy, obj.hz), ahead)
        if abs(bearing) > half_h + slack or abs(elev) > half_v + slack:
            continue
        if not _line_of_sight(model, data, cam_pos, obj, centre, gid, world_only, geomid):
            continue
        box = _image_box(obj, centre, cam_pos, fwd, right, up, HEIGHT / 2 / math.tan(half_v))
        if box is None:
            continue
        u0, v0, u1, v1, (u, v) = box
        out.append({"object": obj.name, "categories": list(obj.categories), "obstacle": bool(obj.obstacle),
                    "look_only": bool(obj.look_only), "distance_m": round(dist, 3),
                    "bearing_deg": round(math.degrees(bearing), 2), "elevation_deg": round(math.degrees(elev), 2),
                    "position": [round(float(v_), 3) for v_ in centre], "pixel": [round(u, 1), round(v, 1)],
                    "bbox": [round(u0, 1), round(v0, 1), round(u1, 1), round(v1, 1)]})
    out.sort(key=lambda d: d["distance_m"])
    return out


def _image_box(obj, centre, cam_pos, fwd, right, up, f: float):
    """The object's box as seen in the image, or None when none of it is inside the frame.

    Returns (u0, v0, u1, v1, pixel): the projected bounding box of its corners cut to the image
    (pixel-centre coordinates, u right and v down from the top-left, within 0..W-1 × 0..H-1) and
    the pixel of its centre, moved into that visible box when the centre itself is out of frame.
    Corners behind the camera project to the image edge on their side.
    """
    us, vs = [], []
    for dx in (-obj.hx, obj.hx):
        for dy in (-obj.hy, obj.hy):
            for dz in (-obj.hz, obj.hz):
                rel = centre + np.array([dx, dy, dz]) - cam_pos
                ahead = max(float(rel @ fwd), 1e-3)
                us.append((WIDTH - 1) / 2 + f * float(rel @ right) / ahead)
                vs.append((HEIGHT - 1) / 2 - f * float(rel @ up) / ahead)
    u0, u1 = max(min(us), 0.0), min(max(us), WIDTH - 1.0)
    v0, v1 = max(min(vs), 0.0), min(max(vs), HEIGHT - 1.0)
    if u0 > u1 or v0 > v1:
        return None
    rel = centre - cam_pos
    ahead = float(rel @ fwd)
    u = (WIDTH - 1) / 2 + f * float(rel @ right) / ahead
    v = (HEIGHT - 1) / 2 - f * float(rel @ up) / ahead
    return u0, v0, u1, v1, (min(max(u, u0), u1), min(max(v, v0), v1))


def _line_of_sight(model, data, cam_pos, obj, centre, gid, groups, geomid) -> bool:
    """True if a ray from the camera to the object's centre or top first hits the object itself."""
    import mujoco
    for target in (centre, centre + np.array([0.0, 0.0, obj.hz * 0.9])):
        vec = target - cam_pos
        n = float(np.linalg.norm(vec))
        hit = mujoco.mj_ray(model, data, cam_pos, vec / n, groups, 1, -1, geomid)
        if hit >= 0 and int(geomid[0]) == gid:
            return True
    return False
