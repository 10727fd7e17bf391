"""The therapist's note on a stored session over REST and on its summary page: each edit
kept with who and when, '' clears it, too long is refused with a reason, and a therapist
who does not see the session learns nothing of it. The real app, a temporary database."""

from __future__ import annotations

from fastapi.testclient import TestClient

from tests.conftest import services_of
from tests.reports.helpers import Seeded, seed


def _seed(client: TestClient) -> Seeded:
    store = services_of(client).store
    assert store is not None
    return seed(store.sessions)


def _put(client: TestClient, text: object, session: str = "sess-a") -> dict[str, object]:
    response = client.put(f"/api/history/{session}/note", json={"text": text})
    assert response.status_code == 200, response.text
    body: dict[str, object] = response.json()
    return body


def test_each_edit_is_kept_and_an_empty_note_clears_it(client: TestClient) -> None:
    _seed(client)
    assert client.get("/api/history/sess-a/note").json()["written_at"] is None
    _put(client, "Tired after line 5.\nLiked the song.")
    again = _put(client, "Tired after line 5.\nLiked the song.")  # the same: no new version
    assert len(again["versions"]) == 1  # type: ignore[arg-type]
    edited = _put(client, "  Tired after line 5; asked for the song again.  ")
    assert edited["text"] == "Tired after line 5; asked for the song again."
    cleared = _put(client, "")
    assert cleared["text"] == ""
    versions = client.get("/api/history/sess-a/note").json()["versions"]
    assert [v["text"] for v in versions] == [
        "Tired after line 5.\nLiked the song.",
        "Tired after line 5; asked for the song again.",
        "",
    ]
    assert {v["written_by"] for v in versions} == {"Administrator"}  # the account's name
    # The other session of the child has its own note (none).
    assert client.get("/api/history/sess-b/note").json()["text"] == ""


def test_bad_notes_are_refused_with_a_reason(client: TestClient) -> None:
    _seed(client)
    long = client.put("/api/history/sess-a/note", json={"text": "x" * 5001})
    assert long.status_code == 422
    assert "5000" in long.text
    assert client.put("/api/history/sess-a/note", json={"text": "x" * 5000}).status_code == 200
    for body in ({}, {"text": 3}, {"text": "a", "by": "someone else"}):
        refused = client.put("/api/history/sess-a/note", json=body)
        assert refused.status_code == 422, body
        assert refused.json()["detail"], body
    for method in ("get", "put"):
        missing = client.request(method, "/api/history/nope/note", json={"text": "a"})
        assert missing.status_code == 404 and "nope" in missing.json()["detail"]


def test_a_therapist_who_does_not_see_the_session_gets_a_404(client: TestClient) -> None:
    _seed(client)  # the admin's children, shared with no one
    _put(client, "Private words.")
    accounts = services_of(client).accounts
    assert accounts is not None
    other = accounts.create("ben", "a long enough password")
    _, secret = accounts.create_token(other.therapist_id, "notes")
    as_ben = {"Authorization": f"Bearer {secret}"}
    for method in ("get", "put"):
        refused = client.request(
            method, "/api/history/sess-a/note", json={"text": "mine"}, headers=as_ben
        )
        assert refused.status_code == 404, (method, refused.text)
        assert "Private" not in refused.text
    assert client.get("/api/history/sess-a/note").json()["text"] == "Private words."


def test_the_summary_page_shows_the_note_and_its_versions(client: TestClient) -> None:
    _seed(client)
    empty = client.get("/reports/sessions/sess-a?lang=en").text
    assert "No note for this session." in empty and 'id="note-form"' in empty
    _put(client, "First words <b>bold</b>")
    _put(client, "Second words")
    page = client.get("/reports/sessions/sess-a?lang=fr").text
    assert "Note de séance" in page and "Second words" in page
    assert "Versions précédentes (1)" in page and "First words &lt;b&gt;bold&lt;/b&gt;" in page


def test_the_childs_export_holds_the_notes_the_criterion_and_the_overrides(
    client: TestClient,
) -> None:
    """Everything about a child: the session's note with its versions, each change of the
    mastery criterion and each override of a status."""
    seeded = _seed(client)
    _put(client, "Tired today.")
    _put(client, "Tired today; better after the break.")
    chosen = client.patch(f"/api/children/{seeded.child_id}", json={"mastery_criterion": "80%-5-2"})
    assert chosen.status_code == 200, chosen.text
    made = client.post(
        f"/api/children/{seeded.child_id}/programme/overrides",
        json={"gesture": "hands_on_head", "status": "mastered", "reason": "does it at school"},
    )
    assert made.status_code == 201, made.text
    document = client.get(f"/api/children/{seeded.child_id}/export.json").json()
    first = next(s for s in document["sessions"] if s["id"] == "sess-a")
    assert [n["text"] for n in first["notes"]] == [
        "Tired today.",
        "Tired today; better after the break.",
    ]
    assert [c["version"] for c in document["mastery_criteria"]] == ["80%-5-2"]
    (override,) = document["target_overrides"]
    assert (override["gesture"], override["status"], override["reason"]) == (
        "hands_on_head",
        "mastered",
        "does it at school",
    )
