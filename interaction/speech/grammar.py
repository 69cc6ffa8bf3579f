"""The command language as a word graph, for the constrained recognition pass.

Clause templates come from the language package's instruction generator
(``interaction.language.corpus.Generator``: every clause template, drawn many
times with a fixed seed), generalised into slots so that combinations the
sample never drew are still in the language:

* ``<OBJ>``   every noun the generator tags ``obj`` (objects, containers, surfaces,
  gaps, both held-out word lists) and the lexicon's objects;
* ``<PLACE>`` every place surface the generator writes (room codes in all their
  forms, buildings and aliases) and the names and aliases of ``planning.world``;
* ``<NUM>``   a number as Whisper may write it (digits, Chinese numerals, decimals)
  inside a measure (``<NUM>米``, ``每秒<NUM>毫米``…);
* ``<LEG>``   a leg's number, 1 to 6 (``<LEG>号腿``, ``第<LEG>条腿``): the robot has six legs, and a
  wider number there (83号腿) is only a way for robotic sound to score;
* ``<DIR>``, ``<SPEED>``, ``<USE>`` every direction, speed word and tool the generator writes;
* ``<DEM>``, ``<HERE>``, ``<LITTLE>`` a demonstrative before a noun (那个, 那边的), one that
  stands for the place pointed at (那边, 这里), a small amount (一点, 一些); every object may
  take a ``<DEM>``, and ``<HERE>`` may follow 向/往/朝 wherever a direction does.

A sentence is an optional opener (a politeness word, the addressee 机器人, or the
first connector 先), one to three clauses with joiners between them (，然后 再 接着
最后…; a later clause may be an elliptic one: 放下, 剪断), and an optional final
particle. Clauses are stored in a word trie; ``Grammar.analyse`` reads a sentence into
its parts, ``Grammar.nearest`` finds the sentence a transcript sounds most like, and the
constrained search walks the trie token by token.
Nothing here is read from the public example instructions.
"""
from __future__ import annotations

import random
import re
import threading
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Optional

SLOTS = ("<OBJ>", "<PLACE>", "<NUM>", "<LEG>", "<DIR>", "<SPEED>", "<USE>", "<DEM>", "<HERE>", "<LITTLE>")
# Word classes of the generator's tokens that become slots: any filler of the class may
# stand wherever one was drawn (the generator draws far fewer combinations than it allows).
_SLOT_OF = {"obj": "<OBJ>", "dis_s": "<PLACE>", "dis_g": "<PLACE>", "dir": "<DIR>", "ve": "<SPEED>",
            "use": "<USE>"}
_CN_NUM = r"(?:\d+(?:\.\d+)?|[零一二两三四五六七八九十百]+(?:点[零一二三四五六七八九])?)"
_MEASURE = re.compile(rf"^(每秒|第|以)?({_CN_NUM})(米半|米每秒|毫米每秒|厘米每秒|米|公尺|厘米|公分|毫米|步|度|秒钟|秒|分钟|号腿|条腿)$")
# Sentence openers: politeness words, the addressee, an order's first connector (先前进…).
POLITE = ("请", "麻烦", "帮我", "请你", "麻烦你", "请帮我", "机器人，", "机器人", "先", "首先")
JOINERS = ("，然后", "然后", "，", "，再", "再", "，接着", "接着", "，之后", "，最后", "最后", "，然后再", "")
MAX_CLAUSES = 3
ENDINGS = ("吧", "一下")
# Second clauses that lean on the first for their tool or object (抬起左手，然后放下).
ELLIPTIC = ("放下", "放低", "收回", "剪断", "剪开")
CLAUSES = ("t_move_dir", "t_move_speedvalue", "t_forward_back", "t_gait_move", "t_goto", "t_go_beside",
           "t_until", "t_enter", "t_leave", "t_turn", "t_turnaround", "t_limb", "t_keep", "t_stretch_into",
           "t_manip", "t_loosen", "t_put_into", "t_take_out", "t_observe", "t_go_there", "t_stop",
           "t_speed", "t_speed_to", "t_change", "t_fetch")


