"""Command line for the default world.

    python -m planning.world summary               floors, places, objects, roads
    python -m planning.world json [--png]          the console's JSON (grids run-length encoded)
    python -m planning.world png --floor 3 --out f3.png [--route-to 会议室] [--scale 2]
    python -m planning.world export-map --floor 3 --out f3.map   planning grid in movingai format
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

from .render import render_floor
from .world import OUTDOOR, WorldError, load_world


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m planning.world")
    ap.add_argument("--world", default=None, help="world.json (default: the shipped world)")
    sub = ap.add_subparsers(dest="cmd", required=True)
    sub.add_parser("summary")
    j = sub.add_parser("json")
    j.add_argument("--png", action="store_true", help="also embed each grid as a base64 PNG")
    p = sub.add_parser("png")
    p.add_argument("--floor", type=int, required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--route-to", default=None, help="draw the route from the robot start to this place")
    p.add_argument("--scale", type=int, default=1)
    e = sub.add_parser("export-map")
    e.add_argument("--floor", type=int, required=True)
    e.add_argument("--out", required=True)
    e.add_argument("--raw", action="store_true", help="the occupancy grid, not the inflated planning grid")
    args = ap.parse_args(argv)
    try:
        t0 = time.perf_counter()
        world = load_world(args.world)
        load_ms = 1000 * (time.perf_counter() - t0)
    except WorldError as exc:
        print(f"world error: {exc}", file=sys.stderr)
        return 2
    if args.cmd == "summary":
        print(f"loaded in {load_ms:.0f} ms; building {world.building}; start {world.start}")
        for n, f in sorted(world.floors.items()):
            here = sorted(p.name for p in world.places.values() if p.location_on(n))
            print(f"floor {n}: {f.grid.shape[1]}x{f.grid.shape[0]} cells of {f.resolution_m} m, "
                  f"{len(f.walls)} walls, places {' '.join(here)}")
        spots = sorted(p.name for p in world.places.values() if p.location_on(OUTDOOR))
        print(f"outdoor: {len(world.roads.nodes)} road nodes, {len(world.roads.edges)} roads, spots {' '.join(spots)}")
        print("objects: " + ", ".join(f"{o['name']}@{o['place']}" for o in world.objects))
        unplaced = sorted(p.name for p in world.places.values() if not p.locations)
        print("lexicon places with no location: " + (" ".join(unplaced) or "none"))
    elif args.cmd == "json":
        print(json.dumps(world.to_json(png=args.png), ensure_ascii=False))
    elif args.cmd == "png":
        waypoints = None
        if args.route_to:
            from planning.paths import PathError, route

            try:
                waypoints = route(world, world.start, args.route_to).waypoints
            except PathError as exc:
                print(json.dumps(exc.to_json(), ensure_ascii=False), file=sys.stderr)
                return 3
        Path(args.out).write_bytes(render_floor(world, args.floor, waypoints, args.scale))
    else:
        from planning.paths.movingai import dump_map

        f = world.floors[args.floor]
        Path(args.out).write_text(dump_map(f.grid > 0 if args.raw else f.inflated), encoding="ascii")
    return 0


if __name__ == "__main__":
    sys.exit(main())
