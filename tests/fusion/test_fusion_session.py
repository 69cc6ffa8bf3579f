"""InteractionSession: the window in time, modes and their switching, every dialogue act.

Runs the real language parser and the real posture vocabulary; only the clock
is the test's own, so timeouts are exact.
"""
import pytest

from interaction.fusion import EVENT_KINDS, InteractionSession, Mode
from interaction.postures.detection import PostureDetection


class Clock:
    def __init__(self, now=100.0):
        self.now = now

    def __call__(self):
        return self.now


@pytest.fixture
def clock():
    return Clock()


def session(clock, **kw):
    return InteractionSession(clock=clock, **kw)


def kinds(events):
    return [e.kind for e in events]


def only(events, kind="dispatch"):
    assert kinds(events) == [kind], [e.to_json() for e in events]
    return events[0]


# ---- fusion in time ---------------------------------------------------------------

def test_posture_before_the_utterance_fills_the_pronoun(clock):
    s = session(clock)
    assert s.on_posture("1Left", t=99.0) == []          # held for fusion, not dispatched
    clock.now = 101.0
    e = only(s.on_text("去那边", t0=100.0, t1=100.8))
    assert e.command.actions[0].direction == "left" and e.command.needs == []
    assert e.parsed.needs == ["direction"] and e.posture == "1Left"
    assert e.source == "speech" and e.mode is Mode.COMBINED


@pytest.mark.parametrize("t, fused", [(98.0, True), (97.99, False)])
def test_window_start_edge(clock, t, fused):
    s = session(clock)
    s.on_posture("1Right", t=t)
    clock.now = 101.0
    events = s.on_text("去那边", t0=100.0, t1=101.0)
    assert kinds(events) == (["dispatch"] if fused else ["ask"])


@pytest.mark.parametrize("t, fused", [(103.0, True), (103.01, False)])
def test_window_end_edge_when_the_transcript_comes_late(clock, t, fused):
    # ASR hands the text over 2.5 s after the utterance ended: the posture is already in the history.
    s = session(clock)
    clock.now = t
    s.on_posture("PalmRight", t=t)
    clock.now = 103.5
    events = s.on_text("去那边", t0=100.0, t1=101.0)
    assert kinds(events) == (["dispatch"] if fused else ["ask"])


def test_best_scoring_posture_in_the_window_wins(clock):
    s = session(clock)
    s.on_posture(PostureDetection("1Left", 0.6, [0, 0, 10, 10]), t=99.0)
    s.on_posture(PostureDetection("1Right", 0.9, [0, 0, 10, 10]), t=99.5)
    s.on_posture(PostureDetection("PalmLeft", 0.99, [0, 0, 10, 10]), t=90.0)   # outside
    e = only(s.on_text("去那边", t0=100.0, t1=100.5))
    assert e.command.actions[0].direction == "right"
    assert e.detection == {"posture": "1Right", "score": 0.9, "box": [0.0, 0.0, 10.0, 10.0], "hand": None}


def test_without_a_demonstrative_the_posture_changes_nothing(clock):
    s = session(clock)
    s.on_posture("1Left", t=99.5)
    e = only(s.on_text("向前快速走5米", t0=100.0, t1=100.5))
    assert e.command.actions[0].direction == "forward" and e.parsed is None


def test_adjective_fills_the_object_and_cutting_waits_for_ok(clock):
    s = session(clock)
    s.on_posture("1Right", t=99.5)
    e = only(s.on_text("剪断那边的电线", t0=100.0, t1=101.0), "confirm_request")
    assert e.text == "确认剪断电线？" and e.command.actions[0].object.dir == "right"
    d = only(s.on_posture("OK", t=101.5))
    assert d.command.actions[0].object.dir == "right" and d.source == "posture"
    assert s.pending is None


def test_confirmation_questions_name_the_thing_or_the_tool():
    from interaction.command import Action, Command
    from interaction.fusion import confirm_prompt, is_destructive
    from interaction.postures import posture_command

    assert confirm_prompt(posture_command("Spread")) == "确认松开夹钳？"
    assert confirm_prompt(posture_command("Victory")) == "确认松开剪刀？"
    assert confirm_prompt(posture_command("TwoTogether")) == "确认合上剪刀？"   # a tool-only Cut cuts nothing
    assert confirm_prompt(Command("剪断", [Action("Cut")])) == "确认剪断？"
    assert not is_destructive(posture_command("Fist")) and not is_destructive(posture_command("1Up"))


