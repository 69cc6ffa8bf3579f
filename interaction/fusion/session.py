"""One operator console's interaction: modes, the fusion window and the dialogue.

:class:`InteractionSession` is synchronous and knows nothing of Django: the
host feeds it utterances (``on_text``), camera frames' detections
(``on_frame``) or stable posture detections (``on_posture``), console
actions (``on_mode``, ``confirm``, ``cancel``) and clock ticks (``tick``);
each call returns the :class:`Event` list the host acts on. A ``dispatch`` event carries a complete Command for the host to plan
and send to the robot; the session decides what is dispatched and when. A ``query``
event (去a306怎么走, a306在哪里: ``interaction.language.route_query``) carries the Move whose
route answers the question, to plan and show, never to send; a pending command stays pending.
A ``where`` event (你在哪里, 报告位置: ``interaction.language.where_query``; 报告状态, 现在速度是多少:
``status_query``; 前面的路通吗: ``ahead_query``) asks the host for the robot's position, its state,
or how far the way ahead is open, answered from its telemetry and the map; nothing is sent either.
A ``cleared`` event (路通了, a302门口的障碍物搬走了, 清除所有障碍记录:
``interaction.language.cleared_statement``) asks the host to clear what robots found in the way
there (hexweb.blockages); nothing is sent. A ``resume`` event (继续, 接着走) asks the host to plan again, from
where the robot is, what the robot's last command had not done when a stop cut it short.

Behaviour
---------
Modes (:class:`~interaction.fusion.modes.Mode`), shown by every event's ``mode``:

- **posture**: silent. A stable command posture becomes ``posture_command(id)``
  and is dispatched (deictic ones too: ``1Left`` turns left). Speech is ignored,
  except an utterance that switches the mode.
- **speech**: utterances are parsed and dispatched. Postures are ignored, except
  ``Four`` (back to the mode before speech) and the intention postures (dialogue acts). A Command
  that needs a direction asks for it to be said (请说出目标方向).
- **combined**: utterances are parsed; when one has a demonstrative and needs a
  direction, the best-scoring deictic posture seen inside its fusion window
  (``t0 - window_before_s`` … ``t1 + window_after_s``) fills the slot by the
  part-of-speech rule (:func:`~interaction.fusion.slots.fuse`); a posture seen
  after the window closed (a late transcript) does not count, and when none
  counts the session asks (below). Deictic postures are held for fusion, never
  dispatched alone; other command postures are dispatched as in posture mode.

Switching: ``Four`` means "switch to voice mode" (spec/postures.md): from posture
or combined mode it switches to speech mode; in speech mode it switches back to
the mode that was active before speech (combined when the session began in
speech mode), so the operator toggles with one posture. An utterance
recognised by ``interaction.language.mode_switch`` (切换到手势模式 / 语音模式 /
组合模式) or the console (``on_mode``) sets a mode. A change of mode cancels
whatever is pending.

Dialogue:

- A Command whose ``needs`` a direction can fill (``direction``, ``object.dir``,
  ``target.dir``) and that the window did not fill makes the session ``ask``
  (请指向目标方向; in speech mode 请说出目标方向) and wait up to
  ``needs_timeout_s`` for a deictic posture (combined mode) or a spoken
  direction (左边, 向右 …: the language lexicon's direction words, in either
  mode); the answer fills the slot (``answer``), or on timeout the Command is
  ``rejected`` with the reason. Needs no direction can fill (``object``,
  ``target``) are rejected at once, naming the missing slot.
- With ``confirm_destructive`` (default on) a Command that cuts or releases
  (the verbs of ``data/dialogue.json`` ``confirm.verbs``: Cut, Loosen) first
  emits ``confirm_request`` (确认剪断电线？; a tool alone cuts or frees nothing and
  is asked about as a tool move: 确认合上剪刀？ for TwoTogether, 确认松开夹钳？) and waits up to
  ``confirm_timeout_s`` (default ``needs_timeout_s``).
- Intention postures: ``OK`` confirms, ``ThumbDown`` cancels, ``Rock`` repeats
  the last dispatched command (through the same confirmation; spoken: 重复, 再来一次), ``Pinch`` asks
  the pending question again (and restarts its wait), ``ThumbUp``
  acknowledges. Spoken 确认/好的 … and 取消/算了 … (``data/dialogue.json``; the
  whole utterance, so 确认一下 is still parsed) and the console's
  ``confirm()``/``cancel()`` do the same as OK and ThumbDown; with nothing
  pending they answer ``info``, never a robot action, except a spoken 取消
  (``cancel_stops``), which then cancels what the robot is doing: the Stop.
- An order on a condition (如果发现爆炸物就剪断电线; ``language.condition``) is a
  ``conditional`` event whose command is the check (the look) under the words
  said (``condition`` holds the rest); the host sends the look and, once the robot
  has seen the thing, the rest. A look that needs a pointing (如果那边有人就停下)
  asks for one first, as any command does.
- A new Command (from any channel) while something is pending cancels the
  pending one (``cancelled``, superseded) and is handled instead; an utterance
  that is no instruction is rejected and leaves the pending one waiting.

Postures come in two ways. ``on_frame`` takes every processed camera frame's
detections, runs ``interaction.postures.StableFilter`` itself (a posture acts
once when held for ``stable_k`` frames) and keeps a deictic posture's hold
alive in the fusion window for as long as the frames go on showing it.
``on_posture`` takes a detection that is already stable (one act per call).
"""
from __future__ import annotations

