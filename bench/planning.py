"""Benchmark: clingo task planning (planning.tasks) solve time and plan optimality.

    python bench/planning.py [--repeat 30]

1. Solve time (facts -> optimal act/3 atoms, wall clock and process CPU) and whole ``plan()``
   time, median and p95, for one-verb Commands and for three-verb Commands with preconditions.
   Targets on 2 cores: one verb <= 20 ms, three verbs <= 100 ms. The baseline, measured in the
   same run on the same Commands, is the unspecialised loop: every rule of every program part
   grounded and a horizon grown from one step (one ground call per doubling); beside it, the
   planner's parts and horizon with every rule (no slicing).
   The audited verbs (PickUp, Clamp, Stretch: one verb each, whole ``plan()``) are listed one
   by one, and the first ``plan()`` that needs the world is timed in a fresh process, cold and
   after ``warm_up()``.
2. Optimality: on small Commands, a brute-force uniform-cost search over sequences of primitive
   actions, written here apart from the encodings from the rules of spec/robot.md (stable gait
   for a lifted limb, tools work on a lifted limb, a limb lowers with its tools at rest, walking
   with the speculum in, Command actions in order), gives the fewest actions and then the least
   estimated time; the planner's plan must match both.
"""
from __future__ import annotations

import argparse
import heapq
import itertools
import os
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from planning.tasks import plan  # noqa: E402
from planning.tasks import facts as F  # noqa: E402
from planning.tasks.robot import normalise_state, robot_data  # noqa: E402
from planning.tasks.solver import solve  # noqa: E402
from planning.tasks.worldview import WorldView, default_world  # noqa: E402

SLOTS = ("verb", "use", "object", "target", "direction", "distance", "angle_deg", "duration_s",
         "speed", "gait")


def act(verb, **slots):
    d = dict.fromkeys(SLOTS)
    d["verb"] = verb
    d.update(slots)
    return d


def cmd(*actions):
    return {"text": "", "actions": list(actions), "deixis": None, "needs": [], "error": None}


def obj(name):
    return {"name": name, "dir": None, "at": None}


def place(name, kind="indoor", relation="to"):
    return {"name": name, "kind": kind, "relation": relation, "in": [], "dir": None}


def wire_in_reach():
    o = next(o for o in default_world().objects if o["name"] == "电线" and o["floor"] == 3)
    return {"pose": {"x": o["x"], "y": o["y"] - 0.01 - 0.37, "z": 0.0, "yaw": 90.0}, "floor": 3}


LIFTED_L = {"gait": "1+5", "limbs": {"left_limb": "lifted"}}

ONE_VERB = [
    ("walk 1 m", cmd(act("Move", direction="forward", distance={"m": 1})), None),
    ("turn left 90", cmd(act("Turn", direction="left", angle_deg=90)), None),
    ("move back", cmd(act("MoveBack", direction="backward")), None),
    ("turn around", cmd(act("TurnAround")), None),
    ("stop", cmd(act("Stop")), None),
    ("change gait", cmd(act("Change", gait="2+4")), None),
    ("speed up", cmd(act("IncreaseSpeed")), None),
    ("keep 5 s", cmd(act("Keep", duration_s=5)), None),
    ("put up left", cmd(act("PutUp", use="left_limb")), None),
    ("loosen clamp", cmd(act("Loosen", use="clamp")), None),
    ("pick up parcel", cmd(act("PickUp", object=obj("可疑包裹"))), None),
    ("clamp wire", cmd(act("Clamp", object=obj("电线"))), "wire"),
    ("stretch speculum", cmd(act("Stretch", use="speculum")), None),
]
# the verbs the QA audit timed one by one (plan() CPU median each, target <= 20 ms)
AUDITED = ("pick up parcel", "clamp wire", "stretch speculum")
THREE_VERB = [
    ("lift, keep, lower", cmd(act("PutUp", use="left_limb"), act("Keep", duration_s=5),
                              act("PutDown", use="left_limb")), None),
    ("lift, walk, lower", cmd(act("PutUp", use="right_limb"), act("Move", direction="forward"),
                              act("PutDown", use="right_limb")), None),
    ("2+4, lift, walk", cmd(act("Change", gait="2+4"), act("PutUp", use="left_limb"),
                            act("Move", direction="forward", distance={"amount": "little"})), None),
    ("clamp, cut, back", cmd(act("Clamp", object=obj("电线")), act("Cut", object=obj("电线")),
                             act("TakeBack", use="scissors")), "wire"),
    ("cut, back, turn", cmd(act("Cut", object=obj("电线")), act("TakeBack", use="scissors"),
                            act("TurnAround")), "wire"),
    ("put down held, turn, walk", cmd(act("PutDown", use="left_limb"), act("Turn", direction="right"),
                                      act("Move", direction="forward")),
     "held"),
]


