"""What the browser tests share: Debian's chromium (headless, via Playwright; no browser
download), ``skysim serve`` in a subprocess on a free port, artifacts and small HTTP calls.

A missing chromium, Playwright or web extra skips a test, unless SKYSIM_REQUIRE_BROWSER=1
(CI), where it fails.
"""

from __future__ import annotations

import json
import os
import socket
import subprocess
import sys
import time
import urllib.request
from collections.abc import Iterator, Sequence
from pathlib import Path

import pytest

CHROMIUM = "/usr/bin/chromium"
ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
        "--disable-background-networking", "--disable-component-update", "--disable-sync"]
ROOT = Path(__file__).resolve().parents[2]


def need_browser() -> None:
    """Skip (or, with SKYSIM_REQUIRE_BROWSER=1, fail) unless chromium and Playwright and the
    web extra are here."""
    missing = [] if os.access(CHROMIUM, os.X_OK) else [CHROMIUM]
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        missing.append("playwright")
    try:
        import fastapi  # noqa: F401
        import uvicorn  # noqa: F401
    except ImportError:
        missing.append("fastapi/uvicorn")
    if missing and os.environ.get("SKYSIM_REQUIRE_BROWSER") != "1":
        pytest.skip(f"browser test needs {', '.join(missing)}")
    assert not missing, f"browser test needs {', '.join(missing)}"


def free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def serve(drones: int = 10, time_scale: float = 4.0) -> Iterator[str]:
    """`skysim serve` on a free port; yields its URL; always stopped."""
    port = free_port()
    process = subprocess.Popen(
        [sys.executable, "-m", "skysim", "serve", "--port", str(port), "--drones", str(drones),
         "--time-scale", str(time_scale)], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
        text=True)
    url = f"http://127.0.0.1:{port}/"
    try:
        wait_until_up(url, process)
        yield url
    finally:
        process.terminate()
        try:
            process.wait(timeout=10)
        except subprocess.TimeoutExpired:
            process.kill()


def open_page(tmp_path: Path, url: str, extra_args: Sequence[str] = ()) -> Iterator:
    """A chromium page on ``url`` (1400 x 1050), closed afterwards."""
    from playwright.sync_api import sync_playwright

    with sync_playwright() as playwright:
        context = playwright.chromium.launch_persistent_context(
            str(tmp_path / "profile"), executable_path=CHROMIUM, args=[*ARGS, *extra_args],
            headless=True, viewport={"width": 1400, "height": 1050})
        try:
            page = context.new_page()
            page.set_default_timeout(30_000)
            page.goto(url)
            yield page
        finally:
            context.close()


def artifacts(tmp_path: Path) -> Path:
    folder = Path(os.environ.get("SKYSIM_ARTIFACTS", tmp_path / "artifacts"))
    folder.mkdir(parents=True, exist_ok=True)
    return folder


def get_json(url: str) -> dict:
    with urllib.request.urlopen(url, timeout=10) as reply:
        return json.loads(reply.read())


def wait_until_up(url: str, process: subprocess.Popen | None, timeout_s: float = 30.0) -> None:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if process is not None and process.poll() is not None:
            raise AssertionError(f"skysim serve exited: {process.stdout.read()}")
        try:
            get_json(url + "api/settings")
            return
        except OSError:
            time.sleep(0.2)
    raise AssertionError("skysim serve did not come up")
