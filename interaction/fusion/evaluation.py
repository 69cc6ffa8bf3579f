"""Posture–speech fusion accuracy, like the paper's Tables 13–14.

Ten deictic instructions (``data/eval_instructions.jsonl``: the paper's own
list, five in its pronoun group and five in its adjective group; ``pos`` is
the paper's group, the reference parse follows spec/commands.md, so in
检查那边的环境 and 查看那边的情况, where 环境/情况 name no object (rule 7),
那边 stands for the place and is a pronoun filling ``direction``) are each
combined with ``per_instruction`` (default 12) images of the four deictic
postures. For every pair the fused Command must equal, field by field, the
instruction's reference parse with the posture's direction in the slot its
``needs`` names. Three accuracies per instruction:

- **posture**: the detector's best posture in the image is the image's label;
- **fused, posture given**: ``fuse(parse(text), label)``, i.e. language + the
  slot rule with a perfect posture (the paper's Table 14 setting for the text);
- **fused, posture recognised**: ``fuse(parse(text), detect(image))``.

With voice clips (``voice=``; the CLI reads ``tests/fusion/data/voice``,
written by ``tests/fusion/make_voice.py``) two more, the second the paper's Table 13 setting:

- **voice + posture given**: ``fuse(parse(transcribe(clip)), label)``, the speech
  path alone;
- **voice + posture**: ``fuse(parse(transcribe(clip)), detect(image))`` for every
  clip of the instruction with every image, compared with the reference as
  above except ``text`` (the transcript's punctuation is not the instruction's).

Images: the synthetic test split of ``interaction.postures`` (rendered hands
of all four deictic postures) and real photos. No public set shows a
sideways-pointing hand, so the real ones are the hands-dataset test-split
photos of one raised forefinger (``1-hand`` ≈ ``1Up``) turned a quarter turn:
clockwise the finger points to the image's right, which is the operator's
left (``1Left``); counter-clockwise ``1Right``. Per instruction the images
cycle 1Left, 1Right, PalmLeft, PalmRight; half of the 1Left/1Right ones are
real photos (as many as there are), the rest synthetic. Draws are seeded.
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Optional

import numpy as np

from interaction.command import Command
from interaction.fusion.slots import DEICTIC_DIRECTIONS, copy_command, fuse

_DATA = Path(__file__).with_name("data")
# The voice clips of the ten instructions (tests/fusion/make_voice.py writes them; small enough to commit).
VOICE_DIR = Path(__file__).resolve().parents[2] / "tests" / "fusion" / "data" / "voice"
TYPES = ("1Left", "1Right", "PalmLeft", "PalmRight")
# A quarter turn of a raised forefinger: np.rot90 k=-1 is clockwise (finger to the image's right).
REAL_TURNS = {"1Left": -1, "1Right": 1}


class FusionEvalError(RuntimeError):
    """The evaluation's inputs are missing (e.g. the synthetic test split was not generated)."""


@dataclass
class Instruction:
    pos: str
    en: str
    text: str
    parsed: Command                 # the reference parse (spec/commands.md)

    def expected(self, posture: str) -> Command:
        """The reference fused Command: the posture's direction in the slot ``needs`` names."""
        direction = DEICTIC_DIRECTIONS[posture]
        out = copy_command(self.parsed)
        first = out.actions[0]
        for need in out.needs:
            if need == "direction":
                first.direction = direction
            elif need == "object.dir":
                first.object.dir = direction
            elif need == "target.dir":
                first.target.dir = direction
        out.needs = []
        return out


@dataclass
class ImageCase:
    posture: str                    # the label
    rgb: np.ndarray
    source: str                     # "synthetic" | "real"
    name: str


@dataclass
class VoiceClip:
    text: str                       # the instruction it voices
    audio: bytes                    # an encoded file (WAV) that interaction.speech.transcribe takes
    voice: str
    name: str


