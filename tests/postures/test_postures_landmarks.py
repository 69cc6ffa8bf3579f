"""The landmarks backend end to end on real photos (shared/data/hands-dataset test split):
MediaPipe Hands + the shipped keypoint classifier, orientation and handedness, the CLI."""
import io
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from interaction.postures import PostureError, detect, realdata

ROOT = Path(__file__).resolve().parents[2]
pytestmark = pytest.mark.skipif(not (realdata.data_root() / "hands-dataset").exists(),
                                reason="shared/data not present")


def _one_hand(label, n):
    ph = [p for p in realdata.hands_dataset("test") if len(p.objects) == 1 and p.objects[0].label == label]
    return ph[:n]


def _rgb(p):
    return np.asarray(Image.open(p.path).convert("RGB"))


def test_detects_real_hands_with_box_score_and_hand():
    from interaction.postures.train_landmarks import iou

    ok = 0
    photos = _one_hand("5-hand", 3) + _one_hand("0-hand", 3) + _one_hand("2-hand", 3)
    for p in photos:
        dets = detect(p.path.read_bytes(), backend="landmarks")
        assert all(0 <= d.score <= 1 and d.hand in ("left", "right") for d in dets)
        assert [d.score for d in dets] == sorted((d.score for d in dets), reverse=True)
        if dets and iou(dets[0].box, p.objects[0].box) >= 0.5 and dets[0].posture == p.objects[0].posture:
            ok += 1
    assert ok >= 8


def test_direction_is_the_operators_and_follows_the_finger():
    # A real forefinger-up photo turned a quarter clockwise points to the image's right, which is
    # the operator's left in a raw camera frame: 1Left; counterclockwise: 1Right.
    hits = {"orig": 0, "cw": 0, "ccw": 0}
    photos = _one_hand("1-hand", 6)
    for p in photos:
        im = _rgb(p)
        for name, a, want in (("orig", im, "1Up"), ("cw", np.rot90(im, -1), "1Left"), ("ccw", np.rot90(im, 1), "1Right")):
            d = detect(np.ascontiguousarray(a), backend="landmarks")
            hits[name] += bool(d) and d[0].posture == want
    assert all(v >= 5 for v in hits.values()), hits


def test_mirroring_swaps_the_hand_and_the_direction():
    swapped = 0
    for p in _one_hand("1-hand", 6):
        im = np.ascontiguousarray(np.rot90(_rgb(p), -1))
        a = detect(im, backend="landmarks")
        b = detect(np.ascontiguousarray(im[:, ::-1]), backend="landmarks")
        if a and b and a[0].posture == "1Left" and b[0].posture == "1Right" and a[0].hand != b[0].hand:
            swapped += 1
    assert swapped >= 5


def test_no_hand_gives_no_detection_and_bad_bytes_raise():
    blank = np.full((240, 320, 3), 128, np.uint8)
    assert detect(blank, backend="landmarks") == []
    with pytest.raises(PostureError):
        detect(b"\xff\xd8\xff\xe0garbage", backend="landmarks")
    with pytest.raises(PostureError):
        detect(blank, backend="nonsense")


def test_cli_detect_jsonl_keeps_order_and_reports_errors(tmp_path):
    photos = _one_hand("5-hand", 2)
    bad = tmp_path / "bad.jpg"
    bad.write_bytes(b"")
    paths = [str(photos[0].path), str(bad), str(photos[1].path)]
    r = subprocess.run([sys.executable, "-m", "interaction.postures", "detect", "--jsonl"], cwd=ROOT,
                       input="\n".join(paths) + "\n", capture_output=True, text=True, timeout=120,
                       env={"OMP_NUM_THREADS": "1", "PATH": "/usr/bin:/bin", "HOME": str(tmp_path),
                            "PYTHONPATH": str(ROOT)})
    assert r.returncode == 0, r.stderr[-2000:]
    lines = [json.loads(line) for line in r.stdout.splitlines()]
    assert [x["path"] for x in lines] == paths
    assert "error" in lines[1] and lines[1]["detections"] == []
    d = lines[0]["detections"][0]
    assert set(d) == {"posture", "score", "box", "hand"} and len(d["box"]) == 4
    # mediapipe's protobuf deprecation warning came once per image before it was filtered
    assert "GetPrototype" not in r.stderr, r.stderr[-2000:]


