"""The console's side of an interaction: modes, fusion, dialogue acts, frames and audio.

``ConsoleSession`` adapts ``interaction.fusion.InteractionSession`` (which decides
what is dispatched and when) to one WebSocket: it feeds it text, stable posture
detections and mode changes, runs its timeouts, and turns its events into
plans sent to the robot and messages shown to the operator. Camera frames are
latest-wins: a newer frame replaces an older one still waiting for the
detector, so the queue never grows.
"""
from __future__ import annotations

import asyncio
import json
import logging
import struct
import time

from channels.db import database_sync_to_async
from django.conf import settings

from . import dispatch
from .models import Robot
from .workers import run_cpu

log = logging.getLogger(__name__)

TAG_FRAME = 1
TAG_AUDIO = 2
TICK_S = 0.25
FOLLOW_POSTURES = ("Spread", "Fist")
FOLLOW_HZ = 4.0  # limb targets sent per second while following the hand


def unpack_binary(data: bytes) -> tuple[int, dict, bytes]:
    """Binary console messages: 1-byte tag, 4-byte big-endian header length, JSON header, payload."""
    if len(data) < 5:
        raise ValueError("binary message too short")
    tag = data[0]
    (n,) = struct.unpack(">I", data[1:5])
    if n > 4096 or 5 + n > len(data):
        raise ValueError("bad binary header")
    header = json.loads(data[5:5 + n].decode("utf-8")) if n else {}
    if not isinstance(header, dict):
        raise ValueError("binary header is not an object")
    return tag, header, data[5 + n:]


