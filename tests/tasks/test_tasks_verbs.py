"""Each of the 24 verb types plans to the executable actions of spec/robot.md."""
import json
import math

import pytest
from helpers_tasks import act, cmd, in_front_of, kinds, lifted, obj, place

from planning.paths import route
from planning.tasks import PlanningError, plan
from planning.tasks.worldview import view_of
from planning.world import load_world


@pytest.fixture(scope="module")
def world():
    return load_world()


def actions(c, state=None, world=None):
    return plan(c, state, world).to_json()["actions"]


# ---- whole-robot motion -------------------------------------------------------------------

@pytest.mark.parametrize("distance, metres", [({"amount": "little"}, 0.3), ({"steps": 2}, 0.3),
                                              ({"m": 5}, 5.0), (None, 1.0)])
def test_move_forward_distances(distance, metres):
    (a,) = actions(cmd(act("Move", direction="forward", distance=distance)))
    assert a["type"] == "walk" and a["distance_m"] == pytest.approx(metres) and a["heading_deg"] == 0


@pytest.mark.parametrize("speed, mm_s", [({"level": "fast"}, 150), ({"level": "slow"}, 30),
                                         ({"mm_s": 100}, 100)])
def test_move_speed(speed, mm_s):
    (a,) = actions(cmd(act("Move", direction="forward", distance={"m": 5}, speed=speed)))
    assert a["speed_mm_s"] == mm_s
    assert a["estimate_s"] == pytest.approx(5000 / mm_s, rel=0.01)


def test_move_for_a_time():
    """向前走三十秒: as far as the speed goes in that time, at the speed its turn comes with
    (the speed said, else the speed then); a distance said wins."""
    (a,) = actions(cmd(act("Move", direction="forward", duration_s=30)))
    assert (a["type"], a["distance_m"], a["speed_mm_s"]) == ("walk", pytest.approx(1.8), 60)
    (b,) = actions(cmd(act("Move", direction="forward", duration_s=10, speed={"level": "fast"})))
    assert b["distance_m"] == pytest.approx(1.5)
    got = actions(cmd(act("IncreaseSpeedTo", speed={"mm_s": 120}), act("MoveBack", direction="backward", duration_s=5)))
    assert got[-1]["distance_m"] == pytest.approx(0.6) and got[-1]["heading_deg"] == 180
    (c,) = actions(cmd(act("Move", direction="forward", duration_s=30, distance={"m": 2})))
    assert c["distance_m"] == pytest.approx(2.0)


@pytest.mark.parametrize("use", ["right_limb", "leg_1", "clamp"])
def test_a_limb_or_a_tool_does_not_turn(use):
    """右臂向左转: refused (bad_use); it turned the whole robot. The camera turns with the robot."""
    with pytest.raises(PlanningError, match=f"Turn cannot be done with {use}") as e:
        plan(cmd(act("Turn", use=use, direction="left")))
    assert e.value.reason == "bad_use" and e.value.source == 0
    (a,) = actions(cmd(act("Turn", use="camera", direction="left")))
    assert a["type"] == "turn" and a["angle_deg"] == 90


def test_turn_a_little():
    """左转一点: a small turn (15°), not the default quarter turn."""
    (a,) = actions(cmd(act("Turn", direction="left", distance={"amount": "little"})))
    assert a["angle_deg"] == pytest.approx(15)
    (b,) = actions(cmd(act("Turn", direction="right", distance={"amount": "little"})))
    assert b["angle_deg"] == pytest.approx(-15)


@pytest.mark.parametrize("direction, heading", [("left", 90), ("right", -90), ("backward", 180)])
def test_move_sideways_and_back(direction, heading):
    (a,) = actions(cmd(act("Move", direction=direction, distance={"m": 1})))
    assert a["heading_deg"] == heading


def test_move_compass_direction_is_relative_to_yaw():
    c = cmd(act("Move", direction="southeast", distance={"m": 3}, speed={"mm_s": 100}))
    (a,) = actions(c, {"pose": {"x": 0, "y": 0, "z": 0, "yaw": 90.0}})
    assert a["heading_deg"] == -135    # southeast is -45 in the map; the robot faces north (+90)


def test_move_with_a_gait_changes_gait_first():
    got = actions(cmd(act("Move", direction="forward", gait="3+3")), {"gait": "2+4"})
    assert [(a["type"], a["gait"]) for a in got] == [("set_gait", "3+3"), ("walk", "3+3")]


def test_move_back_default_distance():
    (a,) = actions(cmd(act("MoveBack", direction="backward")))
    assert (a["type"], a["heading_deg"], a["distance_m"]) == ("walk", 180, 1.0)


def test_move_to_a_room_follows_the_path_planning_route(world):
    c = cmd(act("Move", target=place("a306")))
    (a,) = actions(c, None, world)
    assert a["type"] == "follow_path" and a["gait"] == "3+3" and a["speed_mm_s"] == 60
    s = world.start
    r = route(world, {"x": s["x"], "y": s["y"], "floor": int(s["floor"])}, "a306")
    assert a["waypoints"] == [[pytest.approx(w[0], abs=1e-3), pytest.approx(w[1], abs=1e-3), w[2]]
                              for w in r.waypoints]
    assert a["estimate_s"] == pytest.approx(r.length_m / 0.06, rel=0.01)


def test_move_to_an_outdoor_spot_and_move_in_to_another_floor(world):
    (a,) = actions(cmd(act("Move", target=place("图书馆", kind="outdoor"))), None, world)
    lib = world.place("图书馆")
    assert a["waypoints"][-1][:2] == pytest.approx([lib.x, lib.y]) and a["waypoints"][-1][2] == 0
    (b,) = actions(cmd(act("MoveIn", target=place("a501", relation="into"))), None, world)
    assert b["type"] == "follow_path" and b["waypoints"][-1][2] == 5


def _entrance(name, *inside, kind="object"):
    """The target the parser gives 去a306房间门口 (门口 in a306) or 去维视酒店门前."""
    return dict(place(name, kind=kind), **{"in": list(inside)})


def test_move_to_the_door_of_a_room_or_an_outdoor_spot(world):
    """去a306房间门口 ends just outside a306's door, in the corridor, not in the room; the
    entrance of an outdoor spot (维视酒店门口) is the spot; 电梯口 is the elevator's own alias."""
    door = world.place("a306门口").location_on(3)
    for target in (_entrance("门口", "a306"), _entrance("门", "a306"), _entrance("门前", "新主楼", "a306"),
                   place("a306门口"), place("A306门口")):
        (a,) = actions(cmd(act("Move", target=target)), None, world)
        assert a["waypoints"][-1] == [pytest.approx(door.x), pytest.approx(door.y), 3], target
    (inside,) = actions(cmd(act("Move", target=place("a306"))), None, world)
    room = world.place("a306").location_on(3)
    assert inside["waypoints"][-1][:2] == pytest.approx([room.x, room.y])
    hotel = world.place("维视酒店")
    for target in (_entrance("门口", "维视酒店"), _entrance("入口", "维视酒店"), place("维视酒店大门口", kind="outdoor")):
        (a,) = actions(cmd(act("Move", target=target)), None, world)
        assert a["waypoints"][-1] == [pytest.approx(hotel.x), pytest.approx(hotel.y), 0]
    with pytest.raises(PlanningError, match="门口"):     # a place the world does not know
        plan(cmd(act("Move", target=_entrance("门口", "不存在的楼"))), None, world)
    # 从a306门口进去: a MoveIn goes through the door into the room
    (b,) = actions(cmd(act("MoveIn", target=dict(_entrance("门口", "a306"), relation="from"))), None, world)
    assert b["waypoints"][-1][:2] == pytest.approx([room.x, room.y])


def test_a_bare_door_is_that_of_the_room_gone_to_or_stood_in(world):
    """靠近门口 in a room: its door; 去a306房间然后走到门口: a306's; in the corridor, with a door on
    every side, 门口 names none, and planning says what it could not find."""
    door = world.place("a306门口").location_on(3)
    in_a306 = {"pose": {"x": 45.5, "y": 3.5, "z": 0, "yaw": 0}, "floor": 3}
    (a,) = actions(cmd(act("Move", target=_entrance("门口"))), in_a306, world)
    assert a["waypoints"][-1] == [pytest.approx(door.x), pytest.approx(door.y), 3]
    got = actions(cmd(act("Move", target=place("a306")), act("Move", target=_entrance("门口"))), None, world)
    assert [g["source"] for g in got] == [0, 1]
    assert got[1]["waypoints"][-1] == [pytest.approx(door.x), pytest.approx(door.y), 3]
    with pytest.raises(PlanningError, match="门口"):
        plan(cmd(act("Move", target=_entrance("门口"))), None, world)
    # the door of the robot's own room, looked at: an Observe keeps its relation
    (o,) = [g for g in actions(cmd(act("Observe", target=_entrance("门口", "a306", kind="object"))), in_a306, world)
            if g["type"] == "follow_path"]
    assert o["waypoints"][-1][:2] == [pytest.approx(door.x), pytest.approx(door.y)]


def test_move_to_a_floor_and_back_to_the_start(world):
    """去五楼 rides the elevator and ends outside its door on floor 5 (nothing to do when already
    there); 回到出发点 (the world's 起点) and 返回出发的地方 (a MoveBack with a place) go to the
    robot's start."""
    lift = world.place("电梯门口").location_on(5)
    (a,) = actions(cmd(act("Move", target=place("五楼"))), None, world)
    assert a["waypoints"][-1] == [pytest.approx(lift.x), pytest.approx(lift.y), 5]
    assert 3 in [w[2] for w in a["waypoints"]]
    on5 = {"pose": {"x": 20.0, "y": 8.0, "z": 0, "yaw": 0}, "floor": 5}
    assert plan(cmd(act("Move", target=place("5楼"))), on5, world).actions == []
    s = world.start
    for c in (cmd(act("Move", target=place("出发点"))), cmd(act("MoveBack", direction="backward", target=place("出发的地方")))):
        (b,) = actions(c, on5, world)
        assert b["type"] == "follow_path" and b["waypoints"][-1] == [pytest.approx(s["x"]), pytest.approx(s["y"]), s["floor"]]


def test_coming_back_after_going_somewhere_returns_to_where_the_command_began(world):
    """去a306检查一下然后回来: the bare MoveBack after a trip is the way back, a route to where the
    Command found the robot (not the world's start, not a metre backward); after taking an object
    too, carrying it; after a walk by a distance when it says 回来 (前进两米然后回来; a metre back from
    the far end before); after leaving a room (离开a306然后回来: the way back was dropped, the robot
    still "at" its spot in the room). 后退 after walks, a turn then 回来, or a MoveBack with a distance step backward."""
    from interaction.language import parse

    here = {"pose": {"x": 20.0, "y": 8.0, "z": 0, "yaw": 0}, "floor": 3}
    got = actions(parse("去a306检查一下然后回来").to_json(), here, world)
    assert [g["type"] for g in got] == ["follow_path", "observe", "follow_path"]
    assert [g["source"] for g in got] == [0, 1, 2]
    assert got[-1]["waypoints"][-1] == [pytest.approx(20.0), pytest.approx(8.0), 3]
    on5 = {"pose": {"x": 20.0, "y": 8.0, "z": 0, "yaw": 0}, "floor": 5}
    back = actions(cmd(act("Move", target=place("a301")), act("MoveBack", direction="backward")), on5, world)
    assert back[-1]["type"] == "follow_path" and back[-1]["waypoints"][-1] == [pytest.approx(20.0), pytest.approx(8.0), 5]
    assert 3 in [w[2] for w in back[0]["waypoints"]]
    took = actions(parse("拿起包裹然后回来").to_json(), here, world)
    assert "limb_reach" in [g["type"] for g in took]
    assert took[-1]["type"] == "follow_path" and took[-1]["waypoints"][-1][:2] == [pytest.approx(20.0), pytest.approx(8.0)]
    in_a306 = {"pose": {"x": 45.5, "y": 3.5, "z": 0, "yaw": 0}, "floor": 3}
    for text in ("离开a306然后回来", "出去然后回来", "离开a306然后原路返回"):     # the way back was dropped
        got = actions(parse(text).to_json(), in_a306, world)
        assert [g["type"] for g in got] == ["follow_path", "follow_path"], text
        assert got[-1]["waypoints"][-1][:2] == [pytest.approx(45.5), pytest.approx(3.5)], text
    walked = actions(parse("前进两米然后回来").to_json(), here, world)     # 回来, not 后退: the way back
    assert [g["type"] for g in walked] == ["walk", "follow_path"]
    assert walked[-1]["waypoints"][-1] == [pytest.approx(20.0), pytest.approx(8.0), 3]
    looked = actions(parse("检查a306然后原路返回").to_json(), dict(here, previous={"x": 1.0, "y": 1.0, "floor": 3}), world)
    assert looked[-1]["waypoints"][-1][:2] == [pytest.approx(20.0), pytest.approx(8.0)]    # not the command before's
    # no floor said (the flat test floor): straight back, the shipped world's walls not in the way
    flat = plan(parse("前进一米然后回来").to_json(), {"pose": {"x": 1.0, "y": 0.0, "z": 0.12, "yaw": 0}}).to_json()
    assert flat["actions"][-1]["waypoints"] == [[pytest.approx(2.0), pytest.approx(0.0)], [pytest.approx(1.0), pytest.approx(0.0)]]
    for text, step in (("前进两米然后后退", 1.0), ("去a306然后后退一米", 1.0), ("左转然后回来", 1.0)):
        last = actions(parse(text).to_json(), here, world)[-1]
        assert (last["type"], last["heading_deg"], last["distance_m"]) == ("walk", 180, pytest.approx(step))
    (a,) = actions(parse("回来").to_json(), here, world)
    assert (a["type"], a["heading_deg"]) == ("walk", 180)


def test_back_to_where_the_robot_was_before(world):
    """回到刚才的位置 / 回到上一个位置: the state's ``previous`` (the host keeps where the last command
    that walked began), on its floor; none known is an unknown place, not a ride upstairs (上一个
    read as 上, up). Already there: nothing to do. A malformed ``previous`` is a bad state."""
    from interaction.language import parse

    here = {"pose": {"x": 20.0, "y": 8.0, "z": 0, "yaw": 0}, "floor": 3}
    for text in ("回到刚才的位置", "回到上一个位置", "返回之前的地方"):
        c = parse(text).to_json()
        with pytest.raises(PlanningError, match="before its last command") as e:
            plan(c, here, world)
        assert (e.value.reason, e.value.source) == ("unknown_place", 0)
        (a,) = actions(c, {**here, "previous": {"x": 40.0, "y": 8.0, "floor": 3}}, world)
        assert a["type"] == "follow_path" and a["waypoints"][-1] == [pytest.approx(40.0), pytest.approx(8.0), 3]
    up = actions(parse("回到刚才的位置").to_json(), {**here, "previous": {"x": 20.0, "y": 8.0, "floor": 5}}, world)
    assert up[-1]["waypoints"][-1][2] == 5
    assert plan(parse("回到刚才的位置").to_json(), {**here, "previous": {"x": 20.1, "y": 8.0, "floor": 3}}, world).actions == []
    for bad in ({"x": "a", "y": 1}, [1, 2], {"x": 1e9, "y": 0}):
        with pytest.raises(PlanningError) as e:
            plan(parse("回到刚才的位置").to_json(), {**here, "previous": bad}, world)
        assert e.value.reason == "bad_state"


def test_back_to_the_room_before(world):
    """回到上一个房间 / 去刚才那个房间 / 检查之前的房间: the state's ``previous_room`` (the host keeps it
    from the routes walked); none known is an unknown place (上一个 was read as 上, up, and 房间 as
    no room); a room's name is all it may be."""
    from interaction.language import parse
    from planning.tasks.facts import names_previous_room

    here = {"pose": {"x": 20.0, "y": 8.0, "z": 0, "yaw": 0}, "floor": 3}
    a302 = world.place("a302")
    for text in ("回到上一个房间", "去刚才那个房间", "检查之前的房间"):
        c = parse(text).to_json()
        assert names_previous_room(c), text
        with pytest.raises(PlanningError) as e:
            plan(c, here, world)
        assert (e.value.reason, e.value.source) == ("unknown_place", 0) and "还没有到过别的房间" in e.value.zh
        path = actions(c, {**here, "previous_room": "a302"}, world)[0]
        assert path["waypoints"][-1][:2] == [pytest.approx(a302.x), pytest.approx(a302.y)], text
    assert not names_previous_room(parse("去a302").to_json())
    with pytest.raises(PlanningError) as e:
        plan(parse("回到上一个房间").to_json(), {**here, "previous_room": 302}, world)
    assert e.value.reason == "bad_state"


def test_the_way_back_after_walking_in_the_command_is_to_where_it_began(world):
    """前进两米然后原路返回, 去a306然后回到上一个位置: once the Command has walked, 刚才的位置 is where
    it found the robot, not the ``previous`` of the command before; alone it is still ``previous``."""
    from interaction.language import parse

    here = {"pose": {"x": 20.0, "y": 8.0, "z": 0, "yaw": 0}, "floor": 3,
            "previous": {"x": 40.0, "y": 8.0, "floor": 3}}
    for text in ("前进两米然后原路返回", "去a306然后回到上一个位置", "拿起包裹然后原路返回"):
        last = actions(parse(text).to_json(), here, world)[-1]
        assert last["type"] == "follow_path", text
        assert last["waypoints"][-1] == [pytest.approx(20.0), pytest.approx(8.0), 3], text
    (a,) = actions(parse("原路返回").to_json(), here, world)
    assert a["waypoints"][-1] == [pytest.approx(40.0), pytest.approx(8.0), 3]
    with pytest.raises(PlanningError, match="before its last command"):
        plan(parse("原路返回").to_json(), {k: v for k, v in here.items() if k != "previous"}, world)


