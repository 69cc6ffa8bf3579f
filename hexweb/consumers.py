"""WebSocket consumers: the robot link (/ws/robot/) and the operator console (/ws/console/)."""
from __future__ import annotations

import asyncio
import base64
import json
import logging
import time

from channels.db import database_sync_to_async
from channels.generic.websocket import AsyncWebsocketConsumer
from django.conf import settings
from django.core.cache import cache
from django.db import DatabaseError

from robotsim import link

from . import dispatch
from .models import Robot

log = logging.getLogger(__name__)

HELLO_TIMEOUT_S = 5.0
TELEMETRY_DB_EVERY_S = 1.0

_background: set[asyncio.Task] = set()


def in_background(coro, what: str) -> asyncio.Task:
    """Run ``coro`` beside the link's message loop (planning what follows a check must not hold up
    the robot's telemetry), to its end even if the robot disconnects meanwhile; a failure is logged."""
    task = asyncio.create_task(coro)
    _background.add(task)

    def done(t: asyncio.Task):
        _background.discard(t)
        if not t.cancelled() and t.exception() is not None:
            log.error("%s failed", what, exc_info=t.exception())

    task.add_done_callback(done)
    return task


class RobotConsumer(AsyncWebsocketConsumer):
    """One robot agent. It must say hello with its id and token first; then plans flow out and reports in."""

    robot_id: str | None = None

    async def connect(self):
        self.robot_id = None
        self.seq = 0
        self.unacked: dict[int, dict] = {}
        self._last_db_telemetry = 0.0
        self._tasks: list[asyncio.Task] = []
        await self.accept()
        self._tasks.append(asyncio.create_task(self._hello_deadline()))

    async def _hello_deadline(self):
        await asyncio.sleep(HELLO_TIMEOUT_S)
        if self.robot_id is None:
            await self.close(code=link.CLOSE_HELLO_TIMEOUT, reason="no hello within 5 s")

    async def disconnect(self, code):
        for t in self._tasks:
            t.cancel()
        if self.robot_id:
            await self.channel_layer.group_discard(dispatch.robot_group(self.robot_id), self.channel_name)
            if cache.get(self._channel_key()) == self.channel_name:
                dispatch.mark_gone(self.robot_id)
                cache.delete(self._channel_key())
                await dispatch.broadcast({"type": "link", "robot": self.robot_id, "connected": False})

    def _channel_key(self):
        return f"hex:robot-channel:{self.robot_id}"

    async def receive(self, text_data=None, bytes_data=None):
        try:
            env = link.Envelope.parse(text_data if text_data is not None else bytes_data)
        except link.LinkError as exc:
            if self.robot_id is None:
                await self.close(code=link.CLOSE_BAD_MESSAGE, reason=str(exc)[:120])
            else:
                await self._send({"type": "error", "reason": str(exc)[:200]})
            return
        if self.robot_id is None:
            if env.type != "hello":
                await self.close(code=link.CLOSE_BAD_MESSAGE, reason="the first message must be hello")
                return
            await self._hello(env.body)
            return
        dispatch.mark_seen(self.robot_id)
        handler = getattr(self, f"_on_{env.type}", None)
        if handler is None:
            await self._send({"type": "error", "reason": f"unknown message type {env.type!r}"})
            return
        try:
            await handler(env.body)
        except (KeyError, TypeError, ValueError) as exc:
            await self._send({"type": "error", "reason": f"malformed {env.type}: {exc}"[:200]})
        except DatabaseError as exc:    # content the database will not store (PostgreSQL: a NUL in text)
            log.warning("robot %s: %s not stored: %s", self.robot_id, env.type, exc)
            await self._send({"type": "error", "reason": f"{env.type} not stored: {type(exc).__name__}"})

    async def _hello(self, body):
        robot_id, token = body.get("robot"), body.get("token")
        robot = await database_sync_to_async(Robot.objects.filter(pk=str(robot_id)).first)()
        if robot is None:
            await self.close(code=link.CLOSE_UNKNOWN_ROBOT, reason=f"unknown robot {str(robot_id)[:40]!r}")
            return
        if not isinstance(token, str) or not robot.check_token(token):
            await self.close(code=link.CLOSE_BAD_TOKEN, reason="bad token")
            return
        self.robot_id = robot.id
        old = cache.get(self._channel_key())
        if old and old != self.channel_name:
            await self.channel_layer.send(old, {"type": "link.replaced"})
        cache.set(self._channel_key(), self.channel_name, timeout=None)
        dispatch.mark_seen(self.robot_id)
        await self.channel_layer.group_add(dispatch.robot_group(self.robot_id), self.channel_name)
        held = [str(x) for x in body.get("held") or []]
        boot = body.get("boot")
        resend, dropped, afters, aims = await dispatch.resend_list(self.robot_id, held, body.get("last_done"),
                                                     boot if isinstance(boot, str) else None)
        for rec in dropped:
            await dispatch.broadcast({"type": "interaction", "interaction": rec})
        await self._send({"type": "welcome", "robot": self.robot_id, "protocol": link.PROTOCOL_VERSION,
                          "heartbeat_s": settings.HEX_HEARTBEAT_S})
        if resend:
            await self._send_reliable({"type": "plan", "plan": {"id": link.RESEND_PLAN, "immediate": False,
                                                               "actions": resend, "afters": afters, "aims": aims},
                                       "preempt": False, "watch": await dispatch.watch_list()})
        self._tasks.append(asyncio.create_task(self._heartbeat()))
        await dispatch.broadcast({"type": "link", "robot": self.robot_id, "connected": True})
        log.info("robot %s connected (resent %d actions)", self.robot_id, len(resend))
        # a check that ended while the host was down: what follows it
        in_background(dispatch.resume_checks(self.robot_id), f"following the checks of {self.robot_id}")

    async def _heartbeat(self):
        while True:
            await self._send({"type": "heartbeat", "t": time.time()})
            if self.unacked:  # resend what the agent has not acknowledged (e.g. lost in flight)
                now = time.monotonic()
                for seq, (sent, msg) in list(self.unacked.items()):
                    if now - sent > 2.0:
                        self.unacked[seq] = (now, msg)
                        await self._send(msg)
            await asyncio.sleep(settings.HEX_HEARTBEAT_S)

    async def _send(self, msg):
        await self.send(text_data=link.dumps(msg))

    async def _send_reliable(self, msg):
        self.seq += 1
        msg = dict(msg, seq=self.seq)
        self.unacked[self.seq] = (time.monotonic(), msg)
        await self._send(msg)

    # --- from the agent ---

    async def _on_ack(self, body):
        self.unacked.pop(int(body["ack"]), None)
        if body.get("actions"):
            await dispatch.mark_acked([str(a) for a in body["actions"]])

    async def _on_report(self, body):
        rec = await dispatch.apply_report(self.robot_id, body)
        if "seq" in body:
            await self._send({"type": "ack", "ack": body["seq"]})
        if rec:
            await dispatch.broadcast({"type": "interaction", "interaction": rec})
            result = body.get("result")
            if body.get("status") in link.FINAL_STATUSES and isinstance(result, dict) and result.get("seen_clear"):
                # blockages the robot saw gone on its way: off the map
                await dispatch.seen_clear(self.robot_id, result["seen_clear"])
            if body.get("status") == "failed" and isinstance(result, dict) and result.get("blocked"):
                # something the map does not show was in the way: round it (before the commands said
                # after it; a check hands what follows it to the detour)
                in_background(dispatch.detour(self.robot_id, rec["id"]), f"a detour for {rec['id']}")
            elif rec.get("condition") and not dispatch.was_blocked(rec):
                # 如果发现…就…: what follows the look, once it has ended
                in_background(dispatch.after_check(self.robot_id, rec), f"following check {rec['id']}")
            if body.get("status") == "cancelled" and isinstance(result, dict) and result.get("reason") == link.REPLAN:
                # planned to follow an action that did not succeed: planned again from where the robot is
                in_background(dispatch.replan_waiting(self.robot_id), f"planning again for {self.robot_id}")

    async def _on_telemetry(self, body):
        tel = body.get("telemetry") or {}
        tel["received"] = time.time()
        cache.set(dispatch.telemetry_key(self.robot_id), tel, timeout=3600)
        now = time.monotonic()
        if now - self._last_db_telemetry > TELEMETRY_DB_EVERY_S:
            self._last_db_telemetry = now
            await database_sync_to_async(Robot.objects.filter(pk=self.robot_id).update)(telemetry=tel)
        await dispatch.broadcast({"type": "telemetry", "robot": self.robot_id, "telemetry": tel})

    async def _on_camera(self, body):
        jpeg = body.get("jpeg")
        if isinstance(jpeg, str) and len(jpeg) < link.MAX_MESSAGE_BYTES:
            cache.set(f"hex:camera:{self.robot_id}", jpeg, timeout=60)
            await dispatch.broadcast({"type": "camera", "robot": self.robot_id, "jpeg": jpeg})

    async def _on_heartbeat(self, body):
        return None

    # --- from the host (channel layer) ---

    async def link_plan(self, event):
        # with the blockages on the map as it is now, for the robot to look at on the way
        await self._send_reliable({"type": "plan", "plan": event["plan"], "preempt": event["preempt"],
                                   "watch": await dispatch.watch_list()})

    async def link_stop(self, event):
        await self._send_reliable({"type": "stop"})

    async def link_replaced(self, event):
        await self.close(code=link.CLOSE_REPLACED, reason="another agent connected as this robot")


