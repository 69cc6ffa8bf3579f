"""The default world: floors, places from the one lexicon, objects, roads, start, and its JSON."""
import base64
import io
import json

import numpy as np
import pytest
from PIL import Image

from planning.world import OUTDOOR, WorldError, load_places, load_world
from planning.world.places import DATA_DIR


@pytest.fixture(scope="module")
def world():
    return load_world()


def test_floors_are_5cm_grids_with_walls(world):
    assert set(world.floors) == {1, 3, 5}
    for f in world.floors.values():
        assert f.resolution_m == 0.05
        assert f.grid.dtype == np.uint8 and f.grid.ndim == 2
        assert 0.05 < f.grid.mean() < 0.3
        assert f.walls and all(len(w) == 4 for w in f.walls)


def test_cell_and_metre_conversions_invert(world):
    f = world.floors[3]
    r, c = f.to_cell(12.34, 5.67)
    x, y = f.to_xy(r, c)
    assert abs(x - 12.34) <= 0.025 + 1e-9 and abs(y - 5.67) <= 0.025 + 1e-9
    # row 0 is the south edge: y grows with the row
    assert f.to_cell(1.0, 2.0)[0] < f.to_cell(1.0, 3.0)[0]


def test_every_room_of_the_spec_is_located(world):
    rooms = [f"a{n}{k:02d}" for n in (3, 5) for k in range(1, 11)]
    for name in rooms:
        p = world.place(name)
        assert p is not None and p.floor == int(name[1])
        f = world.floors[p.floor]
        r, c = f.to_cell(p.x, p.y)
        assert not f.inflated[r, c], f"{name} goal point must be reachable by the robot"
    assert world.place("会议室").name == "a305"
    assert world.place("实验室").name == "a506"
    assert world.place("A506").name == "a506"
    assert sorted(loc.floor for loc in world.place("电梯").locations) == [1, 3, 5]
    assert world.place("大厅").floor == 1
    assert world.place("室内").locations == []


def test_places_come_from_the_one_lexicon(world):
    names = {e.name for e in load_places()}
    # besides them, each place with a door has its 门口, just outside that door on each floor
    doors = {n + "门口" for n, wp in world.places.items() if any(loc.doors for loc in wp.locations)}
    # and each floor the elevator comes out on is a place: anywhere on it, gone to at the elevator
    floors = {f"{n}楼" for n in world.floors}
    ends = {"走廊东头", "走廊西头", "走廊中间"}       # floors 3 and 5 have a long corridor (floor 1's is a stub)
    assert set(world.places) == names | doors | floors | ends and not names & (doors | floors | ends)
    east, west = world.place("过道东头"), world.place("走廊西头")
    assert east.name == "走廊东头" and [loc.floor for loc in east.locations] == [3, 5]
    for wp in (east, west):
        for loc in wp.locations:
            x0, y0, x1, y1 = world.place("走廊").location_on(loc.floor).rect
            assert x0 < loc.x < x1 and loc.y == pytest.approx((y0 + y1) / 2)
            assert min(loc.x - x0, x1 - loc.x) == pytest.approx(1.0)
            f = world.floors[loc.floor]
            assert not f.inflated[f.to_cell(loc.x, loc.y)]
    assert east.locations[0].x > west.locations[0].x
    # its middle, by the language stage's word for it too (走到走廊中间: 走廊半程)
    middle = world.place("走廊半程")
    assert middle is world.place("走廊中间") and middle is world.place("过道半程")
    for loc in middle.locations:
        x0, y0, x1, y1 = world.place("走廊").location_on(loc.floor).rect
        assert (loc.x, loc.y) == (pytest.approx((x0 + x1) / 2), pytest.approx((y0 + y1) / 2))
    for n in world.floors:
        wp, lift = world.place(f"{n}楼"), world.place("电梯门口").location_on(n)
        assert [(loc.floor, loc.x, loc.y) for loc in wp.locations] == [(n, lift.x, lift.y)]
        assert world.place(f"第{n}层") is wp
    assert world.place("五楼").name == "5楼" and world.place("第三层").name == "3楼" and world.place("二楼") is None
    # the robot's start is the lexicon's 起点 (出发点, 原点 …)
    start = world.place("出发点")
    assert start.name == "起点" and [(loc.floor, loc.x, loc.y) for loc in start.locations] == \
        [(world.start["floor"], world.start["x"], world.start["y"])]
    assert {"a301门口", "a510门口", "电梯门口", "楼梯门口"} <= doors and "走廊门口" not in doors
    assert world.place("会议室门口").name == "a305门口" and world.place("A306门口").name == "a306门口"
    for n in doors:
        wp, room = world.place(n), world.place(n[:-2])
        assert wp.kind == room.kind and wp.entry.category == "entrance"
        assert sorted(loc.floor for loc in wp.locations) == sorted(loc.floor for loc in room.locations if loc.doors)
        for loc in wp.locations:
            f = world.floors[loc.floor]
            r, c = f.to_cell(loc.x, loc.y)
            assert not f.inflated[r, c], f"{n} must be reachable by the robot"
            x0, y0, x1, y1 = room.location_on(loc.floor).rect
            assert not (x0 <= loc.x <= x1 and y0 <= loc.y <= y1)          # outside the room
            door = min(abs(loc.x - d[0]) + abs(loc.y - d[1]) for d in room.location_on(loc.floor).doors)
            assert door == pytest.approx(1.0)                              # 1 m from its door
    for spot in ("新主楼", "图书馆", "维视酒店", "体育馆", "食堂", "东门", "西门", "南门", "停车场", "操场", "宿舍楼"):
        p = world.place(spot)
        assert p.kind == "outdoor" and p.floor == OUTDOOR and p.node in world.roads.nodes


