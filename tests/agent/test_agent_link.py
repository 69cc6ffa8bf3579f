"""The robot agent's link behaviour: idempotent actions, stop ahead of the queue, the watchdog, refusals."""
import asyncio
import os
import signal
import subprocess
import sys
import time

import pytest

from robotsim import link
from robotsim.agent import Agent
from robotsim.executor import Robot


class Recorder(Agent):
    """The real Agent with the socket replaced by a list, to see exactly what it would send."""

    def __init__(self, robot):
        super().__init__("ws://127.0.0.1:9", "unit", "t", robot)
        self.sent = []
        self.ws = object()

    def _send(self, msg):
        self.sent.append(msg)


def plan_msg(seq, *actions, preempt=False):
    return link.Envelope("plan", {"type": "plan", "seq": seq, "preempt": preempt,
                                  "plan": {"id": "p", "actions": list(actions)}})


@pytest.fixture(scope="module")
def sim():
    return Robot(render=False, realtime_factor=0)


def test_plan_is_acknowledged_and_a_finished_action_is_never_rerun(sim):
    async def go():
        agent = Recorder(sim)
        agent.loop = asyncio.get_running_loop()
        agent.finished["a1"] = {"type": "report", "action_id": "a1", "status": "done", "progress": 1.0,
                                "result": {"distance_m": 1.0}}
        agent._on_message(plan_msg(7, {"id": "a1", "type": "walk", "distance_m": 1.0},
                                   {"id": "a2", "type": "wait", "duration_s": 0.1}))
        return agent

    agent = asyncio.run(go())
    acks = [m for m in agent.sent if m["type"] == "ack"]
    assert acks == [{"type": "ack", "ack": 7, "actions": ["a1", "a2"]}]
    assert agent.queue.ids() == ["a2"]                      # a1 already ran: not queued again
    replay = [m for m in agent.sent if m["type"] == "report"]
    assert replay and replay[0]["action_id"] == "a1" and replay[0]["result"] == {"distance_m": 1.0}
    assert replay[0]["seq"] in agent.outbox                  # kept until the host acknowledges it


def test_the_same_action_twice_is_queued_once(sim):
    async def go():
        agent = Recorder(sim)
        agent.loop = asyncio.get_running_loop()
        a = {"id": "x1", "type": "wait", "duration_s": 0.1}
        agent._on_message(plan_msg(1, a))
        agent._on_message(plan_msg(2, a))
        return agent

    assert asyncio.run(go()).queue.ids() == ["x1"]


def test_a_reach_is_queued_with_the_aim_its_plan_gives_it(sim):
    """A plan's ``aims`` (robotsim.link) go with the reaches they name, and with no other action;
    an aims that is no mapping is ignored."""
    async def go():
        agent = Recorder(sim)
        agent.loop = asyncio.get_running_loop()
        reach = {"id": "r1", "type": "limb_reach", "limb": "left_limb", "x": 0.36, "y": 0.15, "z": -0.2}
        wait = {"id": "w1", "type": "wait", "duration_s": 0.1}
        agent._on_message(link.Envelope("plan", {"type": "plan", "seq": 1, "plan": {
            "id": "p", "actions": [reach, wait], "aims": {"r1": [9.5, 12.4], "w1": [1.0, 1.0]}}}))
        agent._on_message(link.Envelope("plan", {"type": "plan", "seq": 2, "plan": {
            "id": "q", "actions": [dict(reach, id="r2")], "aims": ["r2"]}}))
        return [agent.queue.get(0.1) for _ in range(3)]

    first, then, other = asyncio.run(go())
    assert first["aim"] == [9.5, 12.4] and first["id"] == "r1"
    assert "aim" not in then and then["id"] == "w1"
    assert "aim" not in other and other["id"] == "r2"


def test_stop_cancels_everything_queued(sim):
    async def go():
        agent = Recorder(sim)
        agent.loop = asyncio.get_running_loop()
        agent._on_message(plan_msg(1, {"id": "q1", "type": "wait", "duration_s": 5},
                                   {"id": "q2", "type": "wait", "duration_s": 5}))
        agent._on_message(link.Envelope("stop", {"type": "stop", "seq": 2}))
        return agent

    agent = asyncio.run(go())
    assert agent.queue.ids() == []
    cancelled = [m["action_id"] for m in agent.sent if m.get("status") == "cancelled"]
    assert cancelled == ["q1", "q2"]
    assert agent.outbox  # the cancellations are reliable reports


