"""Stage 1: normalisation, stop words, jieba with the project lexicon as user dictionary."""
from interaction.language.lexicon import default_lexicon
from interaction.language.preprocess import Preprocessor, normalise
from interaction.language.utterance import Utterance

PRE = Preprocessor(default_lexicon())


def test_normalise_full_width_case_control_and_punctuation():
    assert normalise("Ａ５０６房间\x00。") == "a506房间"
    assert normalise("  向前走！然后左转？ ") == "向前走,然后左转"


def test_stop_words_removed_and_recorded():
    u = PRE(Utterance("请帮我向左转90度吧"))
    assert u.clean == "向左转90度"
    assert u.stop_removed == ["请", "帮我", "吧"]


def test_no_word_across_a_removed_stop_word_or_pause():
    u = PRE(Utterance("往那里走一下进到东门"))
    assert 4 in u.breaks          # 走|进到, not 走进
    words = [w for w, _, _, _ in u.tokens]
    assert "进到" in words or "进" in words


def test_user_dictionary_keeps_lexicon_words_whole():
    words = [w for w, _, _, _ in PRE(Utterance("把窥镜慢慢伸进门缝")).tokens]
    assert "窥镜" in words and "伸进" in words and "门缝" in words
    words = [w for w, _, _, _ in PRE(Utterance("把新主楼a306房间里的危险品放进防爆罐")).tokens]
    assert "新主楼" in words and "防爆罐" in words and "危险品" in words


def test_a_typed_room_code_with_the_letter_o_for_a_zero():
    """去a3O6 asked which way (no room a3o6); two digits with it make it a room code, zoo1 stays."""
    assert normalise("去a3O6") == "去a306" and normalise("去a5o1然后左转") == "去a501然后左转"
    assert normalise("去zoo1") == "去zoo1" and normalise("foo") == "foo"
