"""From an operator's input to the robot: understand, plan, record, send; and the robot's reports back.

All functions here are async and never do CPU work on the loop: parsing and
planning go to the worker pool (``workers.run_cpu``), database writes through
``database_sync_to_async``. The outbox is the database itself: an action is
``pending`` until the robot acknowledges it, and every pending action is resent
when the robot (re)connects, so nothing is lost across reconnects or restarts.
"""
from __future__ import annotations

import asyncio
import dataclasses
import datetime
import logging
import math
import re
import time

from channels.db import database_sync_to_async
from channels.layers import get_channel_layer
from django.core.cache import cache
from django.db import transaction
from django.db.models import Min
from django.utils import timezone

from interaction.command import V2_VERBS, Command, Place
from planning.tasks.ahead import after
from planning.tasks.errors import zh_step, zh_word
from robotsim.link import FINAL_STATUSES, LOOKS, REPLAN

from .models import ActionOutcome, Interaction, Robot
from .workers import run_cpu

log = logging.getLogger(__name__)

CONSOLES = "consoles"


def robot_group(robot_id: str) -> str:
    return f"robot.{robot_id}"


# --- understanding and planning (pure, on the pool) -------------------------------------------

def understand(text: str, memory: dict | None = None) -> Command:
    """The Command ``text`` says; with a robot's ``memory`` (``recall``), a 它 that names no thing
    of its own (把它放进防爆罐) is the thing of the last command sent to it, 再转一点 turns the
    way its last turn did, and 转回来 the other way (``remember``)."""
    from interaction.language import parse, refer_back, same_way, turn_back

    memory = memory or {}
    try:
        said = refer_back(text, memory.get("thing")) if memory.get("thing") else None
        command = dataclasses.replace(parse(said), text=text) if said else parse(text)
        if memory.get("last") and command.needs == ["direction"]:
            # 再转一点 after 左转三十度: left again; 转回来: right as far
            last = Command.from_json(memory["last"])
            command = same_way(command, last) or turn_back(command, last) or command
        return either_way(command) or facing(command) or this_room(command) or into_here(command) or command
    except Exception:  # the parser promises never to raise; if it does, the input is refused, not the host
        log.exception("parse failed for %r", text[:80])
        return Command(text=text, error="no_action")


def either_way(command: Command) -> Command | None:
    """``command`` with its turns of whole half-circles (原地转一圈, 转半圈) turning left, when they
    are all it asks a way for: either way round ends facing the same way, as 掉头 does, so the
    operator is not asked which; None otherwise. (The Command contract has such a turn ask for its
    direction; this is the host's reading of it.)"""
    missing = _ways_asked(command)
    if not missing or any(a.verb != "Turn" or a.target or not a.angle_deg or a.angle_deg % 180 for a in missing):
        return None
    return dataclasses.replace(command, actions=[dataclasses.replace(a, direction="left") if a in missing else a
                                                 for a in command.actions], needs=[])


def facing(command: Command) -> Command | None:
    """``command`` asking nothing, when all it asks a way for is a turn to a thing or a place
    (转向包裹, 面向门口, 朝向a306): the planner turns to face it from where the robot is
    (planning.tasks.facts.face_targets). None otherwise. (The Command contract has such a turn
    ask for its direction; this is the host's reading of it, as ``either_way`` is.)"""
    missing = _ways_asked(command)
    if not missing or any(a.verb != "Turn" or a.target is None or not a.target.name or a.angle_deg
                          for a in missing):
        return None
    return dataclasses.replace(command, needs=[])


_THIS_ROOM_WORDS = ("房间", "屋子", "屋", "房")


def this_room(command: Command) -> Command | None:
    """``command`` asking nothing, when all it asks is which room 这个房间 (这间屋子) means for a look
    or for leaving it (检查这个房间, 离开这间屋子): the room the robot is in, which the planner takes
    a bare 房间 for. None otherwise; 那个房间, and 去这个房间, still ask for a pointing. (The Command
    contract has a demonstrative adjective ask for ``target.dir``; this is the host's reading, as
    ``facing`` is.)"""
    if command.needs != ["target.dir"] or command.deixis is None or command.deixis.word not in ("这个", "这间"):
        return None
    asked = [a for a in command.actions if a.target is not None and not a.target.dir]
    if len(asked) != 1 or asked[0].verb not in ("Observe", "Leave") or asked[0].target.name not in _THIS_ROOM_WORDS:
        return None
    room = dataclasses.replace(asked[0].target, name="房间", kind="indoor")
    return dataclasses.replace(command, needs=[], actions=[dataclasses.replace(a, target=room) if a is asked[0] else a
                                                           for a in command.actions])


def into_here(command: Command) -> Command | None:
    """``command`` asking nothing, when all it asks is where 进去 (走进去, 进去看看) goes: into a bare
    房间, which the planner takes for the room the robot stands at the door of (去a306门口, then 进去),
    or says which it cannot tell. None otherwise. (The Command contract has a MoveIn with no place
    ask for its ``target``; this is the host's reading, as ``facing`` is.)"""
    if command.needs != ["target"] or command.deixis is not None:
        return None
    asked = [a for a in command.actions if a.verb in ("Move", "MoveIn") and a.target is None
             and a.direction is None and a.distance is None]
    if not asked or any(a.verb != "MoveIn" for a in asked):
        return None
    room = Place(name="房间", kind="indoor", relation="into")
    return dataclasses.replace(command, needs=[], actions=[dataclasses.replace(a, target=room) if a in asked else a
                                                           for a in command.actions])


def _ways_asked(command: Command) -> list:
    """The actions a Command that asks only for a way (no pointing word) asks it for: its turns
    and walks with no way, the walks with no place or distance either (rule 9)."""
    if command.needs != ["direction"] or command.deixis is not None:
        return []
    return [a for a in command.actions if a.direction is None and a.verb in ("Turn", "Move", "MoveIn")
            and not (a.verb != "Turn" and (a.target or a.distance))]


def make_plan(command_json: dict, state: dict | None) -> tuple[dict | None, str | None]:
    """The Plan JSON for a Command, or ``(None, reason)`` when it cannot be planned."""
    from planning.tasks import PlanningError, plan

    from . import blockages

    try:
        with blockages.planning():      # what robots found in the way is on the map
            return plan(command_json, state).to_json(), None
    except PlanningError as exc:
        return None, exc.text
    except Exception as exc:  # a planner fault must reject this command, never the service
        log.exception("planning failed for %r", command_json.get("text"))
        return None, f"规划出错，指令未发送。planning failed ({type(exc).__name__}); the command was not sent"


# --- robot state (latest wins, in the cache so every worker sees it) ---------------------------

def telemetry_key(robot_id: str) -> str:
    return f"hex:telemetry:{robot_id}"


def seen_key(robot_id: str) -> str:
    return f"hex:seen:{robot_id}"


def latest_telemetry(robot_id: str) -> dict | None:
    return cache.get(telemetry_key(robot_id))


THING_KEPT_S = 3600      # a 它 an hour after the thing was named is no longer about it
QUEUE_AHEAD = 200        # the commands queued ahead that a new one is planned behind (a robot long offline has more)
ROOMS_KEPT_S = 3600      # 检查其他房间 leaves out the rooms the robot's routes of the last hour began or ended in


@database_sync_to_async
def recall(robot_id: str | None) -> dict:
    """What later commands to ``robot_id`` may refer back to, from its record (so a host restart
    forgets none of it): ``thing`` (它), ``last`` (the last sent Command with a way, as JSON) and
    ``previous`` (where its last walk began); what has expired is left out."""
    if not robot_id:
        return {}
    memory = Robot.objects.filter(pk=robot_id).values_list("memory", flat=True).first() or {}
    now = time.time()
    return {k: v["value"] for k, v in memory.items()
            if isinstance(v, dict) and (v.get("until") is None or v["until"] > now)}


@database_sync_to_async
def remember(robot_id: str, state: dict | None, plan: dict, command: Command) -> None:
    """After a plan is sent: where the robot stood, when the plan walks (回到刚才的位置 goes back
    there); the thing the command spoke of last, for a later 它 (把它放下), and the command, when it
    has a way, for a later 再转一点; these two for an hour."""
    from interaction.language import antecedent

    now = time.time()
    kept = {}
    pose = (state or {}).get("pose") or {}
    walks = any(a.get("type") in ("walk", "follow_path") for a in plan.get("actions") or [])
    if walks and isinstance(pose.get("x"), (int, float)) and isinstance(pose.get("y"), (int, float)):
        kept["previous"] = {"value": {"x": pose["x"], "y": pose["y"], "floor": state.get("floor")}, "until": None}
    thing = antecedent(command)
    if thing:
        kept["thing"] = {"value": thing, "until": now + THING_KEPT_S}
    if any(a.verb in ("Turn", "Move") and a.direction for a in command.actions):
        kept["last"] = {"value": command.to_json(), "until": now + THING_KEPT_S}
    if not kept:
        return
    with transaction.atomic():
        robot = Robot.objects.select_for_update().filter(pk=robot_id).first()
        if robot is not None:
            robot.memory = {**(robot.memory or {}), **kept}
            robot.save(update_fields=["memory"])


def _asked_previous_room(command_json: dict) -> bool:
    from planning.tasks.facts import names_previous_room

    try:
        return names_previous_room(command_json)
    except Exception:  # never the service: the planner says what it makes of the place
        log.exception("previous room check failed for %r", command_json.get("text"))
        return False


def _asked_other_rooms(command_json: dict) -> bool:
    """Whether a Command tours the rooms the robot has not been in (检查其他房间)."""
    from planning.tasks.facts import OTHER_ROOMS

    return any((a.get("target") or {}).get("name") == OTHER_ROOMS for a in command_json.get("actions") or [])


def _room_at(x, y, floor) -> str | None:
    from planning.tasks.worldview import default_world, view_of

    if floor is None:
        return None
    wv = view_of(default_world())
    rooms = [n for n in wv.places_at(float(x), float(y), int(floor)) if wv.world.place(n).entry.category == "room"]
    return rooms[0] if rooms else None


