"""Fixtures for the ground-station tests (helpers: `web_support`)."""

from __future__ import annotations

import pytest
from web_support import gated_planner

from skysim.config import Config
from skysim.web.live import LiveSession


@pytest.fixture
def live() -> LiveSession:
    session = LiveSession(Config(), 10)
    yield session
    session.close()


@pytest.fixture
def gated() -> LiveSession:
    """A live session whose planner is `gated_planner()`."""
    session = LiveSession(Config(), 10, planner=gated_planner())
    yield session
    session.close()