def test_objects_and_start(world):
    names = {o["name"] for o in world.objects}
    for n in ("危险品", "易燃物", "爆炸物", "可疑包裹", "电线", "火焰", "防爆罐", "箱子", "桌子", "门缝"):
        assert n in names
    for o in world.objects:
        assert set(o) >= {"name", "place", "floor", "x", "y", "z", "size"}
        assert o["floor"] in world.floors
    s = world.start
    assert s["floor"] == 3 and set(s) == {"floor", "x", "y", "yaw"}
    corridor = world.place("走廊").location_on(3).rect
    assert corridor[0] <= s["x"] <= corridor[2] and corridor[1] <= s["y"] <= corridor[3]
    f = world.floors[3]
    assert not f.inflated[f.to_cell(s["x"], s["y"])]


def test_to_json_run_lengths_decode_to_the_grid(world):
    d = json.loads(json.dumps(world.to_json(png=True), ensure_ascii=False))
    for fd in d["floors"]:
        runs = fd["rle"]
        values = np.concatenate([np.full(n, k % 2, dtype=np.uint8) for k, n in enumerate(runs)])
        grid = values.reshape(fd["rows"], fd["cols"])
        assert (grid == world.floors[fd["floor"]].grid).all()
        img = np.array(Image.open(io.BytesIO(base64.b64decode(fd["png_base64"]))))
        assert ((img[::-1] == 0) == (grid > 0)).all()
    assert {p["name"] for p in d["places"]} == set(world.places)
    assert d["roads"]["nodes"] and d["roads"]["edges"]


def test_bad_world_data_raises(tmp_path):
    raw = json.loads((DATA_DIR / "world.json").read_text(encoding="utf-8"))
    raw["floors"][1]["rooms"][1]["place"] = "b999"
    p = tmp_path / "world.json"
    p.write_text(json.dumps(raw, ensure_ascii=False), encoding="utf-8")
    with pytest.raises(WorldError, match="b999"):
        load_world(p)
    raw = json.loads((DATA_DIR / "world.json").read_text(encoding="utf-8"))
    raw["outdoor"]["edges"].append(["main_door", "nowhere"])
    p.write_text(json.dumps(raw, ensure_ascii=False), encoding="utf-8")
    with pytest.raises(WorldError, match="unknown node"):
        load_world(p)
    with pytest.raises(WorldError, match="cannot read"):
        load_world(tmp_path / "missing.json")


def test_set_cells_changes_the_grid_and_repairs_the_planner():
    class Recorder:
        def __init__(self):
            self.calls = []

        def update(self, cells, blocked):
            self.calls.append((len(cells), blocked))

    w = load_world()
    f = w.floors[3]
    rec = Recorder()
    w.planners[3] = rec
    r, c = f.to_cell(25.0, 8.0)
    assert not f.inflated[r, c]
    changed = w.set_cells(3, [(r, c)], blocked=True)
    assert f.grid[r, c] == 1 and f.inflated[r, c]
    # one blocked cell blocks a disc of the robot's radius in the planning grid
    assert changed > 100 and rec.calls == [(changed, True)]
    assert w.set_cells(3, [(r, c)], blocked=False) == changed
    assert rec.calls[-1] == (changed, False)
    with pytest.raises(WorldError):
        w.set_cells(9, [(0, 0)])
