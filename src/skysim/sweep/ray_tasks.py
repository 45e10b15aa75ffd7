"""Run episodes as Ray tasks (the ``sweep`` extra) and stream rows back as they finish.

``address`` None starts a new local Ray instance with ``workers`` CPUs (or uses the one
this process already joined; never a Ray another process started on this machine); "auto"
or "HOST:6379" joins a running cluster, whose every node needs SkySim installed
(docs/sweeps.md). Each episode is one task asking ``cpus_per_task`` CPUs; a bounded window
of tasks is in flight so a sweep of a million episodes does not submit a million tasks at
once. Rows are gathered on the driver with ``ray.wait``.
"""

from __future__ import annotations

import logging
from collections.abc import Iterator, Sequence
from typing import Any

from skysim.errors import BackendUnavailable, SkySimError
from skysim.sweep.episode import run_episode
from skysim.sweep.pool import SINGLE_THREAD_ENV, schedule
from skysim.sweep.spec import Episode

TASKS_PER_CPU = 2
"""In-flight tasks per cluster CPU (enough to keep every CPU busy between waits)."""


def ray_rows(episodes: Sequence[Episode], address: str | None, *, workers: int | None = None,
             cpus_per_task: float = 1.0, report_dir: str | None = None
             ) -> Iterator[dict[str, Any]]:
    """Each episode's row, in the order the tasks finish."""
    if not episodes:
        return
    ray = _import_ray()
    started = _connect(ray, address, workers)
    try:
        task = ray.remote(num_cpus=cpus_per_task, max_retries=0)(run_episode)
        window = max(1, int(TASKS_PER_CPU * ray.cluster_resources().get("CPU", 1)
                            / cpus_per_task))
        waiting = list(reversed(schedule(episodes)))
        pending: dict[Any, Episode] = {}
        while waiting or pending:
            while waiting and len(pending) < window:
                episode = waiting.pop()
                pending[task.remote(episode, report_dir)] = episode
            done, _ = ray.wait(list(pending), num_returns=1)
            for ref in done:
                yield _result(ray, ref, pending.pop(ref))
    finally:
        if started:
            ray.shutdown()


def _import_ray() -> Any:
    try:
        import ray
    except ImportError:
        raise BackendUnavailable("--ray needs ray: pip install 'skysim[sweep]'") from None
    return ray


def _connect(ray: Any, address: str | None, workers: int | None) -> bool:
    """Join or start Ray; True if this call started (and so must stop) it."""
    if ray.is_initialized():
        return False
    options: dict[str, Any] = {"include_dashboard": False, "logging_level": logging.WARNING,
                               "log_to_driver": False,
                               "runtime_env": {"env_vars": SINGLE_THREAD_ENV}}
    if address is None and workers:
        options["num_cpus"] = workers
    try:  # "local": a new instance of our own, never one another process started here
        ray.init(address=address or "local", **options)
    except (ConnectionError, RuntimeError, ValueError) as error:
        where = address or "a local Ray instance"
        raise SkySimError(f"cannot start or reach Ray at {where}: "
                          f"{' '.join(str(error).split())}") from None
    return True


def _result(ray: Any, ref: Any, episode: Episode) -> dict[str, Any]:
    """The task's row; a task that died (its node lost, out of memory) is an error row."""
    try:
        return ray.get(ref)
    except Exception as failure:  # noqa: BLE001  (ray.exceptions.* : a row, not a crash)
        error = " ".join(str(failure).split())[:500]
        return {"episode": episode.index, "key": episode.key, **episode.axes,
                "status": "error", "error": f"ray task failed: {error}", "wall_s": None}