import json
import re
import time
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Callable, Optional

from interaction.command import Command
from interaction.fusion.modes import Mode
from interaction.fusion.slots import DIRECTIONAL_NEEDS, answer, copy_command, fuse, posture_id
from interaction.fusion.window import FusionWindow

_DIALOGUE = json.loads((Path(__file__).with_name("data") / "dialogue.json").read_text(encoding="utf-8"))
_MSG = _DIALOGUE["messages"]

EVENT_KINDS = ("dispatch", "ask", "confirm_request", "rejected", "cancelled", "mode", "ack", "info", "query",
               "where", "resume", "conditional", "correct", "cleared")
DESTRUCTIVE_VERBS = tuple(_DIALOGUE["confirm"]["verbs"])

# Replies are matched whole, after dropping punctuation and polite fillers.
_REPLY_STRIP = re.compile(r"[\s，。！？、,.!?;；:：~～]+|^请|吧$|啊$|呀$")


@dataclass
class Event:
    """What the session tells the host to do or show.

    ``kind`` is one of :data:`EVENT_KINDS`; ``mode`` is the session's mode after
    the event (stored with each interaction record); ``text`` is the console
    line (prompt, reason, message); ``command`` the Command concerned (for
    ``dispatch`` the complete one to plan); ``parsed`` the spoken Command before
    fusion, when fusion changed it; ``awaiting`` the slots an ``ask`` waits for;
    ``source`` what caused it (``speech``, ``posture``, ``console``, ``timeout``);
    ``posture`` the posture id involved and ``detection`` its PostureDetection JSON
    (score, box, hand) when it came from the detector; ``t`` the session clock.
    """

    kind: str
    mode: Mode
    text: str = ""
    command: Optional[Command] = None
    parsed: Optional[Command] = None
    awaiting: list[str] = field(default_factory=list)
    source: Optional[str] = None
    posture: Optional[str] = None
    detection: Optional[dict] = None
    t: Optional[float] = None
    condition: Optional[Any] = None     # a ``conditional`` event's language.Condition

    def __post_init__(self):
        if self.kind not in EVENT_KINDS:
            raise ValueError(f"unknown event kind {self.kind!r}")
        self.mode = Mode(self.mode)

    def to_json(self) -> dict[str, Any]:
        return {
            "kind": self.kind, "mode": self.mode.value, "text": self.text,
            "command": self.command.to_json() if self.command else None,
            "brackets": self.command.to_brackets() if self.command else None,
            "parsed": self.parsed.to_json() if self.parsed else None,
            "awaiting": list(self.awaiting), "source": self.source,
            "posture": self.posture, "detection": self.detection, "t": self.t,
            "condition": self.condition.to_json() if self.condition is not None else None,
        }


@dataclass
class _Pending:
    command: Command
    stage: str                 # "ask": waiting for a pointing; "confirm": waiting for a yes
    deadline: float
    source: str
    parsed: Optional[Command] = None
    posture: Optional[str] = None
    detection: Optional[dict] = None
    condition: Optional[Any] = None     # an order on a condition whose look waits for a pointing


def _language():
    from interaction import language
    return language


def _postures():
    from interaction import postures
    return postures


