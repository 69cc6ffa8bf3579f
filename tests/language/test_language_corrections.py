"""不对，是a307: the operator putting right the command before (corrections.py)."""
import pytest

from interaction.language import corrected, correction, parse


def acts(command):
    return [(a.verb, a.object and (a.object.name, a.object.dir), a.target and a.target.name, a.direction,
             a.distance, a.angle_deg) for a in command.actions]


@pytest.mark.parametrize("text,said", [
    ("不对，是a307", "a307"), ("错了，往左", "往左"), ("说错了，应该是五米", "五米"), ("我说的是a307", "a307"),
    ("应该是a307才对", "a307"), ("不对，用右臂", "用右臂"), ("不是这个，是那根", "那根"), ("不对", ""),
    ("错了！", ""), ("不对不对，是a307", "a307"), ("不对，右转", "右转"),
    ("错了往左", "往左"), ("不对是a307", "a307"),           # as speech comes, with no comma
    ("不对吗", ""),
])
def test_a_correction_is_what_follows_the_words_that_say_it(text, said):
    assert correction(text) == said


@pytest.mark.parametrize("text", ["不是左转是右转", "去a306", "不对劲就停下", "不要停", "不是", "对", "应该",
                                  "不对准目标"])
def test_other_texts_are_no_correction(text):
    assert correction(text) is None


@pytest.mark.parametrize("before,said,after", [
    ("去a306", "a307", [("Move", None, "a307", None, None, None)]),
    ("去a306检查", "a307", [("Move", None, "a307", None, None, None), ("Observe", None, None, None, None, None)]),
    ("右转", "往左", [("Turn", None, None, "left", None, None)]),
    ("后退两米", "往前", [("Move", None, None, "forward", {"m": 2}, None)]),
    ("往右走三米", "往左走", [("Move", None, None, "left", {"m": 3}, None)]),     # a verb: the rest kept
    ("向前走两米", "后退", [("MoveBack", None, None, "backward", {"m": 2}, None)]),
    ("往右走三米", "五米", [("Move", None, None, "right", {"m": 5}, None)]),
    ("往右走三米", "5", [("Move", None, None, "right", {"m": 5}, None)]),        # in the unit said before
    ("前进三米", "三步", [("Move", None, None, "forward", {"steps": 3}, None)]),
    ("左转四十五度", "三十度", [("Turn", None, None, "left", None, 30)]),
    ("拿起包裹放进防爆罐", "电线", [("PickUp", ("电线", None), None, None, None, None),
                                 ("Take", ("电线", None), "防爆罐", None, None, None)]),
    ("剪断左边的电线", "右边的", [("Cut", ("电线", "right"), None, None, None, None)]),
    ("走到门口", "桌子", [("Move", None, "桌子", None, None, None)]),
    ("去a306", "去新主楼的电梯", [("Move", None, "电梯", None, None, None)]),
    # a verb's place or way takes the place of the one before, not beside it
    ("往左走三米", "去电梯", [("Move", None, "电梯", None, None, None)]),
    ("去a306", "往左走", [("Move", None, None, "left", None, None)]),
])
def test_what_is_said_takes_the_place_of_its_kind_in_the_command_before(before, said, after):
    fixed = corrected(parse(before), said)
    assert fixed is not None and fixed.needs == [] and acts(fixed) == after and fixed.text == said


def test_tools_gaits_speeds_and_times_are_put_right_too():
    assert corrected(parse("抬起左臂"), "用右臂").actions[0].use == "right_limb"
    assert corrected(parse("切换到2+4步态"), "1+5").actions[0].gait == "1+5"
    speed = corrected(parse("加速到每秒200毫米"), "100").actions[0]
    assert (speed.verb, speed.speed) == ("Change", {"mm_s": 100})      # set, whichever way that is
    assert corrected(parse("等待十秒"), "二十秒").actions[0].duration_s == 20
    (took,) = corrected(parse("拿起包裹"), "a301的包裹").actions
    assert took.object.name == "包裹" and took.object.at.name == "a301"