def test_hand_landmark_model_is_a_setting_full_by_default(monkeypatch):
    from interaction.postures.landmarks import LandmarkDetector, MediaPipeHands, landmark_complexity
    from interaction.postures.train_landmarks import iou

    monkeypatch.delenv("HEX_POSTURE_LANDMARKS_COMPLEXITY", raising=False)
    assert landmark_complexity() == 1
    monkeypatch.setenv("HEX_POSTURE_LANDMARKS_COMPLEXITY", "0")
    lite = MediaPipeHands()
    assert lite.model_complexity == 0
    found = {}
    for name, hands in (("lite", lite), ("full", MediaPipeHands(model_complexity=1))):
        det = LandmarkDetector(hands=hands)
        found[name] = sum(bool(d) and iou(d[0].box, p.objects[0].box) >= 0.5
                          for p in _one_hand("5-hand", 4) + _one_hand("1-hand", 4) for d in [det.detect(_rgb(p))])
    # either model boxes the annotated hands
    assert found["lite"] >= 7 and found["full"] >= 7, found
    monkeypatch.setenv("HEX_POSTURE_LANDMARKS_COMPLEXITY", "2")
    with pytest.raises(PostureError, match="0 \\(lite\\) or 1 \\(full\\)"):
        landmark_complexity()


def test_mediapipe_runs_on_the_cores_it_is_given_with_the_same_keypoints(monkeypatch):
    """``HEX_POSTURE_LANDMARKS_THREADS`` sets the threads of both MediaPipe networks (default:
    the usable cores, at most four; MediaPipe's own default is one). Both inference nodes of the
    graph take it, and the keypoints do not depend on it."""
    import os

    from interaction.postures.landmarks import MAX_DEFAULT_THREADS, MediaPipeHands, landmark_threads

    monkeypatch.delenv("HEX_POSTURE_LANDMARKS_THREADS", raising=False)
    assert landmark_threads() == max(1, min(MAX_DEFAULT_THREADS, len(os.sched_getaffinity(0))))
    monkeypatch.setenv("HEX_POSTURE_LANDMARKS_THREADS", "3")
    assert landmark_threads() == 3 and MediaPipeHands(model_complexity=0).threads == 3
    one, two = MediaPipeHands(threads=1), MediaPipeHands(threads=2)
    assert one.inference_nodes == two.inference_nodes == 2     # palm detector and hand landmarks
    hands = 0
    for p in _one_hand("5-hand", 3) + _one_hand("1-hand", 3):
        a, b = one.process(_rgb(p)), two.process(_rgb(p))
        assert [h.hand for h in a] == [h.hand for h in b]
        for x, y in zip(a, b):
            np.testing.assert_allclose(x.keypoints, y.keypoints, atol=1e-3)
        hands += len(a)
    assert hands >= 5
    for bad in ("0", "two", "-1", "100"):
        monkeypatch.setenv("HEX_POSTURE_LANDMARKS_THREADS", bad)
        with pytest.raises(PostureError, match="HEX_POSTURE_LANDMARKS_THREADS"):
            landmark_threads()
    with pytest.raises(PostureError, match="at least one thread"):
        MediaPipeHands(threads=0)


def test_a_hand_that_fills_the_frame_is_found_when_read_again_zoomed_out(monkeypatch):
    """MediaPipe's palm detector misses hands that fill the frame (close to the webcam; these
    sign-digit test photos are 100 x 100 close-ups). A frame with no hand found is read again
    with a border of repeated edge pixels, and the keypoints come back in the frame's own
    coordinates: the same photos give their postures, inside the frame."""
    from interaction.postures.landmarks import LandmarkDetector, MediaPipeHands, landmark_zoom_out, zoomed_out

    want = {"IMG_1250.JPG": "1Up", "IMG_1251.JPG": "Victory", "IMG_1306.JPG": "Four", "IMG_4149.JPG": "Pinch"}
    photos = [p for p in realdata.sign_digits("test") if p.path.name in want]
    assert len(photos) == len(want)
    once, zoomed = MediaPipeHands(zoom_out=0), MediaPipeHands(zoom_out=0.5)
    det = LandmarkDetector(hands=zoomed)
    for p in photos:
        rgb = _rgb(p)
        assert once.process(rgb) == []
        d = det.detect(rgb)
        assert d and d[0].posture == want[p.path.name], (p.path.name, d)
        x0, y0, x1, y1 = d[0].box
        assert 0 <= x0 < x1 <= rgb.shape[1] and 0 <= y0 < y1 <= rgb.shape[0]
        assert max(x1 - x0, y1 - y0) > 0.5 * max(rgb.shape[:2])   # the close-up hand, not a speck
    # the border and scale the keypoints are mapped back by; a large frame's padded copy stays bounded
    img, pad, scale = zoomed_out(np.zeros((100, 100, 3), np.uint8), 0.5)
    assert img.shape == (200, 200, 3) and (pad, scale) == (50.0, 1.0)
    img, pad, scale = zoomed_out(np.zeros((960, 1280, 3), np.uint8), 0.5)
    assert max(img.shape) == 1280 and scale == 0.5 and pad == 640.0
    monkeypatch.delenv("HEX_POSTURE_LANDMARKS_ZOOM_OUT", raising=False)
    assert landmark_zoom_out() == 0.5
    monkeypatch.setenv("HEX_POSTURE_LANDMARKS_ZOOM_OUT", "0")
    assert MediaPipeHands(model_complexity=0).zoom_out == 0.0
    for bad in ("-0.1", "3", "wide", "nan"):
        monkeypatch.setenv("HEX_POSTURE_LANDMARKS_ZOOM_OUT", bad)
        with pytest.raises(PostureError, match="HEX_POSTURE_LANDMARKS_ZOOM_OUT"):
            landmark_zoom_out()


