"""The kinematic hand model, the keypoint classifier on its samples, and the image generator."""
import json

import numpy as np
import pytest

from interaction.postures import handmodel, keypoints, synth, vocab
from interaction.postures.keypoints import KeypointClassifier


def test_hand_model_keypoints_are_anatomical():
    rng = np.random.default_rng(0)
    pose = handmodel.pose_hand("Spread", rng, jitter=0)
    pts = pose.local
    assert pts.shape == (21, 3)
    # straight fingers: tips far from the wrist; a fist: tips curled back near the palm
    fist = handmodel.pose_hand("Fist", rng, jitter=0).local
    assert np.linalg.norm(pts[12]) > 17 and np.linalg.norm(fist[12]) < 12
    # OK and Pinch: thumb tip meets the forefinger tip / the tips' centre
    ok = handmodel.pose_hand("OK", rng, jitter=0).local
    assert np.linalg.norm(ok[4] - ok[8]) < 1.5
    r = pose.rotation
    assert np.allclose(r.T @ r, np.eye(3), atol=1e-9) and np.isclose(np.linalg.det(r), 1)


def test_directions_are_the_operators_in_a_raw_frame():
    rng = np.random.default_rng(1)
    for hand in ("left", "right"):
        for posture, sign in (("1Left", 1), ("1Right", -1), ("PalmLeft", 1), ("PalmRight", -1)):
            kp = handmodel.sample_keypoints(posture, hand, rng, noise=0)
            v = kp[12 if posture.startswith("Palm") else 8] - kp[0]
            # operator's left is the image's right (+x) when the camera faces the operator
            assert np.sign(v[0]) == sign, (posture, hand)
        kp = handmodel.sample_keypoints("1Up", hand, rng, noise=0)
        assert kp[8, 1] < kp[0, 1]
    # palm forward, fingers up: a right hand's thumb is on the image's right, a left hand's on its left
    for hand, sign in (("right", 1), ("left", -1)):
        kp = handmodel.sample_keypoints("Stop", hand, np.random.default_rng(3), noise=0)
        assert np.sign(kp[4, 0] - kp[20, 0]) == sign


def test_view_widens_only_the_out_of_plane_turn():
    # view=1 is the default draw, so the renders and the default keypoint draws are unchanged
    a = handmodel.sample_keypoints("Stop", "right", np.random.default_rng(4))
    b = handmodel.sample_keypoints("Stop", "right", np.random.default_rng(4), view=1.0)
    assert np.array_equal(a, b)

    def palm_turn(view):
        rng = np.random.default_rng(8)
        poses = [handmodel.pose_hand("Stop", rng, view=view) for _ in range(300)]
        # the palm's normal (the hand's local z) against the camera axis, and the fingers' in-plane angle
        off = [np.degrees(np.arccos(abs(p.rotation[2, 2]))) for p in poses]
        inplane = [np.degrees(np.arctan2(p.rotation[0, 1], -p.rotation[1, 1])) for p in poses]
        return np.percentile(off, 95), np.std(inplane)

    off1, in1 = palm_turn(1.0)
    off2, in2 = palm_turn(2.0)
    assert off2 > 1.5 * off1
    assert abs(in2 - in1) < 0.35 * in1


def test_shipped_classifier_on_hands_turned_out_of_the_image_plane():
    # the wide draws the classifier learned from (train_landmarks.WIDE_VIEW), from the val stream
    from interaction.postures.train_landmarks import WIDE_VIEW, synthetic_keypoints

    clf = KeypointClassifier.load()
    x, y, _, _ = synthetic_keypoints("val", 12, seed=0, view=WIDE_VIEW)
    assert np.mean(clf.proba(x).argmax(1) == y) >= 0.97


def test_shipped_classifier_on_synthetic_keypoints_and_orientation():
    clf = KeypointClassifier.load()
    rng = np.random.default_rng(123)
    correct = 0
    n = 0
    for p in vocab.POSTURES:
        for hand in ("left", "right"):
            for _ in range(4):
                kp = handmodel.sample_keypoints(p, hand, rng)
                name, score, _ = clf.predict_canonical(kp, hand)
                correct += name == p
                n += 1
    assert correct / n >= 0.97
    # the same forefinger shape turned a quarter: 1Up -> 1Left / 1Right
    kp = handmodel.sample_keypoints("1Up", "right", np.random.default_rng(5), noise=0)
    c = kp[0]
    rot = lambda k, a: (k - c) @ np.array([[np.cos(a), np.sin(a)], [-np.sin(a), np.cos(a)]]) + c  # noqa: E731
    names = {clf.predict_canonical(rot(kp, a), "right")[0] for a in (np.pi / 2, -np.pi / 2)}
    assert names == {"1Left", "1Right"}


