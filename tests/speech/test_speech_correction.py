"""Domain correction: homophones repaired against the command lexicon, correct text left alone."""
import json

import pytest

from interaction.speech import correct
from interaction.speech.correction import (LANGUAGE_LEXICON, Corrector, language_terms, normalise,
                                           split_syllable, syllables)


@pytest.mark.parametrize("heard,meant", [
    ("左轉，燃後向前走兩步", "左转，然后向前走两步"),       # traditional script and 然后 → 燃後
    ("向前快速走5迷", "向前快速走5米"),                  # 米 → 迷 after a number
    ("向前快速走物迷", "向前快速走五米"),                 # numeral and unit both misheard
    ("珍珠", "站住"),                                     # the Stop verb heard as "pearl"
    ("急身顺时真选转无度", "机身顺时针旋转五度"),
    ("抬起五号退", "抬起五号腿"),
    ("用三架三部太前进", "用三加三步态前进"),
    ("把那边的包裹快速放进防暴关", "把那边的包裹快速放进防爆罐"),
    ("向前走直到到达威士酒店", "向前走直到到达维视酒店"),   # a place from planning.world
    ("切换到耳加四步态", "切换到二加四步态"),             # gait names as spoken
    ("用三夹三步态前进", "用三加三步态前进"),
    ("排起左手，然后向前走一点", "抬起左手，然后向前走一点"),
    ("区那边", "去那边"),                                 # a clause opens with its verb
    ("然后虚那里", "然后去那里"),
    ("去a306房间哪易燃物", "去a306房间拿易燃物"),         # a verb stands before its object
])
def test_homophones_are_repaired(heard, meant):
    r = correct(heard)
    assert r.text == meant
    assert r.raw == heard


@pytest.mark.parametrize("said", ["躲到桌子后面", "藏到箱子后面", "绕到桌子后面去", "朝哪边走", "在走廊里巡逻"])
def test_words_the_language_stage_rewrites_are_kept_as_heard(said):
    """躲到桌子后面 became 过到桌子后面 and 朝哪边走 朝那边走: the words the preprocess rules read
    (the lexicon's ``rewritten``) are kept."""
    assert correct(said).text == said


@pytest.mark.parametrize("heard,meant", [
    ("检查A506房间有没有危险品", "检查a506房间有没有危险品"),
    ("检查506房间有没有危险品", "检查a506房间有没有危险品"),
    ("进入诶五零一房间", "进入a501房间"),
    ("去为三零六房间", "去a306房间"),
    # The letter A as Whisper base writes it before a room's number, wherever the number stands
    ("前进，然后进到新主楼为503", "前进，然后进到新主楼a503"),
    ("到雷三零七去", "到a307去"),
    ("走入没三零九", "走入a309"),
    ("慢速到达坊间为506", "慢速到达房间a506"),
    ("到三百零六房间去", "到a306房间去"),   # its number read as one number
    ("走三百米", "走三百米"),
    ("有没有306", "有没有306"),          # no letter before it
    ("走三零七米", "走三零七米"),
])
def test_room_codes_come_back_from_the_place_lexicon(heard, meant):
    assert correct(heard).text == meant


@pytest.mark.parametrize("heard,meant", [
    ("部队，是a307", "不对，是a307"),        # Whisper base on 不对，是a307
    ("部队。", "不对。"),
    ("向前走五米，部队，三米", "向前走五米，不对，三米"),
    ("停滞", "停止"),
    ("急需", "继续"),
    # a word inside a clause is not one said by itself
    ("跟着部队走", "跟着部队走"),
    ("部队是a307", "部队是a307"),
    ("不对，是a307", "不对，是a307"),
])
def test_a_clause_said_by_itself_is_the_word_it_sounds_like(heard, meant):
    """部队 is a common word the protection keeps, but a clause of its own that sounds like 不对
    is the correction word (``whole_clause_words``)."""
    r = correct(heard)
    assert r.text == meant
    if heard != meant:
        assert [c.category for c in r.corrections] == ["whole_clause"]


def test_each_replacement_is_reported():
    r = correct("燃後向前走物迷")
    assert [(c.heard, c.written, c.category) for c in r.corrections] == \
        [("燃后", "然后", "connectors"), ("物迷", "五米", "numbers")]
    assert r.corrections[0].to_json()["distance"] == 0.0


def test_every_example_instruction_is_left_as_written(manifest):
    for text in sorted({m["text"] for m in manifest}):
        assert correct(text).text == text, text


