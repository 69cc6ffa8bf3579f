"""Generalisation: frame accuracy on the hand-written held-out set (worded unlike the corpus)."""
import json
from pathlib import Path

import jsonschema

from interaction.language import default_language
from interaction.language.__main__ import main
from interaction.language.evaluate import frame_scores, heldout_report, read_heldout

SCHEMA = Path("/work/shared/spec/commands.schema.json")
ROUNDS = ("round1", "round2", "round3", "round4", "round5", "round6", "round7", "round8", "round9", "round10", "round11")


def _recs(held):
    return [{"text": r["text"], "command": r["command"]} for r in held]


def test_heldout_gold_is_valid_commands():
    held = read_heldout()
    assert len(held) >= 150
    assert {r["part"] for r in held} == set(ROUNDS)
    verbs = {a["verb"] for r in held for a in r["command"]["actions"]}
    assert len(verbs) == 24
    schema = json.loads(SCHEMA.read_text(encoding="utf-8"))
    for r in held:
        assert r["command"]["text"] == r["text"]
        jsonschema.validate(r["command"], schema)


def test_heldout_frame_accuracy_stays_high():
    held = read_heldout()
    fs = frame_scores(default_language(), _recs(held))
    # 1.000 when this test was written; each round was written before the parser saw it and
    # scored 0.913 / 0.953 / 0.967 / 0.986 / 0.82 then (each after the earlier rounds' fixes;
    # round 5 holds 11 probe sentences, 7 of them wrong at first, and 34 new ones, 33 right;
    # rounds 6-9 keep 44 sentences of four probes (47, 39, 26 and 28 sentences) that found 5, 6,
    # 2 and 3 more failure classes: verbless orders, spelled-out room digits, 在那里 anaphora, ...;
    # rounds 10 and 11, written blind after all of that, scored 0.984 (60/61) and 1.000 (46/46)).
    assert fs["frame_accuracy"] >= 0.97, heldout_report(show_errors=True)
    for part in ROUNDS:
        sub = _recs([r for r in held if r["part"] == part])
        assert frame_scores(default_language(), sub)["frame_accuracy"] >= 0.95, part


def test_eval_cli_prints_heldout_next_to_test(capsys):
    assert main(["eval", "--heldout"]) == 0
    out = capsys.readouterr().out
    assert "corpus test split" in out and "held-out (all)" in out