def test_the_room_next_door_and_across(world):
    """去隔壁房间, 检查对面的房间: beside the room the robot is in, or whose door it stands at (隔壁房间
    was an unknown place; 对面的房间 a bare 房间): walls touching, or the room facing it across the
    corridor; rooms only, never the elevator or the stairs. Far from any room it asks which."""
    from interaction.language import parse

    def goes(text, state):
        paths = [a for a in actions(parse(text).to_json(), state, world) if a["type"] == "follow_path"]
        return paths[-1]["waypoints"][-1][:2]

    in_a306 = {"pose": {"x": 45.5, "y": 3.5, "z": 0, "yaw": 90}, "floor": 3}
    assert goes("去隔壁房间", in_a306) == [pytest.approx(36.5), pytest.approx(3.5)]        # a307
    assert goes("检查对面的房间", in_a306) == [pytest.approx(44.0), pytest.approx(10.8)]    # a305
    at_a301 = {"pose": {"x": 7.0, "y": 8.0, "z": 0, "yaw": 0}, "floor": 3}
    assert goes("去隔壁房间", at_a301) == [pytest.approx(18.5), pytest.approx(12.5)]       # a302, not the lift
    assert goes("去对面的房间", at_a301) == [pytest.approx(9.5), pytest.approx(3.5)]       # a310, not the stairs
    assert goes("去a303然后去对面房间", at_a301) == [pytest.approx(27.5), pytest.approx(3.5)]   # a308
    with pytest.raises(PlanningError, match="no room is 隔壁房间") as e:
        plan(parse("去隔壁房间").to_json(), {"pose": {"x": 27.0, "y": 8.0, "z": 0, "yaw": 0}, "floor": 3}, world)
    assert e.value.reason == "unknown_place"


def test_the_nearest_room(world):
    """去最近的房间, 进入离你最近的那个房间 (最近的 was dropped: a bare 房间, refused in the corridor): the
    room whose door is nearest, other than the one the robot is in; with no room on its floor, it asks.
    下一个房间 is the nearest whose door is ahead."""
    from interaction.language import parse

    def goes(text, state):
        paths = [a for a in actions(parse(text).to_json(), state, world) if a["type"] == "follow_path"]
        return paths[-1]["waypoints"][-1][:2]

    at_a301 = {"pose": {"x": 7.0, "y": 8.0, "z": 0, "yaw": 0}, "floor": 3}
    assert goes("去最近的房间", at_a301) == [pytest.approx(9.5), pytest.approx(12.5)]        # a301
    assert goes("进入离你最近的那个房间", {**at_a301, "pose": {**at_a301["pose"], "x": 27.0}}) == \
        [pytest.approx(27.5), pytest.approx(12.5)]                                         # a303
    in_a306 = {"pose": {"x": 45.5, "y": 3.5, "z": 0, "yaw": 90}, "floor": 3}
    assert goes("检查最近的房间", in_a306) == [pytest.approx(44.0), pytest.approx(10.8)]      # a305, not a306
    with pytest.raises(PlanningError, match="no room is") as e:
        plan(parse("去最近的房间").to_json(), {"pose": {"x": 27.0, "y": 8.0, "z": 0, "yaw": 0}, "floor": 1}, world)
    assert "这里没有房间" in e.value.text
    # 下一个房间: the nearest door ahead (it walked down: 下), not a301's beside the robot
    assert goes("去下一个房间", at_a301) == [pytest.approx(9.5), pytest.approx(3.5)]          # a310
    assert goes("进入下一间", {**at_a301, "pose": {**at_a301["pose"], "yaw": 180}}) != \
        goes("进入下一间", at_a301)


def test_rooms_and_doors_counted_on_a_side(world):
    """进入右边第二个房间, 检查左边第二个房间, 去第三个房间, 走到第二个门口: counted from the robot on that
    side, the doors ahead (or beside it) first; with no side, the doors ahead (the side was the walk's
    way and the count was dropped: 房间 asked which). Fewer rooms than that: it says so."""
    from interaction.language import parse

    def goes(text, state):
        paths = [a for a in actions(parse(text).to_json(), state, world) if a["type"] == "follow_path"]
        return paths[-1]["waypoints"][-1][:2]

    east = {"pose": {"x": 7.0, "y": 8.0, "z": 0, "yaw": 0}, "floor": 3}      # a301's door beside, on the left
    assert goes("去左边第一个房间", east) == [pytest.approx(9.5), pytest.approx(12.5)]        # a301
    assert goes("检查左边第二个房间", east) == [pytest.approx(18.5), pytest.approx(12.5)]      # a302
    assert goes("进入右边第二个房间", east) == [pytest.approx(18.5), pytest.approx(3.5)]       # a309 (after a310)
    assert goes("进入第三个房间", east) == [pytest.approx(18.5), pytest.approx(3.5)]          # a310, a302, a309
    assert goes("走到第二个门口", east) == [pytest.approx(15.5), pytest.approx(8.0)]          # a302门口
    assert goes("去右手边第一个门", east) == [pytest.approx(12.5), pytest.approx(8.0)]        # a310门口
    west = {"pose": {"x": 30.0, "y": 8.0, "z": 0, "yaw": 180}, "floor": 3}
    assert goes("去左边第一个房间", west) == [pytest.approx(27.5), pytest.approx(3.5)]        # a308, south
    assert goes("进入右边第二个房间", west) == [pytest.approx(18.5), pytest.approx(12.5)]      # a302
    with pytest.raises(PlanningError, match="no room is 第九近处房间") as e:
        plan(parse("进入左边第九个房间").to_json(), east, world)
    assert "这里没有左边第9个房间" in e.value.text


def test_a_turn_for_a_time_and_a_turn_in_a_gait():
    """左转五秒 turns as far as the gait turns in 5 s (it turned the default 90°), at most a whole
    turn; 用1+5步态左转九十度 changes gait first and turns in it (it turned in 3+3)."""
    from interaction.language import parse

    def turns(text, state=None):
        return [(a["type"], a.get("angle_deg"), a.get("gait")) for a in actions(parse(text).to_json(), state)]

    assert turns("左转五秒") == [("turn", 150, "3+3")]                # 30°/s in 3+3
    assert turns("向右转三秒", {"gait": "2+4"}) == [("turn", -60, "2+4")]
    assert turns("换成1+5步态然后左转五秒") == [("set_gait", None, "1+5"), ("turn", 60, "1+5")]
    assert turns("左转二十秒") == [("turn", 360, "3+3")]
    assert turns("用1+5步态左转九十度") == [("set_gait", None, "1+5"), ("turn", 90, "1+5")]
    assert turns("用2+4步态掉头") == [("set_gait", None, "2+4"), ("turn", 180, "2+4")]


def test_turning_round_and_going_back_walks_ahead():
    """掉头回去: turned round, the way back is ahead of the robot, not behind it."""
    turn, walk = actions(cmd(act("TurnAround"), act("MoveBack", direction="backward")))
    assert (turn["type"], turn["angle_deg"]) == ("turn", 180)
    assert (walk["type"], walk["heading_deg"], walk["source"]) == ("walk", 0, 1)
    assert actions(cmd(act("TurnAround"), act("MoveBack", direction="backward", distance={"m": 2})))[-1]["heading_deg"] == 180


def test_every_room_of_a_floor_in_turn(world):
    """检查所有房间: each room of the robot's floor, nearest door first, looked in from inside;
    检查五楼的每个房间有没有危险品 the floor said, the thing looked for in each; 去每个房间看看 goes
    and looks in each in turn. A floor with no rooms is an unknown place."""
    from interaction.language import parse

    def visits(text, state=None):
        got = actions(parse(text).to_json(), state, world)
        return [(a["type"], tuple(a["waypoints"][-1][:3]) if a["type"] == "follow_path" else a.get("object"))
                for a in got]

    rooms3 = [n for n, wp in world.places.items() if wp.entry.category == "room" and wp.location_on(3)]
    got = visits("检查所有房间")
    assert [t for t, _ in got] == ["follow_path", "observe"] * len(rooms3)
    ends = [w for t, w in got if t == "follow_path"]
    assert len(set(ends)) == len(rooms3) and {w[2] for w in ends} == {3}
    a301 = world.place("a301").location_on(3)          # the door nearest the start (7, 8)
    assert ends[0][:2] == (pytest.approx(a301.x), pytest.approx(a301.y))
    assert visits("去每个房间看看") == got
    five = visits("检查五楼的每个房间有没有危险品")
    assert {w[2] for t, w in five if t == "follow_path"} == {5} and {o for t, o in five if t == "observe"} == {"危险品"}
    for text in ("去五楼检查所有房间", "上楼然后检查所有房间"):      # the floor the Command went to
        rooms = [w for t, w in visits(text) if t == "follow_path"][1:]
        assert len(rooms) == len(rooms3) and {w[2] for w in rooms} == {5}, text
    # from the room gone to first, its neighbour next; the last room is the one 退出房间 leaves
    a305 = world.place("a305").location_on(3)
    assert visits("先去a306再检查所有房间")[2] == ("follow_path", (pytest.approx(a305.x), pytest.approx(a305.y), 3))
    out = visits("检查所有房间然后退出房间")
    assert out[-1][0] == "follow_path" and 7.0 <= out[-1][1][1] <= 9.0          # into the corridor
    back = visits("检查所有房间然后回来")
    assert back[:-1] == got and back[-1] == ("follow_path", (pytest.approx(7.0), pytest.approx(8.0), 3))
    with pytest.raises(PlanningError, match=r"Observe \(action 1\): floor 1 has no rooms"):
        plan(parse("检查一楼的所有房间").to_json(), None, world)


def test_the_other_rooms_leave_out_those_the_robot_has_been_in(world):
    """检查其他房间: every room of the floor but those in the state's ``visited_rooms`` (the host's),
    the one the robot is in, and those the Command went to before the tour; none left says which
    rooms the robot has been in."""
    from interaction.language import parse

    def rooms(text, state):
        got = [a for a in plan(parse(text).to_json(), state, world).to_json()["actions"] if a["type"] == "follow_path"]
        return [next(n for n in view_of(world).places_at(a["waypoints"][-1][0], a["waypoints"][-1][1], 3)
                     if world.place(n).entry.category == "room") for a in got]

    every = {f"a3{i:02d}" for i in range(1, 11)}
    here = {"pose": {"x": 7.0, "y": 8.0, "z": 0.12, "yaw": 0}, "floor": 3, "visited_rooms": ["a301", "a302"]}
    assert set(rooms("检查其他房间", here)) == every - {"a301", "a302"}
    assert rooms("检查a303然后检查其他房间", here)[0] == "a303"
    assert set(rooms("检查a303然后检查其他房间", here)[1:]) == every - {"a301", "a302", "a303"}
    inside = {**here, "pose": {**here["pose"], "x": world.place("a305").x, "y": world.place("a305").y}, "visited_rooms": []}
    assert set(rooms("检查其他房间", inside)) == every - {"a305"}
    with pytest.raises(PlanningError, match="no other rooms on floor 3: the robot has been in a301") as e:
        plan(parse("检查其他房间").to_json(), {**here, "visited_rooms": sorted(every)}, world)
    assert "3楼没有其他房间了" in e.value.zh
    with pytest.raises(PlanningError, match="visited_rooms"):
        plan(parse("检查其他房间").to_json(), {**here, "visited_rooms": "a301"}, world)


@pytest.mark.parametrize("text", ["回到原地", "退回原处", "回到出发点"])
def test_back_to_the_spot_said_goes_to_the_start(world, text):
    """回到原地 as said: back where the robot set out from, from another floor too."""
    from interaction.language import parse

    on5 = {"pose": {"x": 20.0, "y": 8.0, "z": 0, "yaw": 0}, "floor": 5}
    (b,) = actions(parse(text).to_json(), on5, world)
    s = world.start
    assert b["type"] == "follow_path" and b["waypoints"][-1] == [pytest.approx(s["x"]), pytest.approx(s["y"]), s["floor"]]


def test_upstairs_and_downstairs_are_the_next_floor(world):
    """上楼 / 下楼: the next floor the elevator serves above or below (floors 1, 3, 5), counted
    from where the Command has taken the robot (looking in a room takes it there too); past the
    top or the bottom the error says which floors there are."""
    def end(c, st):
        return [a["waypoints"][-1][2] for a in actions(c, st, world) if a["type"] == "follow_path"]

    on3 = {"pose": {"x": 20.0, "y": 8.0, "z": 0, "yaw": 0}, "floor": 3}
    on5 = dict(on3, floor=5)
    up, down = act("Move", direction="up"), act("Move", direction="down")
    assert end(cmd(up), on3) == [5] and end(cmd(down), on3) == [1] and end(cmd(down), on5) == [3]
    assert end(cmd(down, down), on5) == [3, 1]
    with pytest.raises(PlanningError, match="no floor above floor 5: the elevator serves floors 1, 3, 5") as top:
        plan(cmd(up), on5, world)
    assert (top.value.reason, top.value.source) == ("no_route", 0)
    with pytest.raises(PlanningError, match=r"\(action 3\): no floor below floor 1") as bottom:
        plan(cmd(down, down, down), on5, world)
    assert bottom.value.source == 2
    on1 = dict(on3, floor=1)
    assert end(cmd(act("Observe", target=place("a301", relation="in")), up), on1) == [3, 5]
    with pytest.raises(PlanningError, match="cannot go up"):      # a distance up is no floor
        plan(cmd(act("Move", direction="up", distance={"m": 1})), on3, world)


def test_floors_counted_go_by_number(world):
    """上两层楼, 下楼两层: floors counted by number from the robot's floor by then (3 up two is 5, 5
    down two is 3: 下楼 twice would be 1); a floor the elevator does not serve (3 up one is 4) or
    no floor at all (outdoors) is refused with why (两层 was an unknown place)."""
    def end(c, st):
        return [a["waypoints"][-1][2] for a in actions(c, st, world) if a["type"] == "follow_path"]

    on3 = {"pose": {"x": 20.0, "y": 8.0, "z": 0, "yaw": 0}, "floor": 3}
    on5 = dict(on3, floor=5)
    floors = lambda way, n: act("Move", direction=way, target=place(n))   # noqa: E731
    assert end(cmd(floors("up", "两层")), on3) == [5] and end(cmd(floors("down", "两层")), on3) == [1]
    assert end(cmd(floors("down", "两层")), on5) == [3]
    assert end(cmd(floors("down", "2层")), on5) == [3]
    on1 = dict(on3, floor=1)
    assert end(cmd(act("Move", direction="up"), floors("up", "两层")), on1) == [3, 5]    # from the floor by then
    with pytest.raises(PlanningError) as e:
        plan(cmd(floors("up", "一层")), on3, world)
    assert (e.value.reason, e.value.source) == ("no_route", 0)
    assert e.value.zh == "第1步（移动）：3楼往上一层是4楼，电梯只到 1、3、5 楼"
    assert "1 floor above floor 3 is floor 4" in e.value.detail
    with pytest.raises(PlanningError, match="no floor") as e:
        plan(cmd(act("Move", target=place("图书馆", kind="outdoor")), floors("down", "两层")), on1, world)
    assert e.value.source == 1 and "机器人不在楼里" in e.value.zh


def test_a_walk_comes_before_the_place_the_next_action_goes_to(world):
    """后退一米然后去a301: the walk, then the route. A place reached before a walk is not where the
    walk ends, so the route cannot be taken first and count for the later action."""
    in_a306 = {"pose": {"x": 45.5, "y": 3.5, "z": 0, "yaw": 0}, "floor": 3}
    got = actions(cmd(act("MoveBack", direction="backward", distance={"m": 1}), act("Move", target=place("a301"))),
                  in_a306, world)
    assert [(g["type"], g["source"]) for g in got] == [("walk", 0), ("follow_path", 1)]
    room = world.place("a301").location_on(3)
    assert got[1]["waypoints"][-1][:2] == [pytest.approx(room.x), pytest.approx(room.y)]
    assert got[1]["waypoints"][0][:2] == [pytest.approx(44.5), pytest.approx(3.5)]   # from where the walk ended


def test_leave_a_room_ends_in_the_corridor(world):
    inside = {"pose": {"x": 44.0, "y": 12.0, "z": 0, "yaw": 0}, "floor": 3}
    (a,) = actions(cmd(act("Leave", target=place("会议室", relation="from"))), inside, world)
    x, y, f = a["waypoints"][-1]
    assert a["type"] == "follow_path" and f == 3
    assert "a305" not in world.place("a305").name or not (41 <= x <= 50 and 9 <= y <= 16)
    assert 7.0 <= y <= 9.0


