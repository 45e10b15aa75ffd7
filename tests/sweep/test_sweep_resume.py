"""A sweep killed with SIGKILL resumes where it stopped: every episode exactly once, the
ones journaled before the kill not flown again, a line torn by the kill ignored."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

from sweep_support import CIRCLE, SWAP, write_sweep

from skysim.sweep import load_sweep, run_sweep
from skysim.sweep.results import JOURNAL, Journal

TWELVE = f"""
commands = ["{SWAP}", "{CIRCLE}"]
drones = [6]
filters = ["cbf", "apf"]
seeds = [0, 1, 2]
[config]
sim = {{ spawn_jitter_m = 0.1 }}
"""


def journal_keys(out: Path) -> list[str]:
    """The keys of the complete journal lines, in order."""
    return [row["key"] for row in Journal(out / JOURNAL).rows()]


def start_and_kill(sweep: Path, out: Path, after: int) -> tuple[list[str], list[int]]:
    """Run the sweep as `skysim sweep` on one worker and SIGKILL it once ``after``
    episodes are journaled; the keys journaled by then and the processes it had started."""
    command = [sys.executable, "-m", "skysim", "sweep", str(sweep), "--out", str(out),
               "--workers", "1", "--quiet"]
    process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    deadline = time.monotonic() + 60
    try:
        while time.monotonic() < deadline and process.poll() is None:
            if (out / JOURNAL).exists() and len(journal_keys(out)) >= after:
                break
            time.sleep(0.05)
        assert process.poll() is None, process.stderr.read().decode()
        workers = children(process.pid)
        os.kill(process.pid, signal.SIGKILL)
    finally:
        process.wait(timeout=30)
    assert process.returncode == -signal.SIGKILL
    return journal_keys(out), workers


def test_resume_after_sigkill(tmp_path):
    sweep = write_sweep(tmp_path, TWELVE)
    out = tmp_path / "out"
    spec = load_sweep(sweep)
    every = [episode.key for episode in spec.episodes()]
    before, workers = start_and_kill(sweep, out, after=3)
    assert 3 <= len(before) < len(every)
    assert len(workers) >= 2  # the fork server and the pool's worker (and resource tracker)
    assert gone(workers, within_s=10), "a worker outlived its killed driver"
    assert not (out / "results.csv").exists()
    with (out / JOURNAL).open("a", encoding="utf-8") as journal:
        journal.write('{"episode": 7, "key": "torn by the kill", "sta')  # no newline
    result = run_sweep(spec, out, workers=2, resume=True, progress=False)
    assert result.skipped == len(before) and result.ran == len(every) - len(before)
    after = journal_keys(out)
    assert after[:len(before)] == before
    assert sorted(after) == sorted(every)  # each episode exactly once
    assert [row["key"] for row in result.rows] == every
    assert all(row["status"] == "converged" for row in result.rows)
    csv_lines = (out / "results.csv").read_text(encoding="utf-8").splitlines()
    assert len(csv_lines) == 1 + len(every)


def children(pid: int) -> list[int]:
    """The live descendants of ``pid`` (the fork server, the resource tracker, the pool's
    workers)."""
    parents = {}
    for name in filter(str.isdigit, os.listdir("/proc")):
        fields = _stat(int(name))
        if fields and fields[0] != "Z":
            parents[int(name)] = int(fields[1])
    found, frontier = [], [pid]
    while frontier:
        parent = frontier.pop()
        kids = [child for child, of in parents.items() if of == parent]
        found += kids
        frontier += kids
    return found


def gone(pids: list[int], within_s: float) -> bool:
    """Wait up to ``within_s`` for every one of ``pids`` to stop; True if they did."""
    deadline = time.monotonic() + within_s
    while any(alive(pid) for pid in pids) and time.monotonic() < deadline:
        time.sleep(0.1)
    return not any(alive(pid) for pid in pids)


def alive(pid: int) -> bool:
    """True while ``pid`` runs (a zombie is not running)."""
    fields = _stat(pid)
    return bool(fields) and fields[0] != "Z"


def _stat(pid: int) -> list[str]:
    """/proc/PID/stat after the command name: state, ppid, ...; [] if gone."""
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except OSError:
        return []



def test_ctrl_c_stops_at_once_and_says_how_to_resume(tmp_path):
    """SIGINT: the episodes in flight stop now (not when they finish), exit 130, and the
    journal keeps what finished."""
    sweep = write_sweep(tmp_path, TWELVE)
    out = tmp_path / "out"
    command = [sys.executable, "-m", "skysim", "sweep", str(sweep), "--out", str(out),
               "--workers", "2", "--quiet"]
    # As from a terminal: a test run whose parent ignores SIGINT (nohup, `&`, some CI
    # runners) passes that on, and Python then never turns Ctrl-C into KeyboardInterrupt.
    process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                               preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and not (out / JOURNAL).exists():
        time.sleep(0.05)
    workers = children(process.pid)
    process.send_signal(signal.SIGINT)
    sent = time.monotonic()
    _, err = process.communicate(timeout=30)
    assert process.returncode == 130
    assert time.monotonic() - sent < 5.0
    assert "--resume goes on" in err.decode() and "skysim: interrupted" in err.decode()
    assert gone(workers, within_s=3)
    assert 1 <= len(journal_keys(out)) < 12