class InteractionSession:
    """The interaction state of one operator console (see the module docstring).

    Not thread-safe: the host makes one call at a time (and runs them off its event loop,
    since ``on_text`` parses).
    """

    def __init__(self, mode: Mode = Mode.COMBINED, *, window_before_s: float = 2.0,
                 window_after_s: float = 2.0, needs_timeout_s: float = 10.0,
                 confirm_destructive: bool = True, confirm_timeout_s: Optional[float] = None,
                 stable_k: int = 5, min_score: float = 0.5, history: int = 64,
                 clock: Callable[[], float] = time.monotonic,
                 parse: Optional[Callable[[str], Command]] = None):
        self.mode = Mode(mode)
        self.window = FusionWindow(window_before_s, window_after_s, maxlen=history)
        self.needs_timeout_s = float(needs_timeout_s)
        self.confirm_destructive = bool(confirm_destructive)
        self.confirm_timeout_s = float(needs_timeout_s if confirm_timeout_s is None else confirm_timeout_s)
        self._stable = _postures().StableFilter(k=stable_k, min_score=min_score)
        self._clock = clock
        self._parse = parse
        self._pending: Optional[_Pending] = None
        self._last: Optional[Command] = None
        self._held: Optional[str] = None    # the stable posture the frames go on showing
        self._last_frame_t: Optional[float] = None
        self._before_speech: Optional[Mode] = None   # where Four goes back to from speech mode

    # ---- what the console shows -------------------------------------------------
    @property
    def pending(self) -> Optional[dict[str, Any]]:
        """The question waiting for an answer (stage, command, awaiting, deadline), or None."""
        p = self._pending
        if p is None:
            return None
        return {"stage": p.stage, "command": p.command.to_json(), "deadline": p.deadline,
                "awaiting": [n for n in p.command.needs if n in DIRECTIONAL_NEEDS]}

    @property
    def last_command(self) -> Optional[Command]:
        """The last dispatched Command (what ``Rock`` repeats)."""
        return self._last

    def to_json(self) -> dict[str, Any]:
        """What the console shows of the session: mode, the pending question, the last command."""
        p = self._pending
        prompt = self._prompt_event(p, p.source, p.posture).text if p is not None else None
        return {"mode": self.mode.value, "mode_label": self.mode.label,
                "pending": None if p is None else {**self.pending, "prompt": prompt},
                "last_command": self._last.to_json() if self._last else None}

    # ---- inputs -----------------------------------------------------------------
    def on_text(self, text: str, t0: Optional[float] = None, t1: Optional[float] = None) -> list[Event]:
        """Handle an utterance (typed, or ASR's transcript spoken from t0 to t1).

        Without times the utterance is taken as said now; with only ``t0`` it is
        taken to end now.
        """
        now = self._clock()
        events = self._expire(now)
        t0, t1 = _span(t0, t1, now)
        switch = _language().mode_switch(text)
        if switch is not None:
            return events + self._switch(Mode(switch), "speech")
        if self.mode is Mode.POSTURE:
            return events + [self._event("info", _MSG["ignored_speech"].format(text=text), source="speech")]
        said = _language().correction(text)
        if said is not None:        # 不对，是a307
            return events + self._correct(said, text, t0, t1)
        reply = _reply(text)
        if reply == "cancel" and (self._pending is not None or not _cancel_stops(text)):
            return events + self._cancel("speech")
        if reply == "confirm" or (self._pending is not None and self._pending.stage == "confirm"
                                  and _says_it_again(text, self._pending.command)):
            return events + self._confirm("speech")
        helped = help_text(text)
        if helped:                  # 帮助; 遇到障碍就停下 (a rule the robot keeps anyway)
            return events + [self._event("info", helped, source="speech")]
        if reply == "repeat":
            return events + self._act("repeat", "speech")
        if reply == "resume":       # 继续: the host knows what the stop cut short, and plans the rest
            return events + [self._event("resume", _MSG["walk_on" if walks_on(text) else "resume"], source="speech")]
        if _language().cleared_statement(text) is not None:
            # 路通了, 清除所有障碍记录: the host clears the blockages robots met; a pending command stays pending
            return events + [self._event("cleared", _MSG["cleared"], command=Command(text=text, error="no_action"),
                                         source="speech")]
        asked = "where_query" if _language().where_query(text) else \
            "status_query" if _language().status_query(text) else \
            "ahead_query" if _language().ahead_query(text) else \
            "blockages_query" if _language().blockages_query(text) else None
        if asked:
            # 你在哪里, 报告状态: the host answers from the robot's telemetry; a pending command stays pending
            return events + [self._event("where", _MSG[asked], command=self._parse_text(text), source="speech")]
        place = _language().route_query(text)
        if place is not None:
            # 去a306怎么走: the way there, to show; a pending command stays pending
            command = replace(self._parse_text("去" + place), text=text)
            return events + [self._event("query", _MSG["route_query"].format(place=place), command=command,
                                         source="speech")]
        said = _spoken_direction(text)
        if said is not None and self._pending is not None and self._pending.stage == "ask":
            p, self._pending = self._pending, None
            return events + self._submit(answer(p.command, direction=said), "speech", parsed=p.parsed or p.command,
                                         condition=p.condition)
        cond = _language().condition(text)
        if cond is not None:
            # 如果发现爆炸物就剪断电线: the host sends the look now and the rest once it has seen one
            check = replace(self._parse_text(cond.check), text=text)
            fused, used = check, None
            if self.mode is Mode.COMBINED and check.deixis is not None:
                used = self.window.select(t0, t1)       # 如果那边有人就停下 + 1Right: the look that way
                if used is not None:
                    fused = fuse(check, used.posture)
            events += self._supersede()
            # with no pointing yet (如果那边有人就停下), it asks for one, as any command would
            return events + self._submit(fused, "speech", parsed=check if used else None,
                                         posture=used.posture if used else None,
                                         detection=_detection_json(used.detection) if used else None,
                                         condition=cond)
        parsed = self._parse_text(text)
        if parsed.error is not None:
            return events + [self._rejected(parsed, "speech")]
        command, used = parsed, None
        if self.mode is Mode.COMBINED and parsed.deixis is not None:
            used = self.window.select(t0, t1)
            if used is not None:
                command = fuse(parsed, used.posture)
        events += self._supersede()
        return events + self._submit(command, "speech", parsed=parsed, posture=used.posture if used else None,
                                     detection=_detection_json(used.detection) if used else None)

    def on_frame(self, detections, t: float) -> list[Event]:
        """Handle one camera frame's detections (best first) seen at ``t``.

        The posture acts (as :meth:`on_posture`) in the frame where it becomes
        stable; while later frames go on showing it, a deictic one stays seen
        in the fusion window, and answers a question asked meanwhile (the
        operator was already pointing when the session asked).
        """
        detections = list(detections)
        if self._last_frame_t is not None and not 0.0 <= t - self._last_frame_t <= self._stable.max_gap_s:
            self._held = None               # a stalled stream holds nothing (the filter starts over too)
        self._last_frame_t = t
        stable = self._stable.update(detections, t)
        if stable is not None:
            self._held = stable.posture
            return self.on_posture(stable, t)
        events = self._expire(self._clock())
        best = next((d for d in detections if d.score >= self._stable.min_score), None)
        if best is None or best.posture != self._held:
            self._held = None
            return events
        if self.window.add(best, t) is not None and self.mode is Mode.COMBINED:
            events += self._answer_pending(best)
        return events

    def on_posture(self, detection, t: float) -> list[Event]:
        """Handle one stable posture detection (id, PostureDetection or its dict) seen at ``t``."""
        events = self._expire(self._clock())
        pid = posture_id(detection)
        if pid is None:
            return events
        sighting = self.window.add(detection, t)
        act = _postures().INTENTIONS.get(pid)
        if act is not None:
            return events + self._act(act, "posture", pid)
        if self.mode is Mode.SPEECH:
            return events
        if self.mode is Mode.COMBINED and sighting is not None:
            return events + self._answer_pending(detection)
        command = _postures().posture_command(pid)
        if command is None:
            return events
        events += self._supersede()
        return events + self._submit(command, "posture", posture=pid, detection=_detection_json(detection))

    def on_mode(self, mode: Mode) -> list[Event]:
        """The console's mode switch."""
        return self._expire(self._clock()) + self._switch(Mode(mode), "console")

    def tick(self) -> list[Event]:
        """Reject what waited past its timeout; call it periodically (e.g. every 0.5 s)."""
        return self._expire(self._clock())

    def confirm(self) -> list[Event]:
        """The console's confirm button (the same as the OK posture)."""
        return self._expire(self._clock()) + self._confirm("console")

    def cancel(self) -> list[Event]:
        """The console's cancel button (the same as the ThumbDown posture)."""
        return self._expire(self._clock()) + self._cancel("console")

    # ---- the dialogue -----------------------------------------------------------
    def _answer_pending(self, detection) -> list[Event]:
        """A deictic posture answers the pending question, if one asks for a pointing."""
        p = self._pending
        if p is None or p.stage != "ask":
            return []
        self._pending = None
        pid = posture_id(detection)
        return self._submit(answer(p.command, pid), "posture", parsed=p.parsed or p.command, posture=pid,
                            detection=_detection_json(detection), condition=p.condition)

    def _act(self, act: str, source: str, posture: Optional[str] = None) -> list[Event]:
        if act == "switch_mode":
            return self._switch(self.mode.after_four(self._before_speech), source, posture)
        if act == "confirm":
            return self._confirm(source, posture)
        if act == "cancel":
            return self._cancel(source, posture)
        if act == "repeat":
            if self._last is None:
                return [self._event("info", _MSG["nothing_to_repeat"], source=source, posture=posture)]
            return self._supersede() + self._submit(copy_command(self._last), source, posture=posture)
        if act == "ask_again":
            return self._ask_again(source, posture)
        if act == "acknowledge":
            return [self._event("ack", _MSG["ack"], command=self._last, source=source, posture=posture)]
        raise ValueError(f"unknown dialogue act {act!r}")

    def _correct(self, said: str, text: str, t0: float, t1: float) -> list[Event]:
        """不对，是a307 (``said``: a307). With a command waiting for a pointing or a yes, it is that
        command put right (a bare 不对 cancels it), or ``said`` read as what answers or replaces
        it; with none, the host puts right the command it sent before (a ``correct`` event)."""
        p = self._pending
        if p is None:
            return [self._event("correct", _MSG["correct"], source="speech")]
        if not said:
            return self._cancel("speech")
        fixed = _language().corrected(p.command, said)
        if fixed is None:
            return self.on_text(said, t0, t1)
        return self._supersede() + self._submit(replace(fixed, text=text), "speech")

    def _submit(self, command: Command, source: str, *, parsed: Optional[Command] = None,
                posture: Optional[str] = None, detection: Optional[dict] = None,
                condition=None) -> list[Event]:
        """Decide what a new Command needs: a pointing, a confirmation, or nothing more. With a
        ``condition``, the Command is its check (the look): once complete it is a ``conditional``
        event, never a confirmation (a look destroys nothing; what follows was ordered as said)."""
        parsed = parsed if parsed is not None and parsed.to_json() != command.to_json() else None
        now = self._clock()
        if command.needs:
            pointable = [n for n in command.needs if n in DIRECTIONAL_NEEDS]
            missing = [n for n in command.needs if n not in DIRECTIONAL_NEEDS]
            if missing or self.mode is Mode.POSTURE:
                reason = _MSG["rejected_missing"].format(slots=_slot_names(missing or pointable))
                return [self._event("rejected", reason, command=command, parsed=parsed,
                                    source=source, posture=posture)]
            self._pending = _Pending(command, "ask", now + self.needs_timeout_s, source, parsed, posture, detection,
                                     condition)
            return [self._prompt_event(self._pending, source, posture)]
        if condition is not None:
            said = _MSG["conditional"].format(thing=condition.thing, then=condition.then or "报告")
            if condition.otherwise:
                said += _MSG["conditional_otherwise"].format(otherwise=condition.otherwise)
            return [self._event("conditional", said, command=command, parsed=parsed, source=source,
                                posture=posture, detection=detection, condition=condition)]
        if self.confirm_destructive and is_destructive(command):
            self._pending = _Pending(command, "confirm", now + self.confirm_timeout_s, source, parsed, posture,
                                     detection)
            return [self._prompt_event(self._pending, source, posture)]
        return [self._dispatch(command, source, parsed, posture, detection)]

    def _dispatch(self, command: Command, source: str, parsed: Optional[Command],
                  posture: Optional[str], detection: Optional[dict] = None) -> Event:
        self._last = copy_command(command)
        return self._event("dispatch", command.text, command=command, parsed=parsed,
                           source=source, posture=posture, detection=detection)

    def _confirm(self, source: str, posture: Optional[str] = None) -> list[Event]:
        p = self._pending
        if p is None:
            return [self._event("info", _MSG["nothing_to_confirm"], source=source, posture=posture)]
        if p.stage == "ask":
            return [self._event("info", _MSG["confirm_needs_slot"], command=p.command,
                                awaiting=_pointable(p.command), source=source, posture=posture)]
        self._pending = None
        return [self._dispatch(p.command, source, p.parsed, p.posture, p.detection)]

    def _cancel(self, source: str, posture: Optional[str] = None) -> list[Event]:
        p = self._pending
        if p is None:
            return [self._event("info", _MSG["nothing_to_cancel"], source=source, posture=posture)]
        self._pending = None
        return [self._event("cancelled", _MSG["cancelled"].format(text=p.command.text),
                            command=p.command, source=source, posture=posture)]

    def _ask_again(self, source: str, posture: Optional[str]) -> list[Event]:
        p = self._pending
        if p is None:
            return [self._event("info", _MSG["nothing_to_ask"], command=self._last,
                                source=source, posture=posture)]
        p.deadline = self._clock() + (self.needs_timeout_s if p.stage == "ask" else self.confirm_timeout_s)
        return [self._prompt_event(p, source, posture)]

    def _supersede(self) -> list[Event]:
        p = self._pending
        if p is None:
            return []
        self._pending = None
        return [self._event("cancelled", _MSG["superseded"].format(text=p.command.text),
                            command=p.command, source=p.source)]

    def _switch(self, mode: Mode, source: str, posture: Optional[str] = None) -> list[Event]:
        events = []
        if mode is not self.mode and self._pending is not None:
            p, self._pending = self._pending, None
            events.append(self._event("cancelled", _MSG["mode_change_cancel"].format(text=p.command.text),
                                      command=p.command, source=source, posture=posture))
        if mode is Mode.SPEECH and self.mode is not Mode.SPEECH:
            self._before_speech = self.mode
        self.mode = mode
        events.append(self._event("mode", _MSG["mode"].format(mode=mode.label), source=source, posture=posture))
        return events

    def _expire(self, now: float) -> list[Event]:
        p = self._pending
        if p is None or now < p.deadline:
            return []
        self._pending = None
        if p.stage == "ask":
            reason = _MSG["rejected_ask_timeout"].format(timeout=_fmt(self.needs_timeout_s),
                                                         slots=_slot_names(_pointable(p.command)))
        else:
            reason = _MSG["rejected_confirm_timeout"].format(timeout=_fmt(self.confirm_timeout_s))
        return [self._event("rejected", reason, command=p.command, parsed=p.parsed, source="timeout")]

    # ---- helpers ----------------------------------------------------------------
    def _parse_text(self, text: str) -> Command:
        return (self._parse or _language().parse)(text)

    def _rejected(self, command: Command, source: str) -> Event:
        reason = _MSG["rejected_empty"] if command.error == "empty" else _MSG["rejected_no_action"]
        return self._event("rejected", reason, command=command, source=source)

    def _prompt_event(self, p: _Pending, source: str, posture: Optional[str]) -> Event:
        if p.stage == "ask":
            awaiting = _pointable(p.command)
            prompt = _DIALOGUE["spoken_prompt"] if self.mode is Mode.SPEECH else _DIALOGUE["prompts"][awaiting[0]]
            return self._event("ask", prompt, command=p.command,
                               parsed=p.parsed, awaiting=awaiting, source=source, posture=posture)
        return self._event("confirm_request", confirm_prompt(p.command), command=p.command,
                           parsed=p.parsed, source=source, posture=posture)

    def _event(self, kind: str, text: str = "", **fields) -> Event:
        return Event(kind=kind, mode=self.mode, text=text, t=self._clock(), **fields)