def test_a_door_pointed_at_is_the_nearest_on_that_side(world):
    """去那边的门口 + 1Right (``dir`` right): the nearest door on the robot's right, one ahead before
    one behind. The robot starts in the corridor facing east: rooms a310.. are on its right."""
    got = {}
    for side in ("right", "left"):
        target = dict(_entrance("门口"), dir=side)
        (a,) = actions(cmd(act("Move", target=target)), None, world)
        got[side] = a["waypoints"][-1][:2]
    assert got["right"] == pytest.approx([world.place("a310门口").x, world.place("a310门口").y])
    assert got["left"] == pytest.approx([world.place("a302门口").x, world.place("a302门口").y])
    target = dict(_entrance("门口", "房间"), dir="right")      # 那个房间的门口: the same
    (b,) = actions(cmd(act("Move", target=target)), None, world)
    assert b["waypoints"][-1][:2] == got["right"]


@pytest.mark.parametrize("verb, relation", [("MoveIn", "into"), ("Observe", "in"), ("Move", "to")])
def test_a_room_pointed_at_is_the_one_with_the_nearest_door_on_that_side(world, verb, relation):
    """进入那个房间 + 1Left, 检查右边的房间: the room whose door is the one a pointed 门口 finds (it
    was 'unknown place 房间', so the paper's fused command planned nothing)."""
    for side, room in (("left", "a302"), ("right", "a310")):
        got = actions(cmd(act(verb, target=dict(place("房间", relation=relation), dir=side))), None, world)
        loc = world.place(room).location_on(3)
        end = [g for g in got if g["type"] == "follow_path"][-1]["waypoints"][-1]
        x0, y0, x1, y1 = loc.rect
        assert x0 <= end[0] <= x1 and y0 <= end[1] <= y1, (side, end)


def test_places_joined_in_one_target_are_visited_in_turn(world):
    """依次检查a301和a302: the language stage keeps a301和a302 as written; planning looks in each,
    in the order said, and every planned action names the one Command action as its source."""
    got = actions(cmd(act("Observe", target=place("a301和a302", relation="in")), act("Turn", direction="left")),
                  None, world)
    assert [(g["type"], g["source"]) for g in got] == [("follow_path", 0), ("observe", 0), ("follow_path", 0),
                                                      ("observe", 0), ("turn", 1)]
    ends = [g["waypoints"][-1][:2] for g in got if g["type"] == "follow_path"]
    assert ends == [pytest.approx([world.place(n).x, world.place(n).y]) for n in ("a301", "a302")]
    # a name that is not all places stays one target, and its error names the Command's action
    with pytest.raises(PlanningError, match=r"\(action 2\)") as err:
        plan(cmd(act("Turn", direction="left"), act("Move", target=place("a301和食堂外面"))), None, world)
    assert err.value.source == 1


def test_a_look_for_a_thing_faces_the_one_in_sight(world):
    """检查a308的爆炸物 goes in and turns to face the 爆炸物 before looking (the camera sees ±37°; it
    looked the way the route ended); one behind a wall, or beyond the camera's 8 m, is not turned
    to, nor is one when a side is said (看看左边有没有爆炸物 looks left)."""
    from interaction.language import parse

    bomb = next(o for o in world.objects if o["name"] == "爆炸物")
    got = actions(parse("检查a308的爆炸物").to_json(), None, world)
    assert [a["type"] for a in got] == ["follow_path", "turn", "observe"]
    *_, (_, x, y, yaw) = _poses(got)
    bearing = math.degrees(math.atan2(bomb["y"] - y, bomb["x"] - x))
    assert abs((bearing - yaw + 180) % 360 - 180) < 5.0
    in_room = {"pose": {"x": 27.5, "y": 3.5, "z": 0, "yaw": 90.0}, "floor": 3}
    turn, look = actions(parse("看看有没有爆炸物").to_json(), in_room, world)
    assert turn["type"] == "turn" and look == {**look, "type": "observe", "object": "爆炸物"}
    corridor = {"pose": {"x": 27.0, "y": 8.0, "z": 0, "yaw": 0.0}, "floor": 3}     # a308's wall between
    assert [a["type"] for a in actions(parse("看看有没有爆炸物").to_json(), corridor, world)] == ["observe"]
    left = actions(parse("看看左边有没有爆炸物").to_json(), in_room, world)
    assert [(a["type"], a.get("angle_deg")) for a in left][0] == ("turn", 90)


def test_a_thing_at_a_rooms_door(world):
    """把a306门口的东西拿起来, 去a306把门口的东西拿起来: the door of the room said, or gone to (it was an
    unknown place 门口, said whose already); none there says so; one set down there (telemetry
    ``moved``) lies at the door as well as in the corridor, and is taken."""
    from interaction.language import parse

    for said in ("把a306门口的东西拿起来", "去a306把门口的东西拿起来"):
        with pytest.raises(PlanningError) as e:
            plan(parse(said).to_json(), None, world)
        assert e.value.reason == "object_not_found" and "a306门口没有东西：" in e.value.zh, e.value.zh
    door = world.place("a306门口").location_on(3)
    st = {"pose": {"x": 30.0, "y": 8.0, "z": 0, "yaw": 0.0}, "floor": 3,
          "moved": [{"name": "可疑包裹", "from": {"x": 20.0, "y": 13.5, "floor": 3},
                     "to": {"x": door.x, "y": door.y - 0.3, "floor": 3}}]}
    for said in ("把a306门口的包裹拿起来", "去a306把门口的包裹拿起来"):
        got = actions(parse(said).to_json(), st, world)
        assert ("tool", "close") in [(a["type"], a.get("op")) for a in got], said
        end = [a for a in got if a["type"] == "follow_path"][-1]["waypoints"][-1]
        assert math.hypot(end[0] - door.x, end[1] - (door.y - 0.3)) < 1.0, said


def test_the_end_of_the_corridor_is_the_one_ahead(world):
    """走廊尽头, 沿着走廊走到尽头 (尽头 in the corridor the robot is in): the end ahead of the robot;
    去走廊西头 (the corridor, west): its west end, whichever way the robot faces."""
    east, west = (world.place(n).location_on(3) for n in ("走廊东头", "走廊西头"))
    for yaw, want in ((0.0, east), (180.0, west), (60.0, east)):
        st = {"pose": {"x": 20.0, "y": 8.0, "z": 0, "yaw": yaw}, "floor": 3}
        for target in (place("走廊尽头", kind="object"), _entrance("尽头", "走廊"), _entrance("尽头")):
            (a,) = actions(cmd(act("Move", target=target)), st, world)
            assert a["waypoints"][-1][:2] == pytest.approx([want.x, want.y]), (yaw, target)
        (b,) = actions(cmd(act("Move", direction="west", target=place("走廊"))), st, world)
        assert b["waypoints"][-1][:2] == pytest.approx([west.x, west.y])
    # ahead as the robot will face by then: after turning round, or after arriving somewhere
    st = {"pose": {"x": 20.0, "y": 8.0, "z": 0, "yaw": 0.0}, "floor": 3}
    for said, want in ((cmd(act("TurnAround"), act("Move", target=place("走廊尽头", kind="object"))), west),
                       (cmd(act("Move", target=place("走廊西头", kind="object")), act("TurnAround"),
                            act("Move", target=_entrance("尽头", "走廊"))), east),
                       (cmd(act("Turn", direction="left", angle_deg=135), act("Move", target=_entrance("尽头"))), west)):
        got = actions(said, st, world)
        assert got[-1]["waypoints"][-1][:2] == pytest.approx([want.x, want.y]), said


def test_a_patrol_of_the_corridor_walks_it_end_to_end(world):
    """在走廊里巡逻, 巡逻一下走廊: to the corridor's nearer end, a look, to the other end, a look
    (from the start at its west end's side: west first; from a306, east first); 走到走廊的另一头
    is the end farther from the robot, 走到走廊中间 its middle."""
    from interaction.language import parse

    east, west = (world.place(n).location_on(3) for n in ("走廊东头", "走廊西头"))
    in_a306 = {"pose": {"x": 47.0, "y": 4.0, "z": 0, "yaw": 90.0}, "floor": 3}
    for text in ("在走廊里巡逻", "巡逻一下走廊", "沿着过道来回巡逻"):
        for state, first, then in ((None, west, east), (in_a306, east, west)):
            got = actions(parse(text).to_json(), state, world)
            assert [a["type"] for a in got] == ["follow_path", "observe", "follow_path", "observe"], text
            assert got[0]["waypoints"][-1][:2] == pytest.approx([first.x, first.y]), (text, state)
            assert got[2]["waypoints"][-1][:2] == pytest.approx([then.x, then.y]), (text, state)
    (a,) = actions(parse("走到走廊的另一头").to_json(), None, world)
    assert a["waypoints"][-1][:2] == pytest.approx([east.x, east.y])
    # 走到走廊中间: the middle of the corridor the robot is in (it was there already: the corridor)
    middle = world.place("走廊中间").location_on(3)
    for text in ("走到走廊中间", "回到走廊中央", "去过道的正中间"):
        (a,) = actions(parse(text).to_json(), None, world)
        assert a["waypoints"][-1][:2] == pytest.approx([middle.x, middle.y]), text


def test_a_patrol_said_so_many_times_walks_the_corridor_that_often(world):
    """巡逻走廊三次: the nearer end, then three walks to the other end, turn about, each with a look
    (a second 走廊远头 is farther from where the first left the robot); 来回 is there and back, two
    walks a time; 去走廊巡逻 is one walk."""
    from interaction.language import parse

    east, west = (world.place(n).location_on(3) for n in ("走廊东头", "走廊西头"))
    for text, walks in (("巡逻走廊三次", 3), ("在走廊里巡逻两遍", 2), ("在走廊里来回巡逻两趟", 4),
                        ("去走廊巡逻", 1), ("沿着走廊巡逻一次", 1)):
        got = actions(parse(text).to_json(), None, world)
        assert [a["type"] for a in got] == ["follow_path", "observe"] * (walks + 1), text
        ends = [a["waypoints"][-1][:2] for a in got if a["type"] == "follow_path"]
        want = [west, east, west, east, west][:walks + 1]
        assert ends == [pytest.approx([w.x, w.y]) for w in want], text


def test_a_room_on_a_side_is_seen_as_the_robot_will_stand(world):
    """左转然后进入右边的房间, 去走廊东头然后进入左边的房间: the side of the robot once it has turned or
    arrived (it was the side as it stood at the start); 走廊东头, which the parser can take for a
    thing in a longer sentence, is the place."""
    from interaction.language import parse

    def end(said):
        return actions(parse(said).to_json(), None, world)[-1]["waypoints"][-1][:2]

    def room(name):
        loc = world.place(name).location_on(3)
        return pytest.approx([loc.x, loc.y])

    # at the start (7, 8) facing east: a310's door is the nearest on the right; facing north after
    # 左转, the doors ahead in the north wall are on the right from a302 on
    assert end("进入右边的房间") == room("a310")
    assert end("左转然后进入右边的房间") == room("a302")
    assert end("去走廊东头然后进入左边的房间") == room("a305")


def test_a_limb_moved_a_way_moves_its_tool_tip_from_where_it_is(world):
    """右臂往左移一点, 左臂抬高五厘米, 右臂向前伸十厘米: the tool tip moved that way from where the
    telemetry says it is (from the front point when the limb was down), kept in the workspace;
    it walked the whole robot before. The body still shifts by walking; a limb entering a place
    is refused; 用左臂去a302拿包裹 walks and picks up with the left arm."""
    from interaction.language import parse

    lifted = {"gait": "1+5", "limbs": {"left_limb": "down", "right_limb": "lifted"},
              "reach": {"right_limb": [0.40, -0.05, 0.02], "left_limb": None}}
    (r,) = actions(parse("右臂往左移一点").to_json(), lifted, world)
    assert (r["type"], r["limb"]) == ("limb_reach", "right_limb")
    assert (r["x"], r["y"], r["z"]) == pytest.approx((0.40, -0.02, 0.02))
    got = actions(parse("左臂抬高五厘米").to_json(), lifted, world)
    assert [g["type"] for g in got] == ["limb_lift", "limb_reach"]
    assert (got[1]["x"], got[1]["y"], got[1]["z"]) == pytest.approx((0.42, 0.0, 0.05))
    got = actions(parse("右臂向前伸十厘米").to_json(), None, world)
    assert [g["type"] for g in got] == ["set_gait", "limb_lift", "limb_reach"] and got[2]["x"] == pytest.approx(0.45)
    # two nudges in one command: the second from where the first left the tip
    got = actions(cmd(act("Move", use="right_limb", direction="up", distance={"m": 0.02}),
                      act("Move", use="right_limb", direction="right", distance={"m": 0.02})), lifted, world)
    assert [(g["x"], g["y"], g["z"]) for g in got] == [pytest.approx((0.40, -0.05, 0.04)),
                                                     pytest.approx((0.40, -0.07, 0.04))]
    assert [a["type"] for a in actions(parse("机身往左移五厘米").to_json(), None, world)] == ["walk"]
    assert plan(parse("左臂放低五厘米").to_json(), None, world).actions == []     # down already: not lifted
    got = actions(parse("抬起左臂然后放低五厘米").to_json(), None, world)
    assert got[-1]["type"] == "limb_reach" and got[-1]["z"] == pytest.approx(-0.05)
    # 放低一点 lowers the lifted arm a little (it was lowered all the way, the gait changed back)
    (r,) = actions(parse("把右臂放低一点").to_json(), lifted, world)
    assert (r["type"], r["limb"], r["z"]) == ("limb_reach", "right_limb", pytest.approx(-0.01))
    with pytest.raises(PlanningError) as e:
        plan(cmd(act("MoveIn", use="right_limb", target=place("a306", relation="into"))), None, world)
    assert e.value.reason == "bad_use" and "手臂请说抬起、放下或伸出" in e.value.zh
    said = parse("用左臂去a302拿包裹")
    assert [(a.verb, a.use) for a in said.actions] == [("Move", None), ("PickUp", "left_limb")]
    assert plan(said.to_json(), None, world).actions[0].type == "follow_path"
    with pytest.raises(PlanningError) as e:
        plan(cmd(act("Move", use="right_limb")), {**lifted, "reach": {"right_limb": [0.4, "x", 0]}}, world)
    assert e.value.reason == "bad_state"


def test_looking_at_a_thing_walked_up_to_does_not_turn_away(world):
    """去检查那个箱子 + PalmLeft: the walk to the box on the left ends facing it, and the look
    follows without turning to the left again; said where the robot stands, it turns to look."""
    box = obj("箱子", dir="left")
    got = actions(cmd(act("Move", target={**place("箱子", kind="object"), "dir": "left"}), act("Observe", object=box)),
                  None, world)
    assert [g["type"] for g in got] == ["follow_path", "turn", "observe"]
    assert [g["type"] for g in actions(cmd(act("Observe", object=box)), None, world)] == ["turn", "observe"]


def test_a_bare_door_says_whose_and_the_main_door_is_the_buildings(world):
    """去门口 in the corridor, with no room gone to: it asks whose door (not a word close to 门口);
    去大门口 is the building's entrance, as 去新主楼门口."""
    with pytest.raises(PlanningError) as e:
        plan(cmd(act("Move", target=place("门口", kind="object"))), None, world)
    assert e.value.detail.endswith("(say whose: a306门口)") and "如 a306门口" in e.value.zh
    (a,) = actions(cmd(act("Move", target=place("大门口", kind="object"))), None, world)
    (b,) = actions(cmd(act("Move", target=place("新主楼门口"))), None, world)
    assert a["waypoints"][-1] == b["waypoints"][-1]


def test_going_out_in_a_room_leaves_the_room(world):
    """出去, 离开, 撤离 in a room, or after going into one (去a301然后出去): out of that room to the
    corridor (it walked a metre back). In the corridor, or with a way said (向后离开), a walk back."""
    from interaction.language import parse

    in_a301 = {"pose": {"x": 9.5, "y": 12.5, "z": 0.0, "yaw": 0.0}, "floor": 3}
    for said, state in (("出去", in_a301), ("撤离", in_a301), ("去a301然后出去", None)):
        got = actions(parse(said).to_json(), state, world)
        assert got[-1]["type"] == "follow_path" and got[-1]["source"] == len(parse(said).actions) - 1, said
        x, y = got[-1]["waypoints"][-1][:2]
        assert view_of(world).places_at(x, y, 3)[0] == "走廊", (said, x, y)
    for said, state in (("出去", None), ("向后离开", in_a301)):
        (a,) = actions(parse(said).to_json(), state, world)
        assert (a["type"], a["heading_deg"], a["distance_m"]) == ("walk", 180, 1.0), said