def state_for(tag):
    if tag == "wire":
        return wire_in_reach()
    if tag == "held":
        return dict(LIFTED_L, holding="可疑包裹")
    return None


def solver_inputs(command, state):
    """What plan() hands to the solver, built the same way (so solve time is measured alone)."""
    _, actions = F.command_actions(command)
    st = normalise_state(state)
    world = default_world() if F.needs_world(actions, st) else None
    scene = F.Scene(st, WorldView(world) if world is not None else None)
    if world is not None:
        if st.get("floor") is None:
            st["floor"] = int(world.start["floor"])
    facts = (F.robot_facts() + F.state_facts(st) + F.command_facts(actions, scene)
             + F.world_facts(actions, scene))
    return facts, F.concerns(actions, st), F.horizon_hint(actions)


def pct(xs, q):
    xs = sorted(xs)
    return xs[min(len(xs) - 1, int(round(q * (len(xs) - 1))))]


def time_group(cases, repeat, per_case=None):
    """Per solve: wall ms, CPU ms; CPU ms unsliced; baseline CPU ms; whole plan() wall ms.
    ``per_case`` (a dict) gets each case's whole plan() CPU ms."""
    ours, ours_cpu, unsliced_cpu, base_cpu, whole = [], [], [], [], []
    for name, command, tag in cases:
        state = state_for(tag)
        facts, concerns, hint = solver_inputs(command, state)
        plan(command, state)                         # warm caches (world, routes)
        for _ in range(repeat):
            t0, c0 = time.perf_counter(), time.process_time()
            solve(facts, concerns, hint)
            ours.append(1000 * (time.perf_counter() - t0))
            ours_cpu.append(1000 * (time.process_time() - c0))
            c0 = time.process_time()
            solve(facts, concerns, hint, sliced=False)
            unsliced_cpu.append(1000 * (time.process_time() - c0))
            c0 = time.process_time()
            solve(facts, ("places", "manipulation"), 1, sliced=False)
            base_cpu.append(1000 * (time.process_time() - c0))
            t0, c0 = time.perf_counter(), time.process_time()
            plan(command, state)
            whole.append(1000 * (time.perf_counter() - t0))
            if per_case is not None:
                per_case.setdefault(name, []).append(1000 * (time.process_time() - c0))
    return ours, ours_cpu, unsliced_cpu, base_cpu, whole


FIRST_CALL = """
import sys, time
sys.path.insert(0, {root!r})
t0 = time.perf_counter()
from planning.tasks import plan, warm_up
warm = warm_up() if {warm} else 0.0
c = {command!r}
t1 = time.perf_counter()
plan(c)
print(warm, time.perf_counter() - t1)
"""


def first_call(command, warm):
    """(warm_up seconds, seconds of the first plan() that needs the world) in a fresh process."""
    import subprocess

    code = FIRST_CALL.format(root=str(ROOT), warm=warm, command=command)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    w, first = out.stdout.split()
    return float(w), float(first)


# ---- brute force -------------------------------------------------------------------------------

REST = {"clamp": "closed", "scissors": "closed", "speculum": "retracted"}
TOOL_LIMB = {"clamp": "left_limb", "scissors": "right_limb", "speculum": "right_limb"}
OPS = {("clamp", "open"): "open", ("clamp", "close"): "closed", ("scissors", "open"): "open",
       ("scissors", "close"): "closed", ("speculum", "extend"): "extended",
       ("speculum", "retract"): "retracted"}