def test_features_keep_orientation_and_mirror_hands():
    kp = handmodel.sample_keypoints("1Left", "right", np.random.default_rng(2), noise=0)
    mirrored = kp.copy()
    mirrored[:, 0] = -mirrored[:, 0]
    assert np.allclose(keypoints.features(kp, "right"), keypoints.features(mirrored, "left"))
    assert not np.allclose(keypoints.features(kp, "right"), keypoints.features(kp, "left"))


def test_generator_writes_images_boxes_labels_and_keypoints(tmp_path):
    counts = synth.generate(tmp_path, per_cell=5, seed=3, width=160, height=120, keypoint_samples=3, log=lambda *_: None)
    # 25 postures x 3 scenes x 2 hands x 5 = 750, split 3/1/1 per cell like the paper's 30/10/10
    assert counts == {"train": 450, "val": 150, "test": 150}
    rows = [json.loads(x) for x in (tmp_path / "test.jsonl").read_text().splitlines()]
    assert {r["scene"] for r in rows} == set(synth.SCENES)
    assert {o["posture"] for r in rows for o in r["objects"]} == set(vocab.POSTURES)
    assert {o["hand"] for r in rows for o in r["objects"]} == {"left", "right"}
    from PIL import Image

    for r in rows[:20]:
        im = Image.open(tmp_path / r["file"])
        assert im.size == (160, 120)
        x0, y0, x1, y1 = r["objects"][0]["box"]
        assert 0 <= x0 < x1 <= 160 and 0 <= y0 < y1 <= 120
    # each hand's 21 joints in image px: the box is drawn through them, so they lie inside it
    for r in rows:
        o = r["objects"][0]
        kp, (x0, y0, x1, y1) = np.array(o["keypoints"]), o["box"]
        assert kp.shape == (21, 2)
        assert np.all((kp[:, 0] >= x0 - 1) & (kp[:, 0] <= x1 + 1) & (kp[:, 1] >= y0 - 1) & (kp[:, 1] <= y1 + 1))
    z = np.load(tmp_path / "keypoints.npz")
    assert z["train_keypoints"].shape == (25 * 2 * 3, 21, 2)
    assert set(z["train_labels"]) == set(vocab.POSTURES)


def test_generator_is_reproducible_from_the_seed():
    a = synth.render_sample("ILY", "lab", "left", np.random.default_rng([7, 1]))
    joints = []
    b = synth.render_sample("ILY", "lab", "left", np.random.default_rng([7, 1]), joints=joints)
    assert np.array_equal(a[0], b[0]) and a[1] == b[1]    # asking for the joints draws nothing more
    assert len(joints) == 21


def test_defining_fingers_name_what_tells_a_posture_from_its_neighbours():
    assert handmodel.defining_fingers("ILY") == [0, 1, 4]         # thumb, forefinger, pinkie
    assert handmodel.defining_fingers("Four") == [1, 2, 3, 4]
    assert handmodel.defining_fingers("Victory") == [1, 2]
    assert handmodel.defining_fingers("Fist") == []
    # four held together read as one flat hand: none of them is required alone
    assert handmodel.defining_fingers("Stop") == [] and handmodel.defining_fingers("PalmLeft") == []
    # two held together must both show, or the hand is a 1Up
    assert handmodel.defining_fingers("TwoTogether") == [1, 2]


def test_renders_show_the_fingers_that_define_the_posture():
    """Over many draws some put a defining finger out of sight (ILY's pinkie behind the palm,
    a Four's pinkie behind the ring finger); the generator keeps none of those."""
    hidden, kept = 0, []
    for posture, hand in (("ILY", "left"), ("Four", "right"), ("Shaka", "right"), ("TwoTogether", "left")):
        need = handmodel.defining_fingers(posture if hand == "right" else vocab.mirror(posture))
        for n in range(40):
            info = {}
            synth.render_sample(posture, "lab", hand, np.random.default_rng([11, n]), min_visible=None, info=info)
            hidden += min(info["visibility"][i] for i in need) < synth.MIN_VISIBLE
            info = {}
            synth.render_sample(posture, "lab", hand, np.random.default_rng([11, n]), info=info)
            kept.append(min(info["visibility"][i] for i in need))
    assert hidden > 0
    assert min(kept) >= synth.MIN_VISIBLE
    # a hand drawn in the open shows its straight fingers almost whole
    assert np.median(kept) > 0.9


