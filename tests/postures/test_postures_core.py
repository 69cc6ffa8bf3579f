"""Posture vocabulary, Command map, StableFilter, follow mode and frame decoding."""
import io
import json

import numpy as np
import pytest
from PIL import Image

from interaction.command import Command
from interaction.postures import (INTENTIONS, POSTURES, PostureDetection, PostureError, StableFilter,
                                  follow_target, posture_command)
from interaction.postures import vocab
from interaction.postures.image import decode_frame


def test_vocabulary_is_the_25_postures_of_the_spec():
    assert len(POSTURES) == 25
    assert POSTURES[0] == "1Up" and POSTURES[-1] == "ThumbDown"
    assert vocab.mirror("1Left") == "1Right" and vocab.mirror("LDownRight") == "LDownLeft"
    assert vocab.mirror("Stop") == "Stop"
    assert all(vocab.mirror(vocab.mirror(p)) == p for p in POSTURES)


def test_commands_follow_the_semantic_map():
    c = posture_command("1Left")
    assert isinstance(c, Command)
    a = c.actions[0]
    assert (a.verb, a.direction) == ("Turn", "left")
    assert c.to_brackets() == "[['Turn',[[['towards','pre'],['left','dir']]],0,0]]"
    assert posture_command("PalmRight").actions[0].direction == "right"
    assert posture_command("Stop").actions[0].verb == "Stop"
    assert (posture_command("LUpLeft").actions[0].verb, posture_command("LUpLeft").actions[0].use) == ("PutUp", "left_limb")
    assert posture_command("LDownRight").actions[0].use == "right_limb"
    assert posture_command("TwoTogether").actions[0].verb == "Cut"
    assert posture_command("Shaka").actions[0].verb == "TakeBack"
    assert posture_command("Three").actions[0].verb == "MoveBack"
    assert posture_command("BackDown").actions[0].to_json()["use"] == "body"
    for p in POSTURES:
        cmd = posture_command(p)
        assert (cmd is None) == (p in INTENTIONS)
        if cmd is not None:
            assert cmd.executable and cmd.to_json()["actions"][0]["verb"]


def test_intentions_are_dialogue_acts():
    assert INTENTIONS == {"OK": "confirm", "ThumbUp": "acknowledge", "Pinch": "ask_again", "Rock": "repeat",
                          "Four": "switch_mode", "ThumbDown": "cancel"}
    with pytest.raises(PostureError):
        posture_command("Wave")


def test_detection_json_round_trip():
    d = PostureDetection("1Left", 0.91234, [1, 2.5, 30, 40], "right")
    j = d.to_json()
    assert j == {"posture": "1Left", "score": 0.9123, "box": [1.0, 2.5, 30.0, 40.0], "hand": "right"}
    assert PostureDetection.from_json(json.loads(json.dumps(j))).posture == "1Left"


def _det(p, s=0.9):
    return [PostureDetection(p, s, [0, 0, 10, 10], "right")]


def test_stable_filter_needs_k_frames_and_fires_once():
    f = StableFilter(k=3)
    out = [f.update(_det("Stop"), t * 0.1) for t in range(6)]
    assert [o is not None for o in out] == [False, False, True, False, False, False]
    assert out[2].posture == "Stop"


def test_stable_filter_ignores_a_hand_passing_through_shapes():
    f = StableFilter(k=3)
    seq = ["Fist", "1Up", "Victory", "Three", "Four", "Spread", "Fist", "1Up"]
    assert all(f.update(_det(p), i * 0.05) is None for i, p in enumerate(seq))
    # low scores and empty frames break the run
    f = StableFilter(k=2, min_score=0.5)
    assert f.update(_det("Stop", 0.9), 0.0) is None
    assert f.update(_det("Stop", 0.2), 0.1) is None
    assert f.update(_det("Stop", 0.9), 0.2) is None
    assert f.update(_det("Stop", 0.9), 0.3).posture == "Stop"
    # a released posture can fire again; a stalled stream does not count as held
    assert f.update([], 0.4) is None
    assert f.update(_det("Stop"), 0.5) is None and f.update(_det("Stop"), 0.6) is not None
    g = StableFilter(k=2, max_gap_s=0.5)
    assert g.update(_det("Fist"), 0.0) is None and g.update(_det("Fist"), 5.0) is None
    assert g.update(_det("Fist"), 5.1) is not None


def test_follow_target_maps_image_to_body_frame():
    w, h = 640, 480
    centre = follow_target([300, 220, 340, 260], w, h)
    assert set(centre) == {"x", "y", "z"}
    # raw frame: image right = operator's left = robot's left (+y)
    right = follow_target([560, 220, 600, 260], w, h)
    left = follow_target([40, 220, 80, 260], w, h)
    assert right["y"] > centre["y"] > left["y"]
    assert follow_target([560, 220, 600, 260], w, h, mirrored=True)["y"] < centre["y"]
    high = follow_target([300, 20, 340, 60], w, h)
    assert high["z"] > centre["z"]
    near = follow_target([220, 140, 420, 340], w, h)
    assert near["x"] > centre["x"]
    cfg = vocab.follow_config()
    far_out = follow_target([-5000, -5000, -4990, -4990], w, h)
    assert cfg["lateral_m"][0] <= far_out["y"] <= cfg["lateral_m"][1]
    with pytest.raises(PostureError):
        follow_target([0, 0, 1, 1], 0, 480)


def _encode(rgb, fmt="JPEG"):
    b = io.BytesIO()
    Image.fromarray(rgb).save(b, fmt)
    return b.getvalue()


def test_decode_rejects_bad_input_clearly():
    rgb = np.zeros((60, 80, 3), np.uint8)
    jpeg = _encode(rgb)
    cases = [b"", b"not an image at all", jpeg[: len(jpeg) // 2], jpeg[:20], _encode(np.zeros((1, 1, 3), np.uint8), "PNG"),
             b"\x89PNG\r\n\x1a\n" + b"\x00" * 50, "a string", np.zeros((10, 10), np.uint8),
             np.zeros((40, 40, 3), np.float32)]
    for c in cases:
        with pytest.raises(PostureError):
            decode_frame(c)
    # the reason is the sender's to read: no Python object's address in it (PIL names its BytesIO)
    with pytest.raises(PostureError, match=r"^not a decodable image \(JPEG, PNG, WEBP or BMP\): [^<>]+$"):
        decode_frame(b"not an image at all")


def test_decode_downscales_huge_jpeg_with_bounded_memory():
    import tracemalloc

    big = np.zeros((10000, 10000, 3), np.uint8)
    big[::50] = 255
    data = _encode(big)
    del big
    tracemalloc.start()
    f = decode_frame(data)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    assert max(f.rgb.shape[:2]) <= 1280 and f.size == (10000, 10000)
    assert abs(f.scale * f.rgb.shape[1] - 10000) < 20
    assert peak < 60 * 1024 * 1024


def test_decode_refuses_huge_png():
    # a PNG header claiming 10000 x 10000 (no pixel data needed to be refused)
    import struct
    import zlib

    ihdr = struct.pack(">IIBBBBB", 10000, 10000, 8, 2, 0, 0, 0)
    def chunk_bytes(kind, data):
        c = kind + data
        return struct.pack(">I", len(data)) + c + struct.pack(">I", zlib.crc32(c))

    png = (b"\x89PNG\r\n\x1a\n" + chunk_bytes(b"IHDR", ihdr)
           + chunk_bytes(b"IDAT", zlib.compress(b"\x00" * 100)) + chunk_bytes(b"IEND", b""))
    with pytest.raises(PostureError, match="too large|corrupt|truncated"):
        decode_frame(png)
