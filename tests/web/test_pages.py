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
    assert 'id="setup"' in html and 'name="child_name"' in html and 'id="start-session"' in html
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


def test_every_page_has_the_icon_and_favicon_ico_answers(anonymous: TestClient) -> None:
    icon = anonymous.get("/favicon.ico")  # public: the login page asks for it too
    assert icon.status_code == 200 and icon.headers["content-type"] == "image/svg+xml"
    assert icon.content.startswith(b"<svg")
    templates = sorted((Path(__file__).parents[2] / "web" / "templates").glob("*.html"))
    pages = [t for t in templates if not t.name.startswith("_")]  # partials are included
    assert len(pages) >= 10
    for page in pages:
        assert '<link rel="icon" href="/static/favicon.svg"' in page.read_text(), page.name


def test_the_children_page_has_the_dashboards_nav_and_a_language_choice(
    client: TestClient,
) -> None:
    def nav(html: str) -> str:
        links = html.split('<nav class="site-nav"', 1)[1].split("</nav>", 1)[0]
        return links.replace(' aria-current="page"', "")

    html = client.get("/children").text
    assert 'id="children-link" aria-current="page"' in html
    assert 'href="/account"' in nav(html) and 'action="/logout"' in nav(html)
    assert nav(html) == nav(client.get("/dashboard").text) == nav(client.get("/account").text)
    language = html.split('<select name="preferred_language">', 1)[1].split("</select>", 1)[0]
    assert '<option value="">' in language
    assert '<option value="fr">Français (fr)</option>' in language
    assert '<option value="en">English (en)</option>' in language
    assert 'name="preferred_language" maxlength' not in html  # no free text any more


def test_a_wrong_password_keeps_the_username_and_no_one_time_password_is_spoken_of(
    anonymous: TestClient,
) -> None:
    """The tests' server sets the admin's password (COMPTINE_ADMIN_PASSWORD): none was
    printed, so the form does not ask for one."""
    form = anonymous.get("/login").text
    assert "one-time password" not in form and "reset-password USERNAME" in form
    refused = anonymous.post(
        "/login", data={"username": "admin", "password": "not it at all"}, follow_redirects=False
    )
    assert refused.status_code == 401
    assert 'name="username"' in refused.text and 'value="admin"' in refused.text
    password = refused.text.split('name="password"', 1)[1].split(">", 1)[0]
    assert "autofocus" in password, "the cursor waits in the password"


def test_the_child_form_takes_the_birth_years_the_server_takes(client: TestClient) -> None:
    import datetime

    from server.api.schemas.children import MAX_AGE_YEARS

    year = datetime.date.today().year
    html = client.get("/children").text
    field = html.split('name="birth_year"', 1)[1].split(">", 1)[0]
    assert f'min="{year - MAX_AGE_YEARS}"' in field and f'max="{year}"' in field
    assert (
        client.post(
            "/api/children", json={"display_name": "Old", "birth_year": year - MAX_AGE_YEARS - 1}
        ).status_code
        == 422
    )
