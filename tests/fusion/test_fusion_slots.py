"""The task slot rule (spec/commands.md "Hand postures and fusion") on parsed Commands.

Input Commands come from spec/examples.jsonl (the parsed forms of the fusion
texts); the two fusion texts that file lacks are written out, by spec rule 9,
in data/parsed_inputs.jsonl beside this file.
"""
import json
from dataclasses import dataclass
from pathlib import Path

import pytest

from interaction.command import Action, Command, Deixis, Entity, Place
from interaction.fusion import DEICTIC_DIRECTIONS, answer, fuse, posture_direction

SPEC = Path(__file__).resolve().parents[2].parent / "shared" / "spec"


def _lines(path):
    return [json.loads(line) for line in Path(path).read_text(encoding="utf-8").splitlines() if line.strip()]


PARSED = {d["text"]: d for d in _lines(SPEC / "examples.jsonl")}
PARSED.update({d["text"]: d for d in _lines(Path(__file__).with_name("data") / "parsed_inputs.jsonl")})
FUSION = _lines(SPEC / "fusion_examples.jsonl")


def parsed(text):
    return Command.from_json(PARSED[text])


@pytest.mark.parametrize("case", FUSION, ids=[c["text"] for c in FUSION])
def test_every_fusion_example_field_by_field(case):
    fused = fuse(parsed(case["text"]), case["posture"]).to_json()
    expected = case["expected"]
    assert fused.keys() == expected.keys()
    for key in expected:
        assert fused[key] == expected[key], key


def test_deictic_map_is_the_operators_direction():
    assert DEICTIC_DIRECTIONS == {"1Left": "left", "PalmLeft": "left", "1Right": "right", "PalmRight": "right"}
    assert posture_direction("1Up") is None
    assert posture_direction(None) is None


def test_pronoun_fills_only_the_first_action():
    fused = fuse(parsed("去那里，然后剪断电线"), "1Right")
    assert [a.direction for a in fused.actions] == ["right", None]
    assert fused.actions[1].object.dir is None
    assert fused.needs == [] and fused.deixis.pos == "pronoun"


def test_adjective_fills_the_qualified_object_not_the_direction():
    fused = fuse(parsed("剪断那边的电线"), "PalmLeft")
    assert fused.actions[0].object.dir == "left"
    assert fused.actions[0].direction is None
    assert fused.needs == []


def test_adjective_fills_target_dir_and_keeps_other_slots():
    fused = fuse(parsed("把窥镜慢慢伸进那边的门缝"), "1Left")
    a = fused.actions[0]
    assert a.target.dir == "left" and a.use == "speculum" and a.speed == {"level": "slow"}
    assert a.object is None and a.direction is None


def test_adjective_finds_the_noun_written_after_the_demonstrative():
    # Two actions with objects: the demonstrative stands before 电线, the second noun.
    cmd = Command(text="拿起包裹然后剪断那边的电线",
                  actions=[Action("PickUp", object=Entity("包裹")), Action("Cut", object=Entity("电线"))],
                  deixis=Deixis("那边", "adjective"), needs=["object.dir"])
    fused = fuse(cmd, "1Right")
    assert fused.actions[0].object.dir is None
    assert fused.actions[1].object.dir == "right"


def test_adjective_direction_follows_the_noun_into_ellipsis_copies():
    cmd = Command(text="夹住那根电线然后剪断",
                  actions=[Action("Clamp", object=Entity("电线")), Action("Cut", object=Entity("电线"))],
                  deixis=Deixis("那根", "adjective"), needs=["object.dir"])
    fused = fuse(cmd, "PalmRight")
    assert [a.object.dir for a in fused.actions] == ["right", "right"]


def test_adjective_on_a_place_in_a_room_code():
    cmd = Command(text="去那边的A506房间",
                  actions=[Action("Move", target=Place("a506", "indoor", "to"))],
                  deixis=Deixis("那边", "adjective"), needs=["target.dir"])
    assert fuse(cmd, "1Left").actions[0].target.dir == "left"


@pytest.mark.parametrize("text, posture, direction", [
    ("往那边前进五米", "1Right", "right"), ("向那个方向前进", "PalmLeft", "left"), ("朝那边前进", "1Left", "left")])
def test_advancing_toward_a_pointing_goes_the_way_pointed(text, posture, direction):
    """往那边前进 + 1Right: 前进 says forward only when nothing else says the way; after 向/往/朝 a
    demonstrative is the way, asked of the posture (it walked ahead, the pointing ignored)."""
    from interaction.language import parse

    said = parse(text)
    assert said.needs == ["direction"] and said.actions[0].direction is None
    fused = fuse(said, posture)
    assert fused.needs == [] and fused.actions[0].direction == direction


@pytest.mark.parametrize("text, posture, want", [
    ("往我指的方向走", "1Left", ("Move", "left", None)), ("去我指的地方", "PalmRight", ("Move", "right", None)),
    ("按照我手指的方向走", "1Right", ("Move", "right", None)), ("转向我指的方向", "1Left", ("Turn", "left", None)),
    ("剪断我指的那根电线", "1Right", ("Cut", None, "right"))])
def test_what_i_point_at_is_the_pointing(text, posture, want):
    """往我指的方向走, 去我指的地方, 剪断我指的那根电线: the combined mode's plainest words were no
    action (我指的 is 那个, pronoun or adjective as it stands)."""
    from interaction.language import parse

    fused = fuse(parse(text), posture)
    (a,) = fused.actions
    assert fused.needs == [] and (a.verb, a.direction, a.object and a.object.dir) == want


