"""The pages render with the real app; privacy by default on the camera preview."""

from __future__ import annotations

from pathlib import Path

from fastapi.testclient import TestClient

from tests.conftest import fast_settings, open_client


def test_root_goes_to_the_dashboard(client: TestClient) -> None:
    response = client.get("/", follow_redirects=False)
    assert response.status_code in (302, 307)
    assert response.headers["location"] == "/dashboard"


def test_the_tablet_page_has_no_controls(client: TestClient) -> None:
    page = client.get("/tablet")
    assert page.status_code == 200
    html = page.text
    assert 'id="picture-frame"' in html and 'data-ws="/ws/tablet"' in html
    for control in ("<button", "<input", "<select", "<a ", "<form"):
        assert control not in html
    assert "with-robot" not in html.split("<body", 1)[1].split(">", 1)[0]
    assert 'class="tablet with-robot"' in client.get("/tablet?robot=1").text


def test_the_dashboard_has_setup_commands_and_shortcuts(client: TestClient) -> None:
    html = client.get("/dashboard").text
    assert 'id="setup"' in html and 'name="child_name"' in html and 'id="start-demo"' in html
    for action in (
        "pause-resume",
        "repeat",
        "skip",
        "previous",
        "override-menu",
        "stop",
        "emergency-stop",
    ):
        assert f'data-action="{action}"' in html
    for key in ("Space", ">R<", ">S<", "→", "←", ">O<", "Esc"):
        assert key in html
    assert 'data-allow-images="false"' in html
    assert "skeleton only" in html


def test_no_camera_image_leaves_the_server_by_default(client: TestClient) -> None:
    response = client.get("/api/camera/preview.jpg")
    assert response.status_code == 403
    assert "privacy" in response.json()["detail"]


def test_the_sim_child_has_no_image_to_preview_even_when_allowed(tmp_path: Path) -> None:
    with open_client(fast_settings(tmp_path, allow_images=True)) as client:
        assert 'data-allow-images="true"' in client.get("/dashboard").text
        assert client.get("/api/camera/preview.jpg").status_code == 404


def test_static_files_and_openapi_are_served(client: TestClient) -> None:
    for path in ("/static/tablet.css", "/static/dashboard.js", "/static/pepper.js", "/docs"):
        assert client.get(path).status_code == 200, path
    schema = client.get("/openapi.json").json()
    summaries = {op["summary"] for ops in schema["paths"].values() for op in ops.values()}
    assert "Record the current line as skipped and go to the next." in summaries
