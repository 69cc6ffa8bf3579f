"""The REST API: JSON in and out, ``Authorization: Token …``, a clear 4xx with a reason for bad input."""
from __future__ import annotations

import functools
import json
import logging

from asgiref.sync import sync_to_async
from django.conf import settings
from django.http import JsonResponse
from django.views.decorators.csrf import csrf_exempt

from . import dispatch
from .models import ApiToken, Interaction, Robot
from .workers import run_cpu

log = logging.getLogger(__name__)


class ApiError(Exception):
    def __init__(self, status: int, reason: str):
        super().__init__(reason)
        self.status = status
        self.reason = reason


def error(status: int, reason: str) -> JsonResponse:
    return JsonResponse({"error": reason}, status=status)


def _authenticate(request) -> bool:
    header = request.headers.get("Authorization", "")
    if header.startswith("Token "):
        return ApiToken.lookup(header[6:].strip()) is not None
    user = getattr(request, "user", None)
    return bool(user and user.is_authenticated)


def api_view(methods, auth=True):
    """Async JSON view: method check, token check, ApiError → JSON 4xx, nothing escapes as a 500 page."""

    def deco(fn):
        @csrf_exempt
        @functools.wraps(fn)
        async def view(request, *args, **kwargs):
            if request.method not in methods:
                return error(405, f"method {request.method} not allowed; use {', '.join(methods)}")
            if auth and not await sync_to_async(_authenticate)(request):
                return error(401, "missing or bad token: send 'Authorization: Token <token>' "
                                  "(manage.py issue_token NAME prints one)")
            try:
                return await fn(request, *args, **kwargs)
            except ApiError as exc:
                return error(exc.status, exc.reason)
            except Exception:
                log.exception("API %s %s failed", request.method, request.path)
                return error(500, "internal error; the request was not carried out")

        return view

    return deco


def json_body(request) -> dict:
    length = int(request.headers.get("Content-Length") or 0)
    if length > settings.HEX_MAX_JSON_BYTES:
        raise ApiError(413, f"body too large ({length} bytes; at most {settings.HEX_MAX_JSON_BYTES})")
    try:
        raw = request.body
    except Exception:
        raise ApiError(413, "body too large") from None
    if len(raw) > settings.HEX_MAX_JSON_BYTES:
        raise ApiError(413, f"body too large (at most {settings.HEX_MAX_JSON_BYTES} bytes)")
    try:
        body = json.loads(raw.decode("utf-8"))
    except (UnicodeDecodeError, ValueError):
        raise ApiError(400, "body is not JSON") from None
    if not isinstance(body, dict):
        raise ApiError(400, "body must be a JSON object")
    return body


async def robot_or_404(robot_id) -> Robot:
    if not isinstance(robot_id, str) or not robot_id:
        raise ApiError(400, "'robot' must be a robot id string")
    robot = await sync_to_async(Robot.objects.filter(pk=robot_id).first)()
    if robot is None:
        raise ApiError(404, f"unknown robot {robot_id[:64]!r}")
    return robot


def _text_field(body: dict) -> str:
    text = body.get("text")
    if not isinstance(text, str):
        raise ApiError(400, "'text' is required and must be a string")
    if len(text) > settings.HEX_MAX_TEXT_CHARS:
        raise ApiError(413, f"'text' is too long ({len(text)} characters; at most {settings.HEX_MAX_TEXT_CHARS})")
    return text


def _public(record: dict) -> dict:
    return {"id": record["id"], "command": record["command"], "fused_command": record["fused_command"],
            "plan": record["plan"], "status": record["status"], "reason": record["reason"],
            "mode": record["mode"], "actions": record["actions"], "condition": record.get("condition")}


@api_view(["GET"], auth=False)
async def health(request):
    ids = await sync_to_async(lambda: list(Robot.objects.order_by("id").values_list("id", flat=True)))()
    return JsonResponse({"status": "ok", "robots": [{"id": r, "connected": dispatch.is_connected(r)} for r in ids]})


