"""The annotated corpus: size, categories, pattern-disjoint splits, alignable annotations."""
from collections import Counter

from interaction.language.annotate import align
from interaction.language.corpus import read_corpus
from interaction.language.lexicon import default_lexicon
from interaction.language.preprocess import Preprocessor
from interaction.language.utterance import Utterance

SPLITS = {s: read_corpus(s) for s in ("train", "dev", "test")}


def test_size_and_pattern_disjoint_splits():
    assert sum(len(v) for v in SPLITS.values()) >= 2000
    pats = {s: {r["pattern"] for r in v} for s, v in SPLITS.items()}
    assert not pats["train"] & pats["test"]
    assert not pats["train"] & pats["dev"]
    assert not pats["dev"] & pats["test"]


def test_task_categories_covered():
    verbs = Counter(a["verb"] for v in SPLITS.values() for r in v for a in r["command"]["actions"])
    from interaction.command import VERBS
    missing = [v for v in VERBS if verbs[v] == 0]
    assert missing == []
    texts = " ".join(r["text"] for r in SPLITS["train"])
    for needle in ("米半", "零点", "步态", "那边", "有没有"):
        assert needle in texts
    assert any(r["command"]["error"] == "no_action" for r in SPLITS["train"])
    assert any(r["command"]["deixis"] for r in SPLITS["train"])


def test_annotations_align_with_preprocessing():
    pre = Preprocessor(default_lexicon())
    bad = 0
    for r in SPLITS["dev"]:
        u = pre(Utterance(r["text"]))
        if u.clean and align(r, u) is None:
            bad += 1
    assert bad == 0


def test_held_out_objects_only_in_test():
    import json
    from interaction.language.corpus import GEN_PATH
    held = set(json.loads(GEN_PATH.read_text(encoding="utf-8"))["novel_objects_b"])
    train_text = "".join(r["text"] for r in SPLITS["train"])
    assert not any(w in train_text for w in held)
    assert any(w in "".join(r["text"] for r in SPLITS["test"]) for w in held)