def test_leaving_a_thing_walks_away_from_it(world):
    """离开火焰, 远离火焰, 离火焰远一点: a walk straight away from the nearest fire on the robot's
    floor, until 2 m from it (1 m at least) or as far as said; far from it already, nothing to
    do, and so on another floor; none in the world (or none on the floor for a distance said), not
    found. From where the robot is when the walk's turn comes: after places gone to, turns and
    going up to the thing (去a509然后远离火焰, 靠近火焰然后离开火焰)."""
    from interaction.language import parse

    fire = next(o for o in world.objects if o["name"] == "火焰")
    near = {"pose": {"x": fire["x"] - 1.5, "y": fire["y"] + 0.5, "z": 0, "yaw": 90.0}, "floor": fire["floor"]}
    away = math.degrees(math.atan2(0.5, -1.5)) - 90.0
    for text, metres in (("离开火焰", 1.0), ("远离火焰两米", 2.0), ("离火焰远一点", 0.3)):
        (a,) = actions(parse(text).to_json(), near, world)
        assert a["type"] == "walk" and a["distance_m"] == pytest.approx(metres), text
        assert a["heading_deg"] == pytest.approx(away, abs=0.2), text
    far = {**near, "pose": {**near["pose"], "x": fire["x"] - 5.0}}
    assert plan(parse("避开火焰").to_json(), far, world).actions == []
    with pytest.raises(PlanningError) as e:       # dropped, the Leave still counts in the steps said
        plan(parse("避开火焰然后去a999").to_json(), far, world)
    assert e.value.source == 1 and e.value.detail.startswith("Move (action 2)")
    assert plan(parse("离开火焰").to_json(), {**near, "floor": 3}, world).actions == []
    for said in ("离开火焰两米", "离开手机"):        # (离开炸弹 is the 爆炸物's: thing_aliases)
        with pytest.raises(PlanningError) as e:
            plan(parse(said).to_json(), {**near, "floor": 3}, world)
        assert e.value.reason == "object_not_found" and e.value.zh.startswith("第1步（离开）"), said
    turn, walk = actions(parse("左转然后离开火焰").to_json(), near, world)
    assert (turn["angle_deg"], walk["type"]) == (90, "walk")
    assert walk["heading_deg"] == pytest.approx(away - 90.0, abs=0.2)
    got = actions(parse("去a509然后看看火焰然后远离火焰").to_json(), None, world)
    # (the look turns to face the fire first: a look for a thing faces the one in sight)
    assert [g["type"] for g in got] == ["follow_path", "turn", "observe", "walk"] and got[-1]["source"] == 2
    end = got[0]["waypoints"][-1]           # in a509, nearer the fire than 2 m: away until 2 m (1 m at least)
    d = math.hypot(end[0] - fire["x"], end[1] - fire["y"])
    assert d < 2.0 and got[-1]["distance_m"] == pytest.approx(max(1.0, 2.0 - d), abs=0.01)
    # after going up to it (and after a walk away, which the next Leave starts from): away from
    # where the robot stands then, till 2 m from it
    for said, n in (("靠近火焰然后离开火焰", 1), ("靠近火焰然后离开火焰两米然后离开火焰", 1), ("去a509然后离开火焰然后离开火焰", 1)):
        start = near if said.startswith("靠近") else {"pose": {"x": 7.0, "y": 8.0, "yaw": 0.0}}
        got = actions(parse(said).to_json(), near if said.startswith("靠近") else None, world)
        walks = [(a, x, y) for a, x, y, _ in _poses(got, start["pose"]["x"], start["pose"]["y"], start["pose"]["yaw"])
                 if a["type"] == "walk" and a["source"] >= 1]
        assert len(walks) == n and walks[-1][0] is got[-1], said
        a, x, y = walks[-1]
        assert math.hypot(x - fire["x"], y - fire["y"]) == pytest.approx(2.0 if "两米" not in said else 2.7, abs=0.1), said


def _nearest_m(waypoints, o):
    """How near a route comes to a thing's footprint, on the thing's floor (every 5 cm along it)."""
    from planning.tasks.facts import footprint_point

    wps = [w for w in waypoints if len(w) < 3 or w[2] == o["floor"]]
    best = math.inf
    for a, b in zip(wps, wps[1:]):
        n = max(int(math.hypot(b[0] - a[0], b[1] - a[1]) / 0.05), 1)
        for j in range(n + 1):
            x, y = a[0] + (b[0] - a[0]) * j / n, a[1] + (b[1] - a[1]) * j / n
            qx, qy = footprint_point(o, x, y)
            best = min(best, math.hypot(qx - x, qy - y))
    return best


def test_behind_a_thing_is_its_far_side(world):
    """走到防爆罐后面, 绕过防爆罐, 躲到桌子后面: a route to the thing's far side as the robot comes up
    to it, never nearer it than the robot's radius, ending facing on past it; a thing that is not
    furniture (on no map: 危险品) is gone round by its side, not over; from where the robot is when
    its turn comes; a thing the world has nowhere is not found."""
    from interaction.language import parse

    radius = world.robot_radius_m
    can = next(o for o in world.objects if o["name"] == "防爆罐" and o["floor"] == 3)
    corridor = {"pose": {"x": 30.0, "y": 8.0, "z": 0, "yaw": 0.0}, "floor": 3}
    for text in ("走到防爆罐后面", "绕过防爆罐", "绕到防爆罐后面去", "快速绕过防爆罐", "躲到防爆罐的背后"):
        got = actions(parse(text).to_json(), corridor, world)
        a, end = got[0], got[0]["waypoints"][-1]
        assert [g["type"] for g in got] == ["follow_path", "turn"], text
        assert end[0] > can["x"] + can["size"][0] / 2 + radius, text
        assert abs(end[1] - can["y"]) < 0.6 and _nearest_m(a["waypoints"], can) >= radius - 0.05, text
        *_, (_, x, y, yaw) = _poses(got, 30.0, 8.0, 0.0)
        assert abs(yaw) < 5, text       # on along the corridor, the way it went
    walk_first, past, _ = actions(parse("前进两米然后走到防爆罐后面").to_json(), corridor, world)
    assert walk_first["type"] == "walk" and past["waypoints"][0][:2] == [32.0, 8.0]
    got = actions(parse("绕过防爆罐然后前进两米").to_json(), corridor, world)
    assert [a["type"] for a in got] == ["follow_path", "turn", "walk"] and got[-1]["distance_m"] == 2.0
    # the table of a305 all but fills the room's depth: beyond it, past its end if need be
    table = next(o for o in world.objects if o["name"] == "桌子" and o["floor"] == 3)
    a = actions(parse("躲到桌子后面").to_json(), None, world)[0]
    end = a["waypoints"][-1]
    assert end[1] > table["y"] and _nearest_m(a["waypoints"], table) >= radius - 0.05
    # the 危险品 of a306 is on no map: the route keeps its radius off it all the same
    thing = next(o for o in world.objects if o["name"] == "危险品" and o["floor"] == 3)
    for text in ("走到危险品后面", "去a306的危险品后面"):
        a = actions(parse(text).to_json(), corridor, world)[0]
        end = a["waypoints"][-1]
        assert _nearest_m(a["waypoints"], thing) >= radius - 0.05, text
        assert _nearest_m([end, end], thing) < 1.0 and end[1] < thing["y"], text      # the door is north of it
    # 从右侧绕过: by its right (the corridor's south side) first; its left is against the wall
    got = actions(parse("从右侧绕过防爆罐然后前进两米").to_json(), corridor, world)
    assert [g["type"] for g in got] == ["follow_path", "turn", "follow_path", "turn", "walk"]
    by, past = got[0]["waypoints"][-1], got[2]["waypoints"][-1]
    assert by[1] < can["y"] - can["size"][1] / 2 and past[0] > can["x"] + can["size"][0] / 2 + radius
    with pytest.raises(PlanningError) as e:
        plan(parse("从左边绕过防爆罐").to_json(), corridor, world)
    assert e.value.reason == "no_route" and e.value.zh == "第1步（移动）：防爆罐左边没有能站的地方"
    # 走到箱子左边 is beside it on the left as the robot comes up to it; 向左走到箱子 goes up to it
    box = next(o for o in world.objects if o["name"] == "箱子")
    left = actions(parse("走到箱子左边").to_json(), corridor, world)[0]["waypoints"][-1]
    up = actions(parse("向左走到箱子").to_json(), corridor, world)[0]["waypoints"][-1]
    assert left != up and _nearest_m([left, left], box) >= radius - 0.05
    # a spot is no place things are looked for in: the 危险品 after it is the nearest one
    got = actions(parse("绕过防爆罐然后拿起危险品").to_json(), corridor, world)
    assert got[2]["type"] == "follow_path" and got[2]["source"] == 1
    assert _nearest_m(got[2]["waypoints"][-1:] * 2, thing) < 0.6
    with pytest.raises(PlanningError) as e:
        plan(parse("走到手机后面").to_json(), corridor, world)
    assert e.value.reason == "object_not_found"


def test_reset_brings_back_the_resting_pose(world):
    """复位 from a lifted limb with the speculum out and the body down: the speculum in, the limb
    down, the body up, the walking gait back; from the resting pose, nothing to do."""
    from interaction.language import parse

    busy = {"pose": {"x": 20.0, "y": 8.0, "z": 0, "yaw": 0}, "floor": 3, "gait": "1+5",
            "limbs": {"left_limb": "down", "right_limb": "lifted"},
            "tools": {"clamp": "closed", "scissors": "closed", "speculum": "extended"},
            "body": {"height": "hunker", "rotate_deg": 0}}
    got = actions(parse("复位").to_json(), busy, world)
    did = [(g["type"], g.get("tool") or g.get("limb") or g.get("level") or g.get("gait")) for g in got]
    assert did[:2] == [("tool", "speculum"), ("limb_lower", "right_limb")]
    assert sorted(did[2:]) == [("body_height", "stand"), ("set_gait", "3+3")]
    assert plan(parse("恢复初始姿态").to_json(), None, world).actions == []


def test_the_body_turned_forward_is_square_on_the_legs_again(world):
    """身体回正 (a body Turn forward): body_rotate to 0, wherever it was turned; the whole robot
    still cannot turn "forward"."""
    turned = {"body": {"height": "stand", "rotate_deg": 10.0}}
    (a,) = actions(cmd(act("Turn", use="body", direction="forward")), turned, world)
    assert (a["type"], a["angle_deg"]) == ("body_rotate", 0.0)
    with pytest.raises(PlanningError) as e:
        plan(cmd(act("Turn", direction="forward")), None, world)
    assert e.value.reason == "bad_direction"


def test_lifting_right_after_taking_hold_lifts_the_thing(world):
    """夹住包裹然后抬起来 (a PutUp that names no limb, after a Clamp of a thing): the thing held is
    lifted, as 拿起包裹 does; it is not "which use"."""
    (clamp, lift) = (act("Clamp", object=obj("包裹")), act("PutUp"))
    got = actions(cmd(clamp, lift), None, world)
    assert [g["type"] for g in got][-2:] == ["tool", "limb_reach"] and got[-2]["op"] == "close"
    assert got[-1]["limb"] == "left_limb" and got[-1]["source"] == 1 and got[-1]["z"] > got[-4]["z"]
    with pytest.raises(PlanningError) as e:
        plan(cmd(act("PutUp")), None, world)        # alone it still asks which
    assert e.value.reason == "missing"


def test_a_thing_carried_out_leaves_the_room_it_lay_in(world):
    """把易燃物搬出去: up to the nearest 易燃物 (a303's), out of a303 with it, set down outside;
    去a306把易燃物搬出去 the one in a306. 去a306拿起危险品然后离开a306 leaves after the pickup (it left
    a306 before going back in to the 危险品, and stayed there), and 拿起危险品然后离开a306 from the
    corridor leaves too (it had never been in a306, so there was nothing to leave)."""
    from interaction.language import parse

    def trips(said):
        return [(a["source"], a["type"], a.get("waypoints", [[None, None]])[-1][:2])
                for a in actions(parse(said).to_json(), None, world) if a["type"] in ("follow_path", "tool")]

    for said, room in (("把易燃物搬出去", "a303"), ("去a306把易燃物搬出去", "a306"), ("把易燃物搬出房间", "a303")):
        got, n = trips(said), len(parse(said).actions)       # ... PickUp, Leave, PutDown
        took = [g for g in got if g[0] < n - 2 and g[1] == "follow_path"][-1]
        assert room in view_of(world).places_at(took[2][0], took[2][1], 3), said
        leave = next(g for g in got if g[0] == n - 2)
        assert leave[1] == "follow_path" and leave[2][1] == pytest.approx(8.0), said   # the corridor
        assert [g[0] for g in got if g[1] == "tool"][-2:] == [n - 1, n - 1], said          # set down after
    for said in ("去a306拿起危险品然后离开a306", "拿起危险品然后离开a306"):
        got = trips(said)
        last = [g for g in got if g[1] == "follow_path"][-1]
        assert last[2][1] == pytest.approx(8.0) and last[0] == len(parse(said).actions) - 1, said
        assert [g[2][1] for g in got if g[1] == "follow_path"].count(8.0) == 1, said


def test_a_thing_taken_to_the_door_goes_to_its_rooms_door(world):
    """把危险品拿到门口: up to the 危险品, carried to a306's door (the room it lay in) and set down
    there; 把危险品拿到a301门口 to a301's (both were 找不到门口). Facing east already, 面向东边 has
    nothing to do (it turned 0°)."""
    from interaction.language import parse

    for said, door in (("把危险品拿到门口", "a306门口"), ("把易燃物拿到门口", "a303门口"), ("把危险品拿到a301门口", "a301门口")):
        got = actions(parse(said).to_json(), None, world)
        end = [a for a in got if a["type"] == "follow_path"][-1]["waypoints"][-1]
        spot = world.place(door).location_on(3)
        assert end[:2] == [pytest.approx(spot.x), pytest.approx(spot.y)], said
        assert [(a["type"], a.get("op")) for a in got][-4:-2] == [("tool", "open"), ("tool", "close")], said
    assert plan(parse("面向东边").to_json(), None, world).actions == []
    assert [a["angle_deg"] for a in actions(parse("面向北边").to_json(), None, world)] == [90.0]


def test_a_room_entered_after_a_turn_is_the_one_ahead(world):
    """右转进入房间 in the corridor: the room whose door is then ahead (a309's, 1.5 m aside); with no
    door ahead (左转 there faces the wall between a302 and a303), or no turn, it asks which room
    (it said 不认识的地点：房间); standing at a room's door, it is that room."""
    from interaction.language import parse

    corridor = {"pose": {"x": 20.0, "y": 8.0, "z": 0, "yaw": 0.0}, "floor": 3}
    got = actions(parse("右转进入房间").to_json(), corridor, world)
    a309 = world.place("a309").location_on(3)
    assert got[0]["type"] == "turn" and got[-1]["waypoints"][-1][:2] == [pytest.approx(a309.x), pytest.approx(a309.y)]
    for said, step in (("左转然后进入房间", 2), ("进入房间", 1)):
        with pytest.raises(PlanningError) as e:
            plan(parse(said).to_json(), corridor, world)
        assert (e.value.reason, e.value.source) == ("unknown_place", step - 1), said
        assert e.value.zh == f"第{step}步（进入）：请说是哪个房间（如 进入a306），或指向它（进入那个房间）"
    # at a room's door (去a306门口 before): into that room
    door = {"pose": {"x": 48.5, "y": 7.6, "z": 0, "yaw": -90.0}, "floor": 3}
    a306 = world.place("a306").location_on(3)
    (into,) = actions(parse("进入房间").to_json(), door, world)
    assert into["waypoints"][-1][:2] == [pytest.approx(a306.x), pytest.approx(a306.y)]


def test_what_the_clamp_holds_is_carried_to_a_place_said_without_it(world):
    """放到a301 with the 危险品 held since an earlier command: carried to a301 and set down (it did
    nothing: every goal held); holding nothing, it is refused. 把手里的东西放下 sets down the thing
    held (东西 names it; it said not holding 东西)."""
    from interaction.language import parse

    holding = dict(lifted("left_limb", holding="危险品"), pose={"x": 20.0, "y": 8.0, "z": 0, "yaw": 0}, floor=3)
    got = actions(parse("放到a301").to_json(), holding, world)
    a301 = world.place("a301").location_on(3)
    assert got[0]["type"] == "follow_path" and got[0]["waypoints"][-1][:2] == [pytest.approx(a301.x),
                                                                                pytest.approx(a301.y)]
    assert ("tool", "open") in [(a["type"], a.get("op")) for a in got]
    with pytest.raises(PlanningError) as e:
        plan(parse("放到a301").to_json(), None, world)
    assert (e.value.reason, e.value.source, e.value.zh) == ("not_holding", 0, "第1步（放置）：没有夹着东西，放不到a301")
    got = actions(parse("把手里的东西放下").to_json(), holding, world)
    assert [(a["type"], a.get("op")) for a in got][1] == ("tool", "open")


def test_walking_to_the_wall_goes_as_far_as_the_way_is_free(world):
    """往前走到墙边 in the corridor: as far as the grid grown by the robot's radius is free, 0.1 m short
    (the 防爆罐 in the corridor is the wall ahead here); 右转然后走到墙边 walks the way it faces after
    the turn; with the wall right there it says so (it looked for a thing named 墙边)."""
    from interaction.language import parse
    from planning.tasks.facts import free_ahead_m

    corridor = {"pose": {"x": 20.0, "y": 8.0, "z": 0, "yaw": 0.0}, "floor": 3}
    (walk,) = actions(parse("往前走到墙边").to_json(), corridor, world)
    free = free_ahead_m(world.floors[3], 20.0, 8.0, 0.0)
    assert walk["type"] == "walk" and walk["heading_deg"] == 0 and walk["distance_m"] == pytest.approx(free - 0.1)
    assert 15.0 < walk["distance_m"] < 18.0          # short of the tank at x = 37.7
    turn, walk = actions(parse("右转然后走到墙边").to_json(), corridor, world)
    assert (turn["angle_deg"], walk["heading_deg"]) == (-90.0, 0) and walk["distance_m"] < 1.0
    with pytest.raises(PlanningError) as e:
        plan(parse("向右走到墙边然后向右走到墙边").to_json(), corridor, world)
    assert (e.value.reason, e.value.source, e.value.zh) == ("no_route", 1, "第2步（移动）：右边已经是墙了")