def test_destructive_confirmation_is_a_setting(clock):
    s = session(clock, confirm_destructive=False)
    s.on_posture("1Right", t=99.5)
    only(s.on_text("剪断那边的电线", t0=100.0, t1=101.0))


def test_utterance_without_times_is_taken_as_now(clock):
    s = session(clock)
    s.on_posture("PalmLeft", t=clock.now - 1.0)
    e = only(s.on_text("去那边"))
    assert e.command.actions[0].direction == "left"


# ---- asking for the missing posture ------------------------------------------------

def test_missing_posture_is_asked_for_and_the_answer_fills_it(clock):
    s = session(clock)
    a = only(s.on_text("去那里，然后剪断电线", t0=100.0, t1=101.0), "ask")
    assert a.text == "请指向目标方向" and a.awaiting == ["direction"]
    assert s.pending["stage"] == "ask"
    clock.now = 105.0
    c = only(s.on_posture("1Left", t=105.0), "confirm_request")   # the Cut still waits for a yes
    assert c.command.actions[0].direction == "left"
    assert c.parsed.needs == ["direction"]                        # the spoken Command, before the answer
    d = only(s.confirm())
    assert d.source == "console" and d.command.needs == []


def test_ask_times_out_with_a_reason(clock):
    s = session(clock, needs_timeout_s=10.0)
    only(s.on_text("去那边"), "ask")
    clock.now += 9.9
    assert s.tick() == []
    clock.now += 0.1
    r = only(s.tick(), "rejected")
    assert "超时" in r.text and "方向" in r.text and r.source == "timeout"
    assert s.pending is None
    assert s.on_posture("1Left", t=clock.now) == []       # too late: nothing is waiting now


def test_pinch_asks_again_and_restarts_the_wait(clock):
    s = session(clock, needs_timeout_s=10.0)
    only(s.on_text("去那边"), "ask")
    clock.now += 8.0
    again = only(s.on_posture("Pinch", t=clock.now), "ask")
    assert again.text == "请指向目标方向"
    clock.now += 8.0
    assert s.tick() == []
    clock.now += 2.0
    only(s.tick(), "rejected")


def test_pinch_with_nothing_pending_is_info(clock):
    only(session(clock).on_posture("Pinch", t=1.0), "info")


def test_ok_while_a_direction_is_missing_does_not_dispatch(clock):
    s = session(clock)
    only(s.on_text("去那边"), "ask")
    only(s.on_posture("OK", t=clock.now), "info")
    assert s.pending["stage"] == "ask"


def test_slot_no_posture_can_fill_is_rejected_at_once(clock):
    s = session(clock)
    r = only(s.on_text("剪断"), "rejected")
    assert "操作对象" in r.text
    r = only(s.on_text("换个步态"), "rejected")         # no pointing says a gait: how to say it
    assert "3+3、2+4 或 1+5" in r.text and "切换到2+4步态" in r.text


def test_non_instruction_is_rejected_and_keeps_the_question(clock):
    s = session(clock)
    only(s.on_text("去那边"), "ask")
    only(s.on_text("今天天气怎么样"), "rejected")
    assert s.pending["stage"] == "ask"
    only(s.on_posture("1Right", t=clock.now))


def test_new_command_supersedes_the_pending_one(clock):
    s = session(clock)
    only(s.on_text("去那边"), "ask")
    events = s.on_text("停下")
    assert kinds(events) == ["cancelled", "dispatch"]
    assert events[1].command.actions[0].verb == "Stop"


def test_asking_the_way_is_a_query_and_keeps_the_question(clock):
    """去a306怎么走: a query event with the Move that answers it (the text as asked); a pending
    question stays pending, and in posture mode speech is ignored as ever."""
    s = session(clock)
    only(s.on_text("去那边"), "ask")
    q = only(s.on_text("去a306怎么走"), "query")
    assert q.command.text == "去a306怎么走" and "a306" in q.text
    assert [(a.verb, a.target.name) for a in q.command.actions] == [("Move", "a306")]
    assert s.pending["stage"] == "ask"
    only(s.on_posture("1Right", t=clock.now))
    only(session(clock, mode=Mode.POSTURE).on_text("a306在哪里"), "info")


