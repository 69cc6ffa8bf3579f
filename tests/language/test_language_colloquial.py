"""Colloquial and ASR-shaped wording: the rules found on the held-out set, one by one."""
import json

from interaction.language import beyond_repertoire, parse, turn_back
from interaction.language.lexicon import LEXICON_PATH


def verbs(text):
    return [a.verb for a in parse(text).actions]


def test_bare_and_spelled_room_numbers_are_room_codes():
    for text in ("去306房间", "去a三零六", "去三零六房间", "去A 306"):
        assert parse(text).actions[0].target.name == "a306", text


def test_hesitation_is_dropped_but_a_spaced_demonstrative_is_kept():
    assert parse("那个 你往右转一下").deixis is None
    cmd = parse("这个 箱子 拿起来")
    assert cmd.deixis is not None and cmd.deixis.word == "这个" and cmd.needs == ["object.dir"]


def test_courtesy_does_not_cancel_an_order():
    assert verbs("向前走五米吧谢谢") == ["Move"]
    assert parse("谢谢").error == "no_action"


def test_verbless_terse_orders():
    a = parse("向前三米").actions[0]
    assert (a.verb, a.direction, a.distance) == ("Move", "forward", {"m": 3})
    a = parse("向左九十度").actions[0]
    assert (a.verb, a.direction, a.angle_deg) == ("Turn", "left", 90)
    assert parse("一加五步态").actions[0].gait == "1+5"
    assert parse("左边").error == "no_action"


def test_repeats_and_complements_are_one_action():
    assert verbs("停停停") == ["Stop"]
    assert verbs("前进前进") == ["Move"]
    assert verbs("前进，前进") == ["Move", "Move"]
    assert verbs("退回去") == ["MoveBack"]
    assert verbs("把窥镜伸进去") == ["Stretch"]


def test_place_then_demonstrative_is_no_deixis():
    cmd = parse("走到楼梯那里")
    assert cmd.deixis is None and cmd.actions[0].target.name == "楼梯"
    cmd = parse("向前走五米然后在那里等十秒")
    assert cmd.deixis is None and verbs("向前走五米然后在那里等十秒") == ["Move", "Keep"]


def test_goal_of_a_walk_wins_over_its_start():
    t = parse("从大厅走到电梯").actions[0].target
    assert (t.name, t.relation) == ("电梯", "to")


def test_colloquial_xia_and_reduplication():
    assert parse("看下前边").actions[0].direction == "forward"
    assert parse("往右挪一挪").actions[0].target is None


def test_one_verb_for_two_limbs_is_one_action_each():
    def acts(text):
        return [(a.verb, a.use, a.duration_s) for a in parse(text).actions]

    assert acts("抬起左手和右手") == [("PutUp", "left_limb", None), ("PutUp", "right_limb", None)]
    assert acts("把左手和右手都抬起来") == [("PutUp", "left_limb", None), ("PutUp", "right_limb", None)]
    assert acts("抬起1号腿和2号腿") == [("PutUp", "leg_1", None), ("PutUp", "leg_2", None)]
    assert acts("左手和右手保持5秒") == [("Keep", "left_limb", 5), ("Keep", "right_limb", 5)]
    # a tool beside its limb is no second limb
    assert acts("用左手的夹钳夹住电线") == [("Clamp", "left_limb", None)]


def test_moving_a_thing_out_of_the_way_and_aiming_the_camera():
    def acts(text):
        return [(a.verb, a.use, a.object and a.object.name, a.target and a.target.name, a.distance)
                for a in parse(text).actions]

    for text in ("把箱子搬开", "搬开箱子", "把箱子挪开", "把箱子移走", "拿开箱子"):
        assert acts(text) == [("PickUp", None, "箱子", None, None)], text
    # without a 把-object, 挪开 still moves the robot
    assert acts("挪开一点") == [("Move", None, None, None, {"amount": "little"})]
    # aimed like 看门口 looks: 门口 is what is looked at, 走廊 a place looked into
    assert acts("把镜头对准门口") == [("Observe", "camera", "门口", None, None)]
    assert acts("摄像头对准走廊") == [("Observe", "camera", None, "走廊", None)]


def test_putting_a_thing_back_is_a_take_to_where_it_was():
    """放回去, 放回原处, 把包裹送回原来的地方: a Take to 原处 (the planner knows where the thing lay);
    the robot going back (回到原地, 回到原来的地方) is still a Move to where it started."""
    def acts(text):
        return [(a.verb, a.object and a.object.name, a.target and a.target.name) for a in parse(text).actions]

    for text in ("拿起包裹然后放回去", "拿起包裹然后放回原处", "拿起包裹然后放回原位", "拿起包裹然后放回原来的位置"):
        assert acts(text) == [("PickUp", "包裹", None), ("Take", "包裹", "原处")], text
    for text in ("把包裹放回原来的地方", "把包裹送回原地", "把包裹搬回原来的位置", "把包裹放回去吧"):
        assert acts(text) == [("Take", "包裹", "原处")], text
    assert acts("拿起包裹去a301然后放回去") == [("PickUp", "包裹", None), ("Move", None, "a301"), ("Take", None, "原处")]
    assert acts("回到原地") == [("Move", None, "原来的位置")]
    assert acts("回到原来的地方")[0][2] in ("原来的地方", "原来的位置")


def test_closing_the_tool_by_name_is_the_postures_command():
    """合上夹钳, 关上夹钳, 把剪刀合上: the tool closes (Clamp clamp, Cut scissors, the Fist and
    TwoTogether postures' Commands); it asked which object. A thing still has to be named where
    the tool is only what does it (用剪刀剪, 夹住它), and 关闭 of anything else is no order."""
    def said(text):
        c = parse(text)
        return [(a.verb, a.use, a.object and a.object.name) for a in c.actions], c.needs

    for text in ("合上夹钳", "关上夹钳", "把夹钳合上", "闭合夹钳", "夹紧夹钳"):
        assert said(text) == ([("Clamp", "clamp", None)], []), text
    for text in ("闭合剪刀", "把剪刀关上", "合上剪子"):
        assert said(text) == ([("Cut", "scissors", None)], []), text
    assert said("用剪刀剪") == ([("Cut", "scissors", None)], ["object"])
    assert said("夹住它") == ([("Clamp", None, None)], ["object"])
    assert said("用夹钳夹住包裹") == ([("Clamp", "clamp", "包裹")], [])
    assert parse("关闭摄像头").error == "no_action"


def test_a_negated_order_is_never_carried_out():
    """不要剪断电线 must not cut: a negated action is dropped, and an order of nothing but
    negated actions halts the robot (Stop pre-empts whatever it is doing)."""
    for text in ("不要剪断电线", "千万不要剪那根线", "别往前走", "不要向前走", "别再前进了", "先别剪", "别抬左手"):
        assert verbs(text) == ["Stop"], text
    assert [(a.verb, a.direction) for a in parse("不要左转，右转").actions] == [("Turn", "right")]
    assert [(a.verb, a.distance) for a in parse("向前走五米然后不要左转").actions] == [("Move", {"m": 5})]
    # 不停 (on and on), a question (可不可以, 要不要) and a double negative (不得不) are no negation;
    # a negated Stop is no order to stop
    for text in ("不停地向前走", "可不可以向前走", "要不要前进", "何不向前走"):
        assert verbs(text) == ["Move"], text
    assert verbs("不得不向后退") == ["MoveBack"]
    assert verbs("不得前进") == ["Stop"]
    assert parse("别停").error == "no_action"


def test_a_correction_replaces_what_it_corrects():
    a = parse("向前走五米，不对，三米").actions
    assert [(x.verb, x.direction, x.distance) for x in a] == [("Move", "forward", {"m": 3})]
    assert [(x.verb, x.angle_deg) for x in parse("向左转九十度，不对，四十五度").actions] == [("Turn", 45)]
    assert [(x.verb, x.direction) for x in parse("向前走五米，不，左转").actions] == [("Turn", "left")]
    assert [(x.verb, x.direction) for x in parse("左转，不对，右转").actions] == [("Turn", "right")]
    cmd = parse("剪断那边的电线，不对，左边的电线")
    assert [(x.verb, x.object.name, x.object.dir) for x in cmd.actions] == [("Cut", "电线", "left")]
    assert cmd.needs == []


def test_throwing_a_thing_away_sets_it_down():
    """扔掉包裹, 把包裹丢下: the clamp lets it go where the robot is (PutDown), as gently as 放下."""
    for text in ("扔掉包裹", "把包裹扔掉", "把包裹丢下", "丢掉包裹"):
        assert [(a.verb, a.object and a.object.name) for a in parse(text).actions] == [("PutDown", "包裹")], text
    assert verbs("去a302扔掉包裹") == ["Move", "PutDown"]


def test_what_the_robot_cannot_do_is_found_in_the_text():
    """灭火, 推开, 开门 (lexicon ``beyond``): the word, so that the host refuses the command whole (去a509灭火
    was a Move to a place named 灭火). Inside a word the lexicon knows, it does not count."""
    from interaction.language import beyond_repertoire

    for text, word in (("灭火", "灭火"), ("去a509灭火", "灭火"), ("把箱子推开", "推开"), ("去a302开门", "开门"),
                       ("打开门", "开门"), ("跳过障碍物", "跳"), ("你会灭火吗", "灭火"), ("跟踪可疑人员", "跟踪"),
                       ("追踪嫌疑人", "追踪"), ("从楼梯上五楼", "走楼梯"), ("爬楼梯", "爬楼梯"),
                       ("跨过障碍物", "跨过"), ("每隔五分钟拍一张照片", "每隔")):
        assert beyond_repertoire(text) == word, text
    for text in ("拿起灭火器", "去门口", "去大门口", "剪断电线", "向前走三米", "去a301拍照", "", "扔掉包裹",
                 "去楼梯口", "坐电梯上五楼", "绕过障碍物继续前进"):
        assert beyond_repertoire(text) is None, text


def test_waiting_at_a_place_goes_there_first():
    """在a301等我, 先在a301待着, 在大厅原地待命: be there, then wait (it waited where it stood, a301
    lost); 在这里等我 waits where the robot is (its 这里 asked for a direction); 在那边等我 is as before."""
    def acts(text):
        c = parse(text)
        return [(a.verb, a.target and a.target.name) for a in c.actions], c.needs

    for text, place in (("在a301等我", "a301"), ("先在a301待着", "a301"), ("在大厅原地待命", "大厅"),
                        ("在a301停留十秒", "a301"), ("在大门口等着", "大门口")):
        assert acts(text) == ([("Move", place), ("Keep", None)], []), text
    for text in ("在这里等我", "在这里待命", "就在原地等着", "待着"):
        assert acts(text) == ([("Keep", None)], []), text
    assert acts("在那边等我") == acts("在那边等")