def test_walking_along_the_wall_keeps_beside_it_as_far_as_the_way_is_free(world):
    """沿着墙走 in the corridor (it walked up to the wall ahead): a step to the nearer wall, the body
    0.15 m off it, then on along the corridor as far as the way is free. 贴着右边的墙往前走 takes
    the south wall, and goes past where the 防爆罐 (against the north wall) stops the north side;
    靠着左边的墙走 the north one (靠墙 was a thing). In a302's middle it steps to the nearer side wall,
    3 m off, and walks on beside it; in the 1楼 lobby's middle no wall is near (7.6 m); facing the
    corridor's east end there is no way on."""
    from interaction.language import parse

    corridor = {"pose": {"x": 20.0, "y": 8.0, "z": 0, "yaw": 5.0}, "floor": 3}
    (north,) = actions(parse("靠着左边的墙走").to_json(), corridor, world)
    (south,) = actions(parse("贴着右边的墙往前走").to_json(), corridor, world)
    (near,) = actions(parse("沿着墙走").to_json(), corridor, world)
    assert near["type"] == "follow_path" and near["waypoints"] in (north["waypoints"], south["waypoints"])
    radius = world.robot_radius_m
    for got, wall_y, sign in ((north, 8.9, 1), (south, 7.1, -1)):      # the walls' faces
        (x0, y0, _), (x1, y1, _), (x2, y2, f) = got["waypoints"]
        assert (x0, y0, x1, f) == (20.0, 8.0, 20.0, 3) and y2 == y1           # sideways, then along the map's x
        assert abs(wall_y - y1) == pytest.approx(radius + 0.15, abs=0.06), got["waypoints"]
        assert sign * (y1 - 8.0) > 0
    assert north["waypoints"][-1][0] < 38.0 - 0.12 - radius < south["waypoints"][-1][0]
    room = {"pose": {"x": 18.5, "y": 12.5, "z": 0, "yaw": 0.0}, "floor": 3}       # a302: y 9–16, x 14–23
    (inside,) = actions(parse("沿着墙走").to_json(), room, world)
    (x0, y0, _), (x1, y1, _), (x2, y2, _) = inside["waypoints"]
    assert x1 == x0 and y2 == y1 and min(abs(15.9 - y1), abs(y1 - 9.1)) == pytest.approx(radius + 0.15, abs=0.06)
    assert 21.5 < x2 < 23.0, inside["waypoints"]                                  # on to the east wall
    lobby = {"pose": {"x": 27.5, "y": 8.0, "z": 0, "yaw": 0.0}, "floor": 1}
    with pytest.raises(PlanningError) as e:
        plan(parse("沿着墙走").to_json(), lobby, world)
    assert e.value.zh == "第1步（移动）：附近 5 米内没有墙可以沿着走", e.value.zh
    end = {"pose": {"x": 49.5, "y": 8.0, "z": 0, "yaw": 0.0}, "floor": 3}
    with pytest.raises(PlanningError) as e:
        plan(parse("沿着左边的墙走").to_json(), end, world)
    assert e.value.zh == "第1步（移动）：沿着墙往前已经没有路了", e.value.zh


def test_a_walk_longer_than_the_free_way_is_refused_before_it_starts(world):
    """向前走二十米 with the 防爆罐 17 m ahead, 右转然后向前走两米 facing the corridor wall: refused with
    how far the way is free and what to say instead (the robot walked into them until its walk timed
    out); as far as the way is free, and a walk away from furniture it stands next to, are walked."""
    from interaction.language import parse
    from planning.tasks.facts import free_walk_m

    corridor = {"pose": {"x": 20.0, "y": 8.0, "z": 0, "yaw": 0.0}, "floor": 3}
    free = free_walk_m(world.floors[3], 20.0, 8.0, 0.0)
    assert 17.0 < free < 18.0           # the tank at x = 37.7, half a body to the left of the way
    with pytest.raises(PlanningError) as e:
        plan(parse("向前走二十米").to_json(), corridor, world)
    assert (e.value.reason, e.value.source) == ("no_route", 0)
    assert e.value.zh == f"第1步（移动）：前方约 {free:.1f} 米就是墙或障碍物，走不了 20 米（可以说“往前走到墙边”）"
    with pytest.raises(PlanningError) as e:
        plan(parse("右转然后向前走两米").to_json(), corridor, world)
    assert e.value.source == 1 and "走不了 2 米" in e.value.zh
    (walk,) = actions(parse("向前走十五米").to_json(), corridor, world)
    assert walk["distance_m"] == 15.0
    assert [a["type"] for a in actions(parse("向右走半米").to_json(), corridor, world)] == ["walk"]
    tank = next(o for o in world.objects if o["name"] == "防爆罐" and o["floor"] == 3)
    near = {"pose": {"x": tank["x"] - 0.5, "y": tank["y"], "z": 0, "yaw": 0.0}, "floor": 3}
    (back,) = actions(parse("后退一米").to_json(), near, world)        # inside the grown grid: still walked
    assert back["heading_deg"] == 180 and back["distance_m"] == 1.0
    # no telemetry (no world given): where it stands is not known, so nothing is refused; nor on a
    # floor the robot does not report (the flat test floor), though a thing named loads the world
    assert plan(parse("向前走五十米").to_json(), None).actions
    flat = {"pose": {"x": 7.0, "y": 8.0, "z": 0, "yaw": -90.0}}
    assert [a["type"] for a in actions(parse("向前走3米然后检查包裹").to_json(), flat)] == ["walk", "observe"]
    with pytest.raises(PlanningError):
        plan(parse("向前走3米然后检查包裹").to_json(), {**flat, "floor": 3})


def test_a_top_higher_than_the_clamp_gets_is_no_place_to_set_down(world):
    """放到桌子上, 放在箱子上面: the table's top is 75 cm up and the box's 40 cm, the clamp gets 22 cm
    up standing (robot.json), so each is refused with what to say instead (the thing was let go
    beside the table, on the floor); 放到桌子旁边 sets it down there."""
    from interaction.language import parse

    for said, step, top in (("把危险品放到桌子上", 1, 75), ("把危险品放在箱子上面", 1, 40), ("拿起危险品然后放到桌子上", 2, 75)):
        with pytest.raises(PlanningError) as e:
            plan(parse(said).to_json(), None, world)
        assert (e.value.reason, e.value.source) == ("too_high", step - 1), said
        thing = "箱子" if "箱子" in said else "桌子"
        assert e.value.zh == f"第{step}步（放置）：{thing}太高（{top} 厘米），夹钳最高只能放到 22 厘米（可以说：放到{thing}旁边）"
    got = actions(parse("把危险品放到桌子旁边").to_json(), None, world)
    assert [(a["type"], a.get("op")) for a in got][-1] == ("tool", "open")


def test_what_is_only_looked_at_is_never_handled(world):
    """拿起火焰, 剪断火焰, 夹住门缝, 把火焰放进防爆罐: the world's look_only things (a fire, a gap) are
    refused with what the robot can do (the clamp went for the fire); 东西 is never one of them,
    and looking at them, going up to them and the speculum in the gap are as before."""
    from interaction.language import parse

    on5 = {"pose": {"x": 40.0, "y": 8.0, "z": 0, "yaw": 0}, "floor": 5}
    for said in ("拿起火焰", "剪断火焰", "夹住火焰", "把火焰放进防爆罐", "剪断门缝", "夹住门缝"):
        with pytest.raises(PlanningError) as e:
            plan(parse(said).to_json(), on5 if "火焰" in said else None, world)
        assert (e.value.reason, e.value.source) == ("not_handled", 0), said
        assert "只能观察、靠近或远离，不能" in e.value.zh and "is not handled" in e.value.detail
    with pytest.raises(PlanningError) as e:
        plan(parse("去a509然后拿起东西").to_json(), on5, world)      # the fire is all a509 has
    assert e.value.reason == "object_not_found" and e.value.source == 1
    assert [a["type"] for a in actions(parse("检查火焰").to_json(), on5, world)] == ["observe"]
    assert actions(parse("靠近火焰").to_json(), on5, world)[0]["type"] == "follow_path"
    got = actions(parse("用窥镜检查门缝").to_json(), None, world)
    assert ("tool", "extend") in [(a["type"], a.get("op")) for a in got]
    assert (got[-1]["type"], got[-1]["object"]) == ("observe", "门缝")


def test_furniture_is_too_big_to_lift_but_can_be_clamped(world):
    """拿起桌子, 把箱子搬到a302, 去走廊拿起防爆罐, 夹住箱子然后抬起来: the world's obstacles (箱子 0.6 m,
    桌子 3 m, 防爆罐 0.9 m tall) are refused with why; they were lifted in the clamp. 夹住防爆罐 still
    holds it where it stands, and a thing taken out of a 箱子 is no furniture."""
    from interaction.language import parse

    for said, step in (("拿起桌子", 1), ("把箱子搬到a302", 1), ("去走廊拿起防爆罐", 2), ("把防爆罐放进箱子", 1),
                       ("把桌子拿出来", 1)):
        with pytest.raises(PlanningError) as e:
            plan(parse(said).to_json(), None, world)
        assert e.value.reason == "too_big" and e.value.source == step - 1, said
        assert "太大，机器人拿不起来" in e.value.zh and "too big to lift" in e.value.detail
    with pytest.raises(PlanningError) as e:
        plan(cmd(act("Clamp", object=obj("箱子")), act("PutUp")), None, world)
    assert e.value.reason == "too_big" and e.value.source == 1
    assert [a["op"] for a in actions(parse("夹住防爆罐").to_json(), None, world) if a["type"] == "tool"][-1] == "close"
    got = actions(cmd(act("TakeOut", object=obj("钥匙"), target=place("箱子", kind="object", relation="from"))),
                  None, world)
    assert ("tool", "close") in [(a["type"], a.get("op")) for a in got]


def test_a_walk_along_the_corridor_for_a_distance_walks_it(world):
    """沿走廊前进三米 (the corridor its target, a distance with it): the walk, not "nothing to do"
    because the robot is in the corridor already; from a room it goes out first, then walks."""
    in_corridor = {"pose": {"x": 20.0, "y": 8.0, "z": 0, "yaw": 0.0}, "floor": 3}
    (a,) = actions(cmd(act("Move", direction="forward", distance={"m": 3}, target=place("走廊"))), in_corridor, world)
    assert a["type"] == "walk" and a["distance_m"] == pytest.approx(3.0) and a["heading_deg"] == 0
    (b,) = actions(cmd(act("Move", duration_s=10, target=place("走廊"))), in_corridor, world)
    assert b["type"] == "walk" and b["heading_deg"] == 0 and b["distance_m"] > 0
    in_a306 = {"pose": {"x": 45.5, "y": 3.5, "z": 0, "yaw": 90.0}, "floor": 3}
    got = actions(cmd(act("Move", distance={"m": 2}, target=place("楼道"))), in_a306, world)
    assert [g["type"] for g in got] == ["follow_path", "walk"] and got[1]["distance_m"] == pytest.approx(2.0)
    # a place that is no corridor keeps its meaning: there (a distance with it is not a walk of its own)
    (c,) = actions(cmd(act("Move", distance={"m": 3}, target=place("a301"))), in_corridor, world)
    assert c["type"] == "follow_path"


@pytest.mark.parametrize("target, en, zh", [
    (place("四楼"), "(the building's floors: 1楼, 3楼, 5楼)", "（楼层只有 1楼、3楼、5楼）"),
    (place("a401"), "(did you mean a301, a501?)", "（是不是 a301、a501？）"),
    (place("a311"), "(the rooms are a301–a310)", "（房间有 a301–a310）"),
    (place("图书管", kind="object"), "(did you mean 图书馆?)", "（是不是 图书馆？）"),
    (place("会议事", kind="object"), "(did you mean 会议室?)", "（是不是 会议室？）"),
])
def test_an_unknown_place_says_what_was_meant(world, target, en, zh):
    """A place the world does not know names what the operator may have meant: the floors there
    are, the same room on the other floors, the rooms of the floor, a name or alias close to it."""
    with pytest.raises(PlanningError) as e:
        plan(cmd(act("Move", target=target)), None, world)
    assert e.value.reason in ("unknown_place", "object_not_found")
    assert e.value.detail.endswith(en) and e.value.zh.endswith(zh)
    with pytest.raises(PlanningError) as far:       # nothing close: no hint
        plan(cmd(act("Move", target=place("火星塞", kind="object"))), None, world)
    assert far.value.detail == "Move (action 1): object not found: 火星塞"


def test_leave_or_look_at_the_room_with_no_name(world):
    """退出房间, 检查房间: the room the robot is in, or the one the Command went to before."""
    in_a306 = {"pose": {"x": 45.5, "y": 3.5, "z": 0, "yaw": 0}, "floor": 3}
    (a,) = actions(cmd(act("Leave", target=place("房间", kind="indoor", relation="from"))), in_a306, world)
    assert a["type"] == "follow_path" and 7.0 <= a["waypoints"][-1][1] <= 9.0        # out in the corridor
    got = actions(cmd(act("Move", target=place("a301")), act("Observe", target=place("房间", relation="in"))),
                  in_a306, world)
    assert [g["type"] for g in got] == ["follow_path", "observe"]
    with pytest.raises(PlanningError, match=r"Leave \(action 1\): the robot is in no room, so 房间 names none") as e:
        plan(cmd(act("Leave", target=place("房间", relation="from"))), None, world)     # in the corridor
    assert (e.value.reason, e.value.source) == ("unknown_place", 0)
    # an Observe of a room is looked at from inside it: 检查a301然后退出房间 leaves a301
    got = actions(cmd(act("Observe", target=place("a301", relation="in")),
                      act("Leave", target=place("房间", kind="indoor", relation="from"))), in_a306, world)
    assert [g["type"] for g in got] == ["follow_path", "observe", "follow_path"]
    a301 = world.place("a301").location_on(3)
    assert got[0]["waypoints"][-1][:2] == [pytest.approx(a301.x), pytest.approx(a301.y)]
    assert 7.0 <= got[2]["waypoints"][-1][1] <= 9.0 and abs(got[2]["waypoints"][-1][0] - a301.x) < 2.0


def test_leave_the_building_and_an_outdoor_spot(world):
    """离开新主楼 said inside goes out of the building and 10 m down its road; 离开维视酒店 said at
    the hotel walks 10 m along the road ahead (it went to a corridor of the building)."""
    (a,) = actions(cmd(act("Leave", target=place("新主楼", kind="outdoor", relation="from"))), None, world)
    x, y = world.roads.nodes[world.roads.spots["新主楼"]]
    assert a["type"] == "follow_path" and {w[2] for w in a["waypoints"]} >= {3, 0}
    end = a["waypoints"][-1]
    assert end[2] == 0 and math.hypot(end[0] - x, end[1] - y) == pytest.approx(10.0, abs=0.01)
    hx, hy = world.roads.nodes["hotel"]
    for yaw in (0, 180):
        at_hotel = {"pose": {"x": hx, "y": hy, "z": 0, "yaw": yaw}, "floor": 0}
        (b,) = actions(cmd(act("Leave", target=place("维视酒店", kind="outdoor", relation="from"))), at_hotel, world)
        ex, ey, ef = b["waypoints"][-1]
        assert ef == 0 and math.hypot(ex - hx, ey - hy) == pytest.approx(10.0, abs=0.01)
        assert (ex - hx) * math.cos(math.radians(yaw)) > 0        # the road ahead


def test_leave_a_room_the_robot_is_not_in_needs_nothing(world):
    p = plan(cmd(act("Leave", target=place("会议室", relation="from"))), None, world)
    assert p.actions == [] and "nothing to do" in p.text


def test_turns():
    assert actions(cmd(act("Turn", direction="left", angle_deg=90)))[0]["angle_deg"] == 90
    assert actions(cmd(act("Turn", direction="right")))[0]["angle_deg"] == -90
    assert actions(cmd(act("Turn", direction="clockwise", angle_deg=60)))[0]["angle_deg"] == -60
    assert actions(cmd(act("Turn", direction="counterclockwise", angle_deg=30)))[0]["angle_deg"] == 30
    assert actions(cmd(act("TurnAround")))[0]["angle_deg"] == 180


def test_turn_to_a_compass_direction():
    (a,) = actions(cmd(act("Turn", direction="north")), {"pose": {"x": 0, "y": 0, "z": 0, "yaw": 0}})
    assert a["angle_deg"] == 90


def test_body_turn_rotates_the_body_only():
    got = actions(cmd(act("Turn", use="body", direction="clockwise", angle_deg=5),
                      act("Move", direction="forward", distance={"amount": "little"})))
    assert [(a["type"], a["source"]) for a in got] == [("body_rotate", 0), ("walk", 1)]
    assert got[0]["angle_deg"] == -5


# ---- body and limbs -----------------------------------------------------------------------