@api_view(["POST", "GET"])
async def commands(request):
    if request.method == "GET":
        return JsonResponse(await _listing(request.GET))
    body = json_body(request)
    text = _text_field(body)
    robot = await robot_or_404(body.get("robot"))
    record = await dispatch.submit_text(robot.id, text, source="text", mode="speech")
    return JsonResponse(_public(record), status=201)


def _int_param(query, name: str, default: int | None, low: int, high: int) -> int | None:
    raw = query.get(name)
    if raw in (None, ""):
        return default
    try:
        value = int(raw)
    except ValueError:
        value = None
    if value is None or not low <= value <= high:
        raise ApiError(400, f"'{name}' must be an integer from {low} to {high}, not {raw[:32]!r}")
    return value


async def _listing(query) -> dict:
    """GET /api/commands: the newest records first, ``limit`` of them (1–200, default 20), of one
    ``robot``, with one of the ``status`` values (comma-separated), older than the id ``before``;
    ``next_before`` pages on (null on the last page)."""
    limit = _int_param(query, "limit", 20, 1, 200)
    before = _int_param(query, "before", None, 1, 2 ** 63 - 1)
    rows = Interaction.objects.all()
    if query.get("robot"):
        rows = rows.filter(robot_id=(await robot_or_404(query["robot"])).id)
    if query.get("status"):
        wanted = [w for w in query["status"].split(",") if w]
        unknown = [w for w in wanted if w not in Interaction.Status.values]
        if unknown:
            raise ApiError(400, f"unknown status {unknown[0][:32]!r}; one of {', '.join(Interaction.Status.values)}")
        rows = rows.filter(status__in=wanted)
    if before is not None:
        rows = rows.filter(id__lt=before)
    recs = await sync_to_async(lambda: [r.to_json() for r in rows[:limit + 1]])()
    more = len(recs) > limit
    recs = recs[:limit]
    return {"results": recs, "next_before": recs[-1]["id"] if more else None}


@api_view(["GET"])
async def command_detail(request, iid: int):
    rec = await dispatch.get_interaction(iid)
    if rec is None:
        return error(404, f"no interaction {iid}")
    return JsonResponse(rec)


@api_view(["GET"])
async def robots(request):
    ids = await sync_to_async(lambda: list(Robot.objects.order_by("id").values_list("id", flat=True)))()
    return JsonResponse({"results": [_robot_json(r) for r in ids]})


def _robot_json(robot_id: str) -> dict:
    tel = dispatch.latest_telemetry(robot_id) or {}
    return {"id": robot_id, "connected": dispatch.is_connected(robot_id), **tel}


@api_view(["GET"])
async def robot_detail(request, robot_id: str):
    robot = await robot_or_404(robot_id)
    data = _robot_json(robot.id)
    if "pose" not in data and robot.telemetry:
        data = {**robot.telemetry, "id": robot.id, "connected": False}
    return JsonResponse(data)


@api_view(["POST"])
async def robot_stop(request, robot_id: str):
    robot = await robot_or_404(robot_id)
    cancelled = await dispatch.stop_robot(robot.id, reason="stop requested over the API")
    return JsonResponse({"robot": robot.id, "stopped": True, "connected": dispatch.is_connected(robot.id),
                         "cancelled": [r["id"] for r in cancelled]})


@api_view(["POST"])
async def speech(request):
    """Audio (WAV, FLAC, webm/opus, ogg) in the body → transcript → Command → Plan → robot."""
    from interaction.speech import SpeechError

    robot = await robot_or_404(request.GET.get("robot"))
    length = int(request.headers.get("Content-Length") or 0)
    if length > settings.HEX_MAX_AUDIO_BYTES:
        raise ApiError(413, f"audio too large (at most {settings.HEX_MAX_AUDIO_BYTES} bytes)")
    data = request.body
    if not data:
        raise ApiError(400, "empty body: post the audio file as the request body")
    fmt = request.GET.get("format") or _format_from_type(request.headers.get("Content-Type", ""))
    from .session import _transcribe_all

    try:
        transcripts = await run_cpu(_transcribe_all, data, fmt)
    except SpeechError as exc:
        raise ApiError(SPEECH_STATUS.get(exc.reason, 400), f"audio: {exc.message} ({exc.reason})") from None
    if not transcripts:
        return JsonResponse({"transcripts": [], "interactions": [], "reason": "no speech found"}, status=200)
    records = []
    for tr in transcripts:
        rec = await dispatch.submit_text(robot.id, tr.text, source="speech", mode="speech",
                                         transcript=tr.to_json())
        records.append(_public(rec))
    return JsonResponse({"transcripts": [t.to_json() for t in transcripts], "interactions": records},
                        status=201)


