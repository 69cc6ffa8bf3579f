"""planning.tasks.ahead: where the robot will be once what was sent before has run, and the plan
of a command queued behind it made from there."""
import math

import pytest

from interaction.language import parse
from planning.tasks import plan
from planning.tasks.ahead import after
from planning.world import load_world


@pytest.fixture(scope="module")
def world():
    return load_world()


def test_the_actions_still_to_run_move_the_pose_as_the_robot_will():
    """A walk goes its heading from the way the robot faces, a turn turns it, a route ends at its
    last point facing along its last leg (on that point's floor); the running action counts for
    the share it has left; gait, limbs, tips, tools and body height are as the actions leave them."""
    st = {"pose": {"x": 1.0, "y": 2.0, "z": 0.12, "yaw": 90.0}, "floor": 3, "gait": "3+3",
          "limbs": {"left_limb": "down", "right_limb": "down"}, "reach": {"left_limb": None, "right_limb": None}}
    got = after(st, [({"type": "walk", "heading_deg": 0.0, "distance_m": 2.0}, 0.5),     # half left of 2 m
                     ({"type": "turn", "angle_deg": -90.0}, 1.0),
                     ({"type": "walk", "heading_deg": 90.0, "distance_m": 1.0}, 1.0)])   # to the left: north
    assert (got["pose"]["x"], got["pose"]["y"], got["pose"]["yaw"]) == (pytest.approx(1.0), pytest.approx(4.0), pytest.approx(0.0))
    assert st["pose"] == {"x": 1.0, "y": 2.0, "z": 0.12, "yaw": 90.0}          # the state given is left as it was
    got = after(st, [({"type": "follow_path", "waypoints": [[1.0, 5.0, 3], [4.0, 5.0, 5]]}, 1.0),
                     ({"type": "set_gait", "gait": "1+5"}, 1.0), ({"type": "limb_lift", "limb": "left_limb"}, 1.0),
                     ({"type": "limb_reach", "limb": "left_limb", "x": 0.35, "y": 0.0, "z": 0.05}, 1.0),
                     ({"type": "tool", "tool": "clamp", "op": "open"}, 1.0), ({"type": "body_height", "level": "hunker"}, 1.0),
                     ({"type": "observe", "object": "包裹"}, 1.0), ({"type": "wait", "duration_s": 2}, 1.0)])
    assert (got["pose"]["x"], got["pose"]["y"], got["pose"]["yaw"], got["floor"]) == (4.0, 5.0, pytest.approx(0.0), 5)
    assert (got["gait"], got["limbs"]["left_limb"], got["reach"]["left_limb"]) == ("1+5", "lifted", [0.35, 0.0, 0.05])
    assert (got["tools"]["clamp"], got["body"]["height"]) == ("open", "hunker")
    assert after(None, [({"type": "walk", "heading_deg": 0, "distance_m": 1}, 1.0)]) is None
    fresh = after(None, [({"type": "walk", "heading_deg": 0, "distance_m": 1}, 1.0)], start={"x": 7.0, "y": 8.0, "floor": 3})
    assert (fresh["pose"]["x"], fresh["pose"]["y"], fresh["floor"]) == (pytest.approx(8.0), 8.0, 3)   # from the world's start
    held = after(st, [({"type": "tool", "tool": "clamp", "op": "close"}, 1.0, "包裹")])
    assert (held["holding"], held["tools"]["clamp"]) == ("包裹", "closed")
    let_go = after({**st, "holding": "包裹", "holding_from": {"x": 1, "y": 2, "z": 0}},
                   [({"type": "tool", "tool": "clamp", "op": "open"}, 1.0, "包裹")])
    assert let_go["holding"] is None and let_go["holding_from"] is None
    assert after(st, [({"type": "tool", "tool": "clamp", "op": "close"}, 1.0, None)]).get("holding") is None
    odd = after(st, [({"type": "walk", "distance_m": "far"}, 1.0), ({"type": "follow_path", "waypoints": "x"}, 1.0),
                     ({"type": "limb_reach", "limb": "left_limb"}, 1.0)])
    assert odd["pose"]["x"] == 1.0 and odd["pose"]["y"] == 2.0       # actions the agent refuses move nothing


def test_a_command_planned_after_others_starts_where_they_leave_the_robot(world):
    """去a306 behind a walk starts its route at the walk's end (it began where the robot stood when
    it was said, and the robot walked back there first); a turn to face a thing behind a turn is
    measured from the way the robot will face."""
    here = {"pose": {"x": 7.0, "y": 8.0, "z": 0.12, "yaw": 0.0}, "floor": 3}
    ahead = [({"type": "walk", "heading_deg": 0.0, "distance_m": 3.0}, 1.0)]
    route = plan(parse("去a306").to_json(), after(here, ahead), world).to_json()["actions"][0]
    assert route["type"] == "follow_path"
    first = plan(parse("去a306").to_json(), here, world).to_json()["actions"][0]
    assert math.hypot(route["waypoints"][-1][0] - 45.5, route["waypoints"][-1][1] - 3.5) < 0.01
    assert (first["waypoints"] != route["waypoints"]) and route["waypoints"][0][0] >= 10.0 - 0.01
    turned = after(here, [({"type": "turn", "angle_deg": 90.0}, 1.0)])
    to_face = {**parse("转向可疑包裹").to_json(), "needs": []}        # the host's reading (dispatch.facing)
    face = [a for a in plan(to_face, turned, world).to_json()["actions"] if a["type"] == "turn"]
    straight = [a for a in plan(to_face, here, world).to_json()["actions"] if a["type"] == "turn"]
    assert face and straight and face[0]["angle_deg"] == pytest.approx(straight[0]["angle_deg"] - 90.0, abs=0.2)


def test_a_thing_taken_by_a_plan_still_queued_is_put_back_where_it_lay(world):
    """拿起可疑包裹 still queued, then 放回原处: the prediction has the clamp holding the package, and
    where it lay is where the clamp's tip closed on it (the agent reports it only once it has it),
    so the put-back plans a route back there (it had no place to put it back on)."""
    from helpers_tasks import in_front_of

    here = in_front_of(world, "可疑包裹", floor=3)
    parcel = next(o for o in world.objects if o["name"] == "可疑包裹" and o["floor"] == 3)
    taken = plan(parse("拿起可疑包裹").to_json(), here, world).to_json()["actions"]
    st = after(here, [(a, 1.0, "可疑包裹") for a in taken])
    assert st["holding"] == "可疑包裹" and st["holding_from"]["floor"] == 3
    assert math.hypot(st["holding_from"]["x"] - parcel["x"], st["holding_from"]["y"] - parcel["y"]) < 0.25
    assert st["holding_from"]["z"] < 0.1          # it lay on the floor
    walked = after(st, [({"type": "walk", "heading_deg": 180.0, "distance_m": 2.0}, 1.0)])
    back = plan(parse("放回原处").to_json(), walked, world).to_json()["actions"]
    kinds = [a["type"] for a in back]
    assert "tool" in kinds and any(a["type"] == "tool" and a["op"] == "open" for a in back), kinds
    assert kinds[0] in ("walk", "turn", "follow_path"), kinds       # back to where it lay first
