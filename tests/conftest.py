"""Shared fixtures: the real app, built with fast timings in a temporary data folder."""

from __future__ import annotations

import os
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import pytest
from fastapi.testclient import TestClient
from sqlalchemy import make_url, text

from server.config import Settings
from server.main import create_app
from server.robot.backends.sim.config import SimRobotConfig
from server.services import Services
from server.store.engine import make_engine
from server.store.models import Base

ADMIN_PASSWORD = "correct horse battery"

PG_ENV = "COMPTINE_TEST_DATABASE_URL"


def _empty(url: str) -> None:
    """Drop our tables and Alembic's from a shared test database."""
    engine = make_engine(url)
    try:
        with engine.begin() as connection:
            Base.metadata.drop_all(connection)
            connection.execute(text("DROP TABLE IF EXISTS alembic_version"))
    finally:
        engine.dispose()


def _worker_url(url: str) -> str:
    """``url`` confined to a schema of this pytest-xdist worker's own, created if missing.

    The workers share one PostgreSQL database (the CI user may not create databases), so each
    gets a schema and puts it first on its connections' search path: tables, Alembic's version
    table and the app's queries all land there, and two workers never see each other's rows.
    """
    schema = "test_" + os.environ.get("PYTEST_XDIST_WORKER", "main")
    engine = make_engine(url)
    try:
        with engine.begin() as connection:
            connection.execute(text(f'CREATE SCHEMA IF NOT EXISTS "{schema}"'))
    finally:
        engine.dispose()
    return (
        make_url(url)
        .update_query_dict({"options": f"-csearch_path={schema}"})
        .render_as_string(hide_password=False)
    )


@pytest.fixture(params=["sqlite", "postgresql"])
def db_url(request: pytest.FixtureRequest, tmp_path: Path) -> Iterator[str]:
    """An empty database: a SQLite file in tmp_path, or the PostgreSQL one given by env (in a
    schema of this test worker's own)."""
    if request.param == "sqlite":
        yield f"sqlite:///{tmp_path / 'comptine.db'}"
        return
    url = os.environ.get(PG_ENV)
    if not url:
        pytest.skip(f"no PostgreSQL: set {PG_ENV} to a SQLAlchemy URL to run this case")
    url = _worker_url(url)
    _empty(url)
    yield url
    _empty(url)


def used_data_folder(tmp_path: Path) -> Path:
    """``tmp_path``/var as a data folder a server used before (not new), without the robot's
    heading record: where the robot faces is unknown there (server/safety/heading.py)."""
    data = tmp_path / "var"
    data.mkdir(exist_ok=True)
    (data / "notes.txt").write_text("used before", encoding="utf-8")
    return data


def black_jpeg(width: int, height: int) -> bytes:
    """A black ``width`` x ``height`` JPEG, as a camera or a browser would send it."""
    import cv2  # only the tests that send frames need OpenCV
    import numpy as np

    ok, jpeg = cv2.imencode(".jpg", np.zeros((height, width, 3), np.uint8))
    assert ok
    return jpeg.tobytes()


def fast_settings(tmp_path: Path, **overrides: object) -> Settings:
    """Settings for tests: no demo autostart, the simulated robot speaking instantly."""
    values: dict[str, object] = {
        "data_dir": tmp_path / "var",
        "robot": SimRobotConfig(time_scale=0.0),
        "demo": False,
        "response_window_s": 2.0,
        "hold_s": 0.2,
        "between_lines_s": 0.0,
        "praise_s": 0.0,
        # Wider than the default 0.5 s: a test machine running every core flat out may hold
        # the test loop's thread that long without anything being wrong with the server.
        # The default is what tests/robot/test_safety.py and the real-server tests use.
        "loop_watchdog_s": 2.0,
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
