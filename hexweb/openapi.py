"""The OpenAPI 3 description of the REST API, served at /api/openapi.json."""
from __future__ import annotations

import json
from functools import lru_cache
from pathlib import Path

SPEC_SCHEMA = Path(__file__).resolve().parent / "data" / "commands.schema.json"


def _err(desc):
    return {"description": desc, "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Error"}}}}


def _ok(desc, ref):
    return {"description": desc, "content": {"application/json": {"schema": {"$ref": f"#/components/schemas/{ref}"}}}}


AUTH_ERRORS = {"401": _err("missing or bad token")}


@lru_cache(maxsize=1)
def schema() -> dict:
    command = json.loads(SPEC_SCHEMA.read_text(encoding="utf-8"))
    defs = command.pop("$defs")
    command.pop("$schema", None)
    # OpenAPI 3.1 takes JSON Schema 2020-12; point the Command's refs into components.
    text = json.dumps(command).replace("#/$defs/", "#/components/schemas/")
    defs_text = json.dumps(defs).replace("#/$defs/", "#/components/schemas/")
    components = json.loads(defs_text)
    components["Command"] = json.loads(text)
    components.update({
        "Error": {"type": "object", "required": ["error"], "properties": {"error": {"type": "string"}}},
        "Plan": {"type": ["object", "null"], "properties": {
            "id": {"type": "string"}, "immediate": {"type": "boolean"}, "estimate_s": {"type": "number"},
            "after": {"type": "string", "description": "the action still to run when it was planned, "
                      "the last of them: it is planned from where they leave the robot, and planned "
                      "again if that action does not succeed"},
            "detour": {"type": "integer", "description": "for the plan of a detour: which one (1, 2 …) "
                       "for the command whose route something the map did not show blocked"},
            "actions": {"type": "array", "items": {"type": "object", "required": ["id", "type"], "properties": {
                "id": {"type": "string"}, "type": {"enum": [
                    "walk", "turn", "set_gait", "body_height", "body_rotate", "limb_lift", "limb_lower",
                    "limb_reach", "tool", "observe", "follow_path", "wait", "stop", "set_speed"]}}}}}},
        "Blockage": {"type": "object", "properties": {
            "id": {"type": "integer"}, "floor": {"type": "integer"},
            "points": {"type": "array", "items": {"type": "array", "items": {"type": "number"}}},
            "robot": {"type": ["string", "null"]}, "interaction": {"type": ["integer", "null"]},
            "created": {"type": "string"}, "cleared": {"type": ["string", "null"]},
            "where": {"type": "string", "description": "the floor, the place and the point of its middle: "
                                                       "3楼 走廊（x 9.7 m，y 7.8 m）"}}},
        "ActionOutcome": {"type": "object", "properties": {
            "id": {"type": "string"}, "index": {"type": "integer"}, "type": {"type": "string"},
            "status": {"enum": ["pending", "acked", "running", "done", "failed", "stopped", "cancelled"]},
            "progress": {"type": "number"}, "result": {"type": ["object", "null"]}}},
        "CommandRequest": {"type": "object", "required": ["text", "robot"], "properties": {
            "text": {"type": "string", "maxLength": 500}, "robot": {"type": "string"}}},
        "Interaction": {"type": "object", "required": ["id", "command", "plan", "status"], "properties": {
            "id": {"type": "integer"},
            "command": {"$ref": "#/components/schemas/Command"},
            "fused_command": {"oneOf": [{"type": "null"}, {"$ref": "#/components/schemas/Command"}]},
            "plan": {"$ref": "#/components/schemas/Plan"},
            "status": {"enum": ["queued", "running", "done", "failed", "rejected", "waiting", "cancelled", "answered"]},
            "reason": {"type": ["string", "null"]}, "mode": {"type": "string"},
            "actions": {"type": "array", "items": {"$ref": "#/components/schemas/ActionOutcome"}},
            "condition": {"type": ["object", "null"], "description":
                          "for the check of an order on a condition (如果发现爆炸物就剪断电线): what it looks "
                          "for (thing), what follows when it is seen (then; absent: when it is not) or not "
                          "(otherwise), and followup, the id of the record of what was then sent or "
                          "refused (null until the check has ended)", "properties": {
                              "thing": {"type": "string"}, "then": {"type": "string"},
                              "absent": {"type": "boolean"}, "otherwise": {"type": "string"},
                              "followup": {"type": ["integer", "null"]}}}}},
        "Pose": {"type": "object", "properties": {k: {"type": "number"} for k in ("x", "y", "z", "yaw")}},
        "Robot": {"type": "object", "required": ["id", "connected"], "properties": {
            "id": {"type": "string"}, "connected": {"type": "boolean"},
            "pose": {"$ref": "#/components/schemas/Pose"}, "gait": {"type": "string"},
            "speed_mm_s": {"type": "number"}, "joints": {"type": "object"}, "limbs": {"type": "object"},
            "tools": {"type": "object"}, "holding": {"type": ["string", "null"]},
            "holding_from": {"type": ["object", "null"], "description": "where the held thing lay when "
                                                                        "the clamp took it (map frame, m)",
                             "properties": {k: {"type": ["number", "null"]} for k in ("x", "y", "z", "floor")}},
            "battery": {"type": "object", "description": "an agent that knows its battery reports it here "
                                                         "({percent}); 报告状态 and 还有多少电 say it (the "
                                                         "simulated robot reports none)",
                        "properties": {"percent": {"type": "number"}}},
            "moved": {"type": "array", "description": "the world's things the robot set down away from where "
                                                      "they lay: name, from {x, y, floor}, to {x, y, z, floor}",
                      "items": {"type": "object", "properties": {"name": {"type": "string"},
                                                                  "from": {"type": "object"}, "to": {"type": "object"}}}},
            "reach": {"type": "object", "description": "each lifted limb's tool tip [x, y, z] in the body "
                                                      "frame (m), null while it is down",
                      "additionalProperties": {"type": ["array", "null"], "items": {"type": "number"}}}}},
        "Health": {"type": "object", "properties": {"status": {"const": "ok"}, "robots": {
            "type": "array", "items": {"type": "object", "properties": {
                "id": {"type": "string"}, "connected": {"type": "boolean"}}}}}},
        "Detections": {"type": "object", "properties": {"detections": {"type": "array", "items": {
            "type": "object", "properties": {"posture": {"type": "string"}, "score": {"type": "number"},
                                             "box": {"type": "array", "items": {"type": "number"}},
                                             "hand": {"enum": ["left", "right", None]}}}}}},
    })
    robot_param = {"name": "robot_id", "in": "path", "required": True, "schema": {"type": "string"}}
    return {
        "openapi": "3.1.0",
        "info": {"title": "HexCommand API", "version": "1.0",
                 "description": "Command an integrated leg–arm hexapod robot with Chinese text, speech and "
                                "hand postures. Authenticate with 'Authorization: Token <token>'."},
        "servers": [{"url": "/"}],
        "components": {"schemas": components, "securitySchemes": {
            "token": {"type": "apiKey", "in": "header", "name": "Authorization",
                      "description": "'Token <token>' (manage.py issue_token NAME)"}}},
        "security": [{"token": []}],
        "paths": {
            "/api/health": {"get": {"summary": "Service and robot link state", "security": [],
                                    "responses": {"200": _ok("ok", "Health")}}},
            "/api/commands": {
                "post": {"summary": "Understand a Chinese instruction, plan it and send it to a robot; "
                                    "a question for the way (去a306怎么走) is answered with the route "
                                    "(status answered, the length and time in reason), one for the robot's "
                                    "place (你在哪里) with its floor, place, position and heading in reason, "
                                    "one for its state (报告状态, 现在速度是多少) with these and its gait, "
                                    "speed, limbs, tools, body and balance, 前面的路通吗 with how far the "
                                    "way ahead is free on the map and what ends it; 路通了 (a302门口的路通了, "
                                    "清除所有障碍记录) clears the blockages robots met there, with what was "
                                    "cleared in reason; none sends anything. "
                                    "重复 sends the robot's last command again, 继续 what a stop cut short, "
                                    "不对，是a307 the last command said put right (cut short first when it "
                                    "still runs; a bare 不对 is answered with what to say). "
                                    "An order on a condition (如果发现爆炸物就剪断电线) records and sends the look; "
                                    "what follows is recorded as the next interaction once the robot reports "
                                    "it: sent when the thing was seen, rejected with why when it was not",
                         "requestBody": {"required": True, "content": {"application/json": {
                             "schema": {"$ref": "#/components/schemas/CommandRequest"}}}},
                         "responses": {"201": _ok("the interaction record", "Interaction"),
                                       "400": _err("bad body"), "404": _err("unknown robot"),
                                       "413": _err("too large"), **AUTH_ERRORS}},
                "get": {"summary": "Interaction records, newest first; next_before pages on (null: the last page)",
                        "parameters": [
                            {"name": "limit", "in": "query", "schema": {"type": "integer", "minimum": 1, "maximum": 200,
                                                                        "default": 20}},
                            {"name": "robot", "in": "query", "schema": {"type": "string"},
                             "description": "only this robot's"},
                            {"name": "status", "in": "query", "schema": {"type": "string"},
                             "description": "only these statuses, comma-separated (running,queued)"},
                            {"name": "before", "in": "query", "schema": {"type": "integer", "minimum": 1},
                             "description": "only records older than this id (the last page's next_before)"}],
                        "responses": {"200": {"description": "{results: [Interaction], next_before: id or null}"},
                                      "400": _err("bad limit, status or before"), "404": _err("unknown robot"),
                                      **AUTH_ERRORS}}},
            "/api/commands/{id}": {"get": {
                "summary": "One interaction record with per-action outcomes",
                "parameters": [{"name": "id", "in": "path", "required": True, "schema": {"type": "integer"}}],
                "responses": {"200": _ok("the record", "Interaction"), "404": _err("no such record"),
                              **AUTH_ERRORS}}},
            "/api/robots": {"get": {"summary": "All robots with their latest telemetry",
                                    "responses": {"200": {"description": "robots"}, **AUTH_ERRORS}}},
            "/api/robots/{robot_id}": {"get": {
                "summary": "Latest telemetry of a robot", "parameters": [robot_param],
                "responses": {"200": _ok("telemetry", "Robot"), "404": _err("unknown robot"), **AUTH_ERRORS}}},
            "/api/robots/{robot_id}/stop": {"post": {
                "summary": "Stop at once, pre-empting the running plan", "parameters": [robot_param],
                "responses": {"200": {"description": "stopped"}, "404": _err("unknown robot"), **AUTH_ERRORS}}},
            "/api/speech": {"post": {
                "summary": "Audio (WAV, FLAC, webm/opus, ogg) → transcript → Command → Plan → robot",
                "parameters": [{"name": "robot", "in": "query", "required": True, "schema": {"type": "string"}},
                               {"name": "format", "in": "query", "schema": {"type": "string"}}],
                "requestBody": {"required": True, "content": {"audio/*": {"schema": {
                    "type": "string", "format": "binary"}}}},
                "responses": {"201": {"description": "transcripts and interactions"},
                              "400": _err("no audio"), "413": _err("too large or too long"),
                              "415": _err("not an audio format we read"), "422": _err("undecodable audio"),
                              "503": _err("the speech model is missing"), **AUTH_ERRORS}}},
            "/api/postures": {"post": {
                "summary": "An image → hand posture detections",
                "requestBody": {"required": True, "content": {"image/*": {"schema": {
                    "type": "string", "format": "binary"}}}},
                "responses": {"200": _ok("detections", "Detections"), "400": _err("bad image"), **AUTH_ERRORS}}},
            "/api/parse": {"get": {
                "summary": "Understanding only: text → Command",
                "parameters": [{"name": "text", "in": "query", "required": True, "schema": {"type": "string"}}],
                "responses": {"200": {"description": "the Command, its bracket rendering, and for an order on "
                                                     "a condition (如果发现爆炸物就剪断电线) condition: the words of "
                                                     "the check sent first (check), the thing it looks for, what "
                                                     "follows when it is seen (then; absent: when it is not) or "
                                                     "not (otherwise); null otherwise"},
                              **AUTH_ERRORS}}},
            "/api/world": {"get": {"summary": "The world: floors, places, objects, roads, and the "
                                              "blockages robots found (blockages)",
                                   "responses": {"200": {"description": "the world"}, **AUTH_ERRORS}}},
            "/api/blockages": {"get": {
                "summary": "What robots found in the way that the map does not show: where a route was "
                           "blocked, the points the robot's range finder saw (map frame); routes keep off "
                           "them. ?all=1 lists those cleared too",
                "responses": {"200": _ok("{results: [Blockage]}, oldest first", "Blockage"), **AUTH_ERRORS}}},
            "/api/blockages/{id}": {"delete": {
                "summary": "The way is clear again: routes may go there once more",
                "parameters": [{"name": "id", "in": "path", "required": True, "schema": {"type": "integer"}}],
                "responses": {"200": {"description": "the blockage, cleared"}, "404": _err("unknown blockage"),
                              **AUTH_ERRORS}}},
        },
    }