def test_ordinary_sentences_are_not_turned_into_commands(fixtures_dir):
    """Everyday Mandarin (fixtures/ordinary_sentences.txt) passes through untouched: the
    correction must not invent commands (他开车 → 打开车) or units (老师布置 → 老十步置)."""
    sentences = (fixtures_dir / "ordinary_sentences.txt").read_text(encoding="utf-8").split()
    changed = {t: correct(t).text for t in sentences if correct(t).text != t}
    assert changed == {}
    assert correct("").text == ""


def test_normalise_simplifies_and_tidies():
    assert normalise("轉身, 停下!") == "转身， 停下！"
    assert normalise("向前 走 ５ 米") == "向前走5米"
    assert normalise("请帮我向左转90°") == "请帮我向左转90度"     # the grammar's and the lexicon's unit
    # OpenCC keeps 著 (著名 is simplified too); after a verb it is the particle 着
    assert normalise("接著進到新主樓") == "接着进到新主楼" and normalise("沿著走廊") == "沿着走廊"
    assert normalise("著名的圖書館") == "著名的图书馆"


@pytest.mark.parametrize("heard,meant", [
    ("保持半分钟１检查这里有没有烟雾", "保持半分钟，检查这里有没有烟雾"),   # a pause
    ("右转２90度２最后后退一步。", "右转90度，最后后退一步。"),
    ("身体右转１20°", "身体右转20度"),            # before the number written in ASCII
    ("切断房间１A307里面的雨伞", "切断房间A307里面的雨伞"),
    ("放进防暴怪２", "放进防暴怪"),              # at the end
    ("走５米", "走5米"), ("２号腿", "2号腿"), ("向前走1２米", "向前走12米"),   # numbers stay
])
def test_a_lone_full_width_digit_is_the_pause_whisper_wrote_it_for(heard, meant):
    assert normalise(heard) == meant


def test_a_decimal_whose_point_was_dropped_gets_it_back():
    assert correct("加快到零三米每秒").text == "加快到零点三米每秒"
    assert correct("后退05米").text == "后退0.5米"
    assert correct("加快到0-3米每秒").text == "加快到0.3米每秒"
    # No operator asks for 0.5 m/s (the robot walks up to 0.2): 05米每秒 was 零点零五
    assert correct("减到05米每秒").text == "减到0.05米每秒"
    assert correct("提速到08米每秒").text == "提速到0.08米每秒"
    for text in ["走一百零五米", "走105米", "速度0.3米每秒", "后退零点五米", "走十米"]:
        assert correct(text).text == text


def test_syllable_split_folds_spellings():
    assert split_syllable("zhuang4") == split_syllable("zhuang4")
    s = split_syllable("wu3")
    assert (s.initial, s.final, s.tone) == ("", "u", 3)
    s = split_syllable("yan2")
    assert (s.initial, s.final) == ("", "ian")
    s = split_syllable("xue2")
    assert (s.initial, s.final) == ("x", "ve")
    assert split_syllable("") is None
    assert [x is None for x in syllables("a5米")] == [True, True, False]


def test_terms_come_from_the_language_lexicon():
    data = json.loads(LANGUAGE_LEXICON.read_text(encoding="utf-8"))
    terms = {w for w, _ in language_terms()}
    assert set(data["verbs"]["Stop"]["words"]) <= terms
    c = Corrector()
    assert "防爆罐" in c.terms and "维视酒店" in c.terms
    assert c.terms["五米"].category == "numbers"


def test_missing_language_lexicon_leaves_places_and_numbers(tmp_path):
    c = Corrector(lexicon_path=tmp_path / "absent.json")
    assert "站住" not in c.terms
    assert c.correct("向前走物迷").text == "向前走五米"


def test_coverage_counts_a_measure_in_digits_like_one_in_numerals():
    c = Corrector()
    assert c.coverage("5米") == c.coverage("五米") == c.coverage("10秒钟") == 1.0
    assert c.coverage("后退3.5米") == c.coverage("左转90度") == 1.0
    assert c.coverage("5") == 0.0  # a bare number is no measure


def test_a_number_needs_a_motion_before_it_and_a_numerals_word_stays_a_number():
    """我就不去了 is no 我九步去了 (a number heard wholly wrong comes after a motion: 前进就步 is
    前进九步), and 他九点走了 no 他酒店走了 (a word opening with a numeral may become another
    number, 后退三部 → 后退三步, not a place's word)."""
    for text in ("我就不去了", "他九点走了"):
        assert correct(text).text == text, text
    assert correct("前进就步").text == "前进九步" and correct("后退三部").text == "后退三步"
    assert correct("向前走就步,我就不去了").text == "向前走九步，我就不去了"     # a clause of its own
