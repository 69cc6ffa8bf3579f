"""plan(): Command + robot state + world -> Plan, by answer-set programming (clingo)."""
from __future__ import annotations

import json
import uuid
from functools import lru_cache
from typing import Any, Optional

from clingo import Function, String, Symbol

from .errors import PlanningError, zh_reason, zh_step
from .facts import (ENTRANCE_WORDS, V2_VERBS, Scene, along_the_way, away_from_things, back_to_the_start, behind_things,
                    carry_to_places, come_back, command_actions, command_facts, concerns, each_thing, every_room,
                    face_targets, horizon_hint, limb_nudges, names_thing, needs_world, place_targets, previous_known,
                    previous_room, put_back, robot_facts, split_joined_places, split_joined_things, state_facts,
                    timed_pauses, timed_turns, world_facts)
from .model import Plan, PlannedAction
from .realise import Realiser
from .robot import DATA_DIR, normalise_state
from .solver import MAX_STEPS, prepare_slicing, solve
from .worldview import default_world, view_of


@lru_cache(maxsize=1)
def _reasons() -> dict[str, str]:
    return json.loads((DATA_DIR / "reasons.json").read_text(encoding="utf-8"))


def _arg(s: Symbol) -> str:
    if s.type.name == "String":
        return s.string
    if s.type.name == "Number":
        return str(s.number)
    return str(s)


# reason terms of the encodings that the API reports under a broader code
PUBLIC_REASON = {"not_faster": "bad_value", "not_slower": "bad_value", "object_not_on_side": "object_not_found",
                 "object_not_on_side_at": "object_not_found",
                 "object_not_at": "object_not_found", "object_moved": "object_not_found", "loosen_not_held": "not_holding",
                 "put_back_not_held": "not_holding", "no_origin": "unknown_place",
                 "limb_move": "bad_use"}


AT_THING_ZH = {"beside": "旁边", "on": "上", "under": "下面", "in": "里"}   # a thing said to be at another

HINTS = {"floors": ("the building's floors: {0}", "楼层只有 {1}"),
         "rooms": ("the rooms are {0}", "房间有 {1}"),
         "similar": ("did you mean {0}?", "是不是 {1}？"),
         "where": ("at {0}", "在 {1}")}


def place_hint(wv: Any, name: str, things: bool = False) -> tuple[str, str]:
    """The English and Chinese hint after "unknown place NAME" (with ``things``: after "object not
    found: NAME"): the names it may have meant."""
    if name in ENTRANCE_WORDS and name not in ("门", "口"):
        # 走到门口 with no room gone to or stood in: whose door it is, not a word close to 门口
        return f" (say whose: a306{name})", f"（请说是哪里的{name}，如 a306{name}）"
    kind, names = wv.similar_places(name, things=things) if wv is not None else ("similar", [])
    if not names:
        return "", ""
    en, zh = HINTS[kind]
    return f" ({en.format(', '.join(names))})", f"（{zh.format(names, '、'.join(names))}）"


def where_hint(wv: Any, name: str, n: int = 4) -> tuple[str, str]:
    """The hint after "no NAME at PLACE": the places the world's NAMEs lie in (包裹 names the
    可疑包裹 too: facts.names_thing)."""
    places = list(dict.fromkeys(o["place"] for o in (wv.objects() if wv is not None else ())
                                if o.get("place") and names_thing(name, o)))
    if not places:
        return "", ""
    en, zh = HINTS["where"]
    shown = places[:n] + (["…"] if len(places) > n else [])
    return f" ({en.format(', '.join(shown))})", f"（{zh.format(None, '、'.join(shown))}）"


