"""Scoring speech input: character error rate (raw vs corrected) and frame accuracy of the Commands."""
from __future__ import annotations

import json
import re
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Iterable, Optional

from .voices import DIGITS as _DIGITS, say_integer as _say


def canonical(text: str) -> str:
    """The form both sides of a CER are compared in: lower case, no punctuation or spaces, numbers
    as spoken (5米 and 五米 are the same speech), room codes digit by digit (a506 → a五零六)."""
    t = text.lower()
    t = re.sub(r"([a-z])(\d{3,4})", lambda m: m.group(1) + "".join(_DIGITS[int(c)] for c in m.group(2)), t)
    t = re.sub(r"(\d)\+(\d)", lambda m: _DIGITS[int(m.group(1))] + "加" + _DIGITS[int(m.group(2))], t)
    t = re.sub(r"\d+", lambda m: _say(int(m.group(0))) if len(m.group(0)) < 5 else m.group(0), t)
    t = t.replace("诶", "a").replace("两", "二")
    return re.sub(r"[\s，。、！？,.!?;；:：\"'“”‘’()（）]", "", t)


def edit_distance(a: str, b: str) -> int:
    """Levenshtein distance between two strings."""
    prev = list(range(len(b) + 1))
    for i, ca in enumerate(a, 1):
        cur = [i]
        for j, cb in enumerate(b, 1):
            cur.append(min(prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (ca != cb)))
        prev = cur
    return prev[-1]


def frame(command: dict) -> dict:
    """A Command's meaning, without its text: what frame accuracy compares."""
    return {k: command.get(k) for k in ("actions", "deixis", "needs", "error")}


@dataclass
class Row:
    file: str
    voice: str
    ref: str
    raw: str
    text: str
    frame_ok: Optional[bool]
    seconds: float
    audio_s: float
    constrained: bool = False     # the grammar-constrained second pass chose the text


def evaluate(manifest: Path, parse=None, limit: Optional[int] = None, voice: Optional[str] = None) -> list[Row]:
    """Transcribe every fixture in ``manifest`` (jsonl: file, voice, text, command) and, when a parser
    is given, compare the parsed Command's frame with the expected one."""
    from .audio import decode_audio
    from .recognizer import transcribe

    rows: list[Row] = []
    lines = [json.loads(line) for line in manifest.read_text(encoding="utf-8").splitlines() if line.strip()]
    for item in lines:
        # The tuning sets (tests/speech/make_devset.py) name a source, and no voice for espeak's.
        item.setdefault("voice", item.get("source") or "?")
    if voice:
        lines = [item for item in lines if voice in item["voice"]]
    for item in lines[:limit]:
        data = (manifest.parent / item["file"]).read_bytes()
        audio = decode_audio(data)
        start = time.perf_counter()
        tr = transcribe(audio)
        ok = None
        if parse is not None:
            got = parse(tr.text).to_json()
            # No command expected (noise, talk): right when nothing is to be executed.
            ok = (not got["actions"]) if item["command"] is None else frame(got) == frame(item["command"])
        rows.append(Row(item["file"], item["voice"], item["text"], tr.raw, tr.text, ok,
                        time.perf_counter() - start, audio.size / 16000, "constrained" in tr.warnings))
    return rows


def cer(rows: Iterable[Row], field: str) -> float:
    """Character error rate of ``field`` (``raw`` or ``text``) against the references."""
    errors = total = 0
    for r in rows:
        ref = canonical(r.ref)
        errors += edit_distance(ref, canonical(getattr(r, field)))
        total += len(ref)
    return errors / max(total, 1)


def report(rows: list[Row]) -> str:
    """The table: per voice and overall, CER raw, CER corrected (the final text), frame accuracy,
    how often the constrained second pass chose the text, real-time factor."""
    lines = [f"{'voice':28s} {'n':>3s} {'CER raw':>8s} {'CER corr':>8s} {'frame acc':>9s} {'2nd pass':>8s} {'RTF':>6s}"]
    voices = sorted({r.voice for r in rows}) + ["all"]
    for v in voices:
        sel = [r for r in rows if v == "all" or r.voice == v]
        judged = [r for r in sel if r.frame_ok is not None]
        acc = f"{100 * sum(r.frame_ok for r in judged) / len(judged):8.2f}%" if judged else "      n/a"
        rtf = sum(r.seconds for r in sel) / max(sum(r.audio_s for r in sel), 1e-9)
        lines.append(f"{v:28s} {len(sel):3d} {100 * cer(sel, 'raw'):7.2f}% {100 * cer(sel, 'text'):7.2f}% "
                     f"{acc} {sum(r.constrained for r in sel):8d} {rtf:6.3f}")
    lines.append("paper's speech mode (iFlytek dictation + parser): frame accuracy 88.75%")
    return "\n".join(lines)