def test_asking_where_the_robot_is_is_a_where_event(clock):
    """你在哪里: a where event (the host answers from telemetry), the question as its command's
    text and no action; a pending question stays pending."""
    s = session(clock)
    only(s.on_text("去那边"), "ask")
    w = only(s.on_text("你在哪里"), "where")
    assert w.command.text == "你在哪里" and w.command.actions == [] and "位置" in w.text
    assert s.pending["stage"] == "ask"


def test_asking_whether_the_way_ahead_is_open_is_a_where_event(clock):
    """前面的路通吗: a where event (the host answers from its map); 去a306的路通吗 a route query."""
    s = session(clock)
    w = only(s.on_text("前面的路通吗"), "where")
    assert w.command.text == "前面的路通吗" and w.command.actions == [] and "前方" in w.text
    q = only(s.on_text("去a306的路通吗"), "query")
    assert q.command.actions[0].target.name == "a306"
    # 地图上有哪些障碍: where too (the host answers from the blockages), not a route to 障碍
    for text in ("地图上有哪些障碍", "障碍在哪里"):
        w = only(s.on_text(text), "where")
        assert w.command.actions == [] and "障碍" in w.text, text


def test_saying_the_way_is_clear_is_a_cleared_event(clock):
    """路通了, 那边的路又可以走了, 清除所有障碍记录: a cleared event (the host clears the blockages
    robots met), its command the words said with no action (那边 is asked for no pointing); a
    pending question stays pending; in posture mode speech is ignored as ever."""
    s = session(clock)
    only(s.on_text("去那边"), "ask")
    for text in ("路通了", "那边的路又可以走了", "清除所有障碍记录"):
        c = only(s.on_text(text), "cleared")
        assert c.command.text == text and c.command.actions == [] and not c.command.needs and "障碍" in c.text
    assert s.pending["stage"] == "ask"
    only(session(clock, mode=Mode.POSTURE).on_text("路通了"), "info")


def test_asking_for_the_robots_state_is_a_where_event_too(clock):
    """报告状态, 你拿着什么: a where event as 你在哪里 is (the host answers it with the state), with
    its own message; nothing is dispatched."""
    s = session(clock)
    for text in ("报告状态", "你拿着什么"):
        w = only(s.on_text(text), "where")
        assert w.command.text == text and w.command.actions == [] and "状态" in w.text


def test_asking_for_help_lists_what_to_say(clock):
    """帮助, 你能做什么: an info event with example commands; nothing is dispatched or rejected."""
    s = session(clock)
    for text in ("帮助", "你能做什么？", "help"):
        h = only(s.on_text(text), "info")
        assert "向前走1米" in h.text and "你在哪里" in h.text


def test_every_example_the_help_gives_is_understood():
    """Each example the help lists is a command the parser reads with nothing asked (the pointing
    one asks for its pointing), a question the host answers, a statement to it (路通了), or a dialogue
    act."""
    from interaction.fusion.session import help_text
    from interaction.language import (ahead_query, blockages_query, cleared_statement, condition, parse, route_query,
                                      status_query, where_query)

    said = help_text("帮助").split("：", 1)[1].split("；")[0]
    examples = [e.strip() for e in said.split("·")]
    assert len(examples) > 15
    for ex in examples:
        pointing = ex.endswith("（同时指向）")
        ex = ex.removesuffix("（同时指向）")
        if route_query(ex) or where_query(ex) or status_query(ex) or ahead_query(ex) or cleared_statement(ex) \
                or blockages_query(ex) \
                or condition(ex) \
                or ex in ("停止", "继续", "还要多久") \
                or ex.startswith("不对"):
            continue
        c = parse(ex)
        assert c.actions and not c.error and (c.needs in (["target.dir"], ["object.dir"]) if pointing else not c.needs), (ex, c)


