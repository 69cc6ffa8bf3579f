"""The MJCF model of the integrated leg–arm hexapod, generated from named dimensions.

Body frame: x forward, y left, z up. Legs are numbered clockwise from above starting at the
front-left (spec/robot.md): 1 front-left, 2 front-right, 3 middle-right, 4 rear-right,
5 rear-left, 6 middle-left. Each leg has hip yaw (``legN_yaw``), hip pitch (``legN_pitch``,
positive lifts the femur) and knee (``legN_knee``, negative bends the tibia down). Legs 1 and 2
are the integrated limbs: they add a wrist (``legN_wrist``) and their tools, the clamp on leg 1
(``clamp``, a hinged jaw) and the scissors (``scissors``, a hinged blade) plus the speculum
(``speculum``, a sliding camera rod) on leg 2. The head carries the RGB-D camera ``head``.

Only the six foot spheres and the body touch the floor, which keeps contacts (and physics) cheap.

``python -m robotsim.model --xml`` prints the model (with the default world).
"""
from __future__ import annotations

import argparse
import math
import sys
from dataclasses import dataclass, field
from typing import Optional, Sequence

LEG_IDS = (1, 2, 3, 4, 5, 6)
LIMB_LEGS = {"left_limb": 1, "right_limb": 2}
# Hip mounting angle of each leg about the body centre (degrees, counterclockwise from +x):
# the hexagon's vertices, numbered clockwise from the front-left.
HIP_ANGLE_DEG = {1: 30.0, 2: -30.0, 3: -90.0, 4: -150.0, 5: 150.0, 6: 90.0}


@dataclass(frozen=True)
class HexapodDimensions:
    """Named dimensions (metres, kilograms, radians) from which the MJCF model is generated."""

    body_radius: float = 0.12          # centre to hip
    body_thickness: float = 0.05
    coxa_length: float = 0.05
    femur_length: float = 0.12
    tibia_length: float = 0.16
    foot_radius: float = 0.015
    wrist_length: float = 0.04
    body_mass: float = 1.6
    coxa_mass: float = 0.05
    femur_mass: float = 0.08
    tibia_mass: float = 0.06
    wrist_mass: float = 0.04
    tool_mass: float = 0.03
    yaw_range: tuple[float, float] = (-1.5, 1.5)
    pitch_range: tuple[float, float] = (-1.2, 2.4)
    knee_range: tuple[float, float] = (-2.6, 0.3)
    wrist_range: tuple[float, float] = (-1.6, 1.6)
    clamp_range: tuple[float, float] = (0.0, 0.9)       # 0 closed, 0.9 open
    scissors_range: tuple[float, float] = (0.0, 0.7)    # 0 closed, 0.7 open
    speculum_range: tuple[float, float] = (0.0, 0.08)   # 0 retracted, 0.08 extended
    joint_kp: float = 40.0
    joint_kv: float = 0.8
    tool_kp: float = 4.0
    friction: float = 1.2
    timestep: float = 0.002
    camera_fovy_deg: float = 60.0

    @property
    def joint_ranges(self) -> dict[str, tuple[float, float]]:
        """Range of each joint kind, keyed by the suffix used in joint names."""
        return {"yaw": self.yaw_range, "pitch": self.pitch_range, "knee": self.knee_range,
                "wrist": self.wrist_range}


@dataclass(frozen=True)
class SceneObject:
    """A world object in the scene: a small static (mocap) body the camera sees and the clamp can lift."""

    name: str
    x: float
    y: float
    hx: float = 0.05                    # half extents (m)
    hy: float = 0.05
    hz: float = 0.05
    rgba: tuple[float, float, float, float] = (0.8, 0.3, 0.1, 1.0)
    shape: str = "box"                  # box | cylinder (radius hx)
    categories: tuple[str, ...] = ()    # broader names it answers to (危险品 for 易燃物 …)
    z: float = 0.0                      # height of its base above the floor
    obstacle: bool = False              # large furniture the robot bumps into (has contacts)
    look_only: bool = False             # seen, never gripped or cut (a fire, a gap in a door)


