"""Stage 2: the cascaded linear-chain CRFs (paper Figure 6, features of Table 6).

Character-level, BMEWO position tags. Layer 1 tags word classes, layer 2
chunks, layer 3 clauses; each upper layer sees the lower layers' outputs
(T(n), U(n)). The lexicon is a feature of layer 1 and a floor under its
output: a learned class may add a noun the lexicon does not know or widen a
weak lexicon piece into a longer noun (工具 → 工具箱), never remove a verb,
number, part or place the lexicon found.
"""
from __future__ import annotations

import json
import threading
from pathlib import Path
from typing import Optional

from .chunks import ALLOWED, NOUNS
from .classes import _noun_span, glue_compass, merge_nouns, pos_nouns
from .lexicon import Lexicon
from .preprocess import HAN
from .utterance import Span, Utterance

LAYER_FILES = {"l1": "l1_classes.crfsuite", "l2": "l2_chunks.crfsuite", "l3": "l3_clauses.crfsuite"}
CONFIG_FILE = "crf_config.json"
FEATURE_VERSION = 1


def bmewo(n: int, label: str) -> list[str]:
    """Position tags of a unit of n characters: W for one, else B M… E."""
    if n == 1:
        return [f"W-{label}"]
    return [f"B-{label}"] + [f"M-{label}"] * (n - 2) + [f"E-{label}"]


def decode(tags: list[str]) -> list[tuple[int, int, str]]:
    """(start, end, label) units from BMEWO tags; a broken unit ends where its label changes."""
    out: list[tuple[int, int, str]] = []
    start, label = None, None
    for i, t in enumerate(tags + ["O"]):
        pos, _, lab = t.partition("-")
        if start is not None and (pos in ("B", "W", "O") or lab != label):
            out.append((start, i, label))
            start, label = None, None
        if pos in ("B", "W") or (pos in ("M", "E") and start is None and lab):
            start, label = i, lab
        if pos in ("E", "W") and start is not None:
            out.append((start, i + 1, label))
            start, label = None, None
    return out


def char_pos(utt: Utterance) -> list[str]:
    """P(n): the character's position in its jieba word and the word's POS (B_v, E_n, W_p)."""
    out = [""] * len(utt.clean)
    for w, pos, a, b in utt.tokens:
        for k, tag in enumerate(bmewo(b - a, pos)):
            if a + k < len(out):
                out[a + k] = tag.replace("-", "_")
    return out


def lexicon_tags(utt: Utterance, spans: list[Span]) -> list[str]:
    """The lexicon floor as per-character BMEWO tags (a feature for layer 1)."""
    out = ["O"] * len(utt.clean)
    for s in spans:
        for k, tag in enumerate(bmewo(s.end - s.start, s.cls)):
            out[s.start + k] = tag
    return out


def _ctx(seq: list[str], i: int, n: int) -> str:
    j = i + n
    return seq[j] if 0 <= j < len(seq) else ("<s>" if j < 0 else "</s>")


def l1_features(chars: list[str], P: list[str], L: list[str], gaz: list[str]) -> list[dict]:
    """Table 6 layer 1 (W(n), P(n), their bigrams, P trigrams) + lexicon and gazetteer tags."""
    feats = []
    for i in range(len(chars)):
        f = {"b": 1.0}
        for n in (-2, -1, 0, 1, 2):
            f[f"W{n}"] = _ctx(chars, i, n)
            f[f"P{n}"] = _ctx(P, i, n)
        for n in (0, 1):
            f[f"W{n - 1}/W{n}"] = _ctx(chars, i, n - 1) + "/" + _ctx(chars, i, n)
        for n in (-1, 0, 1, 2):
            f[f"P{n - 1}/P{n}"] = _ctx(P, i, n - 1) + "/" + _ctx(P, i, n)
        for n in (0, 1, 2):
            f[f"P{n - 2}/P{n - 1}/P{n}"] = "/".join(_ctx(P, i, k) for k in (n - 2, n - 1, n))
        for n in (-1, 0, 1):
            f[f"L{n}"] = _ctx(L, i, n)
        f["L-1/L0"] = _ctx(L, i, -1) + "/" + L[i]
        f["G0"] = gaz[i]
        c = chars[i]
        f["han"] = "1" if HAN.match(c) else "0"
        f["digit"] = "1" if c.isdigit() else "0"
        feats.append(f)
    return feats