def test_a_rule_for_walks_to_come_is_answered_not_sent(clock):
    """遇到障碍就停下 said alone (a walk to a thing named 障碍, then a stop): the robot's walks are
    checked against the map anyway, so an info event says so; after a walk it is part of it."""
    s = session(clock)
    for text in ("遇到障碍就停下", "碰到墙就停", "如果遇到障碍物就停下来"):
        assert "走不通就拒绝" in only(s.on_text(text), "info").text, text
    assert "dispatch" in [e.kind for e in s.on_text("向前走十米，遇到障碍就停下")]


# ---- dialogue acts ----------------------------------------------------------------

def test_thumbdown_cancels_and_then_there_is_nothing_to_confirm(clock):
    s = session(clock)
    assert only(s.on_text("张开夹钳"), "confirm_request").text == "确认松开夹钳？"
    c = only(s.on_posture("ThumbDown", t=1.0), "cancelled")
    assert c.command.actions[0].verb == "Loosen"
    only(s.on_posture("OK", t=2.0), "info")
    only(s.on_posture("ThumbDown", t=3.0), "info")


def test_confirmation_times_out(clock):
    s = session(clock, needs_timeout_s=10.0, confirm_timeout_s=3.0)
    only(s.on_text("张开夹钳"), "confirm_request")
    clock.now += 3.0
    r = only(s.tick(), "rejected")
    assert "确认超时" in r.text


def test_spoken_and_console_replies(clock):
    s = session(clock)
    only(s.on_text("张开夹钳"), "confirm_request")
    only(s.on_text("确认"))
    only(s.on_text("张开夹钳"), "confirm_request")
    only(s.on_text("取消"), "cancelled")
    only(s.on_text("张开夹钳"), "confirm_request")
    only(s.cancel(), "cancelled")
    only(s.confirm(), "info")
    only(s.on_text("确认"), "info")             # a bare reply is never an instruction
    only(s.on_text("好的。"), "info")


def test_cancel_with_nothing_pending_stops_what_the_robot_does(clock):
    """A spoken 取消 with nothing pending cancels the task under way: the Stop (it answered 没有可取消的
    指令 while the robot walked on). 算了 and ThumbDown with nothing pending still only answer."""
    s = session(clock)
    stop = only(s.on_text("取消"))
    assert [a.verb for a in stop.command.actions] == ["Stop"]
    assert [a.verb for a in only(s.on_text("取消任务")).command.actions] == ["Stop"]
    only(s.on_text("算了"), "info")
    only(s.on_posture("ThumbDown", t=1.0), "info")
    only(s.on_text("张开夹钳"), "confirm_request")
    only(s.on_text("取消"), "cancelled")


def test_an_order_on_a_condition_is_a_conditional_event_with_the_look(clock):
    """如果发现爆炸物就剪断电线: no confirmation for the cut yet, no dispatch of it: a ``conditional``
    event whose command is the look, under the words said (the host keeps the cut for later)."""
    s = session(clock)
    ev = only(s.on_text("如果发现爆炸物就剪断电线"), "conditional")
    assert ev.command.text == "如果发现爆炸物就剪断电线" and "爆炸物" in ev.text and "剪断电线" in ev.text
    assert [(a.verb, a.object.name) for a in ev.command.actions] == [("Observe", "爆炸物")]
    only(s.on_text("张开夹钳"), "confirm_request")
    assert kinds(s.on_text("要是没有人的话就进去")) == ["cancelled", "conditional"]   # it supersedes


def test_an_order_on_a_condition_looks_where_the_operator_points(clock):
    """如果那边有人就停下 with 1Right in the window: the look of the conditional event is to the right."""
    s = session(clock)
    s.on_posture("1Right", t=99.5)
    ev = only(s.on_text("如果那边有人就停下", t0=100.0, t1=100.8), "conditional")
    assert [(a.verb, a.direction, a.object.name) for a in ev.command.actions] == [("Observe", "right", "人")]
    assert ev.parsed.needs == ["direction"] and ev.posture == "1Right"


