"""The walking skeleton's plans: walk, turn, move back and stop, exactly as the lead's e2e expects."""
import json
import subprocess
import sys
from pathlib import Path

from helpers_tasks import act, cmd

from planning.tasks import plan

ROOT = Path(__file__).resolve().parents[2]


def only_action(c, state=None):
    p = plan(c, state).to_json()
    assert len(p["actions"]) == 1, p
    return p, p["actions"][0]


def test_forward_one_metre_is_one_tripod_walk():
    p, a = only_action(cmd(act("Move", direction="forward", distance={"m": 1})))
    assert {k: a[k] for k in ("type", "heading_deg", "distance_m", "speed_mm_s", "gait")} == {
        "type": "walk", "heading_deg": 0, "distance_m": 1.0, "speed_mm_s": 60, "gait": "3+3"}
    assert p["immediate"] is False
    assert a["id"] == f"{p['id']}-1" and a["source"] == 0
    assert abs(a["estimate_s"] - 1000 / 60) < 0.01 and abs(p["estimate_s"] - a["estimate_s"]) < 0.01


def test_left_turn_ninety_degrees_is_positive():
    _, a = only_action(cmd(act("Turn", direction="left", angle_deg=90)))
    assert a["type"] == "turn" and a["angle_deg"] == 90 and a["gait"] == "3+3"


def test_right_turn_without_angle_is_minus_ninety():
    _, a = only_action(cmd(act("Turn", direction="right")))
    assert a["type"] == "turn" and a["angle_deg"] == -90


def test_move_back_walks_heading_180():
    _, a = only_action(cmd(act("MoveBack", direction="backward", distance={"m": 0.5})))
    assert a["type"] == "walk" and a["heading_deg"] == 180 and a["distance_m"] == 0.5


def test_stop_is_immediate_and_alone():
    p, a = only_action(cmd(act("Stop")))
    assert p["immediate"] is True and a["type"] == "stop"


def test_cli_reads_command_and_state_on_stdin():
    req = {"command": cmd(act("Turn", direction="clockwise", angle_deg=60)), "state": None}
    out = subprocess.run([sys.executable, "-m", "planning.tasks", "plan"], input=json.dumps(req),
                         capture_output=True, text=True, cwd=ROOT, timeout=60)
    assert out.returncode == 0, out.stderr
    p = json.loads(out.stdout)
    assert [a["type"] for a in p["actions"]] == ["turn"] and p["actions"][0]["angle_deg"] == -60


def test_solver_reports_the_optimum_it_found():
    from planning.tasks import facts as F
    from planning.tasks.robot import normalise_state
    from planning.tasks.solver import solve

    c = cmd(act("PutUp", use="left_limb"), act("Keep", duration_s=5), act("PutDown", use="left_limb"))
    _, actions = F.command_actions(c)
    st = normalise_state(None)
    facts = F.robot_facts() + F.state_facts(st) + F.command_facts(actions, F.Scene(st, None))
    sol = solve(facts, F.concerns(actions, st), 1)     # from a one-step horizon: it must grow
    assert sol.steps == 5 and len(sol.acts) == 5
    assert sol.cost[0] == 5 and sol.cost[1] == 2000 + 1500 + 5000 + 1500 + 2000
