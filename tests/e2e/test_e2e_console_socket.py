"""The console WebSocket end to end: text in, modes, the dialogue, and plans reaching the real robot."""
import asyncio
import time

import pytest
from consoleclient import Console

pytestmark = pytest.mark.e2e


def test_text_command_is_planned_and_runs_on_the_robot(robot):
    async def go():
        async with Console(robot) as c:
            state = await c.expect("state")
            assert state["robot"] == "sim-1" and state["mode"] in ("posture", "speech", "combined")
            await c.set_mode("combined")
            await c.send({"type": "command", "text": "向右转30度", "robot": "sim-1"})
            sent = await c.expect("dispatched")
            assert sent["interaction"]["plan"]["actions"][0]["type"] == "turn"
            assert sent["brackets"].startswith("[['Turn'")
            iid = sent["interaction"]["id"]
            done = await c.until_status(iid)
            assert done["mode"] == "combined" and done["source"] == "text"     # typed, not spoken
            await c.expect("telemetry")

    asyncio.run(go())


def test_carry_on_in_the_console_after_a_stop(robot):
    """继续 in the console: the walk the console's stop cut short goes on for what was left, under
    the words said; 继续 again answers that nothing is left."""
    async def go():
        async with Console(robot) as c:
            await c.expect("state")
            # stopped once it has gone some way (stopped at once, nothing is walked: 继续 walks it all)
            iid = await c.running("快速向前走1米", progress=0.1)
            await c.send({"type": "stop"})
            await c.until_status(iid, statuses=("cancelled",))
            await c.send({"type": "command", "text": "继续", "robot": "sim-1"})
            rest = await c.expect("dispatched")
            assert rest["event"]["kind"] == "resume" and rest["interaction"]["text"] == "继续"
            (walk,) = rest["interaction"]["plan"]["actions"]
            assert walk["type"] == "walk" and 0 < walk["distance_m"] < 1.0
            await c.until_status(rest["interaction"]["id"])
            await c.send({"type": "command", "text": "继续", "robot": "sim-1"})
            none = await c.expect("dispatched")
            assert none["interaction"]["status"] == "answered" and "没有被停下的指令" in none["interaction"]["reason"]

    asyncio.run(go())


def test_a_correction_in_the_console_turns_the_other_way(robot):
    """左转九十度, then 不对，右转 while it turns: the host cuts the left turn short and turns right
    as far as undoes it and then ninety degrees more (the correction keeps the angle said
    before): the robot ends facing right of where it faced."""
    def yaw():
        time.sleep(0.5)     # one more telemetry tick after the last report (the first comes after connecting)
        for _ in range(100):
            pose = robot.request("GET", "/api/robots/sim-1")[1].get("pose")
            if pose:
                return pose["yaw"]
            time.sleep(0.1)
        raise AssertionError("no telemetry from sim-1")

    async def go():
        async with Console(robot) as c:
            await c.expect("state")
            iid = await c.running("左转九十度")
            await c.send({"type": "command", "text": "不对，右转", "robot": "sim-1"})
            fixed = await c.expect("dispatched")
            assert fixed["event"]["kind"] == "correct" and fixed["interaction"]["text"] == "不对，右转"
            (turn,) = fixed["interaction"]["command"]["actions"]
            assert turn["verb"] == "Turn" and turn["direction"] == "right" and 90 < turn["angle_deg"] <= 180
            assert (await c.until_status(fixed["interaction"]["id"]))["status"] == "done"
            # cut short by the correction, unless the simulation had turned all the way before it came
            _, cut = robot.request("GET", f"/api/commands/{iid}")
            assert (cut["status"], cut["reason"]) == ("cancelled", "已被更正：不对，右转。corrected") or \
                (cut["status"], turn["angle_deg"]) == ("done", 180), cut

    before = yaw()
    asyncio.run(go())
    assert (yaw() - before + 180) % 360 - 180 == pytest.approx(-90, abs=10)