def test_an_order_on_a_condition_with_no_pointing_asks_for_one(clock):
    """如果那边有人就停下 with nothing pointed: the session asks which way, as for any command; the
    pointing that answers makes the conditional event, the condition kept; in speech mode a spoken
    direction answers; unanswered, it is rejected at the timeout."""
    s = session(clock)
    ask = only(s.on_text("如果那边有人就停下"), "ask")
    assert ask.awaiting == ["direction"] and s.pending["stage"] == "ask"
    ev = only(s.on_posture("1Left", t=clock.now), "conditional")
    assert [(a.verb, a.direction, a.object.name) for a in ev.command.actions] == [("Observe", "left", "人")]
    assert ev.condition.thing == "人" and ev.condition.then == "停下" and ev.posture == "1Left"
    assert ev.to_json()["condition"] == {"thing": "人", "then": "停下", "absent": False, "otherwise": ""}
    assert s.pending is None and s.last_command is None      # Rock repeats commands, not a look on a condition

    s.on_mode(Mode.SPEECH)
    only(s.on_text("如果那边有人就停下"), "ask")
    ev = only(s.on_text("右边"), "conditional")
    assert ev.command.actions[0].direction == "right" and ev.condition.then == "停下"

    only(s.on_text("如果那边有人就停下"), "ask")
    clock.now += 11.0
    assert only(s.tick(), "rejected").command.text == "如果那边有人就停下"


def test_rock_repeats_the_last_command(clock):
    s = session(clock)
    only(s.on_posture("Rock", t=1.0), "info")
    first = only(s.on_text("向前快速走5米"))
    again = only(s.on_posture("Rock", t=2.0))
    assert again.command.to_json() == first.command.to_json()
    assert s.last_command.to_json() == first.command.to_json()


def test_saying_repeat_does_what_rock_does(clock):
    """重复, 再来一次 (spoken or typed): the last dispatched command again, as the Rock posture; with
    none yet, an info; a sentence that says more (重复左转) is a command of its own."""
    s = session(clock)
    assert "可重复" in only(s.on_text("重复"), "info").text
    first = only(s.on_text("左转30度"))
    for text in ("再来一次", "重复上一个指令。"):
        assert only(s.on_text(text)).command.to_json() == first.command.to_json()
    assert only(s.on_text("向右转")).command.actions[0].direction == "right"


def test_saying_carry_on_asks_the_host_to_resume(clock):
    """继续, 接着走, 继续前进: a resume event (the host knows what a stop cut short; with no walk cut
    short, 继续走 and 继续前进 are the walks they say); 向前走两米 is an order."""
    s = session(clock)
    assert only(s.on_text("继续"), "resume").text == "继续刚才被停下的指令"
    assert only(s.on_text("恢复"), "resume").text == "继续刚才被停下的指令"
    for text in ("接着走。", "继续前进", "别停，继续走"):
        assert only(s.on_text(text), "resume").text.startswith("继续走"), text
    assert only(s.on_text("向前走两米")).command.actions[0].verb == "Move"


def test_rock_repeats_a_cut_only_after_a_new_confirmation(clock):
    s = session(clock)
    s.on_posture("1Right", t=clock.now)
    only(s.on_text("剪断那边的电线"), "confirm_request")
    only(s.on_posture("OK", t=clock.now + 0.5))
    only(s.on_posture("Rock", t=clock.now + 1.0), "confirm_request")


def test_thumbup_acknowledges_the_last_command(clock):
    s = session(clock)
    only(s.on_text("停下"))
    ack = only(s.on_posture("ThumbUp", t=1.0), "ack")
    assert ack.command.actions[0].verb == "Stop"



def test_a_correction_puts_right_the_command_waiting_else_asks_the_host(clock):
    """不对，是左边的 while 确认剪断电线？ waits: the cut of the left wire, asked again; a bare 不对 drops
    what waits; 不对，往左 while a pointing is awaited answers it; with nothing waiting, the host
    puts right what it sent (a correct event)."""
    s = session(clock)
    s.on_posture("1Right", t=clock.now)
    only(s.on_text("剪断那边的电线"), "confirm_request")
    events = s.on_text("不对，是左边的")
    assert kinds(events) == ["cancelled", "confirm_request"]
    assert events[1].command.actions[0].object.dir == "left" and events[1].command.text == "不对，是左边的"
    only(s.on_text("不对"), "cancelled")
    assert s.pending is None
    clock.now += 60         # the pointing is long gone
    only(s.on_text("去那边"), "ask")
    moved = only(s.on_text("不对，往左"))
    assert [(a.verb, a.direction) for a in moved.command.actions] == [("Move", "left")]
    assert only(s.on_text("不对，是a307"), "correct").text == "更正上一条指令"
    assert only(s.on_text("错了"), "correct").text == "更正上一条指令"

