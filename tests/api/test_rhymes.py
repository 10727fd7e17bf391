"""Rhymes and poses over REST, including a library with a broken rhyme."""

from __future__ import annotations

import shutil
from collections.abc import Iterator
from pathlib import Path

import pytest
from fastapi.testclient import TestClient

from server.paths import RHYMES_DIR
from tests.conftest import fast_settings, open_client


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
