"""The world in the MuJoCo scene: a flat floor with objects, or a map from ``planning.world``."""
from __future__ import annotations

from typing import Optional, Union

from .model import WorldScene, default_world


def load_world(world: Optional[Union[str, WorldScene]] = None) -> WorldScene:
    """The scene for ``world``: None or ``"flat"`` is the default flat floor with a few objects."""
    if world is None or world == "flat":
        return default_world()
    if isinstance(world, WorldScene):
        return world
    raise ValueError(f"unknown world {world!r}")
