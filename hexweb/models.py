"""Persistence: robots and their tokens, API tokens, interaction records and action outcomes."""
from __future__ import annotations

import hashlib
import secrets

from django.conf import settings
from django.db import models


def hash_token(token: str) -> str:
    """Tokens are stored as SHA-256 digests; the clear token is shown once when issued."""
    return hashlib.sha256(token.encode("utf-8")).hexdigest()


def new_token() -> str:
    """A URL-safe secret that never starts with "-": pasted after ``--token`` on a command line,
    such a token would be read as an option (argparse: "expected one argument")."""
    while True:
        token = secrets.token_urlsafe(32)
        if not token.startswith("-"):
            return token


class Robot(models.Model):
    id = models.SlugField(primary_key=True, max_length=64)
    name = models.CharField(max_length=200, blank=True)
    token_hash = models.CharField(max_length=64)
    created = models.DateTimeField(auto_now_add=True)
    last_seen = models.DateTimeField(null=True, blank=True)
    # The last action the agent reported finished: the resume point after a reconnect.
    last_done_action = models.CharField(max_length=80, blank=True)
    # The agent process that said hello last (robot link ``boot``): another one has restarted.
    agent_boot = models.CharField(max_length=64, blank=True)
    telemetry = models.JSONField(null=True, blank=True)  # latest snapshot, throttled
    # What later commands refer back to, kept across host restarts (dispatch.recall): the thing
    # last spoken of (它), the last command with a way (再转一点), where the last walk began
    # (刚才的位置); each {"value": ..., "until": epoch seconds or null}.
    memory = models.JSONField(default=dict, blank=True)

    def set_token(self) -> str:
        token = new_token()
        self.token_hash = hash_token(token)
        return token

    def check_token(self, token: str) -> bool:
        return secrets.compare_digest(self.token_hash, hash_token(token or ""))

    def __str__(self):
        return self.id


class ApiToken(models.Model):
    name = models.CharField(max_length=100)
    key_hash = models.CharField(max_length=64, unique=True)
    user = models.ForeignKey(settings.AUTH_USER_MODEL, null=True, blank=True, on_delete=models.CASCADE)
    created = models.DateTimeField(auto_now_add=True)

    @classmethod
    def issue(cls, name: str, user=None) -> tuple["ApiToken", str]:
        token = new_token()
        return cls.objects.create(name=name, key_hash=hash_token(token), user=user), token

    @classmethod
    def lookup(cls, token: str) -> "ApiToken | None":
        return cls.objects.filter(key_hash=hash_token(token)).first()


class Interaction(models.Model):
    """One operator input and everything that followed from it."""

    class Status(models.TextChoices):
        QUEUED = "queued"
        RUNNING = "running"
        DONE = "done"
        FAILED = "failed"
        REJECTED = "rejected"
        WAITING = "waiting"      # asking the operator for a missing slot or a confirmation
        CANCELLED = "cancelled"
        ANSWERED = "answered"    # a route question (去a306怎么走): planned and shown, never sent

    created = models.DateTimeField(auto_now_add=True)
    updated = models.DateTimeField(auto_now=True)
    robot = models.ForeignKey(Robot, on_delete=models.CASCADE, related_name="interactions")
    source = models.CharField(max_length=20, default="text")   # text | speech | posture | fused
    mode = models.CharField(max_length=20, default="combined")  # posture | speech | combined
    text = models.TextField(blank=True)
    transcript = models.JSONField(null=True, blank=True)
    posture = models.JSONField(null=True, blank=True)
    command = models.JSONField(null=True, blank=True)
    fused_command = models.JSONField(null=True, blank=True)
    plan = models.JSONField(null=True, blank=True)
    status = models.CharField(max_length=20, choices=Status.choices, default=Status.QUEUED)
    reason = models.TextField(blank=True)
    # An order on a condition (如果发现爆炸物就剪断电线): this record is its check, ``then`` what
    # follows it ({"thing", "then", "absent", "otherwise", "source", "mode"}); ``then_taken`` once a
    # report of the check's end has taken it, ``followup`` the record of what was sent or refused.
    then = models.JSONField(null=True, blank=True)
    then_taken = models.BooleanField(default=False)
    followup = models.ForeignKey("self", null=True, blank=True, on_delete=models.SET_NULL, related_name="+")

    class Meta:
        ordering = ["-id"]

    def to_json(self) -> dict:
        outcomes = [o.to_json() for o in self.outcomes.order_by("index")]
        return {
            "id": self.id, "robot": self.robot_id, "created": self.created.isoformat(),
            "source": self.source, "mode": self.mode, "text": self.text,
            "transcript": self.transcript, "posture": self.posture,
            "command": self.command, "fused_command": self.fused_command, "plan": self.plan,
            "status": self.status, "reason": self.reason or None, "actions": outcomes,
            "condition": None if self.then is None else {
                **{k: self.then.get(k) for k in ("thing", "then", "absent", "otherwise")},
                "followup": self.followup_id},
        }


class ActionOutcome(models.Model):
    """One executable action of a plan: what was sent, acknowledged and achieved."""

    class Status(models.TextChoices):
        PENDING = "pending"      # not yet acknowledged by the robot: resent after a reconnect
        ACKED = "acked"
        RUNNING = "running"
        DONE = "done"
        FAILED = "failed"
        STOPPED = "stopped"
        CANCELLED = "cancelled"  # pre-empted before it started

    FINAL = ("done", "failed", "stopped", "cancelled")

    interaction = models.ForeignKey(Interaction, on_delete=models.CASCADE, related_name="outcomes")
    robot = models.ForeignKey(Robot, on_delete=models.CASCADE, related_name="outcomes")
    action_id = models.CharField(max_length=80, unique=True)
    index = models.IntegerField()
    action = models.JSONField()
    status = models.CharField(max_length=20, choices=Status.choices, default=Status.PENDING)
    progress = models.FloatField(default=0.0)
    result = models.JSONField(null=True, blank=True)
    updated = models.DateTimeField(auto_now=True)

    class Meta:
        ordering = ["id"]

    def to_json(self) -> dict:
        return {"id": self.action_id, "index": self.index, "type": self.action.get("type"),
                "action": self.action, "status": self.status, "progress": self.progress,
                "result": self.result}


class Blockage(models.Model):
    """Something in the way that the map does not show, as a robot met it: where its range finder
    saw it when a route was blocked (``points``, map frame). Planning keeps routes off it
    (hexweb.blockages) until it is cleared."""

    created = models.DateTimeField(auto_now_add=True)
    floor = models.IntegerField()
    points = models.JSONField()
    robot = models.ForeignKey(Robot, null=True, blank=True, on_delete=models.SET_NULL, related_name="+")
    interaction = models.ForeignKey(Interaction, null=True, blank=True, on_delete=models.SET_NULL, related_name="+")
    cleared = models.DateTimeField(null=True, blank=True)

    class Meta:
        ordering = ["id"]

    def to_json(self) -> dict:
        return {"id": self.id, "floor": self.floor, "points": self.points, "robot": self.robot_id,
                "interaction": self.interaction_id, "created": self.created.isoformat(),
                "cleared": self.cleared.isoformat() if self.cleared else None}
