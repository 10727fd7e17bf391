"""Reports over REST and the report pages, on the real app with rows written to its store."""

from __future__ import annotations

import csv
import io
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any

from fastapi.testclient import TestClient
from sqlalchemy import func, select

from server.config import Settings
from server.store.models import ClassifierModel, PoseSample, SessionRow, TrialRow
from tests.api.helpers import create_session, wait_state
from tests.conftest import open_client, services_of
from tests.reports.helpers import Seeded, seed

LABELS_FR = ["Mains en l'air", "Sur la tête", "Aux épaules", "Bras en avant", "Bras croisés"]


def _seed(client: TestClient) -> Seeded:
    store = services_of(client).store
    assert store is not None
    return seed(store.sessions)


def test_the_json_report_gives_the_figures(client: TestClient) -> None:
    seeded = _seed(client)
    report = client.get(f"/api/children/{seeded.child_id}/report").json()
    assert report["child"] == {"id": seeded.child_id, "code": "C-017", "display_name": "Léa"}
    # The interface's language (issue 21 point 7), not the child's French: a report is the
    # therapist's page.
    assert report["language"] == "en"
    a, b = report["sessions"]
    assert (a["session_id"], a["independent"], a["prompted"], a["mean_prompt_level"]) == (
        "sess-a",
        0.25,
        0.25,
        2.0,
    )
    assert b["median_latency_s"] == 1.2 and b["counts"]["no_response"] == 1
    poses = {p["pose_id"]: p for p in report["poses"]}
    assert poses["hands_on_head"]["label"] == "Hands on head"
    assert poses["hands_on_shoulders"]["success"] == 0.5
    french = client.get(f"/api/children/{seeded.child_id}/report?lang=fr").json()
    assert {p["label"] for p in french["poses"]} >= {"Mains en l'air", "Sur la tête"}


def test_unknown_ids_are_404(client: TestClient) -> None:
    _seed(client)
    for path in (
        "/api/children/999/report",
        "/api/children/999/charts/outcomes.svg",
        "/api/children/999/trials.csv",
        "/api/children/999/export.json",
        "/api/sessions/nope/trials.csv",
        "/reports/children/999",
        "/reports/sessions/nope",
    ):
        response = client.get(path)
        assert response.status_code == 404, path
        assert response.json()["detail"], path
    assert client.get("/api/children/1/charts/pie.svg").status_code == 404
    assert client.delete("/api/children/999?confirm=x").status_code == 404


def test_charts_are_svg_with_the_dates_and_the_legend(client: TestClient) -> None:
    seeded = _seed(client)
    response = client.get(f"/api/children/{seeded.child_id}/charts/outcomes.svg?lang=en")
    assert response.status_code == 200
    assert response.headers["content-type"].startswith("image/svg+xml")
    root = ET.fromstring(response.content)
    text = " ".join("".join(n.itertext()) for n in root.iter("{http://www.w3.org/2000/svg}text"))
    assert "2026-03-02" in text and "Independent" in text and "No response" in text
    png = client.get(f"/api/children/{seeded.child_id}/charts/poses.png")
    assert png.headers["content-type"] == "image/png" and png.content.startswith(b"\x89PNG")


def test_csv_sheets_per_child_and_per_session(client: TestClient) -> None:
    seeded = _seed(client)
    response = client.get(f"/api/children/{seeded.child_id}/trials.csv")
    assert response.status_code == 200
    assert response.headers["content-type"].startswith("text/csv")
    assert "C-017" in response.headers["content-disposition"]
    rows = list(csv.reader(io.StringIO(response.content.decode("utf-8-sig"))))
    assert rows[0][:5] == ["date", "session", "child_code", "rhyme", "trial"]
    assert len(rows) == 1 + 9
    assert [r[10] for r in rows[1:6]] == ["+", "P", "-", "NR", "S"]
    assert rows[2][7] == "Hands on head" and rows[2][9] == "gestural"  # the interface's
    one = client.get("/api/sessions/sess-b/trials.csv").content.decode("utf-8-sig")
    assert len(list(csv.reader(io.StringIO(one)))) == 1 + 4


def test_json_export_is_a_download_with_every_section(client: TestClient) -> None:
    seeded = _seed(client)
    response = client.get(f"/api/children/{seeded.child_id}/export.json")
    assert response.status_code == 200
    assert "attachment" in response.headers["content-disposition"]
    document = response.json()
    for section in ("format", "version", "exported_at", "child", "sessions"):
        assert section in document
    assert len(document["pose_samples"]) == 1 and len(document["classifier_models"]) == 1


def test_the_report_page_shows_the_child_charts_and_poses(client: TestClient) -> None:
    seeded = _seed(client)
    response = client.get(f"/reports/children/{seeded.child_id}?lang=fr")
    assert response.status_code == 200
    page = response.text
    assert "Léa" in page and "C-017" in page
    for label in LABELS_FR:
        assert label in page.replace("&#39;", "'")
    for name in ("outcomes", "poses", "progress"):
        assert f"/api/children/{seeded.child_id}/charts/{name}.svg" in page
    assert "/reports/sessions/sess-a" in page and "/reports/sessions/sess-b" in page
    assert f"/api/children/{seeded.child_id}/trials.csv" in page
    assert "Effacer cet enfant" in page
    assert "Erase this child" in client.get(f"/reports/children/{seeded.child_id}").text


