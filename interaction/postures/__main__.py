"""Command line of the posture stage.

    python -m interaction.postures detect IMAGE...            # one JSON line per image
    python -m interaction.postures detect --jsonl < paths.txt  # paths on stdin, one line each, in order
    python -m interaction.postures generate [--out DIR] [--per-cell 50] [--seed N] [--postures A,B]
    python -m interaction.postures train --backend landmarks|cornernet [--config cpu] [--dataset DIR]
    python -m interaction.postures train --backend cornernet --stage refine [--epochs 30] [--seed N] [--out F]
                                         [--detector-boxes K] [--init F] [--lr X]
    python -m interaction.postures train --backend cornernet --stage ensemble --member F --member G
    python -m interaction.postures eval --backend landmarks|cornernet [--config cpu] [--no-refine]
                                        [--split test|val] [--refiner F] [--reread] [--no-real]
"""
from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

from interaction.postures.realdata import CACHE_DIR

DEFAULT_SYNTH = CACHE_DIR / "synth"


def _detect_line(path: str, backend) -> dict:
    from interaction.postures import PostureError, detect

    try:
        data = Path(path).read_bytes()
    except OSError as e:
        return {"path": path, "detections": [], "error": f"cannot read: {e.strerror or e}"}
    try:
        dets = detect(data, backend=backend)
    except PostureError as e:
        return {"path": path, "detections": [], "error": str(e)}
    return {"path": path, "detections": [d.to_json() for d in dets]}


def cmd_detect(a) -> int:
    paths = list(a.images)
    if a.jsonl:
        for line in sys.stdin:
            p = line.strip()
            if p:
                print(json.dumps(_detect_line(p, a.backend), ensure_ascii=False), flush=True)
        return 0
    if not paths:
        print("detect: give IMAGE paths or --jsonl", file=sys.stderr)
        return 2
    bad = 0
    for p in paths:
        r = _detect_line(p, a.backend)
        bad += "error" in r
        print(json.dumps(r, ensure_ascii=False), flush=True)
    return 1 if bad else 0


def _threads(n: int) -> None:
    import torch

    torch.set_num_threads(n)


def cmd_generate(a) -> int:
    from interaction.postures import synth

    synth.generate(Path(a.out), per_cell=a.per_cell, seed=a.seed, width=a.width, height=a.height,
                   keypoint_samples=a.keypoint_samples,
                   postures=a.postures.split(",") if a.postures else None)
    return 0


def cmd_train(a) -> int:
    _threads(a.threads)
    if a.backend == "landmarks":
        from interaction.postures import train_landmarks

        kw = {"out": Path(a.out)} if a.out else {}
        train_landmarks.train(seed=a.seed, dataset_dir=a.dataset, **kw)
        return 0
    if a.stage == "ensemble":
        from interaction.postures.cornernet import refine

        refine.ensemble([Path(m) for m in a.member], out=Path(a.out) if a.out else None)
        return 0
    if a.stage == "refine":
        from interaction.postures.cornernet import refine

        refine.train(Path(a.synth), seed=a.seed, epochs=a.epochs, dataset_dir=a.dataset,
                     out=Path(a.out) if a.out else None, extra_synth=tuple(Path(e) for e in a.extra_synth),
                     widths=tuple(int(w) for w in a.widths.split(",")), detector_boxes=a.detector_boxes,
                     init=Path(a.init) if a.init else None, lr=a.lr, resume=a.resume, joints=a.joints,
                     norm=a.norm)
        return 0
    from interaction.postures.cornernet import train as cn_train

    cn_train.train(a.config, Path(a.synth), seed=a.seed, budget_s=a.budget_s, dataset_dir=a.dataset,
                   out=Path(a.out) if a.out else None, resume=a.resume)
    return 0


