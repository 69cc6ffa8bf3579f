"""Command line: ``python -m planning.tasks plan < request.json``.

The request is ``{"command": <Command JSON>, "state": <telemetry dict or null>}`` (a bare Command
is taken with the default state); the Plan JSON goes to stdout. A PlanningError prints its JSON
to stdout and exits with status 2."""
from __future__ import annotations

import argparse
import json
import sys

from .errors import PlanningError
from .planner import plan


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m planning.tasks")
    sub = ap.add_subparsers(dest="cmd", required=True)
    p = sub.add_parser("plan", help="read {command, state} JSON on stdin, print the Plan JSON")
    p.add_argument("--indent", type=int, default=None)
    args = ap.parse_args(argv)
    try:
        request = json.loads(sys.stdin.read())
    except json.JSONDecodeError as exc:
        print(json.dumps({"error": "bad_json", "detail": str(exc)}))
        return 1
    command = request.get("command", request) if isinstance(request, dict) else request
    state = request.get("state") if isinstance(request, dict) and "command" in request else None
    try:
        result = plan(command, state).to_json()
    except PlanningError as exc:
        print(json.dumps(exc.to_json(), ensure_ascii=False, indent=args.indent))
        return 2
    print(json.dumps(result, ensure_ascii=False, indent=args.indent))
    return 0


if __name__ == "__main__":
    sys.exit(main())
