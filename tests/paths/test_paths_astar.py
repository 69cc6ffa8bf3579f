"""A* against the benchmark's optimal lengths, the no-corner-cutting rule, and its errors."""
from pathlib import Path

import numpy as np
import pytest

from planning.paths import Grid, PathError, astar, load_map, load_scenarios, sample_indices
from planning.paths.grid import MOVES

DATA = Path("/work/shared/data/movingai")


def assert_valid(grid: Grid, cells):
    """Every cell free, every step one of the 8 moves, diagonals never cut a blocked corner."""
    for r, c in cells:
        assert not grid.blocked[r, c]
    for (r1, c1), (r2, c2) in zip(cells, cells[1:]):
        dr, dc = r2 - r1, c2 - c1
        assert (dr, dc) in MOVES
        if dr and dc:
            assert not grid.blocked[r1 + dr, c1] and not grid.blocked[r1, c1 + dc]


def test_astar_is_optimal_on_every_den312d_scenario():
    grid = Grid(load_map(DATA / "den312d.map"))
    for s in load_scenarios(DATA / "den312d.map.scen"):
        p = astar(grid, s.start, s.goal)
        assert p.length == pytest.approx(s.optimal, abs=1e-3)
        assert p.cells[0] == s.start and p.cells[-1] == s.goal
        assert_valid(grid, p.cells)


def test_astar_is_optimal_on_512_room_maps_sampled():
    for name in ("8room_000", "32room_000"):
        grid = Grid(load_map(DATA / f"{name}.map"))
        scen = load_scenarios(DATA / f"{name}.map.scen")
        for i in sample_indices(len(scen), 8)[:6]:
            s = scen[i]
            p = astar(grid, s.start, s.goal)
            assert p.length == pytest.approx(s.optimal, abs=1e-3)


def test_no_corner_cutting():
    # the only gap between two rooms is diagonal: a corner-cutting planner would pass it
    b = np.zeros((3, 3), dtype=bool)
    b[0, 1] = b[1, 0] = True
    b[1, 2] = b[2, 1] = True
    b[1, 1] = False
    grid = Grid(b)
    with pytest.raises(PathError) as exc:
        astar(grid, (0, 0), (2, 2))
    assert exc.value.reason == "unreachable"
    open_grid = Grid(np.zeros((3, 3), dtype=bool))
    assert astar(open_grid, (0, 0), (2, 2)).length == pytest.approx(2 * np.sqrt(2))


def test_bad_endpoints_raise_typed_errors():
    b = np.zeros((4, 4), dtype=bool)
    b[1, 1] = True
    grid = Grid(b)
    cases = [((1, 1), (3, 3), "start_blocked"), ((0, 0), (1, 1), "goal_blocked"),
             ((0, 0), (4, 0), "off_map"), ((-1, 0), (3, 3), "off_map")]
    for s, g, reason in cases:
        with pytest.raises(PathError) as exc:
            astar(grid, s, g)
        assert exc.value.reason == reason


def test_start_equals_goal():
    grid = Grid(np.zeros((2, 2), dtype=bool))
    p = astar(grid, (1, 1), (1, 1))
    assert p.length == 0 and p.cells == [(1, 1)]