def _rooms_been(robot_id: str, since_s: float | None = None) -> list[str | None]:
    """The rooms (None: no room) where the routes of the robot's latest commands began and, when
    walked to the end, ended, oldest first; only commands said in the last ``since_s`` seconds
    when it is given."""
    rows = Interaction.objects.filter(robot_id=robot_id, plan__isnull=False)
    if since_s is not None:
        rows = rows.filter(created__gte=timezone.now() - datetime.timedelta(seconds=since_s))
    ids = list(rows.order_by("-id").values_list("id", flat=True)[:30])
    seen: list[str | None] = []
    for o in ActionOutcome.objects.filter(interaction_id__in=ids).order_by("interaction_id", "index"):
        points = o.action.get("waypoints") or []
        if o.action.get("type") != "follow_path" or not points or o.status in ("pending", "acked", "cancelled"):
            continue
        seen.append(_room_at(*points[0][:3]) if len(points[0]) >= 3 else None)
        if o.status == "done" and len(points[-1]) >= 3:
            seen.append(_room_at(*points[-1][:3]))
    return seen


@database_sync_to_async
def _room_before(robot_id: str, state: dict | None) -> str | None:
    """The room the robot was in before the one it is in now (or, in a corridor, the last room it
    was in), from where the routes of its latest commands began and, when walked to the end,
    ended: 回到上一个房间. None when it has been in no other room."""
    pose = (state or {}).get("pose") or {}
    now = _room_at(pose["x"], pose["y"], state.get("floor")) if "x" in pose and "y" in pose else None
    return next((r for r in reversed(_rooms_been(robot_id)) if r is not None and r != now), None)


@database_sync_to_async
def _visited_rooms(robot_id: str) -> list[str]:
    """The rooms the robot's routes of the last hour began or ended in (检查其他房间 leaves them out)."""
    return list(dict.fromkeys(r for r in _rooms_been(robot_id, since_s=ROOMS_KEPT_S) if r is not None))


async def planning_state(robot_id: str) -> dict | None:
    """The latest telemetry, with ``previous``: where the robot stood when its last command that
    walks was sent (回到刚才的位置 goes there)."""
    state = latest_telemetry(robot_id)
    prev = (await recall(robot_id)).get("previous")
    if prev is None:
        return state
    return {**(state or {}), "previous": prev}


def _after(state: dict | None, ahead: list[tuple]) -> dict | None:
    """``state`` once ``ahead`` has run; a robot with no telemetry yet starts at the world's start,
    where the planner would put it."""
    from planning.tasks.worldview import default_world

    return after(state, ahead, start=default_world().start)


@database_sync_to_async
def still_to_run(robot_id: str) -> list[tuple]:
    """The executable actions of the robot's commands sent and not ended (queued or under way), in
    the order it will run them, each with the share of it left (1.0 for one not begun, what its
    progress leaves for the running one) and the thing its Command action is about, as
    planning.tasks.ahead.after takes them. Those ended (done, failed, stopped, cancelled) are not,
    nor those of a plan the robot will not run: planned to follow an action that did not succeed
    (robotsim.link.REPLAN), it is planned again. The order is the order they were sent in (a
    command planned again is sent again, after what was sent meanwhile)."""
    out = []
    rows = list(Interaction.objects
                .filter(robot_id=robot_id, plan__isnull=False,
                        status__in=(Interaction.Status.QUEUED, Interaction.Status.RUNNING))
                .annotate(sent=Min("outcomes__id")).order_by("sent", "id")
                .prefetch_related("outcomes")[:QUEUE_AHEAD])
    afters = {row.plan.get("after") for row in rows} - {None}
    failed = {o.action_id for o in ActionOutcome.objects.filter(robot_id=robot_id, action_id__in=afters)
              if _did_not_succeed(o)}
    for row in rows:
        if row.plan.get("after") in failed:
            failed.update(o.action_id for o in row.outcomes.all())
            continue
        if row.plan.get("immediate"):
            out = []        # it cuts short what was sent before it
        outs = {o.index: o for o in row.outcomes.all()}
        said = (row.fused_command or row.command or {}).get("actions") or []
        for i, a in enumerate(row.plan.get("actions") or []):
            o = outs.get(i)
            if o is not None and o.status in ActionOutcome.FINAL:
                continue
            src = a.get("source")
            thing = ((said[src].get("object") or {}).get("name")
                     if isinstance(src, int) and 0 <= src < len(said) and isinstance(said[src], dict) else None)
            out.append((a, 1.0 - _progress(o) if o is not None and o.status == "running" else 1.0, thing))
    return out


def _did_not_succeed(o: ActionOutcome) -> bool:
    """An action a plan planned to follow it does not fit after (the agent's rule, robotsim.link)."""
    return o.status in ("stopped", "cancelled") or (o.status == "failed" and o.action.get("type") not in LOOKS)


def _waits_to_be_planned_again(outcomes) -> bool:
    """Every action of the plan was cancelled by the agent unbegun, as planned to follow one that
    did not succeed: the command is planned again (``replan_waiting``)."""
    return bool(outcomes) and all(o.status == "cancelled" and (o.result or {}).get("reason") == REPLAN
                                  for o in outcomes)


def is_connected(robot_id: str) -> bool:
    from django.conf import settings

    seen = cache.get(seen_key(robot_id))
    return seen is not None and time.time() - seen < settings.HEX_ROBOT_STALE_S


def mark_seen(robot_id: str) -> None:
    cache.set(seen_key(robot_id), time.time(), timeout=3600)


def mark_gone(robot_id: str) -> None:
    cache.delete(seen_key(robot_id))


# --- submitting ---------------------------------------------------------------------------------

async def submit_text(robot_id: str, text: str, *, source: str = "text", mode: str = "combined",
                      transcript: dict | None = None) -> dict:
    """Parse ``text``, plan it and send it to ``robot_id``; returns the interaction record. A
    question for the way (去a306怎么走) is answered with the route, one for the robot's place
    (你在哪里) or state (报告状态, 现在速度是多少) from its telemetry, 帮助 with what to say, and 路通了
    clears the blockages robots met there (``answer_cleared``); nothing is sent for any of them.
    重复 (再来一次) sends the robot's last sent command again, as the Rock posture does in a console
    session; 继续 (接着走) what a stop cut short (``resume``); 不对，是a307 the command before, put
    right (``correct``)."""
    from interaction.fusion import help_text, repeat_asked, resume_asked

    reply = help_text(text)
    if reply:       # 帮助, 你能做什么: what to say
        return await answer(robot_id, await run_cpu(understand, text), reply, source=source, mode=mode,
                            transcript=transcript)
    said = await run_cpu(_asked, "correction", text)
    if said is not None:        # 不对，是a307: the command before, put right
        return await correct(robot_id, text, said, source=source, mode=mode, transcript=transcript)
    if resume_asked(text):      # 继续, 接着走: what a stop cut short, from where the robot is now
        return await resume(robot_id, text, source=source, mode=mode, transcript=transcript)
    if repeat_asked(text):      # 重复, 再来一次: the robot's last command that was sent, again
        last = await _last_sent(robot_id)
        if last is None:
            return await answer(robot_id, await run_cpu(understand, text), "没有可重复的指令。nothing to repeat",
                                source=source, mode=mode, transcript=transcript)
        return await submit_command(robot_id, last, text=text, source=source, mode=mode, transcript=transcript)
    if await run_cpu(_asked, "cleared_statement", text) is not None:     # 路通了: the map, not the robot
        return await answer_cleared(robot_id, Command(text=text, error="no_action"), source=source, mode=mode,
                                    transcript=transcript)
    if await run_cpu(_asked, "where_query", text) or await run_cpu(_asked, "status_query", text) \
            or await run_cpu(_asked, "ahead_query", text) or await run_cpu(_asked, "blockages_query", text):
        return await answer_where(robot_id, await run_cpu(understand, text), source=source, mode=mode,
                                  transcript=transcript)
    place = await run_cpu(_asked, "route_query", text)
    if place is not None:
        command = await run_cpu(understand, "去" + place)
        return await answer_route(robot_id, dataclasses.replace(command, text=text), source=source, mode=mode,
                                  transcript=transcript)
    cond = await run_cpu(_asked, "condition", text)
    if cond is not None:        # 如果发现爆炸物就剪断电线: the look now, the cut once it has seen one
        return await submit_conditional(robot_id, cond, text=text, source=source, mode=mode, transcript=transcript)
    command = await run_cpu(understand, text, await recall(robot_id))
    return await submit_command(robot_id, command, text=text, source=source, mode=mode,
                                transcript=transcript)


THEN_STALE_S = 600      # what follows a check that ended longer ago than this is refused, not sent


async def submit_conditional(robot_id: str, cond, *, text: str, source: str = "text", mode: str = "combined",
                             transcript: dict | None = None, check: Command | None = None,
                             fused: Command | None = None, posture: dict | None = None) -> dict:
    """An order on a condition (``interaction.language.Condition``): the check (the look, after what
    leads to it; ``check`` when the console parsed it, ``fused`` with a pointing) is planned and sent
    now under the words said; what follows is kept with its record and sent when the robot
    reports the look (``after_check``), or refused then. What follows is stored in the check's
    own record, written with it before the look is sent: a host restart loses none of it."""
    if check is None:
        check = dataclasses.replace(await run_cpu(understand, cond.check, await recall(robot_id)), text=text)
    then = None
    if cond.then or cond.otherwise:
        then = {**cond.to_json(), "then": await run_cpu(cond.consequence),      # it parses: off the loop
                "source": source, "mode": mode}
    return await submit_command(robot_id, check, text=text, source=source, mode=mode, transcript=transcript,
                                fused=fused, posture=posture, then=then)


def was_blocked(record: dict) -> bool:
    """Whether a step of the record failed blocked by something the map did not show (``detour``
    takes what follows it, then)."""
    return any(a.get("status") == "failed" and isinstance(a.get("result"), dict) and a["result"].get("blocked")
               for a in record.get("actions") or [])


def _seen(record: dict) -> bool:
    """Whether the record's last look found what it looked for."""
    looks = [a for a in record.get("actions") or [] if a.get("type") == "observe"]
    return bool(looks) and looks[-1].get("status") == "done" and bool((looks[-1].get("result") or {}).get("found"))


