"""The language lexicon (``data/lexicon.json`` + the world's places) and its longest-match tagger.

The lexicon is data: verbs and their types, robot parts and tools, objects,
directions, speeds, stop words, demonstratives, mode-switch phrases. Places are
the ones ``planning.world.load_places()`` knows. ``Lexicon.match`` finds the
lexicon facts in a text (leftmost-longest), which every later stage may use as
features and which the cascade never overrides.
"""
from __future__ import annotations

import json
import re
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Any, Optional

from planning.world import load_places

from .numbers import find_quantities

DATA_DIR = Path(__file__).resolve().parent / "data"
LEXICON_PATH = DATA_DIR / "lexicon.json"

# Layer-1 word classes: the paper's Table 5, plus the number/unit, locative,
# demonstrative, connector and existence classes the spec needs.
CLASSES = ("v1", "v2", "obj", "dis", "dis_g", "dis_s", "use", "pre", "dir", "t", "fb", "ve",
           "wj", "ang", "loc", "dem", "cj", "ex", "o")

ROOM_CODE = re.compile(r"(?:(?:房间|号房间|房|室)\s*)?([a-z])\s*(\d{2,4})(?:号房间|号房|号室|房间|室|号)?")
# A bare number is a room only with a room word after it (302房间, 302室).
ROOM_NUMBER = re.compile(r"(\d{3,4})(?:号房间|号房|号室|房间|室)")
FLOOR = re.compile(r"[0-9零一二两三四五六七八九十]+(?:楼|层)")
PUNCT = set("，,。.！!？?；;：:、…~～—-\"'“”‘’（）()[]【】《》<> \t")


@lru_cache(maxsize=1)
def room_codes() -> dict[str, str]:
    """Digits → room code, for the codes of the place lexicon whose digits are unique (306 → a306):
    how a room said by its number alone (去306, ASR's 三零六房间) is known."""
    by_digits: dict[str, list[str]] = {}
    for p in load_places():
        m = re.fullmatch(r"([a-z])(\d{3,4})", p.name)
        if m:
            by_digits.setdefault(m.group(2), []).append(p.name)
    return {d: codes[0] for d, codes in by_digits.items() if len(codes) == 1}


@dataclass
class Match:
    """A lexicon fact over ``text[start:end]``: its class and normalised value."""
    start: int
    end: int
    cls: str
    value: Any = None
    info: dict = field(default_factory=dict)

    @property
    def text_len(self) -> int:
        return self.end - self.start


