"""Gaits as pure functions, the leg IK, and the static stability they keep."""
import math

import numpy as np
import pytest

from robotsim import gaits, stability
from robotsim.gaits import Gait, GaitError
from robotsim.model import LEG_IDS, HexapodDimensions

DIMS = HexapodDimensions()
STAND = gaits.HEIGHTS["stand"]


def stance(lifted=()):
    return gaits.neutral_stance(gaits.legs_down(lifted), STAND, DIMS)


@pytest.mark.parametrize("gait,swinging", [("3+3", 3), ("2+4", 2), ("1+5", 1)])
def test_six_leg_gaits_swing_the_right_number_of_legs(gait, swinging):
    spec = gaits.gait_spec(gait, LEG_IDS)
    st = stance()
    period = gaits.cycle_period(spec, (0.06, 0, 0), st)
    for k in range(60):
        feet = gaits.foot_targets(spec, (k + 0.5) / 60, (0.06, 0, 0), period, st)
        up = [i for i, p in feet.items() if p[2] > -STAND + 1e-6]
        assert len(up) == swinging


def test_stance_feet_move_back_at_body_speed_and_swing_forward():
    spec = gaits.gait_spec("3+3", LEG_IDS)
    st = stance()
    v = 0.06
    period = gaits.cycle_period(spec, (v, 0, 0), st)
    dt = 0.001
    # Leg 2 stands during the first half of the cycle (legs 1, 3, 5 swing first).
    a = gaits.foot_targets(spec, 0.1, (v, 0, 0), period, st)[2]
    b = gaits.foot_targets(spec, 0.1 + dt / period, (v, 0, 0), period, st)[2]
    assert (b[0] - a[0]) / dt == pytest.approx(-v, rel=1e-3)
    assert a[2] == b[2] == -STAND
    start = gaits.foot_targets(spec, 0.0, (v, 0, 0), period, st)[1]
    end = gaits.foot_targets(spec, 0.4999, (v, 0, 0), period, st)[1]
    assert end[0] > start[0]
    mid = gaits.foot_targets(spec, 0.25, (v, 0, 0), period, st)[1]
    assert mid[2] == pytest.approx(-STAND + 0.035)


def test_zero_twist_without_lift_is_a_stand_at_any_phase():
    for g in ("3+3", "2+4", "1+5"):
        spec = gaits.gait_spec(g, LEG_IDS)
        st = stance()
        for phase in (0.0, 0.3, 0.77):
            feet = gaits.foot_targets(spec, phase, (0, 0, 0), 2.0, st, lift=0.0)
            for i, (x, y, z) in feet.items():
                assert (x, y) == pytest.approx(st.feet[i]) and z == -STAND


def test_turning_in_place_moves_feet_tangentially():
    spec = gaits.gait_spec("3+3", LEG_IDS)
    st = stance()
    wz = 0.4
    period = gaits.cycle_period(spec, (0, 0, wz), st)
    a = gaits.foot_targets(spec, 0.6, (0, 0, wz), period, st)[1]
    b = gaits.foot_targets(spec, 0.61, (0, 0, wz), period, st)[1]
    d = np.subtract(b[:2], a[:2])
    radial = np.array(st.feet[1]) / np.linalg.norm(st.feet[1])
    assert abs(d @ radial) < 1e-4 * 10
    # Counterclockwise body turn: the standing foot sweeps clockwise about the body centre.
    assert np.cross(st.feet[1], d) < 0


def test_gaits_refused_where_statically_unstable():
    with pytest.raises(GaitError, match="five legs"):
        gaits.gait_spec("3+3", gaits.legs_down(("left_limb",)))
    with pytest.raises(GaitError, match="four legs"):
        gaits.gait_spec("2+4", gaits.legs_down(("left_limb", "right_limb")))
    assert gaits.gait_spec("1+5", gaits.legs_down(("left_limb", "right_limb"))).gait is Gait.CRAWL
    with pytest.raises(GaitError, match="unknown gait"):
        gaits.parse_gait("4+2")


