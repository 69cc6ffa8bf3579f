"""The constrained second pass: its grammar, its torch decoder against CTranslate2, and real
espeak-ng clips through it (Whisper base, the committed fixtures)."""
import math
from dataclasses import replace

import numpy as np
import pytest

from interaction.speech import SpeechSettings, transcribe
from interaction.speech.engines import get_recognizer
from interaction.speech.evaluate import frame


@pytest.fixture(scope="module")
def search():
    from interaction.speech.constrained import command_search

    return command_search(get_recognizer(SpeechSettings.from_env()))


def test_grammar_generalises_beyond_the_sampled_sentences():
    from interaction.speech.grammar import grammar

    g = grammar()
    # Numbers, places, objects and directions in combinations the generator need not have drawn.
    for text in ["向前走十七米", "往西南方向快速移动3米", "进入a309房间", "用夹钳夹住铁丝",
                 "检查a304房间有没有烟雾", "左转，然后后退两步", "请向右转45度", "抬起第三条腿"]:
        assert g.accepts(text), text
    for text in ["明天会下雨吗", "我想喝一杯咖啡", "向前", ""]:
        assert not g.accepts(text), text


def test_torch_decoder_matches_ctranslate2(search, fixture_audio):
    import torch

    m = search.model
    x = fixture_audio("es_06.wav")
    encoded = search.encode(x)
    text = search.tok.encode("抬起左手") + [search.eot]
    ref = m.model.align(m.encode(_features(m, x)), search.start, [text[:-1]], x.size // 160)[0].text_token_probs
    base = search.base_decoder     # the adapter's updates are not in CTranslate2's copy
    lp, _ = base.step(torch.tensor([search.start + text[:-1]]), base.empty_state(), base.memory(encoded))
    ours = [math.exp(lp[0, len(search.start) - 1 + i, t].item()) for i, t in enumerate(text[:-1])]
    # CTranslate2 runs int8, the torch decoder float32: close, not equal.
    assert np.allclose(ours, ref[:len(ours)], atol=0.06)


def _features(m, x):
    from faster_whisper.audio import pad_or_trim

    return pad_or_trim(m.feature_extractor(x)[..., :3000])


def test_search_stays_inside_the_language_and_prefers_what_was_said(search, fixture_audio):
    from interaction.speech.grammar import grammar

    cands = search.search(search.encode(fixture_audio("es_05.wav")), beam=16)
    assert cands and all(grammar().accepts(c.text) for c in cands)
    assert cands == sorted(cands, key=lambda c: -c.score)
    assert "5号腿" in cands[0].text or "五号腿" in cands[0].text


@pytest.mark.parametrize("name", ["es_05.wav", "es_36.wav"])
def test_robotic_commands_are_recognised_by_the_second_pass(name, manifest, fixtures_dir):
    from interaction.language import parse

    item = {m["file"]: m for m in manifest}[name]
    tr = transcribe((fixtures_dir / name).read_bytes())
    assert frame(parse(tr.text).to_json()) == frame(item["command"])
    if "constrained" in tr.warnings:
        assert tr.raw != tr.text or tr.raw == ""


@pytest.mark.parametrize("name", ["es_37.wav", "zh_37.wav"])
def test_off_domain_speech_is_not_forced_into_a_command(name, manifest, fixtures_dir):
    from interaction.speech import understand

    item = {m["file"]: m for m in manifest}[name]
    assert not item["command"]["actions"]          # 今天天气怎么样: talk, not an instruction
    tr, command = understand((fixtures_dir / name).read_bytes())
    assert not command.actions
    assert "constrained" not in tr.warnings


def test_the_second_pass_can_be_switched_off(fixtures_dir, monkeypatch):
    monkeypatch.setenv("HEX_ASR_CONSTRAINED", "0")
    s = SpeechSettings.from_env()
    assert s.constrained is False
    tr = transcribe((fixtures_dir / "es_05.wav").read_bytes(), settings=s)
    assert "constrained" not in tr.warnings
    on = replace(s, constrained=True)
    assert on.constrained and SpeechSettings().constrained


def test_prompt_echoes_are_recognised_as_such():
    from interaction.speech.recognizer import prompt_echo, usable_command

    # The prompt (data/asr.json) is 机器人指令：检查前方，然后向后退三米，右转，举起右手，停止。
    for text in ["检查前方，右转", "检查右转右转", "机器人指令：检查前方，", "右转"]:
        assert prompt_echo(text), text
    for text in ["去图书馆", "停下", "抬起5号腿", ""]:
        assert not prompt_echo(text), text
    assert not usable_command("检查前方，右转")         # parses, but is what Whisper writes on unreadable sound
    assert usable_command("去图书馆") and not usable_command("今天天气怎么样")


def test_a_command_naming_what_nobody_knows_is_in_doubt():
    from interaction.speech.recognizer import unknown_names

    # 切换到二加四步态 as Whisper base wrote it: a walk to 血 in gait 2+4
    assert unknown_names("血混到二加四步态") == ["血"]
    assert unknown_names("放开家增，然后检查新主楼的楼梯是否有易燃物") == ["家增"]
    for text in ["去新主楼的电梯", "把新主楼a306房间里的危险品放进防爆罐", "剪断那边的电线",
                 "向前走直到到达维视酒店", "从柜子里面拿出瓷碗", "左转，然后向前走两步", ""]:
        assert unknown_names(text) == [], text


def test_grammar_reads_three_clauses_openers_and_any_number_to_a_hundred():
    from interaction.speech.grammar import grammar

    g = grammar()
    for text in ["先前进两米再右转九十度最后后退一步", "机器人，左转", "左转，后退两步，右转",
                 "维持二十八秒", "向前走一百零五米", "向前走73米"]:
        assert g.accepts(text), text
    (a,) = g.analyse("先前进两米再右转九十度最后后退一步", limit=1)
    assert a.polite == "先" and a.joiners == ("再", "最后") and len(a.clauses) == 3
    assert a.text == "先前进两米再右转九十度最后后退一步"
    assert ("<NUM>", "九十") in a.clauses[1]
    # Four clauses are beyond the language; so is talk.
    assert not g.accepts("左转，后退两步，右转，前进三米")
    assert not g.analyse("我想喝一杯咖啡")


def test_a_leg_is_one_of_six():
    from interaction.speech.grammar import grammar

    g = grammar()
    for text in ["抬起5号腿", "抬起五号腿", "放下第六条腿", "抬起1号腿，然后放下"]:
        assert g.accepts(text), text
    for text in ["抬起83号腿", "抬起7号腿", "放下第十条腿"]:
        assert not g.accepts(text), text


def test_demonstratives_and_small_amounts_stand_wherever_one_was_drawn():
    from interaction.speech.grammar import build, grammar

    g, narrow = grammar(), build(generalise=False)
    # objects qualified by a demonstrative, a place pointed at, a small amount: each drawn by
    # the generator with some verbs, so the slots carry them to the others
    for text in ["剪断那边的电线", "拿起那个箱子", "向前走一点", "往那边走三米", "前进一些"]:
        assert g.accepts(text), text
    assert not narrow.accepts("剪断那边的电线") and not narrow.accepts("向前走一点")
    assert set(g.slots["<DEM>"]) == {"那个", "这个", "那根", "那边的", "那里的", "这边的"}
    for text in ["那个", "今天天气怎么样", "我想喝一杯咖啡", "剪断那边的"]:
        assert not g.accepts(text), text


def test_a_transcript_a_homophone_off_snaps_to_the_sentence_it_sounds_like():
    from interaction.speech.correction import corrector
    from interaction.speech.grammar import grammar
    from interaction.speech.recognizer import snap_to_grammar

    g, d = grammar(), corrector().distance
    # a tone apart (qu3 / qu4), two of them (bei4 guang4 / bei3 guang3), a clause joined by 。
    assert g.nearest("取新主楼的电梯", d) == (0.1, "去新主楼的电梯")
    cost, sentence = g.nearest("走出被逛场，把电路板放在桌子上", d)
    assert sentence == "走出北广场，把电路板放在桌子上" and cost == pytest.approx(0.2)
    assert g.nearest("从防爆罐里掏出水杯。接着观察有没有可以物品", d)[1] == "从防爆罐里掏出水杯，接着观察有没有可疑物品"
    assert g.nearest("左转，然后向前走两步", d) == (0.0, "左转，然后向前走两步")
    # talk, and a command a whole syllable or more away, stay as they are
    for text in ["今天天气怎么样", "我想喝一杯咖啡", "离开闺女士2", ""]:
        assert g.nearest(text, d) is None, text
    assert g.nearest("剪开夹钳", d) is None                    # jian3 / zhang1: another word
    # in the recogniser: the corrected text or the one Whisper wrote, whichever is nearer
    assert snap_to_grammar("走出被广场，把电木板放在桌子上", "走出被逛场,把电路板放在桌子上。", 0.5) == \
        (pytest.approx(0.2), "走出北广场，把电路板放在桌子上")
    assert snap_to_grammar("去图书馆", "去图书馆", 0.5) is None  # already a sentence of the language


def test_junk_free_text_does_not_hide_the_grammar_candidate(fixture_audio):
    from interaction.speech.grammar import grammar
    from interaction.speech.recognizer import constrained_config, constrained_pass

    s = SpeechSettings.from_env()
    engine = get_recognizer(s)
    rec = engine.recognize(fixture_audio("es_05.wav"), n_best=5, settings=s)
    junk = "采钩地遘遭追努拍照秘"
    cand, junk_score = constrained_pass(rec, s, junk, free_usable=False)
    assert junk_score is not None
    assert cand is not None and cand.text != junk and grammar().accepts(cand.text)
    # A free transcript that is a command keeps competing: it wins unless a grammar candidate
    # beats it on what the configuration compares (the calibrated score, or with the adapter the
    # audio's support alone).
    same, score = constrained_pass(rec, s, cand.text, free_usable=True)
    assert same is None or same.text != cand.text
    if not constrained_config(s.adapter_file() is not None).get("compete") == "audio":
        assert same is None or same.score > score


def test_the_adapted_search_writes_numbers_as_they_are_spoken(search):
    from interaction.speech.grammar import numbers

    spoken = numbers("spoken")
    assert not any(c.isdigit() for w in spoken for c in w)
    assert {"一百五十", "九十", "零点零八", "两"} <= set(spoken)
    assert len(spoken) * 2 - 1 == len(numbers())          # each value once, 两 has no digit form
    if search.decoder.adapter is not None:
        assert search.grammar.slots["<NUM>"] == spoken
