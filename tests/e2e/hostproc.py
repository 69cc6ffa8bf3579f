"""Real processes on loopback for the end-to-end tests: the ASGI host and the robot agent."""
from __future__ import annotations

import json
import os
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def manage(env, *args) -> str:
    out = subprocess.run([sys.executable, "manage.py", *args], cwd=ROOT, env=env, check=True,
                         capture_output=True, text=True, timeout=120)
    return out.stdout.strip()


@dataclass
class Host:
    var: Path
    port: int
    env: dict
    api_token: str = ""
    robot_tokens: dict = field(default_factory=dict)
    password: str = "operator-pass-1"
    proc: subprocess.Popen | None = None
    agents: list = field(default_factory=list)
    servers: list = field(default_factory=list)

    @property
    def url(self) -> str:
        return f"http://127.0.0.1:{self.port}"

    @property
    def ws(self) -> str:
        return f"ws://127.0.0.1:{self.port}"

    def start(self):
        # Test hosts warm only the cheap stages: several hosts start in one run, on two cores.
        self.env.setdefault("HEX_WARM_UP", "language,planning")
        self.env.update(HEX_VAR_DIR=str(self.var), PYTHONUNBUFFERED="1", DJANGO_SETTINGS_MODULE="hexweb.settings")
        manage(self.env, "migrate", "--verbosity", "0")
        self.robot_tokens["sim-1"] = manage(self.env, "add_robot", "sim-1")
        self.api_token = manage(self.env, "issue_token", "tests")
        manage(self.env, "shell", "-c",
               "from django.contrib.auth.models import User;"
               f"u=User.objects.create_user('operator', password='{self.password}')")
        self.proc = self.serve(self.port)
        return self

    def serve(self, port: int) -> subprocess.Popen:
        """One ASGI server process on ``port`` (several share the database and channel layer)."""
        log = open(self.var / f"host-{port}.log", "w")
        proc = subprocess.Popen(
            [sys.executable, "-m", "uvicorn", "hexweb.asgi:application", "--host", "127.0.0.1",
             "--port", str(port), "--ws", "wsproto", "--log-level", "warning"],
            cwd=ROOT, env=self.env, stdout=log, stderr=subprocess.STDOUT)
        self.servers.append(proc)
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            assert proc.poll() is None, (self.var / f"host-{port}.log").read_text()
            try:
                urllib.request.urlopen(f"http://127.0.0.1:{port}/api/health", timeout=2).read()
                return proc
            except OSError:
                time.sleep(0.2)
        raise RuntimeError("host did not start")

    def request(self, method, path, body=None, *, auth=True, token=None, raw: bytes | None = None,
                headers=None, timeout=60, port=None):
        """(status, JSON) for one HTTP request; never raises on 4xx/5xx."""
        h = dict(headers or {})
        if auth:
            h["Authorization"] = f"Token {token or self.api_token}"
        data = raw
        if body is not None:
            data = json.dumps(body).encode()
            h.setdefault("Content-Type", "application/json")
        base = f"http://127.0.0.1:{port}" if port else self.url
        req = urllib.request.Request(base + path, data=data, method=method, headers=h)
        try:
            with urllib.request.urlopen(req, timeout=timeout) as r:
                return r.status, json.loads(r.read() or b"null")
        except urllib.error.HTTPError as e:
            payload = e.read()
            try:
                return e.code, json.loads(payload)
            except ValueError:
                return e.code, {"raw": payload.decode(errors="replace")}

    def start_agent(self, robot="sim-1", *extra, realtime_factor="0", wait=True):
        log = open(self.var / f"agent-{robot}-{len(self.agents)}.log", "w")
        env = dict(self.env, MUJOCO_GL=os.environ.get("MUJOCO_GL", "egl"))
        proc = subprocess.Popen(
            [sys.executable, "-m", "robotsim.agent", "--host", self.ws, "--robot", robot,
             f"--token={self.robot_tokens[robot]}", "--realtime-factor", realtime_factor, *extra],
            cwd=ROOT, env=env, stdout=log, stderr=subprocess.STDOUT)
        self.agents.append(proc)
        if wait:
            self.wait_connected(robot, proc)
        return proc

    def wait_connected(self, robot="sim-1", proc=None, timeout=90, connected=True):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if proc is not None and proc.poll() is not None:
                raise RuntimeError(f"agent exited {proc.returncode}: " + self.agent_log())
            _, health = self.request("GET", "/api/health", auth=False)
            if any(r["id"] == robot and r["connected"] == connected for r in health["robots"]):
                if not connected:
                    return
                _, tel = self.request("GET", f"/api/robots/{robot}")
                if "pose" in tel:
                    return
            time.sleep(0.2)
        raise RuntimeError(f"robot {robot} not {'connected' if connected else 'gone'}: " + self.agent_log())

    def agent_log(self) -> str:
        return "\n".join(p.read_text()[-3000:] for p in sorted(self.var.glob("*.log")))

    def wait_status(self, iid, statuses=("done", "failed", "rejected", "cancelled"), timeout=120):
        deadline = time.monotonic() + timeout
        rec = None
        while time.monotonic() < deadline:
            _, rec = self.request("GET", f"/api/commands/{iid}")
            if rec.get("status") in statuses:
                return rec
            time.sleep(0.2)
        raise AssertionError(f"interaction {iid} stuck: {rec}\n{self.agent_log()}")

    def wait_running(self, iid, progress=0.0, timeout=60):
        """The record once one of its actions runs (and has got ``progress`` of the way): a short
        first one (a look) may be done before a poll sees it run."""
        deadline = time.monotonic() + timeout
        rec = None
        while time.monotonic() < deadline:
            _, rec = self.request("GET", f"/api/commands/{iid}")
            if any(a.get("status") == "running" and (a.get("progress") or 0.0) >= progress
                   for a in rec.get("actions") or []):
                return rec
            time.sleep(0.05)
        raise AssertionError(f"interaction {iid} never ran: {rec}\n{self.agent_log()}")

    def stop_agents(self):
        for p in self.agents:
            if p.poll() is None:
                p.terminate()
        for p in self.agents:
            try:
                p.wait(timeout=15)
            except subprocess.TimeoutExpired:
                p.kill()
        self.agents.clear()

    def stop(self):
        self.stop_agents()
        for proc in self.servers:
            if proc.poll() is None:
                proc.terminate()
        for proc in self.servers:
            try:
                proc.wait(timeout=15)
            except subprocess.TimeoutExpired:
                proc.kill()