def test_the_probe_rod_is_the_speculum():
    """探杆, 探测杆: the speculum (用探杆检查门缝 looked at a thing named 探杆 in the 门缝)."""
    def acts(text):
        return [(a.verb, a.use, a.object and a.object.name, a.target and a.target.name) for a in parse(text).actions]

    assert acts("用探杆检查门缝") == [("Observe", "speculum", "门缝", None)]
    assert acts("把探测杆伸进门缝") == [("Stretch", "speculum", None, "门缝")]
    assert acts("收回探杆") == [("TakeBack", "speculum", None, None)]


def test_gaits_by_what_they_are_for():
    """稳定步态, 最稳的步态 (the wave gait, 1+5) and 快速步态 (the tripod, 3+3): 切换到稳定步态 was no order;
    换回原来的步态 is the robot's own gait (a walk back, asking which way)."""
    for text, gait in (("切换到稳定步态", "1+5"), ("换成快速步态", "3+3"), ("用最稳的步态前进", "1+5"),
                       ("换回原来的步态", "3+3"), ("恢复默认步态", "3+3")):
        assert [a.gait for a in parse(text).actions] == [gait], text
    assert parse("快速前进").actions[0].speed == {"level": "fast"}


def test_every_thing_of_a_kind_is_one_object_word():
    """所有危险品, 全部电线, 每个易燃物: the object 各X, which the planner takes in turn (所有 was dropped,
    so one was done); 所有房间 is still 各房间, and 全部 before no object is no object."""
    for text, verb, name in (("把所有危险品放进防爆罐", "Take", "各危险品"), ("剪断全部电线", "Cut", "各电线"),
                             ("把每个易燃物都放进防爆罐", "Take", "各易燃物"), ("看看所有的危险品", "Observe", "各危险品")):
        (a,) = parse(text).actions
        assert (a.verb, a.object.name) == (verb, name), text
    assert parse("检查所有房间").actions[0].target.name == "各房间"
    assert parse("全部拿起来").needs == ["object"]


def test_dou_after_the_thing_is_every_such_thing():
    """把电线都剪断 (都 after one thing word) cut one wire, 把房间都检查一遍 looked at a thing named
    房间都, and 把所有房间都检查一遍 / 把a301和a302都检查一遍 looked for a thing named after the rooms
    where it stands: every such thing, and the rooms are where to look. 把门都关上 is 关上门."""
    for text, verb, name in (("把电线都剪断", "Cut", "各电线"), ("把危险品都放进防爆罐", "Take", "各危险品"),
                             ("把包裹都拿起来", "PickUp", "各包裹")):
        a = parse(text).actions[0]
        assert (a.verb, a.object.name) == (verb, name), text
    for text, place in (("把房间都检查一遍", "各房间"), ("把所有房间都检查一遍", "各房间"), ("把房间都看一遍", "各房间"),
                        ("把a301和a302都检查一遍", "a301和a302")):
        (a,) = parse(text).actions
        assert (a.verb, a.object, a.target.name, a.target.relation) == ("Observe", None, place, "in"), text
    a = parse("把易燃物和危险品都放进防爆罐").actions[0]
    assert a.object.name == "易燃物和危险品"        # joined things are each said already
    assert beyond_repertoire("把门都关上") == "门关上"


def test_walking_sideways_says_which_side_or_asks():
    """横着走两米, 侧着走: a sideways walk with no side said needs one (it walked ahead); 向左横着走两米,
    侧着往右走一米, 向右侧移半米 walk to that side (向左横着走 looked for a thing named 左横)."""
    def acts(text):
        c = parse(text)
        return [(a.verb, a.direction, a.distance, a.target) for a in c.actions], c.needs

    assert acts("横着走两米") == ([("Move", None, {"m": 2}, None)], ["direction"])
    assert acts("侧身移动")[1] == ["direction"]
    assert acts("向前横移")[1] == ["direction"]      # ahead is no side
    for text, side, m in (("向左横着走两米", "left", 2), ("侧着往右走一米", "right", 1), ("向右侧移半米", "right", 0.5),
                          ("向左侧移动零点五米", "left", 0.5)):
        assert acts(text) == ([("Move", side, {"m": m}, None)], []), text
    assert acts("平移一米") == ([("Move", None, {"m": 1}, None)], [])     # 平移 is any way, ahead too
    words = json.loads(LEXICON_PATH.read_text(encoding="utf-8"))["sideways"]["words"]     # the corrector keeps them
    for w in words:
        said = w + "两米" if w.endswith("移") else w + "走两米"
        assert acts(said)[1] == ["direction"], said
        assert acts("向左" + said)[0][0][1] == "left", said


def test_floors_counted_from_where_the_robot_is():
    """上两层楼, 坐电梯下两层, 往上走一层: a Move up or down to N层, which the planner counts from the
    robot's floor (these were no order); 去三层 is floor 3."""
    for text, way, n in (("上两层楼", "up", "两层"), ("坐电梯下两层", "down", "两层"), ("往上走一层", "up", "一层"),
                         ("下楼两层", "down", "两层"), ("下一层楼", "down", "一层")):
        (a,) = parse(text).actions
        assert (a.verb, a.direction, a.target.name) == ("Move", way, n), text
    (a,) = parse("去三层").actions
    assert (a.direction, a.target.name) == (None, "三层")


def test_waiting_a_while_after_an_action_is_a_wait():
    """去a301等一会, 在走廊里等一会, 走到那里停一下: the robot waits there (a Keep: it was a Stop, and a
    Stop last in a Command waits not); 等一下, 先停一下, 哎停一下 alone still stop it."""
    def verbs(text):
        return [a.verb for a in parse(text).actions]

    assert verbs("去a301等一会") == ["Move", "Keep"]
    assert verbs("在走廊里等一会") == ["Move", "Keep"]
    assert verbs("后退一米,等一下") == ["MoveBack", "Keep"]
    assert verbs("向前走三米然后停一下然后左转") == ["Move", "Keep", "Turn"]
    for text in ("等一下", "先停一下", "哎停一下", "请稍等", "等一会儿", "等一下再说"):
        assert verbs(text) == ["Stop"], text
    assert verbs("前进两米然后停下") == ["Move", "Stop"]
    # 等一下再剪: a wait, then the cut (it was a halt, then the cut at once); 停一下再左转 halts what runs
    assert verbs("等一下再剪断电线") == ["Keep", "Cut"]
    assert verbs("稍等一下然后前进") == ["Keep", "Move"]
    assert verbs("停一下再左转") == ["Stop", "Turn"]


def test_carrying_a_thing_out_takes_it_out_and_sets_it_down():
    """把易燃物搬出去, 把危险品搬出a306, 把包裹带出房间: take it, leave, set it down (搬出去 was a Leave of
    a place named 易燃物); 拿出来 is still a TakeOut."""
    def acts(text):
        return [(a.verb, a.object and a.object.name, a.target and a.target.name) for a in parse(text).actions]

    assert acts("把易燃物搬出去") == [("PickUp", "易燃物", None), ("Leave", None, None), ("PutDown", None, None)]
    assert acts("把危险品搬出a306") == [("PickUp", "危险品", None), ("Leave", None, "a306"), ("PutDown", None, None)]
    assert acts("把包裹带出房间")[1] == ("Leave", None, "房间")
    assert acts("把钥匙从箱子里拿出来") == [("TakeOut", "钥匙", "箱子")]


def test_heights_the_probe_switched_the_door_gone_out_of_and_photos_sent():
    """降低高度 (a PutDown of a thing named 高度), 打开窥镜 (a Loosen) / 关闭窥镜 (no order), 出门左转
    (a Turn to a place named 门), 拍照发给我 (an Observe of a thing named 发), 波动步态 (2+4, not the wave)."""
    def acts(text):
        return [(a.verb, a.use, a.object and a.object.name, a.target and a.target.name, a.direction, a.gait)
                for a in parse(text).actions]

    assert acts("降低高度然后慢慢前进两米")[0] == ("PutDown", "body", None, None, None, None)
    assert acts("提高机身高度") == [("PutUp", "body", None, None, None, None)]
    assert acts("打开窥镜") == [("Stretch", "speculum", None, None, None, None)]
    assert acts("关闭探杆") == acts("收回窥镜") == [("TakeBack", "speculum", None, None, None, None)]
    assert [a[0] for a in acts("出门左转")] == ["Leave", "Turn"] and acts("出门左转")[1][4] == "left"
    assert [a[0] for a in acts("出门")] == ["Leave"]
    assert acts("拍一张照片发给我") == acts("拍照") and acts("拍照传回来") == acts("拍照")
    assert acts("换成波动步态") == [("Change", None, None, None, None, "1+5")]


def test_a_run_of_rooms_is_each_room_and_going_in_at_a_door_is_into_its_room():
    """依次检查a301到a305, 检查a301至303: each room of the run (it looked in a301, then at a thing named
    a305); a run across floors is as said. 走到a302门口然后进去: into a302 (it asked for a target)."""
    def targets(text):
        return [(a.verb, a.target and a.target.name) for a in parse(text).actions]

    assert targets("依次检查a301到a305") == [("Observe", f"a30{k}") for k in range(1, 6)]
    assert targets("检查a301至303") == [("Observe", f"a30{k}") for k in range(1, 4)]
    assert targets("检查a309到a501") == [("Observe", "a309"), ("Move", "a501")]     # two floors: no run
    for text, room in (("走到a302门口然后进去", "a302"), ("到会议室门口再进去", "会议室"), ("去a306门口然后进入", "a306")):
        c = parse(text)
        assert (c.actions[1].verb, c.actions[1].target.name, c.actions[1].target.relation, c.needs) == \
            ("MoveIn", room, "into", []), text
    assert parse("进去").needs == ["target"]