def test_a_set_target_is_learned_as_one_of_its_classes():
    # cluster a: class Stop; cluster b: "Stop, BackUp or Spread" (a set target) and a few BackUp.
    # Read as a set, b goes to BackUp, the one class its sure rows name; read as Stop, it would not.
    from interaction.postures.keypoints import CLASSES, train_classifier

    rng = np.random.default_rng(0)
    n, d = 300, keypoints.N_FEATURES
    a = rng.normal(0, 0.3, (n, d)) + 2
    b = rng.normal(0, 0.3, (n, d)) - 2
    i = {c: CLASSES.index(c) for c in ("Stop", "BackUp", "Spread")}
    masks = np.zeros((2 * n, len(CLASSES)), bool)
    masks[:n, i["Stop"]] = True
    masks[n:, [i["Stop"], i["BackUp"], i["Spread"]]] = True
    masks[n:n + 30] = False
    masks[n:n + 30, i["BackUp"]] = True
    clf = train_classifier(np.concatenate([a, b]).astype(np.float32), masks, epochs=20)
    p = clf.proba(np.concatenate([a[:50], b[:50]]).astype(np.float32))
    assert (p[:50].argmax(1) == i["Stop"]).all()
    assert (p[50:].argmax(1) == i["BackUp"]).all()
    # plain class indices still train as before; an empty target is refused
    clf = train_classifier(np.concatenate([a, b]).astype(np.float32),
                           np.array([i["Stop"]] * n + [i["Spread"]] * n), epochs=5)
    assert (clf.proba(b[:20].astype(np.float32)).argmax(1) == i["Spread"]).all()
    with pytest.raises(ValueError):
        train_classifier(a.astype(np.float32), np.zeros((n, len(CLASSES)), bool), epochs=1)


def _finger_angle(joints, a=1, b=2):
    j = np.asarray(joints, float)
    u, v = j[4 * a + 4] - j[4 * a + 1], j[4 * b + 4] - j[4 * b + 1]
    return float(np.degrees(np.arccos(np.clip(np.dot(u, v) / np.linalg.norm(u) / np.linalg.norm(v), -1, 1))))


def test_victory_and_twotogether_show_their_angle_in_the_image():
    """A V turned edge-on to the camera shows two fingers nearly together, and two fingers held
    together, seen foreshortened, part a little: in the image each is the other posture. A
    Victory must show its index and middle finger at least 10° apart, a TwoTogether at most
    6°, with the band between left to neither; other postures have no such rule."""
    def hand(deg):          # index and middle finger from their knuckles up, `deg` apart, on screen
        j = np.zeros((21, 2))
        j[5], j[9] = (0, 0), (10, 0)
        for i, k, d in ((8, 5, -deg / 2), (12, 9, deg / 2)):
            j[i] = j[k] + 60 * np.array([np.sin(np.radians(d)), -np.cos(np.radians(d))])
        return j
    assert _finger_angle(hand(20)) == pytest.approx(20, abs=1e-6)
    assert handmodel.shows_in_image("Victory", hand(20)) and not handmodel.shows_in_image("TwoTogether", hand(20))
    assert handmodel.shows_in_image("TwoTogether", hand(2)) and not handmodel.shows_in_image("Victory", hand(2))
    assert not handmodel.shows_in_image("Victory", hand(8)) and not handmodel.shows_in_image("TwoTogether", hand(8))
    assert handmodel.shows_in_image("Three", hand(8)) and handmodel.shows_in_image("Fist", hand(30))
    # the renders keep to it, both hands; without the visibility rules (min_visible=None) some do not
    kept, free = {"Victory": [], "TwoTogether": []}, {"Victory": [], "TwoTogether": []}
    for posture in kept:
        for n in range(60):
            for store, mv in ((kept, synth.MIN_VISIBLE), (free, None)):
                j = []
                synth.render_sample(posture, "corridor", ("left", "right")[n % 2], np.random.default_rng([12, n]),
                                    min_visible=mv, joints=j)
                store[posture].append(_finger_angle(j))
    assert min(kept["Victory"]) >= 10 and max(kept["TwoTogether"]) <= 6
    assert min(free["Victory"]) < 10 or max(free["TwoTogether"]) > 6
    assert np.median(kept["Victory"]) > 15 and np.median(kept["TwoTogether"]) < 3