def is_destructive(command: Command) -> bool:
    """True when the Command cuts or releases something (it waits for a confirmation)."""
    return any(a.verb in DESTRUCTIVE_VERBS for a in command.actions)


def confirm_prompt(command: Command) -> str:
    """The confirmation question for a destructive Command.

    About its first cutting/releasing action: the thing it acts on (确认剪断电线？),
    else the tool alone, which only opens or closes and cuts nothing: 确认松开夹钳？,
    确认合上剪刀？ (the TwoTogether posture's tool-only Cut).
    """
    conf = _DIALOGUE["confirm"]
    action = next(a for a in command.actions if a.verb in DESTRUCTIVE_VERBS)
    verb = conf["verbs"][action.verb]
    use = conf["uses"].get(action.use, action.use) if action.use else None
    if action.object is not None:
        return conf["templates"]["object"].format(verb=verb, object=action.object.name)
    if use is not None:
        return conf["templates"]["tool"].format(verb=conf["tool_verbs"].get(action.verb, verb), use=use)
    return conf["templates"]["bare"].format(verb=verb)


def _detection_json(detection) -> Optional[dict]:
    """The JSON of a PostureDetection (or its dict); None for a bare posture id."""
    if detection is None or isinstance(detection, str):
        return None
    if isinstance(detection, dict):
        return dict(detection)
    return detection.to_json()