def test_stopping_here_or_at_a_place():
    """停在这里, 就在这停下: the Stop (这里 asked for a direction); 停在a301, 停到电梯口: go there (it was a
    Stop, the place lost). 身体前倾 and 抬头 are beyond the robot (抬头看看 looks)."""
    from interaction.language import beyond_repertoire

    for text in ("停在这里", "就在这停下", "在原地停住"):
        c = parse(text)
        assert ([a.verb for a in c.actions], c.needs) == (["Stop"], []), text
    for text, place in (("停在a301", "a301"), ("停到电梯口", "电梯口")):
        (a,) = parse(text).actions
        assert (a.verb, a.target.name) == ("Move", place), text
    assert verbs("暂停") == ["Stop"]
    assert beyond_repertoire("身体前倾") == "前倾" and beyond_repertoire("抬头") == "抬头"
    assert beyond_repertoire("抬头看看") is None and verbs("抬头看看") == ["Observe"]


def test_a_delay_said_first_waits_and_goods_are_the_worlds_things():
    """五秒后前进, 前进两米,五秒后左转: wait that long, then go on (the wait was dropped); 去a306中间 is
    a306 (中间 named nothing); 危险物品, 易燃物品 are the world's 危险品, 易燃物."""
    def acts(text):
        return [(a.verb, a.duration_s, a.object and a.object.name, a.target and a.target.name)
                for a in parse(text).actions]

    assert acts("五秒后前进") == [("Keep", 5, None, None), ("Move", None, None, None)]
    assert [a[:2] for a in acts("前进两米,十秒钟以后左转")] == [("Move", None), ("Keep", 10), ("Turn", None)]
    assert acts("去a306中间") == acts("去a306") and acts("到大厅中央") == acts("到大厅")
    assert acts("把所有危险物品放进防爆罐")[0][2] == "各危险品"
    assert acts("拿起易燃物品") == [("PickUp", None, "易燃物", None)]


def test_a_report_of_the_scene_looks_and_a_thing_is_held_up_in_the_arms():
    """报告前方情况, 汇报一下周围的情况: look (no order); 报告位置 stays the host's question. 抱起包裹 is a
    PickUp (no order); 把左手举起来 still lifts the limb."""
    from interaction.language import status_query, where_query

    for text in ("报告前方情况", "报告情况", "汇报一下周围的情况"):
        assert verbs(text) == ["Observe"], text
    # 报告一下你看到了什么 looked for a thing named 报告; 告诉我你看到了什么 and 你发现了什么 were no order
    for text in ("报告一下你看到了什么", "告诉我你看到了什么", "汇报你看到的东西", "你发现了什么"):
        assert [(a.verb, a.object) for a in parse(text).actions] == [("Observe", None)], text
    assert verbs("去a306，然后告诉我你发现了什么") == ["Move", "Observe"]
    assert where_query("报告位置") and status_query("报告状态")
    assert [(a.verb, a.object.name) for a in parse("抱起包裹").actions] == [("PickUp", "包裹")]
    assert [(a.verb, a.use) for a in parse("把左手举起来").actions] == [("PutUp", "left_limb")]


def test_keeping_on_a_way_goes_as_far_as_it_is_free():
    """一直往前走, 一直后退: a Move that way to the wall (it walked 1 m); 一直走到电梯 and 沿着走廊一直走
    keep their places."""
    def acts(text):
        return [(a.verb, a.direction, a.target and a.target.name) for a in parse(text).actions]

    assert acts("一直往前走") == acts("一直走") == [("Move", "forward", "墙边")]
    assert acts("一直后退")[0][1:] == ("backward", "墙边")
    assert acts("一直向左走") == [("Move", "left", "墙边")]
    assert acts("一直走到电梯")[0][2] == "电梯"
    assert acts("沿着走廊一直走")[0][2] == "尽头"


def test_a_direction_between_two_turns_half_way_first():
    """往右前方走三米, 向右后方退一米, 转向左前方, 看看左前方: 45° (135° behind) then the walk, the
    retreat facing forward, or the look (右前方 walked right; 左前方 was a place nobody knew);
    左前方的包裹 is the one on the left, and 左前腿 is still a leg."""
    def acts(text):
        return [(a.verb, a.direction, a.angle_deg, a.distance) for a in parse(text).actions]

    assert acts("往右前方走三米") == [("Turn", "right", 45, None), ("Move", "forward", None, {"m": 3})]
    assert acts("向右后方退一米") == [("Turn", "left", 45, None), ("MoveBack", "backward", None, {"m": 1})]
    assert acts("往右后方走一米") == [("Turn", "right", 135, None), ("Move", "forward", None, {"m": 1})]
    assert acts("转向左前方") == acts("面向左前方") == [("Turn", "left", 45, None)]
    assert verbs("看看左前方") == verbs("右前方有什么") == ["Turn", "Observe"]
    assert [(a.verb, a.object.name) for a in parse("左前方有人吗").actions[1:]] == [("Observe", "人")]
    obj = parse("检查左前方的包裹").actions[0].object
    assert (obj.name, obj.dir) == ("包裹", "left")
    assert [(a.verb, a.use) for a in parse("抬起左前腿").actions] == [("PutUp", "leg_1")]


def test_leaving_a_fire_is_no_order_to_fire():
    """离开火焰, 避开火焰: 开火 across 离开|火焰 is no beyond word (the host refused them: 机器人不会开火);
    打开门 still asks what the robot cannot do."""
    from interaction.language import beyond_repertoire

    for text in ("离开火焰", "避开火焰", "远离火焰", "靠近火焰"):
        assert beyond_repertoire(text) is None, text
    assert beyond_repertoire("打开门") == "开门" and beyond_repertoire("远离火焰然后开火") == "开火"
    assert verbs("离开火焰") == ["Leave"]


def test_cancelling_the_task_stops_and_the_way_back_is_the_way_come():
    """取消任务, 终止任务, 取消 (a PickUp of 消, or no order) stop; 原路返回 goes back to where the robot
    set out from (刚才的位置; it walked 1 m backward)."""
    for text in ("取消", "取消任务", "取消当前任务", "终止任务", "中止", "结束任务", "放弃任务", "停止执行"):
        assert verbs(text) == ["Stop"], text
    for text in ("原路返回", "沿原路返回", "按原路回去"):
        assert [(a.verb, a.target.name) for a in parse(text).actions] == [("Move", "刚才的位置")], text


def test_readying_a_tool_holds_it_out():
    """换上剪刀, 准备夹钳, 拿出剪子: the tools stay on their limbs, so this holds the tool out (no
    order; 拿出夹钳 needed an object); 使用剪刀剪断电线 keeps its tool for the cut."""
    for text, use in (("换上剪刀", "scissors"), ("准备夹钳", "clamp"), ("拿出剪子", "scissors"), ("准备好窥镜", "speculum")):
        assert [(a.verb, a.use) for a in parse(text).actions] == [("Stretch", use)], text
    assert [(a.verb, a.use, a.object.name) for a in parse("使用剪刀剪断电线").actions] == [("Cut", "scissors", "电线")]


def test_floors_by_number_stops_at_places_and_ways_by_way_of():
    """上五楼, 坐电梯下三楼 (no order), 从楼梯上五楼 (by the stairs); 在楼梯口停下 goes there (a Stop
    where it stood); 经过a303去a305 passes a303's door on the way (a305 was lost); 穿过走廊 walks it
    to its end; 通过门口进入a306 goes in."""
    def acts(text):
        return [(a.verb, a.target and a.target.name, a.target and a.target.in_) for a in parse(text).actions]

    assert acts("上五楼") == [("Move", "五楼", [])] and acts("上5楼") == [("Move", "5楼", [])]
    assert [a[1] for a in acts("坐电梯下三楼")] == ["三楼"]
    assert [a[1] for a in acts("从楼梯上五楼")] == ["楼梯", "五楼"]
    assert acts("在楼梯口停下") == [("Move", "楼梯口", [])]
    assert verbs("在这里停下") == verbs("在五秒后停下") == ["Stop"]
    assert acts("经过a303去a305") == [("Move", "门口", ["a303"]), ("Move", "a305", [])]
    assert [a[1] for a in acts("先经过大厅再去a305")] == ["大厅", "a305"]
    assert acts("穿过走廊") == [("Move", "尽头", [])]
    assert acts("通过门口进入a306") == [("MoveIn", "a306", [])]


def test_the_body_lowered_for_a_crouching_walk_and_the_head_stays():
    """低下身子, 伏低 lower the body (no order); 匍匐前进, 蹲着走两米 lower it, then walk (匍匐前进 walked
    standing; 猫着腰走 looked for a place 猫腰); 抬起头, 把头抬起来 ask what the robot cannot do (a
    PickUp of 头), while 抬起头看看 looks."""
    from interaction.language import beyond_repertoire

    for text in ("低下身子", "伏低", "趴下"):
        assert [(a.verb, a.use) for a in parse(text).actions] == [("PutDown", "body")], text
    for text in ("匍匐前进", "蹲着走两米", "猫着腰走", "趴着走"):
        (down, walk) = parse(text).actions
        assert (down.verb, down.use, walk.verb, walk.direction) == ("PutDown", "body", "Move", "forward"), text
    assert parse("蹲着走两米").actions[1].distance == {"m": 2}
    for text in ("抬起头", "低下头", "把头抬起来"):
        assert beyond_repertoire(text), text
    assert beyond_repertoire("抬起头看看") is None and verbs("抬起头看看") == ["Observe"]


def test_staying_watching_and_dashing():
    """去a306待一分钟 stays there 60 s (待 was lost); 转一圈看看 looks all round (it asked a direction);
    注意左边 looks left, 警戒 all round (no order); 向前冲 is fast forward; 安静地, 静静地 are manner."""
    def acts(text):
        return [(a.verb, a.duration_s, a.direction, a.target and a.target.name) for a in parse(text).actions]

    assert acts("去a306待一分钟") == [("Move", None, None, "a306"), ("Keep", 60, None, None)]
    assert acts("待十秒") == acts("等待十秒") == [("Keep", 10, None, None)]
    assert verbs("待命") == verbs("原地待命") == ["Keep"]
    assert verbs("转一圈看看") == verbs("环顾四周") == ["Observe"]
    assert verbs("原地转一圈") == ["Turn"] and parse("原地转一圈").needs == ["direction"]
    assert acts("注意左边") == [("Observe", None, "left", None)]
    assert verbs("警戒") == verbs("保持警戒") == ["Observe"]
    a = parse("往前冲三米").actions[0]
    assert (a.verb, a.direction, a.distance, a.speed) == ("Move", "forward", {"m": 3}, {"level": "fast"})
    assert acts("静静地前进") == acts("前进")


