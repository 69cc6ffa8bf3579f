"""The robot agent: connects out to the host, executes plans on the simulated robot, reports back.

    python -m robotsim.agent --host ws://HOST:PORT --robot ID --token T

Reliability (ARCHITECTURE.md, "Robot link"): plans and stops from the host are
acknowledged by seq; actions are idempotent by id (a resent action that already
ran is answered with its stored outcome, never run twice); reports to the host
are kept until the host acknowledges them and resent after a reconnect. The
agent reconnects with backoff and says in its hello which action it finished
last and which it still holds, so the host resends only what is missing. When
the host's heartbeat is missing for longer than the watchdog limit, the robot
stops and the queue is dropped: a robot that cannot hear its operator must not
keep walking. ``stop`` jumps every queue.
"""
from __future__ import annotations

import argparse
import asyncio
import collections
import json
import logging
import math
import os
import random
import signal
import sys
import threading
import time
import uuid
from pathlib import Path

from . import link

log = logging.getLogger("robotsim.agent")

PLAN_OF_KEPT = 5000      # the plans of this many actions are kept (an action's plan: the rest of it)
UNSUCCEEDED_KEPT = 1000  # the actions that did not succeed, kept for the plans planned to follow them
# Closes after which retrying cannot help; a replaced agent must not fight its successor.
FATAL_CLOSE = {link.CLOSE_BAD_TOKEN: "bad token", link.CLOSE_UNKNOWN_ROBOT: "unknown robot",
               link.CLOSE_REPLACED: "another agent connected as this robot"}


def _no_report(*args, **kwargs):
    return None


class ActionQueue:
    """The actions waiting to run, shared by the network loop and the executor thread."""

    def __init__(self):
        self._items: collections.deque[dict] = collections.deque()
        self._cond = threading.Condition()

    def put(self, action: dict) -> None:
        with self._cond:
            self._items.append(action)
            self._cond.notify()

    def get(self, timeout: float) -> dict | None:
        with self._cond:
            if not self._items:
                self._cond.wait(timeout)
            return self._items.popleft() if self._items else None

    def drain(self) -> list[dict]:
        with self._cond:
            items = list(self._items)
            self._items.clear()
            return items

    def drop(self, ids: set[str]) -> list[dict]:
        """Take the actions whose ids are in ``ids`` out of the queue; returns them, in order."""
        with self._cond:
            gone = [a for a in self._items if a["id"] in ids]
            self._items = collections.deque(a for a in self._items if a["id"] not in ids)
            return gone

    def drop_ephemeral(self) -> None:
        with self._cond:
            self._items = collections.deque(a for a in self._items if not a.get("ephemeral"))

    def ids(self) -> list[str]:
        with self._cond:
            return [a["id"] for a in self._items]


def check_host_url(host: str) -> str:
    """``host`` without a trailing slash when it is a ws:// or wss:// URL with a host name;
    raises ValueError saying what is wrong otherwise (such a URL could never connect)."""
    from urllib.parse import urlsplit
    try:
        parts = urlsplit(host)
        _ = parts.port  # reading the port raises ValueError when it is not a number
    except ValueError as exc:
        raise ValueError(f"bad host URL {host!r}: {exc}") from None
    if parts.scheme not in ("ws", "wss"):
        raise ValueError(f"bad host URL {host!r}: it must start with ws:// or wss://, e.g. ws://127.0.0.1:8000")
    if not parts.hostname:
        raise ValueError(f"bad host URL {host!r}: it names no host, e.g. ws://127.0.0.1:8000")
    return host.rstrip("/")


async def ticks(period: float):
    """Yield every ``period`` seconds on a fixed schedule: the time a tick's work takes is not
    added to the period, so telemetry holds its rate on a loaded machine. A tick that falls
    more than a period behind (the machine stalled) restarts the schedule rather than bursting."""
    loop = asyncio.get_running_loop()
    due = loop.time() + period
    while True:
        await asyncio.sleep(max(0.0, due - loop.time()))
        yield
        due += period
        if due < loop.time() - period:
            due = loop.time() + period


