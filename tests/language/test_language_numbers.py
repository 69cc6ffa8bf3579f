"""Spec rule 1 and 2: numerals, units, speeds, gaits and leg numbers."""
import pytest

from interaction.language.numbers import cn_int, find_quantities, parse_number


@pytest.mark.parametrize("text,value", [
    ("三", 3), ("十", 10), ("十五", 15), ("二十", 20), ("三十五", 35), ("一百", 100), ("两百", 200),
    ("一百零五", 105), ("一千二百", 1200), ("一零五", 105),
])
def test_chinese_integers(text, value):
    assert cn_int(text) == value


@pytest.mark.parametrize("text,value", [("零点五", 0.5), ("1.5", 1.5), ("半", 0.5), ("三点二", 3.2), ("7", 7)])
def test_numbers(text, value):
    assert parse_number(text) == pytest.approx(value)


@pytest.mark.parametrize("text,cls,value", [
    ("半米", "dis", {"m": 0.5}), ("一米半", "dis", {"m": 1.5}), ("三十厘米", "dis", {"m": 0.3}),
    ("五百毫米", "dis", {"m": 0.5}), ("两步", "dis", {"steps": 2}), ("零点五米", "dis", {"m": 0.5}),
    ("一米五", "dis", {"m": 1.5}), ("5米", "dis", {"m": 5}), ("半分钟", "t", 30), ("一分钟", "t", 60),
    ("十秒钟", "t", 10), ("一分半钟", "t", 90), ("九十度", "ang", 90), ("一圈", "ang", 360),
    ("每秒100毫米", "ve", {"mm_s": 100}), ("100毫米每秒", "ve", {"mm_s": 100}),
    ("0.1米每秒", "ve", {"mm_s": 100}), ("每秒10厘米", "ve", {"mm_s": 100}),
    ("5号腿", "use", "leg_5"), ("第三条腿", "use", "leg_3"),
    ("2+4步态", "fb", "2+4"), ("三加三步态", "fb", "3+3"), ("1加5", "fb", "1+5"),
])
def test_quantities(text, cls, value):
    qs = find_quantities(text)
    assert len(qs) == 1
    assert (qs[0].cls, qs[0].value) == (cls, value)
    assert (qs[0].start, qs[0].end) == (0, len(text))


def test_no_leg_seven_and_no_gait_step_confusion():
    assert find_quantities("7号腿") == []
    assert [q.cls for q in find_quantities("三加三步态走两步")] == ["fb", "dis"]
