"""Slicing (planning/tasks/slicing.py) leaves out only rules that cannot apply: the plans, costs and
refusals with and without it are the same, on the encodings and on a small program of its own."""
import functools
import random

import clingo
import pytest
from clingo import ast
from helpers_tasks import act, cmd, lifted, obj, place

import planning.tasks.planner as planner
from planning.tasks import PlanningError, plan
from planning.tasks import solver
from planning.tasks.slicing import Slicer

SMALL = """
p(X) :- q(X), r("a").
s(X) :- p(X).
t(f(X)) :- s(X), not u(X).
v(X) :- t(g(X)).
w :- r("b"), x.
x :- r("c").
{ y(X) : q(X) } 1.
z(X) :- y(X), r("a").
:- z(X), X > 2.
#show.
#show p/1. #show s/1. #show t/1. #show v/1. #show w/0. #show y/1. #show z/1.
"""


def _small():
    stmts = []
    ast.parse_string(SMALL, stmts.append)
    return stmts


def _models(stmts, facts):
    ctl = clingo.Control(["0", "--warn=none"])
    with ast.ProgramBuilder(ctl) as b:
        for s in stmts:
            b.add(s)
    ctl.add("base", [], "".join(f"{f}.\n" for f in facts))
    ctl.ground([("base", [])])
    out = []
    ctl.solve(on_model=lambda m: out.append(frozenset(map(str, m.symbols(shown=True)))))
    return set(out)


def test_small_program_same_answer_sets_with_fewer_rules():
    stmts = _small()
    slicer = Slicer(stmts)
    rnd = random.Random(3)
    pool = ([clingo.Function("q", [clingo.Number(n)]) for n in range(5)]
            + [clingo.Function("r", [clingo.String(c)]) for c in "abc"]
            + [clingo.Function("u", [clingo.Number(n)]) for n in range(3)])
    dropped = 0
    for _ in range(60):
        facts = rnd.sample(pool, rnd.randint(0, len(pool)))
        kept = slicer.keep(facts)
        dropped += len(stmts) - len(kept)
        assert _models(kept, facts) == _models(stmts, facts), facts
    assert dropped > 0


def test_small_program_drops_what_no_fact_supports():
    q1, ra = clingo.Function("q", [clingo.Number(1)]), clingo.Function("r", [clingo.String("a")])
    rules = lambda kept: [str(s) for s in kept if not str(s).startswith(("#program", "#show"))]
    # r("a") is no fact: p, s, t and z cannot hold, nor the constraint on z; w needs x, x needs
    # r("c"); v needs t(g(_)), which no rule makes. The choice stays.
    assert rules(Slicer(_small()).keep([q1])) == ["1 >= { y(X): q(X) }."]
    assert rules(Slicer(_small()).keep([q1, ra])) == [
        'p(X) :- q(X); r("a").', "s(X) :- p(X).", "t(f(X)) :- s(X); not u(X).", "1 >= { y(X): q(X) }.",
        'z(X) :- y(X); r("a").', "#false :- z(X); X > 2."]


def test_a_stop_grounds_none_of_the_manipulation_verbs_rules():
    from planning.tasks import facts as F
    from planning.tasks.robot import normalise_state

    def kept_for(command, state=None):
        _, actions = F.command_actions(command)
        st = normalise_state(state)
        facts = F.robot_facts() + F.state_facts(st) + F.command_facts(actions, F.Scene(st, None))
        slicer = solver._slicer(("manipulation",))
        return slicer, [str(s) for s in slicer.keep(facts)]

    slicer, stop = kept_for(cmd(act("Stop")))
    _, stretch = kept_for(cmd(act("Stretch", use="speculum")))
    assert len(stop) < len(stretch) < len(slicer.statements)
    assert not [s for s in stop if 'cmd(I,"TakeBack")' in s and ":-" in s]
    assert [s for s in stretch if 'stretch_speculum(I) :- cmd(I,"Stretch")' in s]


COMMANDS = [
    (cmd(act("Move", direction="forward", distance={"m": 1})), None),
    (cmd(act("Stop")), None),
    (cmd(act("PickUp", object=obj("可疑包裹"))), None),
    (cmd(act("Move", target=place("a306")), act("Observe", object=obj("箱子"))), None),
    (cmd(act("Clamp", object=obj("电线")), act("Cut", object=obj("电线")), act("TakeBack", use="scissors")), None),
    (cmd(act("PutDown", use="left_limb"), act("Turn", direction="right")), lifted("left_limb", holding="可疑包裹")),
    (cmd(act("Take", object=obj("可疑包裹"), target=place("a501"))), None),
    (cmd(act("Change", gait="2+4"), act("PutUp", use="left_limb")), None),
    (cmd(act("IncreaseSpeedTo", speed={"mm_s": 500})), None),                     # refused
    (cmd(act("Move", target=place("a999"))), None),                               # unknown place
    (cmd(act("Stretch", use="speculum"), act("Move", direction="forward")), None),
    (cmd(act("Loosen", use="clamp")), lifted("left_limb", holding="可疑包裹")),
]


def _outcome(command, state):
    try:
        p = plan(command, state)
    except PlanningError as e:
        return ("refused", e.reason, e.detail)
    return ("plan", len(p.actions), round(p.estimate_s, 2), sorted(a.type for a in p.actions))


@pytest.mark.parametrize("command,state", COMMANDS)
def test_plans_the_same_with_and_without_slicing(command, state, monkeypatch):
    sliced = _outcome(command, state)
    monkeypatch.setattr(planner, "solve", functools.partial(solver.solve, sliced=False))
    assert _outcome(command, state) == sliced
