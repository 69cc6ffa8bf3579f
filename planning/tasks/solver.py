"""The incremental clingo loop: ground base once, then step(t)/derive(t)/check(t) for a growing
horizon (4, 8, 16, ... steps, each batch in one ground call) until the goal query at the horizon
holds. Plans are a prefix of busy steps, so minimising the busy steps (``#minimize`` priority 2)
finds the shortest plan within the horizon, and then the fastest (priority 1). Only the rules
that may apply to a solve's facts are grounded (slicing.py)."""
from __future__ import annotations

import itertools
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Iterable, Sequence

import clingo
from clingo import ast

from .slicing import Slicer

ENCODINGS = Path(__file__).resolve().parent / "encodings"
PROGRAM_FILES = ("robot.lp", "command.lp", "dynamics.lp", "plan.lp")
MAX_STEPS = 40
FIRST_HORIZON = 4
CONCERNS = ("places", "manipulation")


@dataclass
class Solution:
    """The optimal model's ``act/3`` atoms sorted by time, the static ``error/2`` atoms, the plan
    length, and the optimisation cost (actions, estimated ms) of the optimal model."""

    acts: list[tuple[int, clingo.Symbol, int]]
    errors: list[tuple[int, clingo.Symbol]]
    steps: int
    cost: list[int]


def _parse_program() -> dict[str, list[ast.AST]]:
    """The encodings parsed once per process, by concern: ``""`` for base/derive/step/check,
    ``"places"`` and ``"manipulation"`` for their parts. Each solve adds the parsed statements it
    needs (parsing text again would cost more than solving a one-verb Command)."""
    by_concern: dict[str, list[ast.AST]] = {}
    current = ""

    def keep(stmt: ast.AST) -> None:
        nonlocal current
        kind = stmt.ast_type
        if kind == ast.ASTType.Comment:
            return                          # clingo 5.8 parses comments as statements: each costs an add
        if kind == ast.ASTType.Program:
            current = next((c for c in CONCERNS if stmt.name.startswith(c)), "")
        by_concern.setdefault(current, []).append(stmt)

    for name in PROGRAM_FILES:
        current = ""
        ast.parse_string((ENCODINGS / name).read_text(encoding="utf-8"), keep)
    return by_concern


_PROGRAM = _parse_program()
_SLICERS: dict[tuple[str, ...], Slicer] = {}


def _slicer(concerns: Sequence[str]) -> Slicer:
    key = tuple(concerns)
    slicer = _SLICERS.get(key)
    if slicer is None:
        slicer = _SLICERS[key] = Slicer([s for c in ("", *key) for s in _PROGRAM.get(c, ())])
    return slicer


@lru_cache(maxsize=20_000)
def _fact_text(s: clingo.Symbol) -> str:
    """A fact as the parser reads it (writing a symbol is a call into clingo; most facts, the
    robot's and the world's, come again in every solve)."""
    return f"{s}.\n"


def prepare_slicing() -> None:
    """Read the encodings' rules for slicing now (about a tenth of a second, once per process)
    for every combination of concerns, not in the first solve that needs each."""
    for n in range(len(CONCERNS) + 1):
        for key in itertools.combinations(CONCERNS, n):
            _slicer(key)


def _ground_static(facts: list[clingo.Symbol], concerns: Sequence[str], sliced: bool) -> clingo.Control:
    """A Control with the facts and the rules that may apply to them, base and ``concerns`` grounded."""
    ctl = clingo.Control(["--opt-mode=opt", "--warn=none"])
    with ast.ProgramBuilder(ctl) as builder:
        slicer = _slicer(concerns)
        for stmt in slicer.keep(facts) if sliced else slicer.statements:
            builder.add(stmt)
    ctl.add("base", [], "".join(map(_fact_text, facts)))
    ctl.ground([("base", [])] + [(c, []) for c in concerns])
    return ctl


def _moves(ctl: clingo.Control) -> set[clingo.Symbol]:
    """Where the grounding says the clamp leaves things (``moved_to/3``), as ``moved/3`` facts.
    Each round settles at least the next move after those it was given, so a Command that lets go
    of things n times takes at most n + 1 rounds (``solve`` allows one per action, plus one);
    almost all take one (nothing is moved)."""
    return {clingo.Function("moved", a.symbol.arguments)
            for a in ctl.symbolic_atoms.by_signature("moved_to", 3) if a.is_fact}


def _errors(ctl: clingo.Control) -> list[tuple[int, clingo.Symbol]]:
    out = []
    for atom in ctl.symbolic_atoms.by_signature("error", 2):
        idx, reason = atom.symbol.arguments
        out.append((idx.number, reason))
    return sorted(out, key=lambda e: (e[0], str(e[1])))


def solve(facts: Iterable[clingo.Symbol], concerns: Sequence[str] = CONCERNS,
          first_horizon: int = FIRST_HORIZON, max_steps: int = MAX_STEPS, sliced: bool = True) -> Solution:
    """Plan for the given facts, grounding the program parts of ``concerns`` besides base, from
    ``first_horizon`` steps (a guess at the plan length: too short costs a second ground call),
    without the rules that cannot apply to the facts unless ``sliced`` is false.

    Returns a Solution with ``acts`` empty and ``errors`` set when the Command has static errors;
    ``steps == -1`` when no plan of at most ``max_steps`` exists."""
    facts = list(facts)
    moved: set[clingo.Symbol] = set()
    for _ in range(sum(f.name == "cmd" for f in facts) + 1):
        ctl = _ground_static(facts + sorted(moved), concerns, sliced)
        found = _moves(ctl)
        if found == moved:
            break
        moved = found
    errors = _errors(ctl)
    if errors:
        return Solution([], errors, 0, [])
    horizon, grounded = max(first_horizon, 1), -1
    while grounded < max_steps:
        horizon = min(horizon, max_steps)
        parts = []
        for t in range(grounded + 1, horizon + 1):
            n = [clingo.Number(t)]
            if t > 0:
                parts += [("step", n)] + [(f"{c}_step", n) for c in concerns]
            parts += [("derive", n)] + [(f"{c}_derive", n) for c in concerns] + [("check", n)]
        if grounded >= 0:
            ctl.release_external(clingo.Function("query", [clingo.Number(grounded)]))
        # one ground call for several steps: clingo's cost is per call far more than per step
        ctl.ground(parts)
        grounded = horizon
        ctl.assign_external(clingo.Function("query", [clingo.Number(horizon)]), True)
        best: list[clingo.Symbol] = []
        cost: list[int] = []
        with ctl.solve(yield_=True) as handle:
            for model in handle:          # the last model of an optimising solve is the optimum
                best = model.symbols(shown=True)
                cost = list(model.cost)
            result = handle.get()
        if result.satisfiable:
            acts = sorted(((s.arguments[0].number, s.arguments[1], s.arguments[2].number)
                           for s in best if s.name == "act"), key=lambda a: a[0])
            return Solution(acts, [], len(acts), cost)
        horizon *= 2
    return Solution([], [], -1, [])