def numbers(written: str = "both") -> list[str]:
    """The spoken numbers of the command language, each as digits and as Chinese numerals
    (``written="spoken"``: as Chinese numerals only, a character per syllable)."""
    from interaction.language.corpus import cn_int

    ints = list(range(1, 101)) + [105, 110, 120, 125, 130, 135, 140, 150, 160, 170, 180, 190, 200,
                                  250, 270, 300, 360, 400, 450, 500, 600, 700, 800, 900]
    out = ["两"]
    for n in ints:
        out += [str(n), cn_int(n)]
    digits = "零一二三四五六七八九"
    for w in range(0, 4):
        for d in range(1, 10):
            out += [f"{w}.{d}", f"{cn_int(w) if w else '零'}点{digits[d]}"]
    for h in (5, 8, 12, 15, 25):      # speeds in metres per second: 0.05, 0.08, 0.12…
        out += [f"0.{h:02d}", "零点" + "".join(digits[int(c)] for c in f"{h:02d}")]
    if written == "spoken":
        out = [w for w in out if not any(c.isdigit() for c in w)]
    return list(dict.fromkeys(out))


@dataclass(eq=False)
class Node:
    """A trie node (hashed by identity: grammar states hold nodes)."""

    children: dict[str, "Node"] = field(default_factory=dict)
    end: bool = False


@dataclass
class Grammar:
    """Clause trie + slot fillers; ``sentence`` parts are module constants."""

    clauses: Node
    slots: dict[str, list[str]]
    n_templates: int

    def words(self, item: str) -> list[str]:
        """The words an item of a template stands for (a slot's fillers, or the word itself)."""
        return self.slots.get(item, [item])

    def clause_paths(self, text: str, start: int, limit: int = 16) -> list[tuple[int, tuple[tuple[str, str], ...]]]:
        """Ways one clause can be read from ``text[start:]``: (end position, (item, word) pairs),
        at most ``limit`` of them."""
        out: list[tuple[int, tuple[tuple[str, str], ...]]] = []
        stack: list[tuple[Node, int, tuple]] = [(self.clauses, start, ())]
        while stack and len(out) < limit:
            node, i, path = stack.pop()
            if node.end and path:
                out.append((i, path))
            for item, child in node.children.items():
                for w in self.words(item):
                    if w and text.startswith(w, i):
                        stack.append((child, i + len(w), path + ((item, w),)))
        return out

    def analyse(self, text: str, max_clauses: int = MAX_CLAUSES, limit: int = 4) -> list["Analysis"]:
        """Readings of ``text`` as a sentence of the language with up to ``max_clauses`` clauses
        (at most ``limit``; empty when it is not one)."""
        text = text.rstrip("。！!")
        out: list[Analysis] = []

        def rest(i: int, polite: str, clauses: tuple, joiners: tuple) -> None:
            for j, path in self.clause_paths(text, i):
                if len(out) >= limit:
                    return
                cl = clauses + (path,)
                tail = text[j:]
                if tail == "" or tail in ENDINGS:
                    out.append(Analysis(polite, cl, joiners, tail))
                if len(cl) < max_clauses and tail:
                    for joiner in JOINERS:
                        if text.startswith(joiner, j):
                            rest(j + len(joiner), polite, cl, joiners + (joiner,))

        for polite in ("",) + POLITE:
            if text.startswith(polite) and len(out) < limit:
                rest(len(polite), polite, (), ())
        return out

    def accepts(self, text: str) -> bool:
        """Whether ``text`` (final punctuation aside) is a sentence of the command language."""
        return bool(self.analyse(text, limit=1))

    def nearest(self, text: str, distance, budget: float = 0.5,
                max_clauses: int = MAX_CLAUSES) -> "Optional[tuple[float, str]]":
        """The sentence of the language that sounds most like ``text`` character by character:
        (cost, sentence) with the cost the sum of ``distance`` (syllable -> syllable in [0, 1])
        over the characters that differ, at most ``budget``; None when none is that close.

        A transcript of in-domain speech that the grammar does not accept is mostly one or two
        homophones off (取新主楼的电梯 for 去…, a tone apart); reading it against the grammar
        rather than the lexicon alone puts each character where the sentence needs it. Only
        substitutions: a character added or dropped is no homophone."""
        from .correction import syllables

        t = re.sub(r"\s+", "", text).rstrip("。！!？?，,")
        t = re.sub(r"[。；;,]", "，", t)
        if not t:
            return None
        sy = syllables(t)
        best: list = [budget + 1e-9, None]

        def cost(word: str, i: int, limit: float) -> float:
            if t.startswith(word, i):
                return 0.0
            if i + len(word) > len(t):
                return float("inf")
            c = 0.0
            for k, (a, b) in enumerate(zip(t[i:i + len(word)], word)):
                if a == b:
                    continue
                ws = _word_syllables(word)
                if sy[i + k] is None or ws[k] is None:
                    return float("inf")
                c += distance(sy[i + k], ws[k])
                if c > limit:
                    return float("inf")
            return c

        def clause(node: Node, i: int, spent: float, path: tuple, cont) -> None:
            if node.end and path:
                cont(i, spent, path)
            for item, child in node.children.items():
                for w in self.words(item):
                    if not w:
                        continue
                    c = cost(w, i, best[0] - spent)
                    if spent + c < best[0]:
                        clause(child, i + len(w), spent + c, path + (w,), cont)

        def sentence(i: int, spent: float, words: tuple, n: int) -> None:
            def after_clause(j: int, spent2: float, path: tuple) -> None:
                done = words + path
                for tail in ("",) + ENDINGS:
                    if j + len(tail) == len(t):
                        c = cost(tail, j, best[0] - spent2) if tail else 0.0
                        if spent2 + c < best[0]:
                            best[0], best[1] = spent2 + c, "".join(done) + tail
                if n + 1 < max_clauses and j < len(t):
                    for joiner in JOINERS:
                        if joiner:
                            c = cost(joiner, j, best[0] - spent2)
                            if spent2 + c < best[0]:
                                sentence(j + len(joiner), spent2 + c, done + (joiner,), n + 1)
                        else:
                            sentence(j, spent2, done, n + 1)
            clause(self.clauses, i, spent, (), after_clause)

        sentence(0, 0.0, (), 0)
        for polite in POLITE:
            c = cost(polite, 0, best[0])
            if c < best[0]:
                sentence(len(polite), c, (polite,), 0)
        return None if best[1] is None else (round(best[0], 4), best[1])