def _pointing(deg, length=1.0):
    """21 wrist-relative keypoints whose forefinger (5 -> 8) and palm (0 -> 9) point ``deg``
    degrees from image up towards image right."""
    r = np.radians(deg)
    u = np.array([np.sin(r), -np.cos(r)])
    kp = np.zeros((21, 2))
    kp[5], kp[9], kp[8] = 0.4 * u, 0.4 * u, (0.4 + length) * u
    return kp


def test_hand_keypoint_rows_are_read_by_the_way_the_hand_points():
    from interaction.postures.train_landmarks import DIAGONAL_TOLERANCE, hand_keypoint_targets

    # raw frame: image right is the operator's left
    assert hand_keypoint_targets("1Up", _pointing(0)) == ("1Up",)
    assert hand_keypoint_targets("1Up", _pointing(90)) == ("1Left",)
    assert hand_keypoint_targets("1Up", _pointing(-90)) == ("1Right",)
    assert hand_keypoint_targets("1Up", _pointing(180)) == (None,)
    assert hand_keypoint_targets("open", _pointing(0)) == ("Stop", "BackUp", "Spread")
    assert hand_keypoint_targets("open", _pointing(90)) == ("PalmLeft", "Spread")
    assert hand_keypoint_targets("open", _pointing(-90)) == ("PalmRight", "Spread")
    assert hand_keypoint_targets("open", _pointing(180)) == ("BackDown", "Spread", None)
    assert hand_keypoint_targets("Fist", _pointing(30)) == ("Fist",)
    # a diagonal hand: one sector to learn, either neighbour right when evaluated
    assert hand_keypoint_targets("1Up", _pointing(50)) == ("1Left",)
    assert hand_keypoint_targets("1Up", _pointing(50), DIAGONAL_TOLERANCE) == ("1Left", "1Up")
    assert hand_keypoint_targets("1Up", _pointing(130), DIAGONAL_TOLERANCE) == ("1Left", None)
    assert hand_keypoint_targets("1Up", _pointing(75), DIAGONAL_TOLERANCE) == ("1Left",)


def test_hand_keypoints_test_rows_are_each_labels_last_fifth_and_never_trained_on():
    kp_all, lab_all = realdata.hand_keypoints()
    kp_tr, lab_tr = realdata.hand_keypoints("train")
    kp_te, lab_te = realdata.hand_keypoints("test")
    assert len(kp_tr) + len(kp_te) == len(kp_all) == len(lab_all)
    for lab in ("open", "Fist", "1Up"):
        rows = [i for i, v in enumerate(lab_all) if v == lab]
        n_test = sum(v == lab for v in lab_te)
        assert abs(n_test - 0.2 * len(rows)) <= 1
        # the test rows are the label's last ones, in file order
        assert np.array_equal(kp_te[[i for i, v in enumerate(lab_te) if v == lab]], kp_all[rows[-n_test:]])
    train_rows = {k.tobytes() for k in kp_tr}
    assert not any(k.tobytes() in train_rows for k in kp_te)


def test_shipped_classifier_on_held_out_real_keypoint_rows():
    # shared/data/hand-keypoints: another person's webcam, MediaPipe keypoints, no hand recorded
    from interaction.postures import evaluate
    from interaction.postures.keypoints import KeypointClassifier

    res = evaluate.eval_hand_keypoints(KeypointClassifier.load(), log=lambda *a: None)
    assert res["all"] >= 0.88
    assert res["Fist"] >= 0.9 and res["Pointer up"] >= 0.95 and res["Open up"] >= 0.8
    assert res["Pointer down"] >= 0.8      # a forefinger pointing down is no posture, not a Fist