def cmd_eval(a) -> int:
    _threads(a.threads)
    from interaction.postures import PostureError, evaluate, realdata

    if a.backend == "landmarks":
        if a.refiner or a.no_refine or a.reread:
            print("eval: --refiner, --reread and --no-refine are options of the cornernet backend", file=sys.stderr)
            return 2
        from interaction.postures import train_landmarks
        from interaction.postures.keypoints import KeypointClassifier
        from interaction.postures.landmarks import LandmarkDetector

        clf = KeypointClassifier.load()
        x, y, _, _ = train_landmarks.synthetic_keypoints("test", 30, seed=clf.meta.get("seed", 0))
        evaluate.report_classification("synthetic keypoint test split (hand model, 25 x 2 hands x 30)",
                                       y, clf.proba(x).argmax(1), with_confusion=True)
        det = LandmarkDetector(clf, lazy_hands=True)
        if (Path(a.synth) / f"{a.split}.jsonl").exists():
            evaluate.eval_image_keypoints(det, Path(a.synth), a.split)
            evaluate.eval_images(evaluate.synthetic_image_items(Path(a.synth), a.split), evaluate.landmark_detect_fn(det),
                                 f"synthetic image {a.split} split through MediaPipe")
        if not a.real:
            return 0
        evaluate.eval_hand_keypoints(clf)
        ph = realdata.hands_dataset("test")
        evaluate.eval_hands_dataset(evaluate.landmark_detect_fn(det, "hands-dataset", ph))
        ph = realdata.sign_digits("test")
        evaluate.eval_sign_digits(evaluate.landmark_detect_fn(det, "sign-language-digits", ph))
        return 0
    from interaction.postures.cornernet import evaluate as cn_eval

    if a.no_refine and (a.refiner or a.reread):
        print("eval: --refiner and --reread need the crop classifier, which --no-refine leaves out", file=sys.stderr)
        return 2
    try:
        cn_eval.run(a.config, Path(a.synth), refine=not a.no_refine, split=a.split, refiner_file=a.refiner, real=a.real,
                    reread=a.reread)
    except PostureError as e:
        print(f"eval: {e}", file=sys.stderr)
        return 2
    return 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m interaction.postures", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    d = sub.add_parser("detect", help="postures in images (JSON lines)")
    d.add_argument("images", nargs="*")
    d.add_argument("--jsonl", action="store_true", help="read image paths from stdin")
    d.add_argument("--backend", default=None, help="landmarks | cornernet (default: $HEX_POSTURE_BACKEND or landmarks)")
    d.set_defaults(fn=cmd_detect)
    g = sub.add_parser("generate", help="write the synthetic data set")
    g.add_argument("--out", default=str(DEFAULT_SYNTH))
    g.add_argument("--per-cell", type=int, default=50, help="images per posture x scene x hand (paper: 50)")
    g.add_argument("--seed", type=int, default=0)
    g.add_argument("--width", type=int, default=320)
    g.add_argument("--height", type=int, default=240)
    g.add_argument("--keypoint-samples", type=int, default=300, help="keypoint samples per posture x hand")
    g.add_argument("--postures", default=None, help="render only these postures (comma-separated), "
                   "each from the same random streams as in a full set of the seed")
    g.set_defaults(fn=cmd_generate)
    for name, fn in (("train", cmd_train), ("eval", cmd_eval)):
        t = sub.add_parser(name)
        t.add_argument("--backend", default=os.environ.get("HEX_POSTURE_BACKEND", "landmarks"),
                       choices=["landmarks", "cornernet"])
        t.add_argument("--config", default="cpu", choices=["cpu", "paper"])
        t.add_argument("--synth", default=str(DEFAULT_SYNTH), help="synthetic data set folder")
        t.add_argument("--seed", type=int, default=0)
        t.add_argument("--threads", type=int, default=2)
        if name == "train":
            t.add_argument("--dataset", default=None, help="a capture dataset folder to add (capture.py layout)")
            t.add_argument("--budget-s", type=float, default=1800.0, help="cornernet: training time budget")
            t.add_argument("--resume", action="store_true", help="cornernet: continue from the saved model (--stage refine: from the last "
                           "finished epoch of an interrupted run of the same command)")
            t.add_argument("--out", default=None, help="model file to write (default: the shipped model; "
                           "point HEX_POSTURE_LANDMARKS_MODEL at a landmarks model written elsewhere)")
            t.add_argument("--stage", default="corners", choices=["corners", "refine", "ensemble"],
                           help="cornernet: the corner network, or the crop classifier that re-reads its boxes")
            t.add_argument("--epochs", type=int, default=30, help="cornernet --stage refine: epochs")
            t.add_argument("--extra-synth", action="append", default=[],
                           help="cornernet --stage refine: another synthetic set (generate --seed N) to train on")
            t.add_argument("--member", action="append", default=[],
                           help="cornernet --stage ensemble: a trained crop classifier to join (repeat)")
            t.add_argument("--widths", default="32,64,128,256",
                           help="cornernet --stage refine: channels of the crop classifier's four stages")
            t.add_argument("--detector-boxes", type=int, default=0, metavar="K",
                           help="cornernet --stage refine: also train on the corner network's K best boxes per hand")
            t.add_argument("--init", default=None,
                           help="cornernet --stage refine: fine-tune this trained crop classifier")
            t.add_argument("--lr", type=float, default=3e-3, help="cornernet --stage refine: peak learning rate")
            t.add_argument("--joints", action="store_true",
                           help="cornernet --stage refine: also learn where the rendered hand's 21 joints are")
            t.add_argument("--norm", choices=("fixed", "crop"), default="fixed",
                           help="cornernet --stage refine: scale every crop alike, or by its own mean and contrast")
        else:
            t.add_argument("--no-refine", action="store_true",
                           help="cornernet: classes from the corner heatmaps alone, without the crop classifier")
            t.add_argument("--split", default="test", choices=["test", "val"],
                           help="synthetic split to report (val: compare candidates without touching test)")
            t.add_argument("--refiner", default=None, metavar="FILE",
                           help="cornernet: score this trained crop classifier (or ensemble) instead of the shipped one")
            t.add_argument("--reread", action="store_true",
                           help="cornernet: read each box again around the box head's box (HEX_POSTURE_CORNERNET_REREAD=1)")
            t.add_argument("--no-real", dest="real", action="store_false",
                           help="the synthetic split only, not the real photo sources")
        t.set_defaults(fn=fn)
    a = ap.parse_args(argv)
    return a.fn(a)


if __name__ == "__main__":
    sys.exit(main())
