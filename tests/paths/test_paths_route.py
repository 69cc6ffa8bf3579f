"""Routes in the default world: same floor, across floors by the elevator, outdoors, mixed; errors."""
import json
import math

import pytest

from planning.paths import PathError, route
from planning.world import OUTDOOR, load_world


@pytest.fixture(scope="module")
def world():
    return load_world()


def assert_walkable(world, r):
    """Consecutive same-floor waypoints are joined by straight lines the robot fits along."""
    for seg in r.segments:
        if seg.kind != "walk":
            continue
        f = world.floors[seg.floor]
        for (x1, y1), (x2, y2) in zip(seg.waypoints, seg.waypoints[1:]):
            n = int(math.dist((x1, y1), (x2, y2)) / 0.02) + 2
            for k in range(n):
                t = k / (n - 1)
                row, col = f.to_cell(x1 + t * (x2 - x1), y1 + t * (y2 - y1))
                assert not f.grid[row, col], f"waypoint leg crosses a wall on floor {seg.floor}"


def test_route_to_a_room_on_the_same_floor(world):
    r = route(world, world.start, "会议室")
    assert r.kind == "indoor" and r.floors == [3] and r.goal == "a305"
    assert r.waypoints[0] == [world.start["x"], world.start["y"], 3]
    p = world.place("a305")
    assert r.waypoints[-1] == [p.x, p.y, 3]
    straight = math.dist((world.start["x"], world.start["y"]), (p.x, p.y))
    assert straight <= r.length_m <= 1.3 * straight
    assert_walkable(world, r)
    json.dumps(r.to_json(), ensure_ascii=False)


def test_route_to_another_floor_rides_the_elevator(world):
    r = route(world, world.start, "实验室")
    assert r.floors == [3, 5] and r.goal == "a506"
    kinds = [s.kind for s in r.segments]
    assert kinds == ["walk", "elevator", "walk"]
    ex, ey = world.elevator["x"], world.elevator["y"]
    assert [ex, ey, 3] in r.waypoints and [ex, ey, 5] in r.waypoints
    assert_walkable(world, r)


def test_multi_floor_places_resolve_on_the_start_floor(world):
    r = route(world, {"floor": 5, "x": 20.0, "y": 8.0}, "电梯")
    assert r.floors == [5]
    r = route(world, world.start, "大厅")
    assert r.floors == [3, 1]


def test_outdoor_and_mixed_routes(world):
    lib = world.place("图书馆")
    r = route(world, {"floor": OUTDOOR, "x": lib.x, "y": lib.y}, "维视酒店")
    assert r.kind == "outdoor" and r.floors == [OUTDOOR]
    hotel = world.place("维视酒店")
    assert r.waypoints[-1][:2] == [hotel.x, hotel.y]
    assert r.length_m >= math.dist((lib.x, lib.y), (hotel.x, hotel.y))
    m = route(world, world.start, "图书馆")
    assert m.kind == "mixed" and m.floors == [3, 1, OUTDOOR]
    back = route(world, {"floor": OUTDOOR, "x": -240.0, "y": -35.0}, "a302")
    assert back.kind == "mixed" and back.floors == [OUTDOOR, 1, 3]
    assert_walkable(world, m)
    assert_walkable(world, back)


def test_route_to_an_object_stops_beside_it(world):
    r = route(world, world.start, "防爆罐")
    tank = [o for o in world.objects if o["name"] == "防爆罐" and o["floor"] == 3][0]
    x, y, f = r.waypoints[-1]
    assert f == 3 and math.dist((x, y), (tank["x"], tank["y"])) < 1.0


def test_route_to_a_point(world):
    r = route(world, world.start, {"floor": 3, "x": 30.0, "y": 3.0})
    assert r.waypoints[-1] == [30.0, 3.0, 3]


@pytest.mark.parametrize("goal,reason", [
    ("室内", "no_location"), ("没有这个地方", "unknown_place"),
    ({"floor": 3, "x": 0.0, "y": 0.0}, "goal_blocked"), ({"floor": 3, "x": 100.0, "y": 3.0}, "off_map"),
    ({"floor": 7, "x": 1.0, "y": 1.0}, "no_floor"), ({"floor": 3, "y": 1.0}, "bad_request"),
])
def test_bad_goals_raise_path_error(world, goal, reason):
    with pytest.raises(PathError) as exc:
        route(world, world.start, goal)
    assert exc.value.reason == reason


