"""Posture–speech fusion (paper section 4.2): the task slot, the fusion window, modes and dialogue.

Public face::

    from interaction.fusion import fuse, FusionWindow, InteractionSession, Mode, Event

- :func:`fuse` (``slots``): a spoken Command + one posture → the fused Command, by the
  part-of-speech rule of spec/commands.md.
- :class:`FusionWindow` (``window``): which stable postures count for an utterance.
- :class:`InteractionSession` (``session``): one console's modes, window and dialogue acts,
  returning :class:`Event` lists for the host; its docstring states the behaviour.
- ``python -m interaction.fusion fuse|eval|session`` (``__main__``).
"""
from interaction.fusion.modes import Mode
from interaction.fusion.session import (EVENT_KINDS, Event, InteractionSession, confirm_prompt, help_text,
                                        is_destructive, repeat_asked, resume_asked, walks_on)
from interaction.fusion.slots import (DEICTIC_DIRECTIONS, DEICTIC_POSTURES, DIRECTIONAL_NEEDS, answer, fuse,
                                      posture_direction)
from interaction.fusion.window import FusionWindow, Sighting

__all__ = ["fuse", "answer", "help_text", "posture_direction", "FusionWindow", "Sighting", "InteractionSession",
           "Event", "EVENT_KINDS", "Mode", "DEICTIC_DIRECTIONS", "DEICTIC_POSTURES", "DIRECTIONAL_NEEDS",
           "confirm_prompt", "is_destructive", "repeat_asked", "resume_asked", "walks_on"]