def test_preempting_plan_replaces_the_queue(sim):
    async def go():
        agent = Recorder(sim)
        agent.loop = asyncio.get_running_loop()
        agent._on_message(plan_msg(1, {"id": "w1", "type": "wait", "duration_s": 5}))
        agent._on_message(plan_msg(2, {"id": "s1", "type": "stop"}, preempt=True))
        return agent

    agent = asyncio.run(go())
    assert agent.queue.ids() == ["s1"]
    assert any(m.get("action_id") == "w1" and m.get("status") == "cancelled" for m in agent.sent)


def test_finished_actions_survive_an_agent_restart(sim, tmp_path):
    state = tmp_path / "agent.json"

    async def go(agent):
        agent.loop = asyncio.get_running_loop()
        agent._report("done-1", "done", 1.0, {"ok": True})

    first = Recorder(sim)
    first.state_file = state
    asyncio.run(go(first))
    second = Agent("ws://127.0.0.1:9", "unit", "t", sim, state_file=state)
    assert second.last_done == "done-1" and "done-1" in second.finished
    assert second.boot == first.boot        # the same agent to the host (it knows what it did)
    assert Agent("ws://127.0.0.1:9", "unit", "t", sim).boot != first.boot


def test_a_restarted_agent_is_not_given_what_the_last_one_began(host):
    """Kill the agent mid-walk and start another: the walk is cancelled with the reason, not sent
    again (the new robot would walk it from wherever it stands); a command sent while no agent was
    connected is still delivered and done, unless it was sent over HEX_RESEND_MAX_AGE_S (an hour)
    before: that one is cancelled as stale."""
    from hostproc import manage

    host.robot_tokens["sim-3"] = manage(host.env, "add_robot", "sim-3")
    agent = host.start_agent("sim-3", "--camera-hz", "0", "--no-render", "--world", "flat", realtime_factor="1")
    try:
        status, walk = host.request("POST", "/api/commands", {"text": "向前走3米", "robot": "sim-3"})
        assert status == 201
        deadline = time.monotonic() + 30
        while host.request("GET", f"/api/commands/{walk['id']}")[1]["actions"][0]["status"] != "running":
            assert time.monotonic() < deadline
            time.sleep(0.05)
        agent.kill()
        agent.wait(timeout=15)
        host.wait_connected("sim-3", connected=False, timeout=30)
        status, old = host.request("POST", "/api/commands", {"text": "右转60度", "robot": "sim-3"})
        assert status == 201 and old["status"] == "queued"
        manage(host.env, "shell", "-c", "import datetime; from hexweb.models import Interaction; "
               f"Interaction.objects.filter(pk={old['id']}).update(created=Interaction.objects.get(pk={old['id']})"
               ".created - datetime.timedelta(hours=2))")
        status, turn = host.request("POST", "/api/commands", {"text": "左转30度", "robot": "sim-3"})
        assert status == 201 and turn["status"] == "queued"
        agent = host.start_agent("sim-3", "--camera-hz", "0", "--no-render", "--world", "flat")
        stale = host.wait_status(old["id"], timeout=30)
        assert stale["status"] == "cancelled" and "已过期" in stale["reason"], stale
        final = host.wait_status(walk["id"], timeout=30)
        assert final["status"] == "cancelled" and "代理已重启" in final["reason"], final
        assert final["actions"][0]["status"] == "cancelled"
        assert host.wait_status(turn["id"], timeout=60)["status"] == "done"
        _, tel = host.request("GET", "/api/robots/sim-3")
        assert abs(tel["pose"]["x"]) < 0.3 and abs(tel["pose"]["yaw"] - 30) < 5, tel["pose"]
    finally:
        agent.terminate()
        agent.wait(timeout=15)


