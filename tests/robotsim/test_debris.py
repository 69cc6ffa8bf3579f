"""Rubble the map does not show (the agent's --debris): the robot bumps into it, the camera sees it."""
import pytest

from robotsim.executor import Robot
from robotsim.model import Debris


def test_a_route_through_debris_stops_at_it_and_a_look_sees_it():
    """On the default floor, 1.8 m of debris across the corridor 3 m east of the start: a route east
    along the corridor ends in front of it, failed, and a look ahead names it 障碍物."""
    robot = Robot("indoor", render=True, realtime_factor=0, debris=(Debris.parse("10,8,0.8,1.8"),))
    x0, y0 = robot.world.start[:2]
    res = robot.execute({"id": "f", "type": "follow_path", "waypoints": [[x0, y0], [x0 + 7, y0]]})
    assert res["status"] == "failed" and "from the last waypoint" in res["reason"], res
    assert 8.5 < res["pose"]["x"] < 9.6, res["pose"]
    look = robot.execute({"id": "o", "type": "observe", "object": "障碍物"})
    assert look["status"] == "done" and look["found"], look


def test_debris_on_another_floor_is_not_on_this_one():
    robot = Robot("indoor", render=False, realtime_factor=0, debris=(Debris.parse("10,8,0.8,1.8,5"),))
    assert Debris.NAME not in [o.name for o in robot.world.objects]


@pytest.mark.parametrize("text", ["", "1", "1,2,3", "a,b", "1,2,-1,1", "1,2,1,1,3,4"])
def test_debris_that_is_no_box_is_refused(text):
    with pytest.raises(ValueError):
        Debris.parse(text)