def test_put_up_a_limb_switches_to_the_wave_gait_first():
    got = actions(cmd(act("PutUp", use="left_limb")))
    assert [(a["type"], a.get("gait"), a.get("limb")) for a in got] == [
        ("set_gait", "1+5", None), ("limb_lift", None, "left_limb")]


def test_leg_1_and_leg_2_are_the_integrated_limbs():
    assert actions(cmd(act("PutUp", use="leg_2")))[-1]["limb"] == "right_limb"


def test_put_down_a_limb_restores_the_gait():
    got = actions(cmd(act("PutDown", use="left_limb")), lifted("left_limb"))
    assert [(a["type"], a.get("limb") or a.get("gait")) for a in got] == [
        ("limb_lower", "left_limb"), ("set_gait", "3+3")]


def test_put_down_one_of_two_lifted_limbs_keeps_the_stable_gait():
    st = {"gait": "1+5", "limbs": {"left_limb": "lifted", "right_limb": "lifted"}}
    assert kinds(plan(cmd(act("PutDown", use="right_limb")), st)) == ["limb_lower"]


def test_body_up_and_down():
    got = actions(cmd(act("PutDown", use="body")))
    assert [(a["type"], a["level"]) for a in got] == [("body_height", "hunker")]
    got = actions(cmd(act("PutUp", use="body")), {"body": {"height": "hunker"}})
    assert [(a["type"], a["level"]) for a in got] == [("body_height", "stand")]


def test_keep_becomes_a_wait():
    got = actions(cmd(act("PutUp", use="left_limb"), act("Keep", use="left_limb", duration_s=5),
                      act("PutDown", use="left_limb")))
    assert [a["type"] for a in got] == ["set_gait", "limb_lift", "wait", "limb_lower", "set_gait"]
    assert got[2]["duration_s"] == 5 and [a["source"] for a in got] == [0, 0, 1, 2, 2]
    assert got[-1]["gait"] == "3+3"
    (a,) = actions(cmd(act("Keep")))
    assert (a["type"], a["duration_s"]) == ("wait", 5)


def test_paper_example_lift_left_hand_then_walk_a_little():
    got = actions(cmd(act("PutUp", use="left_limb"),
                      act("Move", direction="forward", distance={"amount": "little"})))
    assert [a["type"] for a in got] == ["set_gait", "limb_lift", "walk"]
    assert got[2]["gait"] == "1+5" and got[2]["distance_m"] == 0.3 and got[2]["source"] == 1


def test_loosen_the_clamp():
    got = actions(cmd(act("Loosen", use="clamp")))
    assert [a["type"] for a in got] == ["set_gait", "limb_lift", "tool"]
    assert (got[2]["tool"], got[2]["op"]) == ("clamp", "open")


def test_lifting_a_thing_picks_it_up(world):
    """举起包裹: a PutUp of a thing is a PickUp (it asked which limb); with the scissors' limb it is
    refused as a PickUp with it is."""
    got = actions(cmd(act("PutUp", object=obj("包裹"))), None, world)
    assert ("tool", "close") in [(a["type"], a.get("op")) for a in got]
    with pytest.raises(PlanningError, match="cannot be done with right_limb"):
        plan(cmd(act("PutUp", use="right_limb", object=obj("包裹"))), None, world)


def test_loosen_an_object_lets_go_of_it_only_when_held(world):
    """松开包裹 after picking it up opens the clamp over it; 打开箱子 names a thing the clamp does
    not hold: refused, not read as "open the clamp"."""
    took = actions(cmd(act("PickUp", object=obj("包裹")), act("Loosen", object=obj("包裹"))), None, world)
    assert took[-1]["type"] == "tool" and (took[-1]["tool"], took[-1]["op"], took[-1]["source"]) == ("clamp", "open", 1)
    with pytest.raises(PlanningError, match=r"Loosen \(action 1\): not holding 箱子") as e:
        plan(cmd(act("Loosen", object=obj("箱子"))), None, world)
    assert e.value.reason == "not_holding"
    with pytest.raises(PlanningError, match=r"Loosen \(action 1\): object not found: 灯"):     # 打开灯
        plan(cmd(act("Loosen", object=obj("灯"))), None, world)


def test_take_back_the_speculum_restores_the_right_limb():
    st = lifted("right_limb", tools={"speculum": "extended"})
    got = actions(cmd(act("TakeBack", use="speculum")), st)
    assert [(a["type"], a.get("op") or a.get("limb") or a.get("gait")) for a in got] == [
        ("tool", "retract"), ("limb_lower", "right_limb"), ("set_gait", "3+3")]


# ---- manipulation ---------------------------------------------------------------------------

def test_cut_in_reach_lifts_the_right_limb_and_opens_the_scissors(world):
    got = actions(cmd(act("Cut", object=obj("电线"))), in_front_of(world, "电线", floor=3), world)
    assert [a["type"] for a in got] == ["set_gait", "limb_lift", "tool", "limb_reach", "tool"] or \
        [a["type"] for a in got] == ["set_gait", "limb_lift", "limb_reach", "tool", "tool"]
    assert got[1]["limb"] == "right_limb"
    ops = [(a["tool"], a["op"]) for a in got if a["type"] == "tool"]
    assert ops == [("scissors", "open"), ("scissors", "close")]
    reach = next(a for a in got if a["type"] == "limb_reach")
    assert reach["limb"] == "right_limb" and math.hypot(reach["x"], reach["y"]) <= 0.45


def test_clamp_and_pick_up(world):
    st = in_front_of(world, "可疑包裹", floor=3)
    got = actions(cmd(act("Clamp", use="clamp", object=obj("可疑包裹"))), st, world)
    assert [a["type"] for a in got][:2] == ["set_gait", "limb_lift"] and got[1]["limb"] == "left_limb"
    assert [(a["tool"], a["op"]) for a in got if a["type"] == "tool"] == [("clamp", "open"), ("clamp", "close")]
    assert got[-1]["type"] == "tool" and got[-1]["op"] == "close"
    got = actions(cmd(act("PickUp", object=obj("可疑包裹"))), st, world)
    assert got[-1]["type"] == "limb_reach" and got[-2]["op"] == "close"   # lifted to carry


def test_take_puts_the_object_into_the_tank(world):
    c = cmd(act("Take", object=obj("危险品"), target=place("防爆罐", kind="object", relation="into")))
    got = actions(c, in_front_of(world, "危险品", floor=5), world)
    assert got[-1]["type"] == "tool" and got[-1]["op"] == "open"
    closes = [k for k, a in enumerate(got) if a["type"] == "tool" and a["op"] == "close"]
    assert len(closes) == 1
    moves = [k for k, a in enumerate(got) if a["type"] in ("walk", "turn", "follow_path")]
    assert moves and min(moves) > closes[0]         # carried to the tank after the grasp
    assert all(a["gait"] == "1+5" for a in got if a["type"] in ("walk", "turn", "follow_path"))


def test_take_out_of_the_box(world):
    c = cmd(act("TakeOut", object=obj("钥匙"), target=place("箱子", kind="object", relation="from")))
    got = actions(c, None, world)
    ks = [a["type"] for a in got]
    assert ks[0] == "follow_path" and "limb_lift" in ks and got[-1]["type"] == "limb_reach"
    assert ks.index("follow_path") < ks.index("limb_lift")      # walks with all six legs


def test_take_out_what_is_said_to_be_in_the_box(world):
    """把箱子里的钥匙拿出来: the key is ``at`` the box (spec: a location phrase of the noun) and
    no source is named; it comes out of the box, the plan of 从箱子里取出钥匙, and the caller's
    Command is left as it was."""
    said = cmd(act("TakeOut", object=obj("钥匙", at=place("箱子", kind="object", relation="in"))))
    before = json.dumps(said, sort_keys=True)
    got = actions(said, None, world)
    assert json.dumps(said, sort_keys=True) == before
    named = actions(cmd(act("TakeOut", object=obj("钥匙"), target=place("箱子", kind="object", relation="from"))),
                    None, world)
    assert [(a["type"], a.get("limb"), a.get("tool"), a.get("op")) for a in got] == \
        [(a["type"], a.get("limb"), a.get("tool"), a.get("op")) for a in named]
    assert got[0]["waypoints"][-1] == named[0]["waypoints"][-1]


def test_a_thing_not_where_the_operator_sent_the_robot_is_refused_with_where_it_is(world):
    """去a306拿起可疑包裹 when the 可疑包裹 lie in a302 and the lobby: refused, saying where they are
    (it walked to a306 and then on to a302); at a room's door (去a302门口拿起可疑包裹) the room's
    things count; with no place gone to first, the nearest is taken."""
    from interaction.language import parse

    with pytest.raises(PlanningError) as e:
        plan(parse("去a306拿起可疑包裹").to_json(), None, world)
    assert e.value.reason == "object_not_found" and e.value.source == 1
    assert e.value.zh == "第2步（拿起）：a306没有可疑包裹：可疑包裹在别处（在 a302、大厅）"
    assert "(at a302, 大厅)" in e.value.detail
    parcel = next(o for o in world.objects if o["name"] == "可疑包裹" and o["place"] == "a302")
    for said in ("去a302门口拿起可疑包裹", "去a302拿起可疑包裹", "拿起可疑包裹", "去三楼拿起可疑包裹"):
        got = actions(parse(said).to_json(), None, world)
        end = [a for a in got if a["type"] == "follow_path"][-1]["waypoints"][-1]
        assert math.hypot(end[0] - parcel["x"], end[1] - parcel["y"]) < 2.0, said
    # a thing picked up before the place is gone to is carried there, not looked for there
    got = actions(parse("拿起包裹然后去a301把包裹放进箱子").to_json(), None, world)
    assert [a["source"] for a in got if a["type"] == "follow_path"][:2] == [0, 1]
    # the paper's example: a306 has its 易燃物
    got = actions(parse("去a306房间拿易燃物").to_json(), None, world)
    assert got[0]["type"] == "follow_path" and ("tool", "close") in [(a["type"], a.get("op")) for a in got]


def test_a_thing_pointed_at_on_the_wrong_side_is_refused_for_its_side(world):
    """去a309拿起那个东西 + 1Left when a309's one thing lies on the robot's right there, 打开那个箱子
    + 1Right with the only near 箱子 on the left: the side is what is wrong (it said "no 东西 at
    a306", and "object not found: 箱子 (did you mean 箱子, 桌子?)")."""
    for c, said in [(cmd(act("Move", target=place("a309")), act("PickUp", object=obj("东西", dir="left"))),
                     "PickUp (action 2): no 东西 on the left of the robot at a309"),
                    (cmd(act("Loosen", object=obj("箱子", dir="right"))), "Loosen (action 1): no 箱子 on the right")]:
        with pytest.raises(PlanningError) as e:
            plan(c, None, world)
        assert e.value.reason == "object_not_found" and e.value.detail.startswith(said), e.value.detail
    assert "箱子" not in view_of(world).similar_places("箱子", things=True)[1]


def test_a_thing_set_down_is_picked_up_again_where_it_was_set_down(world):
    """Holding 危险品: 放下危险品, 走两米, 再拿起危险品. The one held at the start had no place of its own,
    so going up to it again raised KeyError; it lies where the clamp let it go."""
    st = lifted("left_limb", holding="危险品", pose={"x": 20, "y": 8, "yaw": 180}, floor=5)
    got = actions(cmd(act("PutDown", object=obj("危险品")), act("TakeOut", use="left_limb", object=obj("危险品"))),
                  st, world)
    assert [a["type"] for a in got if a["type"] in ("walk", "follow_path")] == []
    got = actions(cmd(act("PutDown", object=obj("危险品")), act("Move", direction="forward", distance={"m": 2}),
                      act("PickUp", object=obj("危险品"))), st, world)
    walks = [(a["type"], a.get("heading_deg", a.get("angle_deg")), a.get("distance_m")) for a in got
             if a["type"] in ("walk", "turn")]
    assert walks[0] == ("walk", 0.0, 2.0)
    # back to it: set down a limb's reach ahead, it lies behind the robot after the 2 m, so the robot
    # turns round and walks back that far less the standoff
    assert walks[1][0] == "turn" and abs(abs(walks[1][1]) - 180) < 5
    assert walks[2][0] == "walk" and 1.0 < walks[2][2] < 2.0


def test_take_out_with_no_place_said(world):
    """去a306把危险品拿出来: no source is said, so the object comes out of where it is, the one in
    the room the Command went to (there is another 危险品 in a506); it was 'which target'."""
    c = cmd(act("Move", target=place("a306")), act("TakeOut", object=obj("危险品")))
    got = actions(c, None, world)
    ks = [a["type"] for a in got]
    assert ks[0] == "follow_path" and "limb_lift" in ks and got[-1]["type"] == "limb_reach"
    a306 = world.place("a306").location_on(3)
    assert got[0]["waypoints"][-1][2] == 3 and abs(got[0]["waypoints"][-1][0] - a306.x) < 3.0
    with pytest.raises(PlanningError, match="object"):       # and with nothing named, what to take
        plan(cmd(act("TakeOut")), None, world)


def test_pick_up_then_go_keeps_the_order(world):
    """拿起包裹然后去a301: the parcel (in a302) first, then a301, ending there with it; going up to
    an object elsewhere leaves the room the robot was in (it went to a301 first and ended at the
    parcel)."""
    got = actions(cmd(act("PickUp", object=obj("包裹")), act("Move", target=place("a301"))), None, world)
    paths = [a for a in got if a["type"] == "follow_path"]
    a301 = world.place("a301").location_on(3)
    assert [p["source"] for p in paths] == [0, 1]
    assert [a["source"] for a in got] == sorted(a["source"] for a in got)     # each in its turn, wholly
    assert paths[-1]["waypoints"][-1][:2] == [pytest.approx(a301.x), pytest.approx(a301.y)]
    closes = [k for k, a in enumerate(got) if a["type"] == "tool" and a["op"] == "close"]
    assert closes and closes[0] < got.index(paths[-1])


@pytest.mark.parametrize("where", ["a301", "起点"])
def test_take_to_a_place_carries_it_there_and_puts_it_down(world, where):
    """把包裹搬到a301, 把包裹带回起点: picked up, carried there, put down; it was 'nothing to do'
    (a Take had a goal only for a thing to put it in or on)."""
    got = actions(cmd(act("Take", object=obj("包裹"), target=place(where))), None, world)
    ks = [(a["type"], a.get("op")) for a in got]
    paths = [k for k, a in enumerate(got) if a["type"] == "follow_path"]
    grip, release = ks.index(("tool", "close")), ks.index(("tool", "open"), ks.index(("tool", "close")))
    assert len(paths) == 2 and paths[0] < grip < paths[1] < release
    there = world.place(where).locations[0]
    assert got[paths[1]]["waypoints"][-1][:2] == [pytest.approx(there.x, abs=0.6), pytest.approx(there.y, abs=0.6)]
    assert all(a["source"] == 0 for a in got)
    with pytest.raises(PlanningError, match=r"Take \(action 1\): unknown place a999"):
        plan(cmd(act("Take", object=obj("包裹"), target=place("a999"))), None, world)


@pytest.mark.parametrize("side, turn", [("left", 90), ("right", -90), ("backward", 180), ("forward", None)])
def test_take_to_a_side_puts_it_down_there(world, side, turn):
    """把包裹放到左边 (or 放到那边 + 1Left): held, the robot turns to that side and sets it down; it was
    'does not say which target'."""
    got = actions(cmd(act("Take", object=obj("包裹"), direction=side)), None, world)
    ks = [(a["type"], a.get("op")) for a in got]
    grip = ks.index(("tool", "close"))
    release = ks.index(("tool", "open"), grip)
    turns = [a["angle_deg"] for a in got[grip:release] if a["type"] == "turn"]
    assert turns == ([turn] if turn else [])
    assert got[-1]["type"] == "set_gait" and got[-2] == {**got[-2], "type": "limb_lower", "limb": "left_limb"}
    assert all(a["source"] == 0 for a in got)


def test_an_object_on_a_floor_said(world):
    """五楼的电线 and 去五楼剪断电线: the wire on floor 5 (in a506), not the nearer one on floor 3; the
    first was 'object not found', the second cut the floor-3 wire after riding to floor 5."""
    wire5 = next(o for o in world.objects if o["name"] == "电线" and o["floor"] == 5)
    for c in (cmd(act("Cut", object=obj("电线", at=place("五楼")))),
              cmd(act("Move", target=place("五楼")), act("Cut", object=obj("电线")))):
        got = actions(c, None, world)
        end = [a for a in got if a["type"] == "follow_path"][-1]["waypoints"][-1]
        assert end[2] == 5 and math.hypot(end[0] - wire5["x"], end[1] - wire5["y"]) < 1.5
        assert any(a["type"] == "tool" and a["tool"] == "scissors" and a["op"] == "close" for a in got)


def test_stretch_the_speculum_into_the_crevice(world):
    c = cmd(act("Stretch", use="speculum", target=place("门缝", kind="object", relation="into"),
                speed={"level": "slow"}))
    got = actions(c, in_front_of(world, "门缝", floor=3), world)
    assert [a["type"] for a in got] == ["set_gait", "limb_lift", "limb_reach", "tool"]
    assert (got[-1]["tool"], got[-1]["op"]) == ("speculum", "extend")


# ---- observation ----------------------------------------------------------------------------

