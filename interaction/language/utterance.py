"""The one object every pipeline stage reads and extends (spaCy's ``Doc``)."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Optional

from interaction.command import Command

from .lexicon import Match


@dataclass
class Span:
    """A layer-1 class over ``clean[start:end]`` (a word, a number with its unit, a place)."""
    start: int
    end: int
    cls: str
    text: str
    value: Any = None
    info: dict = field(default_factory=dict)
    source: str = "lexicon"        # lexicon | crf | pos: which stage decided it

    def to_json(self) -> dict:
        return {"start": self.start, "end": self.end, "cls": self.cls, "text": self.text,
                "source": self.source}


@dataclass
class Chunk:
    """A layer-2 chunk (V, DIR, DIS, VE, BT, USE, OBJ) made of consecutive spans."""
    label: str
    spans: list[Span]

    @property
    def start(self) -> int:
        return self.spans[0].start

    @property
    def end(self) -> int:
        return self.spans[-1].end

    def to_json(self) -> dict:
        return {"label": self.label, "text": "".join(s.text for s in self.spans),
                "classes": [s.cls for s in self.spans]}


@dataclass
class Clause:
    """A layer-3 clause: the chunks of one action."""
    chunks: list[Chunk]
    separated: bool = True      # punctuation or a connector before it (False: same stretch of words)

    def to_json(self) -> dict:
        return {"chunks": [c.to_json() for c in self.chunks]}


@dataclass
class Utterance:
    """One instruction as it goes through the pipeline; each stage fills its fields."""
    text: str
    norm: str = ""
    clean: str = ""
    stop_removed: list[str] = field(default_factory=list)
    breaks: frozenset = frozenset()      # positions in ``clean`` where a stop word was removed
    tokens: list[tuple[str, str, int, int]] = field(default_factory=list)   # word, POS, start, end
    lexicon: list[Match] = field(default_factory=list)
    l1: list[str] = field(default_factory=list)     # per character, BMEWO-class (e.g. "B-v1")
    spans: list[Span] = field(default_factory=list)
    l2: list[str] = field(default_factory=list)     # per character, BMEWO-chunk
    chunks: list[Chunk] = field(default_factory=list)
    l3: list[str] = field(default_factory=list)     # per character, BMEWO-clause
    clauses: list[Clause] = field(default_factory=list)
    relations: list[tuple[int, int, str]] = field(default_factory=list)
    command: Optional[Command] = None
    error: Optional[str] = None

    def to_json(self) -> dict:
        return {"text": self.text, "clean": self.clean,
                "tokens": [f"{w}/{p}" for w, p, _, _ in self.tokens],
                "spans": [s.to_json() for s in self.spans],
                "clauses": [c.to_json() for c in self.clauses],
                "command": self.command.to_json() if self.command else None}