def _span(t0: Optional[float], t1: Optional[float], now: float) -> tuple[float, float]:
    if t0 is None and t1 is None:
        return now, now
    if t0 is None:
        return t1, t1
    if t1 is None:
        return t0, max(t0, now)
    return t0, t1


def _says_it_again(text: str, command: Command) -> bool:
    """剪吧, 剪断, 松开吧 while 确认剪断电线？ waits: the verb being confirmed, said with no thing or
    tool of its own, is the yes (it was a new command, which dropped the one waiting and was refused
    for want of an object)."""
    said = _language().parse(_REPLY_STRIP.sub("", text or ""))       # (剪吧: the 吧 is stripped)
    first = next((a for a in command.actions if a.verb in DESTRUCTIVE_VERBS), None)
    return first is not None and len(said.actions) == 1 and said.actions[0].verb == first.verb and \
        said.actions[0].object is None and said.actions[0].use is None and said.actions[0].target is None


def _reply(text: str) -> Optional[str]:
    word = _REPLY_STRIP.sub("", text or "")
    if word in _DIALOGUE["confirm_words"]:
        return "confirm"
    if word in _DIALOGUE["cancel_words"]:
        return "cancel"
    if word.lower() in _DIALOGUE["help_words"]:
        return "help"
    if word in _DIALOGUE["repeat_words"]:
        return "repeat"
    if word in _DIALOGUE["resume_words"] or word in _DIALOGUE["walk_on_words"]:
        return "resume"
    return None


