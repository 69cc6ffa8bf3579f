"""Command line of the fusion stage.

    python -m interaction.fusion fuse --text "剪断那边的电线" --posture 1Right
    python -m interaction.fusion fuse --text "去那边" --image hand.jpg     # posture recognised from the photo
    python -m interaction.fusion fuse --jsonl < pairs.jsonl               # {"text", "posture"} per line
    python -m interaction.fusion session < script.jsonl                   # replay a console session
    python -m interaction.fusion eval                                     # the paper's Tables 13–14 (voice too)
"""
from __future__ import annotations

import argparse
import json
import sys
from typing import Optional

from interaction.fusion.modes import Mode
from interaction.fusion.slots import DEICTIC_DIRECTIONS, fuse, posture_id


def _parse(text: str):
    from interaction.language import parse
    return parse(text)


def _detect_image(path: str):
    """The best posture the detector finds in an image file, or None."""
    from pathlib import Path
    from interaction.postures import detect
    try:
        data = Path(path).read_bytes()
    except OSError as e:
        raise SystemExit(f"fuse: cannot read --image {path}: {e.strerror}")
    found = detect(data)
    return found[0] if found else None


def posture_warning(posture) -> Optional[str]:
    """Why a posture cannot fill a direction (unknown id, not deictic), or None when it can or is absent."""
    from interaction.postures.vocab import POSTURES
    pid = posture_id(posture)
    if pid is None:
        return None
    if pid not in POSTURES:
        return f"{pid} is not a posture"
    if pid not in DEICTIC_DIRECTIONS:
        return f"{pid} is not deictic"
    return None


def _error(n: int, message: str) -> None:
    """One bad input line: a one-line JSON error in the output stream, in the line's place."""
    print(json.dumps({"line": n, "error": message}, ensure_ascii=False), flush=True)


def _fused_json(text: str, posture) -> dict:
    """The fused Command; for an order on a condition (如果那边有人就停下), its check, fused, under
    the words said, with ``condition`` saying what waits on the look (as the host sends it)."""
    from dataclasses import replace

    from interaction.language import condition

    cond = condition(text)
    if cond is None:
        out = fuse(_parse(text), posture).to_json()
    else:
        out = fuse(replace(_parse(cond.check), text=text), posture).to_json()
        out["condition"] = cond.to_json()
    warning = posture_warning(posture)
    if warning is not None:
        out["warning"] = warning
    return out


def _cmd_fuse(args) -> int:
    if args.jsonl:
        for n, line in enumerate(sys.stdin, 1):
            if not line.strip():
                continue
            try:
                pair = json.loads(line)
            except json.JSONDecodeError as e:
                _error(n, f"not JSON ({e})")
                continue
            if not isinstance(pair, dict):
                _error(n, f'expected an object {{"text", "posture"}}, got {type(pair).__name__}')
                continue
            text, posture = pair.get("text", ""), pair.get("posture")
            if not isinstance(text, str):
                _error(n, f'"text" must be a string, got {type(text).__name__}')
                continue
            if posture is not None and not isinstance(posture, (str, dict)):
                _error(n, f'"posture" must be a posture id or null, got {type(posture).__name__}')
                continue
            print(json.dumps(_fused_json(text, posture), ensure_ascii=False), flush=True)
        return 0
    if args.text is None:
        raise SystemExit("fuse needs --text (or --jsonl)")
    if args.image:
        found = _detect_image(args.image)
        out = _fused_json(args.text, found)
        if found is None:
            out["warning"] = f"no hand posture found in {args.image}"
    else:
        out = _fused_json(args.text, args.posture)
    print(json.dumps(out, ensure_ascii=False))
    return 0


_SESSION_KEYS = ("text", "posture", "mode", "tick", "confirm", "cancel")


def _cmd_session(args) -> int:
    """Replay a scripted session: each stdin line is one input, each event one output line.

    Lines: {"now": s} sets the clock (any line may carry it); {"text", "t0"?, "t1"?};
    {"posture", "t"?, "score"?}; {"mode"}; {"tick": true}; {"confirm": true}; {"cancel": true}.
    A line that cannot be replayed prints {"line": n, "error": ...} and the replay goes on.
    """
    from interaction.fusion.session import InteractionSession
    clock = {"now": 0.0}
    session = InteractionSession(Mode(args.mode), needs_timeout_s=args.needs_timeout,
                                 confirm_destructive=not args.no_confirm, clock=lambda: clock["now"])
    for n, line in enumerate(sys.stdin, 1):
        if not line.strip():
            continue
        try:
            step = json.loads(line)
        except json.JSONDecodeError as e:
            _error(n, f"not JSON ({e})")
            continue
        try:
            events = _replay(session, clock, step)
        except _BadStep as e:
            _error(n, str(e))
            continue
        for e in events:
            print(json.dumps(e.to_json(), ensure_ascii=False), flush=True)
    return 0