def test_coming_back_to_report_standing_somewhere_and_the_whole_floor():
    """去a303看看然后回来报告 comes back (报告 was a thing to walk back from); 站在电梯口 goes there and
    站在原地不动 stops (no order); 搜索整层楼, 把这层楼都查一遍 look in every room (整层楼 was a place)."""
    assert verbs("去a303看看然后回来报告") == verbs("去a303看看然后回来汇报情况") == ["Move", "Observe", "MoveBack"]
    assert [(a.verb, a.target.name) for a in parse("站到电梯口").actions] == [("Move", "电梯口")]
    assert verbs("站在原地不动") == verbs("站在这里") == ["Stop"]
    for text in ("搜索整层楼", "把这层楼都查一遍", "检查整层楼"):
        assert [(a.verb, a.target and a.target.name) for a in parse(text).actions] == [("Observe", "各房间")], text


def test_questions_of_the_way_the_floor_and_the_clamp():
    """离a306还有多远, 到a306要多久, a306在几楼 ask the way (离a306还 was the place; 多久 a thing); 你在几楼
    asks where the robot is; 夹钳里有东西吗 asks its state (a look for 东西)."""
    from interaction.language import route_query, status_query, where_query

    for text in ("离a306还有多远", "到a306要多久", "去a306需要多长时间", "a306在几楼"):
        assert route_query(text) == "a306", text
    assert where_query("你在几楼") and where_query("你现在在哪个房间")
    # 现在朝哪个方向, 你面朝哪边: the heading, answered with the place (你面朝哪边 asked for a pointing)
    for text in ("现在朝哪个方向", "你面朝哪边", "头朝哪", "你的朝向是什么"):
        assert where_query(text), text
    assert not where_query("转向左边") and not where_query("朝左边走")
    for text in ("夹钳里有东西吗", "手里有东西吗", "有没有夹着东西"):
        assert status_query(text), text
    assert not status_query("前面有东西吗") and verbs("前面有东西吗") == ["Observe"]


def test_leading_looking_from_here_and_the_camera():
    """带我去a306 goes there (no order); 你能看到包裹吗 looks for it from here (it walked up to it);
    打开摄像头 looks (a Loosen of the camera); 停止录像 (a Stop), 放大, 关闭摄像头, 跟我来 ask what the
    robot cannot do (the camera streams all the time), while 把包裹放到大门口 and 拿起充电器 do not."""
    from interaction.language import beyond_repertoire

    assert [(a.verb, a.target.name) for a in parse("带我去a306").actions] == [("Move", "a306")]
    for text in ("你能看到包裹吗", "看得见包裹吗", "你看到包裹了吗"):
        assert [(a.verb, a.object.name) for a in parse(text).actions] == [("Observe", "包裹")], text
    assert verbs("打开摄像头") == ["Observe"]
    for text, word in (("放大", "放大画面"), ("关闭摄像头", "关闭摄像头"), ("跟我来", "跟我来"), ("去充电", "去充电"),
                       ("停止录像", "停止录像"), ("放大看看", "放大画面"), ("放大照片", "放大照片"),
                       ("手腕转九十度", "手腕转"), ("转一下手腕", "转一下手腕"),
                       ("把箱子里的东西倒出来", "倒出来")):          # a Leave of a thing named 东西
        assert beyond_repertoire(text) == word, text      # 放大看看 was a Take, then a look
    for text in ("把包裹放到大门口", "把包裹放大门口", "拿起充电器", "初始化"):
        assert beyond_repertoire(text) is None, text
    assert verbs("初始化") == verbs("复位")


def test_carrying_and_throwing_away_say_a_thing():
    """搬箱子, 用两只手搬包裹 pick up (no order); 把包裹扔了 sets it down (no order)."""
    assert [(a.verb, a.object.name) for a in parse("搬箱子").actions] == [("PickUp", "箱子")]
    assert [a.verb for a in parse("用两只手搬包裹").actions] == ["PickUp"]
    assert [(a.verb, a.object.name) for a in parse("把包裹扔了").actions] == [("PutDown", "包裹")]


def test_about_after_a_measure_is_no_side():
    """前进两米左右, 右转三十度左右: 左右 after a measure is "about" (前进两米左右 walked left with no
    distance, 右转三十度左右 turned left)."""
    def acts(text):
        return [(a.verb, a.direction, a.angle_deg, a.distance, a.duration_s) for a in parse(text).actions]

    assert acts("前进两米左右") == [("Move", "forward", None, {"m": 2}, None)]
    assert acts("右转三十度左右") == [("Turn", "right", 30, None, None)]
    assert acts("等十秒左右") == [("Keep", None, None, None, 10)]
    assert parse("转个三十度左右").needs == ["direction"]
    assert verbs("往回转") == verbs("向回拐") == ["TurnAround"]


def test_out_of_a_place_and_turning_at_one():
    """出了a306左转 leaves a306, then turns (a Turn to a place); 在走廊尽头左转 goes there, then turns
    (找不到走廊尽头); 在这里左转 only turns."""
    def acts(text):
        return [(a.verb, a.direction, a.target and a.target.name) for a in parse(text).actions]

    assert acts("出了a306左转") == [("Leave", None, "a306"), ("Turn", "left", None)]
    assert acts("在走廊尽头左转") == [("Move", None, "走廊尽头"), ("Turn", "left", None)]
    assert acts("在a301门口右拐") == [("Move", None, "门口"), ("Turn", "right", None)]
    assert acts("在这里左转") == [("Turn", "left", None)]


def test_the_room_next_door_and_across_are_one_place_word():
    """去隔壁房间, 检查对面的房间, 去旁边那间屋: one place word planning resolves (对面的房间 was a bare
    房间)."""
    for text, name in (("去隔壁房间", "隔壁房间"), ("检查对面的房间", "对面房间"), ("去旁边那间屋", "隔壁房间"),
                       ("去隔壁看看", "隔壁房间")):
        assert parse(text).actions[0].target.name == name, text


def test_looking_for_people_and_rescuing_them():
    """找人, 寻找幸存者 look for them (a place named 人, or 幸存者, was looked for); 去a306救人 asks what
    the robot cannot do (a walk to a thing named 救人)."""
    from interaction.language import beyond_repertoire

    for text, who in (("找人", "人"), ("寻找人", "人"), ("寻找幸存者", "幸存者"), ("搜救被困人员", "被困人员")):
        assert [(a.verb, a.object and a.object.name) for a in parse(text).actions] == [("Observe", who)], text
    assert beyond_repertoire("去a306救人") == "救人" and beyond_repertoire("寻找人员") is None


def test_stepping_in_place_and_shaking_are_beyond_and_steady_stops():
    from interaction.language import beyond_repertoire

    for text in ("原地踏步", "抖一抖", "晃一下", "跳舞"):
        assert beyond_repertoire(text), text
    assert verbs("稳住") == verbs("站稳") == ["Stop"]


def test_before_that_first_and_nearer():
    """剪断电线以前先拍照 looks first (it cut first); 再近一点, 再远一点 step ahead or back (no order)."""
    assert verbs("剪断电线以前先拍照") == ["Observe", "Cut"]
    assert verbs("去a306之前先左转") == ["Turn", "Move"]
    assert verbs("进去之前先看看") == ["Observe", "MoveIn"]
    for text, way in (("再近一点", "forward"), ("再远一点", "backward"), ("近一点", "forward")):
        (a,) = parse(text).actions
        assert (a.direction, a.distance) == (way, {"amount": "little"}), text


def test_bringing_a_thing_over_comes_back_with_it():
    """把包裹拿过来, 把包裹带回来, 把a302的包裹拿到这里来: pick it up and come back (the robot stayed by
    the 包裹; 这里 asked for a pointing); 离我最近的包裹 is the nearest (no order)."""
    for text in ("把包裹拿过来", "把包裹带回来", "把a302的包裹拿到这里来", "把包裹给我拿过来"):
        assert [(a.verb, a.object and a.object.name) for a in parse(text).actions] == \
            [("PickUp", "包裹"), ("MoveBack", None)], text
    assert parse("把a302的包裹拿到这里来").actions[0].object.at.name == "a302"
    assert [(a.verb, a.object.name) for a in parse("拿起离我最近的包裹").actions] == [("PickUp", "包裹")]


def test_the_limb_on_a_side_and_gaits_said_either_way_round():
    """把右边的手臂抬起来 lifts the right limb (it picked up a thing named 臂), 左边那只手臂 is the left
    limb (not a pointing at a 手臂); 四加二步态 is the 2+4 gait and 五加一 the 1+5 (a thing named 四加)."""
    for text, verb, use in (("把右边的手臂抬起来", "PutUp", "right_limb"), ("把左边那只手臂放下", "PutDown", "left_limb"),
                            ("左侧机械臂伸出去", "Stretch", "left_limb")):
        cmd = parse(text)
        assert [(a.verb, a.use, a.object) for a in cmd.actions] == [(verb, use, None)] and cmd.deixis is None, text
    assert parse("用右边的胳膊剪断电线").actions[0].use == "right_limb"
    assert parse("把左边的东西拿起来").actions[0].object.dir == "left"     # a side of a thing stays one
    for text, gait in (("用四加二步态前进三米", "2+4"), ("换成五加一步态", "1+5"), ("切换到4+2步态", "2+4"),
                       ("二加四步态", "2+4")):
        assert [a.gait for a in parse(text).actions if a.gait] == [gait], text
    assert parse("用四加二步态前进三米").actions[-1].target is None


def test_a_steadier_or_faster_gait():
    """换一个稳一点的步态 is the 1+5 gait and 快一点的步态 the 3+3 (no instruction, before)."""
    assert [a.gait for a in parse("换一个稳一点的步态").actions] == ["1+5"]
    assert [a.gait for a in parse("换成快一点的步态").actions] == ["3+3"]
    assert [a.gait for a in parse("用更稳的步态前进两米").actions] == ["1+5"]


def test_where_said_short_and_the_battery_asked_after():
    """现在在哪, 在哪里 (said to the robot), 你到哪了 ask where it is; 还有多少电, 电量多少 its state
    (no instruction, before); a place's whereabouts (a301在哪里) stay a question of the way."""
    from interaction.language import route_query, status_query, where_query

    for text in ("现在在哪", "在哪里", "你到哪了", "走到哪里了"):
        assert where_query(text) and route_query(text) is None, text
    for text in ("还有多少电", "电量多少", "电池电量怎么样"):
        assert status_query(text) and not where_query(text), text
    assert route_query("a301在哪里") == "a301" and not where_query("a301在哪里")
    assert not where_query("在哪里拿") and not status_query("电量")


