"""HPA*'s abstract graph leaves out intra-cluster edges a third node already covers, without
changing any abstract distance, and clusters not aligned with the rooms still give near-optimal paths."""
from pathlib import Path

import numpy as np
import pytest
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import shortest_path

from planning.paths import Grid, HPAStar, load_map, load_scenarios, sample_indices

DATA = Path("/work/shared/data/movingai")


def test_dominated_edges_are_dropped_and_distances_kept():
    rng = np.random.default_rng(3)
    pts = rng.integers(0, 12, size=(9, 2))
    # octile distances between points of an empty square: many are sums over a third point
    dr = np.abs(pts[:, None, 0] - pts[None, :, 0])
    dc = np.abs(pts[:, None, 1] - pts[None, :, 1])
    d = (dr + dc + (np.sqrt(2) - 2) * np.minimum(dr, dc)).astype(float)
    d[0, 5] = d[5, 0] = np.inf                        # an unreachable pair stays without an edge
    keep = HPAStar._useful_intra_edges(d)
    assert not keep.diagonal().any() and not keep[0, 5]
    assert keep.sum() < np.isfinite(d).sum() - len(d)
    full = shortest_path(csr_matrix(np.where(np.isfinite(d), d, 0.0)), directed=True)
    pruned = shortest_path(csr_matrix(np.where(keep, d, 0.0)), directed=True)
    assert np.allclose(full, pruned)


def test_misaligned_clusters_on_rooms_stay_near_optimal():
    blocked = load_map(DATA / "8room_000.map")
    scen = load_scenarios(DATA / "8room_000.map.scen")
    planner = HPAStar(Grid(blocked), 20)
    # The pruning thins the intra-cluster cliques (here by more than a tenth of all edges).
    W = planner.grid.width
    clique = 0
    for cl in planner.clusters:
        if cl.nodes:
            d = cl.dist[:, [planner._local(cl, n, W) for n in cl.nodes]]
            clique += int(np.isfinite(d).sum()) - len(cl.nodes)
    inter = sum(1 for n, edges in planner.adj.items() for m, w, _r, _c in edges
                if planner.cluster_of(*divmod(m, W)) != planner.cluster_of(*divmod(n, W)))
    assert planner.edge_count - inter < 0.9 * clique
    ratios = []
    for i in sample_indices(len(scen), 25):
        s = scen[i]
        p = planner.find(s.start, s.goal)
        assert p.cells[0] == s.start and p.cells[-1] == s.goal and p.length >= s.optimal - 1e-3
        ratios.append(p.length / s.optimal)
    assert np.mean(ratios) <= 1.01 and max(ratios) <= 1.03


def test_search_graph_follows_updates():
    blocked = load_map(DATA / "den312d.map")
    planner = HPAStar(blocked, 16)
    scen = load_scenarios(DATA / "den312d.map.scen")
    s = scen[len(scen) // 2]
    before = planner.find(s.start, s.goal)
    mid = before.cells[len(before.cells) // 2]
    planner.update([mid])                              # block a cell on the path: the packing is redone
    after = planner.find(s.start, s.goal)
    assert mid not in after.cells and after.length >= before.length - 1e-9
    assert after.length == pytest.approx(HPAStar(planner.grid.blocked, 16).find(s.start, s.goal).length)


def test_landmark_heuristic_expands_fewer_nodes_for_the_same_paths():
    blocked = load_map(DATA / "8room_000.map")
    scen = load_scenarios(DATA / "8room_000.map.scen")
    grid = Grid(blocked)
    alt = HPAStar(grid, 20)
    plain = HPAStar(grid, 20, landmarks=0)
    exp_alt = exp_plain = 0
    for i in sample_indices(len(scen), 12):
        s = scen[i]
        a, p = alt.find(s.start, s.goal), plain.find(s.start, s.goal)
        # an admissible heuristic keeps the abstract search optimal: the same length up to how
        # equal-cost abstract paths smooth (a fraction of a percent)
        assert a.length == pytest.approx(p.length, rel=0.01) and a.length >= s.optimal - 1e-3
        exp_alt += a.expanded
        exp_plain += p.expanded
    assert exp_alt < 0.6 * exp_plain
