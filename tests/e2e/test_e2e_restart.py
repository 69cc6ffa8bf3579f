"""What the host keeps for later survives its restart: the rest of an order on a condition, and what
a later 它, 再转一点 or 刚才的位置 refers back to. Embedded defaults (SQLite, in-process cache and
channel layer), where a restart empties everything but the database."""
import os
import time

import pytest
from hostproc import Host, free_port, manage

pytestmark = pytest.mark.e2e


@pytest.fixture()
def lone_host(tmp_path):
    h = Host(var=tmp_path, port=free_port(), env=dict(os.environ))
    h.start()
    yield h
    h.stop()


def restart(h: Host):
    for proc in h.servers:
        proc.terminate()
        proc.wait(timeout=30)
    h.servers.clear()
    h.proc = h.serve(h.port)


def post(h, text, robot="sim-1"):
    status, rec = h.request("POST", "/api/commands", {"text": text, "robot": robot})
    assert status == 201, rec
    return rec


def followup(h, iid, timeout=90):
    """The record of what was sent or refused after check ``iid``, once there is one."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        _, rec = h.request("GET", f"/api/commands/{iid}")
        if rec["condition"]["followup"] is not None:
            return h.request("GET", f"/api/commands/{rec['condition']['followup']}")[1]
        time.sleep(0.2)
    raise AssertionError(f"no followup of {iid}: {rec}\n{h.agent_log()}")


def test_a_restarted_host_forgets_nothing_said_for_later(lone_host):
    """With the robots offline: 如果发现爆炸物就后退一米,否则左转30度 is queued for sim-1, 看看可疑包裹
    and 左转30度 for mem-1; the host restarts; for mem-1, 把它拿起来 still takes the 可疑包裹 and
    再转一点 still turns left; sim-1 connects, its look finds no 爆炸物 in the flat world, and the
    否则 turn is sent and done."""
    h = lone_host
    manage(h.env, "add_robot", "mem-1")
    check = post(h, "如果发现爆炸物就后退一米,否则左转30度")
    assert check["status"] == "queued" and [a["type"] for a in check["plan"]["actions"]] == ["observe"]
    assert check["condition"] == {"thing": "爆炸物", "then": "后退一米", "absent": False,
                                  "otherwise": "左转30度", "followup": None}
    assert post(h, "看看可疑包裹", "mem-1")["status"] == "queued"
    assert post(h, "左转30度", "mem-1")["status"] == "queued"
    restart(h)

    take = post(h, "把它拿起来", "mem-1")
    assert [(a["verb"], (a["object"] or {}).get("name")) for a in take["command"]["actions"]] == \
        [("PickUp", "可疑包裹")], take
    more = post(h, "再转一点", "mem-1")
    assert more["status"] == "queued" and more["command"]["actions"][0]["direction"] == "left", more

    h.start_agent("sim-1", "--camera-hz", "0", "--world", "flat")
    assert h.wait_status(check["id"])["status"] == "failed"
    then = followup(h, check["id"])
    assert [(a["verb"], a["direction"]) for a in then["command"]["actions"]] == [("Turn", "left")], then
    assert h.wait_status(then["id"])["status"] == "done"


def test_a_check_that_ended_while_the_host_was_away_is_followed_on_the_next_hello(lone_host):
    """The host stopped after the robot reported the look but before it sent what follows: the next
    hello sends it; had the check ended over ten minutes before, it is refused, saying so."""
    h = lone_host
    h.start_agent("sim-1", "--camera-hz", "0", "--world", "flat")
    check = post(h, "如果发现爆炸物就后退一米,否则左转30度")
    first = followup(h, check["id"])
    assert first["command"]["actions"][0]["verb"] == "Turn"
    h.wait_status(first["id"])
    h.stop_agents()

    rewind = ("from hexweb.models import Interaction; "
              f"Interaction.objects.filter(pk={check['id']}).update(then_taken=False, followup=None)")
    manage(h.env, "shell", "-c", rewind)       # as though the host had stopped before taking it
    h.start_agent("sim-1", "--camera-hz", "0", "--world", "flat")
    again = followup(h, check["id"])
    assert again["id"] > first["id"] and again["command"]["actions"][0]["verb"] == "Turn", again
    h.wait_status(again["id"])
    h.stop_agents()

    manage(h.env, "shell", "-c", rewind.replace(
        "followup=None)", "followup=None, updated=timezone.now() - timedelta(minutes=20))").replace(
        "from hexweb.models import Interaction; ",
        "from datetime import timedelta; from django.utils import timezone; from hexweb.models import Interaction; "))
    h.start_agent("sim-1", "--camera-hz", "0", "--world", "flat")
    stale = followup(h, check["id"])
    assert stale["status"] == "rejected" and "已结束20分钟" in stale["reason"], stale
    assert stale["plan"] is None
