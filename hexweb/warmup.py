"""Load the models at service start, off the event loop, so the operator's first command is not slow."""
from __future__ import annotations

import logging
import threading
import time

from django.conf import settings

log = logging.getLogger(__name__)


def _language():
    from interaction.language import parse

    parse("向前走1米")


def _planning():
    from planning.tasks import warm_up

    warm_up()  # the world, its routes and the encodings: the first command with a place is fast


def _speech():
    from interaction.speech.recognizer import warm_up

    warm_up()


def _postures():
    import numpy as np

    from interaction.postures import detect

    detect(np.zeros((240, 320, 3), dtype=np.uint8), backend=settings.HEX_POSTURE_BACKEND)


STAGES = {"language": _language, "planning": _planning, "speech": _speech, "postures": _postures}


def _run(names):
    for name in names:
        t = time.perf_counter()
        try:
            STAGES[name]()
            log.info("warm-up: %s ready in %.1f s", name, time.perf_counter() - t)
        except Exception:  # a stage that cannot load reports its error when used, with the reason
            log.exception("warm-up: %s failed", name)


def start() -> None:
    """Warm the stages named in HEX_WARM_UP (comma-separated) in a background thread."""
    names = [n.strip() for n in settings.HEX_WARM_UP.split(",") if n.strip() in STAGES]
    if names:
        threading.Thread(target=_run, args=(names,), name="hex-warm-up", daemon=True).start()
