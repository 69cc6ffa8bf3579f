"""The one exception the speech stage raises: a reason code a client can act on, and a message."""
from __future__ import annotations


class SpeechError(Exception):
    """Audio that cannot be turned into text, or a recogniser that cannot run.

    ``reason`` is a short stable code (``empty``, ``too_large``, ``too_long``,
    ``unsupported_format``, ``undecodable``, ``no_audio_stream``, ``model_missing``,
    ``model_corrupt``, ``engine_unknown``); the web host maps it to a 4xx/5xx reply.
    """

    def __init__(self, reason: str, message: str):
        super().__init__(f"{reason}: {message}")
        self.reason = reason
        self.message = message

    def to_json(self) -> dict:
        return {"error": self.reason, "message": self.message}