def voice_clips(root: Optional[Path] = None) -> dict[str, list[VoiceClip]]:
    """The voice clips of a folder's ``manifest.jsonl`` ({file, voice, text} rows), by instruction text."""
    root = Path(root) if root is not None else VOICE_DIR
    manifest = root / "manifest.jsonl"
    if not manifest.exists():
        raise FusionEvalError(f"no voice clips in {root} (manifest.jsonl): run tests/fusion/make_voice.py")
    out: dict[str, list[VoiceClip]] = {}
    for line in manifest.read_text(encoding="utf-8").splitlines():
        if line.strip():
            r = json.loads(line)
            out.setdefault(r["text"], []).append(
                VoiceClip(r["text"], (root / r["file"]).read_bytes(), r.get("voice", ""), r["file"]))
    return out


def instructions() -> list[Instruction]:
    rows = [json.loads(line) for line in (_DATA / "eval_instructions.jsonl").read_text(encoding="utf-8").splitlines()
            if line.strip()]
    return [Instruction(r["pos"], r["en"], r["text"], Command.from_json(r["parsed"])) for r in rows]


def real_photos(posture: str, seed: int = 0) -> list[ImageCase]:
    """Every usable real photo of ``posture`` (1Left or 1Right), in a seeded order."""
    from PIL import Image
    from interaction.postures.realdata import hands_dataset

    photos = [p for p in hands_dataset("test") if len(p.objects) == 1 and p.objects[0].posture == "1Up"]
    order = np.random.default_rng(seed).permutation(len(photos))
    out = []
    for i in order:
        p = photos[int(i)]
        rgb = np.asarray(Image.open(p.path).convert("RGB"))
        out.append(ImageCase(posture, np.ascontiguousarray(np.rot90(rgb, REAL_TURNS[posture])), "real",
                             f"{p.path.name}:rot{'cw' if REAL_TURNS[posture] < 0 else 'ccw'}"))
    return out


def default_synth_dir() -> Path:
    """Where ``python -m interaction.postures generate`` writes the synthetic data set."""
    from interaction.postures.realdata import CACHE_DIR
    return CACHE_DIR / "synth"


def synthetic_images(posture: str, n: int, seed: int = 0, synth_dir: Optional[Path] = None) -> list[ImageCase]:
    """``n`` images of ``posture`` (one hand each) from the posture module's synthetic test split."""
    from PIL import Image
    from interaction.postures.evaluate import synthetic_image_items

    root = Path(synth_dir) if synth_dir is not None else default_synth_dir()
    if not (root / "test.jsonl").exists():
        raise FusionEvalError(f"no synthetic test split in {root}: run `python -m interaction.postures generate` first")
    paths = [p for p, objs in synthetic_image_items(root, "test") if [o[0] for o in objs] == [posture]]
    if len(paths) < n:
        raise FusionEvalError(f"the synthetic test split in {root} has {len(paths)} images of {posture}, {n} wanted")
    order = np.random.default_rng(seed).permutation(len(paths))[:n]
    return [ImageCase(posture, np.asarray(Image.open(paths[int(i)]).convert("RGB")), "synthetic", paths[int(i)].name)
            for i in order]


