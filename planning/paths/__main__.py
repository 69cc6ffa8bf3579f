"""Command line: benchmark queries on movingai maps, and routes in the default world.

    python -m planning.paths solve --map F.map --scen F.map.scen --algo astar|hpa --limit N
    python -m planning.paths route --to 会议室 [--from '{"floor": 3, "x": 7, "y": 8}']
"""
from __future__ import annotations

import argparse
import json
import sys
import time

from .astar import astar
from .errors import MapFormatError, PathError
from .grid import Grid
from .hpa import HPAStar
from .movingai import check_scenarios, load_map, load_scenarios, sample_indices
from .route import route


def _solve(args) -> int:
    blocked = load_map(args.map)
    scen = load_scenarios(args.scen)
    check_scenarios(blocked, scen, args.map, args.scen)
    grid = Grid(blocked)
    if args.algo == "hpa":
        t0 = time.perf_counter()
        planner = HPAStar(grid, args.cluster, smooth=not args.no_smooth)
        print(f"# hpa build {1000 * (time.perf_counter() - t0):.1f} ms, {planner.node_count} nodes",
              file=sys.stderr)
        find = planner.find
    else:
        def find(s, g):
            return astar(grid, s, g)
    for i in sample_indices(len(scen), args.limit):
        s = scen[i]
        t0 = time.perf_counter()
        try:
            p = find(s.start, s.goal)
            rec = {"length": round(p.length, 5), "ms": round(1000 * (time.perf_counter() - t0), 3),
                   "expanded": p.expanded}
        except PathError as exc:
            rec = {"length": None, "ms": round(1000 * (time.perf_counter() - t0), 3), "expanded": 0,
                   "error": exc.reason}
        print(json.dumps(rec))
    return 0


class _UsageError(Exception):
    """A command-line argument that cannot be used; the message says which and why."""


def _json_arg(flag: str, text: str) -> dict:
    try:
        value = json.loads(text)
    except json.JSONDecodeError as exc:
        raise _UsageError(f"{flag} is not valid JSON ({exc}): {text!r}") from None
    if not isinstance(value, dict):
        raise _UsageError(f"{flag} must be a JSON object {{floor, x, y}}, got {text!r}")
    return value


def _route(args) -> int:
    from planning.world import WorldError, load_world

    try:
        world = load_world(args.world)
    except WorldError as exc:
        raise _UsageError(f"--world: {exc}") from None
    start = _json_arg("--from", args.start) if args.start else world.start
    goal = _json_arg("--to", args.to) if args.to.strip().startswith(("{", "[")) else args.to
    print(json.dumps(route(world, start, goal).to_json(), ensure_ascii=False))
    return 0


def _int_at_least(low: int):
    """argparse type: an integer ≥ ``low``."""
    def parse(text: str) -> int:
        try:
            v = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
        if v < low:
            raise argparse.ArgumentTypeError(f"must be at least {low}, got {v}")
        return v
    return parse


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m planning.paths")
    sub = ap.add_subparsers(dest="cmd", required=True)
    s = sub.add_parser("solve", help="run benchmark scenarios; one JSON line per query")
    s.add_argument("--map", required=True)
    s.add_argument("--scen", required=True)
    s.add_argument("--algo", choices=("astar", "hpa"), default="hpa")
    s.add_argument("--limit", type=_int_at_least(1), default=None, help="N scenarios at indices floor(i*S/N)")
    s.add_argument("--cluster", type=_int_at_least(2), default=32, help="HPA* cluster size in cells (≥ 2)")
    s.add_argument("--no-smooth", action="store_true", help="HPA* without path smoothing")
    r = sub.add_parser("route", help="plan a route in the default world")
    r.add_argument("--to", required=True, help="place name/alias/object, or JSON {floor, x, y}")
    r.add_argument("--from", dest="start", default=None, help="JSON {floor, x, y}; default: the robot start")
    r.add_argument("--world", default=None, help="world.json (default: the shipped world)")
    args = ap.parse_args(argv)
    try:
        return _solve(args) if args.cmd == "solve" else _route(args)
    except _UsageError as exc:
        ap.error(str(exc))
    except MapFormatError as exc:
        print(f"map format error: {exc}", file=sys.stderr)
        return 2
    except PathError as exc:
        print(json.dumps(exc.to_json(), ensure_ascii=False), file=sys.stderr)
        return 3


if __name__ == "__main__":
    sys.exit(main())
