"""Command line: ``python -m planning.tasks plan < request.json``.

The request is ``{"command": <Command JSON>, "state": <telemetry dict or null>}`` (a bare Command
is taken with the default state); the Plan JSON goes to stdout. A PlanningError, or stdin that is
not a JSON object, prints one line of error JSON to stdout and exits with status 2."""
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
        if not isinstance(request, dict):
            raise PlanningError("bad_request", f"the request is a JSON object {{command, state}}, "
                                               f"not {type(request).__name__}")
        command = request.get("command", request)
        state = request.get("state") if "command" in request else None
        result = plan(command, state).to_json()
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        # one line, whatever --indent says: a caller reads it as a single error record
        print(json.dumps(PlanningError("bad_request", f"stdin is not JSON: {exc}").to_json()))
        return 2
    except PlanningError as exc:
        print(json.dumps(exc.to_json(), ensure_ascii=False))
        return 2
    print(json.dumps(result, ensure_ascii=False, indent=args.indent))
    return 0


if __name__ == "__main__":
    sys.exit(main())