@database_sync_to_async
def _take_then(iid: int) -> tuple[dict, float] | None:
    """What follows check ``iid`` and how long ago the check ended, for the one caller that takes
    it (a report of the end may come twice, or on two host workers); None for the others."""
    if not Interaction.objects.filter(pk=iid, then__isnull=False, then_taken=False).update(then_taken=True):
        return None
    row = Interaction.objects.get(pk=iid)
    return row.then, (timezone.now() - row.updated).total_seconds()


@database_sync_to_async
def _link_followup(iid: int, followup: int) -> None:
    Interaction.objects.filter(pk=iid).update(followup_id=followup)


async def after_check(robot_id: str, record: dict) -> dict | None:
    """Once the check of an order on a condition has ended: what follows is sent when the look
    found the thing (for 如果没有…, when it did not), the 否则 part when it found the opposite, or
    else recorded as refused with why; the check's record then names that record as its
    ``followup``. None when the record is no such check, or has not ended, or another caller took
    what follows. A check that ended over ``THEN_STALE_S`` ago (the host was down meanwhile) has
    what follows refused: the scene it looked at is old."""
    if record.get("status") not in ("done", "failed", "cancelled") or not record.get("condition"):
        return None
    taken = await _take_then(record["id"])
    if taken is None:
        return None
    followup = await _follow(robot_id, record, *taken)
    await _link_followup(record["id"], followup["id"])
    check = await get_interaction(record["id"])
    if check is not None:
        await broadcast({"type": "interaction", "interaction": check})
    return followup


async def resume_checks(robot_id: str) -> list[dict]:
    """Checks of ``robot_id`` that ended with what follows them not taken (the host stopped
    between the report and ``after_check``): taken now; called when the robot says hello."""
    ended = await database_sync_to_async(lambda: [r.to_json() for r in Interaction.objects.filter(
        robot_id=robot_id, then__isnull=False, then_taken=False,
        status__in=("done", "failed", "cancelled")).order_by("id")])()
    out = []
    for record in ended:
        followup = await after_check(robot_id, record)
        if followup is not None:
            out.append(followup)
    return out


async def _follow(robot_id: str, record: dict, pending: dict, ended_s: float) -> dict:
    """Send or refuse what follows the ended check ``record`` (``after_check``)."""
    thing, then, otherwise = pending["thing"], pending["then"], pending.get("otherwise") or ""
    seen = _seen(record)
    looked = any(a.get("type") == "observe" and a.get("status") in ("done", "failed")
                 for a in record.get("actions") or [])
    said = then or otherwise
    if record["status"] == "cancelled" or not looked:
        reason = f"检查{thing}没有完成，未执行：{said}。the check did not finish; not done: {said}"
    elif ended_s > THEN_STALE_S:
        reason = (f"检查{thing}已结束{round(ended_s / 60)}分钟，未执行：{said}。"
                  f"the check ended {round(ended_s / 60)} min ago; not done: {said}")
    elif seen != pending.get("absent", False) and then:
        return await submit_text(robot_id, then, source=pending["source"], mode=pending["mode"])
    elif seen == pending.get("absent", False) and otherwise:     # 否则…: the look found the opposite
        return await submit_text(robot_id, otherwise, source=pending["source"], mode=pending["mode"])
    else:
        reason = (f"发现了{thing}，未执行：{said}。{thing} was seen; not done: {said}" if seen else
                  f"没有发现{thing}，未执行：{said}。no {thing} seen; not done: {said}")
    return await record_rejection(robot_id, await run_cpu(understand, said), reason,
                                  source=pending["source"], mode=pending["mode"])


async def submit_command(robot_id: str, command: Command, *, text: str | None = None,
                         source: str = "text", mode: str = "combined", fused: Command | None = None,
                         posture: dict | None = None, transcript: dict | None = None,
                         then: dict | None = None) -> dict:
    """Plan a Command (the fused one, when given) and send it; store one interaction record. A
    command that asks what the robot cannot do (去a509灭火, language.beyond_repertoire) is refused
    whole, not carried out in part. ``then``: what follows it when it is the check of an order on
    a condition (``submit_conditional``), kept in its record when it is sent."""
    executable = fused or command
    plan_json, reason = None, None
    beyond = await run_cpu(_asked, "beyond_repertoire", command.text or "") if command.error != "empty" else None
    nonpositive = await run_cpu(_asked, "nonpositive_measure", command.text or "") if not beyond else None
    times = await run_cpu(_asked, "repeats_out_of_range", command.text or "") \
        if not (beyond or nonpositive) else None
    if beyond:      # 去a509灭火: not the walk there alone
        called, hint = _beyond_said(beyond)
        reason = (f"机器人不会{called}，指令未发送（{hint}）。"
                  f"the robot cannot do {beyond}; nothing was sent")
    elif nonpositive:   # 左转-30度 turned the default 90°, 向前走负五米 walked 5 m
        reason = (f"数值有误：{nonpositive}（距离、角度、时间和速度都要大于 0，方向请说左右前后），指令未发送。"
                  f"{nonpositive}: a measure must be more than 0 (say the way as left, right, forward or back); "
                  f"nothing was sent")
    elif times:         # 左转二十次: not once, nor ten times
        reason = (f"次数有误：{times}（重复的次数可以是 1 到 {_repeat_max()} 次），指令未发送。"
                  f"{times}: a command may be done 1 to {_repeat_max()} times; nothing was sent")
    elif command.error:
        reason = {"empty": "输入为空。empty input",
                  "no_action": "没有识别到机器人指令。no robot instruction understood"}.get(command.error, command.error)
    elif executable.needs:
        reason = (f"指令不完整：缺少{'、'.join(zh_word(n) for n in executable.needs)}。"
                  f"missing: {', '.join(executable.needs)}")
        if executable.needs == ["gait"]:    # 换个步态: which one, and the one in use
            gait = (latest_telemetry(robot_id) or {}).get("gait")
            reason = (f"换成哪种步态？3+3（最快）、2+4 或 1+5（最稳），例如“切换到2+4步态”"
                      f"{f'；现在用的是 {gait}' if gait else ''}。which gait: 3+3, 2+4 or 1+5")
        if executable.needs == ["direction"] and _turns_back(command.text or ""):
            reason = ("没有可以转回的转向（还没有发过左转或右转），请说往哪边转。"
                      "no turn was sent to turn back from; say which way")
    else:
        state, plan_json, reason = await _plan_now(robot_id, executable)
    record = await _record(robot_id, text if text is not None else command.text, source, mode,
                           command.to_json(), fused.to_json() if fused else None, posture,
                           transcript, plan_json, reason, then=then)
    if plan_json and plan_json.get("actions"):
        await send_plan(robot_id, plan_json)
        await remember(robot_id, state, plan_json, executable)
    await broadcast({"type": "interaction", "interaction": record})
    return record


async def _plan_now(robot_id: str, executable: Command) -> tuple[dict | None, dict | None, str | None]:
    """The state the robot will be in when ``executable`` runs, its plan and why there is none.
    A command runs after what the robot has yet to do (an immediate one cuts that short), so it is
    planned from where that leaves the robot, and its plan names the last action it follows
    (``after``, robotsim.link)."""
    cmd_json = executable.to_json()
    state = await planning_state(robot_id)
    last = None
    if not (executable.actions and executable.actions[0].verb in V2_VERBS):
        ahead = await still_to_run(robot_id)
        if ahead:
            state = await run_cpu(_after, state, ahead)
            last = ahead[-1][0]["id"]
    if await run_cpu(_asked_previous_room, cmd_json):       # 回到上一个房间: which, from where it has been
        state = {**(state or {}), "previous_room": await _room_before(robot_id, state)}
    if _asked_other_rooms(cmd_json):                         # 检查其他房间: not those it has been in
        state = {**(state or {}), "visited_rooms": await _visited_rooms(robot_id)}
    plan_json, reason = await run_cpu(make_plan, cmd_json, state)
    if plan_json is not None and last is not None:
        plan_json["after"] = last
    return state, plan_json, reason


async def answer_where(robot_id: str, command: Command, *, source: str = "text", mode: str = "combined",
                       transcript: dict | None = None) -> dict:
    """你在哪里 (``command``: the question, parsed; it holds no action): the robot's position from
    its latest telemetry, stored as ``answered`` with the answer in the reason; the robot is sent
    nothing. A question for its state (报告状态, 你拿着什么) has its state after the position."""
    if await run_cpu(_asked, "ahead_query", command.text or ""):
        return await answer_ahead(robot_id, command, source=source, mode=mode, transcript=transcript)
    if await run_cpu(_asked, "blockages_query", command.text or ""):     # 地图上有哪些障碍
        reply = await database_sync_to_async(_blockages_told)(latest_telemetry(robot_id))
        return await answer(robot_id, command, reply, source=source, mode=mode, transcript=transcript)
    summary = status_summary if await run_cpu(_asked, "status_query", command.text or "") else where_summary
    reply = await run_cpu(summary, latest_telemetry(robot_id))
    if summary is status_summary:       # 你在干什么, 还要多久: what it is doing, how far on, how long left
        under_way = await doing(robot_id)
        if under_way:
            reply = reply.removesuffix("；正在执行动作").removesuffix("；空闲") + "；" + under_way
    return await answer(robot_id, command, reply, source=source, mode=mode, transcript=transcript)


async def answer_cleared(robot_id: str, command: Command, *, source: str = "text", mode: str = "combined",
                         transcript: dict | None = None) -> dict:
    """路通了, a302门口的障碍物搬走了, 清除所有障碍记录 (``command``: the statement, parsed; it holds no
    action): the blockages robots met there are cleared (hexweb.blockages), so routes may go that
    way again; stored as ``answered`` with what was cleared, or why nothing was, in the reason.
    The robot is sent nothing."""
    said = await run_cpu(_asked, "cleared_statement", command.text or "")
    reply, cleared = await database_sync_to_async(_clear_said)(said, latest_telemetry(robot_id))
    for b in cleared:
        await broadcast({"type": "blockage", "blockage": b})
    return await answer(robot_id, command, reply, source=source, mode=mode, transcript=transcript)


