"""``python -m interaction.language eval``: per-layer P/R/F1 and frame accuracy on a corpus split.

Layer scores are over units (a class, chunk or clause with its exact extent),
micro-averaged and per label; the relation SVM is scored per noun pair; frame
accuracy is the share of instructions whose whole Command JSON equals the gold
one (and per field, the share of gold actions with that field right).
"""
from __future__ import annotations

import json
from collections import Counter
from pathlib import Path
from typing import Optional

from .annotate import align
from .corpus import read_corpus
from .crf import decode
from .pipeline import MODELS_DIR, Language
from .relations import RelationModel, gold_pairs

HELDOUT_PATH = Path(__file__).resolve().parent / "data" / "heldout.jsonl"
FIELDS = ("verb", "use", "object", "target", "direction", "distance", "angle_deg", "duration_s",
          "speed", "gait")


def prf(gold: list[set], pred: list[set]) -> tuple[dict, dict]:
    """Micro P/R/F1 and per-label (P, R, F1, support) over sets of (start, end, label) units."""
    tp, fp, fn = Counter(), Counter(), Counter()
    for g, p in zip(gold, pred):
        for u in p & g:
            tp[u[2]] += 1
        for u in p - g:
            fp[u[2]] += 1
        for u in g - p:
            fn[u[2]] += 1

    def score(t, f_p, f_n):
        p = t / (t + f_p) if t + f_p else 0.0
        r = t / (t + f_n) if t + f_n else 0.0
        return p, r, (2 * p * r / (p + r) if p + r else 0.0)

    labels = sorted(set(tp) | set(fp) | set(fn))
    per = {lab: score(tp[lab], fp[lab], fn[lab]) + (tp[lab] + fn[lab],) for lab in labels}
    T, FP, FN = sum(tp.values()), sum(fp.values()), sum(fn.values())
    return dict(zip(("p", "r", "f1"), score(T, FP, FN))), per


def units(tags: list[str]) -> set:
    return {(a, b, lab) for a, b, lab in decode(tags) if lab and lab != "o"}


def frame_scores(lang: Language, records: list[dict]) -> dict:
    """Whole-Command accuracy and per-field accuracy of ``lang`` on ``records``."""
    exact = 0
    field_ok, field_n = Counter(), Counter()
    for r in records:
        got = lang.parse(r["text"]).to_json()
        want = r["command"]
        exact += got == want
        ga = got["actions"]
        for i, wa in enumerate(want["actions"]):
            for f in FIELDS:
                field_n[f] += 1
                field_ok[f] += i < len(ga) and ga[i][f] == wa[f]
    out = {"frame_accuracy": exact / max(1, len(records)), "n": len(records)}
    out["fields"] = {f: field_ok[f] / field_n[f] for f in FIELDS if field_n[f]}
    return out


def layer_scores(lang: Language, records: list[dict]) -> dict:
    """Unit P/R/F1 for the three CRF layers (as merged with the lexicon floor) and the SVM."""
    g1, p1, g2, p2, g3, p3 = [], [], [], [], [], []
    rel_gold, rel_pred = [], []
    for r in records:
        utt = lang(r["text"])
        if not utt.clean:
            continue
        gold = align(r, utt)
        if gold is None:
            continue
        n = len(utt.clean)
        from .crf import chunk_tags, span_tags
        g1.append(units(gold.l1))
        p1.append(units(span_tags(utt.spans, n)))
        g2.append(units(gold.l2))
        flat = [s for c in utt.chunks for s in c.spans]
        labels = [c.label for c in utt.chunks for _ in c.spans]
        flags = [k == 0 for c in utt.chunks for k, _ in enumerate(c.spans)]
        p2.append(units(chunk_tags(flat, labels, flags, n)))
        g3.append(units(gold.l3))
        cl = ["O"] * n
        for c in utt.clauses:
            spans = [s for ch in c.chunks for s in ch.spans if s.cls not in ("wj", "cj")]
            if spans:
                a, b = spans[0].start, spans[-1].end
                for k in range(a, b):
                    cl[k] = "M-CL"
                cl[a] = "B-CL" if b - a > 1 else "W-CL"
                if b - a > 1:
                    cl[b - 1] = "E-CL"
        p3.append(units(cl))
        for feats, rel in gold_pairs(gold):
            rel_gold.append(rel)
            rel_pred.append(feats)
    model = lang.frame.relate if isinstance(lang.frame.relate, RelationModel) else RelationModel()
    rp = model.predict(rel_pred)
    rel_acc = sum(a == b for a, b in zip(rel_gold, rp)) / max(1, len(rel_gold))
    return {"l1": prf(g1, p1), "l2": prf(g2, p2), "l3": prf(g3, p3),
            "svm": {"accuracy": rel_acc, "pairs": len(rel_gold), "counts": dict(Counter(rel_gold))}}


