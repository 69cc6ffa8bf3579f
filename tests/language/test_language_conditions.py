"""Orders on a condition, cut into the look to send now and what to send once it has seen."""
from interaction.language import condition, parse


def test_the_look_comes_first_and_the_order_after():
    c = condition("如果发现爆炸物就剪断电线")
    assert (c.check, c.thing, c.then, c.absent) == ("看看有没有爆炸物", "爆炸物", "剪断电线", False)
    assert [(a.verb, a.object.name) for a in parse(c.check).actions] == [("Observe", "爆炸物")]
    c = condition("如果在a306发现危险品就把它放进防爆罐")
    assert [a.verb for a in parse(c.check).actions] == ["Move", "Observe"]
    assert c.consequence() == "把危险品放进防爆罐"
    c = condition("前进三米,如果看到箱子就停下")
    assert [a.verb for a in parse(c.check).actions] == ["Move", "Observe"] and c.then == "停下"


def test_a_check_already_said_is_the_look_and_if_there_is_one_is_its_thing():
    """去a306检查有没有危险品如果有就把它放进防爆罐: the check as said (no second look)."""
    c = condition("去a306检查有没有危险品如果有就把它放进防爆罐")
    assert (c.check, c.thing) == ("去a306检查有没有危险品", "危险品")
    assert [(a.verb, a.object and a.object.name) for a in parse(c.consequence()).actions] == [("Take", "危险品")]


def test_other_ways_of_saying_it_and_what_they_leave_out():
    """看到…以后就…, 有…的话就…, 要是没有…就… (absent); 立即报告 leaves nothing more to send; an action
    about a thing that names none is about the thing looked for."""
    assert condition("看到危险品以后就把它放进防爆罐").thing == "危险品"
    c = condition("有危险品的话就拿起来")
    assert c.consequence() == "把危险品拿起来"
    assert condition("如果看到电线就剪断").consequence() == "把电线剪断"
    c = condition("要是没有人的话就进去")
    assert (c.thing, c.absent, c.consequence()) == ("人", True, "进去")
    assert [(a.verb, a.object and a.object.name) for a in parse(c.check).actions] == [("Observe", "人")]
    assert [(a.verb, a.object.name) for a in parse(condition("如果发现幸存者就停下").check).actions] == \
        [("Observe", "幸存者")]
    assert condition("发现可疑包裹后立即报告").then == ""
    for text in ("去a306拿起危险品", "检查有没有人", "你有电吗", "如果可以的话去a301", "前进三米"):
        assert condition(text) is None, text


def test_where_the_thing_may_be_is_looked_at():
    """如果前面有人就停下 looks ahead; 如果那边有人 needs a pointing for its look (it stopped at once);
    如果a306里有危险品 looks in a306; 如果左边没有人就左转 turns only when no one is seen."""
    def look(text):
        c = condition(text)
        return [(a.verb, a.direction, a.object and a.object.name, a.target and a.target.name)
                for a in parse(c.check).actions], c.then, c.absent

    assert look("如果前面有人就停下") == ([("Observe", "forward", "人", None)], "停下", False)
    assert parse(condition("如果那边有人就停下").check).needs == ["direction"]
    assert look("如果a306里有危险品就把它放进防爆罐")[0] == [("Observe", None, "危险品", "a306")]
    assert look("如果左边没有人就左转") == ([("Observe", "left", "人", None)], "左转", True)


def test_otherwise_is_what_to_do_when_the_look_finds_the_opposite():
    """如果有人就停下,否则继续前进; …,没有就回来 (its 否则 part was sent with the rest); 有没有 inside
    what follows is no 否则."""
    def parts(text):
        c = condition(text)
        return c.then, c.otherwise

    assert parts("如果有人就停下,否则继续前进") == ("停下", "继续前进")
    assert parts("去a306检查有没有危险品,如果有就把它放进防爆罐,没有就回来") == ("把它放进防爆罐", "回到刚才的位置")
    assert parts("如果看到人就停下没有就继续") == ("停下", "继续")
    assert parts("如果发现爆炸物就后退,如果没有的话就前进两米") == ("后退", "前进两米")
    assert parts("如果发现包裹就看看里面有没有电线") == ("看看里面有没有电线", "")
    assert parts("如果发现爆炸物就剪断电线") == ("剪断电线", "")


def test_said_without_if_the_thing_said_again_and_the_place_gone_into():
    """看到包裹就拿起来 and 发现可疑人员立即报告 are orders on a condition without 如果 (a walk to a 包裹
    and a PickUp of nothing, no instruction, before); …,没有人就继续前进 is the 否则 part (it was sent
    with the Stop: seeing a person, the robot stopped and walked on); 如果你看到… is the robot's
    look; 如果a302里面没有人就进去检查 goes into a302; 没发现什么 is any thing at all."""
    c = condition("看到包裹就拿起来")
    assert (c.thing, c.consequence()) == ("包裹", "把包裹拿起来")
    assert [(a.verb, a.object.name) for a in parse(c.check).actions] == [("Observe", "包裹")]
    assert condition("发现可疑人员立即报告").then == ""
    c = condition("如果有人就停下来，没有人就继续前进")
    assert (c.then, c.otherwise) == ("停下来", "继续前进")
    assert condition("如果有人就停下,如果没发现的话就回来").otherwise == "回来"
    c = condition("如果有人就停下,没有爆炸物就前进")      # another thing: no 否则 of this look
    assert c.otherwise == ""
    assert condition("如果你看到了易燃物，就把它夹起来").check == "看看有没有易燃物"
    c = condition("如果a302里面没有人就进去检查")
    assert c.absent and [(a.verb, a.target and a.target.name) for a in parse(c.then).actions] == \
        [("MoveIn", "a302"), ("Observe", None)]
    assert condition("如果房间里没有人就进入a301").then == "进入a301"
    c = condition("要是没发现什么就回来")
    assert c.thing == "东西" and c.absent and [a.verb for a in parse(c.check).actions] == ["Observe"]
    for text in ("看看有没有人", "发现了吗", "找到a301", "找到包裹然后拿起来"):
        assert condition(text) is None, text


