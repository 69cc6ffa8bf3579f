"""What never becomes a command: Whisper's inventions on noise, prompt echoes, decoder loops."""
import pytest

from interaction.speech.engines import Hypothesis, Recognition
from interaction.speech.recognizer import choose_hypothesis, strip_hallucinations
from interaction.speech.settings import SpeechSettings


@pytest.mark.parametrize("raw", ["字幕由Amara.org社区提供", "谢谢观看", "铁铁铁铁铁铁铁", "夹钳夹钳夹钳夹钳",
                                 "4-1-3-2-5-1-4-1", "机器人指令：向前走"])
def test_inventions_are_removed(raw):
    text, removed = strip_hallucinations(raw)
    assert text == "" and removed


@pytest.mark.parametrize("raw", ["右转１右转１左转１右转１右转１右转１右转１右转１右转１", "放满到梅梅梅梅梅", "停留鞋鞋鞋鞋。"])
def test_what_a_decoder_loop_leaves_is_not_a_command(raw):
    # es_22 (切换到2+4步态 in espeak's voice) was heard as this loop; its residue 右转，右转，左转
    # parsed into three turns the operator never asked for.
    text, removed = strip_hallucinations(raw)
    assert text == "" and removed


def test_a_command_before_a_short_loop_is_kept():
    assert strip_hallucinations("向前走五米，然后停下铁铁铁铁") == ("向前走五米，然后停下", True)


def test_punctuation_alone_is_nothing():
    assert strip_hallucinations("。。。。。。")[0] == ""


@pytest.mark.parametrize("raw", ["停下。", "向前走五米，", "左转，右转", "今天天气怎么样？"])
def test_real_speech_is_kept(raw):
    text, removed = strip_hallucinations(raw)
    assert text and not removed


def test_rescoring_prefers_the_hypothesis_that_reads_as_a_command():
    rec = Recognition(text="收回规定。", language="zh", confidence=0.5, hypotheses=(
        Hypothesis("收回规定。", -0.57), Hypothesis("收回亏进。", -0.62), Hypothesis("收回规径", -0.78)))
    raw, heard, removed, fixed = choose_hypothesis(rec, SpeechSettings())
    assert raw == "收回亏进。" and fixed.text == "收回窥镜。"
    raw, heard, removed, fixed = choose_hypothesis(rec, SpeechSettings(correction=False))
    assert raw == heard == "收回规定。" and fixed is None


def test_a_measure_in_digits_reads_as_much_like_a_command_as_in_numerals():
    # zh_00's n-best list as Whisper base wrote it on one machine: the third hypothesis is
    # what was said, the second a homophone (走路 -> 走入) with a stray 迷.
    rec = Recognition(text="向前快速走误明。", language="zh", confidence=0.65, hypotheses=(
        Hypothesis("向前快速走误明。", -0.430), Hypothesis("向前快速走路迷。", -0.473),
        Hypothesis("向前快速走5米，", -0.492), Hypothesis("向前快速走5米１", -0.583)))
    raw, heard, removed, fixed = choose_hypothesis(rec, SpeechSettings())
    assert raw == "向前快速走5米，" and fixed.text.startswith("向前快速走5米")


def test_an_all_noise_n_best_list_gives_nothing():
    rec = Recognition(text="铁铁铁铁", language="zh", confidence=0.2,
                      hypotheses=(Hypothesis("铁铁铁铁", -0.3), Hypothesis("谢谢观看", -0.4)))
    raw, heard, removed, fixed = choose_hypothesis(rec, SpeechSettings())
    assert heard == "" and fixed.text == ""
