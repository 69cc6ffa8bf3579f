"""Reader for the standard grid benchmark formats (Sturtevant 2012): ``.map`` grids and ``.map.scen`` scenarios.

A ``.map`` file is a four-line header (``type octile``, ``height H``, ``width W``, ``map``)
followed by H rows of W characters. ``.``, ``G`` and ``S`` (swamp) are passable ground;
``@``, ``O`` (out of bounds), ``T`` (trees) and ``W`` (water, not passable from ground) are blocked.
A scenario line is ``bucket map width height start_x start_y goal_x goal_y optimal_length``
with x the column and y the row; the optimal length uses diagonal cost √2 and forbids corner cutting.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .errors import MapFormatError

PASSABLE = frozenset(".GS")
BLOCKED = frozenset("@OTW")


@dataclass(frozen=True)
class Scenario:
    """One benchmark query: start and goal as (row, col), and the optimal octile length."""

    bucket: int
    map_name: str
    width: int
    height: int
    start: tuple[int, int]
    goal: tuple[int, int]
    optimal: float


def parse_map(text: str, path: str | None = None) -> np.ndarray:
    """Parse ``.map`` text into a (H, W) bool array, True where blocked. Raises MapFormatError."""
    lines = text.splitlines()
    header: dict[str, str] = {}
    i = 0
    while i < len(lines):
        line = lines[i].strip()
        i += 1
        if not line:
            continue
        if line == "map":
            break
        parts = line.split()
        if len(parts) != 2:
            raise MapFormatError(f"bad header line {line!r}", path, i)
        header[parts[0]] = parts[1]
    else:
        raise MapFormatError("no 'map' line ending the header", path)
    for key in ("type", "height", "width"):
        if key not in header:
            raise MapFormatError(f"header lacks '{key}'", path)
    if header["type"] != "octile":
        raise MapFormatError(f"map type {header['type']!r} is not 'octile'", path)
    try:
        h, w = int(header["height"]), int(header["width"])
    except ValueError as exc:
        raise MapFormatError(f"height/width not integers: {exc}", path) from exc
    if h <= 0 or w <= 0:
        raise MapFormatError(f"empty map {h}x{w}", path)
    rows = [ln.rstrip("\r\n ") for ln in lines[i:]]
    while rows and not rows[-1]:
        rows.pop()
    if len(rows) != h:
        raise MapFormatError(f"header says {h} rows, file has {len(rows)}", path)
    allowed = PASSABLE | BLOCKED
    for k, row in enumerate(rows):
        if len(row) != w:
            raise MapFormatError(f"row has {len(row)} cells, header says {w}", path, i + k + 1)
        bad = set(row) - allowed
        if bad:
            raise MapFormatError(f"unknown cell characters {sorted(bad)!r}", path, i + k + 1)
    chars = np.frombuffer("".join(rows).encode("ascii"), dtype=np.uint8).reshape(h, w)
    passable = np.isin(chars, np.frombuffer("".join(sorted(PASSABLE)).encode(), dtype=np.uint8))
    return ~passable


def load_map(path: str | Path) -> np.ndarray:
    """Read a ``.map`` file into a (H, W) bool array, True where blocked."""
    p = Path(path)
    try:
        text = p.read_text(encoding="ascii")
    except (OSError, UnicodeDecodeError) as exc:
        raise MapFormatError(f"cannot read: {exc}", str(p)) from exc
    return parse_map(text, str(p))


def dump_map(blocked: np.ndarray) -> str:
    """The ``.map`` text of a (H, W) blocked array ('.' free, '@' blocked)."""
    h, w = blocked.shape
    body = "\n".join("".join("@" if b else "." for b in row) for row in blocked)
    return f"type octile\nheight {h}\nwidth {w}\nmap\n{body}\n"


def load_scenarios(path: str | Path) -> list[Scenario]:
    """Read a ``.map.scen`` file (version 1). Raises MapFormatError on a malformed line."""
    p = Path(path)
    try:
        lines = p.read_text(encoding="utf-8").splitlines()
    except (OSError, UnicodeDecodeError) as exc:
        raise MapFormatError(f"cannot read: {exc}", str(p)) from exc
    out: list[Scenario] = []
    for n, line in enumerate(lines, 1):
        s = line.strip()
        if not s or s.startswith("version"):
            continue
        parts = s.split("\t") if "\t" in s else s.split()
        if len(parts) != 9:
            raise MapFormatError(f"scenario has {len(parts)} fields, expected 9", str(p), n)
        try:
            b, w, h, sx, sy, gx, gy = (int(parts[k]) for k in (0, 2, 3, 4, 5, 6, 7))
            opt = float(parts[8])
        except ValueError as exc:
            raise MapFormatError(f"bad number: {exc}", str(p), n) from exc
        out.append(Scenario(b, parts[1], w, h, (sy, sx), (gy, gx), opt))
    return out


def check_scenarios(blocked: np.ndarray, scenarios: list[Scenario], map_path: str | Path | None = None,
                    scen_path: str | Path | None = None) -> None:
    """Raise MapFormatError when the scenarios were made for a map of another size.

    Every scenario line names its map and that map's width and height; a file for another map
    would otherwise give ``off_map`` (or wrong answers) on every line."""
    h, w = blocked.shape
    for n, s in enumerate(scenarios, 1):
        if (s.width, s.height) != (w, h):
            mine = f" ({Path(map_path).name})" if map_path else ""
            raise MapFormatError(f"size mismatch: the scenarios are for {s.map_name} ({s.width}x{s.height}), "
                                 f"the map{mine} is {w}x{h}", str(scen_path) if scen_path else None)


def sample_indices(total: int, limit: int | None) -> list[int]:
    """Indices floor(i*S/N) for i = 0..N-1 (all of them when N is None or >= S)."""
    if limit is None or limit >= total:
        return list(range(total))
    if limit <= 0:
        return []
    return [i * total // limit for i in range(limit)]
