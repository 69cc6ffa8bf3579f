"""CornerNet-Squeeze: corner pooling, shapes of both configs, losses, grouping, and a short
overfit that must find the box it was trained on."""
import numpy as np
import pytest
import torch

from interaction.postures.cornernet import decode as D
from interaction.postures.cornernet.losses import build_targets, corner_loss, gaussian_radius
from interaction.postures.cornernet.model import (CONFIGS, CornerNetSqueeze, bottom_pool, left_pool, param_count,
                                                  right_pool, top_pool)

torch.set_num_threads(1)


def test_corner_pooling_matches_its_definition():
    x = torch.randn(1, 2, 5, 6)
    tp, lp, bp, rp = top_pool(x), left_pool(x), bottom_pool(x), right_pool(x)
    for i in range(5):
        for j in range(6):
            assert torch.allclose(tp[0, :, i, j], x[0, :, i:, j].max(dim=1).values)
            assert torch.allclose(lp[0, :, i, j], x[0, :, i, j:].max(dim=1).values)
            assert torch.allclose(bp[0, :, i, j], x[0, :, :i + 1, j].max(dim=1).values)
            assert torch.allclose(rp[0, :, i, j], x[0, :, i, :j + 1].max(dim=1).values)


def test_configs_shapes_and_sizes():
    cpu = CornerNetSqueeze(CONFIGS["cpu"]).eval()
    w, h = CONFIGS["cpu"].input_size
    assert max(w, h) <= 256
    with torch.no_grad():
        tl, br = cpu(torch.zeros(1, 3, h, w))[-1]
    assert tl["heat"].shape == (1, 25, h // 8, w // 8) and br["emb"].shape == (1, 1, h // 8, w // 8)
    assert tl["off"].shape[1] == 2 and tl["hand"].shape[1] == 1
    assert param_count(cpu) * 2 < 20e6   # shipped as fp16
    paper = CornerNetSqueeze(CONFIGS["paper"]).eval()
    assert CONFIGS["paper"].stacks == 2 and CONFIGS["paper"].input_size == (512, 512)
    assert 25e6 < param_count(paper) < 40e6        # CornerNet-Squeeze is ~32M parameters
    with torch.no_grad():
        outs = paper(torch.zeros(1, 3, 256, 256), all_stacks=True)
    assert len(outs) == 2 and outs[0][0]["heat"].shape == (1, 25, 32, 32)


def test_targets_and_gaussian_radius():
    assert gaussian_radius(10, 10) > gaussian_radius(4, 4) > 0
    t = build_targets([(3, [16, 24, 80, 100], 1.0)], 24, 20, 25)
    assert t["heat"][0, 3, 3, 2] == 1.0 and t["heat"][1, 3, 12, 10] == 1.0
    assert t["heat"][:, 4].max() == 0
    assert t["idx"][0, 0] == 3 * 24 + 2 and t["mask"][0] == 1 and t["mask"][1] == 0
    assert np.allclose(t["off"][1, 0], [0.0, 0.5])


def test_decode_groups_matching_corners_only():
    c, h, w = 25, 20, 24
    heads = []
    for (y, x), emb in (((2, 3), 0.2), ((12, 15), 0.25)):
        heat = torch.full((1, c, h, w), -10.0)
        heat[0, 7, y, x] = 5.0
        e = torch.zeros(1, 1, h, w)
        e[0, 0, y, x] = emb
        heads.append({"heat": heat, "emb": e, "off": torch.zeros(1, 2, h, w), "hand": torch.full((1, 1, h, w), 3.0)})
    out = D.decode(heads[0], heads[1])
    assert len(out) == 1
    cls, score, box, p_right = out[0]
    assert cls == 7 and score > 0.9 and box == [24.0, 16.0, 120.0, 96.0] and p_right > 0.9
    heads[1]["emb"][0, 0, 12, 15] = 3.0    # embeddings too far apart: not one object
    assert D.decode(heads[0], heads[1]) == []


def test_short_overfit_finds_the_trained_box():
    torch.manual_seed(0)
    cfg = CONFIGS["cpu"]
    w, h = cfg.input_size
    model = CornerNetSqueeze(cfg)
    img = np.full((h, w, 3), 90, np.float32)
    img[40:104, 64:112] = (220, 180, 150)
    x = torch.from_numpy(img).permute(2, 0, 1)[None]
    tg = {k: torch.from_numpy(v[None]) for k, v in build_targets([(5, [64, 40, 112, 104], 1.0)], w // 8, h // 8, 25).items()}
    opt = torch.optim.Adam(model.parameters(), 2e-3)
    first = None
    for _ in range(60):
        loss, _ = corner_loss(model(x, all_stacks=True), tg)
        first = first or float(loss.detach())
        opt.zero_grad()
        loss.backward()
        opt.step()
    assert float(loss.detach()) < first / 3
    model.eval()
    with torch.no_grad():
        tl, br = model(x)[-1]
    out = D.decode(tl, br)
    assert out and out[0][0] == 5
    iou = D.box_iou(np.array([out[0][2]]), np.array([[64, 40, 112, 104]]))[0, 0]
    assert iou > 0.5


def test_letterbox_keeps_aspect():
    img, s, _ = D.letterbox(np.zeros((480, 640, 3), np.uint8), (192, 160))
    assert img.shape == (160, 192, 3) and s == pytest.approx(0.3)


def test_shipped_cpu_model_behind_detect():
    from interaction.postures import PostureDetection, PostureError, detect
    from interaction.postures import synth
    from interaction.postures.cornernet.train import model_path

    path = model_path("cpu")
    assert path.exists() and path.stat().st_size < 20e6
    img, box = synth.render_sample("Stop", "corridor", "right", np.random.default_rng([99, 1]), 640, 480)
    dets = detect(img, backend="cornernet")
    assert all(isinstance(d, PostureDetection) and d.hand in ("left", "right") for d in dets)
    assert [d.score for d in dets] == sorted((d.score for d in dets), reverse=True)
    for d in dets:
        x0, y0, x1, y1 = d.box
        assert 0 <= x0 < x1 <= 640 and 0 <= y0 < y1 <= 480
    from interaction.postures.cornernet.detector import CornerNetDetector

    raw = CornerNetDetector.load("cpu").raw(img, min_score=0.0)
    assert raw, "grouping yields candidate boxes"
    with pytest.raises(PostureError):
        detect(b"\x00" * 100, backend="cornernet")


def test_square_crop_centres_the_box_and_repeats_the_border():
    from interaction.postures.cornernet.refine import square_crop

    img = np.zeros((100, 200, 3), np.uint8)
    img[:, :100] = (200, 0, 0)
    img[40:60, 0:20] = (0, 255, 0)
    crop = square_crop(img, [0, 40, 20, 60], 2.0, 40)
    assert crop.shape == (40, 40, 3)
    assert tuple(crop[20, 20]) == (0, 255, 0)           # the box is in the middle
    assert tuple(crop[20, 0]) == (0, 255, 0)            # past the frame's left edge: its edge pixels
    assert tuple(crop[0, 30]) == (200, 0, 0)
    wider = square_crop(img, [0, 40, 20, 60], 2.0, 40, jitter=(2.0, 0.0, 0.0))
    assert (wider[:, :, 1] == 255).sum() < (crop[:, :, 1] == 255).sum()


def _write_renders(root, postures, per, seed, joints=False):
    import json

    from PIL import Image

    from interaction.postures import synth

    root.mkdir(parents=True, exist_ok=True)
    for split in ("train", "val"):
        with open(root / f"{split}.jsonl", "w") as f:
            for i, posture in enumerate(postures):
                for n in range(per):
                    hand = ("left", "right")[n % 2]
                    kp = []
                    img, box = synth.render_sample(posture, "lab", hand, np.random.default_rng([seed, i, n, split == "val"]),
                                                   joints=kp)
                    name = f"{split}_{posture}_{n}.jpg"
                    Image.fromarray(img).save(root / name)
                    obj = {"posture": posture, "hand": hand, "box": box, **({"keypoints": kp} if joints else {})}
                    f.write(json.dumps({"file": name, "objects": [obj]}) + "\n")


def test_crop_classifier_trains_and_mirrors_labels(tmp_path):
    from interaction.postures import vocab
    from interaction.postures.cornernet import refine

    _write_renders(tmp_path, ["Fist", "Spread", "1Left"], 6, 5)
    torch.manual_seed(0)
    lines = []
    model = refine.train(tmp_path, epochs=40, batch=6, use_real=False, out=tmp_path / "r.pt",
                         widths=(16, 32, 48, 64), log=lines.append)  # small: 18 crops train it in seconds
    losses = [float(line.split(" loss ")[1].split()[0]) for line in lines if " loss " in line]
    assert len(losses) == 40 and losses[-1] < 0.8 * losses[0]      # one line per epoch
    assert sum(" val acc " in line for line in lines) == 8           # val accuracy every 5 epochs
    assert not refine.checkpoint_path(tmp_path / "r.pt").exists()   # removed once the model is saved
    assert (tmp_path / "r.pt").exists() and model.meta["train_crops"] == 18
    data = refine.CropSet([(tmp_path / "val_Fist_0.jpg", [("1Left", [0, 0, 40, 40], "left")])], log=lambda *a: None)
    assert data.mirror[vocab.INDEX["1Left"]] == vocab.INDEX["1Right"]
    x, y, hand, box, _ = data.batch(np.array([0, 0, 0, 0, 0, 0, 0, 0]), np.random.default_rng(1))
    assert x.shape == (8, 3, refine.CROP, refine.CROP) and box.shape == (8, 4)
    flipped = y == vocab.INDEX["1Right"]
    assert flipped.any() and (~flipped).any()          # mirrored crops swap the direction and the hand
    assert torch.all(hand[flipped] == 1.0) and torch.all(hand[~flipped] == 0.0)
    # the box target is the labelled box in units of the (jittered) crop's side: the unjittered
    # crop of a square box holds it centred, 1 / TIGHT_SPAN of the side wide
    _, _, _, plain, _ = data.batch(np.array([0]), None)
    m = 0.5 / refine.TIGHT_SPAN
    assert torch.allclose(plain[0], torch.tensor([0.5 - m, 0.5 - m, 0.5 + m, 0.5 + m]), atol=1e-4)
    assert torch.all(box[:, 2] > box[:, 0]) and torch.all(box[:, 3] > box[:, 1])
    assert torch.all(((box[:, 0] + box[:, 2]) / 2 - 0.5).abs() < 0.15)   # jitter shifts by at most 0.08 / 0.85
    from interaction.postures.cornernet.train import synthetic_samples

    seen = refine.CropSet(synthetic_samples(tmp_path, "train"), log=lambda *a: None)
    assert refine.accuracy(model.net, seen) >= 0.5     # well above chance (1/3) on the crops it saw
    assert 0.0 <= model.meta["val_accuracy"] <= 1.0


def test_an_interrupted_crop_classifier_run_resumes_to_the_same_model(tmp_path):
    """``train --stage refine --resume``: a run stopped after an epoch continues from its
    checkpoint and ends with the weights of the run that was never stopped."""
    from interaction.postures.cornernet import refine

    _write_renders(tmp_path, ["Fist", "Spread"], 4, 3)
    kw = dict(seed=2, epochs=4, batch=4, use_real=False, widths=(16, 32, 48, 64))
    whole = refine.train(tmp_path, out=tmp_path / "whole.pt", log=lambda *a: None, **kw)

    class Stop(Exception):
        pass

    def stop_after_two(line):
        if "epoch 2/4" in line:
            raise Stop

    out = tmp_path / "cut.pt"
    with pytest.raises(Stop):
        refine.train(tmp_path, out=out, log=stop_after_two, **kw)
    assert refine.checkpoint_path(out).exists() and not out.exists()
    lines = []
    resumed = refine.train(tmp_path, out=out, resume=True, log=lines.append, **kw)
    assert any("resumed" in line and "after epoch 2/4" in line for line in lines)
    assert [line.split()[1] for line in lines if " loss " in line] == ["3/4", "4/4"]
    a, b = whole.net.state_dict(), resumed.net.state_dict()
    assert all(torch.allclose(a[k].float(), b[k].float(), atol=1e-5) for k in a)
    assert not refine.checkpoint_path(out).exists()
    # a checkpoint of another run is refused, not silently mixed in
    with pytest.raises(Stop):
        refine.train(tmp_path, out=out, log=stop_after_two, **kw)
    with pytest.raises(ValueError, match="another run"):
        refine.train(tmp_path, out=out, resume=True, log=lambda *a: None, **{**kw, "batch": 2})


def test_the_corner_networks_own_boxes_become_training_crops(tmp_path):
    """``--detector-boxes``: the shipped corner network's best boxes near each hand, labelled
    with that hand and carrying its true box, which the box head learns to move them onto."""
    from interaction.postures.cornernet import refine
    from interaction.postures.cornernet.train import synthetic_samples

    _write_renders(tmp_path, ["Stop", "1Left"], 2, 11)
    samples = synthetic_samples(tmp_path, "train")
    found = refine.detector_samples(samples, per_hand=2, log=lambda *a: None)
    assert found and all(len(objs) <= 2 for _, objs in found)
    truth = {str(p): objs[0] for p, objs in samples}
    for path, objs in found:
        posture, _, hand = truth[str(path)]
        for o_posture, box, o_hand, true_box in objs:
            assert (o_posture, o_hand) == (posture, hand) and true_box == list(truth[str(path)][1])
            assert D.box_iou(np.array([box]), np.array([true_box]))[0, 0] >= 0.3
    data = refine.CropSet(found, log=lambda *a: None)
    _, _, _, target, _ = data.batch(np.arange(len(data)), None)
    assert torch.all(target[:, 2] > target[:, 0]) and torch.all(target[:, 3] > target[:, 1])


def test_crop_classifier_learns_where_the_rendered_joints_are(tmp_path):
    """``train --stage refine --joints``: each rendered hand's 21 joints follow its crop through
    the jitter and the mirror, the corner network's boxes keep them, the joint head learns them,
    and the saved model, without that training-only head, reads postures as any other."""
    from interaction.postures.cornernet import refine
    from interaction.postures.cornernet.train import _load_rgb as refine_rgb, synthetic_samples

    _write_renders(tmp_path, ["Victory", "Three", "1Left"], 4, 17, joints=True)
    samples = synthetic_samples(tmp_path, "train", keypoints=True)
    assert all(len(o) == 5 and len(o[4]) == refine.JOINTS for _, objs in samples for o in objs)
    assert all(len(o) == 3 for _, objs in synthetic_samples(tmp_path, "train") for o in objs)
    found = refine.detector_samples(samples, per_hand=1, log=lambda *a: None)
    truth = {str(p): objs[0] for p, objs in samples}
    assert found and all(o[4] == truth[str(p)][4] for p, objs in found for o in objs)
    data = refine.CropSet(samples + found + [(samples[0][0], [("Fist", [0, 0, 40, 40], None)])], log=lambda *a: None)
    assert np.isfinite(data.joints[:-1]).all() and np.isnan(data.joints[-1]).all()
    idx = np.arange(len(data) - 1).repeat(4)
    for rng in (None, np.random.default_rng(3)):
        _, y, _, box, where = data.batch(idx, rng)
        # the joints lie inside the hand's box (the box is drawn through them), in the crop's units
        inside = ((where[..., 0] >= box[:, None, 0] - 0.02) & (where[..., 0] <= box[:, None, 2] + 0.02)
                  & (where[..., 1] >= box[:, None, 1] - 0.02) & (where[..., 1] <= box[:, None, 3] + 0.02))
        assert inside.all()
    # a mirrored crop mirrors its joints: a 1Left points to the image's right, so its index
    # fingertip (joint 8) is right of the box's centre, and left of it once the crop is flipped
    # (and labelled 1Right)
    centre = (box[:, 0] + box[:, 2]) / 2
    direction, flipped = y == refine.vocab.INDEX["1Left"], y == refine.vocab.INDEX["1Right"]
    assert direction.any() and flipped.any()
    assert torch.all(where[direction, 8, 0] > centre[direction]) and torch.all(where[flipped, 8, 0] < centre[flipped])
    lines = []
    model = refine.train(tmp_path, epochs=12, batch=6, use_real=False, out=tmp_path / "j.pt", widths=(16, 32, 48, 64),
                         joints=True, log=lines.append)
    assert model.meta["joints"] == {"weight": refine.JOINT_WEIGHT, "crops": 12}
    losses = [float(line.split(" loss ")[1].split()[0]) for line in lines if " loss " in line]
    assert losses[-1] < 0.8 * losses[0]
    saved = torch.load(tmp_path / "j.pt", weights_only=True)
    assert not any(k.startswith("joints.") for k in saved["state_dict"])
    reread = refine.Refiner.load(tmp_path / "j.pt")
    probs, right, boxes = reread.read(refine_rgb(samples[0][0]), [samples[0][1][0][1]])
    assert probs.shape == (1, 25) and abs(float(probs.sum()) - 1) < 1e-4 and boxes.shape == (1, 4)
    # a set rendered before the joints were recorded is refused with what to do, not trained on
    _write_renders(tmp_path / "old", ["Victory"], 2, 17)
    with pytest.raises(ValueError, match="generate"):
        refine.train(tmp_path / "old", epochs=1, batch=2, use_real=False, out=tmp_path / "old.pt",
                     widths=(16, 32, 48, 64), joints=True, log=lambda *a: None)


def test_crop_normalisation_reads_a_dim_crop_as_a_well_lit_one(tmp_path):
    """``train --stage refine --norm crop``: each crop is scaled by its own mean colour and
    contrast, so the same crop darkened, washed out or tinted reaches the first layer unchanged;
    the saved model remembers how it scales, and models from before the option read as before."""
    from interaction.postures.cornernet import refine
    from interaction.postures.cornernet.train import _load_rgb as refine_rgb

    x = torch.rand(2, 3, 24, 24) * 200 + 20
    dim = x * 0.3 + torch.tensor([5.0, 12.0, 0.0]).view(1, 3, 1, 1)   # darker, flatter, tinted
    net = refine.CropNet((8, 16, 16, 16), crop=24, norm="crop")
    assert torch.allclose(net.normalise(x), net.normalise(dim), atol=1e-4)
    assert torch.all(net.normalise(torch.full((1, 3, 24, 24), 90.0)) == 0)     # flat: nothing blown up
    fixed = refine.CropNet((8, 16, 16, 16), crop=24)
    assert fixed.norm == "fixed" and not torch.allclose(fixed.normalise(x), fixed.normalise(dim), atol=1e-2)
    with pytest.raises(ValueError, match="fixed, crop"):
        refine.CropNet(norm="gamma")
    _write_renders(tmp_path, ["Victory", "Three"], 3, 23)
    model = refine.train(tmp_path, epochs=2, batch=4, use_real=False, out=tmp_path / "n.pt", widths=(16, 32, 48, 64),
                         norm="crop", log=lambda *a: None)
    assert model.meta["norm"] == "crop" and torch.load(tmp_path / "n.pt", weights_only=True)["norm"] == "crop"
    loaded = refine.Refiner.load(tmp_path / "n.pt")
    assert loaded.net.norm == "crop"
    rgb = refine_rgb(tmp_path / "val_Victory_0.jpg")
    probs, _, _ = loaded.read(rgb, [[40, 30, 100, 110]])
    assert abs(float(probs.sum()) - 1) < 1e-4
    # a member saved before the option has no "norm": it reads crops the fixed way
    old = torch.load(tmp_path / "n.pt", weights_only=True)
    del old["norm"]
    assert refine.Refiner._net(old).norm == "fixed"


def test_shipped_crop_classifier_names_fresh_renders():
    """Renders from seeds no data split uses, through the whole cornernet backend."""
    from interaction.postures import synth, vocab
    from interaction.postures.cornernet.detector import CornerNetDetector
    from interaction.postures.cornernet.refine import refiner_path

    assert refiner_path().exists() and refiner_path().stat().st_size < 20e6
    det = CornerNetDetector.load("cpu")
    assert det.refiner is not None
    right = total = 0
    for i, posture in enumerate(vocab.POSTURES):
        for hand in ("left", "right"):
            img, box = synth.render_sample(posture, ("conference", "lab", "corridor")[i % 3], hand,
                                           np.random.default_rng([4242, i, hand == "right"]))
            dets = [d for d in det.detect(img) if D.box_iou(np.array([d.box]), np.array([box]))[0, 0] >= 0.5]
            total += 1
            right += bool(dets) and dets[0].posture == posture
    assert right >= 0.9 * total, f"{right}/{total}"


def test_crop_classifier_is_mirror_equivariant():
    """Read with its mirror image, a flipped frame gives exactly the mirrored posture and the
    other hand: the operator's direction never depends on which way the crop was read."""
    from interaction.postures import synth, vocab
    from interaction.postures.cornernet.refine import Refiner

    ref = Refiner.load()
    img, box = synth.render_sample("1Left", "lab", "right", np.random.default_rng([4243, 1]))
    w = img.shape[1]
    p, right = ref.classify(img, [box])
    q, right_q = ref.classify(np.ascontiguousarray(img[:, ::-1]), [[w - box[2], box[1], w - box[0], box[3]]])
    mirror = [vocab.INDEX[vocab.mirror(n)] for n in vocab.POSTURES]
    np.testing.assert_allclose(q[0], p[0][mirror], atol=2e-3)
    assert right_q[0] == pytest.approx(1.0 - right[0], abs=2e-3)
    assert vocab.POSTURES[int(p[0].argmax())] == "1Left" and vocab.POSTURES[int(q[0].argmax())] == "1Right"
    _, _, b = ref.read(img, [box])
    _, _, b_q = ref.read(np.ascontiguousarray(img[:, ::-1]), [[w - box[2], box[1], w - box[0], box[3]]])
    np.testing.assert_allclose(b_q[0], [w - b[0, 2], b[0, 1], w - b[0, 0], b[0, 3]], atol=0.05)


def test_box_head_moves_a_near_miss_onto_the_hand():
    """A grouped box a corner or two off (IoU about 0.4 with the hand, which counts as a miss)
    comes back from the crop classifier's box head on the hand."""
    from interaction.postures import synth
    from interaction.postures.cornernet.refine import Refiner

    ref = Refiner.load()
    assert ref.has_box
    before, after = [], []
    for i, posture in enumerate(["Stop", "1Left", "ThumbUp", "Fist", "Victory", "PalmRight", "OK", "BackDown"]):
        img, box = synth.render_sample(posture, ("conference", "lab", "corridor")[i % 3], ("left", "right")[i % 2],
                                       np.random.default_rng([4245, i]))
        w, h = box[2] - box[0], box[3] - box[1]
        sx, sy = (0.3 if i % 2 else -0.3) * w, (0.2 if i % 3 else -0.2) * h
        off = [box[0] + sx, box[1] + sy, box[2] + sx, box[3] + sy]
        _, _, out = ref.read(img, [off])
        before.append(D.box_iou(np.array([off]), np.array([box]))[0, 0])
        after.append(D.box_iou(out[:1], np.array([box]))[0, 0])
    assert max(before) < 0.5
    assert min(after) >= 0.5 and np.mean(after) >= 0.6, (before, after)   # from 0.39 each


def test_a_corner_box_off_the_hand_is_read_again_where_the_box_head_puts_it():
    """A grouped box shifted off the hand crops what the classifier rarely saw; the backend
    reads it again around the box head's box, which names the posture better than the off
    crop alone, and returns that box, on the hand."""
    from interaction.postures import synth, vocab
    from interaction.postures.cornernet.detector import CornerNetDetector

    once, twice = CornerNetDetector.load("cpu"), CornerNetDetector.load("cpu", reread=True)
    assert twice.reread and not once.reread       # reading twice is the opt-in setting
    p_once, p_twice, hits = [], [], []
    for i, posture in enumerate(["Victory", "Three", "OK", "Four", "Fist", "1Up", "Rock", "PalmLeft"]):
        img, box = synth.render_sample(posture, ("conference", "lab", "corridor")[i % 3], ("left", "right")[i % 2],
                                       np.random.default_rng([4246, i]))
        w, h = box[2] - box[0], box[3] - box[1]
        off = [box[0] + (0.3 if i % 2 else -0.3) * w, box[1] - 0.25 * h, box[2] + (0.3 if i % 2 else -0.3) * w, box[3]]
        a, b = once.name(img, [(0, 0.9, off, 0.5)]), twice.name(img, [(0, 0.9, off, 0.5)])
        assert len(a) == len(b) == 1 and a[0][2] == b[0][2]          # the same box-head box
        hits.append(D.box_iou(np.array([b[0][2]]), np.array([box]))[0, 0] >= 0.5)
        c = vocab.INDEX[posture]
        probs_off, _, head = once.refiner.read(img, [off])
        probs_on, _, _ = once.refiner.read(img, head)
        p_once.append(probs_off[0, c])
        p_twice.append((probs_off[0, c] + probs_on[0, c]) / 2)
        assert b[0][1] == pytest.approx(np.sqrt(0.9 * ((probs_off[0] + probs_on[0]) / 2).max()), rel=1e-4)
    assert all(hits) and np.mean(p_twice) > np.mean(p_once), (p_once, p_twice)


def test_crop_classifier_ensemble_averages_its_members(tmp_path):
    """``--stage ensemble`` joins trained classifiers into one file; the joined model's
    probabilities are the mean of its members' and it loads like a single one."""
    from interaction.postures import synth
    from interaction.postures.cornernet import refine

    torch.manual_seed(3)
    other = refine.CropNet((16, 32, 48, 64))           # a second member of another shape
    refine.save(other, tmp_path / "other.pt", {"seed": 3})
    shipped = refine.Refiner.load()                    # itself a joined model, maybe
    n = len(shipped.nets)
    joined = refine.ensemble([refine.refiner_path(), tmp_path / "other.pt"], tmp_path / "joined.pt", log=lambda *a: None)
    assert len(joined.nets) == n + 1 and len(joined.meta["ensemble"]) == n + 1
    img, box = synth.render_sample("Spread", "corridor", "left", np.random.default_rng([4244, 2]))
    p_a, r_a, b_a = shipped.read(img, [box])
    p_b, r_b = refine.Refiner.load(tmp_path / "other.pt").classify(img, [box])
    p, r, b = joined.read(img, [box])
    np.testing.assert_allclose(p, (n * p_a + p_b) / (n + 1), atol=1e-5)
    np.testing.assert_allclose(r, (n * r_a + r_b) / (n + 1), atol=1e-5)
    assert p.sum() == pytest.approx(1.0, abs=1e-4)
    # the boxes come from the members with a box head; the untrained one has one too
    assert b.shape == (1, 4) and joined.has_box
    with pytest.raises(ValueError):
        refine.ensemble([], tmp_path / "none.pt")


def test_eval_scores_a_candidate_crop_classifier_on_the_val_split(tmp_path, capsys):
    """``eval --split val --refiner F --no-real``: a retrained crop classifier is compared with
    the shipped one on the validation renders, the test split untouched; a missing file is a
    clear error, not a traceback."""
    from interaction.postures.__main__ import main
    from interaction.postures.cornernet import refine

    _write_renders(tmp_path, ["Stop", "Fist"], 3, 11)
    candidate = tmp_path / "candidate.pt"
    candidate.write_bytes(refine.refiner_path().read_bytes())
    assert main(["eval", "--backend", "cornernet", "--synth", str(tmp_path), "--split", "val",
                 "--refiner", str(candidate), "--no-real", "--threads", "1"]) == 0
    out = capsys.readouterr().out
    assert f"crop classifier: {candidate}" in out
    assert "synthetic val split (cornernet cpu): 6 samples" in out
    assert "hands-dataset" not in out                  # --no-real: the real photos are not read
    assert main(["eval", "--backend", "cornernet", "--synth", str(tmp_path), "--split", "val",
                 "--refiner", str(tmp_path / "none.pt"), "--no-real"]) == 2
    assert "no crop classifier at" in capsys.readouterr().err
    (tmp_path / "junk.pt").write_bytes(b"not a model")
    assert main(["eval", "--backend", "cornernet", "--synth", str(tmp_path), "--split", "val",
                 "--refiner", str(tmp_path / "junk.pt"), "--no-real"]) == 2
    assert "cannot read a crop classifier from" in capsys.readouterr().err
    assert main(["eval", "--backend", "cornernet", "--synth", str(tmp_path), "--refiner", str(candidate),
                 "--no-refine", "--no-real"]) == 2
    assert main(["eval", "--backend", "landmarks", "--refiner", str(candidate), "--no-real"]) == 2
    assert "options of the cornernet backend" in capsys.readouterr().err


def test_eval_reread_reads_each_box_twice(tmp_path, capsys):
    """``eval --reread`` scores the backend as ``HEX_POSTURE_CORNERNET_REREAD=1`` runs it; with
    ``--no-refine`` (no crop classifier to read with) or the landmarks backend it is refused."""
    from interaction.postures.__main__ import main

    _write_renders(tmp_path, ["Victory", "Three"], 3, 12)
    assert main(["eval", "--backend", "cornernet", "--synth", str(tmp_path), "--split", "val", "--reread",
                 "--no-real", "--threads", "1"]) == 0
    out = capsys.readouterr().out
    assert "each box read twice" in out and "synthetic val split (cornernet cpu): 6 samples" in out
    assert main(["eval", "--backend", "cornernet", "--synth", str(tmp_path), "--reread", "--no-refine", "--no-real"]) == 2
    assert "--no-refine" in capsys.readouterr().err
    assert main(["eval", "--backend", "landmarks", "--reread", "--no-real"]) == 2
    assert "options of the cornernet backend" in capsys.readouterr().err
