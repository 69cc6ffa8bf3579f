"""Domain correction of ASR transcripts: traditional → simplified, then homophone repair by pinyin.

Whisper base hears commands well but writes the wrong characters for them
(然后 → 燃後, 米 → 迷, 站住 → 珍珠). The fix matches the transcript against the
command lexicon by sound: every span that sounds like a lexicon term (same
syllables up to confusable initials/finals and tones) is rewritten as that term;
a dynamic programme picks the cheapest cover of the whole transcript, so exact
lexicon words hold their place and near-homophones are replaced only where the
sound is close. A clause said by itself that sounds like 不对, 停下 or 继续 is that
word first, even a common word (部队，是a307). Terms come from the language package's lexicon
(``interaction/language/data/lexicon.json``, read-only), the place lexicon
(``planning.world.load_places()``) and numeral × unit pairs; thresholds and the
confusion table are in ``data/correction.json``.
"""
from __future__ import annotations

import json
import re
import threading
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Iterable, Optional

import opencc
from pypinyin import Style, lazy_pinyin

from interaction.language.lexicon import room_codes

from .settings import DATA_DIR, PACKAGE_DIR

LANGUAGE_LEXICON = PACKAGE_DIR.parent / "language" / "data" / "lexicon.json"
CORRECTION_DATA = DATA_DIR / "correction.json"

_INITIALS = ("zh", "ch", "sh", "b", "p", "m", "f", "d", "t", "n", "l", "g", "k", "h",
             "j", "q", "x", "r", "z", "c", "s", "y", "w")
_Y_FINALS = {"i": "i", "a": "ia", "e": "ie", "ao": "iao", "ou": "iou", "an": "ian", "ang": "iang",
             "in": "in", "ing": "ing", "ong": "iong", "u": "v", "ue": "ve", "uan": "van", "un": "vn",
             "o": "io"}
_W_FINALS = {"u": "u", "a": "ua", "o": "uo", "ai": "uai", "ei": "uei", "an": "uan", "en": "uen",
             "ang": "uang", "eng": "ueng"}
_CJK = re.compile(r"[\u3400-\u9fff]")
_CJK_TERM = re.compile(r"^[\u3400-\u9fff]+$")
_t2s = opencc.OpenCC("t2s")
_ZERO_CN = re.compile(r"(?<![\d零一二两三四五六七八九十百点.])零([一二三四五六七八九]+)(?=米|毫米|厘米|公尺)")
_ZERO_DIGIT = re.compile(r"(?<![\d.])0[-‐–—]?(\d+)(?=米|毫米|厘米|公尺)")
_ZHE = re.compile(r"(?<![显卓昭土巨原名编论])著(?![名作称述书录者])")
_t2s_lock = threading.Lock()
_CLAUSE_PIECE = re.compile(r"([^，。、！？,;；:：\s]*)([，。、！？,;；:：\s]+|$)")
_DIGIT_NUMBER = re.compile(r"\d+(?:\.\d+)?")
_CN_DIGITS = "零一二三四五六七八九"


def _as_digits(s: str) -> str:
    """Digits read one by one, in either script, as ASCII digits (三零七 -> 307, 0五 -> 05)."""
    return "".join(c if c.isdigit() else str(_CN_DIGITS.index(c)) for c in s)


@dataclass(frozen=True)
class Syllable:
    """One toneless-split pinyin syllable: initial ('' for none), final (y/w folded in), tone 1–5."""

    initial: str
    final: str
    tone: int

    @property
    def toneless(self) -> str:
        return self.initial + self.final


@lru_cache(maxsize=4096)
def split_syllable(tone3: str) -> Optional[Syllable]:
    """``zhuang4`` → Syllable('zh', 'uang', 4); y/w spellings folded into their finals
    (``wu3`` → ('', 'u', 3), ``yan2`` → ('', 'ian', 2)); None for a non-syllable."""
    if not tone3 or not tone3[-1].isdigit():
        return None
    body, tone = tone3[:-1].replace("ü", "v"), int(tone3[-1])
    initial = next((i for i in _INITIALS if body.startswith(i) and len(body) > len(i)), "")
    final = body[len(initial):]
    if initial == "y":
        initial, final = "", _Y_FINALS.get(final, "i" + final)
    elif initial == "w":
        initial, final = "", _W_FINALS.get(final, "u" + final)
    elif initial in ("j", "q", "x") and final.startswith("u"):
        final = "v" + final[1:]
    final = {"iu": "iou", "ui": "uei", "un": "uen"}.get(final, final)
    return Syllable(initial, final, tone)


