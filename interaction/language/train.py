"""``python -m interaction.language train``: the three CRF layers and the relation SVM.

Deterministic (fixed corpus, L-BFGS, no shuffling); writes the model files and
their feature config into ``models/``.
"""
from __future__ import annotations

import time
from pathlib import Path
from typing import Optional

from .annotate import align
from .corpus import CORPUS_DIR, read_corpus
from .crf import (LAYER_FILES, gazetteer, char_pos, l1_features, lexicon_tags, save_config,
                  upper_features)
from .classes import lexicon_spans
from .lexicon import default_lexicon
from .pipeline import MODELS_DIR
from .preprocess import Preprocessor
from .relations import gold_pairs
from .utterance import Utterance

CRF_PARAMS = {"algorithm": "lbfgs", "c1": 0.05, "c2": 0.02, "max_iterations": 120,
              "all_possible_transitions": True}


def layer_data(records: list[dict], pre: Preprocessor, lexicon) -> dict:
    """Features and gold labels of every alignable record, per layer."""
    X = {"l1": [], "l2": [], "l3": []}
    Y = {"l1": [], "l2": [], "l3": []}
    rel_X, rel_y = [], []
    skipped = 0
    for rec in records:
        utt = pre(Utterance(rec["text"]))
        if not utt.clean:
            continue
        gold = align(rec, utt)
        if gold is None:
            skipped += 1
            continue
        chars = list(utt.clean)
        floor = lexicon_spans(utt, lexicon)
        X["l1"].append(l1_features(chars, char_pos(utt), lexicon_tags(utt, floor), gazetteer(utt, floor)))
        Y["l1"].append(gold.l1)
        X["l2"].append(upper_features(chars, gold.l1))
        Y["l2"].append(gold.l2)
        X["l3"].append(upper_features(chars, gold.l1, gold.l2))
        Y["l3"].append(gold.l3)
        for feats, rel in gold_pairs(gold):
            rel_X.append(feats)
            rel_y.append(rel)
    return {"X": X, "Y": Y, "rel_X": rel_X, "rel_y": rel_y, "skipped": skipped}


def train_all(corpus: Optional[str] = None, out: Optional[str] = None) -> dict:
    """Train and save all learned stages; returns sizes and timings."""
    import joblib
    import sklearn_crfsuite
    from sklearn.svm import SVC

    corpus_dir = Path(corpus) if corpus else CORPUS_DIR
    models = Path(out) if out else MODELS_DIR
    models.mkdir(parents=True, exist_ok=True)
    lexicon = default_lexicon()
    pre = Preprocessor(lexicon)
    t0 = time.time()
    data = layer_data(read_corpus("train", corpus_dir), pre, lexicon)
    info = {"train_sentences": len(data["Y"]["l1"]), "skipped_unaligned": data["skipped"],
            "crf_params": CRF_PARAMS, "seconds": {}}
    print(f"train: {info['train_sentences']} sentences ({data['skipped']} not aligned)", flush=True)
    for layer in ("l1", "l2", "l3"):
        t = time.time()
        path = models / LAYER_FILES[layer]
        crf = sklearn_crfsuite.CRF(model_filename=str(path), **CRF_PARAMS)
        crf.fit(data["X"][layer], data["Y"][layer])
        info["seconds"][layer] = round(time.time() - t, 1)
        print(f"{layer}: {info['seconds'][layer]} s → {path.name} ({path.stat().st_size // 1024} KiB)", flush=True)
    t = time.time()
    svm = SVC(kernel="rbf", C=10.0, gamma="scale", decision_function_shape="ovo")
    svm.fit(data["rel_X"], data["rel_y"])
    joblib.dump(svm, models / "relation_svm.joblib")
    info["seconds"]["svm"] = round(time.time() - t, 2)
    info["relation_pairs"] = len(data["rel_y"])
    info["relation_classes"] = sorted(set(data["rel_y"]))
    print(f"svm: {len(data['rel_y'])} pairs, classes {info['relation_classes']}", flush=True)
    info["seconds"]["total"] = round(time.time() - t0, 1)
    save_config(models, info)
    return info
