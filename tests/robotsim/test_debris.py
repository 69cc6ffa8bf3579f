"""Rubble the map does not show (the agent's --debris): the robot bumps into it, stops pushing at it
and says where it is; the camera sees it."""
import math

import pytest

from robotsim.executor import STALL_S, Robot
from robotsim.model import Debris


def test_a_route_through_debris_stops_at_it_and_says_where_it_is():
    """On the default floor, 1.8 m of debris across the corridor 3 m east of the start: a route east
    along the corridor fails in front of it once it has made no headway for STALL_S, not when its
    time is up, with the points where rays from the body met it; a look ahead names it 障碍物."""
    with Robot("indoor", render=True, realtime_factor=0, debris=(Debris.parse("10,8,0.8,1.8"),)) as robot:
        x0, y0 = robot.world.start[:2]
        res = robot.execute({"id": "f", "type": "follow_path", "waypoints": [[x0, y0], [x0 + 7, y0]]})
        look = robot.execute({"id": "o", "type": "observe", "object": "障碍物"})
    assert res["status"] == "failed" and res["reason"].startswith(f"blocked: no headway for {STALL_S:g} s"), res
    assert 8.5 < res["pose"]["x"] < 9.6, res["pose"]
    assert res["duration_s"] < 2.4 / 0.06 + STALL_S + 5, res     # it walked 2.4 m, then pushed for STALL_S
    pts = res["blocked"]["points"]
    assert res["blocked"]["floor"] == 3 and len(pts) > 10
    assert all(abs(x - 9.6) < 0.02 and 7.1 <= y <= 8.9 for x, y in pts), pts       # the debris' west face
    assert look["status"] == "done" and look["found"], look


def test_a_walk_into_debris_stops_and_says_where_it_is():
    robot = Robot("indoor", render=False, realtime_factor=0, debris=(Debris.parse("8.5,8,0.4,1.8"),))
    res = robot.execute({"id": "w", "type": "walk", "distance_m": 3.0})
    assert res["status"] == "failed" and res["reason"].startswith("blocked: no headway") and "of 3.000 m" in res["reason"]
    assert res["blocked"]["points"] and all(abs(x - 8.3) < 0.02 for x, _ in res["blocked"]["points"]), res["blocked"]


def test_a_walk_and_a_route_on_a_clear_floor_say_nothing_is_in_the_way():
    robot = Robot("indoor", render=False, realtime_factor=0)
    x0, y0 = robot.world.start[:2]
    res = robot.execute({"id": "f", "type": "follow_path", "waypoints": [[x0 + 1.5, y0]]})
    assert res["status"] == "done" and "blocked" not in res, res
    res = robot.execute({"id": "w", "type": "walk", "distance_m": 0.5, "speed_mm_s": 10})     # slow is not blocked
    assert res["status"] == "done" and "blocked" not in res, res
    assert math.hypot(res["pose"]["x"] - (x0 + 2.0), res["pose"]["y"] - y0) < 0.1, res["pose"]


def test_watched_rubble_is_seen_gone_once_taken_away_and_not_while_it_is_there():
    """The robot watches a blockage (the points a blocked walk saw) as the host's map has it. Walking
    back towards it while it is there sees it still there; once the rubble is taken away
    (clear_debris, the agent's SIGUSR1) the same walk sees it gone, once: it is watched no more.
    A floor built again has no rubble either."""
    robot = Robot("indoor", render=False, realtime_factor=0, debris=(Debris.parse("8.5,8,0.4,1.8"),))
    blocked = robot.execute({"id": "w", "type": "walk", "distance_m": 3.0})["blocked"]
    assert robot.watch([{"id": 7, **blocked}, {"id": "x", "floor": 3, "points": [[1, 1]]},
                        {"id": 8, "floor": 3, "points": [["a", 1]]}]) == 1       # malformed ones left out
    robot.execute({"id": "b", "type": "walk", "distance_m": 0.5, "direction": "backward"})
    robot.execute({"id": "f", "type": "walk", "distance_m": 0.3})
    assert robot.take_seen_clear() == []
    assert robot.clear_debris() == 1
    robot.execute({"id": "b2", "type": "walk", "distance_m": 0.3, "direction": "backward"})
    robot.execute({"id": "f2", "type": "walk", "distance_m": 0.3})
    assert robot.take_seen_clear() == [7] and robot.take_seen_clear() == []
    res = robot.execute({"id": "w2", "type": "walk", "distance_m": 1.5})     # the way is clear now
    assert res["status"] == "done" and "blocked" not in res, res
    assert robot.debris == ()


def test_debris_is_on_its_floor_only():
    robot = Robot("indoor", render=False, realtime_factor=0,
                  debris=(Debris.parse("10,8,0.8,1.8,5"), Debris.parse("12,8")))
    assert [o.name for o in robot.world.objects].count(Debris.NAME) == 1          # the start floor's
    assert robot.debris[1].floor == robot.world.floor


@pytest.mark.parametrize("text", ["", "1", "1,2,3", "a,b", "1,2,-1,1", "1,2,1,1,3,4"])
def test_debris_that_is_no_box_is_refused(text):
    with pytest.raises(ValueError):
        Debris.parse(text)
