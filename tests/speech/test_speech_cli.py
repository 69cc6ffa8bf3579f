"""The command line: prepare, transcribe FILE…, understand --jsonl (paths on stdin, one Command line each)."""
import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _run(*args, stdin=""):
    return subprocess.run([sys.executable, "-m", "interaction.speech", *args], cwd=ROOT, input=stdin,
                          capture_output=True, text=True, timeout=300,
                          env={"PATH": "/usr/bin:/bin", "OMP_NUM_THREADS": "1", "HOME": "/tmp"})


def test_prepare_prints_the_model_folder():
    out = _run("prepare")
    assert out.returncode == 0, out.stderr
    path = Path(out.stdout.strip())
    assert (path / "model.bin").exists() and path.name == "whisper-base"


def test_transcribe_prints_one_transcript_per_file_and_reports_bad_ones(fixtures_dir, tmp_path):
    empty = tmp_path / "empty.wav"
    empty.write_bytes(b"")
    out = _run("transcribe", str(fixtures_dir / "zh_34.wav"), str(empty))
    lines = [json.loads(x) for x in out.stdout.splitlines()]
    assert out.returncode == 1  # one file failed
    assert lines[0]["file"].endswith("zh_34.wav") and lines[0]["text"].startswith("慢")
    assert {"raw", "t0", "t1", "language", "confidence"} <= set(lines[0])
    assert lines[1]["error"] == "empty"


def test_understand_jsonl_keeps_order_and_answers_every_line(fixtures_dir, manifest, tmp_path):
    pytest.importorskip("interaction.language")
    by_file = {m["file"]: m for m in manifest}
    bad = tmp_path / "bad.wav"
    bad.write_bytes(b"this is not a wav file at all" * 20)
    paths = [fixtures_dir / "zh_21.wav", bad, fixtures_dir / "zh_06.wav"]
    out = _run("understand", "--jsonl", stdin="\n".join(str(p) for p in paths) + "\n")
    lines = [json.loads(x) for x in out.stdout.splitlines()]
    assert len(lines) == 3, out.stderr
    assert lines[0]["actions"] == by_file["zh_21.wav"]["command"]["actions"]
    assert lines[0]["text"].startswith("停")
    assert lines[1]["actions"] == [] and lines[1]["speech_error"]["error"] == "unsupported_format"
    assert lines[2]["actions"] == by_file["zh_06.wav"]["command"]["actions"]