def test_the_lights_are_beyond_the_robot_but_a_lamp_is_a_thing():
    """把灯打开, 关掉灯: the robot has no lights (打开 was a Loosen of a thing named 灯); 拿起台灯 is a command."""
    from interaction.language import beyond_repertoire

    for text in ("把灯打开", "关掉灯", "开灯", "把灯关上"):
        assert beyond_repertoire(text), text
    assert beyond_repertoire("把台灯拿起来") is None


def test_the_nearest_room_is_one_place_word():
    """去最近的房间, 进入离你最近的那个房间: 近处房间, which planning finds (最近的 was dropped); the
    nearest thing stays the thing (最近的可疑包裹)."""
    for text in ("去最近的房间", "进入离你最近的那个房间", "检查最近的房间"):
        assert parse(text).actions[0].target.name == "近处房间", text
    assert parse("去最近的可疑包裹那里").actions[0].target.name == "可疑包裹"
    for text in ("去下一个房间", "进入下一间", "检查下个房间"):      # the nearest ahead (去下一间 walked down)
        t = parse(text).actions[0].target
        assert (t.name, t.dir) == ("近处房间", "forward"), text
        assert parse(text).actions[0].direction is None, text


def test_going_there_fast_is_a_walk_with_a_speed_not_a_speed_change():
    """快速去那边 (the fusion eval's first instruction), 慢慢去那边, 快速移动到a301: a walk at that speed,
    the pointing or the place saying where (they were IncreaseSpeed, or IncreaseSpeed and a walk);
    a bare 快走 is still the speed change."""
    for text, level in (("快速去那边", "fast"), ("慢慢去那边", "slow"), ("快速地移动到那边", "fast")):
        cmd = parse(text)
        assert [(a.verb, a.speed) for a in cmd.actions] == [("Move", {"level": level})], text
        assert cmd.needs == ["direction"] and cmd.deixis.pos == "pronoun", text
    assert [(a.verb, a.speed, a.target.name) for a in parse("快速移动到a301").actions] == \
        [("Move", {"level": "fast"}, "a301")]
    assert [a.verb for a in parse("快走").actions] == ["IncreaseSpeed"]
    assert [a.verb for a in parse("慢点走").actions] == ["ReduceSpeed"]


def test_a_bare_room_number_after_going_and_a_bare_turn_number():
    """去306, 进入三零六, 检查502然后回来: the room with those digits (it asked which way); 前进306 is no
    entering, and a number no room has stays unread; 左转九十, 右转45 turn that many degrees (a place
    named 九十); 左转一下 and 右转三圈 keep their own reading."""
    for text, room in (("去306", "a306"), ("进306", "a306"), ("去三零六", "a306"), ("检查502然后回来", "a502")):
        assert parse(text).actions[0].target.name == room, text
    assert parse("前进306").actions[0].target.name != "a306"
    assert parse("去999").needs == ["direction"]
    for text, way, angle in (("左转九十", "left", 90), ("右转45", "right", 45), ("向左转三十然后前进", "left", 30)):
        a = parse(text).actions[0]
        assert (a.verb, a.direction, a.angle_deg, a.target) == ("Turn", way, angle, None), text
    assert parse("左转一下").actions[0].angle_deg is None
    assert parse("右转三圈").actions[0].angle_deg == 1080


def test_opening_a_thing_is_beyond_the_robot_but_opening_a_tool_is_not():
    """打开包裹, 把包裹打开看看: the robot cannot open a thing (打开 was a Loosen, which lets go of what
    the clamp holds: 拿起包裹然后打开包裹 dropped it); 打开夹钳 and 把剪刀打开 open a tool, and 松开包裹
    lets go of it."""
    from interaction.language import beyond_repertoire

    for text, said in (("打开包裹", "打开包裹"), ("把包裹打开看看", "打开包裹"), ("拿起包裹然后打开包裹", "打开包裹"),
                       ("打开那个箱子", "打开箱子"), ("去a301打开一下包裹", "打开包裹")):
        assert beyond_repertoire(text) == said, text
    for text in ("打开夹钳", "把剪刀打开", "松开包裹", "张开夹钳", "打开一下夹钳", "剪开红线"):
        assert beyond_repertoire(text) is None, text


def test_moving_a_thing_aside_looking_everywhere_and_turning_a_thing_over():
    """移开那个箱子, 挪开箱子 move it out of the way (a walk to it), as 把箱子挪开 did; 往左挪开一点 is the
    robot stepping aside; 到处看看 is a look all round (到 was a walk asking which way); 把包裹翻过来
    is beyond the robot (a walk to the 包裹)."""
    from interaction.language import beyond_repertoire

    for text in ("移开那个箱子", "挪开箱子", "把箱子移开"):
        assert [(a.verb, a.object.name) for a in parse(text).actions] == [("PickUp", "箱子")], text
    assert [(a.verb, a.direction) for a in parse("往左挪开一点").actions] == [("Move", "left")]
    assert [a.verb for a in parse("到处看看").actions] == ["Observe"] and parse("到处看看").needs == []
    assert beyond_repertoire("把包裹翻过来") and beyond_repertoire("翻开包裹")


def test_on_the_table_said_short():
    """拿起桌上的瓶子, 放在桌上: the 桌子 (上 was a direction up, or 桌上 a thing of its own)."""
    a = parse("拿起桌上的瓶子").actions[0]
    assert (a.verb, a.object.name, a.object.dir, a.object.at.name, a.object.at.relation) == \
        ("PickUp", "瓶子", None, "桌子", "on")
    assert parse("把瓶子放在桌上").actions[0].target.name == "桌子"
    assert parse("检查桌下").actions[0].target.name == "桌子"


def test_ahead_said_as_qiantou_and_a_speed_verb_before_its_value():
    """往前头走三步, 往后头退两步: ahead and behind (a thing named 头 was walked to); 放慢速度到五十 and
    加快速度到一百 set that speed (it walked to a thing named 五十)."""
    a = parse("往前头走三步").actions[0]
    assert (a.verb, a.direction, a.distance, a.target) == ("Move", "forward", {"steps": 3}, None)
    a = parse("往后头退两步").actions[0]
    assert (a.verb, a.direction, a.target) == ("MoveBack", "backward", None)
    assert [(a.verb, a.speed) for a in parse("放慢速度到五十").actions] == [("ReduceSpeedTo", {"mm_s": 50})]
    assert [(a.verb, a.speed) for a in parse("加快速度到一百").actions] == [("IncreaseSpeedTo", {"mm_s": 100})]
    a = parse("向左转四十五度角").actions[0]          # the angle: a thing named 角 was turned to
    assert (a.verb, a.direction, a.angle_deg, a.target) == ("Turn", "left", 45, None)
    assert parse("去墙角").actions[0].target.name == "墙角"


def test_where_it_began_going_round_furniture_and_once_there():
    """回到刚开始的地方 is the 起点 (a thing named 方); 绕开桌子走到a305 goes to a305 (it walked to the
    桌子), while 避开火焰然后… keeps its Leave; 走到门口的时候停下 goes there, then stops (a thing named
    时候), and 经过a303的时候停一下 waits there."""
    for text in ("回到刚开始的地方", "回到开始的位置", "返回一开始的地方"):
        assert parse(text).actions[0].target.name == "起点", text
    assert [(a.verb, a.target.name) for a in parse("绕开桌子走到a305").actions] == [("Move", "a305")]
    assert [a.verb for a in parse("避开火焰然后去a302").actions] == ["Leave", "Move"]
    # past what is in the way, the walk said after it (前进 was 进 into nowhere, 障碍物 a thing to find)
    for text, want in (("绕过障碍物继续前进", [("Move", "forward", None)]), ("避开障碍物向前走", [("Move", "forward", None)]),
                       ("绕过箱子前进三米", [("Move", "backward", None), ("Move", "forward", {"m": 3})]), ("躲开路障然后左转", [("Turn", "left", None)])):
        assert [(a.verb, a.direction, a.distance) for a in parse(text).actions] == want, text
    assert [(a.verb, a.target and a.target.name) for a in parse("走到门口的时候停下").actions] == \
        [("Move", "门口"), ("Stop", None)]
    assert [(a.verb, a.target and a.target.name) for a in parse("经过a303的时候停一下").actions] == \
        [("Move", "a303"), ("Keep", None)]


def test_over_there_at_a_pace_both_arms_and_an_arm_reset():
    """慢慢走过去 walks over there slowly, the way left to a pointing (it was a speed change alone);
    把两个手臂放下 lowers both (a thing named 臂 was put down); 右臂复位 lowers that arm (no action)."""
    for text, level in (("慢慢走过去", "slow"), ("快速走过去", "fast")):
        cmd = parse(text)
        assert [(a.verb, a.speed) for a in cmd.actions] == [("Move", {"level": level})], text
        assert cmd.needs == ["direction"], text
    for text in ("把两个手臂放下", "两个手臂放下"):
        assert [(a.verb, a.use, a.object) for a in parse(text).actions] == \
            [("PutDown", "left_limb", None), ("PutDown", "right_limb", None)], text
    assert [(a.verb, a.use) for a in parse("右臂复位").actions] == [("PutDown", "right_limb")]
    assert [a.use for a in parse("双臂归位").actions] == ["left_limb", "right_limb"]


def test_looking_round_and_doors_and_pulling_are_beyond():
    """看看四周 is a look all round (a thing named 四周 was looked for); 关上门 and 把电线拉出来 are
    beyond the robot (no action, or an empty plan sent as done)."""
    from interaction.language import beyond_repertoire

    for text in ("看看四周", "观察一下周围的情况"):
        assert [(a.verb, a.object) for a in parse(text).actions] == [("Observe", None)], text
    assert parse("看看周围有没有人").actions[0].object.name == "人"
    for text in ("关上门", "把门关上", "把电线拉出来", "拔掉电线"):
        assert beyond_repertoire(text), text


def test_rooms_and_doors_counted_are_one_place_word_with_a_side():
    """进入右边第二个房间, 去第三个房间, 走到第二个门口: 第二近处房间 on that side (ahead when none is said),
    and its 门口 for a door (the side was the walk's way, the count dropped or a place named 第三)."""
    for text, name, side in (("进入右边第二个房间", "第二近处房间", "right"), ("去左边的第一个房间", "近处房间", "left"),
                             ("检查第四个房间", "第四近处房间", "forward"), ("走到第二个门口", "第二近处房间门口", "forward"),
                             ("去右手边第一个门", "近处房间门口", "right"), ("进入左侧第2间房间", "第二近处房间", "left")):
        a = parse(text).actions[0]
        assert (a.target.name, a.target.dir, a.direction) == (name, side, None), text


