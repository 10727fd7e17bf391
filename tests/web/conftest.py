"""Fixtures the dashboard's browser tests share."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path
from typing import TYPE_CHECKING

import pytest

from tests.web.browser import (
    LAPTOP,
    PACED,
    SMALL_LAPTOP,
    chromium,
    logged_in,
    serve,
    start_from_form,
)

if TYPE_CHECKING:
    from playwright.sync_api import Browser, Page, ViewportSize


@pytest.fixture
def paced_server(tmp_path: Path) -> Iterator[str]:
    """A real server whose simulated robot speaks at its real pace (the greeting and the
    goodbye last seconds), with 20 s response windows; its URL."""
    with serve(tmp_path, **PACED) as url:
        yield url


@pytest.fixture(params=[LAPTOP, SMALL_LAPTOP], ids=["1366x768", "1024x600"])
def screen(request: pytest.FixtureRequest) -> ViewportSize:
    """The therapist's screen: a laptop's, then a small laptop's (every dashboard test that
    plays a session runs on both)."""
    size: ViewportSize = request.param
    return size


@pytest.fixture
def playing(paced_server: str, screen: ViewportSize) -> Iterator[tuple[Page, list[str]]]:
    """The therapist's laptop logged in on ``paced_server`` (see ``logged_in``) at ``screen``,
    a session with Léa started from the dashboard's form and running; the errors the page
    collects."""
    with logged_in(paced_server) as (page, errors):
        page.set_viewport_size(screen)
        start_from_form(page, "Léa")
        page.wait_for_selector("#session-status:text-is('running')", timeout=20_000)
        yield page, errors


@pytest.fixture(scope="module")
def browser() -> Iterator[Browser]:
    """One chromium for the module; each test opens its own context in it."""
    with chromium() as browser:
        yield browser
