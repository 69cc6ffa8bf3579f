"""The three interaction modes of the paper (section 3): posture, speech, and both combined."""
from __future__ import annotations

import json
from enum import Enum
from pathlib import Path

_DIALOGUE = json.loads((Path(__file__).with_name("data") / "dialogue.json").read_text(encoding="utf-8"))


class Mode(str, Enum):
    """How the session reads its two channels.

    - ``POSTURE``: silent reconnaissance; postures alone drive the robot, speech is ignored
      (except an utterance that switches the mode).
    - ``SPEECH``: speech drives the robot; postures only switch the mode back (``Four``) or act
      in the dialogue (OK, ThumbDown, Rock, Pinch, ThumbUp).
    - ``COMBINED``: speech drives the robot and deictic postures fill the directions its
      demonstratives leave open; other command postures drive the robot as in posture mode.
    """

    POSTURE = "posture"
    SPEECH = "speech"
    COMBINED = "combined"

    @property
    def label(self) -> str:
        """The console's name for the mode (手势模式 / 语音模式 / 组合模式)."""
        return _DIALOGUE["mode_names"][self.value]

    def after_four(self, before_speech: "Mode | None" = None) -> "Mode":
        """The mode the ``Four`` posture ("switch to voice mode", spec/postures.md) switches to.

        From posture or combined mode it is speech mode; in speech mode it goes
        back to ``before_speech``, the mode that was active before speech (so the
        operator can toggle), or to ``data/dialogue.json`` ``four.back_default``
        when the session started in speech mode.
        """
        four = _DIALOGUE["four"]
        if self is not Mode(four["to"]):
            return Mode(four["to"])
        back = before_speech if before_speech is not None else Mode(four["back_default"])
        return back if back is not self else Mode(four["back_default"])
