"""Capture flow: labelled frames saved in the dataset layout that train reads."""
import io
import json

import numpy as np
import pytest
from PIL import Image

from interaction.postures import PostureError
from interaction.postures.capture import read_dataset, save_labelled_frame


def _jpeg(w=64, h=48, fmt="JPEG"):
    b = io.BytesIO()
    Image.fromarray(np.random.default_rng(0).integers(0, 255, (h, w, 3), dtype=np.uint8)).save(b, fmt)
    return b.getvalue()


def test_save_and_read_back(tmp_path):
    p1 = save_labelled_frame(tmp_path, "1Left", _jpeg(), hand="right")
    p2 = save_labelled_frame(tmp_path, "Stop", _jpeg(fmt="PNG"))
    assert p1.parent.name == "1Left" and p1.exists() and p1.read_bytes()[:3] == b"\xff\xd8\xff"
    assert p2.read_bytes()[:3] == b"\xff\xd8\xff"          # PNG re-encoded as JPEG
    items = list(read_dataset(tmp_path))
    assert [(i["posture"], i["hand"]) for i in items] == [("1Left", "right"), ("Stop", None)]
    lines = [json.loads(x) for x in (tmp_path / "index.jsonl").read_text().splitlines()]
    assert lines[0]["file"] == f"1Left/{p1.name}"


def test_bad_captures_are_refused(tmp_path):
    with pytest.raises(PostureError):
        save_labelled_frame(tmp_path, "Wave", _jpeg())
    with pytest.raises(PostureError):
        save_labelled_frame(tmp_path, "Stop", _jpeg(), hand="both")
    with pytest.raises(PostureError):
        save_labelled_frame(tmp_path, "Stop", b"\xff\xd8\xff\xe0 truncated")
    assert not (tmp_path / "Stop").exists()
    with pytest.raises(PostureError):
        list(read_dataset(tmp_path / "nothing"))


def test_captures_become_training_samples(tmp_path):
    from interaction.postures import realdata
    from interaction.postures.keypoints import CLASSES
    from interaction.postures.train_landmarks import capture_samples

    if not (realdata.data_root() / "hands-dataset").exists():
        pytest.skip("shared/data not present")
    photo = next(p for p in realdata.hands_dataset("test") if len(p.objects) == 1 and p.objects[0].label == "5-hand")
    save_labelled_frame(tmp_path, "Spread", photo.path.read_bytes(), hand=None)
    save_labelled_frame(tmp_path, "Stop", _jpeg())          # no hand in it: skipped
    # a close-up (the hand fills the frame): found on the zoomed-out reading, as detect() finds it
    close = next(p for p in realdata.sign_digits("test") if p.path.name == "IMG_1251.JPG")
    save_labelled_frame(tmp_path, "Victory", close.path.read_bytes(), hand="right")
    said = []
    x, y = capture_samples(tmp_path, said.append)
    assert x.shape[0] == 2 and sorted(CLASSES[int(v)] for v in y) == ["Spread", "Victory"]
    assert said == [f"  captures {tmp_path}: 1 frame(s) with no hand found, left out"]