def report(split: str, models: Optional[str] = None) -> str:
    lang = Language(models_dir=Path(models) if models else MODELS_DIR)
    recs = read_corpus(split)
    ls = layer_scores(lang, recs)
    lines = [f"split: {split} ({len(recs)} instructions, patterns disjoint from train)", ""]
    for layer, title in (("l1", "layer 1 classes"), ("l2", "layer 2 chunks"), ("l3", "layer 3 clauses")):
        micro, per = ls[layer]
        lines.append(f"{title:18s} P {micro['p']:.3f}  R {micro['r']:.3f}  F1 {micro['f1']:.3f}")
        for lab, (p, r, f, n) in per.items():
            lines.append(f"    {lab:8s} P {p:.3f}  R {r:.3f}  F1 {f:.3f}  n={n}")
    s = ls["svm"]
    lines.append(f"relation SVM       accuracy {s['accuracy']:.3f} over {s['pairs']} pairs {s['counts']}")
    fs = frame_scores(lang, recs)
    lines.append("")
    lines.append(f"frame accuracy (whole Command JSON) {fs['frame_accuracy']:.3f}  (n={fs['n']})")
    lines.append("per field: " + "  ".join(f"{k} {v:.3f}" for k, v in fs["fields"].items()))
    return "\n".join(lines)


def read_heldout(path: Path = HELDOUT_PATH) -> list[dict]:
    """The hand-written held-out instructions (never used for training): text, gold command, part."""
    with open(path, encoding="utf-8") as f:
        return [json.loads(line) for line in f if line.strip()]


def heldout_report(models: Optional[str] = None, show_errors: bool = True) -> str:
    """Frame accuracy on the held-out set (all, and per part) next to the corpus test split."""
    lang = Language(models_dir=Path(models) if models else MODELS_DIR)
    held = read_heldout()
    test = frame_scores(lang, read_corpus("test"))
    lines = [f"corpus test split   frame accuracy {test['frame_accuracy']:.3f}  (n={test['n']})"]
    parts = sorted({r.get("part", "all") for r in held})
    fs = frame_scores(lang, [{"text": r["text"], "command": r["command"]} for r in held])
    lines.append(f"held-out (all)      frame accuracy {fs['frame_accuracy']:.3f}  (n={fs['n']})")
    for part in parts:
        sub = [{"text": r["text"], "command": r["command"]} for r in held if r.get("part", "all") == part]
        ps = frame_scores(lang, sub)
        lines.append(f"held-out ({part:6s})   frame accuracy {ps['frame_accuracy']:.3f}  (n={ps['n']})")
    lines.append("held-out per field: " + "  ".join(f"{k} {v:.3f}" for k, v in fs["fields"].items()))
    if show_errors:
        for r in held:
            got = lang.parse(r["text"]).to_json()
            if got != r["command"]:
                lines.append(f"  wrong: {r['text']!r}")
                lines.append(f"    got  {json.dumps(got, ensure_ascii=False)}")
                lines.append(f"    want {json.dumps(r['command'], ensure_ascii=False)}")
    return "\n".join(lines)


def main(split: str = "test", models: Optional[str] = None) -> int:
    print(heldout_report(models) if split == "heldout" else report(split, models))
    return 0
