"""HPA*: hierarchical path-finding A* (Botea, Müller and Schaeffer 2004) on an 8-connected grid.

The grid is cut into square clusters; each maximal free run along a cluster border is an entrance
with one transition (short runs: its middle) or two (long runs: both ends). Transition cells are the
abstract nodes; inter-edges cross borders (cost 1), intra-edges join nodes of one cluster at their
in-cluster shortest distance, whose paths are cached as predecessor arrays. A query links start and
goal into their clusters, searches the abstract graph with A*, refines through the cached paths,
and smooths the result. Changing cells updates only the clusters around them.

Two things keep queries fast when clusters do not line up with a map's rooms (many short border
runs, so many nodes): intra-edges that a third node of the cluster already covers at equal length
are left out, and the A* heuristic is the larger of the octile distance and an ALT landmark bound
on the abstract graph (both keep the abstract search optimal).
"""
from __future__ import annotations

import heapq
import math

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra

from .astar import GridPath, astar
from .errors import PathError
from .grid import MOVE_COST, MOVES, SQRT2, Grid, octile
from .smoothing import expand_corners, path_length, polyline_length, smooth_octile

_GOAL = -1
_START = -2


class _Cluster:
    __slots__ = ("r0", "c0", "h", "w", "graph", "nodes", "index", "dist", "pred")

    def __init__(self, r0: int, c0: int, h: int, w: int):
        self.r0, self.c0, self.h, self.w = r0, c0, h, w
        self.graph = None
        self.nodes: list[int] = []          # node ids r * W + c of the cluster's transition cells
        self.index: dict[int, int] = {}     # node id -> row in dist/pred
        self.dist = None                    # (k, h*w) in-cluster distances from each node
        self.pred = None                    # (k, h*w) predecessors (local index, -9999 = none)


