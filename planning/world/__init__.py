"""planning.world: the default world (indoor grids, outdoor road graph, places, objects)."""
from .places import PlaceEntry, find_place, load_places
from .world import OUTDOOR, Floor, Location, RoadGraph, World, WorldError, WorldPlace, load_world

__all__ = ["OUTDOOR", "Floor", "Location", "PlaceEntry", "RoadGraph", "World", "WorldError", "WorldPlace",
           "find_place", "load_places", "load_world"]
