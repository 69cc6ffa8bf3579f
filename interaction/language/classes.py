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
    utt.lexicon = lexicon.match(utt.clean, utt.breaks)
    spans = [Span(m.start, m.end, _cls(m), utt.clean[m.start:m.end], m.value, dict(m.info))
             for m in utt.lexicon if m.cls != "stop"]
    return disambiguate(spans, lexicon)


def _cls(m: Match) -> str:
    return m.cls


_SPEED_VERBS = {"IncreaseSpeed": "fast", "ReduceSpeed": "slow"}


def disambiguate(spans: list[Span], lexicon: Lexicon) -> list[Span]:
    """上/下/前面… are a direction after 向/往/朝 and a locative after a noun; 快点 next to a
    motion verb is its speed, not the IncreaseSpeed verb."""
    for i, s in enumerate(spans):
        if s.cls == "v2" and s.value in _SPEED_VERBS:
            seg = _segment_has_v1(spans, i)
            if seg:
                s.cls, s.value = "ve", {"level": _SPEED_VERBS[s.value]}
    for i, s in enumerate(spans):
        prev = spans[i - 1] if i else None
        nxt = spans[i + 1] if i + 1 < len(spans) else None
        # 前进2米后左转: 后 between an action and the next verb means "after", not backward.
        if s.cls == "dir" and s.text == "后" and prev is not None and prev.cls != "pre" and \
                nxt is not None and nxt.cls in ("v1", "v2", "pre", "dir", "use", "ve"):
            s.cls, s.value = "cj", "后"
            continue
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


_WEAK = ("loc", "obj", "o", "dir", "dis_s", "dis_g")
_OBJECT_VERBS = ("PickUp", "TakeOut", "Cut", "Clamp", "PutDown", "Observe", "Loosen", "PutUp", "Take")


def _segment_has_v1(spans: list[Span], i: int) -> bool:
    """Whether the punctuation/connector-delimited stretch around span i holds a v1 verb
    right next to it (only modifiers between)."""
    for step in (-1, 1):
        j = i + step
        while 0 <= j < len(spans) and spans[j].cls in ("ve", "dir", "pre", "o", "dis", "ang", "dem"):
            j += step
        if 0 <= j < len(spans) and spans[j].cls == "v1" and not (step == -1 and j < i - 1 and
                                                                   spans[j + 1].cls == "dis"):
            return True
    return False


def pos_nouns(utt: Utterance, spans: list[Span], lexicon: Lexicon) -> list[Span]:
    """Unknown nouns from jieba's POS where the lexicon is silent, typed by the place suffixes.

    A jieba noun that swallows weak lexicon pieces (信息中心 ⊃ 中, 工具箱 ⊃ 工具) is one
    noun; an uncovered run after an object-taking verb, 把 or 的 is an object even
    when jieba calls it a verb (拿出锁头/v).
    """
    spans = _absorb(utt, spans, lexicon)
    covered = [False] * len(utt.clean)
    for s in spans:
        for k in range(s.start, s.end):
            covered[k] = True
    extra: list[Span] = []
    for w, pos, a, b in utt.tokens:
        if any(covered[a:b]) or not HAN.search(w):
            continue
        # An adjective glued to a known object is part of its name (可疑包裹).
        before_obj = pos in ("a", "ad") and any(s.start == b and s.cls == "obj" for s in spans)
        if pos.startswith(NOUN_POS) or pos in ("vn", "an", "s", "b") or before_obj:
            a, b = _trim(utt.clean, a, b)
            if b > a:
                extra.append(_noun_span(utt.clean, a, b, lexicon, "pos"))
                for k in range(a, b):
                    covered[k] = True
    merged = sorted(spans + extra, key=lambda s: s.start)
    extra = []
    for k, s in enumerate(merged):
        after_obj_verb = (s.cls == "v1" and s.value in _OBJECT_VERBS) or \
            (s.cls == "pre" and s.value == "ba") or (s.cls == "o" and s.value == "de") or \
            (s.cls == "dem" and len(s.text) == 2 and s.text[1] not in "边里儿")
        if not after_obj_verb:
            continue
        a = s.end
        b = a
        while b < len(utt.clean) and not covered[b] and HAN.match(utt.clean[b]):
            b += 1
        a, b = _trim(utt.clean, a, b)
        if b - a >= 1 and (b - a >= 2 or b == len(utt.clean)):
            extra.append(_noun_span(utt.clean, a, b, lexicon, "pos"))
            for j in range(a, b):
                covered[j] = True
    merged = glue_compass(sorted(merged + extra, key=lambda s: s.start), utt, lexicon)
    return merge_nouns(merged, utt.clean, lexicon)


def _trim(text: str, a: int, b: int) -> tuple[int, int]:
    while a < b and text[a] in _NOT_NOUN:
        a += 1
    while b > a and text[b - 1] in _NOT_NOUN:
        b -= 1
    return a, b


def _absorb(utt: Utterance, spans: list[Span], lexicon: Lexicon) -> list[Span]:
    """jieba nouns that strictly contain only weak lexicon pieces replace those pieces."""
    out = list(spans)
    for w, pos, a, b in utt.tokens:
        if len(w) < 2 or not pos.startswith(NOUN_POS) or not HAN.search(w):
            continue
        inside = [s for s in out if s.start < b and s.end > a]
        if not inside or any(s.start < a or s.end > b for s in inside):
            continue
        if len(inside) == 1 and inside[0].start == a and inside[0].end == b:
            continue
        if all((s.cls in _WEAK or (s.cls == "v1" and len(s.text) == 1 and s.start > a and len(w) >= 3))
               and not s.info.get("room") for s in inside) and \
                any(s.cls in ("obj", "dis_s", "dis_g", "loc", "dir") for s in inside) and \
                not all(s.cls in ("dis_s", "dis_g") for s in inside) and \
                not (inside[-1].cls == "loc" and inside[-1].end == b):
            out = [s for s in out if s not in inside]
            out.append(_noun_span(utt.clean, a, b, lexicon, "pos"))
    out.sort(key=lambda s: s.start)
    return out


def glue_compass(out: list[Span], utt: Utterance, lexicon: Lexicon) -> list[Span]:
    """东广场: a bare compass word glued to a noun (not after 向/往/朝) is part of its name."""
    res: list[Span] = []
    for s in out:
        if res and s.cls in NOUNS and res[-1].cls == "dir" and res[-1].end == s.start and \
                len(res[-1].text) == 1 and res[-1].text in "东南西北" and \
                not (len(res) >= 2 and res[-2].cls == "pre" and res[-2].value == "toward"
                     and res[-2].end == res[-1].start):
            d = res.pop()
            s = _noun_span(utt.clean, d.start, s.end, lexicon, "pos")
        res.append(s)
    return res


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
