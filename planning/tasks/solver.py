"""The incremental clingo loop: ground base once, then step(t)/derive(t)/check(t) for t = 1, 2, ...
until the goal query holds; within the first satisfiable horizon clingo optimises the
``#minimize`` statements (plan length, then estimated time)."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Iterable

import clingo

ENCODINGS = Path(__file__).resolve().parent / "encodings"
PROGRAM_FILES = ("robot.lp", "command.lp", "dynamics.lp", "plan.lp")
MAX_STEPS = 40


@dataclass
class Solution:
    """The optimal model's ``act/3`` atoms sorted by time, the static ``error/2`` atoms, and stats."""

    acts: list[tuple[int, clingo.Symbol, int]]
    errors: list[tuple[int, clingo.Symbol]]
    steps: int
    optimal: bool
    cost: list[int]


def _program_text() -> str:
    return "\n".join((ENCODINGS / name).read_text(encoding="utf-8") for name in PROGRAM_FILES)


_PROGRAM = _program_text()


def _errors(ctl: clingo.Control) -> list[tuple[int, clingo.Symbol]]:
    out = []
    for atom in ctl.symbolic_atoms.by_signature("error", 2):
        idx, reason = atom.symbol.arguments
        out.append((idx.number, reason))
    return sorted(out, key=lambda e: (e[0], str(e[1])))


def solve(facts: Iterable[clingo.Symbol], max_steps: int = MAX_STEPS) -> Solution:
    """Plan for the given facts. Returns a Solution with ``acts`` empty and ``errors`` set when the
    Command has static errors; ``steps == -1`` when no plan of at most ``max_steps`` exists."""
    ctl = clingo.Control(["--opt-mode=opt", "--warn=none"])
    ctl.add("base", [], _PROGRAM)
    ctl.add("facts", [], "".join(f"{s}.\n" for s in facts))
    ctl.ground([("base", []), ("facts", [])])
    errors = _errors(ctl)
    if errors:
        return Solution([], errors, 0, True, [])
    for t in range(0, max_steps + 1):
        parts = [("derive", [clingo.Number(t)]), ("check", [clingo.Number(t)])]
        if t > 0:
            parts.insert(0, ("step", [clingo.Number(t)]))
            ctl.release_external(clingo.Function("query", [clingo.Number(t - 1)]))
        ctl.ground(parts)
        ctl.assign_external(clingo.Function("query", [clingo.Number(t)]), True)
        best: list[clingo.Symbol] = []
        cost: list[int] = []
        proven = False
        with ctl.solve(yield_=True) as handle:
            for model in handle:
                best = model.symbols(shown=True)
                cost = list(model.cost)
                proven = model.optimality_proven
            result = handle.get()
        if result.satisfiable:
            acts = sorted(((s.arguments[0].number, s.arguments[1], s.arguments[2].number)
                           for s in best if s.name == "act"), key=lambda a: a[0])
            return Solution(acts, [], t, proven or result.exhausted, cost)
    return Solution([], [], -1, False, [])