@dataclass(frozen=True)
class Debris:
    """Rubble the maps do not show (the agent's ``--debris``): a box the robot bumps into, the
    camera sees as 障碍物, the clamp cannot lift. On floor ``floor`` (None: the one the robot starts on)."""

    x: float
    y: float
    hx: float = 0.5
    hy: float = 0.5
    floor: Optional[int] = None

    NAME = "障碍物"
    HEIGHT_M = 0.25
    RGBA = (0.45, 0.38, 0.3, 1.0)

    @classmethod
    def parse(cls, text: str) -> "Debris":
        """``X,Y[,W,D[,FLOOR]]``: the centre and the width (x) and depth (y) in metres (1 m square
        unless given), on floor FLOOR (default: the floor the robot starts on)."""
        try:
            parts = [float(v) for v in text.split(",")]
        except ValueError:
            parts = []
        if len(parts) not in (2, 4, 5) or not all(math.isfinite(v) for v in parts):
            raise ValueError(f"debris is X,Y[,W,D[,FLOOR]] in metres, got {text!r}")
        x, y, w, d = (parts + [1.0, 1.0])[:4]
        if not (0 < w <= 50 and 0 < d <= 50):
            raise ValueError(f"debris width and depth must be > 0 and ≤ 50 m, got {w:g} × {d:g}")
        floor = int(parts[4]) if len(parts) == 5 else None
        return cls(x, y, w / 2, d / 2, floor)

    def scene_object(self) -> SceneObject:
        return SceneObject(self.NAME, self.x, self.y, self.hx, self.hy, self.HEIGHT_M / 2, self.RGBA, obstacle=True)


@dataclass(frozen=True)
class Wall:
    """An axis-aligned wall box: centre (x, y), half sizes (hx, hy), height h."""

    x: float
    y: float
    hx: float
    hy: float
    h: float = 0.5


@dataclass
class WorldScene:
    """What the MuJoCo scene contains besides the robot: floor extent, walls and objects."""

    name: str = "flat"
    floor_half_size: float = 20.0
    walls: list[Wall] = field(default_factory=list)
    objects: list[SceneObject] = field(default_factory=list)
    start: tuple[float, float, float] = (0.0, 0.0, 0.0)   # x, y, yaw (deg)
    floor: Optional[int] = None                          # indoor floor number, 0 outdoors
    centre: tuple[float, float] = (0.0, 0.0)             # centre of the floor plane


def default_world() -> WorldScene:
    """A flat floor with a few objects to observe and pick up."""
    return WorldScene(
        name="flat",
        objects=[
            SceneObject("箱子", 2.0, 0.0, 0.15, 0.15, 0.15, (0.6, 0.4, 0.2, 1.0)),
            SceneObject("可疑包裹", 1.5, 0.9, 0.03, 0.03, 0.03, (0.2, 0.2, 0.7, 1.0), categories=("危险品",)),
            SceneObject("防爆罐", -1.5, 1.0, 0.12, 0.12, 0.20, (0.3, 0.3, 0.3, 1.0), "cylinder"),
            SceneObject("电线", 3.0, -1.0, 0.3, 0.01, 0.01, (0.9, 0.1, 0.1, 1.0)),
        ],
    )


def _f(*xs: float) -> str:
    return " ".join(f"{x:.5g}" for x in xs)


