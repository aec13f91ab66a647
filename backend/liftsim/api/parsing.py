"""Uploads are parsed in worker processes, never on the API's event loop.

A pool of `upload_parse_workers` processes (spawned, so no lock held by an API thread is
inherited) runs measure/upload.parse_upload. Each parse has a time budget (an interval timer in
the worker, and the API's own wait as a backstop: a worker past it is killed and the pool
replaced) and a memory budget (RLIMIT_AS set in each worker to its size at start plus
`upload_parse_memory_mb`), at a lower CPU priority than the API (PARSE_NICENESS). At most as many parses as workers are in flight; the rest wait
their turn without holding the budget.
"""

from __future__ import annotations

import asyncio
import multiprocessing
import os
import resource
import signal
import threading
import time
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from typing import Any

from liftsim.settings import Settings

# parsing is background work: the API process's answers come first when both want the CPU
# (Linux scheduler weights: a process 10 nice levels lower gets about a tenth of the share)
PARSE_NICENESS = 10
WATCH_PARENT_S = 0.5  # how often a worker checks that the API is still there
_lock = threading.Lock()
_pools: dict[tuple[int, int], ProcessPoolExecutor] = {}
_slots: dict[tuple[int, asyncio.AbstractEventLoop], asyncio.Semaphore] = {}


class ParseRefused(Exception):
    """The parse ran out of its time or memory budget: `errors` for a 422, `limit` names the setting."""

    def __init__(self, message: str, limit: str):
        super().__init__(message)
        self.errors, self.limit = [{"field": "body", "message": message}], limit


def _vm_bytes() -> int:
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmSize:"):
                return int(line.split()[1]) * 1024
    return 0


def _die_with(parent_pid: int) -> None:
    """A worker must not outlive the API that started it (killed, it never closes the pool's
    pipes, which the workers also hold): a thread of the worker exits it once the API is gone
    (the worker is then re-parented). Not PR_SET_PDEATHSIG: that signal comes when the *thread*
    that started the worker ends (prctl(2)), and the pool is started from the warm-up thread and
    from executor threads, which end: the warm-up's workers were killed as soon as it returned."""
    def watch():
        while os.getppid() == parent_pid:
            time.sleep(WATCH_PARENT_S)
        os._exit(0)

    threading.Thread(target=watch, name="watch-api", daemon=True).start()


def _init_worker(memory_mb: int, parent_pid: int) -> None:
    _die_with(parent_pid)
    os.nice(PARSE_NICENESS)
    import liftsim.measure.upload  # noqa: F401  (imports count against the process, not the parse)

    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C stops the API, which stops the pool
    if memory_mb > 0:
        limit = _vm_bytes() + memory_mb * 1024 * 1024
        resource.setrlimit(resource.RLIMIT_AS, (limit, resource.getrlimit(resource.RLIMIT_AS)[1]))


class _OverTime(BaseException):
    """Raised by the interval timer: a BaseException, so no parser's `except Exception` keeps it."""


def _timed_out(signum, frame):
    raise _OverTime


def _run(timeout_s: float, memory_mb: int, args: tuple) -> tuple:
    """(encoded recording, its columns, None) or (None, None, errors): the recording leaves the
    worker as one string, so the API neither decodes nor re-encodes it (db/models.JSONDocument)."""
    from liftsim.db.measurements import encoded, summary_columns
    from liftsim.measure.upload import parse_upload

    old = signal.signal(signal.SIGALRM, _timed_out)
    signal.setitimer(signal.ITIMER_REAL, timeout_s)
    try:
        data, summary, errors = parse_upload(*args)
        if data is None:
            return None, None, errors
        text = encoded(data)
        return text, {"name": data.get("name", "measured lift"), **summary_columns(data, summary, text)}, None
    except _OverTime:
        return None, None, ("timeout", f"parsing took longer than {timeout_s:g} s (upload_parse_timeout_s)")
    except MemoryError:
        return None, None, ("memory", f"parsing needs more than {memory_mb} MB (upload_parse_memory_mb)")
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)


def _pool(settings: Settings) -> ProcessPoolExecutor:
    """The pool, its processes started (blocking: call it off the event loop), so no parse's
    time budget is spent on a worker's start."""
    key = (settings.upload_parse_workers, settings.upload_parse_memory_mb)
    with _lock:
        pool = _pools.get(key)
        if pool is None:
            pool = ProcessPoolExecutor(
                settings.upload_parse_workers, mp_context=multiprocessing.get_context("spawn"),
                initializer=_init_worker, initargs=(settings.upload_parse_memory_mb, os.getpid()))
            for f in [pool.submit(_ready) for _ in range(settings.upload_parse_workers)]:
                f.result()
            _pools[key] = pool
        return pool


def _ready() -> bool:
    return True


def warm_up(settings: Settings, wait: bool = False) -> None:
    """Start the pool's processes now (each imports the importers, some seconds), so the first
    upload does not wait for them; in the background unless `wait`."""
    if wait:
        _pool(settings)
    else:
        threading.Thread(target=_pool, args=(settings,), name="upload-parser-warm-up", daemon=True).start()


def _discard(settings: Settings, pool: ProcessPoolExecutor) -> None:
    """Kill a pool whose worker overran (stuck in C code past its timer) and forget it."""
    with _lock:
        key = (settings.upload_parse_workers, settings.upload_parse_memory_mb)
        if _pools.get(key) is pool:
            del _pools[key]
    for proc in list(getattr(pool, "_processes", {}).values()):
        proc.kill()
    pool.shutdown(wait=False, cancel_futures=True)


def _slot(settings: Settings) -> asyncio.Semaphore:
    loop = asyncio.get_running_loop()
    key = (settings.upload_parse_workers, loop)
    with _lock:
        if key not in _slots:
            _slots[key] = asyncio.Semaphore(settings.upload_parse_workers)
        return _slots[key]


async def parse_upload_bounded(settings: Settings, *args: Any) -> tuple:
    """measure/upload.parse_upload(*args) in a worker process, within the settings' budgets:
    (the recording as compact JSON text, the columns stored beside it, None) or (None, None,
    [{field, message}])."""
    timeout_s, memory_mb = settings.upload_parse_timeout_s, settings.upload_parse_memory_mb
    async with _slot(settings):
        for attempt in range(2):  # a pool broken by a killed worker is replaced once
            loop = asyncio.get_running_loop()
            pool = await loop.run_in_executor(None, _pool, settings)
            try:
                future = loop.run_in_executor(pool, _run, timeout_s, memory_mb, args)
                # the worker's own timer refuses in time; this wait is the backstop for a worker stuck in C code
                text, columns, errors = await asyncio.wait_for(future, 2 * timeout_s + 10.0)
            except asyncio.TimeoutError:
                _discard(settings, pool)
                raise ParseRefused(f"parsing took longer than {timeout_s:g} s (the parser did not stop)",
                                   "upload_parse_timeout_s") from None
            except BrokenProcessPool:
                _discard(settings, pool)
                if attempt:
                    raise ParseRefused(f"the parser stopped (more than {memory_mb} MB?)", "upload_parse_memory_mb") from None
                continue
            if isinstance(errors, tuple):
                kind, message = errors
                raise ParseRefused(message, "upload_parse_timeout_s" if kind == "timeout" else "upload_parse_memory_mb")
            return text, columns, errors
    raise AssertionError("unreachable")