class ConsoleSession:
    def __init__(self, consumer):
        from interaction.fusion import InteractionSession, Mode

        self.consumer = consumer
        self.Mode = Mode
        # its parser reads a 它 as the thing last sent to the selected robot (dispatch.understand)
        self.fusion = InteractionSession(
            Mode(settings.HEX_DEFAULT_MODE), needs_timeout_s=settings.HEX_NEEDS_TIMEOUT_S,
            confirm_destructive=settings.HEX_CONFIRM_DESTRUCTIVE,
            parse=lambda text: dispatch.understand(text, self._memory))
        self._memory: dict = {}     # dispatch.recall for the selected robot, read before each utterance
        self.robot_id: str | None = None
        self.follow = False
        self._frame: tuple[bytes, float] | None = None
        self._frame_event = asyncio.Event()
        self._lock = asyncio.Lock()
        self._last_follow = 0.0
        self._tasks: list[asyncio.Task] = []
        self._last_jpeg: bytes | None = None
        self.last_detections: list[dict] = []

    async def start(self):
        robots = await database_sync_to_async(
            lambda: list(Robot.objects.order_by("id").values_list("id", flat=True)))()
        connected = [r for r in robots if dispatch.is_connected(r)]
        self.robot_id = (connected or robots or [None])[0]  # a robot that can act, when there is one
        self._tasks = [asyncio.create_task(self._frames()), asyncio.create_task(self._ticks())]
        await self.send({"type": "state", "robots": [
            {"id": r, "connected": dispatch.is_connected(r)} for r in robots],
            "robot": self.robot_id, "mode": self.fusion.mode.value,
            "posture_backend": settings.HEX_POSTURE_BACKEND})
        if self.robot_id:
            tel = dispatch.latest_telemetry(self.robot_id)
            if tel:
                await self.send({"type": "telemetry", "robot": self.robot_id, "telemetry": tel})

    async def _call(self, fn, *args):
        """Run a fusion-session step on the pool (it may parse text), one step at a time."""
        async with self._lock:
            if fn == self.fusion.on_text:       # what its 它 or 再转一点 may refer back to
                self._memory = await dispatch.recall(self.robot_id)
            return await run_cpu(fn, *args)

    async def close(self):
        for t in self._tasks:
            t.cancel()

    async def send(self, event: dict):
        await self.consumer.send_event(event)

    # --- input ---

    async def on_message(self, msg: dict):
        kind = msg.get("type")
        try:
            if kind == "command":
                text = msg.get("text")
                if not isinstance(text, str) or len(text) > settings.HEX_MAX_TEXT_CHARS:
                    await self.send({"type": "error", "reason": "text must be a string of at most "
                                     f"{settings.HEX_MAX_TEXT_CHARS} characters"})
                    return
                await self._select(msg.get("robot"))
                now = time.monotonic()
                await self._events(await self._call(self.fusion.on_text, text, now, now), source="text", text=text)
            elif kind == "stop":
                await self._select(msg.get("robot"))
                await self._require_robot()
                await dispatch.stop_robot(self.robot_id)
                await self.send({"type": "info", "text": "已停止"})
            elif kind == "mode":
                await self._events(await self._call(self.fusion.on_mode, self.Mode(msg.get("mode"))))
            elif kind == "confirm":
                await self._events(await self._call(self.fusion.confirm))
            elif kind == "cancel":
                await self._events(await self._call(self.fusion.cancel))
            elif kind == "robot":
                await self._select(msg.get("robot"))
                await self.send({"type": "state", "robot": self.robot_id, "mode": self.fusion.mode.value})
            elif kind == "follow":
                self.follow = bool(msg.get("on"))
                await self.send({"type": "info", "text": "跟随模式" + ("开启" if self.follow else "关闭")})
            elif kind == "capture":
                await self._capture(msg)
            else:
                await self.send({"type": "error", "reason": f"unknown message type {kind!r}"})
        except UserFacingError as exc:
            await self.send({"type": "error", "reason": str(exc)})
        except ValueError as exc:
            await self.send({"type": "error", "reason": f"bad {kind}: {exc}"})

    async def on_binary(self, data: bytes):
        try:
            tag, header, payload = unpack_binary(data)
        except ValueError as exc:
            await self.send({"type": "error", "reason": str(exc)})
            return
        if tag == TAG_FRAME:
            if len(payload) > settings.HEX_MAX_FRAME_BYTES:
                await self.send({"type": "error", "reason": "frame too large"})
                return
            self._frame = (payload, time.monotonic())   # latest wins
            self._frame_event.set()
        elif tag == TAG_AUDIO:
            if len(payload) > settings.HEX_MAX_AUDIO_BYTES:
                await self.send({"type": "error", "reason": "audio too large"})
                return
            await self._audio(payload, header)
        else:
            await self.send({"type": "error", "reason": f"unknown binary tag {tag}"})

    async def _select(self, robot_id):
        if robot_id in (None, ""):
            return
        exists = await database_sync_to_async(Robot.objects.filter(pk=str(robot_id)).exists)()
        if not exists:
            raise UserFacingError(f"unknown robot {robot_id!r}")
        self.robot_id = str(robot_id)

    async def _require_robot(self):
        if not self.robot_id:
            raise UserFacingError("no robot registered: run manage.py add_robot ID")

    # --- camera frames → postures ---

    async def _frames(self):
        while True:
            await self._frame_event.wait()
            self._frame_event.clear()
            if self._frame is None:
                continue
            jpeg, t = self._frame
            self._frame = None
            self._last_jpeg = jpeg
            try:
                dets = await run_cpu(_detect, jpeg)
            except Exception as exc:  # a bad frame must never end the session
                await self.send({"type": "error", "reason": f"frame: {exc}"})
                continue
            self.last_detections = [d.to_json() for d in dets]
            await self.send({"type": "detections", "detections": self.last_detections})
            if self.follow and dets and dets[0].posture in FOLLOW_POSTURES:
                # Following: the hand steers the limb, so the held shape is not also a clamp command.
                await self._follow(dets[0], jpeg)
                continue
            events = await self._call(self.fusion.on_frame, dets, t)
            acted = next((e for e in events if e.posture), None)
            if acted is not None:
                await self.send({"type": "posture", "posture": acted.detection or {"posture": acted.posture}})
            await self._events(events, source="posture")

    async def _follow(self, det, jpeg):
        """Demonstration mode: the hand's box steers the clamp limb's end effector (latest wins)."""
        from interaction.postures import follow_target

        now = time.monotonic()
        if now - self._last_follow < 1.0 / FOLLOW_HZ:
            return
        self._last_follow = now
        await self._require_robot()
        limb = "left_limb"  # the clamp's limb: Spread/Fist are the clamp's postures
        tel = dispatch.latest_telemetry(self.robot_id) or {}
        if (tel.get("limbs") or {}).get(limb) != "lifted":
            await self.send({"type": "info", "text": "跟随模式：请先抬起左臂（LUpLeft 手势）"})
            return
        w, h = _image_size(jpeg)
        target = follow_target(det.box, w, h)
        aid = f"follow-{time.time_ns()}"
        await dispatch.send_plan(self.robot_id, {"id": aid, "immediate": False, "actions": [
            {"id": aid, "type": "limb_reach", "limb": limb, "ephemeral": True, **target}]})
        await self.send({"type": "follow", "limb": limb, "target": target})

    async def _capture(self, msg):
        from interaction.postures.capture import save_labelled_frame

        posture = msg.get("posture")
        if self._last_jpeg is None:
            raise UserFacingError("no camera frame yet")
        path = await run_cpu(save_labelled_frame, settings.HEX_POSTURE_DATASET_DIR, posture,
                             self._last_jpeg, msg.get("hand"))
        await self.send({"type": "captured", "posture": posture, "path": str(path)})

    # --- audio → text ---

    async def _audio(self, payload: bytes, header: dict):
        from interaction.speech import SpeechError

        try:
            transcripts = await run_cpu(_transcribe_all, payload, header.get("fmt"))
        except SpeechError as exc:
            await self.send({"type": "error", "reason": f"speech: {exc}"})
            return
        if not transcripts:
            await self.send({"type": "info", "text": "没有听到语音"})
            return
        # The recording ended now; place each utterance on the session clock for the fusion window.
        now = time.monotonic()
        duration = float(header.get("duration_s") or max(t.t1 for t in transcripts))
        for tr in transcripts:
            t0 = now - duration + tr.t0
            t1 = now - duration + tr.t1
            await self.send({"type": "transcript", "transcript": tr.to_json()})
            await self._events(await self._call(self.fusion.on_text, tr.text, t0, t1), source="speech", text=tr.text,
                               transcript=tr.to_json())

    # --- timeouts ---

    async def _ticks(self):
        while True:
            await asyncio.sleep(TICK_S)
            events = await self._call(self.fusion.tick)
            if events:
                await self._events(events)

    # --- fusion events → robot and console ---

    async def _events(self, events, *, source="text", text=None, transcript=None):
        for ev in events:
            data = ev.to_json()
            if ev.kind == "dispatch":
                await self._require_robot()
                fused = ev.command if ev.parsed is not None else None
                spoken = ev.parsed or ev.command
                record = await dispatch.submit_command(
                    self.robot_id, spoken, text=ev.command.text, source=_source(ev, source),
                    mode=ev.mode.value, fused=fused, transcript=transcript,
                    posture=ev.detection or ({"posture": ev.posture} if ev.posture else None))
                await self.send({"type": "dispatched", "interaction": record,
                                 "brackets": ev.command.to_brackets(), "event": data})
            elif ev.kind == "query":
                await self._require_robot()
                record = await dispatch.answer_route(self.robot_id, ev.command, source=_source(ev, source),
                                                     mode=ev.mode.value, transcript=transcript)
                await self.send({"type": "route", "interaction": record, "event": data})
            elif ev.kind == "conditional":        # the check now; dispatch keeps what follows it
                await self._require_robot()
                record = await dispatch.submit_conditional(
                    self.robot_id, ev.condition, text=ev.command.text, source=_source(ev, source), mode=ev.mode.value,
                    transcript=transcript, check=ev.parsed or ev.command,
                    fused=ev.command if ev.parsed is not None else None,
                    posture=ev.detection or ({"posture": ev.posture} if ev.posture else None))
                await self.send({"type": "dispatched", "interaction": record,
                                 "brackets": ev.command.to_brackets(), "event": data})
            elif ev.kind == "resume":
                await self._require_robot()
                record = await dispatch.resume(self.robot_id, text or "继续", source=_source(ev, source),
                                               mode=ev.mode.value, transcript=transcript)
                await self.send({"type": "dispatched", "interaction": record, "event": data})
            elif ev.kind == "correct":      # 不对，是a307: the command sent before, put right
                await self._require_robot()
                record = await dispatch.correct(self.robot_id, text or "", source=_source(ev, source),
                                                mode=ev.mode.value, transcript=transcript)
                await self.send({"type": "dispatched", "interaction": record, "event": data})
            elif ev.kind == "cleared":        # 路通了: what robots found in the way there is cleared
                await self._require_robot()
                record = await dispatch.answer_cleared(self.robot_id, ev.command, source=_source(ev, source),
                                                       mode=ev.mode.value, transcript=transcript)
                await self.send({"type": "route", "interaction": record, "event": data})
            elif ev.kind == "where":
                await self._require_robot()
                record = await dispatch.answer_where(self.robot_id, ev.command, source=_source(ev, source),
                                                     mode=ev.mode.value, transcript=transcript)
                await self.send({"type": "route", "interaction": record, "event": data})
            elif ev.kind == "rejected" and ev.command is not None and self.robot_id:
                record = await dispatch.record_rejection(
                    self.robot_id, ev.parsed or ev.command, ev.text, source=_source(ev, source),
                    mode=ev.mode.value, transcript=transcript)
                await self.send(data)
                await self.send({"type": "interaction", "interaction": record})
            else:
                await self.send(data)