def _leg_xml(i: int, d: HexapodDimensions) -> str:
    a = math.radians(HIP_ANGLE_DEG[i])
    hx, hy = d.body_radius * math.cos(a), d.body_radius * math.sin(a)
    r = 0.012
    n = f"leg{i}"
    tibia_geom = (f'<geom name="{n}_tibia" type="capsule" fromto="0 0 0 {d.tibia_length:.4g} 0 0" '
                  f'size="{r * 0.8:.4g}" mass="{d.tibia_mass}" class="link"/>')
    if i in LIMB_LEGS.values():
        end = _limb_end_xml(i, d)
        foot = (f'<body name="{n}_wrist_link" pos="{d.tibia_length:.4g} 0 0">'
                f'<joint name="{n}_wrist" axis="0 -1 0" range="{_f(*d.wrist_range)}"/>'
                f'<geom name="{n}_foot" type="sphere" size="{d.foot_radius}" mass="{d.wrist_mass}" class="foot"/>'
                f'<site name="{n}_foot" size="0.005"/>'
                f'{end}</body>')
    else:
        foot = (f'<geom name="{n}_foot" type="sphere" pos="{d.tibia_length:.4g} 0 0" size="{d.foot_radius}" '
                f'mass="0.01" class="foot"/><site name="{n}_foot" pos="{d.tibia_length:.4g} 0 0" size="0.005"/>')
    return f"""
      <body name="{n}_coxa" pos="{_f(hx, hy, 0)}" euler="0 0 {math.radians(HIP_ANGLE_DEG[i]):.5g}">
        <joint name="{n}_yaw" axis="0 0 1" range="{_f(*d.yaw_range)}"/>
        <geom type="capsule" fromto="0 0 0 {d.coxa_length:.4g} 0 0" size="{r}" mass="{d.coxa_mass}" class="link"/>
        <body name="{n}_femur" pos="{d.coxa_length:.4g} 0 0">
          <joint name="{n}_pitch" axis="0 -1 0" range="{_f(*d.pitch_range)}"/>
          <geom type="capsule" fromto="0 0 0 {d.femur_length:.4g} 0 0" size="{r}" mass="{d.femur_mass}" class="link"/>
          <body name="{n}_tibia" pos="{d.femur_length:.4g} 0 0">
            <joint name="{n}_knee" axis="0 -1 0" range="{_f(*d.knee_range)}"/>
            {tibia_geom}
            {foot}
          </body>
        </body>
      </body>"""


def _limb_end_xml(i: int, d: HexapodDimensions) -> str:
    """The tool end of an integrated limb, beyond the wrist joint (pointing along the tibia)."""
    w = d.wrist_length
    if i == 1:
        return (f'<geom type="box" pos="{w / 2:.4g} 0 0" size="{_f(w / 2, 0.012, 0.008)}" mass="{d.tool_mass}" class="link"/>'
                f'<geom type="box" pos="{w + 0.02:.4g} 0 -0.006" size="0.02 0.01 0.003" mass="0.005" class="link"/>'
                f'<body name="clamp_jaw" pos="{w:.4g} 0 0.004">'
                f'<joint name="clamp" axis="0 -1 0" range="{_f(*d.clamp_range)}"/>'
                f'<geom type="box" pos="0.02 0 0.003" size="0.02 0.01 0.003" mass="0.005" class="link"/>'
                f'</body><site name="clamp" pos="{w + 0.025:.4g} 0 0" size="0.006"/>')
    return (f'<geom type="box" pos="{w / 2:.4g} 0 0" size="{_f(w / 2, 0.012, 0.008)}" mass="{d.tool_mass}" class="link"/>'
            f'<geom type="box" pos="{w + 0.02:.4g} 0.004 0" size="0.02 0.002 0.006" mass="0.004" class="link"/>'
            f'<body name="scissors_blade" pos="{w:.4g} -0.004 0">'
            f'<joint name="scissors" axis="0 0 1" range="{_f(-d.scissors_range[1], d.scissors_range[0])}"/>'
            f'<geom type="box" pos="0.02 0 0" size="0.02 0.002 0.006" mass="0.004" class="link"/>'
            f'</body><site name="scissors" pos="{w + 0.02:.4g} 0 0" size="0.006"/>'
            f'<body name="speculum_rod" pos="0.01 0 0.014">'
            f'<joint name="speculum" type="slide" axis="1 0 0" range="{_f(*d.speculum_range)}"/>'
            f'<geom type="capsule" fromto="0 0 0 {w:.4g} 0 0" size="0.004" mass="0.005" class="link" rgba="0.7 0.7 0.7 1"/>'
            f'<camera name="speculum" pos="{w:.4g} 0 0" xyaxes="0 -1 0 0 0 1" fovy="70"/>'
            f'<site name="speculum" pos="{w:.4g} 0 0" size="0.005"/></body>')