def test_going_to_the_thing_pointed_at_goes_to_that_one():
    """去拿那个包裹 + 1Right: the pointing qualifies the parcel, and the walk to it before the
    pick-up goes to that same parcel; 去那里检查有没有危险品 keeps its Move for the pointing."""
    from interaction.language import parse

    fused = fuse(parse("去拿那个包裹"), "1Right")
    assert [(a.verb, (a.target or a.object).name, (a.target or a.object).dir) for a in fused.actions] == [
        ("Move", "包裹", "right"), ("PickUp", "包裹", "right")]
    said = parse("去那里检查有没有危险品")
    assert said.needs == ["direction"] and said.actions[0].target is None
    assert fuse(said, "1Left").actions[0].direction == "left"


def test_no_demonstrative_posture_changes_nothing():
    for text in ("向前快速走5米", "把窥镜慢慢伸进门缝", "剪断那边的电线"):
        cmd = parsed(text)
        if cmd.deixis is not None:
            cmd.deixis = None
        assert fuse(cmd, "1Left").to_json() == cmd.to_json()


def test_nothing_needed_posture_changes_nothing():
    cmd = parsed("去那边")
    cmd.actions[0].direction = "forward"
    cmd.needs = []
    assert fuse(cmd, "1Right").to_json() == cmd.to_json()


def test_non_deictic_or_missing_posture_changes_nothing():
    cmd = parsed("去那边")
    for posture in (None, "1Up", "Stop", "OK", "Fist", "nonsense"):
        assert fuse(cmd, posture).to_json() == cmd.to_json()


def test_errors_and_empty_commands_pass_through():
    for text in ("今天天气怎么样", ""):
        cmd = parsed(text)
        assert fuse(cmd, "1Left").to_json() == cmd.to_json()


def test_fuse_never_edits_its_input():
    cmd = parsed("剪断那边的电线")
    before = cmd.to_json()
    fuse(cmd, "1Right")
    assert cmd.to_json() == before


def test_other_needs_stay_when_direction_is_filled():
    cmd = Command(text="去那边拿", actions=[Action("Move"), Action("PickUp")],
                  deixis=Deixis("那边", "pronoun"), needs=["direction", "object"])
    fused = fuse(cmd, "1Left")
    assert fused.actions[0].direction == "left"
    assert fused.needs == ["object"]


@dataclass
class _Detection:
    posture: str
    score: float = 0.9


def test_fuse_takes_a_detection_object_or_its_json():
    cmd = parsed("去那边")
    assert fuse(cmd, _Detection("PalmRight")).actions[0].direction == "right"
    assert fuse(cmd, {"posture": "1Left", "score": 0.7}).actions[0].direction == "left"


def test_answer_fills_a_direction_without_demonstrative():
    turn = Command(text="转", actions=[Action("Turn")], needs=["direction"])
    assert fuse(turn, "1Left").needs == ["direction"]          # the window rule: no demonstrative
    answered = answer(turn, "1Left")                          # the dialogue: asked, then pointed
    assert answered.actions[0].direction == "left" and answered.needs == []


def test_answer_gives_a_sideways_walk_its_side():
    """横着走两米 needs a side and no posture guesses it (no demonstrative); answered 1Right (or 右边)
    it walks 2 m to the operator's right."""
    from interaction.language import parse

    walk = parse("横着走两米")
    assert walk.needs == ["direction"] and fuse(walk, "1Right").needs == ["direction"]
    for got in (answer(walk, "1Right"), answer(walk, direction="right")):
        assert (got.actions[0].direction, got.actions[0].distance, got.needs) == ("right", {"m": 2}, [])


def test_answer_follows_the_part_of_speech_rule_with_a_demonstrative():
    assert answer(parsed("剪断那边的电线"), "1Right").to_json() == FUSION[1]["expected"]


# ---- a pronoun among several actions: the action of its own clause --------------------

def _real(text):
    from interaction.language import parse
    return parse(text)


def test_pronoun_in_the_second_clause_fills_the_second_move():
    cmd = _real("向前走2米，然后去那边")
    assert [a.direction for a in cmd.actions] == ["forward", None] and cmd.needs == ["direction"]
    fused = fuse(cmd, "1Left")
    assert [a.direction for a in fused.actions] == ["forward", "left"]
    assert fused.actions[0].distance == {"m": 2} and fused.needs == []


def test_pronoun_after_a_cut_goes_on_the_move_not_the_cut():
    for text in ("剪断电线，然后去那边", "剪断电线然后去那边"):
        fused = fuse(_real(text), "1Left")
        assert [(a.verb, a.direction) for a in fused.actions] == [("Cut", None), ("Move", "left")], text
        assert fused.needs == []


def test_pronoun_in_the_first_clause_still_fills_the_first_action():
    fused = fuse(_real("去那里，然后剪断电线"), "PalmLeft")
    assert [(a.verb, a.direction) for a in fused.actions] == [("Move", "left"), ("Cut", None)]


def test_pronoun_with_clauses_not_lining_up_takes_the_first_verb_that_can_point():
    # Two verbs in one clause: the text cannot say; 拿 points nowhere, 去 can.
    cmd = Command(text="拿起包裹去那边", actions=[Action("PickUp", object=Entity("包裹")), Action("Move")],
                  deixis=Deixis("那边", "pronoun"), needs=["direction"])
    fused = fuse(cmd, "1Right")
    assert [a.direction for a in fused.actions] == [None, "right"] and fused.needs == []


def test_an_answer_fills_the_pronouns_own_action():
    answered = answer(_real("剪断电线，然后去那边"), direction="left")
    assert [a.direction for a in answered.actions] == [None, "left"] and answered.needs == []