def test_a_look_done_then_the_next_and_out_after_a_cut():
    """检查完毕返回, 检查完后离开: the look, then the next (a thing named 完毕 or 完后 was looked for);
    检查完a301再去a302 keeps its place; 任务完成回来吧 comes back (it walked to a thing named 任务); 把电线
    剪断后退出房间 cuts, then leaves the room (后退 walked back to a place named 出房间)."""
    for text, want in (("检查完毕返回", ["Observe", "MoveBack"]), ("检查完后离开", ["Observe", "Leave"]),
                       ("搜索完毕返回起点", ["Observe", "MoveBack"]), ("任务完成回来吧", ["MoveBack"])):
        cmd = parse(text)
        assert [a.verb for a in cmd.actions] == want, text
        assert all(a.object is None and (a.target is None or a.target.name == "起点") for a in cmd.actions), text
    assert parse("检查完a301再去a302").actions[0].target.name == "a301"
    assert parse("任务完成").error == "no_action"
    assert [(a.verb, a.target and a.target.name) for a in parse("把电线剪断后退出房间").actions] == \
        [("Cut", None), ("Leave", "房间")]
    assert [(a.verb, a.distance) for a in parse("剪断电线后退一米").actions] == [("Cut", None), ("MoveBack", {"m": 1})]


def test_what_it_is_doing_how_long_is_left_and_where_this_is_are_questions():
    """你在干什么, 还要多久, 任务进度怎么样, 有没有故障: the state (the host adds the command under way);
    这是哪里, 这里是哪个房间: where (还要多久 was a walk, 有没有故障 a look for a thing named 故障)."""
    from interaction.language import status_query, where_query

    for text in ("你在干什么", "还要多久", "还要多久才能到", "任务进度怎么样", "有没有故障", "你还好吗", "现在在干嘛"):
        assert status_query(text) and not where_query(text), text
    for text in ("这是哪里", "这里是哪个房间", "这是几楼"):
        assert where_query(text) and not status_query(text), text
    assert not status_query("有没有人") and not status_query("你好")


def test_closely_retreating_fast_and_moving_a_thing_away():
    """靠近可疑包裹仔细观察一下 walks to the 可疑包裹 (a thing named 可疑包裹仔细); 快撤 and 赶紧撤退 back off
    fast (快撤 was no instruction); 转移可疑包裹 moves it away and 转移到a301 goes there (both were a
    turn, 转, asking which way); 把爆炸物转移到防爆罐 still carries it there."""
    assert [(a.verb, a.target and a.target.name) for a in parse("靠近可疑包裹仔细观察一下").actions] == \
        [("Move", "可疑包裹"), ("Observe", None)]
    for text in ("快撤", "赶紧撤退"):
        assert [(a.verb, a.speed) for a in parse(text).actions] == [("MoveBack", {"level": "fast"})], text
    assert [a.speed for a in parse("马上撤退").actions] == [None]        # at once, not fast
    assert [(a.verb, a.object.name) for a in parse("转移可疑包裹").actions] == [("PickUp", "可疑包裹")]
    assert [(a.verb, a.target.name) for a in parse("转移到a301").actions] == [("Move", "a301")]
    assert [(a.verb, a.object.name, a.target.name) for a in parse("把爆炸物转移到防爆罐").actions] == \
        [("Take", "爆炸物", "防爆罐")]


def test_walking_while_looking_and_a_turn_round_said_short():
    """一边走一边观察, 边走边看: ahead, looking (the walk asked which way); 转个圈 is a whole turn (the host
    then turns it left, as 原地转一圈), while 原地转圈 stays a turn of no size said (held-out gold)."""
    for text in ("一边走一边观察", "边走边看"):
        cmd = parse(text)
        assert [(a.verb, a.direction) for a in cmd.actions] == [("Move", "forward"), ("Observe", None)], text
        assert cmd.needs == [], text
    assert [(a.verb, a.angle_deg) for a in parse("原地转个圈").actions] == [("Turn", 360)]
    assert [(a.verb, a.angle_deg) for a in parse("原地转圈").actions] == [("Turn", None)]


def test_going_to_look_goes_where_the_look_is():
    """去看看a306, 去看一下a302里面有没有人, 去看看桌子下面: the walk goes to the place the look is about
    (it asked which way, or walked to a thing named 人); 去看看包裹 still walks to the 包裹, and 去看看那边
    still asks for a pointing."""
    for text, place in (("去看看a306", "a306"), ("去看一下a302里面有没有人", "a302"), ("去看看桌子下面有什么", "桌子")):
        cmd = parse(text)
        assert [(a.verb, a.target and a.target.name) for a in cmd.actions][0] == ("Move", place), text
        assert cmd.needs == [], text
    assert parse("去看看包裹").actions[0].target.name == "包裹"
    assert parse("去看看那边").needs == ["direction"]


def test_letting_go_and_setting_down_where_it_stands():
    """放手, 松手: the clamp lets go (放手 was a Take to a place named 手, 松手 no instruction); 把包裹放在
    原地 sets it down (a Take to nowhere, refused); 放到地面上 stays the corpus's Take to the 地面."""
    for text in ("放手", "松手", "拿起包裹然后放手"):
        assert [(a.verb, a.use) for a in parse(text).actions][-1] == ("Loosen", "clamp"), text
    assert [(a.verb, a.object.name) for a in parse("把包裹放在原地").actions] == [("PutDown", "包裹")]
    assert [(a.verb, a.target.name) for a in parse("把胶带放到地面上").actions] == [("Take", "地面")]


def test_a_way_then_again_keeps_its_way_and_walking_back_is_back():
    """向左再走两米 walks left (再 cut the clause: it walked 2 m ahead); 向左再转30度 turns left (it asked
    which way); 走回去 and 走回来 go back (the walk asked which way first)."""
    for text, verb, way in (("向左再走两米", "Move", "left"), ("往右再走一米", "Move", "right"),
                            ("向左再转30度", "Turn", "left"), ("往前接着走", "Move", "forward"),
                            ("向右先走三米", "Move", "right"), ("往左再稍微挪一点", "Move", "left")):
        cmd = parse(text)
        assert [(a.verb, a.direction) for a in cmd.actions] == [(verb, way)] and cmd.needs == [], text
    for text in ("走回去", "走回来"):
        assert [a.verb for a in parse(text).actions] == ["MoveBack"] and parse(text).needs == [], text
    # 往左手方向走两米: the left (the left limb walked ahead)
    assert [(a.verb, a.use, a.direction) for a in parse("往左手方向走两米").actions] == [("Move", None, "left")]


def test_after_ending_a_clause_is_no_way_backward():
    """前进两米后，左转 walked 2 m backward, 左转后再走两米 turned 180°, 拿起包裹后，左转 picked up a thing
    behind: 后 ending a clause (before a comma, 再, 然后) is "after". 退后, 往后, 然后 and 最后 keep theirs,
    and 发现可疑包裹后，剪断电线 is still an order on a condition."""
    from interaction.language import condition

    for text, want in (("前进两米后，左转", [("Move", "forward"), ("Turn", "left")]),
                       ("左转后再走两米", [("Turn", "left"), ("Move", None)]),
                       ("拿起包裹后，左转", [("PickUp", None), ("Turn", "left")]),
                       ("到达a306后，右转", [("Move", None), ("Turn", "right")]),
                       ("退后，再左转", [("MoveBack", "backward"), ("Turn", "left")])):
        assert [(a.verb, a.direction) for a in parse(text).actions] == want, text
    assert [a.target.name for a in parse("最后回到起点").actions] == ["起点"]
    assert condition("发现可疑包裹后，剪断电线").then == "剪断电线"


def test_before_with_first_puts_the_first_first():
    """剪断电线前先拍照 cut before the photo, 进入a306前，先观察一下 went in before looking, 左转前先停下
    turned "forward": 前 before 先 is "before" (之前), so the one said second is done first; 往前先走两米
    and 去门前先看看 keep their 前."""
    for text, want in (("剪断电线前先拍照", ["Observe", "Cut"]), ("进入a306前，先观察一下", ["Observe", "MoveIn"]),
                       ("左转前先停下", ["Stop", "Turn"]), ("进门前先看看", ["Observe", "MoveIn"])):
        assert [a.verb for a in parse(text).actions] == want, text
    assert [(a.verb, a.direction) for a in parse("左转前先停下").actions][1] == ("Turn", "left")
    assert [(a.verb, a.direction) for a in parse("往前先走两米").actions] == [("Move", "forward")]
    assert parse("去门前先看看").actions[0].target.name == "门前"


def test_looking_both_ways_is_a_look_round_and_turning_both_ways_a_little_each():
    """左右看看, 前后看看: a look all round (左右看看 looked left only); 左右转一下 turns a little left, then a
    little right (it turned left 90°); 向前走两米左右 keeps its 左右 as "about"."""
    for text in ("左右看看", "前后看看"):
        assert [(a.verb, a.direction) for a in parse(text).actions] == [("Observe", None)], text
    assert [(a.verb, a.direction, a.distance) for a in parse("左右转一下").actions] == \
        [("Turn", "left", {"amount": "little"}), ("Turn", "right", {"amount": "little"})]
    assert [(a.direction, a.distance) for a in parse("向前走两米左右").actions] == [("forward", {"m": 2})]


def test_the_next_step_is_next_not_a_step():
    """下一步去a306, 然后下一步左转: next (a Move and a Turn carried a distance of one step)."""
    for text, verb in (("下一步去a306", "Move"), ("然后下一步左转", "Turn")):
        assert [(a.verb, a.distance) for a in parse(text).actions] == [(verb, None)], text


