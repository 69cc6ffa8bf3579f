"""Drop the rules of the encodings that can never apply to a solve's facts, before grounding.

clingo's grounder costs about the same for each rule in each step whatever it derives, and most
rules of the encodings are about verbs, tools or fluents a given Command never touches (a Stop
grounded the rules of Take, Cut and Stretch too). A rule with a positive body atom that no fact
and no rule kept can produce derives nothing, so leaving it out changes no answer set.

The test runs on atom *shapes*: predicate names, string constants and function names, nested.
Variables, numbers, arithmetic and program parameters match anything, and literals that are
negated, in aggregates or conditional never drop a rule, so the test only ever keeps too much.
(Narrower shapes, a head variable taking the values of the atom that binds it, dropped about a
tenth more of the rules and saved as much grounding as working them out cost.)
"""
from __future__ import annotations

from typing import Optional, Sequence

import clingo
from clingo import ast

T = ast.ASTType
# a shape: None (anything), ("s", text), ("f", name, (shape, ...)) or ("pool", (shape, ...))
Shape = Optional[tuple]
Key = tuple[str, int]
CACHE_LIMIT = 50_000


def symbol_shape(s: clingo.Symbol) -> Shape:
    """The shape of a ground term: strings and function names kept, numbers free."""
    if s.type == clingo.SymbolType.Function:
        return ("f", s.name, tuple(symbol_shape(a) for a in s.arguments))
    if s.type == clingo.SymbolType.String:
        return ("s", s.string)
    return None


def _term_shape(t: ast.AST, params: frozenset[str]) -> Shape:
    kind = t.ast_type                               # each attribute read is a call into clingo
    if kind == T.SymbolicTerm:
        return symbol_shape(t.symbol)
    if kind == T.Function:
        if t.external:
            return None
        args = t.arguments
        if not args and t.name in params:           # step(t)'s t: a number once grounded
            return None
        return ("f", t.name, tuple(_term_shape(a, params) for a in args))
    if kind == T.Pool:
        return ("pool", tuple(_term_shape(a, params) for a in t.arguments))
    return None


def _match(a: Shape, b: Shape) -> bool:
    if a is None or b is None:
        return True
    if a[0] == "pool":
        return any(_match(x, b) for x in a[1])
    if b[0] == "pool":
        return any(_match(a, x) for x in b[1])
    if a[0] != b[0] or a[1] != b[1]:
        return False
    return a[0] == "s" or (len(a[2]) == len(b[2]) and all(map(_match, a[2], b[2])))


def _atoms(shape: Shape) -> list[Shape]:
    """A top-level pool of atoms (``limb("a"; "b").``) as its alternatives."""
    if shape is not None and shape[0] == "pool":
        return [x for alt in shape[1] for x in _atoms(alt)]
    return [shape]


def _key(shape: Shape) -> Optional[Key]:
    return (shape[1], len(shape[2])) if shape is not None and shape[0] == "f" else None


def _positive_atom(lit: ast.AST, params: frozenset[str]) -> Shape:
    """The shape of a plain positive literal's atom, else None."""
    if lit.ast_type != T.Literal or lit.sign != ast.Sign.NoSign:
        return None
    atom = lit.atom
    if atom.ast_type != T.SymbolicAtom:
        return None
    shape = _term_shape(atom.symbol, params)
    return shape if _key(shape) is not None else None


def _info_of(stmt: ast.AST, kind: ast.ASTType, params: frozenset[str]) -> tuple[list[Shape], list[Shape]]:
    """(the shapes of the atoms a rule derives, the distinct shapes of its plain positive body)."""
    heads: list[Shape] = []

    def literal(lit: ast.AST) -> None:
        lit_kind = lit.ast_type
        if lit_kind == T.ConditionalLiteral:
            literal(lit.literal)
        elif lit_kind == T.Literal and lit.atom.ast_type == T.SymbolicAtom:
            heads.extend(_atoms(_term_shape(lit.atom.symbol, params)))
        elif lit_kind != T.Literal or lit.atom.ast_type != T.BooleanConstant:
            heads.append(None)                      # not an atom: assume it derives anything
        # (#false: a constraint derives nothing)

    if kind == T.External:
        heads.extend(_atoms(_term_shape(stmt.atom.symbol, params)))
    else:
        head = stmt.head
        head_kind = head.ast_type
        if head_kind == T.Literal:
            literal(head)
        elif head_kind in (T.Disjunction, T.Aggregate):
            for e in head.elements:
                literal(e)
        elif head_kind == T.HeadAggregate:
            for e in head.elements:
                literal(e.condition)
        else:
            heads.append(None)
    body: list[Shape] = []
    for lit in stmt.body:
        shape = _positive_atom(lit, params)
        if shape is not None and shape not in body:
            body.append(shape)
    return heads, body