def check_rates(telemetry_hz: float, camera_hz: float, watchdog_s: float) -> None:
    """Raise ValueError unless the telemetry rate is > 0, the camera rate ≥ 0 (0 = off) and the
    watchdog limit > 0, all finite."""
    if not (math.isfinite(telemetry_hz) and telemetry_hz > 0):
        raise ValueError(f"telemetry rate must be a number > 0 Hz, got {telemetry_hz!r}")
    if not (math.isfinite(camera_hz) and camera_hz >= 0):
        raise ValueError(f"camera rate must be a number ≥ 0 Hz (0 = off), got {camera_hz!r}")
    if not (math.isfinite(watchdog_s) and watchdog_s > 0):
        raise ValueError(f"watchdog limit must be a number > 0 s, got {watchdog_s!r}")


class Agent:
    def __init__(self, host: str, robot_id: str, token: str, robot, *, watchdog_s: float = 1.0,
                 telemetry_hz: float = 10.0, camera_hz: float = 5.0, state_file: Path | None = None):
        check_rates(telemetry_hz, camera_hz, watchdog_s)
        self.url = check_host_url(host) + "/ws/robot/"
        self.robot_id = robot_id
        self.token = token
        self.robot = robot
        self.watchdog_s = watchdog_s
        self.telemetry_period = 1.0 / telemetry_hz
        self.camera_period = 1.0 / camera_hz if camera_hz > 0 else 0
        self.state_file = state_file
        self.queue = ActionQueue()
        self.plan_of: dict[str, str] = {}       # action id -> the id of the plan it came in
        self.plan_after: dict[str, str] = {}    # plan id -> the action the host planned it to follow
        # actions that did not succeed (failed other than a look, stopped, cancelled): a plan that was
        # to follow one of them is not run (link.REPLAN)
        self.unsucceeded: collections.OrderedDict[str, None] = collections.OrderedDict()
        self._plan_lock = threading.Lock()      # the three: the network loop writes, the executor reads
        self.running: dict | None = None
        self.cancel = threading.Event()
        self.cancel_reason: str | None = None
        self.finished: collections.OrderedDict[str, dict] = collections.OrderedDict()
        self.last_done: str | None = None
        # who this agent is across reconnects (and restarts, with a state file): a new one has not
        # begun what an earlier one took, and the host does not give it that again
        self.boot = uuid.uuid4().hex
        self.outbox: dict[int, dict] = {}
        self.seq = 0
        self.ws = None
        self.last_heartbeat = time.monotonic()
        self.watchdog_tripped = False
        self.stopping = False
        self._load_state()

    # --- persistence of what finished (so a restarted agent never reruns an action) ---

    def _load_state(self):
        if self.state_file and self.state_file.exists():
            try:
                data = json.loads(self.state_file.read_text())
                self.finished.update(data.get("finished", {}))
                self.last_done = data.get("last_done")
                self.boot = str(data.get("boot") or self.boot)
            except (ValueError, OSError) as exc:
                log.warning("ignoring unreadable state file %s: %s", self.state_file, exc)

    def _save_state(self):
        if not self.state_file:
            return
        while len(self.finished) > 500:
            self.finished.popitem(last=False)
        tmp = self.state_file.with_suffix(".tmp")
        tmp.write_text(json.dumps({"finished": self.finished, "last_done": self.last_done, "boot": self.boot}))
        tmp.replace(self.state_file)

    # --- the executor thread ---

    def executor_loop(self):
        while not self.stopping:
            action = self.queue.get(timeout=0.02)
            if action is None:
                self.robot.idle(0.02)
                continue
            if self._follows_what_did_not_succeed(action):
                continue
            self.running = action
            self.cancel.clear()
            self.cancel_reason = None
            aid = action["id"]
            # Nobody waits for a follow target's outcome (the next one replaces it): no reports.
            report = _no_report if action.get("ephemeral") else self._report_threadsafe
            report(aid, "running", 0.0, None)

            def progress(fraction, info=None, aid=aid):
                report(aid, "running", float(fraction), info or None, reliable=False)

            try:
                result = dict(self.robot.execute(action, progress=progress, cancel=self.cancel))
                status = result.get("status", "done")
                seen = self.robot.take_seen_clear()
                if seen:        # blockages on the host's map the robot saw gone on the way
                    result["seen_clear"] = seen
                if status == "stopped" and self.cancel_reason:
                    result["reason"] = self.cancel_reason
            except Exception as exc:  # ActionRefused and any executor fault: the robot reports, never dies
                reason = getattr(exc, "reason", None) or str(exc) or type(exc).__name__
                status, result = "failed", {"status": "failed", "reason": reason}
                log.warning("action %s %s failed: %s", aid, action.get("type"), reason)
            failed = status == "failed" and action.get("type") not in link.LOOKS
            if failed or status in ("stopped", "cancelled"):
                self._did_not_succeed([aid])
            self.running = None
            report(aid, status, 1.0 if status == "done" else None, result)
            if failed:
                self._rest_of_plan_cancelled(aid, result.get("reason"))

    def _remember_plan(self, plan_id, actions, after=None, afters=None) -> None:
        """Which plan each action came in, and which action the plan was planned to follow
        (``after``; for a resent plan, ``afters`` by plan). The host resends what a lost link left
        undone as one plan of its own (``resend``): an action the agent knows keeps its plan, and
        one it does not is of the plan its id names (the host's ids are ``<plan>-<n>``)."""
        if not isinstance(plan_id, str):
            return
        with self._plan_lock:
            for a in actions:
                if a.get("ephemeral") or not isinstance(a["id"], str):
                    continue
                if plan_id == link.RESEND_PLAN:
                    self.plan_of.setdefault(a["id"], a["id"].rsplit("-", 1)[0])
                else:
                    self.plan_of[a["id"]] = plan_id
            if plan_id == link.RESEND_PLAN:
                pairs = afters.items() if isinstance(afters, dict) else ()
            else:
                pairs = [(plan_id, after)]
            for p, a in pairs:
                if isinstance(p, str) and isinstance(a, str):
                    self.plan_after.setdefault(p, a)
            while len(self.plan_of) > PLAN_OF_KEPT:
                self.plan_of.pop(next(iter(self.plan_of)))
            while len(self.plan_after) > PLAN_OF_KEPT:
                self.plan_after.pop(next(iter(self.plan_after)))

    def _did_not_succeed(self, ids) -> None:
        with self._plan_lock:
            for a in ids:
                self.unsucceeded[a] = None
            while len(self.unsucceeded) > UNSUCCEEDED_KEPT:
                self.unsucceeded.popitem(last=False)

    def _follows_what_did_not_succeed(self, action: dict) -> bool:
        """A plan the host planned to follow an action that did not succeed was planned from where
        that action would have left the robot (a route from a door it never reached): none of it is
        run. Its actions are reported cancelled with ``link.REPLAN``, and the host plans the command
        again from where the robot is. Its actions then did not succeed either: a plan planned to
        follow it goes the same way."""
        with self._plan_lock:
            plan = self.plan_of.get(action["id"])
            after = self.plan_after.get(plan) if plan is not None else None
            if after is None or after not in self.unsucceeded:
                return False
            rest = {a for a, p in self.plan_of.items() if p == plan}
        dropped = [action] + self.queue.drop(rest - {action["id"]})
        self._did_not_succeed([a["id"] for a in dropped])
        log.info("plan %s was to follow %s, which did not succeed: not run", plan, after)
        for a in dropped:
            self._report_threadsafe(a["id"], "cancelled", None, {"status": "cancelled", "reason": link.REPLAN})
        return True

    def _rest_of_plan_cancelled(self, aid: str, reason) -> None:
        """After an action of a plan failed, the rest of that plan is not run: it was planned from
        where the action would have left the robot (a cut after a walk that never got there).
        They are reported cancelled, with why. A look that saw nothing (observe) is no failure of
        the plan: a round of the rooms looks on in the next one."""
        with self._plan_lock:
            plan = self.plan_of.get(aid)
            rest = {a for a, p in self.plan_of.items() if p == plan and a != aid} if plan is not None else set()
        if not rest:
            return
        why = f"an earlier step failed: {reason}" if reason else "an earlier step failed"
        dropped = self.queue.drop(rest)
        self._did_not_succeed([a["id"] for a in dropped])
        for a in dropped:
            self._report_threadsafe(a["id"], "cancelled", None, {"status": "cancelled", "reason": why})

    def _report_threadsafe(self, aid, status, progress, result, reliable=True):
        self.loop.call_soon_threadsafe(self._report, aid, status, progress, result, reliable)

    def _report(self, aid, status, progress, result, reliable=True):
        msg = {"type": "report", "action_id": aid, "status": status, "progress": progress, "result": result}
        if status in link.FINAL_STATUSES:
            self.finished[aid] = msg
            self.last_done = aid
            self._save_state()
        if reliable:
            self._send_reliable(msg)
        else:
            self._send(msg)

    # --- network ---

    def _send(self, msg):
        if self.ws is not None:
            asyncio.ensure_future(self._send_now(msg))

    async def _send_now(self, msg):
        try:
            await self.ws.send(link.dumps(msg))
        except Exception:  # the connection dropped: reliable messages stay in the outbox
            pass

    def _send_reliable(self, msg):
        self.seq += 1
        msg = dict(msg, seq=self.seq)
        self.outbox[self.seq] = msg
        self._send(msg)

    async def run(self):
        self.loop = asyncio.get_running_loop()
        executor = threading.Thread(target=self.executor_loop, name="executor", daemon=True)
        executor.start()
        tasks = [asyncio.create_task(self._telemetry()), asyncio.create_task(self._watchdog())]
        if self.camera_period:
            tasks.append(asyncio.create_task(self._camera()))
        backoff = 0.5
        try:
            while not self.stopping:
                try:
                    code = await self._session()
                    backoff = 0.5
                except (OSError, asyncio.TimeoutError) as exc:
                    log.info("cannot reach %s (%s); retrying in %.1f s", self.url, exc, backoff)
                    code = None
                except Exception as exc:  # websockets' own errors: treat as a dropped link
                    log.info("link dropped (%s: %s); retrying in %.1f s", type(exc).__name__, exc, backoff)
                    code = None
                if code in FATAL_CLOSE:
                    raise SystemExit(f"host refused robot {self.robot_id!r}: {FATAL_CLOSE[code]}")
                if self.stopping:
                    break
                await asyncio.sleep(backoff * (1 + random.random() * 0.2))
                backoff = min(backoff * 2, 8.0)
        finally:
            self.stopping = True
            for t in tasks:
                t.cancel()
            self.robot.stop()
            # The executor thread steps MuJoCo: the interpreter must not free the model under it
            # at exit (a segfault, exit status -11, instead of the reason and status 2), and its
            # last reports need the loop still open.
            await asyncio.to_thread(executor.join, 5.0)

    async def _session(self):
        from websockets.asyncio.client import connect
        from websockets.exceptions import ConnectionClosed

        async with connect(self.url, max_size=link.MAX_MESSAGE_BYTES, open_timeout=5,
                           ping_interval=5, ping_timeout=10) as ws:
            held = self.queue.ids() + ([self.running["id"]] if self.running else [])
            await ws.send(link.dumps({"type": "hello", "robot": self.robot_id, "token": self.token,
                                      "protocol": link.PROTOCOL_VERSION, "last_done": self.last_done,
                                      "held": held, "boot": self.boot}))
            try:
                first = link.Envelope.parse(await asyncio.wait_for(ws.recv(), timeout=10))
            except ConnectionClosed as exc:
                log.warning("host closed the link: %s %s", exc.rcvd.code if exc.rcvd else "", 
                            exc.rcvd.reason if exc.rcvd else "")
                return exc.rcvd.code if exc.rcvd else None
            if first.type != "welcome":
                log.warning("host answered %s instead of welcome", first.type)
                return None
            log.info("connected to %s as %s", self.url, self.robot_id)
            self.ws = ws
            self.last_heartbeat = time.monotonic()
            self.watchdog_tripped = False
            for msg in list(self.outbox.values()):  # reports the host has not acknowledged yet
                await ws.send(link.dumps(msg))
            resend = asyncio.create_task(self._resend_unacked())
            try:
                async for raw in ws:
                    try:
                        env = link.Envelope.parse(raw)
                    except link.LinkError as exc:
                        log.warning("ignoring bad message from host: %s", exc)
                        continue
                    self._on_message(env)
            except ConnectionClosed:
                pass
            finally:
                resend.cancel()
                self.ws = None
            close = ws.close_code
            if close and close != 1000:
                log.warning("link closed: %s %s", close, ws.close_reason)
            return close

    async def _resend_unacked(self):
        while True:
            await asyncio.sleep(2.0)
            for msg in list(self.outbox.values()):
                await self._send_now(msg)

    def _on_message(self, env: link.Envelope):
        body = env.body
        if env.type == "heartbeat":
            self.last_heartbeat = time.monotonic()
            self.watchdog_tripped = False
        elif env.type == "ack":
            self.outbox.pop(body.get("ack"), None)
        elif env.type == "plan":
            plan = body.get("plan") or {}
            actions = [a for a in plan.get("actions") or [] if isinstance(a, dict) and "id" in a and "type" in a]
            aims = plan.get("aims") if isinstance(plan.get("aims"), dict) else {}
            # a reach on a thing goes to its map point from where the robot stands (link ``aims``)
            actions = [dict(a, aim=aims[a["id"]]) if a["type"] == "limb_reach" and a["id"] in aims else a
                       for a in actions]
            self._send({"type": "ack", "ack": body.get("seq"), "actions": [a["id"] for a in actions]})
            self._remember_plan(plan.get("id"), actions, plan.get("after"), plan.get("afters"))
            if "watch" in body:     # the blockages on the host's map, to look at on the way
                self.robot.watch(body["watch"])
            if body.get("preempt") or any(a["type"] == "stop" for a in actions):
                self._preempt("pre-empted by an immediate command")
            self._enqueue(actions)
        elif env.type == "stop":
            self._send({"type": "ack", "ack": body.get("seq"), "actions": []})
            self._preempt("stopped by the operator")
            self.robot.stop()
        elif env.type == "error":
            log.warning("host reported: %s", body.get("reason"))

    def _enqueue(self, actions):
        if any(a.get("ephemeral") for a in actions):
            self.queue.drop_ephemeral()  # follow-the-hand targets: only the newest matters
        held = set(self.queue.ids()) | ({self.running["id"]} if self.running else set())
        for a in actions:
            if a["id"] in self.finished:  # idempotent: answer with what happened, do not run again
                self._send_reliable({k: v for k, v in self.finished[a["id"]].items() if k != "seq"})
            elif a["id"] not in held:
                self.queue.put(a)

    def _preempt(self, reason):
        drained = self.queue.drain()
        self._did_not_succeed([a["id"] for a in drained])
        for a in drained:
            self._report(a["id"], "cancelled", None, {"status": "cancelled", "reason": reason})
        if self.running is not None:
            self.cancel_reason = reason
            self.cancel.set()

    async def _watchdog(self):
        while True:
            await asyncio.sleep(0.05)
            silent = time.monotonic() - self.last_heartbeat
            if silent > self.watchdog_s and not self.watchdog_tripped:
                if self.running is not None or self.queue.ids():
                    log.warning("no heartbeat for %.1f s: stopping the robot", silent)
                self.watchdog_tripped = True
                self._preempt(f"link lost: no heartbeat for {silent:.1f} s")
                self.robot.stop()

    async def _telemetry(self):
        async for _ in ticks(self.telemetry_period):
            if self.ws is not None:
                tel = self.robot.telemetry()
                tel["running"] = self.running["id"] if self.running else None
                tel["queued"] = len(self.queue.ids())
                tel["watchdog"] = self.watchdog_tripped
                await self._send_now({"type": "telemetry", "telemetry": tel})

    async def _camera(self):
        import base64

        async for _ in ticks(self.camera_period):
            if self.ws is not None:
                jpeg = self.robot.camera_jpeg()
                if jpeg:
                    await self._send_now({"type": "camera", "jpeg": base64.b64encode(jpeg).decode("ascii")})


