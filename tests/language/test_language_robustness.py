"""Bad input gives a Command with ``error`` set, never an exception; parse is thread-safe."""
from concurrent.futures import ThreadPoolExecutor

import pytest

from interaction.language import ParseError, default_language, parse

BAD = ["", "   \t\n", "go forward five meters", "1234567890", "😀🤖👋", "\x00\x01\x1b[31m\x7f",
       "向前走" * 3334, "a" * 10000, "，。！？", "\ud800"]


@pytest.mark.parametrize("text", BAD, ids=range(len(BAD)))
def test_bad_input_sets_error(text):
    cmd = parse(text)
    assert cmd.error in ("empty", "no_action")
    assert cmd.actions == [] and cmd.needs == []
    assert cmd.text == text


def test_empty_vs_no_action():
    assert parse("").error == "empty"
    assert parse("  ").error == "empty"
    assert parse("今天天气怎么样").error == "no_action"
    assert parse("他去哪儿了").error == "no_action"


def test_parse_strict_raises_typed_error():
    with pytest.raises(ParseError):
        default_language().parse_strict("你好")


def test_thread_safe_results_equal_serial():
    texts = ["向前快速走5米", "把那边的包裹快速放进防爆罐", "去a306房间拿易燃物", "检查室内有没有火焰"] * 25
    serial = [parse(t).to_json() for t in texts]
    with ThreadPoolExecutor(max_workers=4) as ex:
        threaded = list(ex.map(lambda t: parse(t).to_json(), texts))
    assert threaded == serial
