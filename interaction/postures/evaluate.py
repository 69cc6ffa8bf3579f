"""``eval``: the paper's Table 10 and confusion matrix on the synthetic test split, box AP@0.5,
and each real source on its own test split."""
from __future__ import annotations

import json
from pathlib import Path
from typing import Callable, Optional

import numpy as np

from interaction.postures import metrics, vocab
from interaction.postures.detection import PostureDetection
from interaction.postures.train_landmarks import iou

NAMES = list(vocab.POSTURES)


def report_classification(title: str, y_true, y_pred, log=print, with_confusion: bool = True) -> dict:
    """Print Table 10 (+ confusion) for class indices (pred len(NAMES) = missed); returns numbers."""
    m = metrics.confusion(y_true, y_pred, len(NAMES))
    acc = metrics.per_class_accuracy(m)
    overall = float(np.trace(m[:, :len(NAMES)]) / max(1, m.sum()))
    log(f"\n== {title}: {m.sum()} samples, accuracy {100 * overall:.2f}%, "
        f"min per-class {100 * np.nanmin(acc):.1f}% ==")
    log(metrics.table10(NAMES, m))
    if with_confusion:
        log(metrics.confusion_text(NAMES, m))
    return {"accuracy": overall, "min_class_accuracy": float(np.nanmin(acc)),
            "per_class": {n: (None if np.isnan(a) else float(a)) for n, a in zip(NAMES, acc)}}


def eval_images(items, detect_fn: Callable[[Path], list[PostureDetection]], title: str, log=print) -> dict:
    """Detection + classification over labelled images: ``items`` [(path, [(posture, box)])].
    Per annotated hand, the best-scoring detection with IoU >= 0.5 decides its class (none =
    missed). Box AP@0.5 class-agnostic ("hand") and mean over postures (mAP)."""
    y_true, y_pred = [], []
    agn_scores, agn_hits, n_gt = [], [], 0
    cls_scores = {n: [] for n in NAMES}
    cls_hits = {n: [] for n in NAMES}
    cls_gt = {n: 0 for n in NAMES}
    for path, gts in items:
        dets = detect_fn(path)
        boxes = [g[1] for g in gts]
        n_gt += len(boxes)
        hit = metrics.match_detections([(d.score, d.box) for d in dets], boxes, iou)
        agn_scores += [d.score for d in dets]
        agn_hits += [j >= 0 for j in hit]
        for posture, box in gts:
            if posture is not None:
                cls_gt[posture] += 1
        for n in NAMES:
            cd = [d for d in dets if d.posture == n]
            gt_n = [g[1] for g in gts if g[0] == n]
            h = metrics.match_detections([(d.score, d.box) for d in cd], gt_n, iou)
            cls_scores[n] += [d.score for d in cd]
            cls_hits[n] += [j >= 0 for j in h]
        for posture, box in gts:
            if posture is None:
                continue
            cands = [d for d in dets if iou(d.box, box) >= 0.5]
            y_true.append(vocab.INDEX[posture])
            y_pred.append(vocab.INDEX[cands[0].posture] if cands else len(NAMES))
    res = report_classification(title, y_true, y_pred, log)
    found = float(np.mean([p != len(NAMES) for p in y_pred])) if y_pred else float("nan")
    ap = metrics.average_precision(agn_scores, agn_hits, n_gt)
    aps = [metrics.average_precision(cls_scores[n], cls_hits[n], cls_gt[n]) for n in NAMES if cls_gt[n]]
    res.update(pairs=list(zip(y_true, y_pred)), found=found, ap50_hand=ap, map50=float(np.mean(aps)) if aps else float("nan"))
    log(f"hands found (IoU>=0.5): {100 * found:.1f}%   box AP@0.5 (hand): {100 * ap:.1f}   "
        f"mAP@0.5 (postures): {100 * res['map50']:.1f}")
    return res


def eval_hands_dataset(detect_fn, log=print) -> dict:
    """hands-dataset, the authors' test split: hands found at IoU >= 0.5 (any posture), and the
    finger-count classes mapped to postures (Table 10 restricted to the six classes)."""
    from interaction.postures import realdata

    photos = realdata.hands_dataset("test")
    items = [(ph.path, [(o.posture, o.box) for o in ph.objects]) for ph in photos]
    res = eval_images(items, detect_fn, "hands-dataset test split (finger counts -> postures)", log)
    hits = [(t, p) for t, p in res.pop("pairs")]
    found = [(t, p) for t, p in hits if p != len(NAMES)]
    res["posture_accuracy_found"] = float(np.mean([t == p for t, p in found])) if found else float("nan")
    log(f"finger-count class -> posture, among hands found: {100 * res['posture_accuracy_found']:.1f}% of {len(found)}")
    return res


