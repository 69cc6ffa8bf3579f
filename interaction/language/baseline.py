"""The jieba-plus-keyword baseline the benchmark compares the cascade against.

Plain jieba words (no user dictionary, no CRF, no chunks): every word that is a
lexicon verb starts an action; direction, part, speed and number keywords fill
the current action; the first noun after a verb is its object or place.
"""
from __future__ import annotations

import logging
import threading

from interaction.command import Action, Command, Entity, Place

from .lexicon import Lexicon, default_lexicon
from .numbers import find_quantities
from .preprocess import HAN, normalise


class KeywordBaseline:
    """``parse(text) -> Command`` by keyword spotting over jieba words."""

    def __init__(self, lexicon: Lexicon | None = None):
        self.lex = lexicon or default_lexicon()
        self._lock = threading.Lock()
        self._pos = None
        r = self.lex.raw
        self.uses = {w: u for u, ws in r["uses"].items() for w in ws}
        self.speeds = {w: lv for lv, ws in r["speed_words"].items() for w in ws}

    def _cut(self, text: str):
        with self._lock:
            if self._pos is None:
                import jieba
                import jieba.posseg
                jieba.setLogLevel(logging.WARNING)
                tk = jieba.Tokenizer()
                tk.initialize()
                self._pos = jieba.posseg.POSTokenizer(tk)
            return [(p.word, p.flag) for p in self._pos.cut(text)]

    def parse(self, text: str) -> Command:
        t = normalise(text)
        if not t:
            return Command(text=text, error="empty")
        if not HAN.search(t):
            return Command(text=text, error="no_action")
        actions: list[Action] = []
        pos = 0
        for w, flag in self._cut(t):
            start = pos
            pos += len(w)
            if w in self.lex.verb_type:
                actions.append(Action(verb=self.lex.verb_type[w]))
                continue
            if not actions:
                continue
            a = actions[-1]
            if w in self.lex.dir_words and a.direction is None:
                a.direction = self.lex.dir_words[w]
            elif w in self.uses and a.use is None:
                a.use = self.uses[w]
            elif w in self.speeds and a.speed is None:
                a.speed = {"level": self.speeds[w]}
            elif flag.startswith("n") and a.object is None and a.target is None:
                kind = self.lex.place_kind(w)
                if kind == "object":
                    a.object = Entity(w)
                else:
                    a.target = Place(w, kind, "to")
        for q in find_quantities(t):
            if not actions:
                break
            a = actions[-1]
            if q.cls == "dis" and a.distance is None:
                a.distance = dict(q.value)
            elif q.cls == "ang":
                a.angle_deg = q.value
            elif q.cls == "t":
                a.duration_s = q.value
            elif q.cls == "ve":
                a.speed = dict(q.value)
            elif q.cls == "fb":
                a.gait = q.value
        return Command(text=text, actions=actions, error=None if actions else "no_action")
