"""``python -m interaction.language parse`` (one text, and --jsonl in order) and ``eval``."""
import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def run(args, stdin=None):
    return subprocess.run([sys.executable, "-m", "interaction.language", *args], input=stdin, cwd=ROOT,
                          capture_output=True, text=True, timeout=120, check=True)


def test_parse_prints_command_json():
    out = run(["parse", "向前快速走5米"]).stdout
    cmd = json.loads(out.splitlines()[0])
    assert cmd["actions"][0]["distance"] == {"m": 5}


def test_parse_jsonl_one_line_each_in_order():
    texts = ["停下", "", "左转，然后向前走两步", "hello", "剪断那边的电线"]
    out = run(["parse", "--jsonl"], stdin="\n".join(texts) + "\n").stdout.splitlines()
    assert [json.loads(line)["text"] for line in out] == texts
    assert json.loads(out[1])["error"] == "empty"
