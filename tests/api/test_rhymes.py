"""Rhymes and poses over REST, including a library with a broken rhyme."""

from __future__ import annotations

import shutil
from collections.abc import Iterator
from pathlib import Path

import pytest
from fastapi.testclient import TestClient

from server.paths import RHYMES_DIR
from tests.conftest import fast_settings, open_client, services_of
from tests.reports.helpers import DAY_A, add_session


def test_the_shipped_rhymes_are_listed(client: TestClient) -> None:
    rhymes = {r["id"]: r for r in client.get("/api/rhymes").json()}
    assert rhymes["mains-en-lair"]["language"] == "fr"
    assert rhymes["mains-en-lair"]["line_count"] == 8
    # What the set-up form can show of a rhyme: its gestures, once each, and its movements.
    assert rhymes["mains-en-lair"]["gestures"][:2] == ["hands_up", "hands_on_head"]
    assert len(rhymes["mains-en-lair"]["gestures"]) == 8
    assert rhymes["mains-en-lair"]["movement_count"] == 1  # the rolling hands
    assert rhymes["hands-up"]["language"] == "en"
    assert client.get("/api/rhymes/errors").json() == []
    # Every rhyme's level (1 to 3, from its lines' gestures) and where its text comes from.
    assert rhymes["mains-en-lair"]["level"] == 2
    assert "own text" in rhymes["mains-en-lair"]["source"]
    assert all(r["level"] in (1, 2, 3) and r["source"] for r in rhymes.values())
    assert len(rhymes) >= 8


def test_one_rhyme_has_its_lines_and_pictures(client: TestClient) -> None:
    rhyme = client.get("/api/rhymes/mains-en-lair").json()
    assert rhyme["title"] == "Mains en l'air"
    assert rhyme["level"] == 2 and rhyme["source"]
    assert [line["pose_id"] for line in rhyme["lines"]][:2] == ["hands_up", "hands_on_head"]
    assert "{name}" in rhyme["intro"]
    assert client.get("/api/rhymes/nope").status_code == 404


def test_the_pose_library_has_its_poses_and_movements(client: TestClient) -> None:
    poses = {p["id"]: p for p in client.get("/api/poses").json()}
    kinds = [p["kind"] for p in poses.values()]
    assert (kinds.count("static"), kinds.count("movement")) == (7, 13)
    assert poses["rolling_hands"]["kind"] == "movement"
    assert poses["jump"]["labels"] == {"fr": "Saute", "en": "Jump"}
    assert poses["hands_up"]["labels"]["en"] == "Hands up"
    assert poses["hands_up"]["gesture"]["keyframes"][0]["angles"]["LShoulderPitch"] < 0


def test_the_fix_phrase_table_is_served_in_both_languages(client: TestClient) -> None:
    fixes = client.get("/api/poses/fixes").json()
    assert fixes["left_arm_higher"] == {
        "fr": "Lève le bras gauche plus haut !",
        "en": "Raise your left arm higher!",
    }
    assert all(set(phrases) >= {"fr", "en"} for phrases in fixes.values())


def test_every_line_picture_is_served(client: TestClient) -> None:
    for rhyme in client.get("/api/rhymes").json():
        for line in client.get(f"/api/rhymes/{rhyme['id']}").json()["lines"]:
            response = client.get(line["picture_url"])
            assert response.status_code == 200, line["picture_url"]


@pytest.fixture
def broken_client(tmp_path: Path) -> Iterator[TestClient]:
    rhymes = tmp_path / "rhymes"
    shutil.copytree(RHYMES_DIR, rhymes)
    yaml = rhymes / "hands-up" / "rhyme.yaml"
    yaml.write_text(yaml.read_text(encoding="utf-8").replace("pose: hands_up", "pose: jazz_hands"))
    with open_client(fast_settings(tmp_path, rhymes_dir=rhymes)) as client:
        yield client


def test_a_broken_rhyme_is_refused_alone_and_says_why(broken_client: TestClient) -> None:
    listed = [r["id"] for r in broken_client.get("/api/rhymes").json()]
    assert "hands-up" not in listed and "mains-en-lair" in listed
    errors = broken_client.get("/api/rhymes/errors").json()
    assert errors and all(e["rhyme_id"] == "hands-up" for e in errors)
    assert any("jazz_hands" in e["message"] for e in errors)
    assert all(e["file"].endswith("rhyme.yaml") for e in errors)
    missing = broken_client.get("/api/rhymes/hands-up")
    assert missing.status_code == 404 and "refused" in missing.json()["detail"]
    create = broken_client.post("/api/sessions", json={"child_name": "Sam", "rhyme_id": "hands-up"})
    assert create.status_code == 422 and "refused" in create.json()["detail"]
    assert broken_client.get("/api/health").json()["refused_rhymes"] == 1


def test_the_rhymes_say_what_a_child_has_met_and_whether_they_speak_its_language(
    client: TestClient,
) -> None:
    made = client.post("/api/children", json={"display_name": "Amy", "preferred_language": "en"})
    child_id = made.json()["id"]
    fresh = {r["id"]: r for r in client.get(f"/api/rhymes?child_id={child_id}").json()}
    assert fresh["pat-a-cake"]["for_child"] == {
        "child_id": child_id,
        "language": "en",
        "language_matches": True,
        "met_gestures": [],
        "new_gestures": fresh["pat-a-cake"]["gestures"],
    }
    assert fresh["mains-en-lair"]["for_child"]["language_matches"] is False
    # Scored on hands up and hands on head (a skipped line meets nothing).
    store = services_of(client).store
    assert store is not None
    with store.sessions() as db:
        add_session(
            db,
            "s-met",
            child_id,
            DAY_A,
            [
                ("hands_up", 0, "independent_correct", 1.0),
                ("hands_on_head", 2, "no_response", None),
                ("arms_crossed", 0, "skipped", None),
            ],
        )
        db.commit()
    rhymes = {r["id"]: r for r in client.get(f"/api/rhymes?child_id={child_id}").json()}
    fit = rhymes["mains-en-lair"]["for_child"]
    assert fit["met_gestures"] == ["hands_up", "hands_on_head"]
    assert "arms_crossed" in fit["new_gestures"] and "hands_up" not in fit["new_gestures"]
    assert rhymes["head-shoulders"]["for_child"]["met_gestures"] == ["hands_on_head", "hands_up"]
    # Without a child nothing is said of one; an unknown child is a 404 saying so.
    assert all(r["for_child"] is None for r in client.get("/api/rhymes").json())
    missing = client.get("/api/rhymes?child_id=999")
    assert missing.status_code == 404 and "no child 999" in missing.json()["detail"]
    assert client.get("/api/rhymes?child_id=0").status_code == 422


def test_each_rhyme_says_how_long_the_robot_takes_to_sing_it(client: TestClient) -> None:
    poses = {p["id"]: p for p in client.get("/api/poses").json()}
    for summary in client.get("/api/rhymes").json():
        lines = client.get(f"/api/rhymes/{summary['id']}").json()["lines"]
        # Every line's gesture is shown whole, and no line is sped up: never shorter.
        written = sum(poses[line["pose_id"]]["gesture"]["keyframes"][-1]["t"] for line in lines)
        assert written <= summary["shown_s"] + 0.1, summary["id"]
        assert summary["shown_s"] < written + 3.0 * len(lines), "about a line's words more"
