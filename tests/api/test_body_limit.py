"""Request bodies have a size limit, enforced while reading: before parsing and before the
credential check, so a stranger cannot make the server hold and parse megabytes."""

from __future__ import annotations

from collections.abc import Iterator

from fastapi.testclient import TestClient

from server.api.body_limit import DEFAULT_LIMIT

BIG = b'{"child_name": "' + b"x" * (2 * DEFAULT_LIMIT) + b'"}'


def _chunks(data: bytes, size: int = 64 * 1024) -> Iterator[bytes]:
    for start in range(0, len(data), size):
        yield data[start : start + size]


def test_a_large_body_is_refused_before_anyone_is_asked_for_a_login(
    anonymous: TestClient,
) -> None:
    headers = {"content-type": "application/json"}
    announced = anonymous.post("/api/sessions", content=BIG, headers=headers)
    assert announced.status_code == 413, announced.text
    assert "over 1024 KiB" in announced.json()["detail"]
    assert announced.headers["x-content-type-options"] == "nosniff"  # a normal answer
    # Sent in chunks with no length announced: cut once past the limit.
    trickled = anonymous.post("/api/sessions", content=_chunks(BIG), headers=headers)
    assert trickled.status_code == 413, trickled.text
    # Under the limit, the login check answers as ever.
    small = anonymous.post("/api/sessions", json={"child_name": "Léo"})
    assert small.status_code == 401


def test_a_logged_in_therapist_is_held_to_the_same_limit_except_where_files_are_uploaded(
    client: TestClient,
) -> None:
    refused = client.post(
        "/api/children", content=BIG, headers={"content-type": "application/json"}
    )
    assert refused.status_code == 413
    child = client.post("/api/children", json={"display_name": "Mila"}).json()
    # A classifier made offline may be larger than a form: parsed, and refused for what it is.
    upload = client.post(
        f"/api/children/{child['id']}/classifiers",
        content=b'{"junk": "' + b"x" * (2 * DEFAULT_LIMIT) + b'"}',
        headers={"content-type": "application/json"},
    )
    assert upload.status_code == 422, upload.text