def test_a_spot_told_by_what_is_there_or_what_it_is_like():
    """去着火的地方 goes to the fire and 去有危险品的地方 to the 危险品 (the 地 of 地方 was dropped as the
    adverb's 地: a thing named 方 in a place named 火); 去安全的地方 is a spot named whole, so the
    planner says it knows none (找不到方); 剪一刀 asks what to cut (a thing named 刀); 放大看看 zooms."""
    for text, name in (("去着火的地方", "火焰"), ("走到冒烟的地方", "火焰"), ("去有危险品的地方看看", "危险品"),
                       ("去安全的地方", "安全的地方"), ("把包裹放到安全的地方", "安全的地方")):
        t = parse(text).actions[-1 if text.startswith("把") else 0].target
        assert (t.name, t.in_) == (name, []), text
    assert parse("回到刚才的地方").actions[0].target.name == "刚才的地方"
    assert parse("去那个地方").needs == ["direction"]
    assert parse("剪一刀").needs == ["object"] and parse("把电线剪两刀").actions[0].object.name == "电线"
    assert parse("用剪刀剪断电线").actions[0].use == "scissors"


def test_a_numbered_list_of_orders():
    """1.前进两米 2.左转 walked to a place named 2; 第一步前进两米，第二步左转 walked one step and turned
    to a thing named 第. The marks are the order said; a decimal (前进1.5米) is a number still."""
    want = [("Move", "forward", {"m": 2}), ("Turn", "left", None)]
    for text in ("1.前进两米 2.左转", "第一步前进两米，第二步左转", "一、前进两米 二、左转", "(1)前进两米 (2)左转"):
        assert [(a.verb, a.direction, a.distance) for a in parse(text).actions] == want, text
    assert parse("前进1.5米").actions[0].distance == {"m": 1.5}
    assert parse("去第三个房间").actions[0].target.name == "第三近处房间"


def test_walking_until_a_thing_is_seen_walks_up_to_it():
    """一直走直到看到门, 走到看见门为止: up to the thing (a place named 看到门 or 看见门为止)."""
    for text, name, way in (("一直走直到看到门", "门", None), ("走到看见门为止", "门", None),
                            ("向前走直到发现包裹就停下", "包裹", "forward"), ("一直往前走，直到看到电梯为止", "电梯", "forward")):
        (a,) = parse(text).actions
        assert (a.verb, a.target.name, a.direction) == ("Move", name, way), text


def test_what_is_there_how_many_and_what_colour_are_looks():
    """那是什么 (with a pointing), 有几个危险品, 包裹是什么颜色: a look (they were no action); 这是什么
    stays small talk, as the corpus has it, and 有多少米 is no thing to count."""
    cmd = parse("那是什么？")
    assert [a.verb for a in cmd.actions] == ["Observe"] and cmd.needs == ["direction"]
    for text, thing in (("有几个危险品", "危险品"), ("数一下有几个人", "人"), ("一共有多少个包裹", "包裹"),
                        ("包裹是什么颜色", "包裹"), ("电线是红色的吗", "电线")):
        assert [(a.verb, a.object.name) for a in parse(text).actions] == [("Observe", thing)], text
    assert parse("这是什么").error == "no_action" and parse("有多少米").error == "no_action"


def test_not_this_but_that_is_that_alone():
    """不是左转是右转 turned left, then right; 不是去a306而是去a307 went to both."""
    for text, want in (("不是左转是右转", [("Turn", "right")]), ("不要左转，要右转", [("Turn", "right")]),
                       ("前进两米，不是左转是右转", [("Move", "forward"), ("Turn", "right")])):
        assert [(a.verb, a.direction) for a in parse(text).actions] == want, text
    assert [a.target.name for a in parse("不是去a306而是去a307").actions] == ["a307"]


def test_wait_till_i_come_back_is_a_wait():
    """等我回来: a wait (it was a wait, then a step back, 回来 read as the robot's)."""
    assert [a.verb for a in parse("等到我回来").actions] == ["Keep"]
    assert [a.verb for a in parse("在这里等我回来").actions] == ["Keep"]


def test_a_gait_change_that_names_no_gait_asks_for_it():
    """换个步态, 切换步态, 换成别的步态: a Change asking for its gait (they were no action); a gait
    named or described is the change, and 步态 alone is no instruction."""
    for text in ("换个步态", "切换步态", "换一下步态", "换成别的步态"):
        c = parse(text)
        assert [a.verb for a in c.actions] == ["Change"] and c.needs == ["gait"], text
    assert [a.gait for a in parse("换个更稳的步态").actions] == ["1+5"]
    assert parse("切换到2+4步态").needs == []
    assert parse("步态").error == "no_action" and parse("切换").error == "no_action"
    # the answer to 换成哪种步态？, typed as it is written
    assert [(a.verb, a.gait) for a in parse("2+4").actions] == [("Change", "2+4")]
    assert parse("1+1").error == parse("12").error == "no_action"


def test_a_thing_reported_is_the_thing_of_what_follows():
    """前方发现可疑物品，靠近观察 and 前面有个包裹，过去看看: up to the thing reported, and a look at it
    (they asked which way to walk, and looked at nothing); 拿起来 picks it up. A walk of its own
    measure, a pointing word (那边有个包裹: the pointing is the walk's) and an obstacle keep theirs."""
    def acts(text):
        c = parse(text)
        return [(a.verb, a.object and (a.object.name, a.object.dir), a.target and (a.target.name, a.target.dir))
                for a in c.actions], c.needs

    assert acts("前方发现可疑物品，靠近观察") == ([("Move", None, ("可疑物品", "forward")),
                                             ("Observe", ("可疑物品", "forward"), None)], [])
    assert acts("前面有个包裹，过去看看") == ([("Move", None, ("包裹", "forward")),
                                          ("Observe", ("包裹", "forward"), None)], [])
    assert acts("发现包裹然后拿起来") == ([("PickUp", ("包裹", None), None)], [])
    assert acts("前面有个包裹，向前走两米") == ([("Move", None, None)], [])
    assert acts("那边有个包裹，过去看看")[1] == ["direction"]
    assert acts("前方有障碍物，绕过去")[1] == ["direction"]
    assert acts("机器人指令：检查前方") == ([("Observe", None, None)], [])


def test_a_guard_to_stop_at_an_obstacle_is_the_walk_or_the_walk_to_the_wall():
    """向前走十米，遇到障碍就停下 walked ten metres and then to a thing named 障碍: the planner refuses
    a walk into a wall, so the guard says nothing more; 往前走，碰到墙就停 walks up to the wall."""
    def acts(text):
        return [(a.verb, a.direction, a.distance, a.target and a.target.name) for a in parse(text).actions]

    assert acts("向前走十米，遇到障碍就停下") == [("Move", "forward", {"m": 10}, None)]
    assert acts("往前走，遇到障碍物停下来") == [("Move", "forward", None, "墙边")]
    assert acts("后退，碰到墙就停") == [("MoveBack", "backward", None, "墙边")]
    assert acts("去a306，遇到障碍就停下") == [("Move", None, None, "a306")]


def test_a_command_withdrawn_is_a_stop_and_a_limb_withdrawn_is_drawn_back():
    """撤回上一条指令 drew a limb back upward, and 左臂撤回来 walked backward; 撤回来 alone is still the
    robot's retreat."""
    for text in ("撤回上一条指令", "撤销刚才的命令", "取消上一条指令"):
        assert [a.verb for a in parse(text).actions] == ["Stop"], text
    for text, use in (("左臂撤回来", "left_limb"), ("把剪刀撤回去", "scissors")):
        assert [(a.verb, a.use) for a in parse(text).actions] == [("TakeBack", use)], text
    assert [a.verb for a in parse("撤回来").actions] == ["MoveBack"]


def test_a_report_asked_for_is_no_second_order():
    """检查完报告情况 looked for a thing named 完, 到了a306告诉我 was no order, 向四周看看 looked for a
    thing named 四周: what the robot sees and where it is reach the console by themselves."""
    def acts(text):
        return [(a.verb, a.object and a.object.name, a.target and a.target.name) for a in parse(text).actions]

    assert acts("检查完报告情况") == [("Observe", None, None)]
    assert acts("检查完a306后汇报一下情况") == [("Observe", None, "a306")]
    assert acts("到了a306告诉我") == [("Move", None, "a306")]
    assert acts("向四周看看") == acts("朝周围观察一下") == [("Observe", None, None)]
    assert parse("到了告诉我").error == "no_action"


def test_walking_past_doors_goes_to_the_door_counted():
    """往前走过两个门然后右转 walked to a thing named 门: it is the walk to the second door ahead, as
    往前走到第二个门口 is; 向前走过三个房间 the third."""
    def targets(text):
        return [(a.verb, a.target and (a.target.name, a.target.dir)) for a in parse(text).actions]

    assert targets("往前走过两个门然后右转") == [("Move", ("第二近处房间门口", "forward")), ("Turn", None)]
    assert targets("向前走过三个房间") == [("Move", ("第三近处房间门口", "forward"))]
    assert targets("走过一个门") == targets("走过第一个门") == [("Move", ("近处房间门口", "forward"))]


def test_coming_back_after_going_somewhere_goes_back_to_where_the_robot_set_out():
    """前进三米然后回来, 去a306然后回来, 把包裹拿过来: after the robot went somewhere in the same
    instruction, 回来 (返回, 回去, 走回来, 撤回来) is a MoveBack to 刚才的位置 (it stepped a metre back
    from where it got to, for the walk). 后退 stays a step back, and so does a 回来 after a turn, after
    a limb's move, or said alone."""
    def back(text):
        a = parse(text).actions[-1]
        return a.verb, a.target and a.target.name

    for text in ("前进三米然后回来", "往前走五米再走回来", "前进三米然后返回", "前进三米然后退回去",
                 "去a306然后回来", "去a306然后撤回来", "检查a306然后回来", "把包裹拿过来", "去a303看看然后回来报告",
                 "出去然后回来"):
        assert back(text) == ("MoveBack", "刚才的位置"), text
    for text in ("去a306然后后退", "前进两米然后后退", "左转然后回来", "回来", "左臂向前移动然后回来", "掉头回去"):
        assert back(text) == ("MoveBack", None), text


def test_the_other_rooms_and_another_room():
    """检查其他房间, 剩下的房间也检查一下, 检查其余的所有房间有没有危险品: a tour of the rooms not yet
    been in (其他各房间, which the planner expands; it was no order, or a look at a room named 房间
    toward below for 剩下); 去别的房间看看 and 换个房间 go to the nearest other room."""
    def targets(text):
        return [(a.verb, a.target and a.target.name) for a in parse(text).actions]

    for text in ("检查其他房间", "剩下的房间也检查一下", "检查其余的房间", "其他房间都检查一下", "检查剩余的几个房间"):
        assert targets(text) == [("Observe", "其他各房间")], text
    c = parse("检查其他所有房间有没有危险品")
    assert [(a.verb, a.object.name, a.target.name) for a in c.actions] == [("Observe", "危险品", "其他各房间")]
    assert targets("去其他房间找包裹") == [("Move", "其他各房间"), ("Observe", None)]
    assert targets("去别的房间看看") == [("Move", "近处房间"), ("Observe", None)]
    assert targets("换个房间") == targets("去另一个房间") == [("Move", "近处房间")]
    assert targets("检查所有房间") == [("Observe", "各房间")]


