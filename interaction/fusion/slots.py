"""The task slot: filling what speech left open with the direction a deictic posture shows.

Section 4.2 of the paper, as the part-of-speech rule of spec/commands.md:

- a demonstrative **pronoun** (去那边, 检查那里) goes with its verb, so the
  posture's direction fills ``direction`` of the first action it belongs to:
  the action of the clause it is written in (剪断电线，然后去那边 → the Move),
  else the first action without a direction whose verb can take one;
- a demonstrative **adjective** (那边的电线, 那边的门缝) qualifies a noun, so the
  direction fills ``dir`` of that noun: ``object.dir`` or ``target.dir`` as the
  Command's ``needs`` says, the noun being the one written right after the
  demonstrative (and every later mention of the same thing that ellipsis copied).

With no demonstrative, with a Command that needs no direction, or with a
posture that points nowhere, fusion changes nothing. Fusion never guesses: an
essential slot it cannot fill stays in ``needs``.
"""
from __future__ import annotations

import re
from typing import Optional, Union

from interaction.command import Action, Command
from interaction.postures import vocab

# The one posture vocabulary (interaction/postures/data/postures.json) says which postures point where:
# 1Left/PalmLeft → left, 1Right/PalmRight → right, in the operator's own frame.
DEICTIC_DIRECTIONS: dict[str, str] = dict(vocab.DEICTIC)
DEICTIC_POSTURES = tuple(DEICTIC_DIRECTIONS)

# The needs a pointing hand can answer; "object"/"target" need a name, which no posture gives.
DIRECTIONAL_NEEDS = ("direction", "object.dir", "target.dir")

# Verbs whose action a demonstrative pronoun's direction can go with (去那边, 检查那边, 转向那边):
# the others (剪断, 拿) act on a thing and point nowhere.
DIRECTED_VERBS = ("Move", "MoveIn", "Turn", "Observe")

# Where one clause of an instruction ends and the next begins.
_CLAUSE_BREAK = re.compile(r"[，,。；;！!？?]+|然后|接着|之后|随后|再")


def posture_id(posture) -> Optional[str]:
    """The posture id of a str id, a PostureDetection (``.posture``) or its JSON dict; None for None."""
    if posture is None:
        return None
    if isinstance(posture, str):
        return posture
    if isinstance(posture, dict):
        return posture.get("posture")
    return getattr(posture, "posture", None)


def posture_direction(posture) -> Optional[str]:
    """The operator-frame direction a deictic posture points to, or None for any other posture."""
    return DEICTIC_DIRECTIONS.get(posture_id(posture) or "")


def copy_command(command: Command) -> Command:
    """A deep copy, so fusion never edits the Command it was given."""
    return Command.from_json(command.to_json())


def fuse(command: Command, posture: Union[str, object, None]) -> Command:
    """Fuse a spoken Command with one posture (an id, a PostureDetection, or None).

    Returns a new Command: with the posture's direction placed by the
    part-of-speech rule and the filled slots removed from ``needs`` when the
    Command has a demonstrative and needs a direction; otherwise an unchanged copy.
    ``deixis`` is always kept.
    """
    fused = copy_command(command)
    direction = posture_direction(posture)
    if direction is None or fused.deixis is None or fused.error is not None or not fused.actions:
        return fused
    wanted = [n for n in fused.needs if n in DIRECTIONAL_NEEDS]
    if not wanted:
        return fused
    order = _rule_order(fused.deixis.pos, wanted)
    filled = [need for need in order if _fill(fused, need, direction, by_rule=True)]
    fused.needs = [n for n in fused.needs if n not in filled]
    return fused


def answer(command: Command, posture=None, *, direction: Optional[str] = None) -> Command:
    """Fill a Command's directional needs with the direction given in answer to a question.

    The direction is a deictic posture's, or one said (``direction=``, e.g. "left"
    for 左边). This is the dialogue's path (the session asked 请指向目标方向):
    unlike :func:`fuse` it also fills a direction that is missing without any
    demonstrative (``转`` → Turn needs a direction). With a demonstrative it
    follows the same part-of-speech rule as :func:`fuse`.
    """
    answered = copy_command(command)
    direction = direction if direction is not None else posture_direction(posture)
    if direction is None or answered.error is not None or not answered.actions:
        return answered
    wanted = [n for n in answered.needs if n in DIRECTIONAL_NEEDS]
    pos = answered.deixis.pos if answered.deixis else None
    by_rule = answered.deixis is not None
    filled = [need for need in _rule_order(pos, wanted) if _fill(answered, need, direction, by_rule)]
    answered.needs = [n for n in answered.needs if n not in filled]
    return answered


