"""Every route that is not public refuses a request without a credential."""

from __future__ import annotations

import re
from typing import Any

import pytest
from fastapi import FastAPI
from fastapi.routing import APIRoute, APIWebSocketRoute, iter_route_contexts
from fastapi.testclient import TestClient
from starlette.websockets import WebSocketDisconnect

from tests.auth.test_stop_door import log_in
from tests.conftest import services_of

# What a stranger on the clinic's network may reach: the health check, the login form, the
# API's documentation, the tablet page (which answers "not paired" without its token), and the
# catalogue's words the login page reads (no secret: the same for everyone).
PUBLIC = {
    ("GET", "/api/health"),
    ("GET", "/login"),
    ("POST", "/login"),
    ("GET", "/tablet"),
    ("GET", "/docs"),
    ("GET", "/openapi.json"),
    ("GET", "/favicon.ico"),  # the site's icon, which the login page shows too
    ("GET", "/words/{language}.js"),
}


def _concrete(path: str) -> str:
    """A path template with every parameter filled in (ids that may or may not exist)."""
    return re.sub(r"\{[^}]+\}", "1", path)


def _routes(client: TestClient) -> list[Any]:
    """Every route of the app, those of included routers too (with their full paths)."""
    app = client.app
    assert isinstance(app, FastAPI)
    found = []
    for context in iter_route_contexts(app.routes):
        route = context.original_route
        if isinstance(route, APIRoute | APIWebSocketRoute):
            found.append(route)
    return found


def _call(client: TestClient, method: str, path: str) -> Any:
    return client.request(method, _concrete(path), follow_redirects=False)


def test_every_documented_operation_refuses_an_anonymous_request(anonymous: TestClient) -> None:
    schema = anonymous.get("/openapi.json").json()
    checked = 0
    for path, operations in schema["paths"].items():
        for method in operations:
            if (method.upper(), path) in PUBLIC:
                continue
            response = _call(anonymous, method.upper(), path)
            assert response.status_code == 401, f"{method.upper()} {path}: {response.status_code}"
            assert response.headers["www-authenticate"] == "Bearer"
            checked += 1
    # The API is all there (sessions, children, reports, ... ): not an empty schema.
    assert checked >= 30


def test_the_openapi_page_says_how_to_authenticate(anonymous: TestClient) -> None:
    schema = anonymous.get("/openapi.json").json()
    schemes = schema["components"]["securitySchemes"]
    assert schemes["APIToken"]["scheme"].lower() == "bearer"
    assert "comptine users token" in schemes["APIToken"]["description"]
    assert schemes["DashboardLogin"] == {
        "type": "apiKey",
        "in": "cookie",
        "name": "comptine_session",
        "description": schemes["DashboardLogin"]["description"],
    }
    for path, operations in schema["paths"].items():
        for method, operation in operations.items():
            if (method.upper(), path) in PUBLIC:
                continue
            assert {"APIToken": []} in operation.get("security", []), f"{method} {path}"


def test_every_undocumented_page_sends_a_stranger_to_the_login(anonymous: TestClient) -> None:
    pages = [
        (route.methods or set(), route.path)
        for route in _routes(anonymous)
        if isinstance(route, APIRoute) and not route.include_in_schema
    ]
    assert len(pages) >= 5, pages
    for methods, path in pages:
        for method in methods:
            if (method, path) in PUBLIC or method == "HEAD":
                continue
            response = _call(anonymous, method, path)
            location = response.headers.get("location", "")
            assert response.status_code == 303, f"{method} {path}: {response.status_code}"
            assert location.startswith("/login?next="), f"{method} {path}: {location}"


def test_every_socket_refuses_a_stranger(anonymous: TestClient) -> None:
    sockets = [r.path for r in _routes(anonymous) if isinstance(r, APIWebSocketRoute)]
    assert sorted(sockets) == ["/ws/dashboard", "/ws/tablet"]
    for path in sockets:
        with pytest.raises(WebSocketDisconnect) as refused, anonymous.websocket_connect(path):
            pass
        assert refused.value.code == 1008


def test_a_revoked_or_made_up_token_is_refused(anonymous: TestClient) -> None:
    client = anonymous
    log_in(client)  # tokens are made by a logged-in therapist, never by a token
    assert client.get("/api/sessions").status_code == 200
    made_up = client.get("/api/sessions", headers={"Authorization": "Bearer cpt_not-a-token"})
    assert made_up.status_code == 401
    token = client.post("/api/auth/tokens", json={"name": "export script"}).json()
    mine = {"Authorization": f"Bearer {token['token']}"}
    assert client.get("/api/auth/me", headers=mine).json()["username"] == "admin"
    listed = client.get("/api/auth/tokens").json()
    assert token["token"] not in str(listed)  # only its first characters are kept
    assert client.delete(f"/api/auth/tokens/{token['id']}").status_code == 204
    assert client.get("/api/sessions", headers=mine).status_code == 401
    accounts = services_of(client).accounts
    assert accounts is not None
    assert accounts.token_principal(token["token"]) is None
