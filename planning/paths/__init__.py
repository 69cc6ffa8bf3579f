"""planning.paths: grid maps, A*, hierarchical HPA*, smoothing, the outdoor road graph, world routes."""
from .astar import GridPath, astar
from .errors import MapFormatError, PathError
from .grid import Grid, octile
from .hpa import HPAStar
from .movingai import Scenario, dump_map, load_map, load_scenarios, parse_map, sample_indices
from .roads import road_route
from .route import Route, Segment, leave_point, prepare, route

__all__ = ["Grid", "GridPath", "HPAStar", "MapFormatError", "PathError", "Route", "Scenario", "Segment",
           "astar", "dump_map", "leave_point", "prepare", "load_map", "load_scenarios", "octile", "parse_map", "road_route", "route",
           "sample_indices"]