def upper_features(chars: list[str], T: list[str], U: Optional[list[str]] = None) -> list[dict]:
    """Table 6 layers 2 and 3: W(n), T(n) (and U(n)), their bigrams and trigrams."""
    feats = []
    for i in range(len(chars)):
        f = {"b": 1.0}
        for n in (-2, -1, 0, 1, 2):
            f[f"W{n}"] = _ctx(chars, i, n)
            f[f"T{n}"] = _ctx(T, i, n)
            if U is not None:
                f[f"U{n}"] = _ctx(U, i, n)
        for n in (0, 1):
            f[f"W{n - 1}/W{n}"] = _ctx(chars, i, n - 1) + "/" + _ctx(chars, i, n)
        for n in (-1, 0, 1, 2):
            f[f"T{n - 1}/T{n}"] = _ctx(T, i, n - 1) + "/" + _ctx(T, i, n)
            if U is not None:
                f[f"U{n - 1}/U{n}"] = _ctx(U, i, n - 1) + "/" + _ctx(U, i, n)
        for n in (0, 1, 2):
            f[f"T{n - 2}/T{n - 1}/T{n}"] = "/".join(_ctx(T, i, k) for k in (n - 2, n - 1, n))
            if U is not None:
                f[f"U{n - 2}/U{n - 1}/U{n}"] = "/".join(_ctx(U, i, k) for k in (n - 2, n - 1, n))
        feats.append(f)
    return feats


def gazetteer(utt: Utterance, spans: list[Span]) -> list[str]:
    """Place-gazetteer / object-lexicon membership per character."""
    out = ["-"] * len(utt.clean)
    for s in spans:
        if s.cls in ("dis_s", "dis_g"):
            tag = "place"
        elif s.cls == "obj":
            tag = "object"
        else:
            continue
        for k in range(s.start, s.end):
            out[k] = tag
    return out


def span_tags(spans: list[Span], n: int) -> list[str]:
    """T(n) for the upper layers: the class tags of the merged layer-1 spans."""
    out = ["O"] * n
    for s in spans:
        if s.cls == "o":
            continue
        for k, tag in enumerate(bmewo(s.end - s.start, s.cls)):
            out[s.start + k] = tag
    return out


def chunk_tags(spans: list[Span], labels: list[str], starts: list[bool], n: int) -> list[str]:
    """U(n): chunk BMEWO tags from per-span chunk labels and chunk-start flags."""
    out = ["O"] * n
    groups: list[tuple[int, int, str]] = []
    for s, lab, st in zip(spans, labels, starts):
        if lab == "O":
            continue
        if groups and not st and groups[-1][2] == lab and groups[-1][1] == s.start:
            groups[-1] = (groups[-1][0], s.end, lab)
        else:
            groups.append((s.start, s.end, lab))
    for a, b, lab in groups:
        for k, tag in enumerate(bmewo(b - a, lab)):
            out[a + k] = tag
    return out


_STRONG_MIN_LEN = 2


def _strong(s: Span) -> bool:
    """A lexicon fact the CRF may not remove: multi-character words, numbers, parts, rooms."""
    return s.cls not in ("o", "wj") and (s.end - s.start >= _STRONG_MIN_LEN or
                                         s.cls in ("dis", "t", "ang", "ve", "fb", "use", "pre", "dem")
                                         or s.info.get("room"))