@dataclass(frozen=True)
class Analysis:
    """A sentence of the command language cut into its parts: the opener ("" for none), the
    clauses as (item, word) pairs (an item is a slot name or the word itself), the joiner
    before each clause after the first, and the final particle ("" for none)."""

    polite: str
    clauses: tuple[tuple[tuple[str, str], ...], ...]
    joiners: tuple[str, ...]
    ending: str

    def words(self) -> list[str]:
        """The sentence as its words, in order (empty parts left out)."""
        out = [self.polite] if self.polite else []
        for i, clause in enumerate(self.clauses):
            if i and self.joiners[i - 1]:
                out.append(self.joiners[i - 1])
            out += [w for _, w in clause]
        if self.ending:
            out.append(self.ending)
        return out

    @property
    def text(self) -> str:
        return "".join(self.words())


def _template(tokens: list[tuple[str, str]], fillers: dict[str, set], little: frozenset = frozenset(),
              generalise: bool = True) -> list[str]:
    items: list[str] = []
    skip = False
    for k, (text, cls) in enumerate(tokens):
        if skip:
            skip = False
            continue
        nxt = tokens[k + 1] if k + 1 < len(tokens) else ("", "")
        if cls == "dem" and generalise:
            # A demonstrative before a noun (那个, 那边的) qualifies it; alone it is the place
            # pointed at (去那边, 向这里走). Either kind may stand wherever one was drawn.
            if nxt[0] == "的":
                fillers["<DEM>"].add(text + "的")
                items.append("<DEM>")
                skip = True
            elif nxt[1] == "obj":
                fillers["<DEM>"].add(text)
                items.append("<DEM>")
            else:
                fillers["<HERE>"].add(text)
                items.append("<HERE>")
            continue
        if cls == "dis" and generalise and text in little:
            fillers["<LITTLE>"].add(text)
            items.append("<LITTLE>")
            continue
        if (m := _MEASURE.match(text)) and cls in ("dis", "t", "ang", "ve", "use"):
            if m.group(1):
                items.append(m.group(1))
            items += ["<LEG>" if m.group(3) in ("号腿", "条腿") else "<NUM>", m.group(3)]
        elif cls in _SLOT_OF:
            fillers[_SLOT_OF[cls]].add(text)
            items.append(_SLOT_OF[cls])
        elif text.strip():
            items.append(text)
    return items