def test_the_session_summary_is_a_printable_page(client: TestClient) -> None:
    _seed(client)
    response = client.get("/reports/sessions/sess-a?lang=en")
    assert response.status_code == 200
    page = response.text.replace("&#39;", "'")
    assert "Léa" in page and "C-017" in page and "Mains en l'air" in page  # the rhyme's title
    for label in ("Hands up", "Hands on head", "Hands on shoulders", "Arms forward"):
        assert label in page
    assert "2026-03-02" in page and "5 min 0 s" in page
    assert "gestural" in page and "Dr Martin" in page and "data-print" in page
    assert "@media print" in client.get("/static/report.css").text
    by_name = client.get("/reports/sessions/sess-name")  # played by name, no child record
    assert by_name.status_code == 200 and "Léa" in by_name.text and "C-017" not in by_name.text


def test_erasure_needs_the_code_then_leaves_nothing(client: TestClient) -> None:
    seeded = _seed(client)
    refused = client.delete(f"/api/children/{seeded.child_id}")
    assert refused.status_code == 409
    assert "confirm" in refused.json()["detail"]
    wrong = client.delete(f"/api/children/{seeded.child_id}?confirm=C-018")
    assert wrong.status_code == 409 and "does not match" in wrong.json()["detail"]
    assert client.get(f"/api/children/{seeded.child_id}/report").status_code == 200

    erased = client.delete(f"/api/children/{seeded.child_id}?confirm=C-017")
    assert erased.status_code == 204 and erased.content == b""
    store = services_of(client).store
    assert store is not None
    with store.sessions() as db:
        ids = set(db.scalars(select(SessionRow.id)))
        assert ids == {"sess-tom", "sess-name"}
        trials = db.scalar(
            select(func.count())
            .select_from(TrialRow)
            .where(TrialRow.session_id.in_(seeded.sessions))
        )
        assert trials == 0
        for model in (PoseSample, ClassifierModel):
            left = db.scalar(
                select(func.count()).select_from(model).where(model.child_id == seeded.child_id)
            )
            assert left == 0, model.__name__
    assert client.get(f"/api/children/{seeded.child_id}/report").status_code == 404
    # Nor in the files: the database and its write-ahead log hold no trace of the code.
    url = services_of(client).settings.store_url()
    if url.startswith("sqlite"):
        database = Path(url.split("///", 1)[1])
        for path in (database, database.with_name(database.name + "-wal")):
            if path.exists():
                assert b"C-017" not in path.read_bytes(), path
    assert client.get(f"/reports/children/{seeded.child_id}").status_code == 404
    assert client.get("/reports/sessions/sess-a").status_code == 404
    assert client.get(f"/api/children/{seeded.other_child_id}/report").status_code == 200


def test_erasure_waits_for_the_childs_live_session_to_end(client: TestClient) -> None:
    seeded = _seed(client)
    sid = create_session(client, child_id=seeded.child_id)["session_id"]
    busy = client.delete(f"/api/children/{seeded.child_id}?confirm=C-017")
    assert busy.status_code == 409 and sid in busy.json()["detail"]
    client.post(f"/api/sessions/{sid}/stop")
    assert client.delete(f"/api/children/{seeded.child_id}?confirm=C-017").status_code == 204
    listed = [s["session_id"] for s in client.get("/api/sessions").json()]
    assert sid not in listed, "the erased child's session is not kept in memory either"


def test_the_reports_follow_the_interface_language_setting(settings: Settings) -> None:
    with open_client(settings.model_copy(update={"interface_language": "fr"})) as client:
        seeded = _seed(client)
        report = client.get(f"/api/children/{seeded.child_id}/report").json()
        assert report["language"] == "fr"
        page = client.get(f"/reports/children/{seeded.child_id}").text
        assert "Effacer cet enfant" in page


def test_the_dashboards_score_the_report_and_the_sheet_count_the_same_trials(
    client: TestClient,
) -> None:
    """Issue 28, point 6: one count from the trial records, with a verdict changed on a
    trial the game has left behind."""
    child = client.post("/api/children", json={"display_name": "Mila"}).json()
    sid = create_session(client, child_name=None, child_id=child["id"])["session_id"]
    client.post(f"/api/sessions/{sid}/start")
    for line in (1, 2):
        client.post(f"/api/sessions/{sid}/skip")

        def moved_on(state: dict[str, Any], n: int = line) -> bool:
            return bool(state["line_index"] == n)

        wait_state(client, sid, moved_on)
    changed = client.post(
        f"/api/sessions/{sid}/override", json={"outcome": "prompted_correct", "trial": 0}
    )
    assert changed.status_code == 200, changed.text
    state = client.post(f"/api/sessions/{sid}/stop").json()
    assert state["score"] == {
        "counts": {
            "independent_correct": 0,
            "prompted_correct": 1,
            "incorrect": 0,
            "no_response": 0,
            "skipped": 1,
        },
        "scored": 1,
        "correct": 1,
    }
    [stored] = client.get(f"/api/children/{child['id']}/report").json()["sessions"]
    assert stored["counts"] == state["score"]["counts"]
    sheet = client.get(f"/api/sessions/{sid}/trials.csv").text.lstrip("\ufeff")
    outcomes = [row["outcome"] for row in csv.DictReader(io.StringIO(sheet))]
    assert sorted(outcomes) == ["prompted_correct", "skipped"]