def _source(ev, source: str) -> str:
    """The record's source for a fusion event: the fusion calls every verbal input ``speech``; a
    typed command stays ``text`` (the history showed it as spoken), and a fused one is ``fused``."""
    return "text" if source == "text" and ev.source == "speech" else ev.source or source


class UserFacingError(Exception):
    """A console request that cannot be honoured; the reason is shown to the operator."""


def _detect(jpeg: bytes):
    from interaction.postures import detect

    return detect(jpeg, backend=settings.HEX_POSTURE_BACKEND)


SINGLE_UTTERANCE_S = 25.0   # Whisper's window is 30 s: shorter recordings go in whole
UTTERANCE_PAD_S = 0.3


def _transcribe_all(payload: bytes, fmt: str | None):
    """Every utterance in a recording → its Transcript (with t0/t1 in the recording), in order."""
    from interaction.speech import UtteranceSegmenter, decode_audio, transcribe

    audio = decode_audio(payload, fmt)
    rate = 16000
    if len(audio) <= SINGLE_UTTERANCE_S * rate:
        tr = transcribe(audio)
        return [tr] if tr.text else []
    seg = UtteranceSegmenter(sample_rate=rate)
    out = []
    for _, t0, t1 in seg.feed(audio, 0.0) + seg.flush():
        # Re-cut from the recording with a little margin: the VAD's cut is tight on soft onsets.
        a = max(0, int((t0 - UTTERANCE_PAD_S) * rate))
        b = min(len(audio), int((t1 + UTTERANCE_PAD_S) * rate))
        tr = transcribe(audio[a:b], t_start=a / rate)
        if tr.text:
            out.append(tr)
    return out


def _image_size(jpeg: bytes) -> tuple[int, int]:
    import io

    from PIL import Image

    with Image.open(io.BytesIO(jpeg)) as im:
        return im.size
