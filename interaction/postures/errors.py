"""Typed errors of the posture stage."""


class PostureError(ValueError):
    """A frame or request the posture stage cannot handle (bad image, unknown backend, bad label)."""
