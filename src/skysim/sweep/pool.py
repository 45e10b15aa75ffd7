"""Run episodes in a local process pool and hand back each row as it finishes.

Processes are started by a ``forkserver`` (a clean interpreter that imported SkySim once,
`PRELOAD`, with single-threaded BLAS, `SINGLE_THREAD_ENV`): workers inherit nothing from the
driver, come up in milliseconds instead of each importing numpy and scipy again, K of them
use K cores, and an episode computes the same numbers wherever it runs. A worker whose
driver dies (SIGKILL) exits within a second instead of flying on for nobody; Ctrl-C is the
driver's alone.
"""

from __future__ import annotations

import multiprocessing
import os
import threading
import time
from collections.abc import Iterator, Sequence
from concurrent.futures import Future, ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool
from contextlib import contextmanager
from typing import Any

from skysim.errors import SkySimError
from skysim.sweep.episode import run_episode
from skysim.sweep.spec import Episode

SINGLE_THREAD_ENV = {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1",
                     "MKL_NUM_THREADS": "1", "NUMEXPR_NUM_THREADS": "1"}
"""Set in every worker: one core per episode (Ray sets these per task as well)."""
PRELOAD = ["skysim.sweep.episode", "skysim.run", "skysim.plugins"]
"""Imported once by the fork server, before it forks any worker."""


def schedule(episodes: Sequence[Episode]) -> list[Episode]:
    """The order to start them: largest swarms first (the longest episodes, usually), so
    the last ones to finish are short and the workers end together."""
    return sorted(episodes, key=lambda e: (-int(e.axes["drones"]), e.index))


def pool_rows(episodes: Sequence[Episode], workers: int,
              report_dir: str | None = None) -> Iterator[dict[str, Any]]:
    """Each episode's row, in the order they finish, from ``workers`` processes."""
    if not episodes:
        return
    context = multiprocessing.get_context("forkserver")
    context.set_forkserver_preload(PRELOAD)
    with single_threaded():
        pool = ProcessPoolExecutor(max_workers=workers, mp_context=context,
                                   initializer=_init_worker, initargs=(os.getpid(),))
        futures: list[Future] = [pool.submit(run_episode, episode, report_dir)
                                 for episode in schedule(episodes)]
    finished = False
    try:
        for future in as_completed(futures):
            yield future.result()
        finished = True
    except BrokenProcessPool:
        raise SkySimError("a sweep worker process died (out of memory?); the episodes "
                          "finished are journaled: rerun with --resume") from None
    finally:
        processes = _processes(pool)
        pool.shutdown(wait=False, cancel_futures=True)
        if not finished:  # Ctrl-C or an error: stop the episodes in flight now
            for process in processes:
                process.terminate()


def _processes(pool: ProcessPoolExecutor) -> list[Any]:
    """The pool's worker processes (the executor has no public call to stop them; without
    it, exiting waits for the episodes in flight to finish). Read before shutdown, which
    forgets them."""
    return list((getattr(pool, "_processes", None) or {}).values())


@contextmanager
def single_threaded() -> Iterator[None]:
    """`SINGLE_THREAD_ENV` in os.environ while workers start (they inherit it)."""
    saved = {name: os.environ.get(name) for name in SINGLE_THREAD_ENV}
    os.environ.update(SINGLE_THREAD_ENV)
    try:
        yield
    finally:
        for name, value in saved.items():
            if value is None:
                os.environ.pop(name, None)
            else:
                os.environ[name] = value


def _init_worker(driver_pid: int) -> None:
    """Register the plugins, leave Ctrl-C to the driver (an interrupted flight must never be
    journaled as a finished one), and exit when the driver is gone. (The fork server cannot
    tell: every worker holds its keep-alive pipe, so it outlives the driver as long as they
    do; the driver is watched directly.)"""
    import signal

    from skysim.plugins import load_plugins

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    load_plugins()
    threading.Thread(target=_watch_driver, args=(driver_pid,), daemon=True).start()


def _watch_driver(driver_pid: int) -> None:
    while driver_alive(driver_pid):
        time.sleep(0.5)
    os._exit(1)


def driver_alive(pid: int) -> bool:
    """True while process ``pid`` runs (a zombie, killed but not yet reaped, does not)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    try:
        with open(f"/proc/{pid}/stat", encoding="ascii") as stat:
            return stat.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:  # no /proc (not Linux): kill(pid, 0) said it exists
        return True