def test_both_arms_down_walking_mode_and_the_way_it_faced():
    """把手臂都放下, 两个手臂都抬起来: both limbs (a thing named 手臂都 was put down or lifted);
    放下手臂 and 把机械臂放下, with no side, lower both; 恢复行走模式 (恢复六足行走, 回到行走模式) walks
    on six legs again: both limbs down (it was a walk asking which way); 回到原来的方向 (恢复之前的
    朝向) is the turn back, as 转回原来的方向 is."""
    def acts(text):
        return [(a.verb, a.use, a.object and a.object.name) for a in parse(text).actions]

    down = [("PutDown", "left_limb", None), ("PutDown", "right_limb", None)]
    for text in ("把手臂都放下", "把两个手臂都放下来", "手臂都放下", "放下手臂", "把机械臂放下", "放下胳膊",
                 "恢复行走模式", "恢复六足行走", "回到行走模式", "恢复行走状态"):
        assert acts(text) == down, text
    assert acts("把手臂都抬起来") == [("PutUp", "left_limb", None), ("PutUp", "right_limb", None)]
    assert acts("把左手臂放下") == [("PutDown", "left_limb", None)]
    assert acts("把右边的手臂放下") == [("PutDown", "right_limb", None)]      # its side kept
    for text in ("回到原来的方向", "恢复之前的朝向", "转回原来的方向"):
        c = parse(text)
        assert [a.verb for a in c.actions] == ["Turn"] and c.needs == ["direction"], text
        assert [(a.direction, a.angle_deg) for a in turn_back(c, parse("左转三十度")).actions] == [("right", 30)], text


def test_a_walk_number_and_this_or_that_room():
    """前进五, 往左走两: metres, as 左转九十 turns degrees (a walk to a thing named 五); 前进306 is still
    no distance. 这间, 那间 are demonstratives (离开这间屋子 left a thing named 屋子 pointed at with a
    pronoun): the room they qualify asks for its way, as 这个房间 does (the host reads 这个房间 of a
    look or a leave as the robot's room: dispatch.this_room)."""
    def walk(text):
        a = parse(text).actions[0]
        return a.verb, a.direction, a.distance and a.distance.get("m"), a.target

    assert walk("前进5") == ("Move", "forward", 5, None)
    assert walk("往左走两") == ("Move", "left", 2, None)
    assert walk("后退两") == ("MoveBack", "backward", 2, None)
    assert walk("向前走十二然后左转") == ("Move", "forward", 12, None)
    assert walk("前进五点五") == ("Move", "forward", 5.5, None)
    assert parse("前进306").actions[0].distance is None
    assert parse("左臂往左移五").actions[0].distance != {"m": 5}          # a limb's move: no metres
    for text, verb, room in (("检查这个房间", "Observe", "房间"), ("离开这间屋子", "Leave", "屋子"),
                             ("检查那间房间", "Observe", "房间")):
        c = parse(text)
        assert ([(a.verb, a.target.name) for a in c.actions], c.needs) == ([(verb, room)], ["target.dir"]), text
        assert c.deixis.pos == "adjective", text


def test_a_walk_until_the_wall_is_as_far_as_the_way_is_free():
    """往前走直到碰到墙, 前进直到遇到障碍物: a walk to the wall (墙边: planning walks as far as the way is
    free); it walked to a thing named 碰到墙."""
    for text, way in (("往前走直到碰到墙", "forward"), ("往左走直到碰到墙为止", "left"), ("前进直到遇到障碍物", "forward")):
        (a,) = parse(text).actions
        assert (a.verb, a.direction, a.target.name) == ("Move", way, "墙边"), text
    assert [a.verb for a in parse("往前走直到碰到墙然后左转").actions] == ["Move", "Turn"]


def test_along_the_wall_is_a_walk_forward_beside_it():
    """沿着墙走, 贴着左边的墙往前走, 靠墙走: a Move forward beside the wall, on the side said (planning
    keeps the robot beside it); it walked up to the wall ahead, or to a thing named 靠墙. 沿着墙走到
    a305 is not one (the way to a305); speech correction keeps the words as heard (墙 had become 前)."""
    from interaction.speech.correction import correct

    for text, side in (("沿着墙走", None), ("贴着左边的墙往前走", "left"), ("靠墙走", None),
                       ("顺着右侧的墙一直走", "right"), ("靠着墙走然后观察", None)):
        a = parse(text).actions[0]
        assert (a.verb, a.direction, a.target.name, a.target.relation, a.target.dir) == \
            ("Move", "forward", "墙", "beside", side), text
        assert correct(text).text == text
    assert [(a.verb, a.target.relation) for a in parse("沿着墙走到a305").actions][-1] == ("Move", "to")


def test_a_things_side_and_going_past_it_by_a_side():
    """走到箱子左边 is beside it, on its left (relation beside, left: planning finds the side); 向左走到
    箱子 stays a walk leftward up to it; 从右侧绕过防爆罐 goes by its right side, then past it."""
    (a,) = parse("走到箱子左边").actions
    assert (a.target.name, a.target.relation, a.direction) == ("箱子", "beside", "left")
    (a,) = parse("去防爆罐的右侧").actions
    assert (a.target.relation, a.direction) == ("beside", "right")
    (a,) = parse("向左走到箱子").actions
    assert (a.target.relation, a.direction) == ("to", "left")
    by, past = parse("从右侧绕过防爆罐").actions
    assert (by.target.relation, by.direction, past.target.name, past.direction) == ("beside", "right", "防爆罐", "backward")


def test_saying_the_way_is_clear_again_is_a_statement_not_an_order():
    """路通了, 障碍物搬走了, 清除障碍记录: the way near the robot is clear again; a302门口的路通了 at a
    place (3楼走廊 with its floor); 清除所有障碍记录 everywhere (the host reads them before it parses
    an instruction). 把障碍物搬走 (an order to the robot) and 路通了吗 (a question) are no such statement; speech correction keeps
    the words as heard (路都通了 had become 路抖动了)."""
    from interaction.language import Cleared, cleared_statement
    from interaction.speech.correction import correct

    for text in ("路通了", "路已经通了。", "前面的路通了", "那边的路又可以走了", "障碍物搬走了", "障碍物已经被清理干净了",
                 "障碍已清除", "路障清理干净了", "清除障碍记录", "现在没有障碍了", "路上的东西搬走了", "这里的路通了"):
        assert cleared_statement(text) == Cleared("near"), text
    for text, place in (("a302门口的路通了", "a302门口"), ("A302门口的障碍物没有了", "a302门口"),
                        ("走廊里的障碍物搬走了", "走廊"), ("三楼走廊的路通了", "三楼走廊")):
        assert cleared_statement(text) == Cleared("place", place), text
    for text in ("清除所有障碍记录", "所有障碍都清除了", "路都通了", "清空全部障碍纪录"):
        assert cleared_statement(text) == Cleared("all"), text
    for text in ("把障碍物搬走", "搬走障碍物", "清除障碍", "路通了吗", "这条路通向哪里", "去a306", "向前走",
                 "可以走了", "清除了"):       # 可以走了 alone is "go on"
        assert cleared_statement(text) is None, text
    for text in ("路都通了", "障碍已清除", "清除所有障碍记录", "a302门口的路通了"):
        assert correct(text).text == text
    # homophones put right: 清楚 (qīngchu) for 清除, 路同 for 路通
    for heard, said in (("障碍已经清楚了", "障碍已经清除了"), ("陆通了", "路通了"), ("前面的路同吗", "前面的路通吗")):
        assert correct(heard).text == said, heard
    assert cleared_statement("障碍已经清除了") == Cleared("near")


def test_asking_where_the_blockages_are_is_a_question():
    """地图上有哪些障碍, 哪里有障碍, 哪些路不通: a question for the map's blockages (it was no
    instruction, and 障碍在哪里 a route to a place named 障碍); the way ahead, an order to look for
    one and 路通了 are not it."""
    from interaction.language import ahead_query, blockages_query, cleared_statement

    for text in ("地图上有哪些障碍", "哪里有障碍", "障碍在哪里", "障碍物都在哪儿？", "记录了几处障碍", "有多少处障碍",
                 "哪些路不通", "列出所有障碍", "地图上有什么障碍物"):
        assert blockages_query(text) and not ahead_query(text) and cleared_statement(text) is None, text
    for text in ("前面有障碍吗", "看看有没有障碍物", "路通了", "绕过障碍物", "去a306", "有障碍就停下"):
        assert not blockages_query(text), text


def test_asking_whether_the_way_is_open_is_a_question():
    """前面的路通吗, 前方有障碍吗, 路通了吗: a question for the way ahead (the host answers from its map);
    去a306的路通吗, 到电梯走得通吗: a route question (it walked to a thing named 路通). 能去a306吗 stays a
    polite order, and 前面怎么走 names no place."""
    from interaction.language import ahead_query, route_query

    for text in ("前面的路通吗", "前方有障碍吗", "路通了吗", "这条路走得通吗", "前面能走吗", "前面有没有障碍物？"):
        assert ahead_query(text) and route_query(text) is None, text
    for text, place in (("去a306的路通吗", "a306"), ("到电梯走得通吗", "电梯"), ("a302门口的路通不通", "a302门口"),
                        ("去a306的路通了吗", "a306"), ("到a305过得去吗", "a305")):
        assert route_query(text) == place and not ahead_query(text), text
    assert route_query("能去a306吗") is None and verbs("能去a306吗") == ["Move"]
    assert route_query("前面怎么走") is None and not ahead_query("往前走") and not ahead_query("路通了")
    from interaction.language.pipeline import PASSABLE_ASKED      # the host answers these 能走通 first

    assert all(PASSABLE_ASKED.search(t) for t in ("去a306的路通吗", "到电梯走得通吗", "到a305过得去吗"))
    assert not any(PASSABLE_ASKED.search(t) for t in ("去通道怎么走", "去a306怎么走", "通道在哪里"))