def syllables(text: str) -> list[Optional[Syllable]]:
    """One entry per character of ``text``: its syllable in context (phrase-aware, so 行 in 行走 and
    in 银行 differ), or None for anything that is not a Chinese character."""
    out: list[Optional[Syllable]] = []
    for ch, py in zip(text, _char_pinyin(text)):
        out.append(split_syllable(py) if _CJK.match(ch) else None)
    return out


def _char_pinyin(text: str) -> list[str]:
    items = lazy_pinyin(text, style=Style.TONE3, neutral_tone_with_five=True,
                        errors=lambda s: ["" for _ in s])
    # Non-CJK runs come back one item per character with the callback above, so
    # the list aligns with the text; guard anyway so a library change cannot shift it.
    if len(items) != len(text):
        items = [(lazy_pinyin(c, style=Style.TONE3, neutral_tone_with_five=True,
                              errors=lambda s: [""]) or [""])[0] for c in text]
    return items


def _coda(final: str) -> str:
    return "ng" if final.endswith("ng") else ("n" if final.endswith("n") else "")


class PinyinDistance:
    """Distance in [0, 1] between two syllables, from the confusion table and costs in correction.json."""

    def __init__(self, data: dict):
        self.costs = data["costs"]
        self.confusable = {frozenset(p) for p in data["initial_confusions"]}
        self.final_confusable = {frozenset(p) for p in data.get("final_confusions", ())}
        self.similar = {frozenset(p) for p in data.get("initial_similar", ())}

    @lru_cache(maxsize=65536)
    def __call__(self, a: Syllable, b: Syllable) -> float:
        c = self.costs
        if a.initial == b.initial:
            d = 0.0
        elif frozenset((a.initial, b.initial)) in self.confusable:
            d = c["initial_confusable"]
        elif frozenset((a.initial, b.initial)) in self.similar:
            d = c["initial_similar"]
        else:
            d = c["initial_other"]
        if a.final != b.final:
            if {_coda(a.final), _coda(b.final)} == {"n", "ng"} and a.final.rstrip("gn") == b.final.rstrip("gn"):
                d += c["final_coda"]
            elif frozenset((a.final, b.final)) in self.final_confusable:
                d += c["final_confusable"]
            elif _coda(a.final) == _coda(b.final):
                d += c["final_nucleus"]
            else:
                d += c["final_other"]
        if a.tone != b.tone:
            d += c["tone"]
        return min(d, 1.0)


@dataclass(frozen=True)
class Term:
    text: str
    category: str
    sylls: tuple[Syllable, ...]


@dataclass(frozen=True)
class Correction:
    """One replacement made: the span heard, the term written, why (category) and how far it sounded."""

    start: int
    heard: str
    written: str
    category: str
    distance: float

    def to_json(self) -> dict:
        return {"start": self.start, "heard": self.heard, "written": self.written,
                "category": self.category, "distance": round(self.distance, 3)}


@dataclass
class CorrectionResult:
    text: str
    raw: str
    corrections: list[Correction] = field(default_factory=list)


def _strings(node, category: str) -> Iterable[tuple[str, str]]:
    """Every string in a nested JSON lexicon (values, and the keys of word→value maps), with the
    top-level section it came from as its category."""
    if isinstance(node, str):
        yield node, category
    elif isinstance(node, list):
        for v in node:
            yield from _strings(v, category)
    elif isinstance(node, dict):
        for k, v in node.items():
            if k.startswith("_"):
                continue
            if isinstance(v, str) and _CJK_TERM.match(k):
                yield k, category
            yield from _strings(v, category)


def language_terms(path: Path = LANGUAGE_LEXICON) -> list[tuple[str, str]]:
    """(word, category) pairs from the language package's lexicon; empty when it is not there yet."""
    if not path.exists():
        return []
    data = json.loads(path.read_text(encoding="utf-8"))
    out = []
    for section, node in data.items():
        if section.startswith("_"):
            continue
        out.extend(_strings(node, section))
    return out


def place_terms() -> list[tuple[str, str]]:
    from planning.world import load_places

    return [(n, "places") for p in load_places() for n in p.names]


