"""Every worked Command of shared/spec (examples.jsonl, fusion_examples.jsonl) plans in the
default world, or is refused for the reason the spec implies."""
import json
import subprocess
import sys
from pathlib import Path

import pytest
from helpers_tasks import act, cmd, obj

from planning.tasks import PlanningError, plan

ROOT = Path(__file__).resolve().parents[2]
SPEC = ROOT.parent / "shared" / "spec"
# what the spec itself leaves unplannable: unfilled slots, no instruction, a lone walking leg
EXPECTED_REASONS = {"needs", "no_action", "leg_not_liftable"}


def examples():
    if not SPEC.exists():
        pytest.skip("shared/spec not found")
    rows = [json.loads(line) for line in (SPEC / "examples.jsonl").read_text().splitlines() if line]
    rows += [json.loads(line)["expected"] for line in
             (SPEC / "fusion_examples.jsonl").read_text().splitlines() if line]
    return rows


def test_every_spec_example_plans_or_is_refused_with_a_reason():
    planned = 0
    for c in examples():
        try:
            p = plan(c).to_json()
        except PlanningError as e:
            assert e.reason in EXPECTED_REASONS, (c["text"], e.detail)
            continue
        planned += 1
        assert p["text"]
        assert all(a["source"] < len(c["actions"]) for a in p["actions"])
    assert planned >= 35


def test_fused_cut_of_the_wire_pointed_at():
    fused = next(c for c in examples() if c["text"] == "剪断那边的电线" and not c["needs"])
    p = plan(fused).to_json()
    ks = [a["type"] for a in p["actions"]]
    assert ks[0] == "follow_path" and ks[-1] == "tool" and p["actions"][-1]["op"] == "close"


def test_a_word_names_the_objects_it_is_part_of():
    p = plan(cmd(act("Clamp", use="clamp", object=obj("包裹")))).to_json()
    assert p["actions"][-1]["op"] == "close"


def test_cli_reports_a_planning_error_as_json():
    req = {"command": cmd(act("Move", direction="forward", speed={"mm_s": 500})), "state": None}
    out = subprocess.run([sys.executable, "-m", "planning.tasks", "plan"], input=json.dumps(req),
                         capture_output=True, text=True, cwd=ROOT, timeout=60)
    assert out.returncode == 2
    err = json.loads(out.stdout)
    assert err["reason"] == "speed_over_limit" and err["source"] == 0