def _open_blockages(telemetry: dict | None) -> tuple[list, list, tuple]:
    """The blockages not cleared (by id, at most 1000), the same nearest first (those on the robot's
    floor first), and (floor, x, y) of the robot by ``telemetry``: x and y None when it has sent no
    pose, the floor the world's start floor when it has sent none."""
    from planning.tasks.worldview import default_world

    from . import blockages
    from .models import Blockage

    rows = list(Blockage.objects.filter(cleared__isnull=True).order_by("id")[:1000])
    pose = (telemetry or {}).get("pose") or {}
    x, y = pose.get("x"), pose.get("y")
    if not (isinstance(x, (int, float)) and isinstance(y, (int, float))):
        x = y = None
    floor = (telemetry or {}).get("floor")
    if floor is None:
        floor = default_world().start.get("floor")

    def off(b):
        bx, by = blockages.centre(b)
        return b.floor != floor, math.hypot(bx - x, by - y) if x is not None else 0.0

    return rows, sorted(rows, key=off), (floor, x, y)


def _clear_said(said, telemetry: dict | None) -> tuple[str, list[dict]]:
    """(the reply, the blockages cleared as JSON) for what ``cleared_statement`` heard. 路通了 clears
    those within ``NEAR_M`` of the robot, or the only one there is; with several elsewhere it
    clears none and says where they are."""
    from . import blockages

    rows, nearest_first, (floor, x, y) = _open_blockages(telemetry)
    if not rows:
        return "地图上没有记录的障碍，没有要清除的", []
    located = x is not None
    scope = said.scope if said is not None else "near"
    why = None
    if scope == "all":
        chosen = rows
    elif scope == "place":
        chosen, why = blockages.at_place(rows, said.place, floor if located else None)
        if why is None and not chosen:
            why = f"{said.place}附近没有记录的障碍"
    else:
        chosen = blockages.near_robot(rows, floor, float(x), float(y)) if located else []
        if not chosen and len(rows) == 1:       # the only one there is: the way the operator means
            chosen = rows
        elif not chosen:
            why = (f"机器人附近 {blockages.NEAR_M:g} 米内没有记录的障碍" if located else
                   "还没有收到机器人的位置，不知道它附近是哪里")
    if not chosen:
        where = "；".join(place_phrase(*blockages.centre(b), b.floor) for b in nearest_first[:3])
        more = f"等 {len(rows)} 处" if len(rows) > 3 else f"共 {len(rows)} 处"
        nearest = nearest_first[0]
        named = telling_place(*blockages.centre(nearest), nearest.floor) or "a302门口"
        return (f"{why}，没有清除。地图上的障碍：{where}（{more}）。"
                f"说「{named}的路通了」清除那里的，「清除所有障碍记录」清除全部，或在控制台地图下逐处清除"), []
    done = blockages.clear(chosen)
    where = "；".join(place_phrase(*blockages.centre(b), b.floor) for b in done[:3])
    if len(done) > 3:
        where += " 等"
    left = len(rows) - len(done)
    return (f"已清除 {len(done)} 处障碍记录：{where}。之后的路线可以再从那里经过"
            + (f"；地图上还有 {left} 处" if left else "")), [blockage_json(b) for b in done]


BLOCKAGES_TOLD = 5      # 地图上有哪些障碍: the nearest this many, by place