def test_watchdog_stops_the_robot_when_the_host_goes_silent(host):
    """Freeze the host mid-walk: the agent stops the robot itself; the report arrives after the thaw."""
    from hostproc import manage

    token = manage(host.env, "add_robot", "sim-2")
    host.robot_tokens["sim-2"] = token
    agent = host.start_agent("sim-2", "--camera-hz", "0", "--no-render", realtime_factor="1")
    try:
        status, rec = host.request("POST", "/api/commands", {"text": "向前走3米", "robot": "sim-2"})
        assert status == 201
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline:
            if host.request("GET", f"/api/commands/{rec['id']}")[1]["actions"][0]["status"] == "running":
                break
            time.sleep(0.05)
        os.kill(host.proc.pid, signal.SIGSTOP)
        time.sleep(2.5)
        os.kill(host.proc.pid, signal.SIGCONT)
        final = host.wait_status(rec["id"], timeout=60)
        walk = final["actions"][0]
        assert walk["status"] == "stopped", final
        assert "link lost" in (walk["result"] or {}).get("reason", "")
        assert (walk["result"] or {}).get("distance_m", 0) < 1.0   # 3 m takes 50 s; it stopped long before
    finally:
        os.kill(host.proc.pid, signal.SIGCONT)
        agent.terminate()
        agent.wait(timeout=15)


def test_agent_with_a_wrong_token_exits_with_the_reason(host):
    proc = subprocess.run([sys.executable, "-m", "robotsim.agent", "--host", host.ws, "--robot", "sim-1",
                           "--token", "not-the-token", "--no-render"],
                          capture_output=True, text=True, timeout=60,
                          env=dict(host.env))
    assert proc.returncode == 2
    assert "bad token" in proc.stderr


def test_a_refused_agent_stops_its_executor_thread_before_it_returns(host, sim):
    """The executor thread steps MuJoCo: left running while the interpreter exits, it can step a
    model being freed (a CI run saw the refused agent die with -11 instead of exiting 2). ``run``
    joins it before the refusal propagates."""
    import threading

    agent = Agent(host.ws, "sim-1", "not-the-token", sim, watchdog_s=5.0)
    with pytest.raises(SystemExit, match="bad token"):
        asyncio.run(agent.run())
    assert not [t for t in threading.enumerate() if t.name == "executor" and t.is_alive()]


def test_follow_targets_are_latest_wins(sim):
    async def go():
        agent = Recorder(sim)
        agent.loop = asyncio.get_running_loop()
        agent._on_message(plan_msg(1, {"id": "keep", "type": "wait", "duration_s": 1}))
        for i in range(5):
            agent._on_message(plan_msg(2 + i, {"id": f"f{i}", "type": "limb_reach", "limb": "left_limb",
                                               "x": 0.3, "y": 0.1, "z": 0.1, "ephemeral": True}))
        return agent

    agent = asyncio.run(go())
    assert agent.queue.ids() == ["keep", "f4"]   # only the newest hand position is still waiting


async def run_until_final(agent, n: int, timeout_s: float = 30.0) -> None:
    """Run the agent's executor until ``n`` actions have a final report (or the time is up)."""
    loop_thread = asyncio.get_running_loop().run_in_executor(None, agent.executor_loop)
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline and len({m["action_id"] for m in agent.sent
                                              if m["type"] == "report" and m["status"] in link.FINAL_STATUSES}) < n:
        await asyncio.sleep(0.05)
    agent.stopping = True
    await loop_thread


