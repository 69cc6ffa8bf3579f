"""Start the host and a local simulated robot agent, print how to reach them, stop both on Ctrl-C
(or SIGTERM, SIGHUP)."""
from __future__ import annotations

import os
import secrets
import signal
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

from django.conf import settings
from django.contrib.auth import get_user_model
from django.core.management import call_command
from django.core.management.base import BaseCommand, CommandError

from hexweb.models import ApiToken, Robot


def _secret_file(path: Path, make) -> str:
    """A credential kept under var/ (0600) so restarts print the same login and tokens."""
    if path.exists():
        return path.read_text().strip()
    value = make()
    path.write_text(value)
    path.chmod(0o600)
    return value


class Command(BaseCommand):
    help = "Run HexCommand: the ASGI host on HOST:PORT and one simulated robot agent connected to it."

    def add_arguments(self, parser):
        parser.add_argument("--host", default=os.environ.get("HEX_HOST", "127.0.0.1"))
        parser.add_argument("--port", type=int, default=int(os.environ.get("HEX_PORT", 8000)))
        parser.add_argument("--robot", default="sim-1")
        parser.add_argument("--no-agent", action="store_true", help="the host alone")
        parser.add_argument("--agent-args", default="", help="extra arguments for robotsim.agent")

    def handle(self, host, port, robot, no_agent, agent_args, **opts):
        call_command("migrate", verbosity=0, interactive=False)
        call_command("seed_world")
        var = Path(settings.VAR_DIR)
        password = _secret_file(var / "operator-password", lambda: secrets.token_urlsafe(9))
        User = get_user_model()
        user, _ = User.objects.get_or_create(username="operator", defaults={"is_staff": True})
        user.set_password(password)
        user.save()

        def robot_token():
            r, _ = Robot.objects.get_or_create(pk=robot, defaults={"name": "simulated hexapod"})
            tok = r.set_token()
            r.save()
            return tok

        token_file = var / f"robot-{robot}.token"
        robot_tok = _secret_file(token_file, robot_token)
        r = Robot.objects.filter(pk=robot).first()
        if r is None or not r.check_token(robot_tok):  # database reset since the file was written
            token_file.unlink(missing_ok=True)
            robot_tok = _secret_file(token_file, robot_token)

        def api_token():
            return ApiToken.issue("make-run", user=user)[1]

        api_file = var / "api-token"
        api_tok = _secret_file(api_file, api_token)
        if ApiToken.lookup(api_tok) is None:
            api_file.unlink(missing_ok=True)
            api_tok = _secret_file(api_file, api_token)

        env = dict(os.environ, PYTHONUNBUFFERED="1")

        def _stop(signum, frame):
            raise KeyboardInterrupt     # kill, a closed terminal, a supervisor: stop as Ctrl-C does

        # SIGTERM and SIGHUP reach this process only: without this it died and left the host and the
        # agent running (the agent stepping its simulation, the host holding the port)
        signal.signal(signal.SIGTERM, _stop)
        signal.signal(signal.SIGHUP, _stop)
        server = subprocess.Popen([sys.executable, "-m", "uvicorn", "hexweb.asgi:application",
                                   "--host", host, "--port", str(port), "--ws", "wsproto",
                                   "--log-level", "warning", "--no-access-log"], env=env)
        procs = [server]
        try:
            self._wait_up(host, port, server)
            if not no_agent:
                agent = subprocess.Popen([sys.executable, "-m", "robotsim.agent", "--host",
                                          f"ws://{host}:{port}", "--robot", robot,
                                          "--state", str(var / f"agent-{robot}.json"),
                                          *agent_args.split()],
                                         env=dict(env, HEX_ROBOT_TOKEN=robot_tok))
                procs.append(agent)
            url = f"http://{host}:{port}/"
            self.stdout.write(self.style.SUCCESS("\nHexCommand is running"))
            self.stdout.write(f"  console    {url}")
            self.stdout.write(f"  login      operator / {password}")
            self.stdout.write(f"  API token  {api_tok}")
            self.stdout.write(f"  try        curl -H 'Authorization: Token {api_tok}' -H 'Content-Type: application/json' "
                              f"-d '{{\"text\": \"向前走1米\", \"robot\": \"{robot}\"}}' {url}api/commands")
            if not no_agent:
                self.stdout.write(f"  robot      {robot} (simulated, connected from this machine)")
            self.stdout.write("  Ctrl-C stops everything.\n")
            while all(p.poll() is None for p in procs):
                time.sleep(0.5)
            dead = [p for p in procs if p.poll() is not None]
            raise CommandError(f"a process exited unexpectedly: {dead[0].args[:3]} (code {dead[0].returncode})")
        except KeyboardInterrupt:
            self.stdout.write("stopping…")
        finally:
            # Ctrl-C reached the children too (same process group); a second one must not
            # interrupt their clean shutdown.
            for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):
                signal.signal(sig, signal.SIG_IGN)
            for p in reversed(procs):
                if p.poll() is None:
                    p.send_signal(signal.SIGINT)
            for p in reversed(procs):
                try:
                    p.wait(timeout=10)
                except subprocess.TimeoutExpired:
                    p.kill()

    def _wait_up(self, host, port, server):
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            if server.poll() is not None:
                raise CommandError(f"the host did not start (exit code {server.returncode}); "
                                   f"is port {port} already in use?")
            try:
                urllib.request.urlopen(f"http://{host}:{port}/api/health", timeout=1).read()
                return
            except OSError:
                time.sleep(0.3)
        raise CommandError("the host did not answer /api/health within 60 s")
