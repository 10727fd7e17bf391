"""Shared fixtures: the real app, built with fast timings in a temporary data folder."""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import pytest
from fastapi.testclient import TestClient

from server.config import Settings, SimRobotConfig
from server.main import create_app


def fast_settings(tmp_path: Path, **overrides: object) -> Settings:
    """Settings for tests: no demo autostart, the simulated robot speaking instantly."""
    values: dict[str, object] = {
        "data_dir": tmp_path / "var",
        "robot": SimRobotConfig(time_scale=0.0),
        "demo": False,
        "response_window_s": 2.0,
        "hold_s": 0.2,
        "between_lines_s": 0.0,
    }
    values.update(overrides)
    return Settings(**values)  # type: ignore[arg-type]


@pytest.fixture
def settings(tmp_path: Path) -> Settings:
    """Fast settings (see :func:`fast_settings`)."""
    return fast_settings(tmp_path)


@contextmanager
def open_client(settings: Settings) -> Iterator[TestClient]:
    """A client of the real app built with ``settings``, its lifespan running (services up)."""
    with TestClient(create_app(settings)) as test_client:
        yield test_client


@pytest.fixture
def client(settings: Settings) -> Iterator[TestClient]:
    """A client of the real app; the lifespan runs (services up) for the test's duration."""
    with open_client(settings) as test_client:
        yield test_client