def test_a_set_of_chosen_postures_has_the_images_of_the_full_set(tmp_path):
    """``generate --postures``: each posture's cells draw from their own generators, so the
    Victory images of a Victory-only set are those of a set with more postures; an unknown
    posture is refused before anything is written."""
    quiet = dict(per_cell=1, seed=3, keypoint_samples=0, log=lambda *a: None)
    one = synth.generate(tmp_path / "one", postures=["Victory"], **quiet)
    two = synth.generate(tmp_path / "two", postures=["TwoTogether", "Victory"], **quiet)
    assert sum(one.values()) == 6 and sum(two.values()) == 12          # 3 scenes x 2 hands per posture
    rows = [json.loads(line) for line in (tmp_path / "two" / "train.jsonl").read_text().splitlines()]
    assert {r["objects"][0]["posture"] for r in rows} == {"Victory", "TwoTogether"}
    for line in (tmp_path / "one" / "train.jsonl").read_text().splitlines():
        rel = json.loads(line)["file"]
        assert (tmp_path / "one" / rel).read_bytes() == (tmp_path / "two" / rel).read_bytes()
    with pytest.raises(ValueError, match="unknown postures"):
        synth.generate(tmp_path / "bad", postures=["Victory", "Peace"], **quiet)
    assert not (tmp_path / "bad").exists()


def test_landmark_classifier_reads_the_hands_of_a_synthetic_image_split(tmp_path, capsys):
    """``eval --backend landmarks`` reads each hand of the image split from the keypoints the
    generator rendered it with, the path MediaPipe's keypoints take in ``detect``: the deictic
    postures keep the operator's direction, and a posture read wrong counts against its class."""
    from interaction.postures import evaluate
    from interaction.postures.__main__ import main
    from interaction.postures.landmarks import LandmarkDetector

    deictic = ["1Left", "1Right", "PalmLeft", "PalmRight"]
    synth.generate(tmp_path, per_cell=5, seed=5, width=160, height=120, keypoint_samples=0, postures=deictic,
                   log=lambda *a: None)
    det = LandmarkDetector(KeypointClassifier.load(), lazy_hands=True)
    res = evaluate.eval_image_keypoints(det, tmp_path, "test", log=lambda *a: None)
    assert res["accuracy"] == 1.0
    assert all(res["per_class"][p] == 1.0 for p in deictic)
    assert res["per_class"]["Fist"] is None                     # no Fist in this split
    # which hand it is does not turn a direction (it is read from the image), and a label that
    # names the opposite direction counts as an error of its class
    rows = [json.loads(x) for x in (tmp_path / "test.jsonl").read_text().splitlines()]
    for r in rows:
        for o in r["objects"]:
            o["hand"] = {"left": "right", "right": "left"}[o["hand"]]
    (tmp_path / "test.jsonl").write_text("".join(json.dumps(r) + "\n" for r in rows))
    assert evaluate.eval_image_keypoints(det, tmp_path, "test", log=lambda *a: None)["accuracy"] == 1.0
    for r in rows:
        for o in r["objects"]:
            o["posture"] = {"1Left": "1Right", "1Right": "1Left"}.get(o["posture"], o["posture"])
    (tmp_path / "test.jsonl").write_text("".join(json.dumps(r) + "\n" for r in rows))
    res = evaluate.eval_image_keypoints(det, tmp_path, "test", log=lambda *a: None)
    assert res["per_class"]["1Left"] == res["per_class"]["1Right"] == 0.0 and res["per_class"]["PalmLeft"] == 1.0
    assert res["accuracy"] == 0.5
    assert main(["eval", "--backend", "landmarks", "--no-real", "--synth", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "synthetic image test split, each hand's rendered keypoints: 24 samples" in out
    assert "synthetic image test split through MediaPipe: 24 samples" in out