def joint_names() -> list[str]:
    """Names of all actuated joints, in actuator order."""
    names = []
    for i in LEG_IDS:
        names += [f"leg{i}_yaw", f"leg{i}_pitch", f"leg{i}_knee"]
    names += ["leg1_wrist", "leg2_wrist", "clamp", "scissors", "speculum"]
    return names


def _actuators_xml(d: HexapodDimensions) -> str:
    lines = []
    for j in joint_names():
        if j in ("clamp", "scissors", "speculum"):
            rng = {"clamp": d.clamp_range, "scissors": (-d.scissors_range[1], d.scissors_range[0]),
                   "speculum": d.speculum_range}[j]
            kp = d.tool_kp * (25.0 if j == "speculum" else 1.0)
            lines.append(f'<position name="{j}" joint="{j}" kp="{kp:.4g}" kv="{0.05 * kp:.4g}" '
                         f'ctrlrange="{_f(*rng)}"/>')
        else:
            rng = d.joint_ranges[j.split("_")[1]]
            lines.append(f'<position name="{j}" joint="{j}" kp="{d.joint_kp}" kv="{d.joint_kv}" '
                         f'ctrlrange="{_f(*rng)}" forcerange="-4 4"/>')
    return "\n    ".join(lines)


def _world_xml(world: WorldScene) -> str:
    parts = []
    for k, w in enumerate(world.walls):
        parts.append(f'<geom name="wall{k}" type="box" pos="{_f(w.x, w.y, w.h / 2)}" '
                     f'size="{_f(w.hx, w.hy, w.h / 2)}" class="wall"/>')
    for k, o in enumerate(world.objects):
        size = _f(o.hx, o.hz) if o.shape == "cylinder" else _f(o.hx, o.hy, o.hz)
        cls = "wall" if o.obstacle else "object"
        parts.append(f'<body name="obj{k}" mocap="true" pos="{_f(o.x, o.y, o.z + o.hz)}">'
                     f'<geom name="obj{k}" type="{o.shape}" size="{size}" rgba="{_f(*o.rgba)}" class="{cls}"/>'
                     f'</body>')
    return "\n    ".join(parts)


