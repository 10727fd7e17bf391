"""The password page's refusals (issue 21 point 8): each says which fields to fix, marks them,
and never writes a typed password back into the page."""

from __future__ import annotations

from fastapi.testclient import TestClient

from tests.conftest import ADMIN_PASSWORD


def _logged_in(anonymous: TestClient) -> TestClient:
    answer = anonymous.post(
        "/login",
        data={"username": "admin", "password": ADMIN_PASSWORD, "next": "/account/password"},
        follow_redirects=False,
    )
    assert answer.status_code == 303
    return anonymous


def _invalid(page: str) -> list[str]:
    """The fields the page marks aria-invalid, in order."""
    names = ("current_password", "new_password", "repeat_password")
    return [n for n in names if f'name="{n}"' in page and _marked(page, n)]


def _marked(page: str, name: str) -> bool:
    tag = page.split(f'name="{name}"', 1)[1].split(">", 1)[0]
    return 'aria-invalid="true"' in tag


def test_mismatched_new_passwords_name_both_fields(anonymous: TestClient) -> None:
    client = _logged_in(anonymous)
    typed = {
        "current_password": ADMIN_PASSWORD,
        "new_password": "first new password",
        "repeat_password": "second new password",
    }
    answer = client.post("/account/password", data=typed)
    assert answer.status_code == 422
    assert "“New password” and “New password again” do not match" in answer.text
    assert _invalid(answer.text) == ["new_password", "repeat_password"]
    for value in typed.values():
        assert value not in answer.text  # never echoed into the page
    assert client.get("/api/auth/me").status_code == 200  # still logged in, nothing changed


def test_a_wrong_current_password_names_that_field(anonymous: TestClient) -> None:
    client = _logged_in(anonymous)
    new = "a long new password"
    answer = client.post(
        "/account/password",
        data={"current_password": "wrong", "new_password": new, "repeat_password": new},
    )
    assert answer.status_code == 422 and "The current password is wrong." in answer.text
    assert _invalid(answer.text) == ["current_password"]


def test_an_unrefused_page_marks_nothing_and_hides_the_empty_error(anonymous: TestClient) -> None:
    page = _logged_in(anonymous).get("/account/password").text
    assert _invalid(page) == []
    assert 'id="password-error" hidden>' in page
    assert '<script src="/static/password.js"></script>' in page