def test_observe_here_and_in_a_room(world):
    (a,) = actions(cmd(act("Observe", object=obj("危险品"))), None, world)
    assert a == {**a, "type": "observe", "object": "危险品"}
    got = actions(cmd(act("Observe", object=obj("危险品"), target=place("a506", relation="in"))), None, world)
    assert [a["type"] for a in got] == ["follow_path", "observe"] and got[0]["waypoints"][-1][2] == 5
    (a,) = actions(cmd(act("Observe", target=place("室内", relation="in"))), None, world)
    assert a["type"] == "observe" and a["object"] is None


def test_observe_the_side_pointed_at():
    got = actions(cmd(act("Observe", object=obj("危险品", dir="right"))))
    assert [(a["type"], a.get("angle_deg")) for a in got] == [("turn", -90), ("observe", None)]


# ---- v2 -----------------------------------------------------------------------------------

def test_v2_commands_are_immediate():
    p = plan(cmd(act("Change", gait="2+4"))).to_json()
    assert p["immediate"] and [(a["type"], a["gait"]) for a in p["actions"]] == [("set_gait", "2+4")]
    p = plan(cmd(act("IncreaseSpeedTo", speed={"mm_s": 150}))).to_json()
    assert p["immediate"] and [(a["type"], a["speed_mm_s"]) for a in p["actions"]] == [("set_speed", 150)]
    p = plan(cmd(act("ReduceSpeedTo", speed={"mm_s": 30}))).to_json()
    assert p["actions"][0]["speed_mm_s"] == 30


@pytest.mark.parametrize("verb, now, then", [("IncreaseSpeed", 60, 100), ("IncreaseSpeed", 150, 200),
                                              ("ReduceSpeed", 60, 30), ("ReduceSpeed", 100, 60)])
def test_speed_steps(verb, now, then):
    (a,) = actions(cmd(act(verb)), {"speed_mm_s": now})
    assert (a["type"], a["speed_mm_s"]) == ("set_speed", then)


def test_a_speed_change_applies_to_later_walks_of_the_same_plan():
    got = actions(cmd(act("IncreaseSpeedTo", speed={"mm_s": 150}),
                      act("Move", direction="forward", distance={"m": 2})))
    assert got[-1]["speed_mm_s"] == 150


def test_a_stop_for_a_time_waits_then_goes_on():
    """暂停五秒然后继续前进: stop, wait 5 s (the Stop's action), then the walk; a bare stop waits not."""
    got = actions(cmd(act("Stop", duration_s=5), act("Move", direction="forward")))
    assert [(a["type"], a["source"]) for a in got] == [("stop", 0), ("wait", 0), ("walk", 1)]
    assert got[1]["duration_s"] == 5.0
    assert [a["type"] for a in actions(cmd(act("Stop"), act("Move", direction="forward")))] == ["stop", "walk"]
    # 观察十秒: look, then keep looking that long
    look, wait = actions(cmd(act("Observe", duration_s=10)))
    assert (look["type"], wait["type"], wait["duration_s"], wait["source"]) == ("observe", "wait", 10.0, 0)


def test_a_stop_between_two_actions_is_a_pause():
    """向前走三米然后等一会然后左转: stop, wait as a Keep with no time does, then turn (it turned at
    once); a Stop first or last, or one for a time said, is as before."""
    walk, turn = act("Move", direction="forward", distance={"m": 3}), act("Turn", direction="left")
    assert kinds(plan(cmd(walk, act("Stop"), turn))) == ["walk", "stop", "wait", "turn"]
    assert plan(cmd(walk, act("Stop"), turn)).to_json()["actions"][2]["source"] == 1
    assert kinds(plan(cmd(walk, act("Stop")))) == ["walk", "stop"]
    assert kinds(plan(cmd(act("Stop"), walk))) == ["stop", "walk"]
    got = plan(cmd(walk, act("Stop", duration_s=2), turn)).to_json()["actions"]
    assert [a["type"] for a in got] == ["walk", "stop", "wait", "turn"] and got[2]["duration_s"] == 2


def test_v2_stop_before_moving_back():
    p = plan(cmd(act("Stop"), act("MoveBack", direction="backward", distance={"m": 0.5}))).to_json()
    assert p["immediate"] and [a["type"] for a in p["actions"]] == ["stop", "walk"]


def test_a_command_that_begins_with_a_walk_waits_its_turn_whatever_follows():
    """前进两米后停下来拍照 pre-empted what the robot was doing, for the stop it says after its walk;
    only a command that begins with a v2 verb pre-empts."""
    walk = act("Move", direction="forward", distance={"m": 2})
    for later in (act("Stop"), act("IncreaseSpeed"), act("Change", gait="2+4")):
        assert plan(cmd(walk, later)).to_json()["immediate"] is False, later
        assert plan(cmd(later, walk)).to_json()["immediate"] is True, later


def test_every_verb_type_has_a_plan(world):
    st = in_front_of(world, "电线", floor=3)
    verbs = {
        "TakeOut": act("TakeOut", object=obj("钥匙"), target=place("箱子", kind="object", relation="from")),
        "MoveBack": act("MoveBack", direction="backward"),
        "PickUp": act("PickUp", object=obj("电线")),
        "PutDown": act("PutDown", use="right_limb"),
        "Leave": act("Leave", direction="backward"),
        "Keep": act("Keep", duration_s=2),
        "Take": act("Take", object=obj("电线"), target=place("防爆罐", kind="object", relation="into")),
        "Turn": act("Turn", direction="left"),
        "Loosen": act("Loosen", use="scissors"),
        "PutUp": act("PutUp", use="right_limb"),
        "MoveIn": act("MoveIn", target=place("a306", relation="into")),
        "Clamp": act("Clamp", object=obj("电线")),
        "Cut": act("Cut", object=obj("电线")),
        "TurnAround": act("TurnAround"),
        "Move": act("Move", direction="forward"),
        "Observe": act("Observe", object=obj("电线")),
        "TakeBack": act("TakeBack", use="right_limb"),
        "Stretch": act("Stretch", use="right_limb"),
        "Change": act("Change", gait="2+4"),
        "IncreaseSpeed": act("IncreaseSpeed"),
        "IncreaseSpeedTo": act("IncreaseSpeedTo", speed={"mm_s": 120}),
        "Stop": act("Stop"),
        "ReduceSpeed": act("ReduceSpeed"),
        "ReduceSpeedTo": act("ReduceSpeedTo", speed={"mm_s": 40}),
    }
    assert len(verbs) == 24
    for verb, a in verbs.items():
        state = lifted("right_limb", **st) if verb in ("PutDown", "TakeBack") else st
        p = plan(cmd(a), state, world).to_json()
        assert p["actions"], verb
        assert p["immediate"] == (verb in ("Change", "IncreaseSpeed", "IncreaseSpeedTo", "Stop",
                                            "ReduceSpeed", "ReduceSpeedTo")), verb


def test_move_to_an_object_and_look_into_it_with_the_speculum(world):
    got = actions(cmd(act("Move", target=place("桌子", kind="object", relation="beside"))), None, world)
    assert got[0]["type"] == "follow_path" and not any(a["type"] == "limb_lift" for a in got)
    c = cmd(act("Observe", use="speculum", target=place("门缝", kind="object", relation="in")))
    got = actions(c, in_front_of(world, "门缝", floor=3), world)
    assert [a["type"] for a in got] == ["set_gait", "limb_lift", "limb_reach", "tool", "observe"]
    # 用窥镜检查门缝 (the gap as the object looked at): up to it first, the rod into it (it stretched
    # the rod where the robot stood); the camera looks from where the robot is
    gap = next(o for o in world.objects if o["name"] == "门缝")
    got = actions(cmd(act("Observe", use="speculum", object=obj("门缝"))), None, world)
    assert [a["type"] for a in got] == ["follow_path", "set_gait", "limb_lift", "limb_reach", "tool", "observe"]
    assert math.dist(got[0]["waypoints"][-1][:2], (gap["x"], gap["y"])) < 0.8
    assert kinds(plan(cmd(act("Observe", object=obj("门缝"))), None, world)) == ["observe"]


def _poses(got, x=7.0, y=8.0, yaw=0.0):
    """(action, x, y, yaw) for each action of a plan, the pose after it: its routes (ending along
    their last leg), turns and walks followed as the robot would (yaw 0 = +x, counterclockwise)."""
    for a in got:
        if a["type"] == "follow_path":
            (x0, y0, *_), (x, y, *_) = ([x, y], *a["waypoints"])[-2:]
            yaw = math.degrees(math.atan2(y - y0, x - x0)) if (x, y) != (x0, y0) else yaw
        elif a["type"] == "turn":
            yaw += a["angle_deg"]
        elif a["type"] == "walk":
            b = math.radians(yaw + a["heading_deg"])
            x, y = x + a["distance_m"] * math.cos(b), y + a["distance_m"] * math.sin(b)
        yield a, x, y, yaw


def _ahead(x, y, yaw, d=0.37):
    return x + d * math.cos(math.radians(yaw)), y + d * math.sin(math.radians(yaw))


def _grasped(got, world):
    """The world object nearest the clamp's tip when the plan first closes it."""
    for a, x, y, yaw in _poses(got):
        if a["type"] == "tool" and a["op"] == "close":
            tip = _ahead(x, y, yaw)
            return min(world.objects, key=lambda o: math.hypot(o["x"] - tip[0], o["y"] - tip[1]))
    return None


def test_a_side_after_a_place_gone_to_is_seen_as_the_robot_stands_there(world):
    """去a306拿起左边的东西: the left as the robot stands in a306 when it gets there, facing along
    its route's last leg, not as it stands at the start (where both of a306's things lie on its
    right, so the left was refused). A turn after the place turns the sides with it."""
    from interaction.language import parse

    for said, want in [("去a306拿起左边的东西", "危险品"), ("去a306拿起右边的东西", "易燃物"),
                       ("去a306然后掉头然后拿起左边的东西", "易燃物"), ("去a306然后掉头然后拿起右边的东西", "危险品"),
                       ("去a306然后往左走一米然后拿起左边的东西", "危险品")]:
        o = _grasped(actions(parse(said).to_json(), None, world), world)
        assert o is not None and o["name"] == want and o["place"] == "a306", (said, o)
    with pytest.raises(PlanningError) as e:
        plan(parse("去a306拿起左边的易燃物").to_json(), None, world)
    assert e.value.reason == "object_not_found" and e.value.source == 1
    assert e.value.zh == "第2步（拿起）：到a306时左边没有易燃物：易燃物在机器人的其他方向"
    assert e.value.detail.startswith("PickUp (action 2): no 易燃物 on the left of the robot at a306")
    # with no place gone to the sides are the robot's now, and a turn first turns them
    assert _grasped(actions(parse("夹住左边的箱子").to_json(), None, world), world)["name"] == "箱子"
    with pytest.raises(PlanningError) as e:
        plan(parse("掉头然后夹住左边的箱子").to_json(), None, world)
    assert e.value.zh == "第2步（夹住）：左边没有箱子：箱子在机器人的其他方向"
    assert _grasped(actions(parse("掉头然后夹住右边的箱子").to_json(), None, world), world)["name"] == "箱子"


def test_a_side_after_going_up_to_a_thing_is_seen_from_beside_it(world):
    """走到危险品旁边然后拿起右边的易燃物: the sides are the robot's as it stands facing the 危险品 it
    went up to (a306's 易燃物 is then on its right); they were the robot's at the start, in the
    corridor facing north, where the 易燃物 lay on its left. With two things of the name on the
    floor, which one it goes up to is not known before planning, and the sides stay as they were."""
    from interaction.language import parse

    corridor = {"pose": {"x": 45.0, "y": 8.0, "z": 0, "yaw": 90.0}, "floor": 3}
    for said in ("走到危险品旁边然后拿起右边的易燃物", "走到危险品旁边然后拿起右边的东西"):
        o = _grasped(actions(parse(said).to_json(), corridor, world), world)
        # 右边的东西 is another thing than the one gone up to (it took the 危险品, 16° right of ahead)
        assert o is not None and (o["name"], o["place"]) == ("易燃物", "a306"), said
    with pytest.raises(PlanningError) as e:
        plan(parse("走到危险品旁边然后拿起左边的易燃物").to_json(), corridor, world)
    assert (e.value.reason, e.value.source) == ("object_not_found", 1)
    assert e.value.zh == "第2步（拿起）：左边没有易燃物：易燃物在机器人的其他方向"


def test_a_thing_carried_from_a_place_is_the_one_there(world):
    """把包裹从大厅搬到a301: the 大厅's parcel (not the nearer one in a302), carried into a301 and
    set down there; 把包裹从a305搬到a301 says a305 has none and where they are."""
    from interaction.language import parse

    lobby = next(o for o in world.objects if o["name"] == "可疑包裹" and o["place"] == "大厅")
    got = actions(parse("把包裹从大厅搬到a301").to_json(), None, world)
    o = _grasped(got, world)
    assert o is not None and (o["place"], o["x"], o["y"]) == ("大厅", lobby["x"], lobby["y"])
    a301 = world.place("a301").location_on(3)
    paths = [a for a in got if a["type"] == "follow_path"]
    assert paths[-1]["waypoints"][-1][:2] == pytest.approx([a301.x, a301.y], abs=1.0)
    after = got[got.index(paths[-1]):]
    assert ("tool", "open") in [(a["type"], a.get("op")) for a in after]       # set down in a301
    with pytest.raises(PlanningError) as e:
        plan(parse("把包裹从a305搬到a301").to_json(), None, world)
    assert e.value.zh.startswith("第1步（放置）：a305没有包裹：包裹在别处（在 a302、大厅）")
    # said to be on or beside a thing: none there, so said (it was 桌子没有包裹)
    for said, zh in (("把桌子上的包裹拿起来", "桌子上没有包裹："), ("把防爆罐旁边的东西拿起来", "防爆罐旁边没有东西：")):
        with pytest.raises(PlanningError) as e:
            plan(parse(said).to_json(), None, world)
        assert e.value.zh.startswith("第1步（拿起）：" + zh), e.value.zh
    # a thing said to be in a container is taken from over its rim, as 从箱子里取出钥匙 (it was
    # "object not found: 钥匙"); one said to be on a thing is still looked for there
    a302 = world.place("a302").location_on(3)
    rim = next(a for a in actions(parse("从箱子里取出钥匙").to_json(), None, world) if a["type"] == "limb_reach")
    for said in ("把箱子里的钥匙拿到a302", "把钥匙从箱子里拿到a302"):
        got = actions(parse(said).to_json(), None, world)
        grip = next(a for a in got if a["type"] == "limb_reach")
        assert (grip["x"], grip["y"], grip["z"]) == (rim["x"], rim["y"], rim["z"]), said
        assert [a for a in got if a["type"] == "follow_path"][-1]["waypoints"][-1][:2] == \
            pytest.approx([a302.x, a302.y], abs=1.0), said


def test_a_thing_named_again_after_taking_it_is_the_one_taken(world):
    """去大厅把包裹送到a301 (PickUp, Move, PutDown of 包裹), 把东西搬到a302, 去大厅拿起可疑包裹然后去a302放下包裹:
    the thing set down is the one the clamp took. It was looked for again, the nearest of its
    name or one where the robot went (a302's parcel), and refused as not held."""
    from interaction.language import parse

    lobby = next(o for o in world.objects if o["name"] == "可疑包裹" and o["place"] == "大厅")
    for said, took in (("去大厅把包裹送到a301", lobby), ("去大厅拿起可疑包裹然后去a302放下包裹", lobby),
                       ("把东西搬到a302", next(o for o in world.objects if o["name"] == "电线" and o["floor"] == 3))):
        got = actions(parse(said).to_json(), None, world)
        o = _grasped(got, world)
        assert o is not None and (o["x"], o["y"]) == (took["x"], took["y"]), said
        last = [a for a in got if a["type"] == "follow_path"][-1]
        assert ("tool", "open") in [(a["type"], a.get("op")) for a in got[got.index(last):]], said
    # set down in between, the name is looked for again
    with pytest.raises(PlanningError) as e:
        plan(parse("拿起包裹然后放下然后去a301拿起包裹").to_json(), None, world)
    assert e.value.reason == "object_not_found"


def test_two_things_joined_are_each_carried_in_turn(world):
    """去a306把易燃物和危险品都放进防爆罐, 把包裹和危险品搬到a301: the clamp holds one thing at a time, so
    each is taken in turn, in the order said (it took the nearer of the two and left the other).
    A walk that carries one there is no place the next is looked for in (a301 has no 危险品)."""
    from interaction.language import parse

    def grips(got):
        """name@place of each thing the clamp takes, in order: a close with nothing held after a
        reach (the close after letting go, with no reach between, holds nothing)."""
        out, held, reached = [], False, False
        for a, x, y, yaw in _poses(got):
            if a["type"] == "limb_reach":
                reached = True
            elif a["type"] == "tool" and a["tool"] == "clamp" and a["op"] == "open" and held:
                held = reached = False
            elif a["type"] == "tool" and a["tool"] == "clamp" and a["op"] == "close" and not held and reached:
                tip = _ahead(x, y, yaw)
                o = min(world.objects, key=lambda o: math.hypot(o["x"] - tip[0], o["y"] - tip[1]))
                out.append(o["name"] + "@" + o["place"])
                held = True
        return out

    got = actions(parse("去a306把易燃物和危险品都放进防爆罐").to_json(), None, world)
    assert grips(got) == ["易燃物@a306", "危险品@a306"]
    assert sum(1 for a in got if a["type"] == "tool" and a["op"] == "open" and a["tool"] == "clamp") >= 2
    got = actions(parse("把包裹和危险品搬到a301").to_json(), None, world)
    assert [g.split("@")[0] for g in grips(got)] == ["可疑包裹", "危险品"]
    # a part the world does not have: one name, as before
    assert parse("把易燃物和手机放进防爆罐").actions[0].object.name == "易燃物和手机"
    assert actions(parse("把易燃物和手机放进防爆罐").to_json(), None, world)


