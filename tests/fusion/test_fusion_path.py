"""The whole path without the web host: camera frames and text → fused Command → Plan → robot.

Frames are real photos (JPEG bytes, as the console sends them) through the real
detector; the text goes through the real parser; the dispatched Command is
planned by ``planning.tasks`` and executed by the MuJoCo robot, on the flat
world so that a walk of a metre meets no wall whatever the start. The web host
wraps exactly these calls (hexweb/session.py); its own end-to-end test drives
them over the WebSocket.
"""
import io
import math

import pytest
from PIL import Image

from interaction.fusion import InteractionSession, Mode
from interaction.fusion.evaluation import real_photos
from interaction.postures import detect
from interaction.postures.realdata import sign_digits
from planning.tasks import plan
from robotsim import Robot


def jpeg(rgb) -> bytes:
    buf = io.BytesIO()
    Image.fromarray(rgb).save(buf, format="JPEG", quality=85)
    return buf.getvalue()


@pytest.fixture(scope="module")
def pointing_left():
    return [jpeg(c.rgb) for c in real_photos("1Left")[:5]]


@pytest.fixture(scope="module")
def ok_frames():
    return [p.path.read_bytes() for p in sign_digits("test") if p.objects[0].posture == "OK"][:5]


class Clock:
    now = 0.0

    def __call__(self):
        return self.now


def show(session, clock, frames, t0, fps=10.0):
    """Feed frames as a camera would, one every 1/fps seconds from t0; returns the events."""
    events = []
    for i, frame in enumerate(frames):
        clock.now = t0 + i / fps
        events += session.on_frame(detect(frame), clock.now)
    return events


def run_plan(robot, command):
    p = plan(command.to_json(), robot.telemetry()).to_json()
    return p, [robot.execute(a) for a in p["actions"]]


def test_pointing_and_go_there_moves_the_robot_left(pointing_left):
    clock = Clock()
    session = InteractionSession(Mode.COMBINED, clock=clock)
    assert show(session, clock, pointing_left, t0=10.0) == []          # a pointing alone sends nothing
    clock.now = 11.0
    events = session.on_text("去那边", t0=10.5, t1=11.0)
    assert [e.kind for e in events] == ["dispatch"]
    command = events[0].command
    assert command.actions[0].verb == "Move" and command.actions[0].direction == "left"
    assert events[0].parsed.needs == ["direction"] and events[0].posture == "1Left"

    robot = Robot("flat", render=False, realtime_factor=0)
    start = robot.telemetry()["pose"]
    p, results = run_plan(robot, command)
    assert p["actions"][0]["type"] == "walk" and p["actions"][0]["heading_deg"] == 90
    assert all(r["status"] == "done" for r in results)
    end = robot.telemetry()["pose"]
    # Heading 90° is the robot's left: +y in the map while it faces +x.
    bearing = math.radians(start["yaw"] + 90)
    along = (end["x"] - start["x"]) * math.cos(bearing) + (end["y"] - start["y"]) * math.sin(bearing)
    assert along > 0.5


def test_cut_that_wire_is_fused_then_confirmed_by_an_ok_frame(pointing_left, ok_frames):
    clock = Clock()
    session = InteractionSession(Mode.COMBINED, clock=clock)
    clock.now = 5.0
    asked = session.on_text("剪断那边的电线", t0=4.0, t1=5.0)
    assert [e.kind for e in asked] == ["ask"] and asked[0].awaiting == ["object.dir"]
    answered = show(session, clock, pointing_left, t0=6.0)
    assert [e.kind for e in answered] == ["confirm_request"]
    assert answered[0].text == "确认剪断电线？"
    assert answered[0].command.actions[0].object.dir == "left"
    done = show(session, clock, ok_frames, t0=8.0)
    assert [e.kind for e in done] == ["dispatch"]
    assert done[0].command.to_json() == answered[0].command.to_json() and done[0].command.needs == []
    assert session.last_command.actions[0].verb == "Cut"


def test_posture_mode_drives_the_robot_from_frames_alone(pointing_left):
    clock = Clock()
    session = InteractionSession(Mode.POSTURE, clock=clock)
    events = show(session, clock, pointing_left, t0=1.0)
    assert [e.kind for e in events] == ["dispatch"] and events[0].source == "posture"
    turn = events[0].command.actions[0]
    assert (turn.verb, turn.direction) == ("Turn", "left")
    robot = Robot("flat", render=False, realtime_factor=0)
    yaw0 = robot.telemetry()["pose"]["yaw"]
    _, results = run_plan(robot, events[0].command)
    assert all(r["status"] == "done" for r in results)
    turned = (robot.telemetry()["pose"]["yaw"] - yaw0 + 180) % 360 - 180
    assert turned > 10                     # counter-clockwise: to the left