class HPAStar:
    """A hierarchical planner over one grid. ``find(start, goal)`` returns a smoothed GridPath."""

    ENTRANCE_SPLIT = 6  # runs at least this long get a transition at each end (Botea et al.)

    def __init__(self, grid: Grid | np.ndarray, cluster_size: int = 32, smooth: bool = True,
                 local_limit: int | None = None, landmarks: int = 8):
        self.grid = grid if isinstance(grid, Grid) else Grid(grid)
        self.landmarks = int(landmarks)     # ALT landmarks for the abstract search (0: octile only)
        self.C = int(cluster_size)
        if self.C < 2:
            raise ValueError("cluster_size must be at least 2")
        self.smooth = smooth
        self.local_limit = local_limit if local_limit is not None else 4 * self.C * self.C
        H, W = self.grid.height, self.grid.width
        self.ncr = math.ceil(H / self.C)
        self.ncc = math.ceil(W / self.C)
        self.clusters: list[_Cluster] = []
        for cr in range(self.ncr):
            for cc in range(self.ncc):
                r0, c0 = cr * self.C, cc * self.C
                self.clusters.append(_Cluster(r0, c0, min(self.C, H - r0), min(self.C, W - c0)))
        self.borders: dict[tuple[int, int], list[tuple[int, int]]] = {}
        self.adj: dict[int, list[tuple[int, float, int, int]]] = {}  # node -> (nbr, cost, row, col)
        for k in range(len(self.clusters)):
            for key in self._borders_of(k):
                if key not in self.borders:
                    self.borders[key] = self._transitions(key)
        for k in range(len(self.clusters)):
            self._build_cluster(k)
        self._link(range(len(self.clusters)))
        self._pack()

    # --- structure -----------------------------------------------------------------------------
    def cluster_of(self, r: int, c: int) -> int:
        return (r // self.C) * self.ncc + (c // self.C)

    def _neighbours(self, k: int) -> list[int]:
        cr, cc = divmod(k, self.ncc)
        out = []
        for dr, dc in ((1, 0), (-1, 0), (0, 1), (0, -1)):
            a, b = cr + dr, cc + dc
            if 0 <= a < self.ncr and 0 <= b < self.ncc:
                out.append(a * self.ncc + b)
        return out

    def _borders_of(self, k: int) -> list[tuple[int, int]]:
        return [(min(k, n), max(k, n)) for n in self._neighbours(k)]

    def _transitions(self, key: tuple[int, int]) -> list[tuple[int, int]]:
        """Transition pairs (node in the lower cluster, node in the higher) on one border."""
        a, b = key
        ca, cb = self.clusters[a], self.clusters[b]
        blocked = self.grid.blocked
        W = self.grid.width
        if cb.r0 != ca.r0:       # b is below a: the border runs between rows cb.r0-1 and cb.r0
            along = np.arange(ca.c0, ca.c0 + ca.w)
            side_a = (cb.r0 - 1) * W + along
            side_b = cb.r0 * W + along
        else:                    # b is right of a: the border runs between columns cb.c0-1 and cb.c0
            along = np.arange(ca.r0, ca.r0 + ca.h)
            side_a = along * W + cb.c0 - 1
            side_b = along * W + cb.c0
        flat = blocked.ravel()
        ok = ~flat[side_a] & ~flat[side_b]
        if not ok.any():
            return []
        edges = np.diff(np.concatenate(([0], ok.astype(np.int8), [0])))
        starts = np.flatnonzero(edges == 1).tolist()
        ends = (np.flatnonzero(edges == -1) - 1).tolist()
        picks = []
        for s_, e in zip(starts, ends):
            if e - s_ + 1 >= self.ENTRANCE_SPLIT:
                picks.extend((s_, e))
            else:
                picks.append((s_ + e) // 2)
        return [(int(side_a[t]), int(side_b[t])) for t in picks]

    def _local_graph(self, cl: _Cluster) -> csr_matrix:
        h, w = cl.h, cl.w
        m = self.grid.mask_array[cl.r0:cl.r0 + h, cl.c0:cl.c0 + w]
        local = np.arange(h * w).reshape(h, w)
        src, dst, wts = [], [], []
        for k, (dr, dc) in enumerate(MOVES):
            rs = slice(max(0, -dr), h - max(0, dr))
            cs = slice(max(0, -dc), w - max(0, dc))
            sel = ((m[rs, cs] >> k) & 1).astype(bool)
            if not sel.any():
                continue
            s = local[rs, cs][sel]
            src.append(s)
            dst.append(s + dr * w + dc)
            wts.append(np.full(s.shape, MOVE_COST[k]))
        n = h * w
        if not src:
            return csr_matrix((n, n))
        return csr_matrix((np.concatenate(wts), (np.concatenate(src), np.concatenate(dst))), shape=(n, n))

    def _build_cluster(self, k: int) -> None:
        cl = self.clusters[k]
        cl.graph = self._local_graph(cl)
        W = self.grid.width
        nodes = set()
        for key in self._borders_of(k):
            for a, b in self.borders[key]:
                nodes.add(a if key[0] == k else b)
        cl.nodes = sorted(nodes)
        cl.index = {n: i for i, n in enumerate(cl.nodes)}
        if cl.nodes:
            loc = [self._local(cl, n, W) for n in cl.nodes]
            cl.dist, cl.pred = dijkstra(cl.graph, directed=True, indices=loc, return_predecessors=True)
        else:
            cl.dist = cl.pred = None

    @staticmethod
    def _local(cl: _Cluster, node: int, W: int) -> int:
        r, c = divmod(node, W)
        return (r - cl.r0) * cl.w + (c - cl.c0)

    def _link(self, ks) -> None:
        """(Re)build abstract adjacency of the nodes of clusters ``ks``."""
        self._packed = None
        W = self.grid.width
        for k in ks:
            cl = self.clusters[k]
            inter: dict[int, list[int]] = {n: [] for n in cl.nodes}
            for key in self._borders_of(k):
                for a, b in self.borders[key]:
                    if key[0] == k:
                        inter[a].append(b)
                    else:
                        inter[b].append(a)
            locs = [self._local(cl, n, W) for n in cl.nodes]
            keep = self._useful_intra_edges(cl.dist[:, locs]) if cl.nodes else None
            # edges carry the neighbour's (row, col) so the search needs no divmod per relaxation
            for i, n in enumerate(cl.nodes):
                row = cl.dist[i]
                edges = [(m, float(row[locs[j]])) + divmod(m, W) for j, m in enumerate(cl.nodes) if keep[i, j]]
                edges.extend((m, 1.0) + divmod(m, W) for m in inter[n])
                self.adj[n] = edges

    @staticmethod
    def _useful_intra_edges(d: np.ndarray) -> np.ndarray:
        """(k, k) mask of the intra-cluster edges worth keeping, from the node-to-node distances ``d``.

        An edge i→j is left out when some third node m of the cluster lies on a shortest in-cluster
        path between them (d[i,m] + d[m,j] = d[i,j]): with positive costs the graph's distances stay
        the same, and the abstract search relaxes far fewer edges (clusters whose borders cut through
        open rooms have many collinear transitions). Refinement is unchanged: each kept edge still
        follows its cached in-cluster path.
        """
        k = d.shape[0]
        ok = np.isfinite(d)
        np.fill_diagonal(ok, False)
        if k < 3:
            return ok
        via = d[:, :, None] + d[None, :, :]            # via[i, m, j] = d[i, m] + d[m, j]
        idx = np.arange(k)
        via[idx, idx, :] = np.inf                       # m = i
        via[:, idx, idx] = np.inf                       # m = j
        best = via.min(axis=1)
        return ok & ~(best <= d + 1e-9)

    def update(self, cells, blocked: bool = True) -> set[int]:
        """Block (or free) cells and repair the abstract graph locally; returns the rebuilt clusters."""
        r0, c0, r1, c1 = self.grid.set_blocked(cells, blocked)
        if r1 < r0:
            return set()
        H, W = self.grid.height, self.grid.width
        touched = set()
        for r in range(max(r0 - 1, 0) // self.C, min(r1 + 1, H - 1) // self.C + 1):
            for c in range(max(c0 - 1, 0) // self.C, min(c1 + 1, W - 1) // self.C + 1):
                touched.add(r * self.ncc + c)
        rebuild = set(touched)
        for k in touched:
            rebuild.update(self._neighbours(k))
        for k in rebuild:
            for n in self.clusters[k].nodes:
                self.adj.pop(n, None)
        for k in touched:
            for key in self._borders_of(k):
                self.borders[key] = self._transitions(key)
        for k in rebuild:
            self._build_cluster(k)
        self._link(rebuild)
        self._pack()
        return rebuild

    # --- queries -------------------------------------------------------------------------------
    @property
    def node_count(self) -> int:
        return len(self.adj)

    @property
    def edge_count(self) -> int:
        return sum(len(v) for v in self.adj.values())

    def _pack(self):
        """The abstract graph indexed 0..N-1 for the search: (position of each node id, node ids,
        their rows and columns as arrays, per node a list of (neighbour index, cost), and the
        landmark distances).

        Lists indexed by position cost the search far less per relaxation than dicts keyed by cell
        id. Built with the planner and again after each update (whose cost it adds to)."""
        if self._packed is None:
            ids = list(self.adj)
            pos = {n: i for i, n in enumerate(ids)}
            nbrs = [[(pos[m], w) for m, w, _r, _c in self.adj[n]] for n in ids]
            arr = np.asarray(ids, dtype=np.int64)
            self._packed = (pos, ids, arr // self.grid.width, arr % self.grid.width, nbrs,
                            self._landmark_distances(nbrs))
        return self._packed

    def _landmark_distances(self, nbrs) -> np.ndarray | None:
        """(L, N) abstract-graph distances from L landmark nodes (farthest-point picks), or None.

        They give the search the ALT lower bound |d(l, v) − d(l, goal)| (Goldberg and Harrelson
        2005): on maps of rooms and doors it is far tighter than the octile distance, so the
        search expands a fraction of the nodes. The graph is undirected (moves are symmetric),
        so the bound is consistent, and with the octile distance the heuristic is their maximum.
        """
        n = len(nbrs)
        if self.landmarks <= 0 or n < 4 * self.landmarks:
            return None
        src = np.fromiter((i for i, e in enumerate(nbrs) for _ in e), dtype=np.int64)
        dst = np.fromiter((j for e in nbrs for j, _w in e), dtype=np.int64)
        wts = np.fromiter((w for e in nbrs for _j, w in e), dtype=float)
        graph = csr_matrix((wts, (src, dst)), shape=(n, n))
        rows, far = [], np.zeros(n)
        pick = 0
        for _ in range(self.landmarks):
            d = dijkstra(graph, directed=True, indices=pick)
            rows.append(d)
            # the next landmark is the node farthest from all so far (within reach of them)
            far = np.minimum(far, d) if len(rows) > 1 else d.copy()
            reach = np.where(np.isfinite(far), far, -1.0)
            pick = int(np.argmax(reach))
        return np.vstack(rows)

    def _from_cell(self, k: int, cell: tuple[int, int]):
        cl = self.clusters[k]
        loc = (cell[0] - cl.r0) * cl.w + (cell[1] - cl.c0)
        dist, pred = dijkstra(cl.graph, directed=True, indices=loc, return_predecessors=True)
        return loc, dist, pred

    @staticmethod
    def _walk(cl: _Cluster, pred_row, to_local: int, from_local: int) -> list[tuple[int, int]]:
        """Cells from ``to_local`` back to ``from_local`` along a predecessor row (inclusive)."""
        out = []
        v = to_local
        while True:
            r, c = divmod(v, cl.w)
            out.append((cl.r0 + r, cl.c0 + c))
            if v == from_local:
                return out
            v = int(pred_row[v])

    def find(self, start: tuple[int, int], goal: tuple[int, int]) -> GridPath:
        """A path from ``start`` to ``goal`` (row, col); raises PathError as A* does."""
        g = self.grid
        g.check_endpoints(start, goal)
        start, goal = (int(start[0]), int(start[1])), (int(goal[0]), int(goal[1]))
        if start == goal:
            return GridPath([start], 0.0, 0, [start])
        expanded = 0
        if octile(*start, *goal) <= self.C:
            near = astar(g, start, goal, max_expanded=self.local_limit)
            if near is not None:
                near.corners = smooth_octile(g, near.cells) if self.smooth else list(near.cells)
                return near
            expanded += self.local_limit
        W = g.width
        ks, kg = self.cluster_of(*start), self.cluster_of(*goal)
        cs, cg = self.clusters[ks], self.clusters[kg]
        sloc, sdist, spred = self._from_cell(ks, start)
        gloc, gdist, gpred = self._from_cell(kg, goal)
        goal_edges = {}
        for n in cg.nodes:
            d = gdist[self._local(cg, n, W)]
            if d < np.inf:
                goal_edges[n] = float(d)
        pos, ids, rows, cols, nbrs, marks = self._pack()
        n_nodes = len(ids)
        goal_i, start_i = n_nodes, n_nodes + 1
        goal_edges = {pos[n]: d for n, d in goal_edges.items()}
        # octile distance of every node to the goal, once per query (vectorised) ...
        dr, dc = np.abs(rows - goal[0]), np.abs(cols - goal[1])
        h_all = dr + dc + (SQRT2 - 2.0) * np.minimum(dr, dc)
        if marks is not None and goal_edges:
            # ... raised to the landmark bound; d(l, goal) is through the goal's cluster nodes
            gi = np.fromiter(goal_edges, dtype=np.int64)
            gd = np.fromiter(goal_edges.values(), dtype=float)
            to_goal = (marks[:, gi] + gd[None, :]).min(axis=1)
            ok = np.isfinite(to_goal)
            if ok.any():
                with np.errstate(invalid="ignore"):
                    alt = np.abs(marks[ok] - to_goal[ok, None])
                alt[~np.isfinite(alt)] = 0.0
                h_all = np.maximum(h_all, alt.max(axis=0))
        hs = h_all.tolist() + [0.0, 0.0]
        inf = math.inf
        gcost = [inf] * (n_nodes + 2)
        parent = [-1] * (n_nodes + 2)
        heap: list = []
        push, pop = heapq.heappush, heapq.heappop
        # heap entries (f, h, g, node); the heuristic is consistent, so a node popped with its best g
        # is final and stale entries are recognised by their g alone (no closed set)
        if ks == kg and sdist[gloc] < np.inf:
            gcost[goal_i] = float(sdist[gloc])
            parent[goal_i] = start_i
            push(heap, (gcost[goal_i], 0.0, gcost[goal_i], goal_i))
        for n in cs.nodes:
            d = sdist[self._local(cs, n, W)]
            if d < np.inf:
                i = pos[n]
                d = float(d)
                gcost[i] = d
                parent[i] = start_i
                push(heap, (d + hs[i], hs[i], d, i))
        while heap:
            _f, _h, gu, u = pop(heap)
            if u == goal_i:
                break
            if gu > gcost[u]:
                continue
            expanded += 1
            if u in goal_edges:
                nv = gu + goal_edges[u]
                if nv < gcost[goal_i]:
                    gcost[goal_i] = nv
                    parent[goal_i] = u
                    push(heap, (nv, 0.0, nv, goal_i))
            for v, w in nbrs[u]:
                nv = gu + w
                if nv < gcost[v]:
                    gcost[v] = nv
                    parent[v] = u
                    h = hs[v]
                    push(heap, (nv + h, h, nv, v))
        else:
            raise PathError("unreachable", f"no path from {start} to {goal}")
        back = [goal_i]
        while back[-1] != start_i:
            back.append(parent[back[-1]])
        chain = [_START] + [ids[i] for i in reversed(back[1:-1])] + [_GOAL]
        cells = self._refine(chain, start, goal, cs, sloc, spred, cg, gloc, gpred)
        corners = smooth_octile(g, cells) if self.smooth else cells
        length = polyline_length(corners) if self.smooth else path_length(cells)
        if self.smooth:
            cells = expand_corners(corners)
        return GridPath(cells, length, expanded, corners)

    def _refine(self, chain, start, goal, cs, sloc, spred, cg, gloc, gpred) -> list[tuple[int, int]]:
        W = self.grid.width
        if len(chain) == 2:     # start and goal in one cluster, joined directly
            return self._walk(cs, spred, gloc, sloc)[::-1]
        first = chain[1]
        cells = self._walk(cs, spred, self._local(cs, first, W), sloc)[::-1]
        for a, b in zip(chain[1:-2], chain[2:-1]):
            ka, kb = self.cluster_of(*divmod(a, W)), self.cluster_of(*divmod(b, W))
            if ka != kb:
                cells.append(divmod(b, W))
                continue
            cl = self.clusters[ka]
            seg = self._walk(cl, cl.pred[cl.index[a]], self._local(cl, b, W), self._local(cl, a, W))
            cells.extend(seg[::-1][1:])
        last = chain[-2]
        tail = self._walk(cg, gpred, self._local(cg, last, W), gloc)
        cells.extend(tail[1:])
        return [(int(r), int(c)) for r, c in cells]
