"""Stages 2b/2c without learning: chunks (layer 2) and clauses (layer 3) by rule.

These rules are the floor the layer-2/3 CRFs are checked against: a learned
chunk label that contradicts a span's class (a verb outside a V chunk) is
replaced by the rule's label, and a learned clause without a verb is joined to
its neighbour.
"""
from __future__ import annotations

from .utterance import Chunk, Clause, Span

NOUNS = ("obj", "dis_s", "dis_g")
CHUNKS = ("V", "DIR", "DIS", "VE", "BT", "USE", "OBJ")
# Which chunk labels each layer-1 class may carry.
ALLOWED = {
    "v1": ("V",), "v2": ("V",), "dir": ("DIR", "OBJ", "DIS"), "ang": ("DIR",), "dis": ("DIS",), "t": ("DIS",),
    "ve": ("VE",), "fb": ("BT",), "use": ("USE",), "obj": ("OBJ", "DIS"),
    "dis_s": ("DIS", "OBJ"), "dis_g": ("DIS", "OBJ"), "loc": ("DIS", "OBJ"),
    "dem": ("DIR", "OBJ", "DIS"), "pre": CHUNKS, "o": CHUNKS + ("O",), "ex": ("O",),
    "cj": ("O",), "wj": ("O",),
}
_GROUP_INNER = ("obj", "dis_s", "dis_g", "loc", "dem")


def _is_de(s: Span) -> bool:
    return s.cls == "o" and s.value == "de"


def _is_noun_link(s: Span) -> bool:
    """的, 和/或, 在/位于 join nouns of one group (Table 7's "of", "or", "in/lie/locate")."""
    return _is_de(s) or s.text in ("和", "或", "或者", "与", "及", "跟", "位于", "在", "处于", "之")


def rule_chunk_labels(spans: list[Span]) -> list[str]:
    """A chunk label per span (``O`` outside chunks); spans of one chunk share a group id later."""
    n = len(spans)
    labels = ["O"] * n
    verbs = [i for i, s in enumerate(spans) if s.cls in ("v1", "v2")]
    for i, s in enumerate(spans[:-2]):
        # 左边的电线: the direction describes the noun, so it belongs to the noun's group.
        prev = spans[i - 1] if i else None
        if s.cls == "dir" and _is_de(spans[i + 1]) and spans[i + 2].cls in NOUNS and \
                not (prev is not None and prev.cls == "pre" and prev.value in ("toward", "along")):
            s.info["noun_dir"] = True
    i = 0
    while i < n:
        s = spans[i]
        if s.cls in ("v1", "v2"):
            labels[i] = "V"
        elif s.cls in ("dir", "ang") and not s.info.get("noun_dir"):
            labels[i] = "DIR"
        elif s.cls in ("dis", "t"):
            labels[i] = "DIS"
        elif s.cls == "ve":
            labels[i] = "VE"
        elif s.cls == "fb":
            labels[i] = "BT"
        elif s.cls == "use":
            labels[i] = "USE"
        elif s.cls in _GROUP_INNER or s.info.get("noun_dir"):
            j = i
            while j + 1 < n and (spans[j + 1].cls in _GROUP_INNER or spans[j + 1].info.get("noun_dir") or
                                 (_is_noun_link(spans[j + 1]) and j + 2 < n and
                                  spans[j + 2].cls in _GROUP_INNER)):
                j += 1
            group = spans[i:j + 1]
            if not any(g.cls in NOUNS for g in group):
                for k in range(i, j + 1):
                    labels[k] = "DIR" if spans[k].cls == "dem" else "DIS"
            else:
                lab = _group_role(spans, i, j, verbs)
                for k in range(i, j + 1):
                    labels[k] = lab
            i = j + 1
            continue
        i += 1
    # Prepositions and fillers take the label of what they introduce (向+前, 以+速度, 用+夹钳, 的+速度).
    for i, s in enumerate(spans):
        if s.cls == "pre" and labels[i] == "O" and i + 1 < n and labels[i + 1] != "O" \
                and labels[i + 1] != "V":
            labels[i] = labels[i + 1]
        elif s.cls == "pre" and s.value == "until" and i + 1 < n and labels[i + 1] == "V":
            labels[i] = "DIS"
    for i, s in enumerate(spans):
        if s.cls == "o" and labels[i] == "O" and s.value in ("filler", "de") and i \
                and labels[i - 1] in ("VE", "BT", "DIR"):
            labels[i] = labels[i - 1]
    return labels


