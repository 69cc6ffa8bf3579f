"""Stage 4: verb frames and the spec's normalisation rules, one behaviour per test."""
import pytest

from interaction.language import mode_switch, parse


def verbs(text):
    return [a.verb for a in parse(text).actions]


def test_room_codes_lower_case_in_every_form():
    for text in ("进入A506房间", "进入房间a506", "进入a506室", "进入Ａ５０６房间"):
        t = parse(text).actions[0].target
        assert (t.name, t.kind, t.relation) == ("a506", "indoor", "into"), text


def test_alias_stays_as_written_and_in_lists_only_what_was_said():
    t = parse("离开会议室").actions[0].target
    assert (t.name, t.relation, t.in_) == ("会议室", "from", [])
    t = parse("去新主楼的电梯").actions[0].target
    assert (t.name, t.in_) == ("电梯", ["新主楼"])
    assert parse("去a306房间").actions[0].target.in_ == []


def test_observe_with_existence_question():
    a = parse("检查a306房间有没有易燃物").actions[0]
    assert (a.verb, a.object.name, a.target.name, a.target.relation) == ("Observe", "易燃物", "a306", "in")


@pytest.mark.parametrize("word", ["情况", "状况", "环境"])
def test_situation_words_name_no_object(word):
    a = parse(f"查看走廊{word}").actions[0]
    assert a.object is None and a.target.name == "走廊"


def test_ellipsis_use_and_object():
    acts = parse("举起右手保持三秒，然后放下").actions
    assert [(a.verb, a.use) for a in acts] == [("PutUp", "right_limb"), ("Keep", "right_limb"),
                                                ("PutDown", "right_limb")]
    acts = parse("夹住电线然后剪断").actions
    assert [(a.verb, a.object.name) for a in acts] == [("Clamp", "电线"), ("Cut", "电线")]
    acts = parse("抬起左手，然后向前走一点").actions
    assert acts[1].use is None


def test_clauses_split_and_merge():
    assert verbs("去a306房间拿危险品") == ["Move", "PickUp"]
    acts = parse("向前走直到到达维视酒店").actions
    assert len(acts) == 1 and acts[0].direction == "forward" and acts[0].target.name == "维视酒店"
    assert verbs("到食堂去") == ["Move"]
    assert verbs("向北走二十米然后右转") == ["Move", "Turn"]


def test_direction_from_verb_and_turnaround():
    assert parse("前进").actions[0].direction == "forward"
    assert parse("倒退两米").actions[0].direction == "backward"
    a = parse("向后转").actions[0]
    assert (a.verb, a.direction, a.angle_deg) == ("TurnAround", None, None)


def test_use_parts_and_legs():
    assert parse("抬起第六条腿").actions[0].use == "leg_6"
    assert parse("身体向左转三十度").actions[0].use == "body"
    assert parse("用内窥镜观察管道").actions[0].use == "speculum"


def test_speeds_and_immediate_verbs():
    assert parse("慢慢地往左移动一米半").actions[0].speed == {"level": "slow"}
    assert parse("减速到50毫米每秒").actions[0].verb == "ReduceSpeedTo"
    assert parse("快一点").actions[0].verb == "IncreaseSpeed"
    # A speed word on a bare 走 changes the speed of what runs; with a direction it is a Move.
    assert verbs("走快一点") == ["IncreaseSpeed"]
    assert verbs("慢点走") == ["ReduceSpeed"]
    a = parse("向前快走").actions[0]
    assert (a.verb, a.direction, a.speed) == ("Move", "forward", {"level": "fast"})
    assert verbs("别动") == ["Stop"]
    a = parse("换成三加三步态").actions[0]
    assert (a.verb, a.gait) == ("Change", "3+3")


def test_deixis_pronoun_and_adjective_needs():
    c = parse("往这边走")
    assert (c.deixis.word, c.deixis.pos, c.needs) == ("这边", "pronoun", ["direction"])
    c = parse("拿起那个包裹")
    assert (c.deixis.pos, c.needs) == ("adjective", ["object.dir"])
    c = parse("去那边的房间")
    assert (c.deixis.pos, c.needs) == ("adjective", ["target.dir"])


def test_essential_slots():
    assert parse("剪断").needs == ["object"]
    assert parse("转").needs == ["direction"]
    assert parse("走").needs == ["direction"]
    assert parse("向前走5米").needs == []


def test_stop_words_change_nothing():
    assert parse("请帮我麻烦向左转90度吧").to_json()["actions"] == parse("向左转90度").to_json()["actions"]


@pytest.mark.parametrize("text,mode", [
    ("切换到手势模式", "posture"), ("请切换到语音模式", "speech"), ("换成组合模式", "combined"),
    ("进入组合模式吧", "combined"), ("向前走", None), ("切换到2+4步态", None),
    # the paper's silent mode, for covert reconnaissance, is the posture mode
    ("进入静默模式", "posture"), ("保持静默", "posture"), ("回到语音模式", "speech"), ("回到a301", None),
])
def test_mode_switch(text, mode):
    assert mode_switch(text) == mode
    if mode:
        c = parse(text)
        assert c.actions == [] and c.error == "no_action"