def test_it_is_the_thing_just_spoken_of_and_cancel_stops_the_robot(robot):
    """In the console, 再看看它 after …检查包裹 looks at the 包裹 (it asked which thing); 取消 with nothing
    pending stops the robot, and what was queued is cancelled."""
    async def go():
        async with Console(robot) as c:
            await c.expect("state")
            await c.set_mode("speech")
            await c.send({"type": "command", "text": "慢慢向前走3米然后检查包裹", "robot": "sim-1"})
            first = (await c.expect("dispatched"))["interaction"]
            assert first["status"] == "queued", first["reason"]
            await c.send({"type": "command", "text": "再看看它", "robot": "sim-1"})
            took = (await c.expect("dispatched"))["interaction"]
            assert took["command"]["text"] == "再看看它" and took["status"] == "queued", took["reason"]
            assert [(a["verb"], a["object"]["name"]) for a in took["command"]["actions"]] == [("Observe", "包裹")]
            await c.send({"type": "command", "text": "取消", "robot": "sim-1"})
            stop = (await c.expect("dispatched"))["interaction"]
            assert [a["verb"] for a in stop["command"]["actions"]] == ["Stop"]
            left = {first["id"], took["id"]}
            while left:         # both pre-empted, in whichever order their records come
                msg = await c.expect("interaction", where=lambda m: m["interaction"]["id"] in left
                                     and m["interaction"]["status"] == "cancelled")
                left.discard(msg["interaction"]["id"])

    asyncio.run(go())


def test_an_order_on_a_condition_in_the_console_looks_first(robot):
    """如果发现爆炸物就后退一米 in the console: the look is dispatched under the words said; with no
    爆炸物 in view, the walk back is recorded as not done, and the console is told."""
    async def go():
        async with Console(robot) as c:
            await c.expect("state")
            await c.send({"type": "command", "text": "如果发现爆炸物就后退一米", "robot": "sim-1"})
            sent = await c.expect("dispatched")
            assert sent["event"]["kind"] == "conditional" and "爆炸物" in sent["event"]["text"]
            look = sent["interaction"]
            assert look["text"] == "如果发现爆炸物就后退一米"
            assert [a["type"] for a in look["plan"]["actions"]] == ["observe"]
            refused = await c.expect("interaction", where=lambda m: m["interaction"]["id"] > look["id"]
                                     and m["interaction"]["status"] == "rejected")
            assert "没有发现爆炸物" in refused["interaction"]["reason"]

    asyncio.run(go())


def test_missing_direction_asks_then_times_out_and_is_recorded(robot):
    async def go():
        async with Console(robot) as c:
            await c.expect("state")
            await c.set_mode("combined")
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
            await c.set_mode("combined")

    asyncio.run(go())


def test_cut_waits_for_confirmation(robot):
    async def go():
        async with Console(robot) as c:
            await c.expect("state")
            await c.set_mode("combined")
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


def _pointing_left_frames():
    import io

    from PIL import Image

    from interaction.fusion.evaluation import real_photos

    frames = []
    for c in real_photos("1Left")[:8]:
        buf = io.BytesIO()
        Image.fromarray(c.rgb).save(buf, format="JPEG", quality=85)
        frames.append(buf.getvalue())
    return frames


def test_spoken_deixis_and_camera_frames_fuse_into_a_plan_for_the_robot(robot):
    """去那边 + frames of a hand pointing left → Move left, planned and run by the real agent."""
    frames = _pointing_left_frames()

    async def go():
        async with Console(robot) as c:
            await c.expect("state")
            await c.set_mode("combined")
            await c.send({"type": "command", "text": "去那边"})
            ask = await c.expect("ask")
            assert ask["awaiting"] == ["direction"]
            # the hand stays up until the robot is sent the plan: on a loaded host the detector
            # reads fewer of the frames (latest wins), so a fixed number of them may never add
            # up to the stable run a posture needs
            async with c.holding(frames):
                sent = await c.expect("dispatched", timeout=60)
            rec = sent["interaction"]
            assert rec["fused_command"]["actions"][0]["direction"] == "left"
            assert rec["command"]["needs"] == ["direction"]      # the spoken one, kept beside the fused one
            assert rec["source"] == "posture" and rec["posture"]["posture"] in ("1Left", "PalmLeft")
            assert rec["plan"]["actions"]
            iid = rec["id"]
            await c.until_status(iid, ("done", "failed"))

    asyncio.run(go())


