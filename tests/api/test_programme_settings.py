"""The child's programme as the therapist runs it: the mastery criterion a setting of the
child, each change kept with its date and judging only the sessions after it; overrides of
a target's status with a reason, shown, withdrawn, lapsing once the trials speak again;
everything erased with the child."""

from __future__ import annotations

from datetime import datetime, timedelta
from typing import Any

from fastapi.testclient import TestClient

from server.store.erasure import erase_child, remaining
from tests.conftest import services_of
from tests.reports.helpers import add_session

Trials = list[tuple[str, int, str, float | None]]
# Four independent hands up and one prompted hands on head, a session.
GOOD: Trials = [
    *[("hands_up", 0, "independent_correct", 1.0) for _ in range(4)],
    ("hands_on_head", 2, "prompted_correct", 2.0),
]
# Hands on head at 80 % of 5: the looser preset's mastery, not the default's.
HEAD_80: Trials = [
    *[("hands_on_head", 0, "independent_correct", 1.0) for _ in range(4)],
    ("hands_on_head", 2, "prompted_correct", 2.0),
]


def _child(client: TestClient) -> int:
    made = client.post("/api/children", json={"display_name": "Noé"})
    assert made.status_code == 201, made.text
    return int(made.json()["id"])


def _play(client: TestClient, child_id: int, sessions: list[tuple[datetime, Trials]]) -> None:
    store = services_of(client).store
    assert store is not None
    with store.sessions.begin() as db:
        for start, trials in sessions:
            add_session(db, f"s-{child_id}-{start.isoformat()}", child_id, start, trials)


def _programme(client: TestClient, child_id: int) -> dict[str, Any]:
    answer = client.get(f"/api/children/{child_id}/programme")
    assert answer.status_code == 200, answer.text
    body: dict[str, Any] = answer.json()
    return body


def _targets(body: dict[str, Any]) -> dict[str, dict[str, Any]]:
    return {t["gesture"]: t for t in body["targets"]}


def test_a_new_criterion_is_kept_with_its_date_and_judges_only_later_sessions(
    client: TestClient,
) -> None:
    child_id = _child(client)
    weeks_ago = datetime.now().astimezone() - timedelta(weeks=6)
    _play(client, child_id, [(weeks_ago + timedelta(weeks=w), GOOD) for w in range(3)])
    me = client.get("/api/auth/me").json()["name"]

    assert client.get(f"/api/children/{child_id}").json()["mastery_criterion"] is None
    refused = client.patch(f"/api/children/{child_id}", json={"mastery_criterion": "always"})
    assert refused.status_code == 422 and "80%-5-2" in refused.text
    changed = client.patch(f"/api/children/{child_id}", json={"mastery_criterion": "80%-5-2"})
    assert changed.status_code == 200, changed.text
    assert changed.json()["mastery_criterion"] == "80%-5-2"
    # The same choice again is no change: the history keeps one.
    client.patch(f"/api/children/{child_id}", json={"mastery_criterion": "80%-5-2"})

    body = _programme(client, child_id)
    assert body["criterion"]["version"] == "80%-5-2"
    assert [(c["version"], c["by"]) for c in body["criteria"]] == [
        ("90%-4-3", None),
        ("80%-5-2", me),
    ]
    chosen_at = datetime.fromisoformat(body["criteria"][1]["since"])
    targets = _targets(body)
    # Mastered under the default before the change: still so, naming the default.
    assert (targets["hands_up"]["status"], targets["hands_up"]["criterion_version"]) == (
        "mastered",
        "90%-4-3",
    )
    # Not mastered yet: what is missing is said against the criterion in force now.
    assert targets["hands_on_head"]["why_not_yet"] == (
        "0 of 2 sessions; last session had 1 trial, 5 needed"
    )
    assert targets["hands_on_head"]["why"]["too_few"] is True

    _play(client, child_id, [(chosen_at + timedelta(days=d), HEAD_80) for d in (1, 8)])
    head = _targets(_programme(client, child_id))["hands_on_head"]
    assert (head["status"], head["criterion_version"], head["why_not_yet"]) == (
        "mastered",
        "80%-5-2",
        None,
    )
    assert head["since"].startswith((chosen_at + timedelta(days=8)).date().isoformat())
    # A what-if judges every session by one preset and changes nothing.
    what_if = client.get(f"/api/children/{child_id}/programme?criterion=90%25-4-3").json()
    assert _targets(what_if)["hands_on_head"]["status"] == "acquisition"
    assert client.get(f"/api/children/{child_id}").json()["mastery_criterion"] == "80%-5-2"


