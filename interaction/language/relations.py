"""Stage 3: relations between the classes inside a chunk (paper 4.1.3, Table 7).

Between each pair of neighbouring nouns of a chunk a one-vs-one SVM decides
whether the former modifies the latter (``新主楼 a306``, ``a306房间里的 危险品``),
the latter modifies the former (``危险品 在 a306``), or the two are juxtaposed
(``窗户 和 桌子``). The nouns are then rearranged so that every modifier comes
before what it modifies, and the target is the last one.
"""
from __future__ import annotations

from pathlib import Path
from typing import Optional, Sequence

from .utterance import Span

NOUNS = ("obj", "dis_s", "dis_g")
RELATIONS = ("former_modifies_latter", "latter_modifies_former", "juxtaposed")
FEATURES = ("de_between", "front_then_dir", "front_then_conj", "front_then_in", "front_dir_de",
            "front_is_place", "latter_is_place", "front_is_obj", "latter_is_obj",
            "latter_then_loc", "adjacent", "conj_between", "in_between")
_CONJ = ("和", "或", "或者", "与", "及", "跟", "以及")
_IN = ("在", "位于", "处于")


def gold_pairs(gold):
    """(features, gold relation) for each adjacent noun pair inside each chunk of an annotated record."""
    rels = list(gold.relations)
    for cn in sorted(set(c for c in gold.chunk_of if c >= 0)):
        spans = [s for s, c in zip(gold.spans, gold.chunk_of) if c == cn]
        idx = [i for i, s in enumerate(spans) if s.cls in NOUNS]
        for a, b in zip(idx, idx[1:]):
            if not rels:
                return
            yield pair_features(spans, a, b), rels.pop(0)


def pair_features(spans: Sequence[Span], a: int, b: int) -> list[float]:
    """Table 7's five indicators (plus class and adjacency indicators) for nouns a < b."""
    between = spans[a + 1:b]
    after_a = spans[a + 1] if a + 1 < len(spans) else None
    after_a2 = spans[a + 2] if a + 2 < len(spans) else None
    after_b = spans[b + 1] if b + 1 < len(spans) else None
    de = any(s.cls == "o" and s.value == "de" for s in between)
    f = {
        "de_between": de,
        "front_then_dir": after_a is not None and after_a.cls in ("dir", "loc"),
        "front_then_conj": after_a is not None and (after_a.text in _CONJ or
                                                    (after_a.cls == "o" and after_a.value == "de")),
        "front_then_in": after_a is not None and after_a.text in _IN,
        "front_dir_de": after_a is not None and after_a.cls in ("dir", "loc") and after_a2 is not None
        and after_a2.cls == "o" and after_a2.value == "de",
        "front_is_place": spans[a].cls in ("dis_s", "dis_g"),
        "latter_is_place": spans[b].cls in ("dis_s", "dis_g"),
        "front_is_obj": spans[a].cls == "obj",
        "latter_is_obj": spans[b].cls == "obj",
        "latter_then_loc": after_b is not None and after_b.cls == "loc",
        "adjacent": b == a + 1,
        "conj_between": any(s.text in _CONJ for s in between),
        "in_between": any(s.text in _IN for s in between),
    }
    return [1.0 if f[k] else 0.0 for k in FEATURES]


def rule_relation(x: list[float]) -> str:
    """The relation without the SVM: 在/位于 → latter modifies former; 和/或 → juxtaposed."""
    f = dict(zip(FEATURES, x))
    if f["in_between"] and not f["de_between"]:
        return "latter_modifies_former"
    if f["conj_between"]:
        return "juxtaposed"
    return "former_modifies_latter"


class RelationModel:
    """One-vs-one SVM over ``pair_features``; falls back to ``rule_relation`` with no model."""

    name = "relate"

    def __init__(self, model=None):
        self.model = model

    @classmethod
    def load(cls, path: Path) -> "RelationModel":
        import joblib
        return cls(joblib.load(path) if path.exists() else None)

    def predict(self, xs: list[list[float]]) -> list[str]:
        if not xs:
            return []
        if self.model is None:
            return [rule_relation(x) for x in xs]
        return list(self.model.predict(xs))


def arrange(spans: Sequence[Span], relate: Optional[RelationModel] = None
            ) -> tuple[list[list[Span]], list[tuple[int, int, str]]]:
    """The nouns of one chunk, ordered modifiers-first; each item is one noun (or juxtaposed nouns).

    Returns (ordered noun groups, the decided relations as (i, j, relation) over ``spans``).
    """
    idx = [i for i, s in enumerate(spans) if s.cls in NOUNS]
    if not idx:
        return [], []
    xs = [pair_features(spans, a, b) for a, b in zip(idx, idx[1:])]
    rels = (relate or RelationModel()).predict(xs)
    segments: list[list[list[Span]]] = [[[spans[idx[0]]]]]
    for (a, b), r in zip(zip(idx, idx[1:]), rels):
        if r == "juxtaposed":
            segments[-1][-1].append(spans[b])
        elif r == "latter_modifies_former":
            segments.append([[spans[b]]])
        else:
            segments[-1].append([spans[b]])
    ordered: list[list[Span]] = []
    for seg in reversed(segments):
        ordered.extend(seg)
    decided = [(a, b, r) for (a, b), r in zip(zip(idx, idx[1:]), rels)]
    return ordered, decided
