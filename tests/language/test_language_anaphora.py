"""它 across commands: the thing of the command before, written in for the parser (anaphora.py)."""
from interaction.language import antecedent, parse, refer_back


def acts(text):
    return [(a.verb, a.object and a.object.name, a.target and a.target.name) for a in parse(text).actions]


def test_the_antecedent_is_the_last_thing_acted_on_else_gone_up_to():
    assert antecedent(parse("拿起包裹")) == "包裹"
    assert antecedent(parse("拿起包裹然后放进防爆罐")) == "包裹"        # acted on, not put into
    assert antecedent(parse("走到桌子旁边")) == "桌子"
    assert antecedent(parse("剪断左边的电线")) == "电线"
    for text in ("前进三米", "去a301门口", "往前走到墙边", "去a306"):
        assert antecedent(parse(text)) is None, text


def test_it_is_written_as_the_thing_unless_the_command_names_its_own():
    assert acts(refer_back("把它放进防爆罐", "包裹")) == [("Take", "包裹", "防爆罐")]
    assert acts(refer_back("把它们剪断", "电线")) == [("Cut", "电线", None)]
    assert acts(refer_back("靠近它", "包裹")) == [("Move", None, "包裹")]
    assert refer_back("拿起易燃物然后把它放进防爆罐", "包裹") is None
    assert refer_back("把其它东西拿起来", "包裹") is None
    assert refer_back("把它放下", None) is None and refer_back("前进", "包裹") is None


def test_again_is_the_same_way_as_the_last_turn_or_walk():
    """再转一点, 多转十度, 继续转 after 左转三十度 turn left (they asked for a way); 再往前... keeps its own;
    a pointing word (再往那边走) is the pointing's; with no such last action there is nothing to take."""
    from interaction.language import same_way

    last = parse("左转三十度")
    for text, angle in (("再转一点", None), ("多转十度", 10), ("继续转", None)):
        c = same_way(parse(text), last)
        assert c is not None and c.needs == [] and [(a.verb, a.direction, a.angle_deg) for a in c.actions] \
            == [("Turn", "left", angle)], text
    assert same_way(parse("转十度"), last) is None                 # no 再: ask
    assert same_way(parse("再往那边走一点"), parse("向右走两米")) is None
    assert same_way(parse("再转一点"), parse("前进两米")) is None      # no turn to go on with
    assert same_way(parse("再向右走一米"), last) is None             # its own way: nothing asked
    # 别停，继续走 after 向左走十米 (asked which way): on to the left
    for text in ("别停继续走", "不要停，继续走", "别停下，接着走"):
        c = same_way(parse(text), parse("向左走十米"))
        assert c is not None and [(a.verb, a.direction) for a in c.actions] == [("Move", "left")], text


def test_turning_back_undoes_the_last_turn():
    """转回来, 转回去, 转回原来的方向 after 左转三十度 turn right thirty degrees (it was a Turn and a
    MoveBack, asking which way); a way said (向右转回来) or an angle said is its own; with no turn
    before, or with 转回头 (turn round), there is nothing to undo."""
    from interaction.language import turn_back

    last = parse("左转三十度然后前进一米")
    for text in ("转回来", "转回去", "转回原来的方向", "请转回来吧"):
        said = parse(text)
        assert [(a.verb, a.direction) for a in said.actions] == [("Turn", None)] and said.needs == ["direction"]
        c = turn_back(said, last)
        assert c is not None and c.needs == [] and [(a.verb, a.direction, a.angle_deg) for a in c.actions] \
            == [("Turn", "right", 30)], text
    c = turn_back(parse("转回来然后前进1米"), parse("顺时针转45度"))
    assert [(a.verb, a.direction, a.angle_deg) for a in c.actions] == [("Turn", "counterclockwise", 45),
                                                                      ("Move", "forward", None)]
    assert [a.direction for a in parse("向右转回来").actions] == ["right"]
    assert turn_back(parse("转回来"), parse("前进两米")) is None
    assert turn_back(parse("再转一点"), last) is None                 # that is same_way's
    assert [a.verb for a in parse("转回头").actions] == ["TurnAround"]