def _blockages_told(telemetry: dict | None) -> str:
    """地图上有哪些障碍: how many blockages the map keeps routes off, the nearest ``BLOCKAGES_TOLD``
    (those on the robot's floor first) with where each is, which robot met it and when."""
    from django.utils import timezone

    from . import blockages

    rows, nearest_first, (floor, x, y) = _open_blockages(telemetry)
    if not rows:
        return "地图上没有记录的障碍：路线可以走地图上所有的路"
    now = timezone.now()

    def told(b) -> str:
        minutes = max(0, int((now - b.created).total_seconds() // 60))
        when = "刚才" if minutes < 1 else f"{minutes} 分钟前" if minutes < 60 else f"{minutes // 60} 小时前"
        who = f"{b.robot_id} " if b.robot_id else ""
        bx, by = blockages.centre(b)
        near = f"，离机器人约 {math.hypot(bx - x, by - y):.0f} 米" if x is not None and b.floor == floor else ""
        return f"{place_phrase(bx, by, b.floor)}，{who}{when}遇到{near}"

    shown = nearest_first[:BLOCKAGES_TOLD]
    more = f"，最近的 {len(shown)} 处" if len(rows) > len(shown) else ""
    return (f"地图上记录了 {len(rows)} 处障碍{more}：" + "；".join(told(b) for b in shown)
            + "。路线会绕开它们；路通了就说「路通了」或「a302门口的路通了」")


WATCHED_MAX = 100       # the blockages a plan message carries for the robot to look at (the newest) ...
WATCHED_POINTS = 5000   # ... and their points at most (a ray fan gives 31 a blockage)


@database_sync_to_async
def watch_list() -> list[dict]:
    """The blockages not cleared, as a plan message's ``watch`` (robotsim.link)."""
    from django.db import DatabaseError

    from .models import Blockage

    try:
        rows = list(Blockage.objects.filter(cleared__isnull=True).order_by("-id")[:WATCHED_MAX])
    except DatabaseError:        # no table yet: nothing to watch
        return []
    out, points = [], 0
    for b in rows:
        points += len(b.points)
        if points > WATCHED_POINTS:
            break
        out.append({"id": b.id, "floor": b.floor, "points": b.points})
    return out


async def seen_clear(robot_id: str, ids) -> list[dict]:
    """Clear the blockages ``robot_id`` saw gone on its way (a report's ``seen_clear``); each
    cleared one is broadcast with a note the console shows. Unknown or cleared ids are left alone."""
    wanted = [i for i in ids if isinstance(i, int) and not isinstance(i, bool)][:WATCHED_MAX] \
        if isinstance(ids, list) else []
    if not wanted:
        return []

    def clear():
        from . import blockages
        from .models import Blockage

        done = blockages.clear(Blockage.objects.filter(pk__in=wanted, cleared__isnull=True))
        return [blockage_json(b) for b in done]

    out = []
    for b in await database_sync_to_async(clear)():
        log.info("robot %s saw blockage %s gone", robot_id, b["id"])
        await broadcast({"type": "blockage", "blockage": b,
                         "note": f"{robot_id} 经过时看见{b['where']}的障碍已经不在了，已从地图上清除"})
        out.append(b)
    return out


async def answer_ahead(robot_id: str, command: Command, *, source: str = "text", mode: str = "combined",
                       transcript: dict | None = None) -> dict:
    """前面的路通吗 (``command``: the question; it holds no action): how far the robot could walk
    straight ahead on the map (its walls and furniture, and the blockages robots met), planned as
    往前走到墙边 from its telemetry, and what comes after; stored as ``answered``, nothing sent."""
    state = await planning_state(robot_id)
    plan_json, reason = await run_cpu(make_plan, (await run_cpu(understand, "往前走到墙边")).to_json(), state)
    if plan_json is None:
        reply = f"前方走不通：{reason}"
    else:
        metres = sum(float(a.get("distance_m") or 0.0) for a in plan_json["actions"] if a["type"] == "walk")
        what = await database_sync_to_async(_what_ends)(state, metres)
        reply = f"前方约 {metres:.1f} 米可以走，再往前是{what}（仅查询，未发送）"
    return await answer(robot_id, command, reply, source=source, mode=mode, transcript=transcript)


def _what_ends(state: dict | None, metres: float) -> str:
    """What stops a walk of ``metres`` straight ahead: a blockage robots met (where it is), or the
    map's walls and furniture."""
    from planning.tasks.worldview import default_world

    from . import blockages
    from .models import Blockage

    world = default_world()
    pose = (state or {}).get("pose") or {}
    x, y = pose.get("x"), pose.get("y")
    if not isinstance(x, (int, float)) or not isinstance(y, (int, float)):
        x, y, yaw = world.start.get("x", 0.0), world.start.get("y", 0.0), world.start.get("yaw", 0.0)
    else:
        yaw = pose.get("yaw") or 0.0
    floor = (state or {}).get("floor")
    if floor is None:
        floor = world.start.get("floor")
    ahead = metres + 0.4        # the walk stops its radius and a gap short of what ends it: look there
    ex, ey = x + ahead * math.cos(math.radians(yaw)), y + ahead * math.sin(math.radians(yaw))
    rows = Blockage.objects.filter(cleared__isnull=True, floor=floor)[:1000]
    near = blockages.near_robot(rows, floor, ex, ey, radius=0.6)
    if near:
        return f"记录的障碍：{place_phrase(*blockages.centre(near[0]), floor)}"
    return "墙或地图上的障碍物"


def _minutes(seconds: float) -> str:
    seconds = max(0, round(seconds))
    return f"{seconds // 60} 分 {seconds % 60} 秒" if seconds >= 60 else f"{seconds} 秒"


@database_sync_to_async
def doing(robot_id: str) -> str | None:
    """正在执行 #12「去a306」：第 2/5 步，约还需 3 分 10 秒（另有 1 条指令排队）: the robot's command under
    way (the oldest sent and not ended), its step, and the time its plan's estimates leave (the
    running step's share by its progress); None when nothing is under way."""
    rows = list(Interaction.objects.filter(
        robot_id=robot_id, status__in=(Interaction.Status.QUEUED, Interaction.Status.RUNNING),
        plan__isnull=False).order_by("id")[:20])
    if not rows:
        return None
    cur = rows[0]
    outs = list(cur.outcomes.order_by("index"))
    final = ActionOutcome.FINAL
    left = sum(float(o.action.get("estimate_s") or 0.0) * (1.0 - (o.progress or 0.0) if o.status == "running" else 1.0)
               for o in outs if o.status not in final)
    started = any(o.status == "running" or o.status in final for o in outs)
    step = min(sum(o.status in final for o in outs) + 1, len(outs))
    said = f"#{cur.id}「{cur.text}」" if cur.text else f"#{cur.id}"
    out = (f"正在执行 {said}：第 {step}/{len(outs)} 步，约还需 {_minutes(left)}" if started else
           f"等待执行 {said}（共 {len(outs)} 步，约 {_minutes(left)}）")
    if len(rows) > 1:
        out += f"（另有 {len(rows) - 1} 条指令排队）"
    return out


async def answer(robot_id: str, command: Command, reply: str, *, source: str = "text", mode: str = "combined",
                 transcript: dict | None = None) -> dict:
    """Store a question with no action (``command``) as ``answered``, ``reply`` in its reason."""
    record = await _record(robot_id, command.text, source, mode, command.to_json(), None, None,
                           transcript, None, reply, answered=True, replied=True)
    await broadcast({"type": "interaction", "interaction": record})
    return record


COMPASS_ZH = ("东", "东北", "北", "西北", "西", "西南", "南", "东南")   # yaw 0 = east, counterclockwise
WHERE_ORDER = ("room", "elevator", "stairs", "entrance", "end", "corridor")   # the most telling place first


def where_summary(telemetry: dict | None) -> str:
    """在3楼 a301（x 9.5 m，y 12.5 m），朝北: the place the robot is in, its floor, its position
    and heading, what its clamp holds."""
    from planning.tasks.worldview import default_world

    pose = (telemetry or {}).get("pose") or {}
    x, y, yaw = pose.get("x"), pose.get("y"), pose.get("yaw") or 0.0
    if not isinstance(x, (int, float)) or not isinstance(y, (int, float)):
        return "还没有收到机器人的位置（未连接或尚未上报）"
    floor = telemetry.get("floor")
    if floor is None:
        floor = default_world().start.get("floor")
    heading = COMPASS_ZH[round(((float(yaw) % 360) / 45)) % 8]
    held = f"，夹着{telemetry['holding']}" if telemetry.get("holding") else ""
    return f"在{place_phrase(float(x), float(y), floor)}，朝{heading}{held}"


def place_phrase(x: float, y: float, floor: int) -> str:
    """3楼 a301（x 9.5 m，y 12.5 m）: the floor, the most telling place there, the point."""
    named = telling_place(x, y, floor)
    level = "室外" if floor == 0 else f"{floor}楼"
    spot = f" {named}{'附近' if floor == 0 else ''}" if named else ""
    return f"{level}{spot}（x {x:.1f} m，y {y:.1f} m）"


def blockage_json(b) -> dict:
    """A blockage as the API and the consoles have it: its fields and ``where`` it is (place_phrase)."""
    from . import blockages

    return {**b.to_json(), "where": place_phrase(*blockages.centre(b), b.floor)}


def telling_place(x: float, y: float, floor: int) -> str | None:
    """The most telling place the point is in (a room before the corridor it opens on), or None."""
    from planning.tasks.worldview import default_world, view_of

    world = default_world()
    rank = {c: k for k, c in enumerate(WHERE_ORDER)}
    named = sorted((n for n in view_of(world).places_at(x, y, floor)
                    if (world.place(n).entry.category or "spot") in rank or floor == 0),
                   key=lambda n: rank.get(world.place(n).entry.category, len(rank)))
    return named[0] if named else None


STATE_ZH = {"down": "放下", "lifted": "抬起", "open": "张开", "closed": "闭合", "extended": "伸出",
            "retracted": "收回", "stand": "站立", "hunker": "蹲下", "left_limb": "左臂", "right_limb": "右臂",
            "clamp": "夹钳", "scissors": "剪刀", "speculum": "窥镜"}


def status_summary(telemetry: dict | None) -> str:
    """报告状态: where the robot is (``where_summary``), then its gait and speed, its limbs and
    tools, its body, its balance, its battery (telemetry ``battery.percent``, when the robot
    reports one; the simulated robot does not), and whether it is carrying out an action."""
    where = where_summary(telemetry)
    if not (telemetry or {}).get("pose"):
        return where
    t = telemetry

    def zh(w):
        return STATE_ZH.get(w, str(w))

    parts = [where]
    pace = []
    if t.get("gait"):
        pace.append(f"步态 {t['gait']}")
    if isinstance(t.get("speed_mm_s"), (int, float)):
        moving = t.get("velocity_mm_s")
        pace.append(f"速度 {t['speed_mm_s']:g} mm/s" +
                    (f"（实测 {moving:.0f} mm/s）" if isinstance(moving, (int, float)) and moving >= 5 else ""))
    if pace:
        parts.append("，".join(pace))
    if isinstance(t.get("limbs"), dict) and t["limbs"]:
        parts.append("、".join(f"{zh(k)}{zh(v)}" for k, v in t["limbs"].items()))
    if isinstance(t.get("tools"), dict) and t["tools"]:
        parts.append("、".join(f"{zh(k)}{zh(v)}" for k, v in t["tools"].items()))
    body = t.get("body") if isinstance(t.get("body"), dict) else {}
    if body.get("height"):
        turned = body.get("rotate_deg")
        parts.append(f"机身{zh(body['height'])}" +
                     (f"，转 {turned:.0f}°" if isinstance(turned, (int, float)) and abs(turned) >= 1 else ""))
    if not t.get("holding"):
        parts.append("没有拿东西")
    stab = t.get("stability") if isinstance(t.get("stability"), dict) else {}
    if "stable" in stab:
        parts.append("稳定" if stab["stable"] else "不稳定")
    battery = t.get("battery") if isinstance(t.get("battery"), dict) else {}
    level = battery.get("percent")
    parts.append(f"电量 {level:.0f}%" if isinstance(level, (int, float)) else "电量未上报")
    parts.append("正在执行动作" if t.get("busy") else "空闲")
    return "；".join(parts)


def _turns_back(text: str) -> bool:
    """转回来 (anaphora.TURNED_BACK): a turn that would undo the last one."""
    from interaction.language.anaphora import TURNED_BACK

    return bool(TURNED_BACK.search(text))


def _beyond_said(word: str) -> tuple[str, str]:
    """How a refusal names ``word`` (lexicon ``beyond.called``: 每隔 → 定时执行) and what it says to
    say instead (``beyond.hints``: 走楼梯 → 坐电梯去五楼), else the help."""
    from interaction.language.lexicon import default_lexicon

    lex = default_lexicon()
    return lex.beyond_called.get(word, word), lex.beyond_hints.get(word) or "说“帮助”听听它能做什么"


def _repeat_max() -> int:
    from interaction.language.preprocess import REPEAT_MAX

    return REPEAT_MAX


def _asked(query: str, text: str):
    """``interaction.language.<query>(text)`` (where_query: 你在哪里; status_query: 报告状态;
    route_query: the place of 去a306怎么走); None when it fails, so that the text is read as a command."""
    from interaction import language

    try:
        return getattr(language, query)(text)
    except Exception:  # never the service
        log.exception("%s failed for %r", query, text[:80])
        return None


async def answer_route(robot_id: str, command: Command, *, source: str = "text", mode: str = "combined",
                       transcript: dict | None = None) -> dict:
    """Plan the Move a route question asks for, from where the robot is, and store it as
    ``answered`` with its length and time in the reason; the robot is sent nothing."""
    plan_json, reason = None, None
    state = await planning_state(robot_id)
    if command.error or command.needs:
        reason = "不知道去哪里：" + (command.error or ", ".join(command.needs))
    else:
        plan_json, reason = await run_cpu(make_plan, command.to_json(), state)
    if plan_json is not None:
        reason = route_summary(plan_json)
        thing = next((a.target.name for a in command.actions if a.target and a.target.kind == "object"), None)
        if thing is not None:       # 危险品在哪里, 哪里有爆炸物: where the nearest is, and the others
            reason = (await run_cpu(thing_whereabouts, thing, plan_json, state) or "") + reason
    if plan_json is not None and _asks_if_passable(command.text or ""):      # 去a306的路通吗: yes first
        reason = "能走通：" + reason
    record = await _record(robot_id, command.text, source, mode, command.to_json(), None, None,
                           transcript, plan_json, reason, answered=True)
    await broadcast({"type": "interaction", "interaction": record})
    return record


def thing_whereabouts(name: str, plan: dict, state: dict | None) -> str | None:
    """危险品：最近的在 a306（3楼）；另有 a506（5楼）。: where the thing a route question's plan goes
    up to lies (the world's one nearest the plan's end, where the robot has set things down too:
    telemetry ``moved``; where the robot stands when the plan has no route), and the places of
    the others the word names; None when the world has no such thing."""
    from planning.tasks.facts import names_thing
    from planning.tasks.worldview import default_world, view_of

    ends = [a["waypoints"][-1] for a in plan["actions"] if a["type"] == "follow_path"]
    wv = view_of(default_world()).with_moves((state or {}).get("moved"))
    things = [o for o in wv.objects() if names_thing(name, o)]
    if not things:
        return None
    if ends:
        x, y, *f = ends[-1]
        floor = f[0] if f else (state or {}).get("floor")
    else:
        pose = (state or {}).get("pose") or {}
        x, y, floor = pose.get("x", 0.0), pose.get("y", 0.0), (state or {}).get("floor")
    near = min(things, key=lambda o: math.hypot(o["x"] - x, o["y"] - y) + (0 if o.get("floor") == floor else 1e6))

    def where(o: dict) -> str:
        room = o.get("place") or "?"
        return f"{room}（{o['floor']}楼）" if o.get("floor") else room

    others = list(dict.fromkeys(where(o) for o in things if o is not near and where(o) != where(near)))
    more = f"；另有 {'、'.join(others[:4])}{'…' if len(others) > 4 else ''}" if others else ""
    return f"{name}：最近的在 {where(near)}{more}。"


def _asks_if_passable(text: str) -> bool:
    """去a306的路通吗, 到电梯走得通吗: a route question that asks whether the way is open (去通道怎么走
    does not)."""
    from interaction.language.pipeline import PASSABLE_ASKED
    from interaction.language.preprocess import normalise

    return bool(PASSABLE_ASKED.search(normalise(text).replace(" ", "")))


def route_summary(plan: dict) -> str:
    """路线 …: the way a plan goes, its length and time, for a route question."""
    legs = [a for a in plan["actions"] if a["type"] in ("follow_path", "walk")]
    if not legs:
        return "已在目的地"
    metres = 0.0
    for a in legs:
        if a["type"] == "walk":
            metres += float(a.get("distance_m") or 0.0)
            continue
        w = a["waypoints"]     # walked on each floor; a floor change is the elevator's
        metres += sum(math.hypot(q[0] - p[0], q[1] - p[1]) for p, q in zip(w, w[1:])
                      if (p[2:3] or [None]) == (q[2:3] or [None]))
    floors = [w[2] for a in legs if a["type"] == "follow_path" for w in a["waypoints"] if len(w) > 2]
    via = [f for k, f in enumerate(floors) if k == 0 or f != floors[k - 1]]
    where = ("，经" + "→".join("室外" if f == 0 else f"{f}楼" for f in via)) if len(via) > 1 else ""
    seconds = round(float(plan.get("estimate_s") or 0))
    return f"路线 {metres:.1f} 米{where}，约 {_minutes(seconds)}（仅查询，未发送）"


async def record_rejection(robot_id: str, command: Command, reason: str, *, source: str, mode: str,
                           transcript: dict | None = None) -> dict:
    """Store an input the dialogue turned down (timeout, missing slot, cancelled) with its reason."""
    record = await _record(robot_id, command.text, source, mode, command.to_json(), None, None,
                           transcript, None, reason)
    await broadcast({"type": "interaction", "interaction": record})
    return record


# what 继续走 does not carry on with: the hands' work (a cut, a grip), which 继续 (继续执行) resumes
_HANDS_WORK = ("PickUp", "Take", "TakeOut", "Cut", "Clamp", "Loosen", "PutDown", "PutUp", "Stretch", "TakeBack")


async def resume(robot_id: str, text: str, *, source: str = "text", mode: str = "combined",
                 transcript: dict | None = None) -> dict:
    """继续: the robot's last command (not an immediate one: a stop, a speed change) when a stop or
    a pre-emption cut it short, planned again from where the robot is now for what it had not
    done (``_stopped_remainder``); with none, an answer that there is nothing to resume. 继续走 (``walks_on``)
    carries on only with walks and looks cut short (a round of the rooms), not with the hands' work;
    with none, it is the walk it says (the last walk's way, as 再走 is; 继续前进 ahead)."""
    from interaction.fusion import walks_on

    rest = await _stopped_remainder(robot_id)
    if walks_on(text) and (rest is None or any(a.verb in _HANDS_WORK for a in rest.actions)):
        # 继续走 with no walk cut short (nothing, or a cut): the walk it says
        command = await run_cpu(understand, text, await recall(robot_id))
        return await submit_command(robot_id, command, text=text, source=source, mode=mode, transcript=transcript)
    if rest is None:
        return await answer(robot_id, await run_cpu(understand, text),
                            "没有被停下的指令可以继续。nothing a stop cut short to resume",
                            source=source, mode=mode, transcript=transcript)
    return await submit_command(robot_id, rest, text=text, source=source, mode=mode, transcript=transcript)


async def correct(robot_id: str, text: str, said: str | None = None, *, source: str = "text",
                  mode: str = "combined", transcript: dict | None = None) -> dict:
    """不对，是a307 (``said``: what is right, ``language.correction`` of ``text`` when not given):
    the robot's command before, with that in its place (``language.corrected``), planned and
    sent. When the command before is still running or queued, it is cut short first (a stop), so
    the robot does not go on to a306 and then to a307; what the robot did of it is not done again,
    and a turn or a walk begun is undone as it goes the corrected way (``language.still_to_do``).
    A command that was refused is put right too (去a309 → 不对，是a306). A bare 不对, a correction
    that names nothing the command before has, and an order on a condition are answered, and
    nothing is stopped."""
    from interaction.language.corrections import corrected, still_to_do

    if said is None:
        said = await run_cpu(_asked, "correction", text) or ""
    async def reply(words: str) -> dict:
        return await answer(robot_id, await run_cpu(understand, text), words, source=source, mode=mode,
                            transcript=transcript)

    row = await _last_said(robot_id)
    if row is None:
        return await reply("没有可以更正的指令。nothing said before to correct")
    if row["then"]:
        return await reply(f"条件指令「{row['text']}」不能这样更正，请把整条指令再说一遍。"
                           "an order on a condition cannot be corrected in part; say it again whole")
    if not said:
        return await reply(f"哪里不对？请说出正确的部分，例如“不对，是a307”“错了，往左”"
                           f"（上一条指令：{_gist(row['command'])}）。say what is right, e.g. 不对，是a307")
    command = await run_cpu(corrected, Command.from_json(row["command"]), said)
    if command is None:
        return await reply(f"不知道「{said}」要改上一条指令（{_gist(row['command'])}）的哪一部分，"
                           "请把整条指令再说一遍。nothing in the command before to put that in; say it again whole")
    if row["status"] in (Interaction.Status.QUEUED, Interaction.Status.RUNNING):
        await database_sync_to_async(Interaction.objects.filter(pk=row["id"]).update)(
            reason=f"已被更正：{text}。corrected")
        await stop_robot(robot_id, f"corrected: {text[:40]}")
        await _settled(row["id"])
    rest = await run_cpu(still_to_do, Command.from_json(row["command"]), command, await _done_share(row["id"]))
    if rest is None:
        return await reply(f"上一条指令已经这样做了（{_gist(row['command'])}）。the command before already did that")
    return await submit_command(robot_id, dataclasses.replace(rest, text=text), text=text, source=source,
                                mode=mode, transcript=transcript)


async def _settled(iid: int, timeout_s: float = 3.0) -> None:
    """Until no action of interaction ``iid`` is running (a stop's report has come), or the timeout."""
    running = database_sync_to_async(lambda: ActionOutcome.objects.filter(interaction_id=iid, status="running").exists())
    deadline = time.monotonic() + timeout_s
    while await running() and time.monotonic() < deadline:
        await asyncio.sleep(0.05)


@database_sync_to_async
def _done_share(iid: int) -> dict[int, float]:
    """How much of each Command action of interaction ``iid`` the robot did: 1.0 when all its
    planned actions are done; the share of the one planned action a stop cut (its progress)."""
    share = {}
    for i, outs in _by_source(iid).items():
        if not isinstance(i, int):
            continue
        if all(o.status == "done" for o in outs):
            share[i] = 1.0
        elif len(outs) == 1 and outs[0].status in ("stopped", "failed", "running"):
            share[i] = _progress(outs[0])
    return share


def _by_source(iid: int) -> dict:
    """The planned actions' outcomes of interaction ``iid``, by the Command action each comes from."""
    from collections import defaultdict

    by_source = defaultdict(list)
    for o in ActionOutcome.objects.filter(interaction_id=iid).order_by("index"):
        by_source[o.action.get("source")].append(o)
    return by_source


def _progress(o: ActionOutcome) -> float:
    """How far an action got: the agent's share at the stop, else its last progress report."""
    got = (o.result or {}).get("progress")
    return float(got if isinstance(got, (int, float)) else o.progress or 0.0)


def _gist(command: dict) -> str:
    """移动 a307；转向 左边 45°: a Command's actions in short Chinese words, to say which command a
    correction would put right (its text may be a correction itself: 不对，是a307)."""
    parts = []
    for a in command.get("actions") or []:
        words = [zh_word(a["verb"])]
        if a.get("use"):
            words.append(zh_word(a["use"]))
        if a.get("object"):
            thing = a["object"]
            words.append((zh_word(thing["dir"]) + "的" if thing.get("dir") else "") + thing["name"])
        if a.get("target"):
            words.append(a["target"]["name"])
        if a.get("direction"):
            words.append(zh_word(a["direction"]))
        distance = a.get("distance") or {}
        if "m" in distance:
            words.append(f"{distance['m']:g} 米")
        elif "steps" in distance:
            words.append(f"{distance['steps']} 步")
        if a.get("angle_deg"):
            words.append(f"{a['angle_deg']:g}°")
        if a.get("duration_s"):
            words.append(f"{a['duration_s']:g} 秒")
        if a.get("gait"):
            words.append(a["gait"] + " 步态")
        parts.append(" ".join(words))
    return "；".join(parts)


@database_sync_to_async
def _last_said(robot_id: str) -> dict | None:
    """The robot's latest command that said an action (sent or refused; not a question, nor a
    bare stop): its text, its Command (fused, when it was), its status and its condition."""
    rows = Interaction.objects.filter(robot_id=robot_id, command__isnull=False).exclude(
        status=Interaction.Status.ANSWERED).order_by("-id")[:20]
    for row in rows:
        command = row.fused_command or row.command or {}
        verbs = [a.get("verb") for a in command.get("actions") or []]
        if not verbs or set(verbs) == {"Stop"}:
            continue
        return {"id": row.id, "text": row.text, "command": command, "status": row.status, "then": row.then}
    return None


@database_sync_to_async
def _stopped_remainder(robot_id: str) -> Command | None:
    """What the robot's latest non-immediate command had not done, if a stop cut it short
    (``_rest_of``: a place, a thing is planned again from where the robot now is, and what
    already holds is nothing to do)."""
    for row in Interaction.objects.filter(robot_id=robot_id, plan__isnull=False).exclude(
            status__in=[Interaction.Status.ANSWERED, Interaction.Status.REJECTED]).order_by("-id")[:50]:
        if (row.plan or {}).get("immediate"):
            continue
        if row.status != Interaction.Status.CANCELLED:
            return None         # the last command ran to its end, or is still running
        return _rest_of(row)
    return None


def _rest_of(row: Interaction) -> Command | None:
    """The Command of ``row`` less what it has done: its actions whose planned actions are all
    done are dropped; a walk or a turn cut in the middle keeps what was left of it (the metres
    the robot had not walked, the degrees it had not turned); any other action is planned again
    as said. None when nothing is left."""
    said = Command.from_json(row.fused_command or row.command)
    by_source = _by_source(row.id)
    rest = []
    for i, a in enumerate(said.actions):
        outs = by_source.get(i, [])
        if outs and all(o.status == "done" for o in outs):
            continue
        if len(outs) == 1 and outs[0].status in ("stopped", "failed", "cancelled"):
            o = outs[0]
            left = 1.0 - _progress(o)
            if o.action.get("type") == "walk" and a.target is None:
                left_m = float(o.action.get("distance_m") or 0.0) * left
                if left_m < 0.02:
                    continue
                a = dataclasses.replace(a, distance={"m": round(left_m, 2)}, duration_s=None)
            elif o.action.get("type") == "turn" and a.verb == "Turn":
                left_deg = abs(float(o.action.get("angle_deg") or 0.0)) * left
                if left_deg < 1.0:
                    continue
                a = dataclasses.replace(a, angle_deg=round(left_deg, 1))
        rest.append(a)
    if not rest:
        return None
    return Command(text=said.text, actions=rest, deixis=said.deixis, needs=[])


@database_sync_to_async
def _last_sent(robot_id: str) -> Command | None:
    """The Command (fused, when it was) of the robot's latest interaction that had a plan to send."""
    row = Interaction.objects.filter(robot_id=robot_id, plan__isnull=False).exclude(
        status__in=[Interaction.Status.ANSWERED, Interaction.Status.REJECTED]).order_by("-id").first()
    if row is None:
        return None
    return Command.from_json(row.fused_command or row.command)


@database_sync_to_async
def _record(robot_id, text, source, mode, command, fused, posture, transcript, plan, reason,
            answered: bool = False, then: dict | None = None, replied: bool = False) -> dict:
    with transaction.atomic():
        robot = Robot.objects.get(pk=robot_id)
        status = Interaction.Status.QUEUED if plan else Interaction.Status.REJECTED
        if answered and (plan or replied or not command.get("actions")):
            # a route question with its route, a question answered (你到哪了 parses as a walk too)
            status = Interaction.Status.ANSWERED
        elif plan and not plan.get("actions"):
            # 回到出发点 at the start, 右臂复位 with the arm down: done as it stands (it waited forever
            # as queued, no action to report on it)
            status, reason = Interaction.Status.DONE, reason or NOTHING_TO_DO
        rec = Interaction.objects.create(
            robot=robot, source=source, mode=mode, text=text, command=command,
            fused_command=fused, posture=posture, transcript=transcript, plan=plan,
            status=status, reason=reason or "", then=then if plan and not answered else None)
        if plan and not answered:
            if plan.get("immediate"):
                _cancel_pending(robot_id, reason="pre-empted by " + (text or "an immediate command"))
            ActionOutcome.objects.bulk_create([
                ActionOutcome(interaction=rec, robot=robot, action_id=a["id"], index=i, action=a)
                for i, a in enumerate(plan["actions"])
            ])
    return rec.to_json()


def _cancel_pending(robot_id: str, reason: str) -> list[int]:
    """Mark every action the robot has not started as cancelled; returns the touched interactions."""
    touched = set()
    for o in ActionOutcome.objects.filter(robot_id=robot_id, status__in=("pending", "acked")):
        o.status = "cancelled"
        o.result = {"reason": reason}
        o.save(update_fields=["status", "result", "updated"])
        touched.add(o.interaction_id)
    for iid in touched:
        _refresh_interaction_status(iid)
    for rec in _waiting_for_a_plan(robot_id):      # a command waiting to be planned again is not
        rec.status, rec.reason = Interaction.Status.CANCELLED, reason
        rec.save(update_fields=["status", "reason", "updated"])
        touched.add(rec.id)
    return sorted(touched)


async def send_plan(robot_id: str, plan: dict) -> None:
    layer = get_channel_layer()
    await layer.group_send(robot_group(robot_id), {"type": "link.plan", "plan": plan,
                                                   "preempt": bool(plan.get("immediate"))})


async def stop_robot(robot_id: str, reason: str = "operator stop") -> list[dict]:
    """Stop now: the agent pre-empts everything; queued actions are cancelled here too."""
    layer = get_channel_layer()
    await layer.group_send(robot_group(robot_id), {"type": "link.stop"})
    touched = await database_sync_to_async(_cancel_pending)(robot_id, reason)
    records = []
    for iid in touched:
        rec = await get_interaction(iid)
        records.append(rec)
        await broadcast({"type": "interaction", "interaction": rec})
    return records


REPLANNED = ("前面的动作没有完成，已按机器人现在的位置重新规划。"
             "planned again from where the robot is: an action before it did not succeed")
_replanning: dict[str, asyncio.Lock] = {}


async def replan_waiting(robot_id: str) -> list[dict]:
    """Plan again, from where the robot is now, each command whose plan the agent did not run
    because it was planned to follow an action that did not succeed (robotsim.link.REPLAN): a walk
    that never reached the door its route was to go on from. They are sent in the order they were
    first sent. One whose goal cannot be planned from there is cancelled with why. Returns the
    records changed."""
    lock = _replanning.setdefault(robot_id, asyncio.Lock())
    out = []
    async with lock:
        for iid in await _waiting_to_be_planned_again(robot_id):
            rec = await _plan_again(robot_id, iid)
            if rec is not None:
                out.append(rec)
    return out


BLOCKED_DETOUR = ("路线被地图上没有的东西挡住了：它已记入地图，已从机器人现在的位置绕行。"
                  "the way was blocked by something the map does not show: it is on the map now, "
                  "and the robot goes round it")


async def detour(robot_id: str, iid: int) -> dict | None:
    """After a route of interaction ``iid`` was blocked by something the map did not show (its
    points are on the map now, hexweb.blockages): what the command had still to do, planned from
    where the robot is, round it, and sent as a record of its own. At most HEX_DETOURS times for
    one command (a detour blocked in turn counts on); a goal with no way round is recorded as
    refused, saying so. Runs before the commands behind it are planned again (the same lock).
    The check of an order on a condition (去a305看看有没有人，有人就…) hands what follows it to its
    detour; with no detour, what follows is refused as for any check that did not finish."""
    from django.conf import settings

    from .models import Blockage

    lock = _replanning.setdefault(robot_id, asyncio.Lock())
    async with lock:
        row = await database_sync_to_async(Interaction.objects.filter(pk=iid).first)()
        if row is None or not row.plan or row.plan.get("detoured"):     # a report resent: one detour
            return None
        found = await database_sync_to_async(lambda: [blockage_json(b) for b in Blockage.objects.filter(interaction_id=iid)])()
        for b in found:         # the consoles draw it on their maps
            await broadcast({"type": "blockage", "blockage": b})
        row.plan = {**row.plan, "detoured": True}
        await database_sync_to_async(row.save)(update_fields=["plan"])
        count = int(row.plan.get("detour") or 0) + 1
        rest = await database_sync_to_async(_rest_of)(row) if count <= settings.HEX_DETOURS else None
        taken = await _take_then(iid) if row.then is not None else None
        record = None
        if rest is not None:
            state, plan_json, reason = await _plan_now(robot_id, rest)
            sent = bool(plan_json and plan_json.get("actions"))
            if plan_json is not None:
                plan_json["detour"] = count
                reason = BLOCKED_DETOUR
            else:
                reason = f"路线被地图上没有的东西挡住了，绕不过去：{reason}"
            record = await _record(robot_id, row.text, row.source, row.mode, rest.to_json(), None, row.posture,
                                   None, plan_json, reason, then=taken[0] if taken and sent else None)
            if taken and sent:          # the detour's look is the check now
                await _link_followup(iid, record["id"])
                taken = None
            if sent:
                await send_plan(robot_id, plan_json)
                await remember(robot_id, state, plan_json, rest)
                log.info("interaction %s blocked: detour %s as %s", iid, count, record["id"])
            await broadcast({"type": "interaction", "interaction": record})
        if taken:           # no detour looks: what followed the check is refused, as the check did not finish
            failed = await get_interaction(iid)
            followup = await _follow(robot_id, failed, *taken)
            await _link_followup(iid, followup["id"])
    return record


def _waiting_for_a_plan(robot_id: str) -> list[Interaction]:
    """The robot's commands waiting to be planned again (``_waits_to_be_planned_again``), in the
    order they were first sent."""
    rows = (Interaction.objects.filter(robot_id=robot_id, status=Interaction.Status.QUEUED, plan__isnull=False)
            .annotate(sent=Min("outcomes__id")).order_by("sent", "id").prefetch_related("outcomes"))
    return [row for row in rows if _waits_to_be_planned_again(list(row.outcomes.all()))]


@database_sync_to_async
def _waiting_to_be_planned_again(robot_id: str) -> list[int]:
    return [row.id for row in _waiting_for_a_plan(robot_id)]


async def _plan_again(robot_id: str, iid: int) -> dict | None:
    row = await database_sync_to_async(Interaction.objects.filter(pk=iid).first)()
    if row is None:
        return None
    executable = Command.from_json(row.fused_command or row.command)
    state, plan_json, reason = await _plan_now(robot_id, executable)
    rec = await database_sync_to_async(_put_plan_again)(iid, plan_json, reason)
    if rec is None:         # stopped meanwhile, or planned again already
        return None
    if rec["status"] == Interaction.Status.QUEUED:
        await send_plan(robot_id, plan_json)
        await remember(robot_id, state, plan_json, executable)
        log.info("interaction %s planned again as plan %s", iid, plan_json["id"])
    await broadcast({"type": "interaction", "interaction": rec})
    if rec.get("condition") and rec["status"] != Interaction.Status.QUEUED:
        await after_check(robot_id, rec)
    return rec


def _put_plan_again(iid: int, plan: dict | None, reason: str | None) -> dict | None:
    with transaction.atomic():
        rec = Interaction.objects.select_for_update().filter(pk=iid).first()
        if rec is None or rec.status != Interaction.Status.QUEUED \
                or not _waits_to_be_planned_again(list(rec.outcomes.all())):
            return None
        if plan is None:
            rec.status = Interaction.Status.CANCELLED
            rec.reason = (f"前面的动作没有完成，从机器人现在的位置无法执行：{reason}"
                          f"（planned again from where the robot is: an action before it did not succeed）")
        elif not plan.get("actions"):
            rec.plan, rec.status, rec.reason = plan, Interaction.Status.DONE, NOTHING_TO_DO
        else:
            rec.outcomes.all().delete()
            rec.plan, rec.reason = plan, REPLANNED
            ActionOutcome.objects.bulk_create([
                ActionOutcome(interaction=rec, robot_id=rec.robot_id, action_id=a["id"], index=i, action=a)
                for i, a in enumerate(plan["actions"])])
        rec.save(update_fields=["plan", "status", "reason", "updated"])
        return rec.to_json()


@database_sync_to_async
def get_interaction(iid: int) -> dict | None:
    rec = Interaction.objects.filter(pk=iid).first()
    return rec.to_json() if rec else None


# --- the robot's side of the conversation -------------------------------------------------------

NOTHING_TO_DO = "无需执行：要求的已经做到（机器人已在那里，或已是那个姿态）。nothing to do: every goal already holds"
STALE_COMMAND = "指令发出太久，机器人连上时已过期，未执行。the command was sent too long before the robot connected; not done"
AGENT_RESTARTED = "机器人代理已重启，未完成的动作不再执行。the robot agent restarted; what it had begun is not done again"


@database_sync_to_async
def resend_list(robot_id: str, held: list[str], last_done: str | None,
                boot: str | None = None) -> tuple[list[dict], list[dict], dict, dict]:
    """After a hello: the actions to (re)send (not final, not already held by the agent), the
    interactions changed by cancelling the rest, the action each resent action's plan was
    planned to follow (``afters`` by plan id, robotsim.link) and the map points of the resent
    reaches on things (``aims`` by action id). An agent that says it is another process than
    the last (``boot``) gets no action an earlier one acknowledged: they were planned for the robot
    as it stood then, and a restarted robot would do them again from wherever it is; they are
    cancelled with the reason. What no agent acknowledged (sent while the robot was offline) is
    delivered, unless it was sent longer ago than HEX_RESEND_MAX_AGE_S: cancelled too, as stale."""
    from django.conf import settings

    robot = Robot.objects.get(pk=robot_id)
    oldest = timezone.now() - datetime.timedelta(seconds=settings.HEX_RESEND_MAX_AGE_S)
    restarted = bool(boot and robot.agent_boot and boot != robot.agent_boot)
    if last_done:
        robot.last_done_action = last_done
    if boot:
        robot.agent_boot = boot[:64]
    robot.last_seen = timezone.now()
    robot.save(update_fields=["last_done_action", "last_seen", "agent_boot"])
    out: list[dict] = []
    afters: dict[str, str] = {}
    aims: dict[str, list] = {}
    dropped: dict[int, str] = {}
    for o in ActionOutcome.objects.filter(robot_id=robot_id).exclude(status__in=FINAL_STATUSES) \
            .select_related("interaction"):
        if o.action_id in held:
            continue
        why = AGENT_RESTARTED if restarted and o.status != "pending" else \
            STALE_COMMAND if o.status == "pending" and o.interaction.created < oldest else None
        if why is None:
            out.append(o.action)
            plan = o.interaction.plan or {}
            if isinstance(plan.get("id"), str) and isinstance(plan.get("after"), str):
                afters[plan["id"]] = plan["after"]
            if isinstance(plan.get("aims"), dict) and o.action_id in plan["aims"]:
                aims[o.action_id] = plan["aims"][o.action_id]
            continue
        o.status, o.result = "cancelled", {"status": "cancelled", "reason": why}
        o.save(update_fields=["status", "result", "updated"])
        dropped[o.interaction_id] = why
    recs = []
    for iid, why in sorted(dropped.items()):
        _refresh_interaction_status(iid)
        rec = Interaction.objects.get(pk=iid)
        if rec.status == "cancelled" and rec.reason in ("", "stopped"):
            rec.reason = why
            rec.save(update_fields=["reason", "updated"])
        recs.append(rec.to_json())
    return out, recs, afters, aims


@database_sync_to_async
def mark_acked(action_ids: list[str]) -> None:
    ActionOutcome.objects.filter(action_id__in=action_ids, status="pending").update(
        status="acked", updated=timezone.now())


@database_sync_to_async
def apply_report(robot_id: str, report: dict) -> dict | None:
    """Store an action's progress or outcome; idempotent (a final status is never overwritten)."""
    with transaction.atomic():
        o = ActionOutcome.objects.select_for_update().filter(
            action_id=report.get("action_id"), robot_id=robot_id).first()
        if o is None:
            return None
        if o.status in FINAL_STATUSES:
            return o.interaction.to_json()
        status = report.get("status")
        if status in ("running", *FINAL_STATUSES):
            o.status = status
        if isinstance(report.get("progress"), (int, float)):
            o.progress = max(0.0, min(1.0, float(report["progress"])))
        if status == "done":
            o.progress = 1.0
        if report.get("result") is not None:
            o.result = report["result"]
        o.save()
        if status == "failed" and isinstance(o.result, dict) and o.result.get("blocked"):
            from . import blockages

            b = blockages.record(robot_id, o.interaction_id, o.result["blocked"])
            if b is not None:
                o.result = {**o.result, "blockage": b.id}
                o.save(update_fields=["result"])
        if status in FINAL_STATUSES:
            Robot.objects.filter(pk=robot_id).update(last_done_action=o.action_id)
        _refresh_interaction_status(o.interaction_id)
        return o.interaction.to_json()


# the robot agent's reasons for an action that failed (robotsim.executor), in the operator's words
_AGENT_REASONS_ZH = (
    (r"^no (.+) in view$", "视野里没有{0}"),
    (r"^(clamp|scissors|speculum) did not reach (open|closed|extended|retracted)$", "{0}没能{1}"),
    (r"^stop requested$", "已停下"),
    (r"^blocked: no headway for (\S+) s, .*$", "路被挡住了（{0} 秒没有前进）"),
    (r"^unstable: (.+)$", "不稳定：{0}"),
    (r"^over limits: (.+)$", "超出限制：{0}"),
    (r"^bad params: (.+)$", "参数有误：{0}"),
    (r"^busy executing (.+)$", "机器人正忙"),
)


def agent_reason(reason: str, action: dict | None, command: dict | None) -> str:
    """An agent's failure reason as the host says it: 第1步（观察）：视野里没有危险品。no 危险品 in view.
    The step is the Command action the failed one comes from (its ``source``), as planning's
    refusals count them; a reason with no Chinese words of its own is kept as the agent said it."""
    zh = None
    for pattern, words in _AGENT_REASONS_ZH:
        m = re.match(pattern, reason or "")
        if m:
            zh = words.format(*[STATE_ZH.get(g, g) for g in m.groups()])
            break
    if zh is None:
        return reason
    source = (action or {}).get("source")
    said = (command or {}).get("actions") or []
    step = (zh_step(said[source]["verb"], source) + "：") if isinstance(source, int) and 0 <= source < len(said) \
        and isinstance(said[source], dict) and said[source].get("verb") else ""
    return f"{step}{zh}。{reason}"


def _refresh_interaction_status(iid: int) -> None:
    """The record's status from its actions' outcomes. In a round of looks (two or more: 检查所有
    房间有没有危险品) a look that found nothing is an answer, not a failure: the round goes on
    ``running`` and ends ``done``, and its reason, once it has ended, is what each look found
    (``round_summary``)."""
    rec = Interaction.objects.get(pk=iid)
    outcomes = sorted(rec.outcomes.all(), key=lambda o: o.index)
    statuses = [o.status for o in outcomes]
    if not statuses or _waits_to_be_planned_again(outcomes):     # it stays queued
        return
    looks_round = sum((o.action or {}).get("type") in LOOKS for o in outcomes) >= 2
    failed = [o for o in outcomes if o.status == "failed"
              and not (looks_round and (o.action or {}).get("type") in LOOKS)]
    ended = all(s in FINAL_STATUSES for s in statuses)
    summary = round_summary(outcomes) if looks_round and ended else None
    if failed:
        new = "failed"
        command = rec.fused_command or rec.command
        reasons = [agent_reason(o.result.get("reason"), o.action, command)
                   for o in failed if o.result and o.result.get("reason")]
        rec.reason = "; ".join(r for r in reasons if r) or rec.reason
        if summary:
            rec.reason = f"{rec.reason}；{summary}" if rec.reason else summary
    elif all(s in ("done", "failed") for s in statuses):      # (failed: looks of a round that found nothing)
        new = "done"
        if summary:
            rec.reason = summary
    elif ended:
        new = "cancelled" if any(s in ("stopped", "cancelled") for s in statuses) else "done"
        if new == "cancelled" and not rec.reason:
            rec.reason = "stopped"
        if summary and new == "cancelled" and ROUND_PREFIX not in (rec.reason or ""):
            rec.reason = f"{rec.reason}；{summary}"
    elif any(s in ("running", "done", "stopped", "failed") for s in statuses):
        new = "running"
    else:
        new = "queued"
    if new != rec.status:
        rec.status = new
        rec.save(update_fields=["status", "reason", "updated"])


ROUND_PREFIX = "侦察结果"
ROUND_NAMES = 4         # the things named for a place a look for nothing in particular saw


def round_summary(outcomes) -> str | None:
    """What a round of looks found, by place (each look is where the walk before it ended): 侦察结果
    （10 处）：a306 发现危险品；a301、a302、… 没有发现危险品, or for looks for nothing in particular
    a301 看到桌子、箱子. None when fewer than two looks ended."""
    at, looks = None, []
    for o in sorted(outcomes, key=lambda o: o.index):
        a = o.action or {}
        if a.get("type") == "follow_path" and a.get("waypoints"):
            at = a["waypoints"][-1]
        elif a.get("type") in LOOKS and o.status in ("done", "failed"):
            looks.append((o, _look_place(at)))
    if len(looks) < 2:
        return None
    by_thing: dict[str, tuple[list, list]] = {}
    parts = []
    for o, place in looks:
        result, thing = o.result or {}, (o.action or {}).get("object")
        if thing:
            found, none = by_thing.setdefault(thing, ([], []))
            (found if result.get("found") else none).append(place)
            continue
        names = list(dict.fromkeys(d.get("object") for d in result.get("detections") or []
                                   if isinstance(d, dict) and d.get("object")))
        parts.append(f"{place} 看到{'、'.join(names[:ROUND_NAMES])}{' 等' if len(names) > ROUND_NAMES else ''}"
                     if names else f"{place} 没有看到东西")
    for thing, (found, none) in by_thing.items():
        if found:
            parts.append(f"{'、'.join(dict.fromkeys(found))} 发现{thing}")
        if none:
            parts.append(f"{'、'.join(dict.fromkeys(none))} 没有发现{thing}")
    return f"{ROUND_PREFIX}（{len(looks)} 处）：" + "；".join(parts)


def _look_place(at) -> str:
    """Where a look was: the place a walk ended at (``at``: its last waypoint), or 出发处."""
    if not isinstance(at, (list, tuple)) or len(at) < 2:
        return "出发处"
    x, y, floor = float(at[0]), float(at[1]), at[2] if len(at) > 2 else None
    if floor is None:
        return f"（x {x:.1f} m，y {y:.1f} m）"
    return telling_place(x, y, int(floor)) or place_phrase(x, y, int(floor))


async def broadcast(event: dict) -> None:
    """Tell every open console (latest wins on their side)."""
    layer = get_channel_layer()
    await layer.group_send(CONSOLES, {"type": "console.event", "event": event})