def test_the_answer_to_the_looks_question_and_coming_back_after_the_check_went_somewhere():
    """去a306看看有没有人，没有就回来: 有就 / 没有就 after a look for 有没有X is an order on that
    look (the whole was sent at once: the robot came back whether or not it saw anyone). After a
    check that went somewhere, 回来 said alone goes back to where the check set out (the host's
    刚才的位置), not a metre back; after a look from where the robot stands it is still the step."""
    c = condition("去a306看看有没有人，没有就回来")
    assert (c.check, c.thing, c.then, c.absent) == ("去a306看看有没有人", "人", "回到刚才的位置", True)
    assert [(a.verb, a.target.name) for a in parse(c.then).actions] == [("Move", "刚才的位置")]
    c = condition("检查a301有没有危险品，有就报告，没有就去a302")
    assert (c.thing, c.then, c.otherwise, c.absent) == ("危险品", "", "去a302", False)
    c = condition("看看有没有包裹，有的话就拿起来")
    assert (c.thing, c.consequence(), c.absent) == ("包裹", "把包裹拿起来", False)
    assert condition("如果a306有人就停下，否则撤回来").otherwise == "回到刚才的位置"
    assert condition("看看有没有人，没有就回来").then == "回来"
    assert condition("如果前面有人就回来").then == "回来"
    # the thing said again (有人就, 没有人就); another thing is no answer to this look
    c = condition("去a305看看有没有人，有人就躲到桌子后面")
    assert (c.check, c.thing, c.then, c.absent) == ("去a305看看有没有人", "人", "躲到桌子后面", False)
    assert condition("去a306看看有没有人，没有人就回来").then == "回到刚才的位置"
    assert condition("看看有没有人，有车就停下") is None
    # 看到防爆罐就绕过去: past the thing seen (绕过去 asked which way)
    assert condition("看到防爆罐就绕过去然后前进两米").consequence() == "绕过防爆罐然后前进两米"
    assert condition("如果前面有防爆罐就绕开它").consequence() == "走到防爆罐后面"


def test_backing_off_on_sight_and_a_when_without_then():
    """看见可疑人员就后退三米 looks for 可疑人员 (the 后 of 后退 was read as "after": 可疑人员就, then
    退三米); 一旦发现爆炸物立即停止 sends no 一旦 in its look; 看到人的时候停下 and 发现火焰时立即后退 are
    conditions; a 时 inside a word (计时器) is no "when"."""
    c = condition("看见可疑人员就后退三米")
    assert (c.check, c.thing, c.then) == ("看看有没有可疑人员", "可疑人员", "后退三米")
    c = condition("一旦发现爆炸物立即停止")
    assert (c.check, c.thing, c.then) == ("看看有没有爆炸物", "爆炸物", "立即停止")
    assert (condition("看到人的时候停下").thing, condition("看到人的时候停下").then) == ("人", "停下")
    assert (condition("发现火焰时立即后退").thing, condition("发现火焰时立即后退").then) == ("火焰", "后退")
    assert (condition("发现计时器就剪断电线").thing, condition("发现计时器就剪断电线").then) == ("计时器", "剪断电线")


def test_seeing_that_there_is_a_thing_looks_for_the_thing():
    """要是看到有人，马上停下, 如果发现有爆炸物就后退: the look is for 人 and 爆炸物 (it was for a thing named
    有人, never found); 有害气体 is a thing of its own."""
    assert (condition("要是看到有人，马上停下").thing, condition("要是看到有人，马上停下").then) == ("人", "马上停下")
    assert condition("如果发现有爆炸物就后退").check == "看看有没有爆炸物"
    assert condition("如果发现有害气体就后退").thing == "有害气体"


def test_going_in_when_a_room_said_bare_is_empty():
    """如果a302没有人，就进去看看: into a302 (进去 named no room), as 如果a302里面没有人 already did."""
    c = condition("如果a302没有人，就进去看看")
    assert (c.absent, c.then) == (True, "进入a302看看")
    assert [(a.verb, a.target and a.target.name) for a in parse(c.then).actions][0] == ("MoveIn", "a302")


def test_found_is_a_condition_and_otherwise_goes_into_the_room_said():
    """找到电线后剪断它 (找到 is read as 寻找 before the look was looked for: it cut at once, found or
    not); 如果a306有人就停下，否则进去检查 goes into a306 when nobody is there (进去 named no room);
    寻找包裹然后拿起来 is no condition (the 后 of 然后 is no "after": a thing named 包裹然)."""
    c = condition("找到电线后剪断它")
    assert (c.thing, c.consequence()) == ("电线", "剪断电线")
    c = condition("找到包裹就拿起来")
    assert c.thing == "包裹" and not c.absent
    c = condition("如果a306有人就停下，否则进去检查")
    assert (c.then, c.otherwise) == ("停下", "进入a306检查")
    assert condition("寻找包裹然后拿起来") is None and condition("发现包裹然后拿起来") is None
