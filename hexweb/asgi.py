"""ASGI entry point: HTTP through Django, WebSockets through Channels."""
import os

os.environ.setdefault("DJANGO_SETTINGS_MODULE", "hexweb.settings")

from django.core.asgi import get_asgi_application  # noqa: E402

django_asgi_app = get_asgi_application()

from channels.auth import AuthMiddlewareStack  # noqa: E402
from channels.routing import ProtocolTypeRouter, URLRouter  # noqa: E402
from channels.security.websocket import AllowedHostsOriginValidator  # noqa: E402
from django.urls import path  # noqa: E402

from hexweb import warmup  # noqa: E402
from hexweb.consumers import ConsoleConsumer, RobotConsumer  # noqa: E402

warmup.start()

application = ProtocolTypeRouter({
    "http": django_asgi_app,
    "websocket": URLRouter([
        # Robots are not browsers: they authenticate with their own token and send no Origin.
        path("ws/robot/", RobotConsumer.as_asgi()),
        # Consoles are browsers: session login, and the Origin must be one of ours.
        path("ws/console/", AllowedHostsOriginValidator(AuthMiddlewareStack(ConsoleConsumer.as_asgi()))),
    ]),
})