def test_blocked_start_and_unreachable_goal():
    w = load_world()
    with pytest.raises(PathError) as exc:
        route(w, {"floor": 3, "x": 5.0, "y": 12.0}, "a301")
    assert exc.value.reason == "start_blocked"
    # close a301's door: its inside becomes unreachable
    f = w.floors[3]
    door = [(r, c) for r in range(*sorted(f.to_cell(6.0, 8.8)[0:1] + f.to_cell(6.0, 9.3)[0:1]))
            for c in range(f.to_cell(5.8, 9.0)[1], f.to_cell(7.3, 9.0)[1] + 1)]
    w.set_cells(3, door, blocked=True)
    with pytest.raises(PathError) as exc:
        route(w, w.start, "a301")
    assert exc.value.reason == "unreachable"


def test_map_update_reroutes_with_the_repaired_planner():
    w = load_world()
    before = route(w, w.start, "a303")
    # a crate dropped in the corridor in front of a303's door
    f = w.floors[3]
    r0, c0 = f.to_cell(20.0, 7.3)
    r1, c1 = f.to_cell(21.0, 8.7)
    assert not f.grid[r0:r1 + 1, c0:c1 + 1].any()
    w.set_cells(3, [(r, c) for r in range(r0, r1 + 1) for c in range(c0, c1 + 1)], blocked=True)
    planner = w.planners[3]
    with pytest.raises(PathError) as exc:
        route(w, w.start, "a303")
    assert exc.value.reason == "unreachable"
    w.set_cells(3, [(r, c) for r in range(r0, r1 + 1) for c in range(c0, c1 + 1)], blocked=False)
    again = route(w, w.start, "a303")
    assert w.planners[3] is planner
    assert again.length_m == pytest.approx(before.length_m, rel=1e-6)


def test_leave_a_room_ends_outside_its_door(world):
    from planning.paths import leave_point

    pt = leave_point(world, "a306")
    room = world.place("a306").locations[0]
    x0, y0, x1, y1 = room.rect
    assert pt["floor"] == 3 and not (x0 <= pt["x"] <= x1 and y0 <= pt["y"] <= y1)
    inside = {"floor": 3, "x": room.x, "y": room.y}
    r = route(world, inside, {"leave": "a306"})
    assert r.floors == [3] and r.waypoints[-1] == [pt["x"], pt["y"], 3]
    out = route(world, world.start, {"leave": "新主楼"})
    assert out.kind == "mixed" and out.floors[-1] == OUTDOOR
    with pytest.raises(PathError) as exc:
        leave_point(world, "走廊")
    assert exc.value.reason == "no_location"


def test_command_place_json_and_floorless_points(world):
    place = {"name": "A506", "kind": "indoor", "relation": "to", "in": ["新主楼"], "dir": None}
    assert route(world, world.start, place).goal == "a506"
    r = route(world, world.start, {"x": 30.0, "y": 3.0})
    assert r.waypoints[-1] == [30.0, 3.0, 3]
    with pytest.raises(PathError) as exc:
        route(world, {"x": 7.0, "y": 8.0}, "a301")
    assert exc.value.reason == "bad_request"


def test_prepare_builds_every_floor_planner_once():
    from planning.paths import prepare

    w = load_world()
    times = prepare(w)
    assert set(times) == set(w.floors) and set(w.planners) == set(w.floors)
    planner = w.planners[3]
    route(w, w.start, "a306")
    assert w.planners[3] is planner


def test_object_goals_pick_the_room_or_the_nearest(world):
    lab = route(world, world.start, {"object": "危险品", "place": "实验室"})
    assert lab.floors == [3, 5]
    near = route(world, world.start, "危险品")
    assert near.floors == [3]
    tank = [o for o in world.objects if o["name"] == "危险品" and o["floor"] == 3][0]
    assert math.dist(near.waypoints[-1][:2], (tank["x"], tank["y"])) < 1.0
    with pytest.raises(PathError) as exc:
        route(world, world.start, {"object": "火焰", "place": "a301"})
    assert exc.value.reason == "unknown_place"



def test_floor_planner_is_near_optimal_between_rooms(world):
    from planning.paths import astar, prepare

    prepare(world, [3])
    planner = world.planners[3]
    rooms = [world.place(f"a3{k:02d}").cell for k in (1, 3, 5, 6, 8, 10)]
    for a, b in zip(rooms, rooms[1:] + rooms[:1]):
        fast = planner.find(a, b)
        best = astar(planner.grid, a, b)
        assert best.length - 1e-6 <= fast.length <= 1.02 * best.length
