"""The Tables 13–14 evaluation: its reference data, its images, its table."""
import numpy as np

from interaction.fusion import DEICTIC_DIRECTIONS, fuse
from interaction.fusion.evaluation import (TYPES, VOICE_DIR, ImageCase, evaluate, format_table, instructions,
                                           real_photos, voice_clips)


def test_ten_instructions_five_per_part_of_speech():
    items = instructions()
    assert len(items) == 10
    assert [i.pos for i in items].count("pronoun") == 5 and [i.pos for i in items].count("adjective") == 5
    for i in items:
        assert i.parsed.needs and i.parsed.deixis is not None
        # 那边的环境/情况 qualify no object (spec rule 7): the demonstrative stands for the place.
        assert i.parsed.deixis.pos == ("pronoun" if i.text[-2:] in ("环境", "情况") else i.pos)


def test_reference_parses_fuse_to_the_reference_answers():
    for ins in instructions():
        for posture in TYPES:
            got = fuse(ins.parsed, posture)
            assert got.to_json() == ins.expected(posture).to_json(), (ins.text, posture)
            assert got.needs == [] and got.deixis is not None


def test_real_photos_are_quarter_turned_raised_forefingers():
    left, right = real_photos("1Left")[:3], real_photos("1Right")[:3]
    assert len(real_photos("1Left")) >= 40
    for a, b in zip(left, right):
        assert a.source == b.source == "real"
        h, w, _ = a.rgb.shape
        assert (h, w) == (400, 300)                 # the 400x300 photos stand on their side
    assert {c.name.split(":")[1] for c in left} == {"rotcw"} and {c.name.split(":")[1] for c in right} == {"rotccw"}


def test_evaluation_on_real_photos_through_the_detector():
    items = instructions()
    left, right = real_photos("1Left", seed=1), real_photos("1Right", seed=1)
    images = [[left[2 * k], right[2 * k], left[2 * k + 1], right[2 * k + 1]] for k in range(len(items))]
    reference = {i.text: i.parsed for i in items}
    report = evaluate(parse=lambda text: reference[text], images=images)
    assert report["n"] == 40 and set(report["by_source"]) == {"real"}
    assert report["average"]["given"] == 1.0          # the slot rule, with the posture known
    assert report["average"]["posture"] >= 0.8
    # With a recognised posture the fused result is wrong exactly when the direction is.
    for row in report["rows"]:
        for f in row["failures"]:
            assert DEICTIC_DIRECTIONS.get(f["recognised"]) != DEICTIC_DIRECTIONS[f["label"]]
    table = format_table(report)
    assert table.count("\n") >= 13 and "average" in table and "剪断那边的电线" in table


def test_a_missed_posture_fails_only_the_recognised_column():
    ins = instructions()[0]
    blank = ImageCase("1Left", np.full((240, 320, 3), 127, np.uint8), "synthetic", "blank")
    report = evaluate(parse=lambda text: ins.parsed if text == ins.text else None,
                      detect=lambda rgb: [], images=[[blank]])
    row = report["rows"][0]
    assert (row["posture"], row["given"], row["recognised"]) == (0.0, 1.0, 0.0)
    assert row["failures"] == [{"image": "blank", "label": "1Left", "recognised": None}]


# ---- voice + posture (Table 13) ----------------------------------------------------------

def test_voice_clips_voice_the_ten_instructions_and_stay_small():
    clips = voice_clips()
    assert set(clips) == {i.text for i in instructions()}
    assert all(len(c) >= 1 and c[0].audio[:4] == b"RIFF" for c in clips.values())
    assert sum(p.stat().st_size for p in VOICE_DIR.iterdir()) <= 1_000_000


def test_voice_column_transcribes_parses_and_fuses_each_clip():
    from interaction.language import parse

    items = instructions()
    clips = voice_clips()
    go_there = clips["去那里"]
    # 快速去那边 is given the clip of 去那里: the transcript parses without the speed, so every pair fails.
    voice = {items[0].text: go_there, items[1].text: go_there}
    left, right = real_photos("1Left", seed=2), real_photos("1Right", seed=2)
    images = [[left[0], right[0]], [left[1], right[1]]]
    report = evaluate(parse=parse, images=images, voice=voice)
    wrong, right_row = report["rows"]
    assert wrong["voice"] == wrong["voice_given"] == 0.0 and wrong["voice_n"] == 2
    assert right_row["transcripts"][0]["text"].rstrip("。") == "去那里" and right_row["transcripts"][0]["parse_ok"]
    # A transcript that parses as the text does: voice + posture is exactly text + recognised posture.
    assert right_row["voice"] == right_row["recognised"] and right_row["voice_given"] == 1.0
    table = format_table(report)
    assert "voice+posture %" in table and "去那里" in table.splitlines()[3]


def test_voice_column_is_absent_without_voice_and_dashed_without_clips():
    ins = instructions()[0]
    blank = ImageCase("1Left", np.full((240, 320, 3), 127, np.uint8), "synthetic", "blank")
    plain = evaluate(parse=lambda text: ins.parsed, detect=lambda rgb: [], images=[[blank]])
    assert "voice" not in plain["rows"][0] and "voice+posture" not in format_table(plain)
    none = evaluate(parse=lambda text: ins.parsed, detect=lambda rgb: [], images=[[blank]], voice={})
    assert none["rows"][0]["voice"] is None and "—" in format_table(none)