def test_an_override_is_shown_with_its_reason_until_withdrawn_or_the_trials_change_it(
    client: TestClient,
) -> None:
    child_id = _child(client)
    weeks_ago = datetime.now().astimezone() - timedelta(weeks=3)
    _play(client, child_id, [(weeks_ago + timedelta(weeks=w), GOOD) for w in range(2)])
    url = f"/api/children/{child_id}/programme/overrides"
    me = client.get("/api/auth/me").json()["name"]

    bad = [
        ({"gesture": "jump", "status": "mastered", "reason": "x"}, "not one of this child"),
        ({"gesture": "hands_up", "status": "done", "reason": "x"}, "status"),
        ({"gesture": "hands_up", "status": "mastered", "reason": "   "}, "reason"),
        ({"gesture": "hands_up", "status": "acquisition", "reason": "x"}, "nothing to override"),
    ]
    for sent, said in bad:
        refused = client.post(url, json=sent)
        assert refused.status_code == 422 and said in refused.text, refused.text

    reason = "Does it at home and at school, every time"
    made = client.post(
        url, json={"gesture": "hands_on_head", "status": "mastered", "reason": reason}
    )
    assert made.status_code == 201, made.text
    head_override = made.json()
    assert (head_override["made_by"], head_override["state"]) == (me, "in_force")
    up = client.post(url, json={"gesture": "hands_up", "status": "baseline", "reason": "new rhyme"})
    assert up.status_code == 201

    head = _targets(_programme(client, child_id))["hands_on_head"]
    assert (head["status"], head["shown_status"]) == ("acquisition", "mastered")
    assert head["override"]["reason"] == reason

    # A session after the overrides: hands on head stays in acquisition from its trials (the
    # override holds), hands up is mastered on its third good session (its override lapses).
    _play(client, child_id, [(datetime.now().astimezone() + timedelta(minutes=1), GOOD)])
    body = _programme(client, child_id)
    targets = _targets(body)
    assert targets["hands_on_head"]["shown_status"] == "mastered"
    assert (targets["hands_up"]["status"], targets["hands_up"]["shown_status"]) == (
        "mastered",
        "mastered",
    )
    assert targets["hands_up"]["override"] is None
    assert [o["state"] for o in body["overrides"]] == ["in_force", "lapsed"]

    withdrawn = client.delete(f"{url}/{head_override['id']}")
    assert withdrawn.status_code == 200 and withdrawn.json()["withdrawn_by"] == me
    assert client.delete(f"{url}/{head_override['id']}").status_code == 409
    assert client.delete(f"{url}/999").status_code == 404
    body = _programme(client, child_id)
    assert _targets(body)["hands_on_head"]["shown_status"] == "acquisition"
    assert [o["state"] for o in body["overrides"]] == ["withdrawn", "lapsed"]


def test_only_an_account_that_sees_the_child_may_override(
    client: TestClient, anonymous: TestClient
) -> None:
    child_id = _child(client)
    _play(client, child_id, [(datetime.now().astimezone(), GOOD)])
    url = f"/api/children/{child_id}/programme/overrides"
    body = {"gesture": "hands_up", "status": "mastered", "reason": "seen at school"}
    assert anonymous.post(url, json=body).status_code == 401
    accounts = services_of(client).accounts
    assert accounts is not None
    ben = accounts.create("ben", "a long enough password")
    token = accounts.create_token(ben.therapist_id, "tests")[1]
    refused = client.post(url, json=body, headers={"Authorization": f"Bearer {token}"})
    assert refused.status_code == 404, "ben does not see the child, so it does not exist for him"


def test_erasing_the_child_erases_their_criteria_and_overrides(client: TestClient) -> None:
    child_id = _child(client)
    _play(client, child_id, [(datetime.now().astimezone(), GOOD)])
    client.patch(f"/api/children/{child_id}", json={"mastery_criterion": "80%-5-2"})
    client.post(
        f"/api/children/{child_id}/programme/overrides",
        json={"gesture": "hands_up", "status": "mastered", "reason": "seen at school"},
    )
    store = services_of(client).store
    assert store is not None
    erased = erase_child(store.sessions, child_id)
    assert (erased.mastery_criteria, erased.target_overrides) == (1, 1)
    with store.sessions() as db:
        assert set(remaining(db, child_id).values()) == {0}
