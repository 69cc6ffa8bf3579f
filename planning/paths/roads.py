"""Shortest routes on the outdoor road graph (metres), from spots or from any point near a road."""
from __future__ import annotations

import heapq
import math

from .errors import PathError


def _project(p, a, b) -> tuple[tuple[float, float], float]:
    """Closest point to ``p`` on segment a-b, and the fraction along it."""
    ax, ay = a
    bx, by = b
    dx, dy = bx - ax, by - ay
    L2 = dx * dx + dy * dy
    t = 0.0 if L2 == 0 else max(0.0, min(1.0, ((p[0] - ax) * dx + (p[1] - ay) * dy) / L2))
    return (ax + t * dx, ay + t * dy), t


def _attach(roads, point) -> list[tuple[str, float, tuple[float, float]]]:
    """Ways onto the graph from a free point: (node, distance along the road, the point on the road)."""
    best = None
    for a, b, w in roads.edges:
        q, t = _project(point, roads.nodes[a], roads.nodes[b])
        d = math.dist(point, q)
        if best is None or d < best[0]:
            best = (d, a, b, w, q, t)
    if best is None:
        raise PathError("no_location", "the road graph is empty")
    _, a, b, w, q, t = best
    return [(a, t * w, q), (b, (1 - t) * w, q)]


def road_route(roads, start, goal) -> tuple[list[tuple[float, float]], float]:
    """Shortest road route between two nodes (str id) or points ((x, y)); returns (points, length_m)."""
    adj = roads.neighbours()
    pre: list[tuple[float, float]] = []
    post: list[tuple[float, float]] = []
    if isinstance(start, str):
        if start not in roads.nodes:
            raise PathError("unknown_place", f"no road node {start!r}")
        sources = [(start, 0.0)]
        pre = [roads.nodes[start]]
    else:
        ways = _attach(roads, start)
        sources = [(n, d) for n, d, _ in ways]
        pre = [tuple(start), ways[0][2]]
    if isinstance(goal, str):
        if goal not in roads.nodes:
            raise PathError("unknown_place", f"no road node {goal!r}")
        sinks = {goal: 0.0}
        post = [roads.nodes[goal]]
    else:
        ways = _attach(roads, goal)
        sinks = {n: d for n, d, _ in ways}
        post = [ways[0][2], tuple(goal)]
    dist = {}
    parent: dict[str, str | None] = {}
    heap = []
    for n, d in sources:
        if d < dist.get(n, math.inf):
            dist[n] = d
            parent[n] = None
            heapq.heappush(heap, (d, n))
    best, best_node = math.inf, None
    done = set()
    while heap:
        d, u = heapq.heappop(heap)
        if u in done:
            continue
        if d >= best:
            break
        done.add(u)
        if u in sinks and d + sinks[u] < best:
            best, best_node = d + sinks[u], u
        for v, w in adj[u]:
            if d + w < dist.get(v, math.inf):
                dist[v] = d + w
                parent[v] = u
                heapq.heappush(heap, (d + w, v))
    if best_node is None:
        raise PathError("unreachable", "no road joins start and goal")
    chain = []
    u = best_node
    while u is not None:
        chain.append(u)
        u = parent[u]
    chain.reverse()
    pts = pre[:-1] if isinstance(start, str) else pre
    pts = list(pts) + [roads.nodes[n] for n in chain] + (post[1:] if isinstance(goal, str) else post)
    out = [pts[0]]
    for q in pts[1:]:
        if math.dist(q, out[-1]) > 1e-9:
            out.append(q)
    length = sum(math.dist(a, b) for a, b in zip(out, out[1:]))
    return [tuple(map(float, q)) for q in out], length