class _BadStep(ValueError):
    """A session script line that names nothing the session can do."""


def _number(step: dict, key: str, default=None):
    value = step.get(key, default)
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise _BadStep(f'"{key}" must be a number, got {json.dumps(value, ensure_ascii=False)}')
    return float(value)


def _replay(session, clock: dict, step) -> list:
    if not isinstance(step, dict):
        raise _BadStep(f"expected an object, got {type(step).__name__}")
    now = _number(step, "now", clock["now"])
    if "text" in step:
        if not isinstance(step["text"], str):
            raise _BadStep('"text" must be a string')
        t0, t1 = _number(step, "t0"), _number(step, "t1")
        clock["now"] = now
        return session.on_text(step["text"], t0, t1)
    if "posture" in step:
        if not isinstance(step["posture"], str):
            raise _BadStep('"posture" must be a posture id')
        from interaction.postures.vocab import POSTURES
        if step["posture"] not in POSTURES:
            raise _BadStep(f"{step['posture']} is not a posture")
        t, score = _number(step, "t", now), _number(step, "score", 1.0)
        clock["now"] = now
        return session.on_posture({"posture": step["posture"], "score": score}, t)
    if "mode" in step:
        modes = [m.value for m in Mode]
        if step["mode"] not in modes:
            raise _BadStep(f"unknown mode {json.dumps(step['mode'], ensure_ascii=False)} (one of {', '.join(modes)})")
        clock["now"] = now
        return session.on_mode(Mode(step["mode"]))
    clock["now"] = now
    if step.get("confirm"):
        return session.confirm()
    if step.get("cancel"):
        return session.cancel()
    if step.get("tick") or "now" in step:
        return session.tick()
    raise _BadStep(f"nothing to do (a line carries one of {', '.join(_SESSION_KEYS)} or now)")


def _cmd_eval(args) -> int:
    from interaction.fusion.evaluation import FusionEvalError, evaluate, format_table, voice_clips
    try:
        voice = None if args.no_voice else voice_clips(args.voice)
        report = evaluate(per_instruction=args.images, seed=args.seed, synth_dir=args.synth, backend=args.backend,
                          voice=voice)
    except FusionEvalError as e:
        print(f"eval: {e}", file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps(report, ensure_ascii=False, indent=1))
    else:
        print(format_table(report))
    return 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m interaction.fusion", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    f = sub.add_parser("fuse", help="fuse an utterance with a posture")
    f.add_argument("--text")
    f.add_argument("--posture", help="posture id, e.g. 1Left, PalmRight")
    f.add_argument("--image", help="recognise the posture from this image instead")
    f.add_argument("--jsonl", action="store_true", help='read {"text", "posture"} lines on stdin')
    f.set_defaults(run=_cmd_fuse)
    s = sub.add_parser("session", help="replay a scripted console session (JSON lines on stdin)")
    s.add_argument("--mode", default="combined", choices=[m.value for m in Mode])
    s.add_argument("--needs-timeout", type=float, default=10.0)
    s.add_argument("--no-confirm", action="store_true", help="do not confirm Cut/Loosen first")
    s.set_defaults(run=_cmd_session)
    e = sub.add_parser("eval", help="posture–speech fusion accuracy, like the paper's Tables 13–14")
    e.add_argument("--images", type=int, default=12, help="posture images per instruction")
    e.add_argument("--seed", type=int, default=0)
    e.add_argument("--synth", help="synthetic data set folder (default: where `interaction.postures generate` writes)")
    e.add_argument("--backend", choices=["landmarks", "cornernet"],
                   help="posture detector backend (default: HEX_POSTURE_BACKEND, else landmarks)")
    e.add_argument("--voice", help="voice clips folder with manifest.jsonl (default: tests/fusion/data/voice)")
    e.add_argument("--no-voice", action="store_true", help="skip the voice + posture column (Table 13)")
    e.add_argument("--json", action="store_true")
    e.set_defaults(run=_cmd_eval)
    args = ap.parse_args(argv)
    return args.run(args)


if __name__ == "__main__":
    sys.exit(main())
