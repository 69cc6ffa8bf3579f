"""Benchmark of the simulated hexapod: real-time factor, rendering cost, achieved vs commanded speed.

Prints three tables:

1. real-time factor (sim seconds per wall second) of physics + control while walking, without
   rendering, against the baseline of bare MuJoCo stepping of the same model in the same run;
2. milliseconds per rendered head-camera frame (RGB + depth, and JPEG encoding);
3. achieved cruise speed against commanded for each gait at 30, 60 and 150 mm/s on flat ground
   (plus the five-legged wave and the four-legged crawl), as a ratio.

``python bench/sim.py [--quick]``; run with ``OMP_NUM_THREADS=1`` on a quiet machine for numbers.
"""
from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import mujoco  # noqa: E402

from robotsim import Robot  # noqa: E402


def rtf(sim_seconds: float, world: str = "flat") -> tuple[float, float]:
    """(controlled RTF, bare-stepping RTF) over ``sim_seconds`` of tripod walking in ``world``."""
    robot = Robot(world, render=False, realtime_factor=0)
    m, d = robot.model, robot.data
    robot.ctl.set_twist(0.06, 0.0, 0.0)
    t0, s0 = time.perf_counter(), d.time
    while d.time - s0 < sim_seconds:
        robot._control_step(pace=False)
    controlled = (d.time - s0) / (time.perf_counter() - t0)
    t0, s0 = time.perf_counter(), d.time
    while d.time - s0 < sim_seconds:
        mujoco.mj_step(m, d)
    bare = (d.time - s0) / (time.perf_counter() - t0)
    return controlled, bare


def render_ms(frames: int) -> tuple[float, float, str]:
    """(ms per RGB+depth frame, ms per JPEG encode, error or '')."""
    robot = Robot("flat", render=False, realtime_factor=0)
    from robotsim.camera import Camera
    cam = Camera(robot)
    try:
        renderer = mujoco.Renderer(robot.model, cam.height, cam.width)
    except Exception as e:
        return float("nan"), float("nan"), f"{type(e).__name__}: {e}"
    cam.render_once(renderer)
    t0 = time.perf_counter()
    for _ in range(frames):
        cam.render_once(renderer)
    frame = (time.perf_counter() - t0) / frames * 1000
    t0 = time.perf_counter()
    for _ in range(frames):
        cam._jpeg = {}
        cam.jpeg(70)
    jpeg = (time.perf_counter() - t0) / frames * 1000
    renderer.close()
    return frame, jpeg, ""


def cruise_speed(gait: str, speed: float, distance: float, lifted: tuple[str, ...] = ()) -> tuple[float, float, str]:
    """(cruise mm/s between 30 % and 80 % of the walk, overall mm/s, status)."""
    robot = Robot("flat", render=False, realtime_factor=0)
    if lifted:
        robot.execute({"id": "g", "type": "set_gait", "gait": "1+5"})
        for limb in lifted:
            robot.execute({"id": "l", "type": "limb_lift", "limb": limb})
    samples = []
    t0 = robot.data.time
    res = robot.execute({"id": "w", "type": "walk", "distance_m": distance, "speed_mm_s": speed, "gait": gait},
                        progress=lambda f, info: samples.append((robot.data.time, info.get("distance_m", 0.0))))
    mid = [(t, s) for t, s in samples if 0.3 * distance <= s <= 0.8 * distance]
    cruise = (mid[-1][1] - mid[0][1]) / (mid[-1][0] - mid[0][0]) * 1000 if len(mid) > 1 else float("nan")
    overall = res["distance_m"] / (robot.data.time - t0) * 1000
    return cruise, overall, res["status"]


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true", help="shorter runs")
    args = p.parse_args(argv)
    sim_s = 10.0 if args.quick else 30.0
    controlled, bare = rtf(sim_s)
    indoor, indoor_bare = rtf(sim_s / 2, "indoor")
    print("real-time factor (physics + control, no rendering)")
    print(f"{'run':<36}{'RTF':>10}")
    print(f"{'bare mj_step, flat (baseline)':<36}{bare:>10.1f}")
    print(f"{'walking 3+3, control 100 Hz, flat':<36}{controlled:>10.1f}")
    print(f"{'bare mj_step, floor 3':<36}{indoor_bare:>10.1f}")
    print(f"{'walking 3+3, control 100 Hz, floor 3':<36}{indoor:>10.1f}")
    print(f"control overhead ratio (controlled / bare): {controlled / bare:.2f}; target RTF >= 5: "
          f"{'met' if min(controlled, indoor) >= 5 else 'NOT met'}\n")
    frame, jpeg, err = render_ms(10 if args.quick else 30)
    print("head camera rendering (320x240, offscreen)")
    if err:
        print(f"  unavailable: {err}\n")
    else:
        print(f"{'RGB + depth frame':<28}{frame:>8.1f} ms  (max {1000 / frame:.1f} Hz)")
        print(f"{'JPEG encode (q70)':<28}{jpeg:>8.1f} ms")
        print(f"ratio frame / JPEG: {frame / jpeg:.1f}\n")
    print("achieved vs commanded speed on flat ground (cruise = between 30 % and 80 % of the walk)")
    print(f"{'gait':<16}{'cmd mm/s':>9}{'cruise':>9}{'overall':>9}{'ratio':>8}  status")
    cases = [(g, v, ()) for g in ("3+3", "2+4", "1+5") for v in (30, 60, 150)]
    cases += [("1+5", 60, ("left_limb",)), ("crawl", 20, ("left_limb", "right_limb"))]
    worst = 0.0
    for gait, v, lifted in cases:
        dist = 0.5 if lifted == ("left_limb", "right_limb") else (0.6 if args.quick else 1.0)
        cruise, overall, status = cruise_speed(gait, v, dist, lifted)
        label = gait + (" (5 legs)" if len(lifted) == 1 else " (4 legs)" if lifted else "")
        worst = max(worst, abs(cruise / v - 1))
        print(f"{label:<16}{v:>9}{cruise:>9.1f}{overall:>9.1f}{cruise / v:>8.3f}  {status}")
    print(f"worst cruise speed error: {worst * 100:.1f} % (target within 10 %)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