# ---- modes ------------------------------------------------------------------------

@pytest.mark.parametrize("start", [Mode.POSTURE, Mode.COMBINED])
def test_four_switches_to_voice_mode_and_back(clock, start):
    # spec/postures.md: Four means "switch to voice mode"; in voice mode it toggles back.
    s = session(clock, mode=start)
    seen = [only(s.on_posture("Four", t=t), "mode").mode for t in (1.0, 2.0, 3.0, 4.0)]
    assert seen == [Mode.SPEECH, start, Mode.SPEECH, start]


def test_four_goes_back_to_the_mode_before_speech_however_speech_was_entered(clock):
    s = session(clock, mode=Mode.POSTURE)
    only(s.on_text("切换到语音模式"), "mode")
    assert only(s.on_posture("Four", t=1.0), "mode").mode is Mode.POSTURE
    s = session(clock, mode=Mode.SPEECH)                  # began in speech: back to combined
    assert only(s.on_posture("Four", t=1.0), "mode").mode is Mode.COMBINED


def test_four_in_posture_mode_lets_the_operator_speak(clock):
    s = session(clock, mode=Mode.POSTURE)
    only(s.on_text("停下"), "info")                       # ignored in posture mode
    only(s.on_posture("Four", t=1.0), "mode")
    assert only(s.on_text("停下")).command.actions[0].verb == "Stop"


@pytest.mark.parametrize("text, mode", [("切换到手势模式", Mode.POSTURE), ("切换到语音模式", Mode.SPEECH),
                                        ("切换到组合模式", Mode.COMBINED)])
def test_speech_switches_the_mode_from_any_mode(clock, text, mode):
    for start in Mode:
        s = session(clock, mode=start)
        e = only(s.on_text(text), "mode")
        assert e.mode is mode and s.mode is mode and e.source == "speech"


def test_console_switches_the_mode_and_the_label_shows_it(clock):
    s = session(clock)
    e = only(s.on_mode(Mode.SPEECH), "mode")
    assert e.text == "当前为语音模式" and e.source == "console"


def test_mode_change_cancels_the_pending_question(clock):
    s = session(clock)
    only(s.on_text("去那边"), "ask")
    assert kinds(s.on_mode(Mode.SPEECH)) == ["cancelled", "mode"]
    assert s.pending is None


def test_posture_mode_ignores_speech_and_dispatches_postures(clock):
    s = session(clock, mode=Mode.POSTURE)
    only(s.on_text("向前快速走5米"), "info")
    move = only(s.on_posture("1Up", t=1.0))
    assert move.command.actions[0].verb == "Move" and move.command.actions[0].direction == "forward"
    turn = only(s.on_posture("1Left", t=2.0))
    assert turn.command.actions[0].verb == "Turn" and turn.command.actions[0].direction == "left"
    assert all(e.mode is Mode.POSTURE for e in (move, turn))


def test_posture_mode_confirms_a_release_silently(clock):
    s = session(clock, mode=Mode.POSTURE)
    assert only(s.on_posture("Spread", t=1.0), "confirm_request").text == "确认松开夹钳？"
    d = only(s.on_posture("OK", t=2.0))
    assert d.command.actions[0].verb == "Loosen" and d.command.actions[0].use == "clamp"


def test_speech_mode_ignores_postures_but_not_dialogue_acts(clock):
    s = session(clock, mode=Mode.SPEECH)
    assert s.on_posture("1Up", t=1.0) == []
    assert s.on_posture("1Left", t=clock.now - 0.5) == []
    a = only(s.on_text("去那边"), "ask")               # no pointing can answer in speech mode
    assert a.text == "请说出目标方向（如：左边、右边）"
    assert s.on_posture("1Right", t=clock.now) == []
    assert s.pending["stage"] == "ask"
    events = s.on_text("张开夹钳")
    assert kinds(events) == ["cancelled", "confirm_request"]
    only(s.on_posture("OK", t=2.0))