def build_mjcf(dims: Optional[HexapodDimensions] = None, world: Optional[WorldScene] = None) -> str:
    """The complete MJCF (robot + world) as a string; loads on its own with ``MjModel.from_xml_string``."""
    d = dims or HexapodDimensions()
    world = world or default_world()
    sx, sy, syaw = world.start
    z0 = 0.11 + d.foot_radius
    hexagon = []
    for k in range(6):
        a = math.radians(30 + 60 * k)
        hexagon.append((d.body_radius * math.cos(a), d.body_radius * math.sin(a)))
    body_geoms = "\n      ".join(
        f'<geom type="capsule" fromto="{_f(x0, y0, 0, x1, y1, 0)}" size="{d.body_thickness / 2:.4g}" '
        f'mass="{d.body_mass * 0.4 / 6:.4g}" class="shell"/>'
        for (x0, y0), (x1, y1) in zip(hexagon, hexagon[1:] + hexagon[:1]))
    legs = "".join(_leg_xml(i, d) for i in LEG_IDS)
    fs = world.floor_half_size
    return f"""<mujoco model="hexapod">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="{d.timestep}" integrator="implicitfast" cone="pyramidal"/>
  <size memory="8M"/>
  <visual>
    <global offwidth="640" offheight="480"/><quality shadowsize="0"/>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.5 0.5 0.5" specular="0.1 0.1 0.1"/>
  </visual>
  <default>
    <joint damping="0.05" armature="0.002"/>
    <geom contype="0" conaffinity="0" group="1" rgba="0.25 0.3 0.35 1"/>
    <default class="link"><geom rgba="0.85 0.6 0.1 1"/></default>
    <default class="shell"><geom contype="2" conaffinity="0" rgba="0.2 0.25 0.3 1"/></default>
    <default class="foot"><geom contype="2" conaffinity="0" condim="3" friction="{d.friction} 0.01 0.001" rgba="0.1 0.1 0.1 1"/></default>
    <default class="wall"><geom contype="1" conaffinity="2" group="0" rgba="0.8 0.8 0.75 1"/></default>
    <default class="object"><geom contype="0" conaffinity="0" group="0"/></default>
  </default>
  <asset>
    <texture name="sky" type="skybox" builtin="gradient" width="64" height="64" rgb1="0.75 0.82 0.9" rgb2="0.35 0.45 0.55"/>
    <texture name="grid" type="2d" builtin="checker" width="128" height="128" rgb1="0.62 0.62 0.58" rgb2="0.74 0.74 0.7"/>
    <material name="floor" texture="grid" texrepeat="{2 * fs:.0f} {2 * fs:.0f}" emission="0.3"/>
  </asset>
  <worldbody>
    <light name="sun" pos="0 0 6" dir="0 0 -1" directional="true" diffuse="0.8 0.8 0.8"/>
    <geom name="floor" type="plane" pos="{_f(world.centre[0], world.centre[1], 0)}" size="{_f(fs, fs, 0.1)}" material="floor" contype="1" conaffinity="2" group="0"
          friction="{d.friction} 0.01 0.001"/>
    {_world_xml(world)}
    <body name="body" pos="{_f(sx, sy, z0)}" euler="0 0 {math.radians(syaw):.5g}">
      <freejoint name="root"/>
      <site name="imu" size="0.01"/>
      <geom name="core" type="cylinder" size="{_f(d.body_radius * 0.9, d.body_thickness / 2)}" mass="{d.body_mass * 0.6:.4g}" class="shell"/>
      {body_geoms}
      <body name="head" pos="{_f(d.body_radius + 0.01, 0, d.body_thickness / 2 + 0.03)}">
        <geom type="box" size="0.02 0.04 0.02" mass="0.05" rgba="0.1 0.1 0.1 1"/>
        <camera name="head" pos="0.021 0 0" xyaxes="0 -1 0 0 0 1" fovy="{d.camera_fovy_deg}"/>
      </body>{legs}
    </body>
  </worldbody>
  <actuator>
    {_actuators_xml(d)}
  </actuator>
</mujoco>
"""


def main(argv: Optional[Sequence[str]] = None) -> int:
    """Command line: ``--xml`` prints the MJCF; ``--check`` loads it and prints a summary."""
    p = argparse.ArgumentParser(prog="python -m robotsim.model", description=__doc__.splitlines()[0])
    p.add_argument("--xml", action="store_true", help="print the MJCF model")
    p.add_argument("--check", action="store_true", help="load the model in MuJoCo and print its size")
    p.add_argument("--world", default="flat", help="flat, indoor, floorN or outdoor (default: flat)")
    args = p.parse_args(argv)
    from .world import load_world
    try:
        scene = load_world(args.world)
    except ValueError as e:
        p.error(str(e))
    xml = build_mjcf(world=scene)
    if args.check or not args.xml:
        import mujoco
        m = mujoco.MjModel.from_xml_string(xml)
        print(f"nbody={m.nbody} njnt={m.njnt} nu={m.nu} ngeom={m.ngeom} timestep={m.opt.timestep}",
              file=sys.stderr)
    if args.xml:
        sys.stdout.write(xml)
    return 0


if __name__ == "__main__":
    sys.exit(main())
