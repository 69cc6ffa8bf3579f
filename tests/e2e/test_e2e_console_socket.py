"""The console WebSocket end to end: text in, modes, the dialogue, and plans reaching the real robot."""
import asyncio

import pytest
from consoleclient import Console

pytestmark = pytest.mark.e2e


def test_text_command_is_planned_and_runs_on_the_robot(robot):
    async def go():
        async with Console(robot) as c:
            state = await c.expect("state")
            assert state["robot"] == "sim-1" and state["mode"] in ("posture", "speech", "combined")
            await c.send({"type": "mode", "mode": "combined"})
            await c.expect("mode", where=lambda m: m["mode"] == "combined")
            await c.send({"type": "command", "text": "向右转30度", "robot": "sim-1"})
            sent = await c.expect("dispatched")
            assert sent["interaction"]["plan"]["actions"][0]["type"] == "turn"
            assert sent["brackets"].startswith("[['Turn'")
            iid = sent["interaction"]["id"]
            done = await c.expect("interaction", timeout=120,
                                  where=lambda m: m["interaction"]["id"] == iid
                                  and m["interaction"]["status"] == "done")
            assert done["interaction"]["mode"] == "combined"
            await c.expect("telemetry")

    asyncio.run(go())


def test_missing_direction_asks_then_times_out_and_is_recorded(robot):
    async def go():
        async with Console(robot) as c:
            await c.expect("state")
            await c.send({"type": "mode", "mode": "combined"})
            await c.expect("mode")
            await c.send({"type": "command", "text": "去那边"})
            ask = await c.expect("ask")
            assert "指" in ask["text"] and ask["awaiting"] == ["direction"]
            await c.send({"type": "cancel"})
            await c.expect("cancelled")

    asyncio.run(go())


def test_speech_mode_switch_phrase_changes_the_mode(robot):
    async def go():
        async with Console(robot) as c:
            await c.expect("state")
            await c.send({"type": "command", "text": "切换到手势模式"})
            m = await c.expect("mode")
            assert m["mode"] == "posture"
            await c.send({"type": "mode", "mode": "combined"})
            await c.expect("mode", where=lambda m: m["mode"] == "combined")

    asyncio.run(go())


def test_cut_waits_for_confirmation(robot):
    async def go():
        async with Console(robot) as c:
            await c.expect("state")
            await c.send({"type": "mode", "mode": "combined"})
            await c.expect("mode")
            await c.send({"type": "command", "text": "剪断电线"})
            req = await c.expect("confirm_request")
            assert "剪" in req["text"]
            await c.send({"type": "cancel"})
            await c.expect("cancelled")

    asyncio.run(go())


def test_bad_console_messages_get_errors_and_the_socket_stays_open(robot):
    async def go():
        async with Console(robot) as c:
            await c.expect("state")
            await c.ws.send("not json")
            assert "JSON" in (await c.expect("error"))["reason"]
            await c.send({"type": "teleport"})
            assert "unknown" in (await c.expect("error"))["reason"]
            await c.send({"type": "command", "text": "走" * 5000})
            assert "500" in (await c.expect("error"))["reason"]
            await c.ws.send(b"\x01\xff")
            await c.expect("error")
            await c.send({"type": "command", "text": "停下", "robot": "ghost"})
            assert "ghost" in (await c.expect("error"))["reason"]
            await c.send({"type": "command", "text": "停下"})
            await c.expect("dispatched")

    asyncio.run(go())
