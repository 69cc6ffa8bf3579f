"""The command lines: `solve` prints one JSON line per sampled scenario; `route` prints a Route."""
import json
import subprocess
import sys
from pathlib import Path

from planning.paths import load_map, load_scenarios

ROOT = Path(__file__).resolve().parents[2]
DATA = Path("/work/shared/data/movingai")


def run(*args):
    return subprocess.run([sys.executable, "-m", *args], cwd=ROOT, capture_output=True, text=True, timeout=120)


def test_solve_prints_one_json_line_per_sampled_scenario():
    for algo in ("astar", "hpa"):
        p = run("planning.paths", "solve", "--map", str(DATA / "den312d.map"),
                "--scen", str(DATA / "den312d.map.scen"), "--algo", algo, "--limit", "7")
        assert p.returncode == 0, p.stderr
        lines = [json.loads(ln) for ln in p.stdout.splitlines()]
        assert len(lines) == 7
        assert all(set(d) == {"length", "ms", "expanded"} for d in lines)
        scen = load_scenarios(DATA / "den312d.map.scen")
        picked = [scen[i * len(scen) // 7] for i in range(7)]
        for d, s in zip(lines, picked):
            assert abs(d["length"] - s.optimal) < 1e-3 * max(1.0, s.optimal)


def test_solve_rejects_a_malformed_map(tmp_path):
    bad = tmp_path / "bad.map"
    bad.write_text("type octile\nheight 2\nwidth 2\nmap\n..\n")
    p = run("planning.paths", "solve", "--map", str(bad), "--scen", str(DATA / "den312d.map.scen"))
    assert p.returncode == 2 and "map format error" in p.stderr


def test_route_command_and_its_errors():
    p = run("planning.paths", "route", "--to", "会议室")
    assert p.returncode == 0, p.stderr
    d = json.loads(p.stdout)
    assert d["goal"] == "a305" and d["kind"] == "indoor" and d["waypoints"][-1][2] == 3
    p = run("planning.paths", "route", "--to", "室内")
    assert p.returncode == 3 and json.loads(p.stderr)["reason"] == "no_location"


def test_world_command_summary_and_export(tmp_path):
    p = run("planning.world", "summary")
    assert p.returncode == 0 and "floor 3" in p.stdout and "a306" in p.stdout
    out = tmp_path / "f3.map"
    p = run("planning.world", "export-map", "--floor", "3", "--out", str(out))
    assert p.returncode == 0, p.stderr
    assert load_map(out).shape == (340, 1020)
