"""Stage 2a without learning: layer-1 classes from lexicon facts and jieba POS.

This is the lexicon floor of the cascade: the CRF layer 1 may add classes
where the lexicon is silent (unknown objects and places), never remove one the
lexicon found.
"""
from __future__ import annotations

from .lexicon import Lexicon, Match
from .preprocess import HAN
from .utterance import Span, Utterance

NOUN_POS = ("n", "nr", "ns", "nt", "nz", "ng", "nrt", "nrfg", "eng")
NOUNS = ("obj", "dis_s", "dis_g")
# Characters that never start or end an unknown noun (particles, measure words, verbs of being).
_NOT_NOUN = set("的了着过在是有和与或及把将被从到向往朝用以给让一个这那些么呢吗吧啊呀")


def lexicon_spans(utt: Utterance, lexicon: Lexicon) -> list[Span]:
    """Spans for every lexicon fact in the cleaned text (stop words are gone already)."""
    utt.lexicon = lexicon.match(utt.clean)
    spans = [Span(m.start, m.end, _cls(m), utt.clean[m.start:m.end], m.value, dict(m.info))
             for m in utt.lexicon if m.cls != "stop"]
    return disambiguate(spans, lexicon)


def _cls(m: Match) -> str:
    return m.cls


def disambiguate(spans: list[Span], lexicon: Lexicon) -> list[Span]:
    """上/下/前面… are a direction after 向/往/朝 and a locative after a noun."""
    for i, s in enumerate(spans):
        prev = spans[i - 1] if i else None
        adjacent = prev is not None and prev.end == s.start
        if s.cls == "dir" and s.text in lexicon.loc_words and adjacent and prev.cls in NOUNS:
            s.cls, s.value = "loc", lexicon.loc_words[s.text]
        elif s.cls == "loc" and s.text in lexicon.dir_words and adjacent and prev.cls == "pre" \
                and prev.value == "toward":
            s.cls, s.value = "dir", lexicon.dir_words[s.text]
        elif s.cls == "dir" and s.text not in lexicon.bare_dirs and len(s.text) <= 2 \
                and not (prev is not None and prev.cls in ("pre", "v1", "v2")) \
                and s.text in ("上", "下"):
            s.cls, s.value = "loc", lexicon.loc_words.get(s.text)
    return spans


def pos_nouns(utt: Utterance, spans: list[Span], lexicon: Lexicon) -> list[Span]:
    """Unknown nouns from jieba's POS where the lexicon is silent, typed by the place suffixes."""
    covered = [False] * len(utt.clean)
    for s in spans:
        for k in range(s.start, s.end):
            covered[k] = True
    extra: list[Span] = []
    for w, pos, a, b in utt.tokens:
        if any(covered[a:b]) or not HAN.search(w):
            continue
        if pos.startswith(NOUN_POS) or pos in ("vn", "an", "s", "b"):
            while a < b and utt.clean[a] in _NOT_NOUN:
                a += 1
            while b > a and utt.clean[b - 1] in _NOT_NOUN:
                b -= 1
            if b > a:
                extra.append(_noun_span(utt.clean, a, b, lexicon, "pos"))
    return merge_nouns(sorted(spans + extra, key=lambda s: s.start), utt.clean, lexicon)


def _noun_span(text: str, a: int, b: int, lexicon: Lexicon, source: str) -> Span:
    word = text[a:b]
    kind = lexicon.place_kind(word)
    cls = {"indoor": "dis_s", "outdoor": "dis_g"}.get(kind, "obj")
    return Span(a, b, cls, word, word, {}, source)


def merge_nouns(spans: list[Span], text: str, lexicon: Lexicon) -> list[Span]:
    """Adjacent unknown-noun + noun pieces are one noun (红色 + 按钮 → 红色按钮)."""
    out: list[Span] = []
    for s in spans:
        if out and s.cls in NOUNS and out[-1].cls in NOUNS and out[-1].end == s.start \
                and (out[-1].source != "lexicon" or s.source != "lexicon") \
                and not out[-1].info.get("room") and not s.info.get("room"):
            p = out.pop()
            word = text[p.start:s.end]
            kind = lexicon.place_kind(word)
            cls = s.cls if s.cls != "obj" else {"indoor": "dis_s", "outdoor": "dis_g"}.get(kind, "obj")
            s = Span(p.start, s.end, cls, word, word, {}, "pos")
        out.append(s)
    return out