class ConsoleConsumer(AsyncWebsocketConsumer):
    """One operator console: text, camera frames and audio in; events, telemetry and prompts out."""

    async def connect(self):
        user = self.scope.get("user")
        if user is None or not user.is_authenticated:
            await self.close(code=4401, reason="login required")
            return
        from .session import ConsoleSession

        self.session = ConsoleSession(self)
        await self.accept()
        await self.channel_layer.group_add(dispatch.CONSOLES, self.channel_name)
        await self.session.start()

    async def disconnect(self, code):
        if hasattr(self, "session"):
            await self.session.close()
            await self.channel_layer.group_discard(dispatch.CONSOLES, self.channel_name)

    async def receive(self, text_data=None, bytes_data=None):
        if bytes_data is not None:
            await self.session.on_binary(bytes_data)
            return
        if len(text_data) > settings.HEX_MAX_FRAME_BYTES * 2:
            await self.send_event({"type": "error", "reason": "message too large"})
            return
        try:
            msg = json.loads(text_data)
            if not isinstance(msg, dict):
                raise ValueError("not an object")
        except ValueError:
            await self.send_event({"type": "error", "reason": "messages are JSON objects"})
            return
        await self.session.on_message(msg)

    async def send_event(self, event: dict):
        await self.send(text_data=json.dumps(event, ensure_ascii=False))

    async def console_event(self, message):
        await self.send_event(message["event"])


def b64(data: bytes) -> str:
    return base64.b64encode(data).decode("ascii")
