"""Gold per-character labels of a corpus record, aligned to the preprocessed text.

The corpus stores tokens over the raw text; the taggers see the cleaned text
(normalised, stop words removed). ``align`` applies the same cleaning to the
gold characters and returns the three layers' BMEWO tags, or None when the
record's tokens do not reproduce the cleaned text.
"""
from __future__ import annotations

import unicodedata
from dataclasses import dataclass
from typing import Optional

from .crf import bmewo
from .preprocess import _PUNCT_MAP
from .utterance import Span, Utterance


@dataclass
class Gold:
    l1: list[str]
    l2: list[str]
    l3: list[str]
    spans: list[Span]                  # gold layer-1 spans (class ``o`` kept for 的)
    chunk_of: list[int]                # chunk number per gold span (-1 outside chunks)
    relations: list[str]


def _norm_char(c: str) -> str:
    c = unicodedata.normalize("NFKC", c).lower().translate(_PUNCT_MAP)
    return "" if c.isspace() else c


def align(rec: dict, utt: Utterance) -> Optional[Gold]:
    chars: list[list] = []          # [char, token index]
    toks = [t for t in rec["tokens"] if t[1] != "stop"]
    if len(toks) == 1 and toks[0][1] == "o":
        # Talk, not an instruction: every character outside all classes, chunks and clauses.
        n = len(utt.clean)
        return Gold(["O"] * n, ["O"] * n, ["O"] * n, [], [], [])
    for ti, (text, cls, chunk, chunk_no, clause_no) in enumerate(toks):
        for c in text:
            n = _norm_char(c)
            for cc in n:
                chars.append([cc, ti])
    # collapse commas and strip them at the ends, as preprocessing does
    out: list[list] = []
    for c in chars:
        if c[0] == "," and (not out or out[-1][0] == ","):
            continue
        out.append(c)
    while out and out[-1][0] == ",":
        out.pop()
    if "".join(c[0] for c in out) != utt.clean:
        return None
    n = len(out)
    l1, l2, l3 = ["O"] * n, ["O"] * n, ["O"] * n
    spans: list[Span] = []
    chunk_of: list[int] = []

    def runs(key):
        res, start = [], 0
        for i in range(1, n + 1):
            if i == n or key(i) != key(start):
                res.append((start, i, key(start)))
                start = i
        return res

    for a, b, ti in runs(lambda i: out[i][1]):
        text, cls, chunk, chunk_no, clause_no = toks[ti]
        value = "de" if text == "的" else None
        spans.append(Span(a, b, cls, utt.clean[a:b], value, {}, "gold"))
        chunk_of.append(chunk_no)
        if cls != "o":
            for k, t in enumerate(bmewo(b - a, cls)):
                l1[a + k] = t
    for a, b, cn in runs(lambda i: toks[out[i][1]][3]):
        if cn >= 0:
            lab = toks[out[a][1]][2]
            for k, t in enumerate(bmewo(b - a, lab)):
                l2[a + k] = t
    for a, b, cl in runs(lambda i: toks[out[i][1]][4] if toks[out[i][1]][1] not in ("wj", "cj") else -1):
        if cl >= 0:
            for k, t in enumerate(bmewo(b - a, "CL")):
                l3[a + k] = t
    return Gold(l1, l2, l3, spans, chunk_of, list(rec.get("relations", [])))
