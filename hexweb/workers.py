"""The bounded pool where CPU work runs, so the event loop only ever waits on it."""
from __future__ import annotations

import asyncio
import functools
from concurrent.futures import ThreadPoolExecutor

from django.conf import settings

_pool: ThreadPoolExecutor | None = None


def pool() -> ThreadPoolExecutor:
    global _pool
    if _pool is None:
        _pool = ThreadPoolExecutor(max_workers=settings.HEX_WORKERS, thread_name_prefix="hex-cpu")
    return _pool


async def run_cpu(fn, *args, **kwargs):
    """Run ``fn(*args, **kwargs)`` on the worker pool and await its result."""
    loop = asyncio.get_running_loop()
    return await loop.run_in_executor(pool(), functools.partial(fn, *args, **kwargs))
