"""planning.tasks: task planning with clingo. ``plan(command, state, world) -> Plan``.

Encodings live in ``encodings/*.lp``; Python turns the Command, the robot state and the world
into facts (``facts``), runs the incremental solve loop (``solver``) and fills in geometry
(``realise``). ``warm_up()`` loads the world and builds what derives from it at start."""
from .errors import PlanningError
from .model import Plan, PlannedAction
from .planner import plan, warm_up

__all__ = ["Plan", "PlannedAction", "PlanningError", "plan", "warm_up"]