STABLE = "1+5"


def brute_force(command, state, target="O"):
    """Fewest actions, then least estimated seconds, over every sequence of primitive actions.

    The one object (``target``) is within reach from the start, as in the cases given."""
    r = robot_data()
    st = normalise_state(state)
    acts = command["actions"]
    pref0 = st["gait"] if all(v == "down" for v in st["limbs"].values()) else r["preferred_gait"]

    def pref_at(i):
        for a in reversed(acts[:i + 1]):
            if a.get("gait") and a["verb"] in ("Change", "Move", "MoveBack"):
                return a["gait"]
        return pref0

    def wanted(s, i):
        return STABLE if "lifted" in dict(s["limbs"]).values() else pref_at(i)

    def limb_of(a):
        u = a.get("use")
        return {"leg_1": "left_limb", "leg_2": "right_limb", "clamp": "left_limb",
                "scissors": "right_limb", "speculum": "right_limb"}.get(u, u)

    def goals_hold(s, i):
        a, v = acts[i], acts[i]["verb"]
        limbs, tools = dict(s["limbs"]), dict(s["tools"])
        gait_ok = s["gait"] == wanted(s, i)
        if v in ("Move", "MoveBack", "Turn", "TurnAround", "Keep"):
            return i in s["done_prims"]
        if v == "Change":
            return gait_ok
        if v == "PutUp":
            return limbs[limb_of(a)] == "lifted"
        if v == "PutDown":
            return limbs[limb_of(a)] == "down" and gait_ok
        if v == "Loosen":
            return tools[a.get("use") or "clamp"] == "open"
        if v == "TakeBack":
            L = limb_of(a)
            return (limbs[L] == "down" and gait_ok
                    and all(tools[t] == REST[t] for t, l in TOOL_LIMB.items() if l == L))
        if v == "Cut":
            return target in s["cut"]
        if v == "Clamp":
            return s["holding"] == target
        raise ValueError(v)

    def uses(i, L):
        v = acts[i]["verb"]
        return (v in ("PutUp", "Loosen") and limb_of(acts[i]) == L
                or v == "Loosen" and acts[i].get("use") is None and L == "left_limb"
                or v == "Cut" and L == "right_limb" or v == "Clamp" and L == "left_limb")

    def lowers(i, L):
        v = acts[i]["verb"]
        return v in ("PutDown", "TakeBack") and limb_of(acts[i]) == L

    def advance(s):
        i = s["next"]
        while i < len(acts) and goals_hold(s, i):
            i += 1
        s["next"] = i
        return s

    def freeze(s):
        return (s["gait"], s["limbs"], s["tools"], s["holding"], s["reached"], s["cut"],
                s["done_prims"], s["next"])

    def prim_time(kind, a, gait, speed, lifted_n=0):
        if kind == "walk":
            dist = a.get("distance") or {}
            d = (dist["m"] if "m" in dist else dist["steps"] * r["distance_m"]["step"] if "steps" in dist
                 else r["distance_m"]["little"] if dist else r["distance_m"]["default_move"])
            cap = r["speed_mm_s"]["max_by_lifted_limbs"][str(lifted_n)]
            return d / (min(speed, cap) / 1000)
        if kind == "turn":
            ang = a.get("angle_deg") or (180 if a["verb"] == "TurnAround" else r["default_turn_deg"])
            return ang / r["turn_rate_deg_s"][gait]
        if kind == "wait":
            return a.get("duration_s") or r["default_keep_s"]
        return r["duration_s"][kind]

    def successors(s):
        i = s["next"]
        limbs, tools = dict(s["limbs"]), dict(s["tools"])
        reached = dict(s["reached"])
        lifted = [L for L, v in limbs.items() if v == "lifted"]
        a = acts[i]
        v = a["verb"]
        if v in ("Move", "MoveBack", "Turn", "TurnAround", "Keep") and i not in s["done_prims"]:
            loco = v != "Keep"
            if not loco or (s["gait"] == wanted(s, i) and tools["speculum"] == "retracted"):
                kind = {"Keep": "wait", "Turn": "turn", "TurnAround": "turn"}.get(v, "walk")
                yield kind, prim_time(kind, a, s["gait"], st["speed_mm_s"], len(lifted)), dict(
                    s, done_prims=s["done_prims"] | {i}, reached=tuple(sorted(
                        (L, x) for L, x in reached.items() if not loco or x == "carry")))
        for g in ("3+3", "2+4", "1+5"):
            if g != s["gait"] and (not lifted or g == STABLE):
                yield "set_gait", r["duration_s"]["set_gait"], dict(s, gait=g)
        for L in ("left_limb", "right_limb"):
            if limbs[L] == "down" and s["gait"] == STABLE and uses(i, L):
                yield "limb_lift", r["duration_s"]["limb_lift"], dict(
                    s, limbs=tuple(sorted({**limbs, L: "lifted"}.items())))
            if (limbs[L] == "lifted" and lowers(i, L) and not (L == "left_limb" and s["holding"])
                    and all(tools[t] == REST[t] for t, l in TOOL_LIMB.items() if l == L)):
                yield "limb_lower", r["duration_s"]["limb_lower"], dict(
                    s, limbs=tuple(sorted({**limbs, L: "down"}.items())),
                    reached=tuple(sorted((k, x) for k, x in reached.items() if k != L)))
            if limbs[L] == "lifted":
                for x in (target, "ground", "carry", "front"):
                    if reached.get(L) == x or (L == "right_limb" and tools["speculum"] == "extended"):
                        continue
                    if L == "left_limb" and x == target and s["holding"] == target:
                        continue
                    yield "limb_reach", r["duration_s"]["limb_reach"], dict(
                        s, reached=tuple(sorted({**reached, L: x}.items())))
        for (t, op), res in OPS.items():
            if limbs[TOOL_LIMB[t]] != "lifted" or tools[t] == res:
                continue
            ns = dict(s, tools=tuple(sorted({**tools, t: res}.items())))
            if t == "clamp" and op == "close" and reached.get("left_limb") == target \
                    and acts[i]["verb"] == "Clamp":
                ns["holding"] = target
            if t == "clamp" and op == "open" and s["holding"]:
                if acts[i]["verb"] not in ("PutDown", "Loosen"):
                    continue
                if acts[i]["verb"] == "PutDown" and reached.get("left_limb") != "ground":
                    continue                 # PutDown sets what it holds down, it does not drop it
                ns["holding"] = None
            if t == "scissors" and op == "close" and reached.get("right_limb") == target:
                ns["cut"] = s["cut"] | {target}
            yield "tool", r["duration_s"]["tool"], ns

    start = advance({"gait": st["gait"], "limbs": tuple(sorted(st["limbs"].items())),
                     "tools": tuple(sorted(st["tools"].items())), "holding": st.get("holding"),
                     "reached": (), "cut": frozenset(), "done_prims": frozenset(), "next": 0})
    tie = itertools.count()
    frontier = [((0, 0.0), next(tie), start)]
    seen = {}
    while frontier:
        (n, secs), _, s = heapq.heappop(frontier)
        if s["next"] == len(acts):
            return n, secs
        key = freeze(s)
        if key in seen:
            continue
        seen[key] = (n, secs)
        if n >= 14:
            continue
        for _, dt, ns in successors(s):
            ns = advance(ns)
            if freeze(ns) not in seen:
                heapq.heappush(frontier, ((n + 1, round(secs + dt, 6)), next(tie), ns))
    return None