def _rule_order(pos: Optional[str], wanted: list[str]) -> list[str]:
    """The needs in the order the part of speech puts first: the pronoun's slot or the adjective's."""
    first = ("direction",) if pos == "pronoun" else ("object.dir", "target.dir")
    return [n for n in wanted if n in first] + [n for n in wanted if n not in first]


def _fill(command: Command, need: str, direction: str, by_rule: bool) -> bool:
    """Put ``direction`` into the slot ``need`` names; True when a slot was filled."""
    if need == "direction":
        action = _direction_action(command, by_rule)
        if action is None:
            return False
        action.direction = direction
        return True
    role = need.split(".", 1)[0]          # "object" | "target"
    nouns = [(i, a) for i, a in enumerate(command.actions)
             if getattr(a, role) is not None and getattr(a, role).dir is None]
    if not nouns:
        return False
    i, qualified = _qualified_noun(command, nouns, role)
    getattr(qualified, role).dir = direction
    # Ellipsis (spec rule 5) copies the noun into later actions: it is the same thing, lying the same way.
    first = getattr(qualified, role)
    for a in command.actions[i + 1:]:
        other = getattr(a, role)
        if other is not None and other.dir is None and _same_thing(first, other):
            other.dir = direction
    # 去拿那个包裹: the walk just before goes to that same thing (the language stage gave it the noun)
    walk = command.actions[i - 1] if role == "object" and i > 0 else None
    if walk is not None and walk.verb == "Move" and walk.target is not None and walk.target.kind == "object" \
            and walk.target.dir is None and walk.target.name == first.name:
        walk.target.dir = direction
    return True


def _direction_action(command: Command, by_rule: bool) -> Optional[Action]:
    """The action whose direction a pointing fills.

    By the pronoun rule it is the first action the demonstrative belongs to:
    the action of the clause the demonstrative is written in (向前走2米，然后去那边
    → the second Move; 去那里，然后剪断电线 → the Move), when the text's clauses
    line up with the actions; else the first action still lacking a direction
    whose verb can take one. Answering a question for a Command without a
    demonstrative, it is the first action that lacks one of the verbs that need
    a direction (spec rule 9), else the first lacking any.
    """
    lacking = [a for a in command.actions if a.direction is None]
    if not lacking:
        return None
    if by_rule:
        k = _demonstrative_clause(command)
        if k is not None and command.actions[k].direction is None:
            return command.actions[k]
        for a in lacking:
            if a.verb in DIRECTED_VERBS and a.target is None:
                return a
        return lacking[0]
    for a in lacking:
        if a.verb == "Turn" or (a.verb in ("Move", "MoveIn") and a.target is None and a.distance is None):
            return a
    return lacking[0]


def _demonstrative_clause(command: Command) -> Optional[int]:
    """The index of the action whose clause holds the demonstrative, or None when the text does not show it.

    The text's clauses (split at commas and sequence words, 然后/接着/再) are taken
    to be the actions in order only when there are as many clauses as actions;
    otherwise (去那边拿: two verbs in one clause) the text cannot say.
    """
    word = command.deixis.word if command.deixis else None
    if not word or not command.text:
        return None
    clauses = [c for c in _CLAUSE_BREAK.split(command.text) if c.strip()]
    if len(clauses) != len(command.actions):
        return None
    for k, clause in enumerate(clauses):
        if word in clause:
            return k
    return None


def _qualified_noun(command: Command, nouns: list[tuple[int, Action]], role: str) -> tuple[int, Action]:
    """Of the candidate actions, the one whose noun follows the demonstrative in the text.

    The demonstrative stands right before the noun it qualifies (那边的电线), so
    the noun written first after it is the one; when the text does not show
    it (a paraphrase, a name normalised away), the first candidate.
    """
    text = (command.text or "").lower()  # room codes are normalised to lower case
    start = text.find(command.deixis.word.lower()) if command.deixis and command.deixis.word else -1
    if start >= 0:
        after = start + len(command.deixis.word)
        placed = []
        for i, a in nouns:
            at = text.find(getattr(a, role).name.lower(), after)
            if at >= 0:
                placed.append((at, i, a))
        if placed:
            _, i, a = min(placed, key=lambda p: (p[0], p[1]))
            return i, a
    return nouns[0]


def _same_thing(a, b) -> bool:
    return a.to_json() | {"dir": None} == b.to_json() | {"dir": None}