def _cancel_stops(text: str) -> bool:
    """Whether ``text`` is a cancel word that, with nothing pending, stops the robot (取消)."""
    return _REPLY_STRIP.sub("", text or "") in _DIALOGUE["cancel_stops"]


def resume_asked(text: str) -> bool:
    """Whether ``text`` asks to carry on with the command a stop cut short (继续, 接着走)."""
    return _reply(text) == "resume"


def walks_on(text: str) -> bool:
    """Whether ``text`` (继续走, 别停继续走, 继续前进) is also a walk of its own: with nothing a stop cut
    short, the walk it says (on the last walk's way, or ahead), not "nothing to resume"."""
    return _REPLY_STRIP.sub("", text or "") in _DIALOGUE["walk_on_words"]


def repeat_asked(text: str) -> bool:
    """Whether ``text`` asks to do the last command again (重复, 再来一次), as the Rock posture does."""
    return _reply(text) == "repeat"


def help_text(text: str) -> Optional[str]:
    """The list of things to say when ``text`` asks for help (帮助, 你能做什么); how the robot keeps
    off walls when it is only a rule for walks to come (遇到障碍就停下: nothing to send); else None."""
    if _reply(text) == "help":
        return _MSG["help"]
    return _MSG["guard"] if _language().guard_only(text) else None


def _spoken_direction(text: str) -> Optional[str]:
    """The direction an utterance that is nothing but a direction names (左边, 向右, 往东北方向), else None."""
    from interaction.language.lexicon import default_lexicon

    words = default_lexicon().dir_words
    said = _REPLY_STRIP.sub("", text or "")
    if said in words:
        return words[said]
    if said[:1] in _DIALOGUE["direction_answer_prefixes"] and said[1:] in words:
        return words[said[1:]]
    return None


def _pointable(command: Command) -> list[str]:
    return [n for n in command.needs if n in DIRECTIONAL_NEEDS]


def _slot_names(needs: list[str]) -> str:
    return "、".join(_DIALOGUE["missing"].get(n, n) for n in needs)


def _fmt(x: float) -> str:
    return str(int(x)) if float(x).is_integer() else str(x)


__all__ = ["Event", "EVENT_KINDS", "InteractionSession", "confirm_prompt", "is_destructive"]