def test_a_failed_step_cancels_the_rest_of_its_plan_but_not_the_next_plan(sim):
    """A plan's action that fails (a reach out of the workspace) leaves the rest of that plan
    undone, reported cancelled with why: it was planned from where the failed step would have left
    the robot. A look that saw nothing does not; nor is the next plan touched. Actions resent after
    a reconnect keep the plan they came in."""
    async def go():
        agent = Recorder(sim)
        agent.loop = asyncio.get_running_loop()
        bad = {"id": "p1-1", "type": "limb_reach", "limb": "left_limb", "x": 9.0, "y": 0.0, "z": 0.0}
        agent._on_message(link.Envelope("plan", {"type": "plan", "seq": 1, "plan": {"id": "p1", "actions": [
            bad, {"id": "p1-2", "type": "tool", "tool": "clamp", "op": "close"}, {"id": "p1-3", "type": "wait", "duration_s": 0.1}]}}))
        agent._on_message(link.Envelope("plan", {"type": "plan", "seq": 2, "plan": {"id": "p2", "actions": [
            {"id": "p2-1", "type": "observe", "object": "火星"}, {"id": "p2-2", "type": "wait", "duration_s": 0.1}]}}))
        agent._on_message(link.Envelope("plan", {"type": "plan", "seq": 3, "plan": {"id": "resend", "actions": [
            {"id": "p1-3", "type": "wait", "duration_s": 0.1}, {"id": "p9-1", "type": "wait", "duration_s": 0.1}]}}))
        assert agent.plan_of["p1-3"] == "p1" and agent.plan_of["p9-1"] == "p9"
        await run_until_final(agent, 5)
        return agent

    agent = asyncio.run(go())
    final = {m["action_id"]: m for m in agent.sent if m["type"] == "report" and m["status"] in link.FINAL_STATUSES}
    assert final["p1-1"]["status"] == "failed"
    for aid in ("p1-2", "p1-3"):
        assert final[aid]["status"] == "cancelled" and final[aid]["result"]["reason"].startswith("an earlier step failed"), aid
    assert final["p2-1"]["status"] == "failed" and final["p2-2"]["status"] == "done"     # nothing in view: the plan goes on
    assert final["p9-1"]["status"] == "done"


def test_a_plan_planned_to_follow_a_step_that_did_not_succeed_is_not_run(sim):
    """The host plans a command sent while others are still to run from where they would leave the
    robot, and names the last of them (``after``). When that step failed, or was cancelled because
    one before it failed, the plan is not run: each of its actions is reported cancelled with
    link.REPLAN (the host plans it again), and a plan planned to follow that one goes the same way.
    A plan after a look that saw nothing runs, as does one after a step that was done, and one
    resent after a reconnect keeps the step it was to follow."""
    def plan(seq, pid, after, *actions):
        return link.Envelope("plan", {"type": "plan", "seq": seq, "plan": {"id": pid, "after": after,
                                                                          "actions": list(actions)}})

    def wait(aid):
        return {"id": aid, "type": "wait", "duration_s": 0.05}

    async def go():
        agent = Recorder(sim)
        agent.loop = asyncio.get_running_loop()
        bad = {"id": "p1-1", "type": "limb_reach", "limb": "left_limb", "x": 9.0, "y": 0.0, "z": 0.0}
        agent._on_message(plan(1, "p1", None, bad, wait("p1-2")))
        agent._on_message(plan(2, "p2", "p1-2", wait("p2-1"), wait("p2-2")))      # after the cancelled rest
        agent._on_message(plan(3, "p3", "p2-2", wait("p3-1")))                    # after a plan not run
        agent._on_message(plan(4, "p4", None, {"id": "p4-1", "type": "observe", "object": "火星"}))
        agent._on_message(plan(5, "p5", "p4-1", wait("p5-1")))                    # after a look that saw none
        agent._on_message(plan(6, "p6", "p5-1", wait("p6-1")))                    # after a step done
        agent._on_message(link.Envelope("plan", {"type": "plan", "seq": 7, "plan": {
            "id": link.RESEND_PLAN, "afters": {"p7": "p1-1"}, "actions": [wait("p7-1")]}}))
        await run_until_final(agent, 9)
        return agent

    agent = asyncio.run(go())
    final = {m["action_id"]: m for m in agent.sent if m["type"] == "report" and m["status"] in link.FINAL_STATUSES}
    assert final["p1-1"]["status"] == "failed" and final["p1-2"]["status"] == "cancelled"
    for aid in ("p2-1", "p2-2", "p3-1", "p7-1"):
        assert final[aid]["status"] == "cancelled" and final[aid]["result"]["reason"] == link.REPLAN, aid
    assert not [m for m in agent.sent if m["type"] == "report" and m["status"] == "running"
                and m["action_id"] in ("p2-1", "p2-2", "p3-1", "p7-1")]       # none of them began
    assert final["p4-1"]["status"] == "failed"
    assert final["p5-1"]["status"] == "done" and final["p6-1"]["status"] == "done"