def reason_error(source: int, reason: Symbol, actions: list[dict[str, Any]], wv: Any = None) -> PlanningError:
    """The PlanningError for a reason term of the encodings (``unknown_place("a999")`` ...);
    with the world's view ``wv``, an unknown place says which names are close to it, and a thing
    not at a place where the world's ones are."""
    code = reason.name
    args = [_arg(a) for a in reason.arguments]
    if code in ("speed_over_limit", "rotate_over_limit"):
        args = args if code == "speed_over_limit" else [str(int(a) / 10) for a in args]
    if code == "leg_not_liftable":
        args.append(f"{args[0].removeprefix('leg_')}号腿")
    template = _reasons().get(code, code)
    verb = actions[source]["verb"] if 0 <= source < len(actions) else "?"
    zh_args = args
    at = ((actions[source].get("object") or {}).get("at") or {}) if 0 <= source < len(actions) else {}
    if code == "object_not_at" and len(args) > 1 and at.get("kind") == "object" and at.get("relation") in AT_THING_ZH \
            and (wv is None or wv.world.place(wv.canonical(args[1])) is None):
        # 把防爆罐旁边的东西拿起来: none beside the 防爆罐 (not none at it)
        zh_args = [args[0], args[1] + AT_THING_ZH[at["relation"]]]
    said = zh_reason(code, zh_args)
    en_hint, zh_hint = place_hint(wv, args[0], code == "object_not_found") \
        if code in ("unknown_place", "object_not_found") and args else ("", "")
    if code == "object_not_at" and args:
        en_hint, zh_hint = where_hint(wv, args[0])
    return PlanningError(PUBLIC_REASON.get(code, code),
                         f"{verb} (action {source + 1}): {template.format(*args)}{en_hint}",
                         source, zh=f"{zh_step(verb, source)}：{said}{zh_hint}" if said else None)


def describe(kind: str, p: dict[str, Any]) -> str:
    """One action in a few words, for the console."""
    if kind == "walk":
        return f"walk {p['distance_m']:g} m heading {p['heading_deg']:g}° ({p['speed_mm_s']} mm/s, {p['gait']})"
    if kind == "turn":
        return f"turn {p['angle_deg']:g}° ({p['gait']})"
    if kind == "follow_path":
        end = p["waypoints"][-1]
        return f"follow path of {len(p['waypoints'])} points to ({end[0]:.1f}, {end[1]:.1f}) ({p['gait']})"
    if kind == "limb_reach":
        return f"reach {p['limb']} to ({p['x']:g}, {p['y']:g}, {p['z']:g})"
    if kind == "observe":
        return f"observe {p['object'] or 'surroundings'}"
    vals = " ".join(str(v) for v in p.values())
    return f"{kind} {vals}".strip()


def _check_floor(floor: int, world: Any) -> None:
    from planning.world import OUTDOOR

    floors = getattr(world, "floors", None)
    if floors and floor != OUTDOOR and floor not in floors:
        known = ", ".join(str(f) for f in sorted(floors))
        raise PlanningError("bad_state", f"the robot state says floor {floor}; the world has floors "
                                         f"{known} and {OUTDOOR} (outdoors)")