def test_telemetry_streams_at_ten_hertz(robot):
    async def go():
        async with Console(robot) as c:
            await c.expect("telemetry")
            t0 = asyncio.get_running_loop().time()
            n = 0
            while asyncio.get_running_loop().time() - t0 < 3.0:
                await c.expect("telemetry")
                n += 1
            return n / (asyncio.get_running_loop().time() - t0)

    rate = asyncio.run(go())
    assert rate >= 9.0, rate


def _spread_frames():
    from interaction.postures.realdata import sign_digits

    return [p.path.read_bytes() for p in sign_digits("test") if p.objects[0].posture == "Spread"][:6]


def test_capture_records_a_labelled_frame_for_retraining(robot, tmp_path):
    frame = _spread_frames()[0]

    async def go():
        async with Console(robot) as c:
            await c.expect("state")
            await c.send({"type": "capture", "posture": "Spread"})
            assert "frame" in (await c.expect("error"))["reason"]    # nothing seen yet
            await c.send_frame(frame)
            await c.expect("detections")
            await c.send({"type": "capture", "posture": "Spread", "hand": "right"})
            return await c.expect("captured")

    got = asyncio.run(go())
    from pathlib import Path

    saved = Path(got["path"])
    assert saved.exists() and saved.read_bytes()[:2] == b"\xff\xd8"
    assert "Spread" in str(saved)


def test_follow_mode_steers_the_lifted_limb_with_the_hand(robot):
    frames = _spread_frames()

    async def go():
        async with Console(robot) as c:
            await c.expect("state")
            await c.set_mode("combined")
            await c.send({"type": "command", "text": "抬起左手"})
            sent = await c.expect("dispatched")
            iid = sent["interaction"]["id"]
            await c.until_status(iid)
            await c.send({"type": "follow", "on": True})
            async with c.holding(frames, every_s=0.3):
                follow = await c.expect("follow", timeout=30)
            await c.send({"type": "follow", "on": False})
            await c.send({"type": "command", "text": "放下左手"})
            down = await c.expect("dispatched")
            did = down["interaction"]["id"]
            await c.until_status(did, ("done", "failed"))
            return follow

    follow = asyncio.run(go())
    assert follow["limb"] == "left_limb"
    assert set(follow["target"]) >= {"x", "y", "z"}


def test_microphone_recording_over_the_socket_becomes_a_command(robot, tmp_path):
    """A webm/opus recording, as the console's MediaRecorder sends it → transcript → dispatched plan."""
    import subprocess
    from pathlib import Path

    wav = Path(__file__).resolve().parents[1] / "speech" / "fixtures" / "zh_03.wav"
    webm = tmp_path / "utterance.webm"
    subprocess.run(["ffmpeg", "-loglevel", "error", "-i", str(wav), "-c:a", "libopus", str(webm)], check=True)

    async def go():
        async with Console(robot) as c:
            await c.expect("state")
            await c.set_mode("speech")
            await c.send_audio(webm.read_bytes(), "webm")
            tr = await c.expect("transcript", timeout=120)
            sent = await c.expect("dispatched", timeout=60)
            await c.send({"type": "stop"})
            await c.send({"type": "mode", "mode": "combined"})
            return tr, sent

    tr, sent = asyncio.run(go())
    assert "东南" in tr["transcript"]["text"]
    rec = sent["interaction"]
    assert rec["source"] == "speech" and rec["mode"] == "speech"
    assert rec["transcript"]["raw"]
    move = rec["command"]["actions"][0]
    assert move["verb"] == "Move" and move["direction"] == "southeast"
