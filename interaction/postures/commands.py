"""Posture -> Command (the semantic map of spec/postures.md, data-driven from postures.json)."""
from __future__ import annotations

from typing import Optional

from interaction.command import Action, Command
from interaction.postures import vocab
from interaction.postures.errors import PostureError

INTENTIONS = vocab.INTENTIONS


def posture_command(posture_id: str) -> Optional[Command]:
    """The Command a posture stands for (``1Left`` -> Turn left), or None for an intention
    posture (OK, ThumbUp, ...), which is a dialogue act (see ``INTENTIONS``), not a robot action.

    Raises PostureError for an id that is not one of the 25.
    """
    try:
        r = vocab.row(posture_id)
    except KeyError:
        raise PostureError(f"unknown posture id {posture_id!r}") from None
    spec = r.get("command")
    if spec is None:
        return None
    return Command(text=posture_id, actions=[Action(verb=spec["verb"], use=spec.get("use"),
                                                    direction=spec.get("direction"))])


def posture_direction(posture_id: str) -> Optional[str]:
    """The operator's direction a deictic posture points to ("left"/"right"), else None."""
    return vocab.DEICTIC.get(posture_id)