def build(samples_per_clause: int = 400, seed: int = 7, generalise: bool = True) -> Grammar:
    """Draw every clause template ``samples_per_clause`` times (train and held-out vocabularies)
    and fold the drawings into a clause trie with slots.

    With ``generalise``, three more slots: a demonstrative before a noun (``<DEM>``: 那个,
    那边的), one standing for a place (``<HERE>``: 那边, 这里), and a small amount (``<LITTLE>``:
    一点, 一些); every object may take a demonstrative (剪断那边的电线 once 剪断电线 and
    拿起那个箱子 were drawn): the generator qualifies a fifth of its objects so, verb by verb,
    and 400 draws leave holes; and a place pointed at may stand for a direction after 向/往/朝."""
    from interaction.language.corpus import Generator
    from interaction.language.lexicon import default_lexicon
    from planning.world import load_places

    lex = default_lexicon()
    fillers: dict[str, set[str]] = {slot: set() for slot in set(_SLOT_OF.values()) | {"<DEM>", "<HERE>", "<LITTLE>"}}
    little = frozenset(lex.raw.get("little", ()))
    objects, places = fillers["<OBJ>"], fillers["<PLACE>"]
    templates: set[tuple[str, ...]] = set()
    for i, split in enumerate(("train", "test")):
        g = Generator(random.Random(seed + i), lex, split)
        for name in CLAUSES:
            for _ in range(samples_per_clause):
                clause = getattr(g, name)()
                toks = [(t, c) for p in clause.pieces for t, c in p.tokens]
                templates.add(tuple(_template(toks, fillers, little, generalise)))
    if generalise:
        templates |= {t[:k] + ("<DEM>",) + t[k:] for t in templates for k, item in enumerate(t)
                      if item == "<OBJ>" and (k == 0 or t[k - 1] not in ("<DEM>", "的"))}
        # 往那边 is a direction pointed at: it goes where 往前 goes (往那边走三米, 向这边转)
        templates |= {t[:k] + ("<HERE>",) + t[k + 1:] for t in templates for k, item in enumerate(t)
                      if item == "<DIR>" and k and t[k - 1] in ("向", "往", "朝")}
    for word in ELLIPTIC:
        templates.add((word,))
    for p in load_places():
        places.update((p.name, *p.aliases))
        if p.category == "room":
            places.update((f"{p.name}房间", f"{p.name.upper()}房间", p.name.upper()))
    # One-character nouns (坑, 门) score well against almost any robotic sound; the
    # generator's and the lexicon's longer nouns are enough to name things.
    objects.update(w for w in lex.raw.get("objects", []) if isinstance(w, str) and len(w) > 1)
    root = Node()
    for t in templates:
        node = root
        for item in t:
            node = node.children.setdefault(item, Node())
        node.end = True
    slots = {slot: sorted(words) for slot, words in fillers.items() if words}
    slots["<NUM>"] = numbers()
    slots["<LEG>"] = [str(n) for n in range(1, 7)] + list("一二三四五六")
    return Grammar(root, slots, len(templates))


@lru_cache(maxsize=65536)
def _word_syllables(word: str) -> tuple:
    from .correction import syllables

    return tuple(syllables(word))


_grammar: Grammar | None = None
_lock = threading.Lock()


def grammar() -> Grammar:
    """The shared command grammar, built on first use (about a second)."""
    global _grammar
    with _lock:
        if _grammar is None:
            _grammar = build()
        return _grammar


@lru_cache(maxsize=1)
def sentence_parts() -> dict[str, tuple[str, ...]]:
    return {"polite": POLITE, "joiners": JOINERS, "endings": ENDINGS}
