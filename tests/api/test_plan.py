"""The next session's plan over REST: proposed from the child's programme, posted back as
it is or edited, refused with a reason when it names a line the rhyme lacks."""

from __future__ import annotations

from datetime import timedelta
from typing import Any

from fastapi.testclient import TestClient

from server.store.models import SessionRow
from tests.conftest import services_of
from tests.reports.helpers import DAY_A, add_session

MASTERED_DAYS = 3  # the default criterion: 3 sessions in a row of 4 trials, 90 % independent


def _child(client: TestClient) -> int:
    made = client.post("/api/children", json={"display_name": "Amy"})
    assert made.status_code == 201, made.text
    return int(made.json()["id"])


def _seed_mastered_hands_up(client: TestClient, child_id: int) -> None:
    """Hands up mastered over three sessions; hands on head still being taught."""
    store = services_of(client).store
    assert store is not None
    with store.sessions() as db:
        for day in range(MASTERED_DAYS):
            up: tuple[str, int, str, float | None] = ("hands_up", 0, "independent_correct", 1.0)
            head: tuple[str, int, str, float | None] = ("hands_on_head", 2, "prompted_correct", 2.0)
            trials = [up] * 4 + [head] * 4
            add_session(db, f"s-{day}", child_id, DAY_A + timedelta(days=7 * day), trials)
        db.commit()


def test_a_child_new_to_everything_gets_each_gesture_as_a_baseline_in_turn(
    client: TestClient,
) -> None:
    child_id = _child(client)
    got = client.get(f"/api/children/{child_id}/plan", params={"rhyme_id": "mains-en-lair"})
    assert got.status_code == 200, got.text
    proposal = got.json()
    steps = proposal["plan"]["steps"]
    rhyme = client.get("/api/rhymes/mains-en-lair").json()
    gestures = [line["pose_id"] for line in rhyme["lines"]]
    # Each gesture four times (the criterion's trial minimum), never twice in a row.
    taught = [s for s in proposal["steps"] if s["purpose"] == "baseline"]
    assert [s["pose_id"] for s in taught] == gestures * 4
    assert steps[-1]["purpose"] == "last" and len(steps) == 4 * len(gestures) + 1
    assert proposal["plan"]["cap_s"] == 600.0 and proposal["plan"]["easy_line"] is None


def test_a_mastered_gesture_is_a_probe_and_the_easy_one_to_end_and_rest_on(
    client: TestClient,
) -> None:
    child_id = _child(client)
    _seed_mastered_hands_up(client, child_id)
    proposal = client.get(
        f"/api/children/{child_id}/plan", params={"rhyme_id": "mains-en-lair", "cap_s": 300}
    ).json()
    steps = proposal["steps"]
    probes = [s["pose_id"] for s in steps if s["purpose"] == "probe"]
    assert probes == ["hands_up"], "one probe, only for the mastered gesture"
    assert all(s["pose_id"] != "hands_up" for s in steps if s["purpose"] == "acquisition")
    acquisition = [s["pose_id"] for s in steps if s["purpose"] == "acquisition"]
    assert acquisition == ["hands_on_head"] * 4, "the target being taught, four times"
    baseline = [s for s in steps if s["purpose"] == "baseline"]
    assert len(baseline) == 4 * 6, "the six never played, four times each"
    assert len(probes) <= len(steps) / 4
    assert steps[-1] == {
        "line": 0,
        "purpose": "last",
        "pose_id": "hands_up",
        "words": "Mains en l'air",
    }
    assert proposal["plan"]["easy_line"] == 0 and proposal["plan"]["cap_s"] == 300
    # Hands on head's successes came at the gestural rung, three in a row: one rung less.
    assert proposal["start_points"] == {"hands_on_head": {"rung": 1, "delay_s": 0.0}}
    # The same gesture in another rhyme, in English, is the same target: still a probe.
    english = client.get(
        f"/api/children/{child_id}/plan", params={"rhyme_id": "head-shoulders"}
    ).json()
    assert [s["pose_id"] for s in english["steps"] if s["purpose"] == "probe"] == ["hands_up"]