def _group_role(spans: list[Span], i: int, j: int, verbs: list[int]) -> str:
    """OBJ (acted on) or DIS (a place: where to go, put, look, take from) for a noun group."""
    prev = spans[i - 1] if i else None
    nxt = spans[j + 1] if j + 1 < len(spans) else None
    head = [g for g in spans[i:j + 1] if g.cls in NOUNS][-1]
    if prev is not None and prev.cls == "pre":
        if prev.value in ("from", "to", "at", "until", "toward", "along"):
            return "DIS"
        if prev.value == "ba":
            return "OBJ"
    if nxt is not None and nxt.cls == "ex":
        return "DIS"
    before = [v for v in verbs if v < i]
    verb = spans[before[-1]] if before else (spans[verbs[0]] if verbs else None)
    vtype = verb.value if verb is not None else None
    if head.cls in ("dis_s", "dis_g"):
        return "DIS"
    if vtype in ("Move", "MoveIn", "Leave", "Take", "Stretch") and before:
        return "DIS"
    if vtype == "TakeOut" and not before and nxt is not None and nxt.cls == "v1":
        return "DIS"
    return "OBJ"


def group_chunks(spans: list[Span], labels: list[str], starts: list[bool] | None = None) -> list[Chunk]:
    """Consecutive spans with one label form a chunk; each verb is its own chunk."""
    chunks: list[Chunk] = []
    for k, (s, lab) in enumerate(zip(spans, labels)):
        new = starts[k] if starts is not None else False
        if lab == "O":
            chunks.append(Chunk("O", [s]))
            continue
        if chunks and chunks[-1].label == lab and lab != "V" and not new \
                and chunks[-1].end == s.start and s.cls != "pre":
            chunks[-1].spans.append(s)
        else:
            chunks.append(Chunk(lab, [s]))
    return chunks


_PRE_VERB = ("DIR", "VE", "BT", "USE")


def rule_clauses(chunks: list[Chunk]) -> list[bool]:
    """A clause-start flag per chunk: one action per clause (spec rule 6)."""
    n = len(chunks)
    starts = [False] * n
    if n:
        starts[0] = True
    last_verb = -1
    for k, c in enumerate(chunks):
        first = c.spans[0]
        if c.label == "O" and first.cls in ("wj", "cj"):
            if k + 1 < n:
                starts[k + 1] = True
            last_verb = -1
            continue
        if starts[k] and c.label != "V":
            last_verb = -1
        if c.label == "V":
            prev = chunks[k - 1] if k else None
            # 直到到达X: the second verb only names the end of the first one's motion.
            until = prev is not None and prev.spans[-1].cls == "pre" and prev.spans[-1].value == "until"
            if last_verb >= 0 and not until:
                b = k
                # Modifiers right before the verb belong to it (向前走, 快速走, 用夹钳夹住,
                # 把包裹放进), unless they sit right after the previous verb (抬起左手, 切换到2+4步态).
                while b - 1 > last_verb and not starts[b - 1]:
                    cand = chunks[b - 1]
                    introduced = cand.spans[0].cls == "pre" and cand.label in ("DIR", "OBJ", "USE", "BT", "VE")
                    if cand.label not in _PRE_VERB and not introduced:
                        break
                    if b - 1 == last_verb + 1 and not introduced:
                        break
                    b -= 1
                starts[b] = True
            last_verb = k
    return starts


def make_clauses(chunks: list[Chunk], starts: list[bool]) -> list[Clause]:
    """Clauses from chunk-start flags, dropping punctuation and connectors."""
    clauses: list[Clause] = []
    sep = True
    for c, st in zip(chunks, starts):
        if c.label == "O" and c.spans[0].cls in ("wj", "cj"):
            sep = True
            if clauses and clauses[-1].chunks:
                clauses.append(Clause([], True))
            continue
        if (st and clauses and clauses[-1].chunks) or not clauses:
            clauses.append(Clause([], sep))
        sep = False
        clauses[-1].chunks.append(c)
    return [cl for cl in clauses if cl.chunks]
