"""The robot link protocol, shared by the host (hexweb) and the agent.

WebSocket, JSON envelopes ``{"type": ..., "seq": n, ...}``. Reliable messages
(plans, stop, reports) carry a ``seq`` and are acknowledged with
``{"type": "ack", "ack": seq}``; telemetry and camera frames carry none and may
be dropped (latest wins). Actions are idempotent by id.

Host → agent: ``welcome``, ``plan`` {plan, preempt, watch}, ``stop``, ``heartbeat``, ``ack``.
Agent → host: ``hello`` {robot, token, last_done, held, boot}, ``ack`` {ack, actions},
``report`` {action_id, status, progress, result}, ``telemetry``, ``camera``.

``boot`` names the agent process (kept in its state file, when it has one). A hello with
another ``boot`` than the last one is a new agent: the actions an earlier one acknowledged and
had not finished are cancelled, not sent again (they were planned for a robot as it stood then);
those never acknowledged are still delivered.

A plan the host planned to run after actions still to run (from where they would leave the robot)
names the last of them, ``after``. When that action does not succeed (it failed, other than a look
that saw nothing, or was stopped or cancelled), the plan no longer fits the robot: the agent runs
none of it and reports each of its actions ``cancelled`` with the reason ``REPLAN``, and the host
plans the command again from where the robot is. A resent plan carries each plan's ``after`` in
``afters`` {plan id: action id}.

A plan message also carries ``watch``: the blockages on the host's map (things robots found in the
way), each ``{"id", "floor", "points"}``. The robot looks at them as it moves; a report's result
lists in ``seen_clear`` those it saw gone on the way (the host then clears them).

A plan may carry ``aims`` {action id: [x, y]}: for a ``limb_reach`` on a thing, the map point its
body-frame x and y were worked out for, from the pose the planner expected the robot to have by
then. The agent reaches that map point from where the robot actually stands (a walk ends a few
centimetres off, enough for the clamp to miss a small parcel), at the z planned; an aim more than
15 cm off the planned point, or out of the limb's reach, is not taken. The reach's result says by
how much it corrected (``aimed_m``). An agent that knows no aims reaches the planned point.
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass

PROTOCOL_VERSION = 1

# Close codes (4000–4999 are the application's own).
CLOSE_BAD_MESSAGE = 4400   # not JSON, no hello first, malformed envelope
CLOSE_BAD_TOKEN = 4401     # robot known, token wrong
CLOSE_UNKNOWN_ROBOT = 4404
CLOSE_HELLO_TIMEOUT = 4408
CLOSE_REPLACED = 4409      # another agent connected with the same robot id
CLOSE_TOO_LARGE = 1009

MAX_MESSAGE_BYTES = 4 * 1024 * 1024

REPORT_STATUSES = ("running", "done", "failed", "stopped", "cancelled")
FINAL_STATUSES = ("done", "failed", "stopped", "cancelled")
# the plan id the host resends the actions a lost link left undone in (each keeps its own plan)
RESEND_PLAN = "resend"
# actions whose failure (nothing in view) is no failure of their plan, nor of a plan after it
LOOKS = ("observe",)
# why the agent cancels a plan whose ``after`` did not succeed (the host re-plans it)
REPLAN = "planned to follow an action that did not succeed"


class LinkError(Exception):
    """A malformed or out-of-protocol message on the robot link."""


@dataclass
class Envelope:
    type: str
    body: dict

    @classmethod
    def parse(cls, raw: str | bytes) -> "Envelope":
        if isinstance(raw, bytes):
            if len(raw) > MAX_MESSAGE_BYTES:
                raise LinkError("message too large")
            raw = raw.decode("utf-8", errors="replace")
        if len(raw) > MAX_MESSAGE_BYTES:
            raise LinkError("message too large")
        try:
            body = json.loads(raw, parse_constant=_not_finite, parse_float=_finite_float)
        except ValueError as exc:
            raise LinkError(f"not JSON: {exc}") from None
        if not isinstance(body, dict) or not isinstance(body.get("type"), str):
            raise LinkError("an envelope is a JSON object with a string 'type'")
        return cls(body["type"], body)


def _not_finite(word: str):
    raise ValueError(f"{word} is no number JSON has")


def _finite_float(text: str) -> float:
    """Numbers on the link are finite: NaN or 1e999 (inf) would be stored as JSON no reader takes."""
    value = float(text)
    if not math.isfinite(value):
        raise ValueError(f"{text} is out of range")
    return value


def dumps(msg: dict) -> str:
    return json.dumps(msg, ensure_ascii=False, separators=(",", ":"))