def _clamp_tips(got, x=7.0, y=8.0, yaw=0.0):
    """(op, (x, y)): where the clamp's tip is on the map at each clamp open or close of a plan,
    from the pose then (_poses) and its last limb_reach (body frame)."""
    out, tip = [], (0.37, 0.0)
    for a, x, y, yaw in _poses(got, x, y, yaw):
        if a["type"] == "limb_reach" and a["limb"] == "left_limb":
            tip = (a["x"], a["y"])
        elif a["type"] == "tool" and a["tool"] == "clamp":
            c, s = math.cos(math.radians(yaw)), math.sin(math.radians(yaw))
            out.append((a["op"], (x + tip[0] * c - tip[1] * s, y + tip[0] * s + tip[1] * c)))
    return out


def test_a_thing_is_put_back_where_it_was_taken(world):
    """拿起危险品然后去a301然后放回原处, 放回去: set down on the spot it was taken from (it asked
    "which target", or carried it to the 起点 for 原来的地方). Held from an earlier Command, the
    spot is the state's holding_from; unknown, or a thing not held, is refused with why."""
    from interaction.language import parse

    thing = next(o for o in world.objects if o["name"] == "危险品" and o["floor"] == 3)
    for said in ("拿起危险品然后去a301然后放回原处", "拿起危险品然后放回去", "去a306拿起危险品去a301然后放回原来的地方"):
        c = parse(said).to_json()
        assert c["actions"][-1]["verb"] == "Take" and c["actions"][-1]["target"]["name"] == "原处", said
        got = actions(c, None, world)
        (close, grip), (opened, put) = [t for t in _clamp_tips(got) if t[0] == "close"][-1], _clamp_tips(got)[-1]
        assert (close, opened) == ("close", "open"), said
        assert math.dist(grip, (thing["x"], thing["y"])) < 0.35 and math.dist(put, (thing["x"], thing["y"])) < 0.35, said
        assert got[-1]["source"] == len(c["actions"]) - 1
    # held since an earlier Command: where the agent says it lay (telemetry holding_from)
    holding = {"pose": {"x": 9.5, "y": 12.5, "z": 0.0, "yaw": 0.0}, "floor": 3, "holding": "危险品",
               **lifted("left_limb", holding_from={"x": 20.0, "y": 13.5, "z": 0.0, "floor": 3})}
    got = actions(parse("放回去").to_json(), holding, world)
    assert [a["type"] for a in got][0] == "follow_path" and got[-1] == {**got[-1], "type": "tool", "op": "open"}
    (_, put), = _clamp_tips(got, 9.5, 12.5)
    assert math.dist(put, (20.0, 13.5)) < 0.35
    for said, state, reason, zh in (
            ("放回原处", {k: v for k, v in holding.items() if k != "holding_from"}, "unknown_place",
             "第1步（放置）：不知道危险品原来在哪里，请说放到什么地方"),
            ("把包裹放回原处", None, "not_holding", "第1步（放置）：没有拿着包裹，无从放回原处（先拿起包裹）"),
            ("把危险品放进防爆罐然后放回原处", None, "not_holding", "第2步（放置）：没有拿着危险品")):
        with pytest.raises(PlanningError) as e:
            plan(parse(said).to_json(), state, world)
        assert e.value.reason == reason and e.value.zh.startswith(zh), said
    # the robot going back is no putting back: 回到原地 is where it started
    assert parse("回到原地").to_json()["actions"][0]["target"]["name"] == "原来的位置"
    with pytest.raises(PlanningError) as e:
        plan(parse("放回去").to_json(), {**holding, "holding_from": "a302"}, world)
    assert e.value.reason == "bad_state"


def test_every_such_thing_is_taken_in_turn(world):
    """把所有易燃物搬到a301 (the object 各易燃物): each of the floor's in turn, the nearest first, each
    set down in a301, the second beside the first; 把a306的所有易燃物… only a306's. The clamp holds one: 拿起所有包裹 is refused
    with why; on a floor with none, so is 把所有危险品放进防爆罐. 看看所有危险品 looks."""
    from interaction.language import parse

    burnable = sorted((o for o in world.objects if o["name"] == "易燃物" and o["floor"] == 3), key=lambda o: o["x"])
    assert parse("把所有易燃物搬到a301").actions[0].object.name == "各易燃物"
    tips = _clamp_tips(actions(parse("把所有易燃物搬到a301").to_json(), None, world))
    grips = [t for op, t in tips if op == "close"]
    puts = [t for op, t in tips if op == "open"]
    assert len(grips) >= 2 and math.dist(grips[0], (burnable[0]["x"], burnable[0]["y"])) < 0.35
    assert any(math.dist(g, (burnable[1]["x"], burnable[1]["y"])) < 0.35 for g in grips[1:])
    assert sum(math.dist(p, (9.5, 12.5)) < 1.0 for p in puts) == 2
    laid = [p for p in puts if math.dist(p, (9.5, 12.5)) < 1.0]
    assert math.dist(*laid) >= 0.55           # side by side, not one on the other
    # one set down there by an earlier command (telemetry moved) is not put upon either
    there = {"moved": [{"name": "易燃物", "from": {"x": burnable[0]["x"], "y": burnable[0]["y"], "floor": 3},
                        "to": {"x": laid[0][0], "y": laid[0][1], "z": 0.0, "floor": 3}}]}
    put = [t for op, t in _clamp_tips(actions(parse("把可疑包裹搬到a301").to_json(), there, world)) if op == "open"][1]
    assert math.dist(put, laid[0]) >= 0.55 and math.dist(put, (9.5, 12.5)) < 1.5
    tips = _clamp_tips(actions(parse("把a306的所有易燃物放进防爆罐").to_json(), None, world))
    assert [op for op, _ in tips].count("close") == 1
    assert math.dist([t for op, t in tips if op == "close"][0], (burnable[1]["x"], burnable[1]["y"])) < 0.35
    lobby = {"pose": {"x": 40.0, "y": 10.0, "z": 0.0, "yaw": 0.0}, "floor": 1}
    for said, state, reason, zh in (
            ("拿起所有易燃物", None, "one_at_a_time", "第1步（拿起）：夹钳一次只能拿一个易燃物"),
            ("把所有危险品放进防爆罐", lobby, "object_not_found", "第1步（放置）：1楼没有危险品")):
        with pytest.raises(PlanningError) as e:
            plan(parse(said).to_json(), state, world)
        assert e.value.reason == reason and e.value.zh.startswith(zh), (said, e.value.zh)
    assert [a["type"] for a in actions(parse("看看所有的危险品").to_json(), None, world)] == ["observe"]
    # floor 3 has one parcel: picking up every parcel (把包裹都拿起来) picks up that one
    parcel = next(o for o in world.objects if o.get("name") == "可疑包裹" and o.get("floor") == 3)
    for said in ("拿起所有包裹", "把包裹都拿起来"):
        tips = _clamp_tips(actions(parse(said).to_json(), None, world))
        assert [op for op, _ in tips].count("close") == 1, said
        assert math.dist([t for op, t in tips if op == "close"][0], (parcel["x"], parcel["y"])) < 0.35, said


def test_a_thing_moved_earlier_in_the_command_is_looked_for_where_it_was_left(world, monkeypatch):
    """把包裹搬到a301然后去a302拿起包裹: a302 has no parcel by then (the robot walked to a302 and back
    to a301 for it), and the refusal says where it went; 拿起a301的包裹 after it finds it there (it
    said a301 had none). 放回原处 puts it back where the world has it. The static program stays
    stratified: its grounding decides every atom (error/2 is read off it, solver.solve)."""
    from interaction.language import parse
    from planning.tasks import solver

    undecided = []
    ground = solver._ground_static

    def deciding(facts, concerns, sliced):
        ctl = ground(facts, concerns, sliced)
        undecided.extend(str(a.symbol) for a in ctl.symbolic_atoms if not a.is_fact)
        return ctl

    monkeypatch.setattr(solver, "_ground_static", deciding)
    for said, zh in (("把包裹搬到a301然后去a302拿起包裹", "第3步（拿起）：a302已经没有包裹了：前面已把它移到a301"),
                     ("把包裹搬到a301然后拿起a302的包裹", "第2步（拿起）：a302已经没有包裹了：前面已把它移到a301"),
                     ("拿起包裹然后去a301然后放下然后去a302拿起包裹", "第5步（拿起）：a302已经没有包裹了：前面已把它移到a301"),
                     ("把包裹搬到a301然后去a302门口拿起包裹", "第3步（拿起）：a302门口已经没有包裹了"),
                     ("把包裹放进防爆罐然后去a302拿起包裹", "第3步（拿起）：a302已经没有包裹了：前面已把它移到防爆罐"),
                     # the box is in a301: going to it leaves the robot in a301, which has no parcel
                     ("去a301然后去箱子旁边然后拿起包裹", "第3步（拿起）：a301没有包裹：包裹在别处")):
        with pytest.raises(PlanningError) as e:
            plan(parse(said).to_json(), None, world)
        assert e.value.reason == "object_not_found" and e.value.zh.startswith(zh), (said, e.value.zh)
    # found where it was set down: the second grasp closes on the spot of the first release
    for said in ("把包裹搬到a301然后拿起a301的包裹", "把包裹搬到a301然后去a301拿起包裹", "把包裹搬到a301然后拿起包裹"):
        tips = _clamp_tips(actions(parse(said).to_json(), None, world))
        put = [t for op, t in tips if op == "open"][1]
        grip = [t for op, t in tips if op == "close"][-1]
        assert math.dist(put, grip) < 0.35 and math.dist(grip, (9.5, 12.5)) < 2.5, said
    # put back: where the world has it, and the next grasp goes there (a301 is not looked in)
    thing = next(o for o in world.objects if o["name"] == "危险品" and o["floor"] == 3)
    tips = _clamp_tips(actions(parse("拿起危险品然后去a301然后放回原处然后拿起危险品").to_json(), None, world))
    assert math.dist([t for op, t in tips if op == "close"][-1], (thing["x"], thing["y"])) < 0.35
    assert undecided == []


def test_a_thing_the_robot_moved_is_looked_for_where_it_left_it(world):
    """The agent reports what it set down elsewhere (telemetry ``moved``): after 把可疑包裹搬到a301,
    拿起可疑包裹 goes to a301 for it (it went to a302, where the world first had it), 去a302拿起包裹
    says a302 has none and where they are, and 把a301的包裹放进防爆罐 finds it. A report that
    matches no thing changes nothing; one that is no list of things is a bad state."""
    from interaction.language import parse

    def carried(src):       # the parcel of ``src`` set down in a301
        return {"moved": [{"name": "可疑包裹", "from": {"x": src["x"], "y": src["y"], "floor": src["floor"]},
                           "to": {"x": 9.6, "y": 12.9, "z": 0.0, "floor": 3}}]}

    a302, lobby = (next(o for o in world.objects if o["name"] == "可疑包裹" and o["place"] == p) for p in ("a302", "大厅"))
    assert _grasped(actions(parse("拿起可疑包裹").to_json(), None, world), world)["place"] == "a302"
    # from a302, and carried up from the lobby (floor 1): in a301 now, and no longer where it was
    for src, said, gone in ((a302, "拿起可疑包裹", "去a302拿起包裹"), (a302, "把a301的包裹放进防爆罐", None),
                            (lobby, "去a301拿起包裹", "去大厅拿起包裹")):
        got = actions(parse(said).to_json(), carried(src), world)
        (_, grip), = [t for t in _clamp_tips(got) if t[0] == "close"][:1]
        assert math.dist(grip, (9.6, 12.9)) < 0.35, said
        if gone:
            with pytest.raises(PlanningError) as e:
                plan(parse(gone).to_json(), carried(src), world)
            assert e.value.zh.startswith(f"第2步（拿起）：{src['place']}没有包裹：包裹在别处（在 "), gone
            assert "a301" in e.value.zh, gone
    moved = carried(a302)
    # the one in the clamp lies nowhere (the planner has it as the thing held), the lobby's still lies there
    wv = view_of(world).with_moves([], "可疑包裹", {"x": a302["x"], "y": a302["y"], "floor": 3})
    assert [o["place"] for o in wv.objects() if o["name"] == "可疑包裹"] == ["大厅"]
    assert len(view_of(world).objects()) == len(world.objects)
    elsewhere = {"moved": [{**moved["moved"][0], "from": {"x": 1.0, "y": 1.0, "floor": 3}}]}
    assert plan(parse("拿起可疑包裹").to_json(), elsewhere, world).text == plan(parse("拿起可疑包裹").to_json(), None, world).text
    for bad in ({"moved": "a301"}, {"moved": [{"name": "可疑包裹", "to": {"x": 1, "y": 2}}]}):
        with pytest.raises(PlanningError) as e:
            plan(parse("拿起可疑包裹").to_json(), bad, world)
        assert e.value.reason == "bad_state"


def test_a_turn_to_a_thing_or_a_place_faces_it(world):
    """转向包裹, 面向a306 (the host drops the way the Command asks for, dispatch.facing): the turn
    that faces the nearest such thing on the floor, or the place, from where the robot stands and
    the turns said before it; after a walk it is refused (where the robot stands then is not known
    here), and so is a thing the world has not."""
    from interaction.language import parse

    def facing(text, state=None):
        said = parse(text).to_json()
        assert "direction" in said["needs"], text          # the contract asks; the host reads it so
        return {**said, "needs": []}

    start = {"pose": {"x": 7.0, "y": 8.0, "z": 0.0, "yaw": 0.0}, "floor": 3}
    parcel = next(o for o in world.objects if o["name"] == "可疑包裹" and o["floor"] == 3)
    bearing = math.degrees(math.atan2(parcel["y"] - 8.0, parcel["x"] - 7.0))
    (turn,) = actions(facing("转向包裹"), start, world)
    assert turn["type"] == "turn" and turn["angle_deg"] == pytest.approx(bearing, abs=0.1)
    # the yaw the turns before it leave: 90° to the left first, then back right to the parcel
    got = actions(facing("左转90度然后转向包裹"), start, world)
    assert [g["angle_deg"] for g in got] == [pytest.approx(90.0), pytest.approx(bearing - 90.0, abs=0.1)]
    room = world.place("a306").locations[0]
    (turn,) = actions(facing("面向a306"), {**start, "pose": {**start["pose"], "yaw": 90.0}}, world)
    assert turn["angle_deg"] == pytest.approx(math.degrees(math.atan2(room.y - 8.0, room.x - 7.0)) - 90.0, abs=0.1)
    # 转向那个包裹 while pointing: the nearest on that side (the parcel is on the left)
    from interaction.fusion import fuse

    (turn,) = actions(fuse(parse("转向那个包裹"), "1Left").to_json(), start, world)
    assert turn["angle_deg"] == pytest.approx(bearing, abs=0.1)
    with pytest.raises(PlanningError) as e:
        plan(fuse(parse("转向那个包裹"), "1Right").to_json(), start, world)
    assert e.value.zh.endswith("右边没有包裹")
    # with the parcel in the clamp there is none to face: nothing to do (it said 找不到包裹)
    assert plan(facing("转向包裹"), {**start, "holding": "可疑包裹", "limbs": {"left_limb": "lifted", "right_limb": "down"},
                                    "gait": "1+5", "tools": {"clamp": "closed", "scissors": "closed",
                                                             "speculum": "retracted"}}, world).actions == []
    for text, reason in (("去a306然后转向包裹", "turn_target"), ("转向火星", "object_not_found")):
        with pytest.raises(PlanningError) as e:
            plan(facing(text), start, world)
        assert e.value.reason == reason, text


def test_other_words_for_a_thing_name_it(world):
    """拿起炸弹, 剪断导线, 剪断红线, 把炸药放进防爆桶 (the world's thing_aliases): the 爆炸物, the 电线, the 防爆罐
    (找不到炸弹, 是不是 电线？); 灭火器 is still no 火焰 (an alias counts whole, or inside the word said)."""
    from interaction.language import parse

    for said, plain in (("拿起炸弹", "拿起爆炸物"), ("剪断导线", "剪断电线"), ("把炸药放进防爆桶", "把爆炸物放进防爆罐"),
                        ("剪断红线", "剪断电线"), ("把蓝线剪断", "剪断电线")):     # a wire by its colour (the world's have none)
        def steps(text):
            return [{k: v for k, v in a.items() if k != "id"} for a in actions(parse(text).to_json(), None, world)]
        assert steps(said) == steps(plain), said
    with pytest.raises(PlanningError) as e:
        plan(parse("拿起灭火器").to_json(), None, world)
    assert e.value.reason == "object_not_found"