OPTIMALITY = [
    ("put up left", cmd(act("PutUp", use="left_limb")), None),
    ("put down left", cmd(act("PutDown", use="left_limb")), LIFTED_L),
    ("put down held", cmd(act("PutDown", use="left_limb")), dict(LIFTED_L, holding="可疑包裹")),
    ("take back speculum", cmd(act("TakeBack", use="speculum")),
     {"gait": "1+5", "limbs": {"right_limb": "lifted"}, "tools": {"speculum": "extended"}}),
    ("lift, keep, lower", THREE_VERB[0][1], None),
    ("lift, walk, lower", THREE_VERB[1][1], None),
    ("2+4, lift, walk", THREE_VERB[2][1], None),
    ("walk with speculum out", cmd(act("Move", direction="forward")),
     {"gait": "1+5", "limbs": {"right_limb": "lifted"}, "tools": {"speculum": "extended"}}),
    ("cut in reach", cmd(act("Cut", object=obj("电线"))), "wire"),
    ("clamp, cut, back", THREE_VERB[3][1], "wire"),
    ("loosen, then walk", cmd(act("Loosen", use="scissors"), act("Move", direction="forward")), None),
]


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=30)
    args = ap.parse_args()
    load = os.getloadavg()[0]
    print(f"load average {load:.2f} on {os.cpu_count()} cores: the machine is shared, so targets are "
          "judged on process CPU time (what one solve costs on a core of its own)")
    print()
    print(f"{'group':<12}{'cases':>6}{'wall med':>10}{'wall p95':>10}{'cpu med':>9}{'cpu p95':>9}"
          f"{'plan() med':>12}{'unsliced':>10}{'base cpu':>10}{'speed-up':>10}{'target':>8}{'':>6}")
    ok = True
    per_case: dict[str, list[float]] = {}
    for name, cases, target in (("one verb", ONE_VERB, 20.0), ("three verbs", THREE_VERB, 100.0)):
        ours, cpu, unsliced, base, whole = time_group(cases, args.repeat, per_case)
        hit = pct(cpu, 0.95) <= target
        ok &= hit
        print(f"{name:<12}{len(cases):>6}{statistics.median(ours):>8.1f}ms{pct(ours, 0.95):>8.1f}ms"
              f"{statistics.median(cpu):>7.1f}ms{pct(cpu, 0.95):>7.1f}ms"
              f"{statistics.median(whole):>10.1f}ms{statistics.median(unsliced):>8.1f}ms"
              f"{statistics.median(base):>8.1f}ms"
              f"{statistics.median(base) / statistics.median(cpu):>9.2f}x{target:>6.0f}ms"
              f"{'ok' if hit else 'MISS':>6}")
    print("(cpu and unsliced: the planner's program parts and horizon, with and without the rules that\n"
          " cannot apply to the facts left out (planning/tasks/slicing.py); base: every rule of every\n"
          " program part grounded, horizon grown from one step; speed-up: base over cpu, medians)")
    print()
    print(f"{'audited verb':<20}{'plan() cpu med':>16}{'p95':>9}{'target':>8}")
    for name in AUDITED:
        xs = per_case[name]
        hit = statistics.median(xs) <= 20.0
        ok &= hit
        print(f"{name:<20}{statistics.median(xs):>14.1f}ms{pct(xs, 0.95):>7.1f}ms{20:>6}ms{'ok' if hit else 'MISS':>6}")
    print()
    pick = ONE_VERB[[n for n, _, _ in ONE_VERB].index("pick up parcel")][1]
    _, cold = first_call(pick, False)
    warm_s, warmed = first_call(pick, True)
    print(f"first plan() that needs the world, fresh process: {1000 * cold:.0f} ms cold; "
          f"{1000 * warmed:.0f} ms after warm_up() ({1000 * warm_s:.0f} ms at start): "
          f"{cold / warmed:.1f}x")
    print()
    print(f"{'optimality case':<26}{'planner n':>10}{'brute n':>9}{'planner s':>11}{'brute s':>9}  ")
    for name, command, st in OPTIMALITY:
        state = state_for(st) if isinstance(st, str) or st is None else st
        p = plan(command, state)
        bf = brute_force(command, state)
        n, secs = len(p.actions), p.estimate_s
        good = bf is not None and n == bf[0] and abs(secs - bf[1]) < 0.05
        ok &= good
        bn, bs = bf if bf else (None, None)
        print(f"{name:<26}{n:>10}{bn!s:>9}{secs:>10.2f}s{bs if bs is None else round(bs, 2)!s:>8}s"
              f"  {'optimal' if good else 'NOT OPTIMAL'}")
    print()
    print("all targets met and every plan optimal" if ok else "some target or optimality check FAILED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