class CascadedTagger:
    """The three CRF layers, loaded from ``models/``; each layer optional (ablation)."""

    name = "ccrf"

    def __init__(self, taggers: dict, lexicon: Lexicon):
        self.taggers = taggers
        self.lexicon = lexicon
        self._lock = threading.Lock()

    @classmethod
    def load(cls, models_dir: Path, lexicon: Lexicon, layers=("l1", "l2", "l3")) -> "CascadedTagger":
        import pycrfsuite
        taggers = {}
        for layer in layers:
            if layer not in LAYER_FILES:
                continue
            p = Path(models_dir) / LAYER_FILES[layer]
            if p.exists():
                t = pycrfsuite.Tagger()
                t.open(str(p))
                taggers[layer] = t
        return cls(taggers, lexicon)

    def has(self, layer: str) -> bool:
        return layer in self.taggers

    def _tag(self, layer: str, feats: list[dict]) -> list[str]:
        if not feats:
            return []
        # pycrfsuite taggers hold per-call state: one caller at a time.
        with self._lock:
            return self.taggers[layer].tag(feats)

    # ---- layer 1 -------------------------------------------------------------------
    def classes(self, utt: Utterance, floor: list[Span]) -> list[Span]:
        chars = list(utt.clean)
        feats = l1_features(chars, char_pos(utt), lexicon_tags(utt, floor), gazetteer(utt, floor))
        utt.l1 = self._tag("l1", feats)
        learned = [(a, b, lab) for a, b, lab in decode(utt.l1) if lab in NOUNS]
        spans = [s for s in floor]
        for a, b, lab in learned:
            inside = [s for s in spans if s.start < b and s.end > a]
            if any(_strong(s) and not (s.cls in NOUNS and a <= s.start and s.end <= b) for s in inside):
                # Clip the learned noun to the characters no strong lexicon fact holds.
                a, b = _clip(a, b, [s for s in inside if _strong(s)])
                if b <= a:
                    continue
                inside = [s for s in spans if s.start < b and s.end > a]
                if any(_strong(s) for s in inside if not (s.cls in NOUNS and a <= s.start and s.end <= b)):
                    continue
            if len(inside) == 1 and inside[0].start == a and inside[0].end == b:
                continue
            if any(s.cls in NOUNS and s.source == "lexicon" and (s.start < a or s.end > b) for s in inside):
                continue
            spans = [s for s in spans if s not in inside]
            sp = _noun_span(utt.clean, a, b, self.lexicon, "crf")
            # The CRF's class decides place vs object when the suffixes do not.
            if sp.cls == "obj" and lab in ("dis_s", "dis_g"):
                sp.cls = lab
            spans.append(sp)
        spans.sort(key=lambda s: s.start)
        spans = glue_compass(spans, utt, self.lexicon)
        return pos_nouns(utt, merge_nouns(spans, utt.clean, self.lexicon), self.lexicon)

    # ---- layer 2 -------------------------------------------------------------------
    def chunks(self, utt: Utterance, rule_labels: list[str]) -> tuple[list[str], list[bool]]:
        chars = list(utt.clean)
        T = span_tags(utt.spans, len(chars))
        utt.l2 = self._tag("l2", upper_features(chars, T))
        labels, starts = [], []
        for s, rule in zip(utt.spans, rule_labels):
            tags = utt.l2[s.start:s.end]
            labs = [t.partition("-")[2] or "O" for t in tags]
            lab = max(set(labs), key=labs.count)
            if lab not in ALLOWED.get(s.cls, ("O",)):
                lab = rule
            # Verbs, numbers and parts have one possible chunk; keep the rule's word on them.
            if len(ALLOWED.get(s.cls, ())) == 1:
                lab = rule
            labels.append(lab)
            starts.append(tags[0].startswith(("B", "W")))
        # A noun group of the rule floor (a306房间里的危险品, a508门口) stays one chunk: it takes
        # the learned label most of its characters carry.
        groups = rule_groups(utt.spans, rule_labels)
        for g in groups:
            if len(g) < 2:
                continue
            votes = [lab for k in g for lab in [labels[k]] * (utt.spans[k].end - utt.spans[k].start)
                     if lab in ("OBJ", "DIS")]
            if not votes:
                continue
            best = max(set(votes), key=votes.count)
            for j, k in enumerate(g):
                labels[k] = best
                if j:
                    starts[k] = False
        return labels, starts

    # ---- layer 3 -------------------------------------------------------------------
    def clauses(self, utt: Utterance, rule_starts: list[bool]) -> list[bool]:
        chars = list(utt.clean)
        T = span_tags(utt.spans, len(chars))
        labels = [c.label for c in utt.chunks for _ in c.spans]
        flags = [k == 0 for c in utt.chunks for k, _ in enumerate(c.spans)]
        U = chunk_tags([s for c in utt.chunks for s in c.spans], labels, flags, len(chars))
        utt.l3 = self._tag("l3", upper_features(chars, T, U))
        learned = [utt.l3[c.start].startswith(("B", "W")) for c in utt.chunks]
        for k, c in enumerate(utt.chunks):
            # 直到到达X: never a new clause right after 直到 (spec rule 6).
            if k and learned[k] and not rule_starts[k] and utt.chunks[k - 1].spans[-1].cls == "pre" \
                    and utt.chunks[k - 1].spans[-1].value == "until":
                learned[k] = False
        return repair_clauses(utt.chunks, learned, rule_starts)