# What each SpeechError reason means for the client: its request, or our model.
SPEECH_STATUS = {"too_large": 413, "too_long": 413, "unsupported_format": 415, "undecodable": 422,
                 "no_audio_stream": 422, "empty": 400, "model_missing": 503, "model_corrupt": 503,
                 "engine_unknown": 503}


def _format_from_type(content_type: str) -> str | None:
    ct = content_type.split(";")[0].strip().lower()
    return {"audio/wav": "wav", "audio/x-wav": "wav", "audio/wave": "wav", "audio/flac": "flac",
            "audio/webm": "webm", "audio/ogg": "ogg", "audio/opus": "ogg"}.get(ct)


@api_view(["POST"])
async def postures(request):
    """An image (JPEG/PNG) in the body → posture detections, best first."""
    from interaction.postures import PostureError

    length = int(request.headers.get("Content-Length") or 0)
    if length > settings.HEX_MAX_FRAME_BYTES * 5:
        raise ApiError(413, "image too large")
    data = request.body
    if not data:
        raise ApiError(400, "empty body: post the image as the request body")
    from .session import _detect

    try:
        dets = await run_cpu(_detect, data)
    except PostureError as exc:
        raise ApiError(400, f"image: {exc}") from None
    return JsonResponse({"detections": [d.to_json() for d in dets]})


@api_view(["GET"])
async def parse_text(request):
    """Understanding alone, no robot: ?text=… → the Command and its bracket rendering; for an order
    on a condition (如果发现爆炸物就剪断电线), ``condition``: the check a robot would be sent first and
    what waits on its look (POST /api/commands sends them so)."""
    text = request.GET.get("text", "")
    if len(text) > settings.HEX_MAX_TEXT_CHARS:
        raise ApiError(413, "text too long")
    cmd = await run_cpu(dispatch.understand, text)
    cond = await run_cpu(dispatch._asked, "condition", text)
    return JsonResponse({"command": cmd.to_json(), "brackets": cmd.to_brackets(),
                         "condition": None if cond is None else {"check": cond.check, **cond.to_json()}})


@api_view(["GET"])
async def world(request):
    from planning.world import load_world

    w = await run_cpu(load_world)
    return JsonResponse({**w.to_json(), "blockages": await sync_to_async(_blockages)(False)})


def _blockages(cleared: bool) -> list[dict]:
    from .models import Blockage

    rows = Blockage.objects.all() if cleared else Blockage.objects.filter(cleared__isnull=True)
    return [dispatch.blockage_json(b) for b in rows.order_by("id")[:1000]]


@api_view(["GET"])
async def blockages(request):
    """What robots found in the way that the map does not show; ``?all=1`` with those cleared."""
    return JsonResponse({"results": await sync_to_async(_blockages)(request.GET.get("all") == "1")})


@api_view(["DELETE"])
async def blockage_detail(request, bid: int):
    """The way is clear again (the rubble was taken away): routes may go there once more."""
    from . import blockages
    from .models import Blockage

    found = await sync_to_async(lambda: blockages.clear(Blockage.objects.filter(pk=bid)))()
    if not found:
        raise ApiError(404, f"no blockage {bid}")
    b = await sync_to_async(dispatch.blockage_json)(found[0])
    await dispatch.broadcast({"type": "blockage", "blockage": b})
    return JsonResponse(b)


@api_view(["GET"], auth=False)
async def openapi(request):
    from .openapi import schema

    return JsonResponse(schema())