@pytest.mark.parametrize("text,place", [
    ("去a306怎么走", "a306"), ("a306在哪里", "a306"), ("到电梯怎么去", "电梯"), ("请问维视酒店怎么走？", "维视酒店"),
    ("查询去a306的路线", "a306"), ("从这里到五楼的路径", "五楼"), ("a306有多远", "a306"),
    ("回家怎么走", "起点"), ("返回大厅怎么走", "大厅"), ("回收站在哪里", "回收站"),
    # where a thing is: the way to the nearest one
    ("哪里有危险品", "危险品"), ("哪个房间有爆炸物？", "爆炸物"), ("危险品在哪个房间", "危险品"), ("电线在哪", "电线"),
    # not the way somewhere: the robot's own place, a pronoun, a command, a command then a question
    ("你在哪里", None), ("那边怎么走", None), ("去a306", None), ("向前走五米", None), ("去a306然后怎么走", None),
])
def test_route_query(text, place):
    from interaction.language import route_query

    assert route_query(text) == place


@pytest.mark.parametrize("text,verb", [("朝哪边走", "Move"), ("往哪边转", "Turn"), ("往哪里走呢", "Move"), ("哪边走", "Move")])
def test_which_way_is_asked_back(text, verb):
    """朝哪边走, 往哪边转: the way asked back, as 往哪走 is (they went to a thing named 哪边); 看哪边 looks."""
    c = parse(text)
    assert [a.verb for a in c.actions] == [verb] and c.needs == ["direction"]
    assert parse("看哪边").actions[0].object is None


@pytest.mark.parametrize("text,asked", [
    ("你在哪里", True), ("你现在在哪", True), ("机器人现在在什么位置？", True), ("报告位置", True),
    ("汇报一下你的位置", True), ("告诉我你的当前位置", True), ("当前位置", True), ("你在那里？", True),
    ("a306在哪里", False), ("去a306怎么走", False), ("位置", False), ("去刚才的位置", False), ("向前走", False),
])
def test_where_query(text, asked):
    """你在哪里: the robot's own place, asked (answered from its telemetry); a place's is a route."""
    from interaction.language import route_query, where_query

    assert where_query(text) == asked
    if text in ("你在哪里", "a306在哪里"):
        assert (route_query(text) is None) == asked


@pytest.mark.parametrize("text,asked", [
    ("报告状态", True), ("汇报一下你的当前状态", True), ("你现在什么状态？", True), ("现在速度是多少", True),
    ("当前步态是什么", True), ("用的是什么步态", True), ("你拿着什么", True), ("你手里夹着什么东西", True),
    ("状态怎么样", True), ("报告情况", False), ("检查室内情况", False), ("速度加到一百", False),
    ("切换到2+4步态", False), ("你在哪里", False), ("拿起包裹", False),
])
def test_status_query(text, asked):
    """报告状态, 现在速度是多少: the robot's state, asked (answered from its telemetry); 报告情况 (what
    the robot sees) and orders about the speed or the gait are no such question."""
    from interaction.language import parse, status_query

    assert status_query(text) == asked
    if asked:
        assert parse(text).actions == []


@pytest.mark.parametrize("text,asked", [
    ("现在用的什么步态", True), ("夹钳是开着的吗", True), ("夹钳开着还是关着", True), ("左臂抬起来了吗", True),
    ("窥镜收回了没有", True), ("剪刀是什么状态", True), ("任务完成了吗", True), ("到了吗", True),
    ("走了多远了", True), ("夹钳张开", False), ("左臂抬起来", False), ("任务完成回来吧", False),
])
def test_status_query_of_a_tool_a_limb_or_the_command_under_way(text, asked):
    """夹钳是开着的吗, 左臂抬起来了吗, 任务完成了吗, 走了多远了: the state answer says each (they were no
    action, or a walk asking which way, or a lift of the arm). The host asks before it parses, so
    the lift 左臂抬起来了吗 also reads is never sent; the same words without 吗 are orders."""
    from interaction.language import status_query

    assert status_query(text) == asked


def test_brackets_rendering():
    assert parse("剪断电线").to_brackets() == "[['Cut',0,[[['电线','obj']]],0]]"


def test_direction_of_a_noun_goes_to_its_dir():
    a = parse("剪断左边的电线").actions[0]
    assert (a.object.name, a.object.dir, a.direction) == ("电线", "left", None)
    a = parse("把左边的包裹放进右边的箱子").actions[0]
    assert (a.object.dir, a.target.name, a.target.dir) == ("left", "箱子", "right")
    assert parse("向左边走").actions[0].direction == "left"
