"""The command line: fuse one pair, fuse JSON lines in order, replay a scripted session."""
import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SPEC = ROOT.parent / "shared" / "spec"
FUSION = [json.loads(line) for line in (SPEC / "fusion_examples.jsonl").read_text(encoding="utf-8").splitlines()
          if line.strip()]


def run(*args, stdin="", rc=0):
    env = dict(os.environ, OMP_NUM_THREADS="1")
    out = subprocess.run([sys.executable, "-m", "interaction.fusion", *args], input=stdin, capture_output=True,
                         text=True, cwd=ROOT, env=env, timeout=120)
    assert out.returncode == rc, out.stderr
    assert "Traceback" not in out.stderr, out.stderr
    return out.stdout


def test_fuse_one_pair_prints_the_fused_command():
    got = json.loads(run("fuse", "--text", "剪断那边的电线", "--posture", "1Right"))
    assert got == FUSION[1]["expected"]


def test_fuse_jsonl_answers_each_line_in_order():
    stdin = "".join(json.dumps({"text": c["text"], "posture": c["posture"]}, ensure_ascii=False) + "\n"
                    for c in FUSION)
    stdin += json.dumps({"text": "向前快速走5米", "posture": None}) + "\n"
    lines = run("fuse", "--jsonl", stdin=stdin).splitlines()
    assert len(lines) == len(FUSION) + 1
    for line, case in zip(lines, FUSION):
        assert json.loads(line) == case["expected"], case["text"]
    assert json.loads(lines[-1])["actions"][0]["direction"] == "forward"


def test_fuse_an_order_on_a_condition_gives_its_check_and_what_waits():
    """如果那边有人就停下 + 1Left: the look to the left for 人 under the words said, and what waits on it
    (it printed the Stop alone, as though the robot would stop at once)."""
    got = json.loads(run("fuse", "--text", "如果那边有人就停下", "--posture", "1Left"))
    assert [(a["verb"], a["direction"], a["object"]["name"]) for a in got["actions"]] == [("Observe", "left", "人")]
    assert got["text"] == "如果那边有人就停下" and got["needs"] == []
    assert got["condition"] == {"thing": "人", "then": "停下", "absent": False, "otherwise": ""}


def test_session_replay_prints_one_event_per_line():
    script = [{"now": 1.0, "posture": "Spread"}, {"now": 2.0, "posture": "OK"},
              {"now": 3.0, "posture": "Four"}, {"now": 4.0, "text": "去那边"}, {"now": 20.0, "tick": True}]
    stdin = "".join(json.dumps(s, ensure_ascii=False) + "\n" for s in script)
    events = [json.loads(line) for line in run("session", "--mode", "posture", stdin=stdin).splitlines()]
    assert [e["kind"] for e in events] == ["confirm_request", "dispatch", "mode", "ask", "rejected"]
    assert events[1]["command"]["actions"][0]["verb"] == "Loosen"
    assert events[2]["mode"] == "speech" and events[3]["text"] == "请说出目标方向（如：左边、右边）"
    assert "超时" in events[4]["text"] and events[4]["source"] == "timeout"


def lines_of(text, *rows):
    return text + "".join((r if isinstance(r, str) else json.dumps(r, ensure_ascii=False)) + "\n" for r in rows)


def test_fuse_jsonl_reports_each_bad_line_and_goes_on():
    stdin = lines_of("", "[1,2]", "{oops", {"text": 5}, {"text": "去那边", "posture": 3},
                     {"text": "去那边", "posture": "1Left"})
    out = [json.loads(line) for line in run("fuse", "--jsonl", stdin=stdin).splitlines()]
    assert len(out) == 5
    assert [o.get("line") for o in out[:4]] == [1, 2, 3, 4] and all("error" in o for o in out[:4])
    assert "object" in out[0]["error"] and "JSON" in out[1]["error"]
    assert out[4]["actions"][0]["direction"] == "left" and "warning" not in out[4]


def test_fuse_warns_about_unknown_and_non_deictic_postures():
    got = json.loads(run("fuse", "--text", "去那边", "--posture", "Banana"))
    assert got["warning"] == "Banana is not a posture" and got["needs"] == ["direction"]
    got = json.loads(run("fuse", "--text", "去那边", "--posture", "1Up"))
    assert got["warning"] == "1Up is not deictic" and got["actions"][0]["direction"] is None
    stdin = lines_of("", {"text": "去那边", "posture": "Fist"})
    assert json.loads(run("fuse", "--jsonl", stdin=stdin))["warning"] == "Fist is not deictic"


def test_fuse_rejects_unusable_arguments_with_a_non_zero_exit():
    run("fuse", rc=1)                                           # no --text, no --jsonl
    run("fuse", "--text", "去那边", "--image", "/nonexistent/hand.jpg", rc=1)


def test_session_replay_reports_bad_lines_and_goes_on():
    stdin = lines_of("", "{oops", {"mode": "telepathy"}, [1], {"now": "soon"}, {"posture": "Banana"},
                     {"nothing": True}, {"now": 1.0, "posture": "Four"})
    out = [json.loads(line) for line in run("session", "--mode", "posture", stdin=stdin).splitlines()]
    assert [o.get("line") for o in out[:6]] == [1, 2, 3, 4, 5, 6] and all("error" in o for o in out[:6])
    assert "telepathy" in out[1]["error"] and out[4]["error"] == "Banana is not a posture"
    assert out[6]["kind"] == "mode" and out[6]["mode"] == "speech"
