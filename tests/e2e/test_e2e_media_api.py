"""Audio and images over the REST API: real recognisers behind /api/speech and /api/postures."""
from pathlib import Path

import numpy as np
import pytest

from interaction.speech import encode_wav

pytestmark = pytest.mark.e2e

FIXTURES = Path(__file__).resolve().parents[1] / "speech" / "fixtures"


def test_spoken_command_becomes_a_plan_for_the_robot(robot):
    audio = (FIXTURES / "zh_00.wav").read_bytes()           # 向前快速走五米, neural Mandarin voice
    status, body = robot.request("POST", "/api/speech?robot=sim-1", raw=audio,
                                 headers={"Content-Type": "audio/wav"}, timeout=180)
    assert status == 201, body
    tr = body["transcripts"][0]
    assert tr["raw"] and tr["text"]
    rec = body["interactions"][0]
    assert rec["command"]["actions"][0]["verb"] == "Move"
    assert rec["command"]["actions"][0]["distance"] == {"m": 5}
    assert rec["plan"]["actions"][0]["type"] == "walk"
    robot.request("POST", "/api/robots/sim-1/stop")


@pytest.mark.parametrize("raw,ctype", [(b"", "audio/wav"), (b"RIFF\x00\x00garbage" * 10, "audio/wav"),
                                       (b"\x89PNG not audio at all", "application/octet-stream")])
def test_bad_audio_is_a_clear_400(host, raw, ctype):
    status, body = host.request("POST", "/api/speech?robot=sim-1", raw=raw, headers={"Content-Type": ctype})
    assert status in (400, 415, 422), body
    assert body["error"]
    assert host.request("GET", "/api/health", auth=False)[0] == 200


def test_silence_gives_no_transcript_and_no_command(host):
    silence = encode_wav(np.zeros(16000 * 2, dtype=np.float32))
    status, body = host.request("POST", "/api/speech?robot=sim-1", raw=silence,
                                headers={"Content-Type": "audio/wav"}, timeout=120)
    assert status in (200, 422), body
    if status == 200:
        assert body["transcripts"] == [] and body["interactions"] == []


def test_speech_needs_a_known_robot(host):
    status, body = host.request("POST", "/api/speech?robot=ghost", raw=b"x")
    assert status == 404


def test_posture_photo_is_recognised(host):
    from interaction.postures.realdata import sign_digits

    photo = next(p for p in sign_digits("test") if p.objects[0].posture == "Spread")
    status, body = host.request("POST", "/api/postures", raw=photo.path.read_bytes(),
                                headers={"Content-Type": "image/jpeg"})
    assert status == 200, body
    assert body["detections"] and body["detections"][0]["posture"] == "Spread"
    d = body["detections"][0]
    assert len(d["box"]) == 4 and 0 <= d["score"] <= 1 and d["hand"] in ("left", "right")


@pytest.mark.parametrize("raw", [b"", b"\xff\xd8\xff\xe0 truncated jpeg", b"not an image"])
def test_bad_images_are_a_clear_400(host, raw):
    status, body = host.request("POST", "/api/postures", raw=raw, headers={"Content-Type": "image/jpeg"})
    assert status == 400, body
    assert body["error"]
