"""A console client for tests: logs in like a browser and speaks the console WebSocket protocol."""
from __future__ import annotations

import asyncio
import contextlib
import http.cookiejar
import json
import re
import struct
import time
import urllib.parse
import urllib.request

from websockets.asyncio.client import connect


def login_cookie(host) -> str:
    jar = http.cookiejar.CookieJar()
    opener = urllib.request.build_opener(urllib.request.HTTPCookieProcessor(jar))
    page = opener.open(host.url + "/login/").read().decode()
    csrf = re.search(r'name="csrfmiddlewaretoken" value="([^"]+)"', page).group(1)
    form = urllib.parse.urlencode({"username": "operator", "password": host.password,
                                   "csrfmiddlewaretoken": csrf, "next": "/"}).encode()
    req = urllib.request.Request(host.url + "/login/", data=form, headers={"Referer": host.url + "/login/"})
    opener.open(req).read()
    cookies = {c.name: c.value for c in jar}
    assert "sessionid" in cookies, "login failed"
    return "; ".join(f"{k}={v}" for k, v in cookies.items())


def pack(tag: int, header: dict, payload: bytes) -> bytes:
    head = json.dumps(header).encode()
    return bytes([tag]) + struct.pack(">I", len(head)) + head + payload


class Console:
    """``async with Console(host) as c:`` then ``await c.send({...})`` and ``await c.expect(kind)``."""

    def __init__(self, host, robot: str = "sim-1"):
        self.host = host
        self.robot = robot
        self.seen: list[dict] = []

    async def __aenter__(self):
        cookie = login_cookie(self.host)
        self._cm = connect(self.host.ws + "/ws/console/", origin=self.host.url,
                           additional_headers={"Cookie": cookie}, max_size=8 * 1024 * 1024)
        self.ws = await self._cm.__aenter__()
        # Other tests register robots too: talk to this one (the reply is the state the test reads).
        await self.expect("state")
        await self.send({"type": "robot", "robot": self.robot})
        return self

    async def __aexit__(self, *exc):
        await self._cm.__aexit__(*exc)

    async def set_mode(self, mode: str):
        await self.send({"type": "mode", "mode": mode})
        await self.expect("mode", where=lambda m: m["mode"] == mode)

    async def until_status(self, iid: int, statuses=("done",), timeout: float = 120.0) -> dict:
        """The broadcast record of interaction ``iid`` once its status is one of ``statuses``."""
        msg = await self.expect("interaction", timeout=timeout,
                                where=lambda m: m["interaction"]["id"] == iid
                                and m["interaction"]["status"] in statuses)
        return msg["interaction"]

    async def running(self, text: str, progress: float = 0.0) -> int:
        """Send the command ``text`` to this console's robot and wait until its first action runs
        (and has got ``progress`` of the way); returns its interaction id."""
        await self.send({"type": "command", "text": text, "robot": self.robot})
        iid = (await self.expect("dispatched"))["interaction"]["id"]
        await self.expect("interaction", where=lambda m: m["interaction"]["id"] == iid
                          and m["interaction"]["actions"][0]["status"] == "running"
                          and m["interaction"]["actions"][0]["progress"] >= progress)
        return iid

    async def send(self, msg: dict):
        await self.ws.send(json.dumps(msg, ensure_ascii=False))

    async def send_frame(self, jpeg: bytes, t: float | None = None):
        await self.ws.send(pack(1, {"t": t or time.time()}, jpeg))

    @contextlib.asynccontextmanager
    async def holding(self, frames: list[bytes], every_s: float = 0.12):
        """Inside the block, ``frames`` are sent round and round, as a camera keeps showing a
        held hand; leaving it stops them before anything else is sent."""
        async def loop():
            while True:
                for f in frames:
                    await self.send_frame(f)
                    await asyncio.sleep(every_s)

        task = asyncio.create_task(loop())
        try:
            yield
        finally:
            task.cancel()
            with contextlib.suppress(asyncio.CancelledError):
                await task

    async def send_audio(self, data: bytes, fmt: str):
        await self.ws.send(pack(2, {"fmt": fmt}, data))

    async def expect(self, kind: str, timeout: float = 30.0, where=lambda m: True) -> dict:
        """The next message of ``kind`` (``type`` or ``kind`` field) that satisfies ``where``."""
        deadline = time.monotonic() + timeout
        while True:
            left = deadline - time.monotonic()
            if left <= 0:
                kinds = [m.get("type") or m.get("kind") for m in self.seen[-30:]]
                raise AssertionError(f"no {kind!r} within {timeout} s; last seen: {kinds}")
            try:
                raw = await asyncio.wait_for(self.ws.recv(), timeout=left)
            except TimeoutError:
                continue        # the deadline has passed: say so above, with what was seen
            msg = json.loads(raw)
            self.seen.append(msg)
            if (msg.get("type") or msg.get("kind")) == kind and where(msg):
                return msg
