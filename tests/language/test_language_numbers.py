"""Spec rule 1 and 2: numerals, units, speeds, gaits and leg numbers."""
import pytest

from interaction.language.numbers import cn_int, find_quantities, parse_measure, parse_number


@pytest.mark.parametrize("text,value", [
    ("三", 3), ("十", 10), ("十五", 15), ("二十", 20), ("三十五", 35), ("一百", 100), ("两百", 200),
    ("一百零五", 105), ("一千二百", 1200), ("一零五", 105),
    # a digit right after 百/千/万 is in the next place down, as said: 一百五 is 150, not 105
    ("一百五", 150), ("一千二", 1200), ("三万五", 35000), ("一千二百五", 1250), ("一千零二", 1002),
    ("一万零五", 10005), ("一百二十五", 125),
])
def test_chinese_integers(text, value):
    assert cn_int(text) == value


@pytest.mark.parametrize("text,value", [("零点五", 0.5), ("1.5", 1.5), ("半", 0.5), ("三点二", 3.2), ("7", 7)])
def test_numbers(text, value):
    assert parse_number(text) == pytest.approx(value)


@pytest.mark.parametrize("text,cls,value", [
    ("半米", "dis", {"m": 0.5}), ("一米半", "dis", {"m": 1.5}), ("三十厘米", "dis", {"m": 0.3}),
    ("五百毫米", "dis", {"m": 0.5}), ("两步", "dis", {"steps": 2}), ("零点五米", "dis", {"m": 0.5}),
    ("一米五", "dis", {"m": 1.5}), ("1米5", "dis", {"m": 1.5}), ("10米5", "dis", {"m": 10.5}), ("5米", "dis", {"m": 5}), ("半分钟", "t", 30), ("一分钟", "t", 60),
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


def test_a_digit_after_metres_is_a_tenth_only_alone():
    """1米5 is 1.5 m (as 一米五 is); 1米5秒 and 2米3楼 keep the digit for what follows it."""
    assert [(q.cls, q.value) for q in find_quantities("1米5秒")] == [("dis", {"m": 1}), ("t", 5)]
    assert [q.value for q in find_quantities("2米3楼") if q.cls == "dis"] == [{"m": 2}]


def test_no_leg_seven_and_no_gait_step_confusion():
    assert find_quantities("7号腿") == []
    assert [q.cls for q in find_quantities("三加三步态走两步")] == ["fb", "dis"]


@pytest.mark.parametrize("text,cls,value", [
    ("三分之一米", "dis", {"m": 0.333333}), ("1/3米", "dis", {"m": 0.333333}), ("四分之一圈", "ang", 90),
    ("百分之五十米", "dis", {"m": 0.5}), ("四分之三圈", "ang", 270),
    ("两三米", "dis", {"m": 2}), ("三四步", "dis", {"steps": 3}), ("七八十厘米", "dis", {"m": 0.7}),
    ("三到五米", "dis", {"m": 3}), ("五到三米", "dis", {"m": 3}), ("3-5米", "dis", {"m": 3}),
    ("三或四米", "dis", {"m": 3}), ("两到三秒", "t", 2), ("三十到四十五度", "ang", 30),
    ("每秒一到两百毫米", "ve", {"mm_s": 100}),
])
def test_fractions_neighbouring_digits_and_ranges(text, cls, value):
    """A fraction is its value; 两三米 is "two or three metres", never 23; a range is its lower
    end, so the robot never goes further than the operator allowed."""
    qs = find_quantities(text)
    assert len(qs) == 1
    assert (qs[0].cls, qs[0].value) == (cls, value)
    assert (qs[0].start, qs[0].end) == (0, len(text))


@pytest.mark.parametrize("text", ["1/0米", "零分之一米"])
def test_a_fraction_over_zero_is_no_quantity(text):
    assert find_quantities(text) == []
    assert parse_measure(text[:-1]) is None


def test_ranges_through_the_whole_parser():
    from interaction.language import parse

    for text in ("向前走三到五米", "向前走3~5米", "向前走三米到五米", "向前走3～5米", "向前走3-5米", "向前走3、5米",
                 "向前走三至五米"):
        cmd = parse(text)
        assert [(a.verb, a.direction, a.distance) for a in cmd.actions] == [("Move", "forward", {"m": 3})], text
    assert [(a.verb, a.duration_s) for a in parse("等待两到三秒").actions] == [("Keep", 2)]
    assert [(a.verb, a.angle_deg) for a in parse("左转四分之一圈").actions] == [("Turn", 90)]
    # 到 before a place is still the goal of the walk, not a range
    cmd = parse("向前走三米到门口")
    assert cmd.actions[0].distance == {"m": 3} and cmd.actions[-1].target.name == "门口"


@pytest.mark.parametrize("text,cls,value", [
    ("十几米", "dis", {"m": 11}), ("几十厘米", "dis", {"m": 0.2}), ("几步", "dis", {"steps": 2}),
    ("九十多度", "ang", 90), ("三米多", "dis", {"m": 3}), ("一分多钟", "t", 60), ("两个多小时", "t", 7200),
    ("十来米", "dis", {"m": 10}), ("二十来秒", "t", 20),
])
def test_some_and_more_are_their_lower_end(text, cls, value):
    qs = find_quantities(text)
    assert [(q.cls, q.value, q.start, q.end) for q in qs] == [(cls, value, 0, len(text))]


def test_hedges_before_a_number_change_nothing():
    from interaction.language import parse

    for text in ("往前走差不多两米", "向前走大约两米", "向前走最多两米", "向前走至少两米", "向前走将近两米"):
        cmd = parse(text)
        assert [(a.verb, a.direction, a.distance, a.target) for a in cmd.actions] == \
            [("Move", "forward", {"m": 2}, None)], text


@pytest.mark.parametrize("text, want", [
    ("加速到一百五", ("IncreaseSpeedTo", {"mm_s": 150})), ("减速到50", ("ReduceSpeedTo", {"mm_s": 50})),
    ("把速度提高到一百二", ("IncreaseSpeedTo", {"mm_s": 120})), ("速度降到八十吧", ("ReduceSpeedTo", {"mm_s": 80})),
    ("加速到每秒150毫米", ("IncreaseSpeedTo", {"mm_s": 150})),
    # a superlative is the level itself; a comparative, a step from the speed now
    ("速度调到最快", ("IncreaseSpeedTo", {"level": "fast"})), ("把速度调到最慢", ("ReduceSpeedTo", {"level": "slow"})),
    ("速度调慢一点", ("ReduceSpeed", None)),
    # 调快 / 调慢 / 调高 / 调低 the speed: the usual way to say it to a device
    ("把速度调快", ("IncreaseSpeed", None)), ("调快速度", ("IncreaseSpeed", None)), ("把速度调慢", ("ReduceSpeed", None)),
    ("速度调高一点", ("IncreaseSpeed", None)), ("把速度调低一点", ("ReduceSpeed", None)),
    ("把速度提高", ("IncreaseSpeed", None)), ("速度降低一点", ("ReduceSpeed", None)),
    ("把速度调快到300", ("IncreaseSpeedTo", {"mm_s": 300})), ("把速度调高到三百", ("IncreaseSpeedTo", {"mm_s": 300})),
    ("调慢到每秒八十毫米", ("ReduceSpeedTo", {"mm_s": 80})), ("把速度调低到最慢", ("ReduceSpeedTo", {"level": "slow"})),
    # the speed set to a value: 设为, 改成, 设置成, and the verb before 速度; a Change, neither up nor
    # down (as IncreaseSpeedTo it was refused while the robot went faster)
    ("速度设为八十", ("Change", {"mm_s": 80})), ("把速度改成一百", ("Change", {"mm_s": 100})),
    ("把速度设置成50", ("Change", {"mm_s": 50})), ("设置速度为六十", ("Change", {"mm_s": 60})),
    ("调整速度到一百", ("Change", {"mm_s": 100})), ("把速度设定为最快", ("IncreaseSpeedTo", {"level": "fast"})),
])
def test_a_speed_said_without_a_unit_is_in_mm_s(text, want):
    """After a verb that sets the speed, a bare number is mm/s, the unit of the robot's speeds."""
    from interaction.language import parse

    (a,) = parse(text).actions
    assert (a.verb, a.speed) == want


def test_the_normal_speed_half_and_double_and_a_walk_per_second():
    """恢复正常速度 and 中速 are the robot's default speed (no action; a walk to a thing named 中速);
    速度降到一半 set 1 mm/s and is now a step down, 速度加倍 a step up, 以一半的速度 slow; 每秒走30厘米
    walked 30 cm rather than at 300 mm/s."""
    from interaction.language import parse
    from planning.tasks.robot import robot_data

    normal = {"mm_s": robot_data()["speed_mm_s"]["default"]}
    for text, want in (("恢复正常速度", [("Change", normal, None)]), ("以正常速度前进", [("Move", normal, "forward")]),
                       ("中速前进", [("Move", normal, "forward")]), ("用中速走", [("Move", normal, None)]),
                       ("速度降到一半", [("ReduceSpeed", None, None)]), ("速度减半", [("ReduceSpeed", None, None)]),
                       ("速度加倍", [("IncreaseSpeed", None, None)]),
                       ("以一半的速度前进", [("Move", {"level": "slow"}, "forward")]),
                       ("每秒走30厘米", [("Move", {"mm_s": 300}, None)]),
                       ("每秒前进0.1米", [("Move", {"mm_s": 100}, "forward")])):
        assert [(a.verb, a.speed, a.direction) for a in parse(text).actions] == want, text
    assert parse("用中速走").needs == ["direction"] and parse("每秒走30厘米").needs == ["direction"]
    # a speed said before 每秒 keeps the walk's distance its own
    (a,) = parse("以100毫米每秒前进三米").actions
    assert (a.speed, a.distance) == ({"mm_s": 100}, {"m": 3})


def test_minutes_and_seconds_are_one_time():
    """等待1分30秒 waited 30 s (the minutes were lost)."""
    from interaction.language import parse

    for text, s in (("等待1分30秒", 90), ("等两分钟三十秒", 150), ("等一分零五秒", 65), ("等一分半钟", 90)):
        assert [a.duration_s for a in parse(text).actions] == [s], text


def test_turns_and_a_half():
    """转两圈半 turned two whole turns (the 半 after 圈 was lost); 一个半圈 and 半圈 as before."""
    from interaction.language import parse

    for text, deg in (("左转两圈半", 900), ("左转一圈半", 540), ("左转一个半圈", 540), ("左转半圈", 180)):
        assert [a.angle_deg for a in parse(text).actions] == [deg], text


def test_a_bare_number_elsewhere_is_no_speed():
    assert [(q.cls, q.value) for q in find_quantities("降低到十厘米")] == [("dis", {"m": 0.1})]
    assert [q.cls for q in find_quantities("降到一楼")] == ["dis_s"]
    assert [q.cls for q in find_quantities("加速到150毫米每秒")] == ["ve"]
    assert not [q for q in find_quantities("提到三十") if q.cls == "ve"]      # 提到: mentioned, not a speed verb
    assert [(q.cls, q.value) for q in find_quantities("把机械臂调高到三十厘米")] == [("dis", {"m": 0.3})]


@pytest.mark.parametrize("text, want", [("三步半", {"steps": 3}), ("一步半", {"steps": 1}), ("半步", {"amount": "little"}),
                                        ("两步", {"steps": 2})])
def test_steps_are_whole(text, want):
    """A step is the unit the robot counts: 三步半 is its lower end (as a range is), 半步 a little."""
    (q,) = find_quantities(text)
    assert (q.cls, q.value, q.end) == ("dis", want, len(text))


def test_a_measure_of_zero_or_less_is_found_for_the_host_to_refuse():
    """左转-30度, 向前走负五米, 向前走0米, 加速到-50: the measure as said (the parse drops the sign, or the
    whole measure); a range (3-5米), a fraction (1/0米 is the parser's to refuse), 一百零五米 and 0.5米 are
    none."""
    from interaction.language import nonpositive_measure

    for text, said in (("左转-30度", "-30度"), ("向前走负五米", "负五米"), ("向前走0米", "0米"), ("等待-5秒", "-5秒"),
                       ("向前走零米", "零米"), ("加速到-50", "-50"), ("向前走 - 5 米", "-5米")):
        assert nonpositive_measure(text) == said, text
    for text in ("向前走3-5米", "1/0米", "向前走一百零五米", "向前走0.5米", "向前走零点五米", "去302", "左转三十度", ""):
        assert nonpositive_measure(text) is None, text


@pytest.mark.parametrize("text, verbs", [
    ("左转三次", ["Turn"] * 3),
    ("右转90度两次", ["Turn"] * 2),
    ("向左走两米三次", ["Move"] * 3),
    ("向前走一米，重复三次", ["Move"] * 3),
    ("向前走一米然后左转，反复两遍", ["Move", "Turn"] * 2),
    ("向前走两米，再重复一次", ["Move"] * 2),       # 重复一次: once more
    ("向前走一米，然后左转两次，然后停下", ["Move", "Turn", "Turn", "Stop"]),
    ("拍照三次", ["Observe"] * 3),
    ("把房间都检查一遍", ["Observe"]),
])
def test_a_count_of_times_repeats_what_it_follows(text, verbs):
    """左转三次 was a turn to a thing named 三次: the clause is done that many times; 重复三次 (反复两遍)
    after a comma repeats all said before it; each repeat keeps its measure."""
    from interaction.language import parse, repeats_out_of_range

    c = parse(text)
    assert [a.verb for a in c.actions] == verbs, text
    assert not c.needs and repeats_out_of_range(text) is None
    if text.startswith("右转90度"):
        assert [a.angle_deg for a in c.actions] == [90, 90]
    if text.startswith("向左走两米"):
        assert all(a.direction == "left" and a.distance == {"m": 2.0} for a in c.actions)


def test_a_count_of_times_out_of_range_is_found_for_the_host_to_refuse():
    from interaction.language import repeats_out_of_range

    for text, said in (("左转二十次", "二十次"), ("左转0次", "0次"), ("巡逻走廊十一遍", "十一遍"),
                       ("向前走一米，重复30次", "30次")):
        assert repeats_out_of_range(text) == said, text
    for text in ("左转十次", "再来一次", "第三次", "把房间都检查一遍", "向前走三米", ""):
        assert repeats_out_of_range(text) is None, text