@pytest.mark.parametrize("mode", [Mode.SPEECH, Mode.COMBINED])
def test_a_spoken_direction_answers_the_question(clock, mode):
    s = session(clock, mode=mode)
    only(s.on_text("剪断那边的电线"), "ask")
    c = only(s.on_text("右边"), "confirm_request")
    assert c.command.actions[0].object.dir == "right" and c.source == "speech"
    assert c.parsed.needs == ["object.dir"]
    only(s.on_text("好的"))
    only(s.on_text("转"), "ask")                          # no demonstrative: the answer still fills it
    d = only(s.on_text("向左。"))
    assert d.command.actions[0].verb == "Turn" and d.command.actions[0].direction == "left"


def test_a_bare_direction_with_nothing_asked_is_just_parsed(clock):
    only(session(clock).on_text("左边"), "rejected")      # the parser finds no instruction in it


def test_combined_mode_dispatches_non_deictic_postures(clock):
    s = session(clock)
    assert s.on_posture("PalmLeft", t=1.0) == []
    stop = only(s.on_posture("Stop", t=2.0))
    assert stop.command.actions[0].verb == "Stop"


def test_posture_mode_tool_postures_ask_as_tool_moves(clock):
    s = session(clock, mode=Mode.POSTURE)
    c = only(s.on_posture("TwoTogether", t=1.0), "confirm_request")
    assert c.text == "确认合上剪刀？" and "剪断" not in c.text
    d = only(s.on_posture("OK", t=2.0))
    assert d.command.actions[0].verb == "Cut" and d.command.actions[0].object is None
    assert d.command.actions[0].use == "scissors"
    fist = only(s.on_posture("Fist", t=3.0))              # closing the clamp needs no confirmation
    assert fist.command.actions[0].verb == "Clamp" and fist.command.actions[0].use == "clamp"


def test_a_pronoun_in_the_second_clause_is_answered_by_pointing_or_saying(clock):
    s = session(clock)
    a = only(s.on_text("向前走2米，然后去那边"), "ask")
    assert a.awaiting == ["direction"]
    d = only(s.on_posture("1Left", t=clock.now))
    assert [x.direction for x in d.command.actions] == ["forward", "left"] and d.command.needs == []
    only(s.on_text("向前走2米，然后去那边"), "dispatch")   # the pointing is still in the window
    clock.now += 30.0
    only(s.on_text("剪断电线，然后去那边"), "ask")
    c = only(s.on_text("左边"), "confirm_request")
    assert [(x.verb, x.direction) for x in c.command.actions] == [("Cut", None), ("Move", "left")]
    assert c.text == "确认剪断电线？"


# ---- frames, events ---------------------------------------------------------------

def det(posture, score=0.9):
    return PostureDetection(posture, score, [10.0, 10.0, 60.0, 80.0], "right")


def test_frames_act_once_when_stable_and_a_held_pointing_stays_in_the_window(clock):
    s = session(clock, stable_k=3)
    events = []
    for i in range(100):                   # 1Left held from t=0 to t=9.9 at 10 frames/s
        clock.now = i / 10
        events += s.on_frame([det("1Left")], clock.now)
    assert events == []                     # combined mode: a pointing alone sends nothing
    clock.now = 10.0
    # The pointing became stable at t=0.2, long before the window opens at 6.5; its hold counts.
    e = only(s.on_text("去那边", t0=8.5, t1=9.5))
    assert e.command.actions[0].direction == "left"