def plan(command: Any, state: Optional[dict[str, Any]] = None, world: Any = None) -> Plan:
    """Plan a Command (its JSON dict, or anything with ``to_json()``) from the robot ``state``
    (telemetry dict; None: the default standing state) in ``world`` (planning.world.World; None:
    the shipped world, loaded only when the Command names places or objects).

    Returns a Plan whose actions are the executable actions of spec/robot.md. Raises
    PlanningError with a reason when the Command cannot be planned; never a partial plan."""
    command, said = command_actions(command)
    actions = come_back(said)
    st = normalise_state(state)
    # walls are checked only where the robot said which floor it is on (not on the flat test floor,
    # which the world below stands in for, nor with no telemetry)
    st["floor_reported"] = st.get("floor") is not None
    # a robot that reports where it stands but no floor walks a floor with no map (routes back go straight)
    st["unmapped"] = not st["floor_reported"] and bool((state or {}).get("pose"))
    if world is None and needs_world(actions, st):
        world = default_world()
    if world is not None:
        # a state without a pose (or floor) stands where the world's robot starts
        start = world.start
        if not (state or {}).get("pose"):
            st["pose"].update({"x": start["x"], "y": start["y"], "yaw": start.get("yaw", 0.0)})
        if st.get("floor") is None:
            st["floor"] = int(start["floor"])
        _check_floor(st["floor"], world)
    # the world's things where the robot has set them down (telemetry ``moved``), the held one off the floor
    scene = Scene(st, view_of(world).with_moves(st.get("moved"), st.get("holding"), st.get("holding_from"))
                  if world is not None else None)
    # the planner's actions; origin[i]: the Command action the i-th comes from (sources and errors)
    actions, origin = split_joined_places(actions, scene.world)
    actions = previous_room(actions, origin, scene.world, st)
    actions, origin = each_thing(actions, origin, scene.world, st)
    actions, origin = split_joined_things(actions, origin, scene.world)
    actions, origin = along_the_way(actions, origin, scene.world)
    actions = put_back(actions, scene.world)
    actions, origin = carry_to_places(actions, origin, scene.world, st.get("holding"))
    actions, origin = timed_pauses(actions, origin)
    actions, origin = face_targets(actions, origin, scene.world, st)
    actions = timed_turns(actions, st)
    actions = back_to_the_start(actions, scene.world)
    previous_known(actions, origin, scene.world, st)

    def from_said(i: int) -> int:
        return origin[i] if 0 <= i < len(origin) else i

    actions, origin = every_room(actions, origin, scene.world, st)
    actions, origin = away_from_things(actions, origin, scene.world)
    actions = limb_nudges(actions, scene)
    actions, scene.behinds = behind_things(actions, scene.world)
    actions = place_targets(actions, scene.world, st, origin)
    facts = robot_facts() + state_facts(st) + command_facts(actions, scene) + world_facts(actions, scene)
    sol = solve(facts, concerns(actions, st), horizon_hint(actions))
    if sol.errors:
        i, reason = sol.errors[0]
        seen = scene.seen.get(i)
        if reason.name == "object_not_on_side" and seen is not None and seen.place:
            # 去a306拿起左边的东西: the left as the robot will stand in a306
            reason = Function("object_not_on_side_at", [*reason.arguments, String(seen.place)])
        raise reason_error(from_said(i), reason, said, scene.world)
    if sol.steps < 0:
        raise PlanningError("no_plan", f"no plan of at most {MAX_STEPS} actions reaches every goal",
                            zh=zh_reason("no_plan", [MAX_STEPS]))
    scene.aways = {i: a["away_from"] for i, a in enumerate(actions) if a.get("away_from")}
    # 检查a308的爆炸物: a look for a thing, no side or tool said, faces the one in sight first
    scene.looks = {i for i, a in enumerate(actions) if a["verb"] == "Observe" and a.get("object")
                   and not a.get("direction") and not a["object"].get("dir") and a.get("use") in (None, "camera")}
    realiser = Realiser(scene)
    for _, prim, source in sol.acts:
        if prim.name == "refuse":
            raise reason_error(from_said(source), prim.arguments[0], said, scene.world)
        realiser.act(prim, from_said(source), source)
    pid = uuid.uuid4().hex[:12]
    planned = [PlannedAction(f"{pid}-{k + 1}", kind, params, source, est)
               for k, (kind, params, source, est) in enumerate(realiser.out)]
    text = "; ".join(describe(a.type, a.params) for a in planned) or "nothing to do: every goal already holds"
    # a command that begins with a v2 verb (停下然后后退, 加速) pre-empts what runs; one that begins
    # with a walk (前进两米后停下来拍照) waits its turn, its stop and speed changes in their place
    immediate = bool(said) and said[0]["verb"] in V2_VERBS
    return Plan(pid, immediate, planned, text, aims={planned[k].id: aim for k, aim in realiser.aims.items()})


def warm_up(world: Any = None) -> float:
    """Do now, once per process, what the first Command that needs the world would otherwise pay
    for (load the shipped world, build its floors' route planners, compile the Command schema,
    read the encodings' rules for slicing and ground them once), e.g. at service start. Returns
    the seconds it took."""
    import time

    from planning.paths import prepare

    from .validate import _validator

    t0 = time.perf_counter()
    _validator()
    world = default_world() if world is None else world
    prepare(world)
    view_of(world).located_places()
    prepare_slicing()
    plan({"actions": [{"verb": "Turn", "direction": "left", "angle_deg": 90}]}, None, world)
    return time.perf_counter() - t0