def image_sets(n_instructions: int, per_instruction: int, seed: int = 0,
               synth_dir: Optional[Path] = None) -> list[list[ImageCase]]:
    """Distinct images for each instruction: labels cycle over the four types (see the module doc)."""
    labels = [[TYPES[j % len(TYPES)] for j in range(per_instruction)] for _ in range(n_instructions)]
    need = {t: sum(row.count(t) for row in labels) for t in TYPES}
    real = {t: real_photos(t, seed) for t in REAL_TURNS}
    n_real = {t: min(len(real[t]), need[t] // 2) for t in REAL_TURNS}
    synth = {t: synthetic_images(t, need[t] - n_real.get(t, 0), seed, synth_dir) for t in TYPES}
    pools = {t: real.get(t, [])[:n_real.get(t, 0)] + synth[t] for t in TYPES}
    # Interleave so each instruction gets its share of real photos.
    rng = np.random.default_rng(seed)
    for t in TYPES:
        pools[t] = [pools[t][int(i)] for i in rng.permutation(len(pools[t]))]
    return [[pools[t].pop() for t in row] for row in labels]


def _recognise(detect: Callable, rgb: np.ndarray) -> Optional[str]:
    found = detect(rgb)
    return found[0].posture if found else None


def _without_text(command: Command) -> dict:
    return {k: v for k, v in command.to_json().items() if k != "text"}


def evaluate(per_instruction: int = 12, seed: int = 0, *, parse: Optional[Callable[[str], Command]] = None,
             detect: Optional[Callable] = None, images: Optional[list[list[ImageCase]]] = None,
             synth_dir: Optional[Path] = None, backend: Optional[str] = None,
             voice: Optional[dict[str, list[VoiceClip]]] = None,
             transcribe: Optional[Callable[[bytes], str]] = None) -> dict:
    """Run the evaluation; returns ``{"rows": [...], "average": {...}, "by_source": {...}}``.

    ``parse`` defaults to ``interaction.language.parse`` and ``detect`` to
    ``interaction.postures.detect`` on ``backend`` (its default when None);
    ``images`` to :func:`image_sets`. With ``voice`` (clips by instruction text,
    :func:`voice_clips`) each row also has ``voice`` (voice + posture accuracy,
    None for an instruction without clips), ``voice_n`` and ``transcripts``;
    ``transcribe`` (audio bytes → text) defaults to ``interaction.speech.transcribe``.
    """
    if parse is None:
        from interaction.language import parse
    if detect is None:
        from interaction.postures import detect as detect_any

        def detect(rgb):
            return detect_any(rgb, backend=backend)
    if voice is not None and transcribe is None:
        from interaction.speech import transcribe as speech_transcribe

        def transcribe(audio):
            return speech_transcribe(audio).text
    items = instructions()
    images = images if images is not None else image_sets(len(items), per_instruction, seed, synth_dir)
    recognised_cache: dict[int, Optional[str]] = {}
    rows, by_source = [], {}
    for ins, cases in zip(items, images):
        parsed = parse(ins.text)
        hits = {"posture": 0, "given": 0, "recognised": 0}
        failures = []
        for case in cases:
            key = id(case)
            if key not in recognised_cache:
                recognised_cache[key] = _recognise(detect, case.rgb)
            seen = recognised_cache[key]
            want = ins.expected(case.posture).to_json()
            ok = {"posture": seen == case.posture,
                  "given": fuse(parsed, case.posture).to_json() == want,
                  "recognised": fuse(parsed, seen).to_json() == want}
            for k, v in ok.items():
                hits[k] += v
            src = by_source.setdefault(case.source, {"n": 0, "posture": 0, "given": 0, "recognised": 0})
            src["n"] += 1
            for k, v in ok.items():
                src[k] += v
            if not ok["recognised"]:
                failures.append({"image": case.name, "label": case.posture, "recognised": seen})
        n = len(cases)
        row = {"pos": ins.pos, "text": ins.text, "en": ins.en, "n": n,
               "parse_ok": parsed.to_json() == ins.parsed.to_json(),
               **{k: hits[k] / n for k in hits}, "failures": failures}
        if voice is not None:
            row.update(_voice_row(ins, voice.get(ins.text, []), cases, recognised_cache, parse, transcribe))
        rows.append(row)
    total = sum(r["n"] for r in rows)
    average = {k: sum(r[k] * r["n"] for r in rows) / total for k in ("posture", "given", "recognised")}
    voiced = [r for r in rows if r.get("voice") is not None]
    if voiced:
        for k in ("voice", "voice_given"):
            average[k] = sum(r[k] * r["voice_n"] for r in voiced) / sum(r["voice_n"] for r in voiced)
    for src in by_source.values():
        for k in ("posture", "given", "recognised"):
            src[k] = src[k] / src["n"]
    return {"rows": rows, "average": average, "n": total, "by_source": by_source, "backend": backend,
            "voiced": voice is not None}


def _voice_row(ins: Instruction, clips: list[VoiceClip], cases: list[ImageCase], recognised: dict,
               parse: Callable, transcribe: Callable) -> dict:
    """One instruction's voice + posture accuracy: every clip's transcript with every image's posture."""
    if not clips:
        return {"voice": None, "voice_given": None, "voice_n": 0, "transcripts": []}
    hits, given, n, transcripts = 0, 0, 0, []
    for clip in clips:
        heard = transcribe(clip.audio)
        spoken = parse(heard)
        transcripts.append({"clip": clip.name, "voice": clip.voice, "text": heard,
                            "parse_ok": _without_text(spoken) == _without_text(ins.parsed)})
        for case in cases:
            n += 1
            want = _without_text(ins.expected(case.posture))
            hits += _without_text(fuse(spoken, recognised[id(case)])) == want
            given += _without_text(fuse(spoken, case.posture)) == want
    return {"voice": hits / n, "voice_given": given / n, "voice_n": n, "transcripts": transcripts}


def format_table(report: dict) -> str:
    """The report as the paper's Table 13/14 layout, accuracies in percent."""
    voiced = bool(report.get("voiced"))
    head = (f"{'POS':<10} {'instruction':<26} {'N':>3} {'posture %':>9} {'text+posture given %':>20} "
            f"{'text+posture recognised %':>25}")
    if voiced:
        head += f" {'voice+posture given %':>21} {'voice+posture %':>15}  transcript"
    lines = [head, "-" * len(head)]
    for r in report["rows"]:
        line = (f"{r['pos']:<10} {_pad(r['text'], 26)} {r['n']:>3} {100 * r['posture']:>9.1f} "
                f"{100 * r['given']:>20.1f} {100 * r['recognised']:>25.1f}")
        if voiced:
            v = r.get("voice")
            heard = " / ".join(t["text"] for t in r.get("transcripts", []))
            line += f" {_percent(r.get('voice_given')):>21} {_percent(v):>15}  {heard}"
        lines.append(line)
    a = report["average"]
    lines.append("-" * len(head))
    line = (f"{'average':<37} {report['n']:>3} {100 * a['posture']:>9.1f} {100 * a['given']:>20.1f} "
            f"{100 * a['recognised']:>25.1f}")
    if voiced:
        line += f" {_percent(a.get('voice_given')):>21} {_percent(a.get('voice')):>15}"
    lines.append(line)
    for name, s in sorted(report["by_source"].items()):
        lines.append(f"{'  ' + name + ' images':<37} {s['n']:>3} {100 * s['posture']:>9.1f} "
                     f"{100 * s['given']:>20.1f} {100 * s['recognised']:>25.1f}")
    if voiced:
        heard = [t for r in report["rows"] for t in r.get("transcripts", [])]
        lines.append(f"voice clips whose transcript parses as the reference: "
                     f"{sum(t['parse_ok'] for t in heard)}/{len(heard)}")
    not_parsed = [r["text"] for r in report["rows"] if not r["parse_ok"]]
    if not_parsed:
        lines.append("parse differs from the reference: " + "、".join(not_parsed))
    lines.append(f"posture backend: {report.get('backend') or 'default (HEX_POSTURE_BACKEND, else landmarks)'}")
    lines.append("paper (Table 14, text + posture images): posture 98.3, fused 98.3; "
                 "(Table 13, voice + posture images): fused 83.3")
    return "\n".join(lines)


def _percent(x: Optional[float]) -> str:
    """An accuracy in percent, or a dash where there was nothing to measure."""
    return "—" if x is None else f"{100 * x:.1f}"


def _pad(text: str, width: int) -> str:
    """``text`` padded to ``width`` terminal columns, CJK characters taking two."""
    cols = sum(2 if ord(ch) > 0x2E80 else 1 for ch in text)
    return text + " " * max(0, width - cols)