def test_a_tool_takes_the_place_of_a_tool_and_a_limb_of_a_limb():
    assert corrected(parse("用夹钳剪断电线"), "用剪刀").actions[0].use == "scissors"
    assert corrected(parse("用夹钳剪断电线"), "三号腿") is None
    assert corrected(parse("抬起一号腿"), "三号腿").actions[0].use == "leg_3"


def test_what_the_command_before_has_no_place_for_is_none():
    assert corrected(parse("去a306"), "那边") is None          # a pointing word: a new command
    assert corrected(parse("去a306"), "用右臂") is None
    assert corrected(parse("去a306"), "三十度") is None
    assert corrected(parse("往那边走"), "a307") is None         # still asking which way: said again whole
    assert corrected(parse("去a306"), "") is None


@pytest.mark.parametrize("before,said,done,left", [
    # a turn begun is undone as the robot turns the corrected way: it ends as 右转 would have
    ("左转九十度", "不对，右转", {0: 1.0}, [("Turn", None, None, "right", None, 180)]),
    ("左转九十度", "不对，右转", {0: 0.3}, [("Turn", None, None, "right", None, 117)]),
    ("左转四十五度", "不对，是三十度", {0: 1.0}, [("Turn", None, None, "right", None, 15)]),
    # what was done and is not changed is not done again
    ("向前走两米然后左转", "不对，右转", {0: 1.0, 1: 1.0}, [("Turn", None, None, "right", None, 180)]),
    ("向前走两米然后左转", "不对，右转", {0: 0.5}, [("Move", None, None, "forward", {"m": 1}, None),
                                            ("Turn", None, None, "right", None, None)]),    # the walk's rest
    # a walk of its own measure, likewise
    ("向前走三米", "不对，是五米", {0: 1.0}, [("Move", None, None, "forward", {"m": 2}, None)]),
    ("向前走三米", "不对，是五米", {0: 0.3}, [("Move", None, None, "forward", {"m": 4.1}, None)]),
    ("往右走三米", "不对，往左走", {0: 1.0}, [("Move", None, None, "left", {"m": 6}, None)]),
    ("向前走两米", "不对，往右走", {0: 0.5}, [("MoveBack", None, None, "backward", {"m": 1}, None),
                                      ("Move", None, None, "right", {"m": 2}, None)]),
    # a place is gone to from where the robot is, and what follows it is done there
    ("去a306检查", "不对，是a307", {0: 1.0, 1: 1.0}, [("Move", None, "a307", None, None, None),
                                               ("Observe", None, None, None, None, None)]),
    ("去a306", "不对，是a307", {}, [("Move", None, "a307", None, None, None)]),
    # the turns and walks done after the action put right are taken back first, the last first
    ("向前走两米然后左转", "不对，是三米", {0: 1.0, 1: 1.0}, [("Turn", None, None, "right", None, 90),
                                                  ("Move", None, None, "forward", {"m": 1}, None),
                                                  ("Turn", None, None, "left", None, None)]),
    ("向前走两米然后左转然后后退一米", "不对，右转", {0: 1.0, 1: 1.0, 2: 1.0},
     [("Move", None, None, "forward", {"m": 1}, None), ("Turn", None, None, "right", None, 180),
      ("MoveBack", None, None, "backward", {"m": 1}, None)]),
    # after a place, the walk put right is walked as said, from where the robot is
    ("向前走两米然后去a306", "不对，是三米", {0: 1.0, 1: 1.0}, [("Move", None, None, "forward", {"m": 3}, None),
                                                    ("Move", None, "a306", None, None, None)]),
])
def test_what_is_left_to_do_ends_where_the_corrected_command_would_have(before, said, done, left):
    from interaction.language.corrections import still_to_do

    last = parse(before)
    rest = still_to_do(last, corrected(last, correction(said)), done)
    assert rest is not None and acts(rest) == left


def test_a_correction_to_what_was_done_already_leaves_nothing():
    from interaction.language.corrections import still_to_do

    last = parse("右转")
    assert still_to_do(last, corrected(last, "右转"), {0: 1.0}) is None
    walk = parse("向前走三米")
    assert still_to_do(walk, corrected(walk, "3"), {0: 1.0}) is None