@pytest.mark.parametrize("gait,lifted,speed", [
    ("3+3", (), 0.15), ("2+4", (), 0.15), ("1+5", (), 0.15),
    ("1+5", ("left_limb",), 0.1), ("1+5", ("right_limb",), 0.1), ("crawl", ("left_limb", "right_limb"), 0.01),
])
def test_every_gait_keeps_the_com_inside_the_support_polygon(gait, lifted, speed):
    down = gaits.legs_down(lifted)
    spec = gaits.gait_spec(gait, down)
    st = stance(lifted)
    # The centre of mass sits a little ahead of the body centre (head; limbs raised forward).
    com = (0.03, 0.0) if len(lifted) == 2 else (0.01, 0.0)
    st = gaits.neutral_stance(down, STAND, DIMS, com)
    for twist in ((speed, 0, 0), (-speed, 0, 0), (0, speed, 0), (0, 0, 0.0)):
        assert stability.gait_margin(spec, twist, st) > stability.MIN_MARGIN


def test_crawl_sways_the_body_towards_each_support_triangle():
    down = gaits.legs_down(("left_limb", "right_limb"))
    spec = gaits.gait_spec("crawl", down)
    st = stance(("left_limb", "right_limb"))
    for k, (leg,) in enumerate(spec.sequence):
        # In the middle of leg's swing the body has shifted away from it.
        shift = gaits.sway_offset(spec, (k + 0.75) / len(spec.sequence), st)
        assert np.dot(shift, st.feet[leg]) < 0


def test_reposition_steps_one_leg_at_a_time():
    a = {i: (x, y, -STAND) for i, (x, y) in stance().feet.items()}
    b = {i: (x, y, -STAND) for i, (x, y) in stance(("left_limb",)).feet.items()}
    b[1] = a[1]
    order = gaits.swing_order(tuple(a))
    for k in range(101):
        feet = gaits.reposition_targets(a, b, k / 100, order)
        assert sum(1 for p in feet.values() if p[2] > -STAND + 1e-9) <= 1
    assert gaits.reposition_targets(a, b, 1.0, order) == b


def test_leg_ik_inverts_forward_kinematics():
    rng = np.random.default_rng(0)
    for leg in LEG_IDS:
        for _ in range(20):
            pitch = rng.uniform(-0.3, 1.0)
            # Standing postures only: the tibia no steeper than MAX_TIBIA_TUCK.
            knee_min = max(DIMS.knee_range[0], -gaits.MAX_TIBIA_TUCK - pitch) + 0.05
            angles = (rng.uniform(-0.8, 0.8), pitch, rng.uniform(knee_min, -0.6))
            p = gaits.leg_fk(leg, angles, DIMS)
            back = gaits.leg_ik(leg, p, DIMS)
            assert np.allclose(gaits.leg_fk(leg, back, DIMS), p, atol=1e-9)
    with pytest.raises(gaits.IKError, match="out of reach"):
        gaits.leg_ik(1, (1.0, 1.0, -0.1), DIMS)
    hx, hy = gaits.hip_position(3, DIMS)
    with pytest.raises(gaits.IKError, match="tucked"):
        gaits.leg_ik(3, (hx + 0.03, hy - 0.03, -0.11), DIMS)


def test_support_polygon_and_margin():
    hull = stability.convex_hull([(0, 0), (1, 0), (1, 1), (0, 1), (0.5, 0.5)])
    assert len(hull) == 4
    assert stability.polygon_margin((0.5, 0.5), hull) == pytest.approx(0.5)
    assert stability.polygon_margin((0.9, 0.5), hull) == pytest.approx(0.1)
    assert stability.polygon_margin((1.5, 0.5), hull) == pytest.approx(-0.5)
    assert stability.stance_margin([(0, 0), (1, 0)], (0.5, 0.0)) < 0
