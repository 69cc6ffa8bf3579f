"""Command line of the fusion stage.

    python -m interaction.fusion fuse --text "剪断那边的电线" --posture 1Right
    python -m interaction.fusion fuse --text "去那边" --image hand.jpg     # posture recognised from the photo
    python -m interaction.fusion fuse --jsonl < pairs.jsonl               # {"text", "posture"} per line
    python -m interaction.fusion session < script.jsonl                   # replay a console session
    python -m interaction.fusion eval                                     # the paper's Tables 13–14
"""
from __future__ import annotations

import argparse
import json
import sys

from interaction.fusion.modes import Mode
from interaction.fusion.slots import fuse


def _parse(text: str):
    from interaction.language import parse
    return parse(text)


def _detect_image(path: str):
    """The best posture the detector finds in an image file, or None."""
    from pathlib import Path
    from interaction.postures import detect
    found = detect(Path(path).read_bytes())
    return found[0] if found else None


def _cmd_fuse(args) -> int:
    if args.jsonl:
        for n, line in enumerate(sys.stdin, 1):
            if not line.strip():
                continue
            try:
                pair = json.loads(line)
            except json.JSONDecodeError as e:
                raise SystemExit(f"line {n}: not JSON ({e})")
            fused = fuse(_parse(pair.get("text", "")), pair.get("posture"))
            print(json.dumps(fused.to_json(), ensure_ascii=False), flush=True)
        return 0
    if args.text is None:
        raise SystemExit("fuse needs --text (or --jsonl)")
    posture = _detect_image(args.image) if args.image else args.posture
    fused = fuse(_parse(args.text), posture)
    print(json.dumps(fused.to_json(), ensure_ascii=False))
    return 0


def _cmd_session(args) -> int:
    """Replay a scripted session: each stdin line is one input, each event one output line.

    Lines: {"now": s} sets the clock (any line may carry it); {"text", "t0"?, "t1"?};
    {"posture", "t"?, "score"?}; {"mode"}; {"tick": true}; {"confirm": true}; {"cancel": true}.
    """
    from interaction.fusion.session import InteractionSession
    clock = {"now": 0.0}
    session = InteractionSession(Mode(args.mode), needs_timeout_s=args.needs_timeout,
                                 confirm_destructive=not args.no_confirm, clock=lambda: clock["now"])
    for n, line in enumerate(sys.stdin, 1):
        if not line.strip():
            continue
        step = json.loads(line)
        clock["now"] = float(step.get("now", clock["now"]))
        if "text" in step:
            events = session.on_text(step["text"], step.get("t0"), step.get("t1"))
        elif "posture" in step:
            detection = {"posture": step["posture"], "score": step.get("score", 1.0)}
            events = session.on_posture(detection, float(step.get("t", clock["now"])))
        elif "mode" in step:
            events = session.on_mode(Mode(step["mode"]))
        elif step.get("confirm"):
            events = session.confirm()
        elif step.get("cancel"):
            events = session.cancel()
        elif step.get("tick") or "now" in step:
            events = session.tick()
        else:
            raise SystemExit(f"line {n}: nothing to do in {line.strip()}")
        for e in events:
            print(json.dumps(e.to_json(), ensure_ascii=False), flush=True)
    return 0


def _cmd_eval(args) -> int:
    from interaction.fusion.evaluation import FusionEvalError, evaluate, format_table
    try:
        report = evaluate(per_instruction=args.images, seed=args.seed, synth_dir=args.synth, backend=args.backend)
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
    e.add_argument("--json", action="store_true")
    e.set_defaults(run=_cmd_eval)
    args = ap.parse_args(argv)
    return args.run(args)


if __name__ == "__main__":
    sys.exit(main())