class Lexicon:
    """Word lists by class, read from JSON; ``match`` tags a text with them."""

    # When two entries of the same length start at the same character, the
    # earlier class here wins (a verb beats a speed word: 加速 is IncreaseSpeed).
    _PRIORITY = ("v2", "v1", "use", "dis_s", "dis_g", "obj", "fb", "ve", "dir", "loc", "dem",
                 "ex", "cj", "pre", "stop", "o")

    def __init__(self, path: Optional[Path] = None, places_path: Optional[str] = None):
        self.path = Path(path) if path else LEXICON_PATH
        raw = json.loads(self.path.read_text(encoding="utf-8"))
        self.raw = raw
        self.entries: dict[str, list[tuple[str, Any, dict]]] = {}
        self.verb_type: dict[str, str] = {}
        self.verb_info: dict[str, dict] = {}
        for vtype, spec in raw["verbs"].items():
            cls = "v2" if vtype in ("Change", "IncreaseSpeed", "IncreaseSpeedTo", "Stop",
                                    "ReduceSpeed", "ReduceSpeedTo") else "v1"
            for w in spec["words"]:
                info = {"relation": spec.get("relation_words", {}).get(w, spec.get("relation")),
                        "direction": spec.get("direction") or spec.get("direction_words", {}).get(w),
                        "use": spec.get("use_words", {}).get(w)}
                self._add(w, cls, vtype, info)
                self.verb_type[w] = vtype
        for level, words in raw["speed_words"].items():
            for w in words:
                self._add(w, "ve", {"level": level})
        for use, words in raw["uses"].items():
            for w in words:
                self._add(w, "use", use)
        for w in raw.get("both_limbs", []):     # 双手, 两只手: the left limb, and the right one with it
            self._add(w, "use", "left_limb", {"both": True})
        self.dir_words: dict[str, str] = {}
        for d, words in raw["directions"].items():
            for w in words:
                self.dir_words[w] = d
                self._add(w, "dir", d)
                for suf in raw["direction_suffix"]:
                    if not w.endswith("方") or suf != "方":
                        self._add(w + suf, "dir", d)
                        self.dir_words[w + suf] = d
        self.bare_dirs = set(raw["bare_directions"])
        for kind, words in raw["prepositions"].items():
            for w in words:
                self._add(w, "pre", kind)
        self.loc_words: dict[str, str] = {}
        for rel, words in raw["locatives"].items():
            for w in words:
                self.loc_words[w] = rel
                self._add(w, "loc", rel)
        self.no_object = set(raw["no_object"])
        for w in raw["no_object"]:
            self._add(w, "o", "no_object")
        self.objects = set(raw["objects"])
        for w in raw["objects"]:
            self._add(w, "obj", w)
            self._add("各" + w, "obj", "各" + w)     # 所有危险品 (preprocess.EACH_THING): every such thing
        for w in raw["demonstratives"]:
            self._add(w, "dem", w)
        for w in raw["connectors"]:
            self._add(w, "cj", w)
        for w in raw["observe_exist"]:
            self._add(w, "ex", w)
        for w in raw["little"]:
            self._add(w, "dis", {"amount": "little"})
        self.stop_words = set(raw["stop_words"])
        for w in raw["stop_words"]:
            self._add(w, "stop", w)
        for kind in ("questions", "subjects", "phrases"):
            for w in raw["non_command"][kind]:
                self._add(w, "o", "talk")
        for w in raw["attributes"]:
            self._add(w, "o", "attr")
        for w in raw["conjunctions"]:
            self._add(w, "o", "conj")
        for g, words in raw["gaits"].items():
            for w in words:
                self._add(w, "fb", g)
        for w in raw["fillers"]:
            self._add(w, "o", "filler")
        self._add("的", "o", "de")
        self.place_suffixes = raw["place_suffixes"]
        self.places = load_places(places_path)
        self.place_by_name: dict[str, Any] = {}
        for e in self.places:
            for n in e.names:
                self.place_by_name[n.lower()] = e
                if not ROOM_CODE.fullmatch(n.lower()):
                    self._add(n.lower(), "dis_s" if e.kind == "indoor" else "dis_g", e.name)
        # 306房间: operators drop the building letter; the map's room with those digits is meant
        # (only when exactly one room has them).
        by_digits: dict[str, list[str]] = {}
        for e in self.places:
            m = ROOM_CODE.fullmatch(e.name.lower())
            if m:
                by_digits.setdefault(m.group(2), []).append(e.name.lower())
        self.room_by_number = {k: v[0] for k, v in by_digits.items() if len(v) == 1}
        self.beyond = sorted(raw.get("beyond", {}).get("words", []), key=len, reverse=True)
        self.beyond_hints: dict[str, str] = dict(raw.get("beyond", {}).get("hints", {}))
        self.beyond_called: dict[str, str] = dict(raw.get("beyond", {}).get("called", {}))
        self.mode_phrases = raw["mode_switch"]
        self.mode_verbs = raw["mode_switch_verbs"]
        self.max_len = max(len(w) for w in self.entries)

    def _add(self, word: str, cls: str, value: Any, info: Optional[dict] = None) -> None:
        self.entries.setdefault(word, []).append((cls, value, info or {}))

    def words(self) -> list[str]:
        """Every surface form the lexicon knows (jieba's user dictionary)."""
        return list(self.entries)

    def pos_hint(self, word: str) -> str:
        """A part-of-speech for the jieba user dictionary."""
        cls = self._best(word)[0]
        return {"v1": "v", "v2": "v", "use": "n", "obj": "n", "dis_s": "ns", "dis_g": "ns",
                "dir": "f", "loc": "f", "pre": "p", "ve": "d", "dem": "r", "cj": "c",
                "stop": "y", "ex": "v", "dis": "m"}.get(cls, "x")

    def _best(self, word: str) -> tuple[str, Any, dict]:
        cands = self.entries[word]
        return min(cands, key=lambda c: self._PRIORITY.index(c[0]) if c[0] in self._PRIORITY else 99)

    def place_kind(self, name: str) -> str:
        """``indoor``/``outdoor`` for map places and names that look like them, else ``object``."""
        key = name.lower()
        if key in self.place_by_name:
            return self.place_by_name[key].kind
        if ROOM_CODE.fullmatch(key) or ROOM_NUMBER.fullmatch(key) or key.isdigit() or FLOOR.fullmatch(key):
            return "indoor"
        for kind in ("indoor", "outdoor"):
            if len(key) >= 2 and key in self.place_suffixes[kind]:
                return kind         # 房间, 走廊, 广场: a place word on its own
        best = ("object", 0)
        for kind in ("indoor", "outdoor"):
            for suf in self.place_suffixes[kind]:
                if key.endswith(suf) and len(suf) > best[1] and len(key) > len(suf):
                    best = (kind, len(suf))
        if best[0] == "object" and key in self.objects:
            return "object"
        return best[0]

    def match(self, text: str, breaks: frozenset = frozenset()) -> list[Match]:
        """Lexicon facts in ``text`` (already normalised), leftmost-longest, non-overlapping.

        Quantities (numbers with units, gaits, leg numbers) and room codes
        compete with words by length, so 一点五米 beats 一点 and 停车场 beats 停.
        No word crosses a position in ``breaks`` (where a stop word was removed:
        走一下进到 must not become 走进).
        """
        cands: dict[int, list[Match]] = {}
        for q in find_quantities(text):
            cands.setdefault(q.start, []).append(Match(q.start, q.end, q.cls, q.value))
        for m in ROOM_CODE.finditer(text):
            code = f"{m.group(1)}{m.group(2)}"
            cands.setdefault(m.start(), []).append(Match(m.start(), m.end(), "dis_s", code,
                                                         {"room": True}))
        for m in ROOM_NUMBER.finditer(text):
            cands.setdefault(m.start(), []).append(Match(m.start(), m.end(), "dis_s",
                                                         self.room_by_number.get(m.group(1), m.group(1)),
                                                         {"room": True}))
        out: list[Match] = []
        i, n = 0, len(text)
        while i < n:
            best: Optional[Match] = None
            for L in range(min(self.max_len, n - i), 0, -1):
                w = text[i:i + L]
                if breaks and any(i < b < i + L for b in breaks):
                    continue
                if w in self.entries:
                    cls, value, info = self._best(w)
                    best = Match(i, i + L, cls, value, dict(info))
                    break
            for q in cands.get(i, ()):
                if breaks and any(q.start < b < q.end for b in breaks):
                    continue
                if best is None or q.text_len >= best.text_len:
                    best = q
            if best is None:
                if text[i] in PUNCT:
                    out.append(Match(i, i + 1, "wj", text[i]))
                i += 1
                continue
            out.append(best)
            i = best.end
        return out


@lru_cache(maxsize=2)
def default_lexicon() -> Lexicon:
    """The shipped lexicon, loaded once."""
    return Lexicon()