def gait_terms(readings: dict[str, list[str]]) -> list[tuple[str, str]]:
    """The gaits of interaction.command as spoken: 3+3 → 三加三, 2+4 → 二加四 / 两加四."""
    from interaction.command import GAITS

    out = []
    for gait in GAITS:
        a, b = gait.split("+")
        out += [(x + "加" + y, "gaits") for x in readings.get(a, []) for y in readings.get(b, [])]
    return out


class Corrector:
    """The lexicon, indexed by length and by (position, toneless syllable), and the correction rules."""

    def __init__(self, lexicon_path: Path = LANGUAGE_LEXICON, data_path: Path = CORRECTION_DATA):
        self.data = json.loads(data_path.read_text(encoding="utf-8"))
        self.distance = PinyinDistance(self.data)
        self.tone_cost = float(self.data["costs"]["tone"])
        self.strict_categories = set(self.data.get("max_mean_distance_by_category", {}))
        self.clause_verb_max = float(self.data.get("clause_verb_max_distance", self.data["costs"]["tone"]))
        self.numerals = tuple(self.data["numerals"])
        self.units = tuple(sorted(self.data["units"], key=len, reverse=True))
        words = language_terms(lexicon_path) + place_terms()
        words += [(n + u, "numbers") for n in self.numerals for u in self.units]
        words += [(u, "units") for u in self.units if len(u) > 1]
        words += gait_terms(self.data["gait_digit_readings"])
        self.terms: dict[str, Term] = {}
        # One-character words are never rewritten (too ambiguous alone) but are cheaper to keep.
        self.known_chars = {w for w, _ in words if len(w) == 1 and _CJK_TERM.match(w)} | set(self.numerals)
        for text, category in words:
            if len(text) < 2 or not _CJK_TERM.match(text) or text in self.terms:
                continue
            sylls = syllables(text)
            if all(sylls):
                self.terms[text] = Term(text, category, tuple(sylls))
        self.index: dict[tuple[int, int, str], list[Term]] = {}
        for t in self.terms.values():
            for j, s in enumerate(t.sylls):
                self.index.setdefault((len(t.text), j, s.toneless), []).append(t)
        self.lengths = sorted({len(t) for t in self.terms})
        self.rooms = room_codes()       # interaction.language.lexicon: 506 → a506
        self.single_verbs = [(w, syllables(w)[0]) for w, cat in words
                             if cat == "verbs" and len(w) == 1 and _CJK_TERM.match(w)]
        self.connectors = sorted({w for w, cat in words if cat == "connectors"}, key=len, reverse=True)
        self.object_terms = sorted({w for w, cat in words if cat in ("objects", "uses") and len(w) > 1})
        # what a clause says before a number the robot is to walk, turn or wait by (前进, 左, 走)
        self.motion_words = sorted({w for w, cat in words if cat in ("verbs", "directions", "speeds")
                                    and _CJK_TERM.match(w)}, key=len, reverse=True)
        self.unit_sylls = [(u, syllables(u)[0]) for u in self.units if len(u) == 1]
        # 不对 heard as 部队: a clause that is one of these words by its sound is that word
        self.whole_clause = {}
        for w in self.data.get("whole_clause_words", ()):
            sylls = syllables(w)
            if all(sylls):
                self.whole_clause.setdefault(tuple(s.toneless for s in sylls), w)
        self.numeral_by_sound = {}
        for n in self.numerals:
            s = syllables(n)[0]
            self.numeral_by_sound.setdefault(s.toneless, n)

    def threshold(self, length: int, category: str) -> float:
        """Largest mean syllable distance at which a span of ``length`` is rewritten as a term."""
        by_category = self.data.get("max_mean_distance_by_category", {})
        if category in by_category:
            return float(by_category[category])
        table = self.data["max_mean_distance"]
        return float(table.get(str(length), table["default"]))

    def correct(self, raw: str) -> CorrectionResult:
        """Simplify, repair homophones and room codes; returns the corrected text, the raw text and the
        list of replacements made."""
        text = normalise(raw)
        # Room codes first: the spoken letter (诶/为) must not be taken for part of a word.
        text = self._rooms_pass(text)
        text, whole = self._whole_clause_pass(text)
        text, fixes = self._lexicon_pass(text)
        fixes = whole + fixes
        text, first = self._clause_verb_pass(text)
        text, more = self._numbers_pass(text)
        more = first + more
        return CorrectionResult(text=text, raw=raw, corrections=sorted(fixes + more, key=lambda c: c.start))

    def _unit_at(self, text: str, i: int) -> str:
        """The unit (longest first) that ``text`` has at ``i``, or ''."""
        return next((u for u in self.units if text.startswith(u, i)), "")

    def _is_number_char(self, ch: str) -> bool:
        return ch.isdigit() or ch in self.numerals

    def coverage(self, text: str) -> float:
        """Share of the Chinese characters of ``text`` that lie in lexicon words (greedy longest
        match; a one-character lexicon word counts half, being weaker evidence): how much a
        transcript reads like a command."""
        n_cjk = sum(1 for c in text if _CJK.match(c))
        if n_cjk == 0:
            return 0.0
        covered, i, longest = 0, 0, max(self.lengths, default=1)
        while i < len(text):
            # 5米 reads as much like a command as 五米 (a numeral × unit term): Whisper writes either.
            if (m := _DIGIT_NUMBER.match(text, i)) and (unit := self._unit_at(text, m.end())):
                covered += len(unit)
                i = m.end() + len(unit)
                continue
            for length in range(min(longest, len(text) - i), 1, -1):
                if text[i:i + length] in self.terms:
                    covered += length
                    i += length
                    break
            else:
                # 点 between numerals is part of the number (零点三), as known as they are
                point = text[i] == "点" and 0 < i < len(text) - 1 and all(
                    self._is_number_char(c) for c in (text[i - 1], text[i + 1]))
                covered += 1.0 if point else 0.5 * (text[i] in self.known_chars)
                i += 1
        return covered / n_cjk

    def _lexicon_pass(self, text: str) -> tuple[str, list[Correction]]:
        n = len(text)
        syl = syllables(text)
        keep_other = float(self.data["keep_cost"])
        keep_known = float(self.data["keep_cost_known_char"])
        bonus = float(self.data.get("non_word_bonus", 0.0))
        inf = float("inf")
        best = [inf] * (n + 1)
        back: list[Optional[tuple[int, Optional[Term], float]]] = [None] * (n + 1)
        best[0] = 0.0
        protect = self.data.get("protect_words", {})
        no_cut = _inner_positions(text, int(protect.get("cross_freq", 0)), self.numerals) if protect else set()
        whole_freq = int(protect.get("whole_freq", 0)) or None
        margin = float(self.data.get("replace_margin", 0.0))
        moved = self._after_motion(text)
        cross_freq = int(protect.get("cross_freq", 0)) if protect else 0
        for i in range(n):
            if best[i] == inf:
                continue
            keep = keep_known if text[i] in self.known_chars else keep_other
            if best[i] + keep < best[i + 1]:
                best[i + 1], back[i + 1] = best[i] + keep, (i, None, 0.0)
            if syl[i] is None:
                continue
            for length in self.lengths:
                j = i + length
                if j > n or any(s is None for s in syl[i:j]):
                    break
                span = text[i:j]
                all_known = all(c in self.known_chars for c in span)
                locked = i in no_cut or j in no_cut or (whole_freq is not None and _word_freq(span) >= whole_freq)
                # 九点 is a word of its own: a numeral's word may become another number (三部 → 三步),
                # not a place's word (酒店)
                numeral_word = span[0] in self.numerals and cross_freq and _word_freq(span) >= cross_freq
                seen: set[str] = set()
                for k in range(length):
                    for term in self.index.get((length, k, syl[i + k].toneless), ()):
                        if term.text in seen:
                            continue
                        seen.add(term.text)
                        if term.text != span and locked:
                            continue
                        if numeral_word and term.text != span and term.category not in ("numbers", "units", "gaits"):
                            continue
                        if term.category == "numbers" and not moved[i] and not any(
                                a == b for a, b in zip(span, term.text)):
                            continue    # 我就不去了 is no 九步: a number heard whole wrong follows a motion
                        d = 0.0 if term.text == span else sum(
                            self.distance(a, b) for a, b in zip(syl[i:j], term.sylls))
                        if term.category == "units" and d > 0 and not (i > 0 and self._is_number_char(text[i - 1])):
                            continue  # a unit is only heard after a number
                        limit = self.threshold(length, term.category) * length
                        room = 0.0 if term.category in self.strict_categories else bonus * length
                        if d > limit + 1e-9 and (d > limit + room + 1e-9 or _is_word(span)):
                            continue
                        # Longer terms win ties: one long match is more evidence than two short ones.
                        # Characters that are all lexicon words already (去看) are kept on a tie.
                        tie = margin if d > 0 and all_known else 0.0
                        cost = best[i] + d + tie - 1e-3 * length
                        if cost < best[j]:
                            best[j], back[j] = cost, (i, term, d)
        pieces: list[str] = []
        fixes: list[Correction] = []
        j = n
        while j > 0:
            i, term, d = back[j]
            span = text[i:j]
            if term is None:
                pieces.append(span)
            else:
                pieces.append(term.text)
                if term.text != span:
                    fixes.append(Correction(i, span, term.text, term.category, d))
            j = i
        return "".join(reversed(pieces)), list(reversed(fixes))

    def _whole_clause_pass(self, text: str) -> tuple[str, list[Correction]]:
        """A clause said by itself that sounds just like 不对, 停下, 继续… (``whole_clause_words``) is
        that word. Such a clause is never a thing or a place of a command, so a common word heard in
        its place (部队，是a307) is put right, which the lexicon pass would protect."""
        if not self.whole_clause:
            return text, []
        pieces, fixes = [], []
        for m in _CLAUSE_PIECE.finditer(text):
            clause, start = m.group(1), m.start(1)
            sylls = syllables(clause) if clause else []
            word = self.whole_clause.get(tuple(s.toneless for s in sylls)) if sylls and all(sylls) else None
            if word and word != clause:
                d = sum(self.distance(a, b) for a, b in zip(sylls, syllables(word)))
                fixes.append(Correction(start, clause, word, "whole_clause", d))
                clause = word
            pieces.append(clause + m.group(2))
        return "".join(pieces), fixes

    def _after_motion(self, text: str) -> list[bool]:
        """For each position of ``text``: whether its clause has said a motion word (a verb, a
        direction, a speed of the lexicon) before it, so that a number may follow; everywhere,
        when there is no language lexicon to know them by."""
        if not self.motion_words:
            return [True] * (len(text) + 1)
        ends = set()
        for w in self.motion_words:
            start = text.find(w)
            while start >= 0:
                ends.add(start + len(w))
                start = text.find(w, start + 1)
        out, seen = [], False
        for i, ch in enumerate(text):
            seen = seen or i in ends
            out.append(seen)
            if ch in "，。、！？,;；:：\n" or ch.isspace():
                seen = False
        out.append(seen)
        return out

    def _clause_verb_pass(self, text: str) -> tuple[str, list[Correction]]:
        """A clause opens with its verb; a first character that sounds like a one-character verb
        (区 → 去, 虚 → 去) is that verb, unless it starts an ordinary word (今天 stays, not 进天)."""
        chars = list(text)
        fixes: list[Correction] = []
        syl = syllables(text)
        starts = {0} | {m.end() for m in re.finditer(r"[，。、！？,;；:：\s]", text)}
        for c in self.connectors:
            starts |= {m.end() for m in re.finditer(re.escape(c), text)}
        clause_starts = set(starts)
        # A character just before a thing the robot handles is in a verb's place too (哪易燃物 →
        # 拿易燃物), but with less evidence than a clause start: only a tone may differ there.
        before_object: set[int] = set()
        for term in self.object_terms:
            before_object |= {m.start() - 1 for m in re.finditer(re.escape(term), text) if m.start() > 0}
        starts |= before_object
        for i in sorted(starts):
            if i < 0 or i >= len(chars) - 1 or syl[i] is None or chars[i] in self.known_chars:
                continue
            if _starts_word(text, i):
                continue
            near = [(self.distance(syl[i], vs), verb) for verb, vs in self.single_verbs]
            limit = self.clause_verb_max if i not in before_object or i in clause_starts else self.tone_cost
            near = [(d, verb) for d, verb in near if d <= limit + 1e-9]
            if near:
                # Between verbs that sound alike (去/取), the commoner word is the likelier one.
                d, verb = min(near, key=lambda dv: (dv[0], -_word_freq(dv[1])))
                fixes.append(Correction(i, chars[i], verb, "verbs", d))
                chars[i] = verb
        return "".join(chars), fixes

    def _numbers_pass(self, text: str) -> tuple[str, list[Correction]]:
        """A unit misheard after a number (5迷 → 5米), a numeral misheard before a unit (物米 → 五米)."""
        chars = list(text)
        fixes: list[Correction] = []
        syl = syllables(text)
        is_num = [c.isdigit() or c in self.numerals for c in chars]
        for i in range(1, len(chars)):
            if not is_num[i - 1] or syl[i] is None or chars[i] in self.numerals:
                continue
            if any(text.startswith(u, i) for u in self.units):
                continue
            for unit, us in self.unit_sylls:
                d = self.distance(syl[i], us)
                if d <= 0.2:
                    fixes.append(Correction(i, chars[i], unit, "units", d))
                    chars[i] = unit
                    break
        text = "".join(chars)
        syl = syllables(text)
        for i in range(len(chars) - 1):
            if is_num[i] or syl[i] is None or i > 0 and is_num[i - 1]:
                continue
            if not any(text.startswith(u, i + 1) for u in self.units) or any(text.startswith(u, i) for u in self.units):
                continue
            numeral = self.numeral_by_sound.get(syl[i].toneless)
            if numeral and numeral != chars[i]:
                fixes.append(Correction(i, chars[i], numeral, "numbers", self.distance(syl[i], syllables(numeral)[0])))
                chars[i] = numeral
        text = "".join(chars)
        # A number that opens with zero is a decimal whose 点 Whisper dropped (零点三米每秒 ->
        # 零三米每秒, 0.5 -> 05 or 0-5): Mandarin says no other number that way.
        # A speed in metres per second faster than any operator asks for (0.5: the robot walks
        # up to 0.2) was said with one more zero (零点零五): that is the reading taken.
        top = float(self.data.get("speed_max_m_s", 0.3))
        for pattern, point, zero in ((_ZERO_CN, "零点", "零"), (_ZERO_DIGIT, "0.", "0")):
            for m in reversed(list(pattern.finditer(text))):
                digits = m.group(1)
                value = float("0." + _as_digits(digits))
                if text.startswith("米每秒", m.end()) and value > top:
                    digits = zero + digits
                fixes.append(Correction(m.start(), m.group(0), point + digits, "numbers", 0.0))
                text = text[:m.start()] + point + digits + text[m.end():]
        return text, fixes

    def _rooms_pass(self, text: str) -> str:
        """Room codes as heard (A506, 诶五零六, 三百零六房间, 506房间) → the place lexicon's code (a506)."""
        from interaction.language.numbers import cn_int

        def room_number(m: re.Match) -> str:
            # A room's number read as one number (三百零六房间): its digits, when it is a room.
            value = cn_int(m.group(1))
            return str(value) if value is not None and str(value) in self.rooms else m.group(0)

        text = re.sub(r"(?<![\d零一二三四五六七八九十百])([一二三四五六七八九]百零?[一二三四五六七八九十]{0,2})(?=号?房间|室|号房)",
                      room_number, text)
        text = re.sub(r"(?<![\d零一二三四五六七八九])([零一二三四五六七八九]{3,4})(?=号?房间|室|号房)",
                      lambda m: _as_digits(m.group(1)), text)

        letter_finals = set(self.data.get("letter_finals", ()))
        letter_ei = set(self.data.get("letter_initials_ei", ()))

        def is_letter(ch: str) -> bool:
            if ch.isascii():
                return ch.isalpha()
            syl = syllables(ch)[0]
            return syl is not None and syl.final in letter_finals and (
                syl.initial == "" or (syl.final == "ei" and syl.initial in letter_ei))

        def lead_code(m: re.Match) -> str:
            # The spoken letter before a room's number, wherever it stands (去雷三零七, 新主楼为503):
            # the number must be a room of the place lexicon.
            code = self.rooms.get(_as_digits(m.group(2)))
            return code if code and is_letter(m.group(1)) else m.group(0)

        text = re.sub(r"([a-zA-Z\u3400-\u9fff])\s*(\d{3,4}|[零一二三四五六七八九]{3,4})(?![\d零一二三四五六七八九])",
                      lead_code, text)

        def fix(m: re.Match) -> str:
            lead, digits = m.group(1) or "", m.group(2)
            code = self.rooms.get(digits)
            if code is None:
                return m.group(0)
            return code if not lead or is_letter(lead) else lead + code

        text = re.sub(r"([a-zA-Z\u3400-\u9fff]?)\s*(\d{3,4})(?=\s*(?:号?房间|室|号房))", fix, text)
        return re.sub(r"(房间)\s*([a-zA-Z]?)\s*(\d{3,4})",
                      lambda m: m.group(1) + self.rooms.get(m.group(3), m.group(2) + m.group(3)), text)