def main(argv=None):
    p = argparse.ArgumentParser(prog="python -m robotsim.agent", description=__doc__.split("\n")[0])
    p.add_argument("--host", required=True, help="the host's base URL, e.g. ws://127.0.0.1:8000")
    p.add_argument("--robot", required=True, help="this robot's id (manage.py add_robot ID)")
    p.add_argument("--token", default=os.environ.get("HEX_ROBOT_TOKEN"),
                   help="the robot's token (or HEX_ROBOT_TOKEN)")
    p.add_argument("--watchdog", type=float, default=1.0, help="stop when the host is silent this long (s)")
    p.add_argument("--realtime-factor", type=float, default=1.0,
                   help="simulated seconds per wall second (0: as fast as possible)")
    p.add_argument("--telemetry-hz", type=float, default=10.0)
    p.add_argument("--camera-hz", type=float, default=5.0, help="0 turns the camera stream off")
    p.add_argument("--no-render", action="store_true", help="no offscreen rendering (no camera)")
    p.add_argument("--world", default=None,
                   help="the simulated world: flat, indoor, floorN or outdoor (default: the default world)")
    p.add_argument("--debris", action="append", default=[], metavar="X,Y[,W,D[,FLOOR]]",
                   help="rubble the host's map does not show: a box W × D m (default 1 × 1) centred on "
                        "X,Y (map frame) on floor FLOOR (default: the start floor); may be repeated. "
                        "SIGUSR1 takes it away")
    p.add_argument("--state", type=Path, help="file that remembers finished actions across restarts")
    p.add_argument("--log-level", default="INFO")
    args = p.parse_args(argv)
    if not args.token:
        p.error("--token (or HEX_ROBOT_TOKEN) is required")
    # Everything that can be wrong in the arguments is said now, before the robot is built, rather
    # than as a traceback or as reconnect attempts that can never succeed.
    try:
        check_host_url(args.host)
        check_rates(args.telemetry_hz, args.camera_hz, args.watchdog)
        if not (math.isfinite(args.realtime_factor) and args.realtime_factor >= 0):
            raise ValueError(f"realtime factor must be a number ≥ 0, got {args.realtime_factor!r}")
        if not isinstance(logging.getLevelName(args.log_level.upper()), int):
            raise ValueError(f"unknown log level {args.log_level!r}; use DEBUG, INFO, WARNING or ERROR")
        from .model import Debris
        from .world import load_world
        scene = load_world(args.world)
        debris = tuple(Debris.parse(d) for d in args.debris)
    except ValueError as exc:
        p.error(str(exc))
    logging.basicConfig(level=args.log_level.upper(), format="%(asctime)s %(levelname)s %(name)s: %(message)s")
    os.environ.setdefault("MUJOCO_GL", "egl")

    from .executor import Robot

    robot = Robot(scene, render=not args.no_render and args.camera_hz > 0,
                  realtime_factor=args.realtime_factor, debris=debris)
    agent = Agent(args.host, args.robot, args.token, robot, watchdog_s=args.watchdog,
                  telemetry_hz=args.telemetry_hz, camera_hz=0 if args.no_render else args.camera_hz,
                  state_file=args.state)

    async def runner():
        loop = asyncio.get_running_loop()
        task = asyncio.current_task()
        for sig in (signal.SIGINT, signal.SIGTERM):
            loop.add_signal_handler(sig, task.cancel)
        # a rehearsal's rubble taken away (kill -USR1): the robot finds the way clear when it passes
        loop.add_signal_handler(signal.SIGUSR1, lambda: log.info("rubble taken away: %d boxes", robot.clear_debris()))
        try:
            await agent.run()
        except asyncio.CancelledError:
            log.info("agent stopping")

    try:
        asyncio.run(runner())
    except SystemExit as exc:
        print(exc, file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