# a statement's (heads, body) shapes (None: kept whatever the facts), once per statement object,
# whichever program parts it is sliced with
_INFO: dict[int, tuple[ast.AST, Optional[tuple[list[Shape], list[Shape]]]]] = {}


def _info(stmt: ast.AST, params: frozenset[str]) -> Optional[tuple[list[Shape], list[Shape]]]:
    hit = _INFO.get(id(stmt))
    if hit is None or hit[0] is not stmt:
        kind = stmt.ast_type
        hit = _INFO[id(stmt)] = (stmt, _info_of(stmt, kind, params) if kind in (T.Rule, T.External) else None)
    return hit[1]


class Slicer:
    """The statements of some program parts, prepared once; ``keep(facts)`` returns those that
    may apply to the facts, in their order (``#program``, ``#show``, ``#minimize`` ... always)."""

    def __init__(self, statements: Sequence[ast.AST]) -> None:
        self.statements = list(statements)
        self._heads: list[list[Shape]] = []
        self._need: list[int] = []                  # plain positive body shapes per statement
        self._occ: list[tuple[int, Shape]] = []     # (statement, body shape), each occurrence
        self._uses: dict[Key, list[int]] = {}       # occurrences by the shape's name and arity
        self._free: list[int] = []                  # statements kept whatever the facts
        params: frozenset[str] = frozenset()
        for i, stmt in enumerate(self.statements):
            if stmt.ast_type == T.Program:
                params = frozenset(p.name for p in stmt.parameters)
            info = _info(stmt, params)
            heads, body = info if info is not None else ([], [])
            self._heads.append(heads)
            self._need.append(len(body))
            for shape in body:
                self._uses.setdefault(_key(shape), []).append(len(self._occ))
                self._occ.append((i, shape))
            if not body:
                self._free.append(i)
        self._supports: dict[Shape, tuple[int, ...]] = {}   # occurrences an atom shape matches
        self._facts: dict[clingo.Symbol, Shape] = {}

    def _supported(self, shape: Shape) -> Optional[tuple[int, ...]]:
        """The body occurrences (indices into ``_occ``) an atom of this shape matches; None for
        a shape with no name, which might match any."""
        if shape is None or shape[0] != "f":
            return None
        hit = self._supports.get(shape)
        if hit is None:
            hit = tuple(n for n in self._uses.get(_key(shape), ()) if _match(self._occ[n][1], shape))
            self._supports[shape] = hit
        return hit

    def keep(self, facts: Sequence[clingo.Symbol]) -> list[ast.AST]:
        need = list(self._need)
        met = bytearray(len(self._occ))
        kept = bytearray(len(self.statements))
        seen: set[Shape] = set()
        todo: list[Shape] = []
        if len(self._facts) > CACHE_LIMIT or len(self._supports) > CACHE_LIMIT:
            self._facts.clear()                     # poses and names of many solves: start again
            self._supports.clear()
        for f in facts:
            shape = self._facts.get(f)
            if shape is None:
                shape = self._facts[f] = symbol_shape(f)
            if shape not in seen:
                seen.add(shape)
                todo.append(shape)

        def derive(i: int) -> None:
            kept[i] = 1
            for h in self._heads[i]:
                if h not in seen:
                    seen.add(h)
                    todo.append(h)

        for i in self._free:
            derive(i)
        while todo:
            hit = self._supported(todo.pop())
            if hit is None:
                return list(self.statements)
            for n in hit:
                if met[n]:
                    continue
                met[n] = 1
                i = self._occ[n][0]
                need[i] -= 1
                if need[i] == 0:
                    derive(i)
        return [s for s, k in zip(self.statements, kept) if k]