_jieba_ready = threading.Lock()


def _jieba():
    """jieba, initialised once (its dictionary loads in about a second)."""
    import logging

    import jieba

    with _jieba_ready:
        if not jieba.dt.initialized:
            jieba.setLogLevel(logging.WARNING)
            jieba.initialize()
    return jieba


def _word_freq(word: str) -> int:
    return _jieba().get_FREQ(word) or 0


@lru_cache(maxsize=8192)
def _is_word(span: str) -> bool:
    """Whether ``span`` is a word in jieba's general dictionary."""
    return bool(_jieba().get_FREQ(span))


def _inner_positions(text: str, min_freq: int, numerals: Iterable[str] = ()) -> set[int]:
    """Positions strictly inside a word of jieba's dictionary with at least ``min_freq``
    (a replacement may not start or end there); words opening with a numeral are exempt."""
    jieba = _jieba()
    inner: set[int] = set()
    pos = 0
    skip = set(numerals)
    for token in jieba.cut(text, HMM=False):
        if len(token) > 1 and token[0] not in skip and (jieba.get_FREQ(token) or 0) >= min_freq:
            inner.update(range(pos + 1, pos + len(token)))
        pos += len(token)
    return inner


def _starts_word(text: str, i: int) -> bool:
    """Whether ``text[i]`` opens a word of two or more characters in jieba's general dictionary."""
    jieba = _jieba()
    return any(jieba.get_FREQ(text[i:i + n]) for n in (2, 3, 4) if i + n <= len(text))