def rule_groups(spans: list[Span], rule_labels: list[str]) -> list[list[int]]:
    """Indices of consecutive spans the rule chunker put into one OBJ/DIS noun group."""
    from .chunks import _GROUP_INNER, _is_noun_link
    groups: list[list[int]] = []
    for k, (s, lab) in enumerate(zip(spans, rule_labels)):
        inner = s.cls in _GROUP_INNER or _is_noun_link(s) or bool(s.info.get("noun_dir"))
        if inner and lab in ("OBJ", "DIS") and groups and groups[-1][-1] == k - 1 and \
                rule_labels[k - 1] == lab and spans[k - 1].end == s.start:
            groups[-1].append(k)
        elif inner and lab in ("OBJ", "DIS"):
            groups.append([k])
    return groups


def _clip(a: int, b: int, strong: list[Span]) -> tuple[int, int]:
    for s in strong:
        if s.start <= a < s.end:
            a = s.end
        if s.start < b <= s.end:
            b = s.start
    return a, b


def repair_clauses(chunks, learned: list[bool], rule: list[bool]) -> list[bool]:
    """Learned clause starts, kept only where each clause ends up with exactly one action verb.

    Punctuation and connectors always end a clause; a learned clause without a
    verb joins its neighbour; one with two verbs falls back to the rule's split.
    """
    n = len(chunks)
    starts = [learned[k] or (k > 0 and chunks[k - 1].label == "O" and chunks[k - 1].spans[0].cls in ("wj", "cj"))
              for k in range(n)]
    if n:
        starts[0] = True
    bounds = [k for k in range(n) if starts[k]] + [n]
    out = [False] * n
    for a, b in zip(bounds, bounds[1:]):
        verbs = [k for k in range(a, b) if chunks[k].label == "V"]
        if len(verbs) <= 1:
            out[a] = True
        else:
            for k in range(a, b):
                out[k] = rule[k] or k == a
    # A verbless clause joins its neighbour in the same stretch of words: the next one
    # when it opens the stretch (用剪刀 | 把电线剪断), else the previous one.
    def sep_before(k: int) -> bool:
        return k == 0 or (chunks[k - 1].label == "O" and chunks[k - 1].spans[0].cls in ("wj", "cj"))

    changed = True
    while changed:
        changed = False
        bounds = [k for k in range(n) if out[k]] + [n]
        for i, (a, b) in enumerate(zip(bounds, bounds[1:])):
            if any(chunks[k].label == "V" for k in range(a, b)):
                continue
            forward = b < n and not sep_before(b) and (sep_before(a) or rule[a])
            if forward:
                out[b] = False
                changed = True
                break
            if a and not sep_before(a):
                out[a] = False
                changed = True
                break
    return out


def save_config(models_dir: Path, info: dict) -> None:
    """The feature config and versions beside the model files (scikit-learn-style artefact)."""
    info = dict(info, feature_version=FEATURE_VERSION, layers=LAYER_FILES)
    (Path(models_dir) / CONFIG_FILE).write_text(json.dumps(info, ensure_ascii=False, indent=1),
                                                encoding="utf-8")
