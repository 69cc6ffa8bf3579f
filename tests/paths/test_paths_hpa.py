"""HPA*: near-optimal valid paths on the benchmark maps, and local repair when cells change."""
from pathlib import Path

import numpy as np
import pytest

from planning.paths import Grid, HPAStar, PathError, astar, load_map, load_scenarios, sample_indices
from planning.paths.grid import MOVES
from planning.paths.smoothing import path_length

DATA = Path("/work/shared/data/movingai")


def assert_valid(grid: Grid, cells):
    for r, c in cells:
        assert not grid.blocked[r, c]
    for (r1, c1), (r2, c2) in zip(cells, cells[1:]):
        dr, dc = r2 - r1, c2 - c1
        assert (dr, dc) in MOVES
        if dr and dc:
            assert not grid.blocked[r1 + dr, c1] and not grid.blocked[r1, c1 + dc]


@pytest.mark.parametrize("name,cluster,n", [("den312d", 8, 60), ("32room_000", 32, 40), ("8room_000", 16, 30)])
def test_hpa_paths_are_valid_and_near_optimal(name, cluster, n):
    blocked = load_map(DATA / f"{name}.map")
    planner = HPAStar(blocked, cluster)
    scen = load_scenarios(DATA / f"{name}.map.scen")
    ratios = []
    for i in sample_indices(len(scen), n):
        s = scen[i]
        p = planner.find(s.start, s.goal)
        assert p.cells[0] == s.start and p.cells[-1] == s.goal
        assert_valid(planner.grid, p.cells)
        assert p.length == pytest.approx(path_length(p.cells))
        assert p.length >= s.optimal - 1e-3
        ratios.append(p.length / s.optimal if s.optimal else 1.0)
    assert np.mean(ratios) <= 1.01


def test_hpa_without_smoothing_is_valid_but_not_shorter():
    blocked = load_map(DATA / "den312d.map")
    raw = HPAStar(blocked, 8, smooth=False)
    smooth = HPAStar(blocked, 8)
    s = load_scenarios(DATA / "den312d.map.scen")[-1]
    a, b = raw.find(s.start, s.goal), smooth.find(s.start, s.goal)
    assert_valid(raw.grid, a.cells)
    assert b.length <= a.length + 1e-9


def _two_rooms():
    """Two 20x20 rooms joined by one door (rows 9-10 of the dividing wall at column 20)."""
    b = np.zeros((20, 41), dtype=bool)
    b[:, 20] = True
    b[9:11, 20] = False
    return b


def test_local_update_blocks_and_reopens_a_door():
    planner = HPAStar(_two_rooms(), 8)
    assert planner.find((2, 2), (17, 38)).length > 0
    rebuilt = planner.update([(9, 20), (10, 20)], blocked=True)
    assert rebuilt and len(rebuilt) < len(planner.clusters)
    with pytest.raises(PathError) as exc:
        planner.find((2, 2), (17, 38))
    assert exc.value.reason == "unreachable"
    planner.update([(9, 20)], blocked=False)
    p = planner.find((2, 2), (17, 38))
    assert (9, 20) in p.cells
    fresh = HPAStar(planner.grid.blocked, 8)
    assert p.length == pytest.approx(fresh.find((2, 2), (17, 38)).length)


def test_local_update_matches_a_fresh_build_on_a_real_map():
    blocked = load_map(DATA / "32room_000.map")
    planner = HPAStar(blocked, 32)
    scen = load_scenarios(DATA / "32room_000.map.scen")
    s = scen[len(scen) // 2]
    before = planner.find(s.start, s.goal)
    # wall off a stretch of the old path away from its ends
    mid = before.cells[len(before.cells) // 2]
    box = [(r, c) for r in range(mid[0] - 3, mid[0] + 4) for c in range(mid[1] - 3, mid[1] + 4)
           if 0 <= r < 512 and 0 <= c < 512]
    planner.update(box, blocked=True)
    after = planner.find(s.start, s.goal)
    assert mid not in after.cells
    assert_valid(planner.grid, after.cells)
    fresh = HPAStar(planner.grid.blocked, 32)
    assert set(fresh.adj) == set(planner.adj)
    assert after.length == pytest.approx(fresh.find(s.start, s.goal).length)
    exact = astar(planner.grid, s.start, s.goal)
    assert after.length <= exact.length * 1.05


def test_hpa_errors():
    planner = HPAStar(_two_rooms(), 8)
    for s, g, reason in [((0, 20), (0, 0), "start_blocked"), ((0, 0), (5, 20), "goal_blocked"),
                         ((0, 0), (25, 0), "off_map")]:
        with pytest.raises(PathError) as exc:
            planner.find(s, g)
        assert exc.value.reason == reason
