"""planning.world: the default world (indoor grids, outdoor road graph, places, objects)."""
from .places import PlaceEntry, find_place, load_places

__all__ = ["PlaceEntry", "find_place", "load_places"]
