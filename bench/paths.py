"""Benchmark: HPA* (with and without smoothing) against our A* on the movingai maps.

    python bench/paths.py [--limit 50] [--cluster 32 | --cluster 16,20,24] [--maps den312d,8room_000,32room_000]

Per map: mean and max ratio of path length to the optimal length in the .scen file, mean and
median ms per query (wall clock, plus process CPU time since the machine is shared), and the
speed-up of HPA* over A* measured on the same scenarios in the same run.
"""
from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from planning.paths import Grid, HPAStar, astar, load_map, load_scenarios, sample_indices  # noqa: E402


def _data_dir() -> Path:
    for p in (ROOT.parent / "shared" / "data" / "movingai", Path("/work/shared/data/movingai")):
        if p.exists():
            return p
    raise SystemExit("movingai data not found (expected ../shared/data/movingai)")


def _run(find, scen, idx):
    lengths, wall, cpu, expanded = [], [], [], []
    for i in idx:
        s = scen[i]
        t0, c0 = time.perf_counter(), time.process_time()
        p = find(s.start, s.goal)
        wall.append(1000 * (time.perf_counter() - t0))
        cpu.append(1000 * (time.process_time() - c0))
        lengths.append(p.length)
        expanded.append(p.expanded)
    return lengths, wall, cpu, expanded


def bench_map(path: Path, limit: int, cluster: int) -> dict:
    blocked = load_map(path)
    scen = load_scenarios(path.with_name(path.name + ".scen"))
    idx = sample_indices(len(scen), limit)
    grid = Grid(blocked)
    t0 = time.perf_counter()
    hpa = HPAStar(grid, cluster)
    build_s = time.perf_counter() - t0
    raw = HPAStar(grid, cluster, smooth=False)
    a_len, a_wall, a_cpu, _ = _run(lambda s, g: astar(grid, s, g), scen, idx)
    h_len, h_wall, h_cpu, h_exp = _run(hpa.find, scen, idx)
    r_len, _, _, _ = _run(raw.find, scen, idx)
    opt = [scen[i].optimal for i in idx]

    def ratios(lengths):
        return [ln / o for ln, o in zip(lengths, opt) if o > 0]

    a_err = max(abs(a - o) for a, o in zip(a_len, opt))
    return {"map": path.stem, "cluster": cluster, "size": f"{blocked.shape[0]}x{blocked.shape[1]}", "n": len(idx),
            "build_s": build_s, "nodes": hpa.node_count,
            "ratio_mean": statistics.mean(ratios(h_len)), "ratio_max": max(ratios(h_len)),
            "raw_ratio_mean": statistics.mean(ratios(r_len)),
            "hpa_ms": statistics.mean(h_wall), "hpa_med": statistics.median(h_wall),
            "hpa_cpu_med": statistics.median(h_cpu), "hpa_exp": statistics.mean(h_exp),
            "astar_ms": statistics.mean(a_wall), "astar_cpu": statistics.mean(a_cpu), "astar_err": a_err,
            "speedup": statistics.mean(a_wall) / statistics.mean(h_wall),
            "speedup_cpu": statistics.mean(a_cpu) / statistics.mean(h_cpu)}


def bench_world() -> list[str]:
    """Default world: load time, planner build, and HPA* against A* between all located indoor places."""
    from planning.paths.route import CLUSTER_SIZE
    from planning.world import load_world

    t0 = time.perf_counter()
    world = load_world()
    load_ms = 1000 * (time.perf_counter() - t0)
    lines = [f"world load {load_ms:.0f} ms (floors {sorted(world.floors)}, {len(world.places)} places)"]
    for n, f in sorted(world.floors.items()):
        t0 = time.perf_counter()
        grid = Grid(f.inflated)
        hpa = HPAStar(grid, CLUSTER_SIZE)
        build_ms = 1000 * (time.perf_counter() - t0)
        cells = [loc.cell for p in world.places.values() for loc in p.locations if loc.floor == n and loc.cell]
        pairs = [(a, b) for i, a in enumerate(cells) for b in cells[i + 1:]]
        ratio, h_ms, a_ms = [], [], []
        for a, b in pairs:
            t0 = time.perf_counter()
            hp = hpa.find(a, b)
            h_ms.append(1000 * (time.perf_counter() - t0))
            t0 = time.perf_counter()
            ap = astar(grid, a, b)
            a_ms.append(1000 * (time.perf_counter() - t0))
            ratio.append(hp.length / ap.length if ap.length else 1.0)
        lines.append(f"floor {n}: planner build {build_ms:.0f} ms; {len(pairs)} place pairs: ratio mean "
                     f"{statistics.mean(ratio):.4f} max {max(ratio):.4f}; HPA* median {statistics.median(h_ms):.2f} ms, "
                     f"A* median {statistics.median(a_ms):.1f} ms, speed-up {statistics.mean(a_ms) / statistics.mean(h_ms):.1f}x")
    return lines


def main(argv=None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--limit", type=int, default=50, help="scenarios per map, at indices floor(i*S/N)")
    ap.add_argument("--cluster", default="32", help="HPA* cluster size, or several: 16,20,24 (a row each)")
    ap.add_argument("--maps", default="den312d,8room_000,32room_000")
    ap.add_argument("--no-world", action="store_true", help="skip the default-world section")
    args = ap.parse_args(argv)
    data = _data_dir()
    try:
        clusters = [int(c) for c in args.cluster.split(",")]
    except ValueError:
        ap.error(f"--cluster takes integers, e.g. 32 or 16,20,24; got {args.cluster!r}")
    if min(clusters) < 2:
        ap.error("--cluster sizes must be at least 2")
    rows = [bench_map(data / f"{m}.map", args.limit, c) for m in args.maps.split(",") for c in clusters]
    head = ("map", "cluster", "size", "N", "build s", "nodes", "ratio mean", "ratio max", "no-smooth mean",
            "HPA* ms", "HPA* med", "HPA* cpu med", "A* ms", "A* |err|", "speed-up", "speed-up cpu")
    print(" | ".join(head))
    print(" | ".join("---" for _ in head))
    for r in rows:
        print(" | ".join([r["map"], str(r["cluster"]), r["size"], str(r["n"]), f"{r['build_s']:.2f}", str(r["nodes"]),
                          f"{r['ratio_mean']:.4f}", f"{r['ratio_max']:.4f}", f"{r['raw_ratio_mean']:.4f}",
                          f"{r['hpa_ms']:.2f}", f"{r['hpa_med']:.2f}", f"{r['hpa_cpu_med']:.2f}",
                          f"{r['astar_ms']:.1f}", f"{r['astar_err']:.4f}", f"{r['speedup']:.1f}x",
                          f"{r['speedup_cpu']:.1f}x"]))
    print(f"\ncluster size per row; ratio = path length / optimal length in the .scen; "
          "speed-up = mean A* ms / mean HPA* ms on the same queries in this run")
    if not args.no_world:
        print()
        for line in bench_world():
            print(line)
    return 0


if __name__ == "__main__":
    sys.exit(main())