def eval_sign_digits(detect_fn, log=print) -> dict:
    """sign-language-digits, test persons: posture accuracy of the digits that are postures and
    the rate at which digits 3, 7, 8 (no posture) give no detection."""
    from interaction.postures import realdata

    photos = realdata.sign_digits("test")
    y_true, y_pred, neg, neg_ok = [], [], 0, 0
    for ph in photos:
        dets = detect_fn(ph.path)
        want = ph.objects[0].posture
        if want is None:
            neg += 1
            neg_ok += not dets
            continue
        y_true.append(vocab.INDEX[want])
        y_pred.append(vocab.INDEX[dets[0].posture] if dets else len(NAMES))
    res = report_classification(f"sign-language-digits test persons ({len(photos)} photos)", y_true, y_pred,
                                log, with_confusion=False)
    res["negatives_rejected"] = neg_ok / neg if neg else float("nan")
    found = float(np.mean([p != len(NAMES) for p in y_pred]))
    res["found"] = found
    log(f"hand found: {100 * found:.1f}%   'no posture' digits (3, 7, 8) rejected: "
        f"{100 * res['negatives_rejected']:.1f}% of {neg}")
    return res


def eval_hand_keypoints(clf, log=print) -> dict:
    """hand-keypoints test rows through the keypoint classifier (hand unknown: the better of
    both readings), by source label and the way the hand points. A row is right when the
    prediction is one of its ``hand_keypoint_targets``: Close is Fist; Pointer is 1Up, 1Left or
    1Right by the way the forefinger points, none when it points down; Open is one of the
    all-fingers-straight postures its direction allows (Stop, BackUp or Spread upright, PalmLeft
    or PalmRight sideways, BackDown, Spread or none hanging down). "Open (Stop/Spread)" is the
    older, stricter reading: Stop or Spread whatever way the hand points. A hand within
    ``DIAGONAL_TOLERANCE`` degrees of a diagonal is right read as either neighbour."""
    from interaction.postures import realdata
    from interaction.postures.keypoints import NONE
    from interaction.postures.train_landmarks import DIAGONAL_TOLERANCE, direction, hand_keypoint_targets

    kp, labels = realdata.hand_keypoints("test")
    ok: dict[str, list[bool]] = {}
    for k, lab in zip(kp, labels):
        best = max((clf.predict_canonical(k, h) for h in ("right", "left")), key=lambda r: r[1])[0]
        want = [NONE if t is None else t for t in hand_keypoint_targets(lab, k, DIAGONAL_TOLERANCE)]
        if lab == "open":
            key = f"Open {direction(k[9] - k[0])}"
            ok.setdefault("Open (Stop/Spread)", []).append(best in ("Stop", "Spread"))
        elif lab == "1Up":
            key = f"Pointer {direction(k[8] - k[5])}"
        else:
            key = lab
        ok.setdefault(key, []).append(best in want)
        ok.setdefault("all", []).append(best in want)
    for key in sorted(ok, key=lambda s: (s == "all", s)):
        v = ok[key]
        log(f"hand-keypoints test {key:<18} {100 * np.mean(v):5.1f}% of {len(v)}")
    return {k: float(np.mean(v)) for k, v in ok.items()}


def synthetic_image_items(root: Path, split: str = "test"):
    """(path, [(posture, box)]) of a generated synthetic split (see synth.py)."""
    items = []
    with open(Path(root) / f"{split}.jsonl", encoding="utf-8") as f:
        for line in f:
            r = json.loads(line)
            items.append((Path(root) / r["file"], [(o["posture"], o["box"]) for o in r["objects"]]))
    return items


def eval_image_keypoints(det, root: Path, split: str = "test", log=print) -> dict:
    """The landmark backend's classification on the hands of a synthetic image split: each
    annotated hand's keypoints as the generator rendered them (where a perfect landmark model
    puts them), with its hand, through ``det.from_landmarks``, the path MediaPipe's keypoints
    take in ``detect``; a hand it reads as no posture counts as missed."""
    from PIL import Image

    from interaction.postures.landmarks import HandLandmarks

    y_true, y_pred = [], []
    with open(Path(root) / f"{split}.jsonl", encoding="utf-8") as f:
        for line in f:
            r = json.loads(line)
            w, h = Image.open(Path(root) / r["file"]).size
            for o in r["objects"]:
                if o.get("posture") is None or "keypoints" not in o:
                    continue
                kp = np.asarray(o["keypoints"], dtype=np.float64)
                dets = det.from_landmarks([HandLandmarks(kp, o["hand"], 1.0)], w, h)
                y_true.append(vocab.INDEX[o["posture"]])
                y_pred.append(vocab.INDEX[dets[0].posture] if dets else len(NAMES))
    return report_classification(f"synthetic image {split} split, each hand's rendered keypoints", y_true, y_pred, log)


def landmark_detect_fn(det, source: Optional[str] = None, photos=None):
    """A path -> detections function for the landmark backend, reading cached MediaPipe
    landmarks for the real photos of ``source`` (the same classification path as ``detect``)."""
    from PIL import Image

    if source is None:
        from interaction.postures.image import decode_frame

        return lambda p: det.detect(decode_frame(Path(p).read_bytes()).rgb)
    from interaction.postures import mpcache

    lms = mpcache.photo_landmarks(photos, source)

    def fn(p):
        w, h = Image.open(p).size
        return det.from_landmarks(lms[str(p)], w, h)
    return fn
