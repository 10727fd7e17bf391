"""Shared fixtures: the real app, built with fast timings in a temporary data folder."""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import pytest
from fastapi.testclient import TestClient

from server.config import Settings, SimRobotConfig
from server.main import create_app
from server.services import Services

ADMIN_PASSWORD = "correct horse battery"


def fast_settings(tmp_path: Path, **overrides: object) -> Settings:
    """Settings for tests: no demo autostart, the simulated robot speaking instantly."""
    values: dict[str, object] = {
        "data_dir": tmp_path / "var",
        "robot": SimRobotConfig(time_scale=0.0),
        "demo": False,
        "response_window_s": 2.0,
        "hold_s": 0.2,
        "between_lines_s": 0.0,
        # The first account, made at start-up (no one-time password printed in tests).
        "admin_password": ADMIN_PASSWORD,
    }
    values.update(overrides)
    return Settings(**values)  # type: ignore[arg-type]


@pytest.fixture
def settings(tmp_path: Path) -> Settings:
    """Fast settings (see :func:`fast_settings`)."""
    return fast_settings(tmp_path)


def services_of(client: TestClient) -> Services:
    """The services of a running test app."""
    services = client.app.state.services  # type: ignore[attr-defined]
    assert isinstance(services, Services)
    return services


def api_token(client: TestClient, username: str = "admin") -> str:
    """A new API token of an account of the running app (made in the store directly)."""
    accounts = services_of(client).accounts
    assert accounts is not None
    found = accounts.find(username)
    assert found is not None, f"no account {username!r}"
    return accounts.create_token(found.therapist_id, "tests")[1]


@contextmanager
def open_client(settings: Settings, *, authenticated: bool = True) -> Iterator[TestClient]:
    """A client of the real app built with ``settings``, its lifespan running (services up).

    Args:
        settings: the app's settings.
        authenticated: send the first account's API token with every request and socket
            (False: a client with no credential at all).
    """
    with TestClient(create_app(settings)) as test_client:
        if authenticated:
            test_client.headers["Authorization"] = f"Bearer {api_token(test_client)}"
        yield test_client


@pytest.fixture
def client(settings: Settings) -> Iterator[TestClient]:
    """An authenticated client of the real app; the lifespan runs for the test's duration."""
    with open_client(settings) as test_client:
        yield test_client


@pytest.fixture
def anonymous(settings: Settings) -> Iterator[TestClient]:
    """A client of the real app with no credential (what a stranger on the network has)."""
    with open_client(settings, authenticated=False) as test_client:
        yield test_client
