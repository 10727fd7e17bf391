"""Security headers on every answer: pages, API, static files, refusals; HSTS over TLS only."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from fastapi.testclient import TestClient

from tests.conftest import fast_settings, open_client

PATHS = [
    "/dashboard",
    "/children",
    "/account",
    "/tablet",
    "/login",
    "/docs",
    "/api/health",
    "/api/sessions",
    "/static/tablet.js",
    "/api/children/1",  # a 404
]


@pytest.mark.parametrize("path", PATHS)
def test_every_answer_has_the_security_headers(client: TestClient, path: str) -> None:
    headers = client.get(path).headers
    policy = headers["content-security-policy"]
    assert "frame-ancestors 'none'" in policy and "script-src 'self';" in policy
    assert "unsafe-inline" not in policy and "unsafe-eval" not in policy
    assert headers["x-frame-options"] == "DENY"
    assert headers["x-content-type-options"] == "nosniff"
    assert headers["referrer-policy"] == "same-origin"
    assert "strict-transport-security" not in headers  # plain http


def test_a_stranger_s_refusal_has_them_too(anonymous: TestClient) -> None:
    refused = anonymous.get("/api/sessions")
    assert refused.status_code == 401 and refused.headers["x-frame-options"] == "DENY"


def test_pages_showing_a_token_are_never_cached(client: TestClient) -> None:
    assert client.get("/account").headers["cache-control"] == "no-store"
    assert client.post("/api/auth/tokens", json={"name": "x"}).headers["cache-control"] == (
        "no-store"
    )
    assert "no-store" not in client.get("/static/tablet.js").headers.get("cache-control", "")


def test_hsts_over_https(tmp_path: Path) -> None:
    with open_client(fast_settings(tmp_path)) as client:
        client.base_url = client.base_url.copy_with(scheme="https")
        assert client.get("/api/health").headers["strict-transport-security"].startswith("max-age=")


def test_no_template_has_inline_code() -> None:
    """The CSP refuses inline scripts, styles and handlers: none may come back."""
    templates = Path(__file__).resolve().parents[2] / "web" / "templates"
    for page in templates.glob("*.html"):
        text = page.read_text()
        assert "<style" not in text and " style=" not in text, page.name
        assert " onclick=" not in text and " onload=" not in text, page.name
        for line in text.splitlines():
            if "<script" in line:
                # Only files the server serves: its scripts, and the catalogue's words.
                assert re.search(r'src="/(?:static/|words/)', line), (page.name, line)