_WIDE_DIGITS = re.compile(r"[\uff10-\uff19]+")
_MEASURE_NEXT = re.compile(r"[米度秒步号条分厘毫公°点.十百千]")


def _wide_digit_marks(text: str) -> str:
    """Whisper base writes a lone full-width digit where a pause falls (保持半分钟１检查, 右转１右转１)
    and before a number it then writes in ASCII (右转１20°, 房间１A307). A full-width run before
    ASCII digits or letters, or at the end, is dropped; one between words is the comma it stands for;
    one that is a number (before a unit, after a digit: 走５米) stays."""
    def mark(m: re.Match) -> str:
        before = text[:m.start()].rstrip()[-1:]
        after = text[m.end():].lstrip()[:1]
        if after and after.isascii() and after.isalnum():
            return ""
        if _MEASURE_NEXT.match(after) or (before.isascii() and before.isdigit()):
            return m.group(0)
        if not after or after in "，。！？,.!?、；;：:":
            return ""
        return "，" if before else ""

    return _WIDE_DIGITS.sub(mark, text)


def normalise(raw: str) -> str:
    """Traditional → simplified, full-width ASCII → half-width, spaces between Chinese removed,
    ASCII sentence punctuation → Chinese."""
    with _t2s_lock:
        text = _t2s.convert(raw)
    # OpenCC keeps 著, a simplified character too (著名); after a verb it is the particle 着
    # (接著 -> 接着, 沿著 -> 沿着), which is what a command means.
    text = _ZHE.sub("着", text)
    text = _wide_digit_marks(text)
    text = "".join(chr(ord(c) - 0xFEE0) if 0xFF10 <= ord(c) <= 0xFF5A else c for c in text)
    text = re.sub(r"(?<=[\u3400-\u9fff])\s+(?=[\u3400-\u9fff\d])|(?<=\d)\s+(?=[\u3400-\u9fff])", "", text)
    text = re.sub(r"(?<=\d)\s*°", "度", text)
    text = text.replace(",", "，").replace("?", "？").replace("!", "！").replace("\ufffd", "")
    return text.strip()


_corrector: Optional[Corrector] = None
_corrector_lock = threading.Lock()


def corrector() -> Corrector:
    """The shared Corrector, built once (reads the lexicons on first use)."""
    global _corrector
    with _corrector_lock:
        if _corrector is None:
            _corrector = Corrector()
        return _corrector


def correct(raw: str) -> CorrectionResult:
    """Correct one transcript against the domain lexicon (see module docstring)."""
    return corrector().correct(raw)