def test_the_plan_is_posted_back_and_a_bad_one_refused_with_its_reason(
    client: TestClient,
) -> None:
    child_id = _child(client)
    plan: dict[str, Any] = client.get(
        f"/api/children/{child_id}/plan", params={"rhyme_id": "mains-en-lair"}
    ).json()["plan"]
    plan["steps"] = plan["steps"][:3] + plan["steps"][-1:]  # the therapist shortens it
    made = client.post(
        "/api/sessions", json={"child_id": child_id, "rhyme_id": "mains-en-lair", "plan": plan}
    )
    assert made.status_code == 201, made.text
    assert made.json()["line_count"] == 4, "the session plays the plan's four steps"
    client.post(f"/api/sessions/{made.json()['session_id']}/stop")
    plan["steps"][0]["line"] = 99
    refused = client.post(
        "/api/sessions", json={"child_id": child_id, "rhyme_id": "mains-en-lair", "plan": plan}
    )
    assert refused.status_code == 422 and "plan step 1 asks for line 100" in refused.text
    missing = client.get("/api/children/999/plan", params={"rhyme_id": "mains-en-lair"})
    assert missing.status_code == 404
    unknown = client.get(f"/api/children/{child_id}/plan", params={"rhyme_id": "nope"})
    assert unknown.status_code == 404 and "no rhyme" in unknown.text


def test_the_report_says_per_rhyme_whether_a_target_holds(client: TestClient) -> None:
    """Generalisation: the same gesture counted in each rhyme it was played in, French and
    English, on the child's report."""
    child_id = _child(client)
    _seed_mastered_hands_up(client, child_id)
    store = services_of(client).store
    assert store is not None
    with store.sessions() as db:
        up: tuple[str, int, str, float | None] = ("hands_up", 0, "independent_correct", 1.0)
        missed: tuple[str, int, str, float | None] = ("hands_up", 3, "no_response", None)
        add_session(db, "s-en", child_id, DAY_A + timedelta(days=30), [up, missed])
        row = db.get(SessionRow, "s-en")
        assert row is not None
        row.rhyme_id = "hands-up"  # the English version of the same gestures
        db.commit()
    report = client.get(f"/api/children/{child_id}/report").json()
    target = next(t for t in report["programme"]["targets"] if t["gesture"] == "hands_up")
    assert target["rhymes"] == [
        {"rhyme_id": "mains-en-lair", "scored": 12, "independent": 12},
        {"rhyme_id": "hands-up", "scored": 2, "independent": 1},
    ]
    page = client.get(f"/reports/children/{child_id}")
    assert "12 of 12 independent" in page.text and "1 of 2 independent" in page.text


def test_the_childs_session_length_caps_their_plans(client: TestClient) -> None:
    child_id = _child(client)
    plan_url = f"/api/children/{child_id}/plan"
    assert client.get(plan_url, params={"rhyme_id": "hands-up"}).json()["plan"]["cap_s"] == 600.0
    changed = client.patch(f"/api/children/{child_id}", json={"session_minutes": 5})
    assert changed.status_code == 200 and changed.json()["session_minutes"] == 5
    assert client.get(plan_url, params={"rhyme_id": "hands-up"}).json()["plan"]["cap_s"] == 300.0
    asked = client.get(plan_url, params={"rhyme_id": "hands-up", "cap_s": 120})
    assert asked.json()["plan"]["cap_s"] == 120.0, "a cap asked for wins over the child's"
    for bad in (0, 61, "5", 2.5):
        refused = client.patch(f"/api/children/{child_id}", json={"session_minutes": bad})
        assert refused.status_code == 422, (bad, refused.text)
    cleared = client.patch(f"/api/children/{child_id}", json={"session_minutes": None})
    assert cleared.json()["session_minutes"] is None