def test_a_pointing_already_held_answers_the_question(clock):
    s = session(clock, stable_k=3)
    clock.now = 10.0
    only(s.on_text("去那边", t0=5.0, t1=6.0), "ask")     # the transcript came late; nothing in its window
    out = []
    for i in range(3):                                   # the pointing becomes stable while asked: answered
        out += s.on_frame([det("1Right")], 10.0 + i / 10)
    assert kinds(out) == ["dispatch"] and out[0].command.actions[0].direction == "right"
    only(s.on_text("去那边"), "dispatch")                 # still held: it fills the next one from the window
    s2 = session(clock, stable_k=3)
    for i in range(11):                                  # held from 24.0: after the window [18, 23] closed
        clock.now = 24.0 + i / 10
        assert s2.on_frame([det("PalmLeft")], clock.now) == []
    only(s2.on_text("去那边", t0=20.0, t1=21.0), "ask")
    e = only(s2.on_frame([det("PalmLeft")], 25.1))       # still held when asked: the next frame answers
    assert e.command.actions[0].direction == "left" and e.source == "posture"
    s2.on_frame([], 25.2)                                # the hand comes down
    clock.now = 30.0
    only(s2.on_text("去那边"), "ask")                     # the window [28, 30] holds no pointing
    assert s2.on_frame([det("PalmLeft")], 30.1) == []     # a new pointing must first become stable again


def test_frames_below_the_score_or_flickering_do_not_act(clock):
    s = session(clock, mode=Mode.POSTURE, stable_k=3)
    out = []
    for i, p in enumerate(["1Up", "Stop", "1Up", "Stop", "1Up"]):
        out += s.on_frame([det(p)], i * 0.1)
    out += s.on_frame([det("Stop", 0.2)] * 3, 0.6)
    assert out == []
    for i in range(3):
        out += s.on_frame([det("Stop")], 1.0 + i * 0.1)
    assert kinds(out) == ["dispatch"] and out[0].command.actions[0].verb == "Stop"


def test_session_json_shows_mode_question_and_last_command(clock):
    s = session(clock)
    assert s.to_json() == {"mode": "combined", "mode_label": "组合模式", "pending": None, "last_command": None}
    s.on_text("剪断那边的电线")
    state = s.to_json()
    assert state["pending"]["stage"] == "ask" and state["pending"]["prompt"] == "请指向目标方向"
    assert state["pending"]["awaiting"] == ["object.dir"] and state["pending"]["deadline"] == clock.now + 10.0
    s.on_text("停下")
    assert s.to_json()["last_command"]["actions"][0]["verb"] == "Stop" and s.to_json()["pending"] is None


def test_event_json_carries_mode_and_command(clock):
    s = session(clock)
    s.on_posture("1Right", t=clock.now)
    e = s.on_text("去那边")[0].to_json()
    assert e["kind"] in EVENT_KINDS and e["mode"] == "combined" and e["posture"] == "1Right"
    assert e["command"]["actions"][0]["direction"] == "right"
    assert e["parsed"]["needs"] == ["direction"]
    assert e["brackets"].startswith("[['Move'")


def test_saying_the_verb_again_or_a_short_yes_confirms_and_a_short_no_cancels(clock):
    """确认剪断电线？ waiting: 剪吧, 剪断 or 行 is the yes (剪吧 was a new command that dropped the cut
    and was refused for want of an object); 不要了, 不行 the no (不要了 was refused as no instruction);
    another thing (剪断左边的电线) or another verb (左转) is a new command, as before."""
    for said in ("剪吧", "剪断", "剪掉", "行", "好吧"):
        s = session(clock)
        assert kinds(s.on_text("剪断右边的电线")) == ["confirm_request"]
        events = s.on_text(said)
        assert kinds(events) == ["dispatch"] and events[0].command.actions[0].object.dir == "right", said
    for said in ("不要了", "不行", "先不要"):
        s = session(clock)
        s.on_text("剪断右边的电线")
        assert kinds(s.on_text(said)) == ["cancelled"], said
    s = session(clock)
    s.on_text("剪断右边的电线")
    assert kinds(s.on_text("剪断左边的电线")) == ["cancelled", "confirm_request"]
    s = session(clock)
    s.on_text("剪断右边的电线")
    assert kinds(s.on_text("左转")) == ["cancelled", "dispatch"]
    assert kinds(session(clock).on_text("剪吧")) == ["rejected"]       # nothing waits: a cut of nothing


def test_doing_the_last_instruction_again_said_at_length_repeats_it(clock):
    """再执行上一个指令 (执行上一条指令) is 重复 (it was no instruction)."""
    s = session(clock)
    first = only(s.on_text("向前走1米"))
    for text in ("再执行上一个指令", "执行上一条指令"):
        assert only(s.on_text(text)).command.to_json() == first.command.to_json(), text
