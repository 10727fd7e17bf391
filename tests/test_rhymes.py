"""Rhymes, the pose library, `comptine rhymes validate` and the pictograms."""

from __future__ import annotations

import argparse
import importlib.util
import json
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from server.commands.rhymes import validate
from server.library.loading import load_library
from server.library.rhymes import Recognisable
from server.paths import REPO_ROOT, RHYMES_DIR, WEB_DIR
from server.robot.kinematics import arm_points
from server.safety.envelope import JOINT_LIMITS
from server.vision.recognition.classifier import load_classifier
from server.vision.recognition.recogniser import Recogniser

PICTOGRAMS = WEB_DIR / "static" / "pictograms"
MAINS_EN_LAIR = [
    ("Mains en l'air", "hands_up"),
    ("Sur la tête", "hands_on_head"),
    ("Aux épaules", "hands_on_shoulders"),
    ("Et en avant", "arms_forward"),
    ("Bras croisés", "arms_crossed"),
    ("Sur les côtés", "hands_on_hips"),
    ("Moulinet", "rolling_hands"),
    ("Et on se tait", "finger_on_lips"),
]


@pytest.fixture
def rhymes_copy(tmp_path: Path) -> Path:
    """A writable copy of the shipped rhymes folder."""
    return Path(shutil.copytree(RHYMES_DIR, tmp_path / "rhymes"))


def run_validate(path: Path, capsys: pytest.CaptureFixture[str]) -> tuple[int, list[str]]:
    code = validate(argparse.Namespace(path=path))
    return code, capsys.readouterr().out.splitlines()


def test_the_shipped_rhymes_load_without_errors() -> None:
    library = load_library(RHYMES_DIR)
    assert library.errors == []
    assert {"mains-en-lair", "hands-up"} <= set(library.rhymes)
    assert all(rhyme.source for rhyme in library.rhymes.values())
    french = library.rhyme("mains-en-lair")
    assert french.language == "fr"
    assert [(line.words, line.pose) for line in french.lines] == MAINS_EN_LAIR
    english = library.rhyme("hands-up")
    assert english.language == "en" and english.title == "Hands up high"
    assert [line.pose for line in english.lines] == [pose for _, pose in MAINS_EN_LAIR]
    assert library.poses["rolling_hands"].kind == "movement"
    assert all(pose.labels["fr"] and pose.labels["en"] for pose in library.poses.values())


def test_every_shipped_gesture_stays_within_peppers_limits() -> None:
    for pose in load_library(RHYMES_DIR).poses.values():
        for keyframe in pose.gesture.keyframes:
            for joint, angle in keyframe.angles.items():
                low, high = JOINT_LIMITS[joint]
                assert low <= angle <= high, (pose.id, joint)


def test_hands_up_raises_the_hands_above_the_head() -> None:
    pose = load_library(RHYMES_DIR).poses["hands_up"]
    angles = pose.gesture.keyframes[-1].angles
    for side in ("L", "R"):
        _, _, hand = arm_points(angles, side)
        assert hand[2] > 0.3


def test_lines_without_audio_are_spoken_and_use_the_pose_pictogram() -> None:
    library = load_library(RHYMES_DIR)
    rhyme = library.rhyme("mains-en-lair")
    line = rhyme.lines[0]
    assert library.audio_for(rhyme, line) is None
    assert library.picture_url(rhyme, line) == "/static/pictograms/hands_up.svg"
    assert library.gesture_for(line) is library.poses["hands_up"].gesture


def test_validate_accepts_the_shipped_rhymes(capsys: pytest.CaptureFixture[str]) -> None:
    code, out = run_validate(RHYMES_DIR, capsys)
    assert code == 0
    count = len(load_library(RHYMES_DIR).rhymes)
    assert out[-1].startswith(f"{count} rhyme(s) valid, 0 error(s)")


def test_validate_names_the_file_line_and_field_of_each_error(
    rhymes_copy: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(rhymes_copy.parent)
    path = rhymes_copy / "mains-en-lair" / "rhyme.yaml"
    text = path.read_text(encoding="utf-8")
    text = text.replace("pose: arms_forward", "pose: hans_up")
    text = text.replace(
        "    pose: arms_crossed", "    pose: arms_crossed\n    picture: missing.png"
    )
    path.write_text(text, encoding="utf-8")
    code, out = run_validate(Path("rhymes"), capsys)
    assert code == 1
    assert any(
        o.startswith(
            "rhymes/mains-en-lair/rhyme.yaml: lines[3].pose: unknown pose 'hans_up': "
            "no gesture of that id in poses.yaml (did you mean 'hands_up'?)"
        )
        for o in out
    ), out
    assert any(
        "lines[4].picture: no file 'missing.png' in mains-en-lair/ (the line's picture is "
        "missing)" in o
        for o in out
    ), out
    assert all("(yaml line " in o for o in out[:-1])
    # The broken rhyme is refused alone: the others still load.
    library = load_library(rhymes_copy)
    assert "mains-en-lair" not in library.rhymes and "hands-up" in library.rhymes


def test_structural_errors_are_reported_with_their_field(
    rhymes_copy: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bad = rhymes_copy / "bad"
    bad.mkdir()
    (bad / "rhyme.yaml").write_text(
        "title: Bad\nlanguage: French\nsource: ' '\nlines:\n"
        "  - words: ''\n    pose: hands_up\n    audio: {start: 2, end: 1}\n"
        "  - pose: hands_up\n    colour: red\n",
        encoding="utf-8",
    )
    code, out = run_validate(bad, capsys)
    text = "\n".join(out)
    assert code == 1
    assert "language: language must be a two-letter code" in text
    assert "source: the rhyme's source is missing or empty" in text
    assert "lines[0].words:" in text
    assert "lines[0].audio: audio end must come after its start" in text
    assert "lines[0].audio: a start/end needs the rhyme's `song` file" in text
    assert "lines[1].words: Field required" in text
    assert "lines[1].colour: Extra inputs are not permitted" in text


def test_a_gesture_beyond_the_joint_limits_or_too_fast_is_refused(
    rhymes_copy: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    poses = rhymes_copy / "poses.yaml"
    text = poses.read_text(encoding="utf-8")
    text = text.replace(
        "{t: 1.6, angles: {LShoulderPitch: -1.5,", "{t: 1.6, angles: {LShoulderPitch: -2.5,"
    )
    text = text.replace(
        "{t: 1.2, angles: {LShoulderPitch: 1.56,", "{t: 0.1, angles: {LShoulderPitch: 1.56,"
    )
    poses.write_text(text, encoding="utf-8")
    code, out = run_validate(rhymes_copy, capsys)
    text = "\n".join(out)
    assert code == 1
    assert "poses.hands_up.gesture: keyframes[0]: LShoulderPitch = -2.5 is outside" in text
    assert "poses.hands_on_hips.gesture: keyframes[0]:" in text and "speed cap" in text
    # Rhymes using a refused pose are refused too, and say why.
    assert "lines[0].pose: pose 'hands_up' is refused (see poses.yaml)" in text


def test_a_rhyme_file_that_is_not_yaml_is_refused_alone(rhymes_copy: Path) -> None:
    (rhymes_copy / "hands-up" / "rhyme.yaml").write_text("title: [unclosed\n", encoding="utf-8")
    library = load_library(rhymes_copy)
    assert "hands-up" not in library.rhymes and "mains-en-lair" in library.rhymes
    assert any("cannot read the rhyme" in str(e) for e in library.errors)


def test_audio_spans_of_one_song_file(rhymes_copy: Path) -> None:
    folder = rhymes_copy / "hands-up"
    (folder / "song.ogg").write_bytes(b"OggS")
    path = folder / "rhyme.yaml"
    text = path.read_text(encoding="utf-8").replace(
        "title: Hands up high", "title: Hands up high\nsong: song.ogg"
    )
    text = text.replace(
        "  - words: Hands up high\n    pose: hands_up",
        "  - words: Hands up high\n    pose: hands_up\n    audio: {start: 0.5, end: 3.0}",
    )
    path.write_text(text, encoding="utf-8")
    library = load_library(rhymes_copy)
    assert library.errors == []
    rhyme = library.rhyme("hands-up")
    assert library.audio_for(rhyme, rhyme.lines[0]) == (folder / "song.ogg", 0.5, 3.0)
    assert library.audio_for(rhyme, rhyme.lines[1]) is None


def _make_pictograms_module() -> object:
    spec = importlib.util.spec_from_file_location(
        "make_pictograms", REPO_ROOT / "scripts" / "make_pictograms.py"
    )
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_every_pose_has_a_valid_svg_pictogram_and_there_is_a_reward() -> None:
    library = load_library(RHYMES_DIR)
    for name in [*library.poses, "reward"]:
        path = PICTOGRAMS / f"{name}.svg"
        assert path.is_file(), f"missing {path}: run scripts/make_pictograms.py"
        root = ET.parse(path).getroot()
        assert root.tag == "{http://www.w3.org/2000/svg}svg"
        assert root.get("viewBox") == "0 0 400 400"


def test_the_committed_pictograms_are_up_to_date(tmp_path: Path) -> None:
    module = _make_pictograms_module()
    written = module.write_all(RHYMES_DIR, tmp_path)  # type: ignore[attr-defined]
    for path in written:
        committed = PICTOGRAMS / path.name
        assert committed.read_text(encoding="utf-8") == path.read_text(encoding="utf-8"), (
            f"{committed.name} is stale: run scripts/make_pictograms.py"
        )


STAR = """  star_jump:
    labels: {fr: "Étoile", en: "Star jump"}
    definition: "Arms and legs spread wide like a star, the hands above the shoulders."
    kind: static
    generator: star_jump
    near_body: true
    gesture:
      keyframes:
        - {t: 1.6, angles: {LShoulderRoll: 0.8, RShoulderRoll: -0.8}}
"""


def test_a_rhyme_asking_for_a_pose_the_classifier_lacks_is_refused_at_load(
    rhymes_copy: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    poses = rhymes_copy / "poses.yaml"
    poses.write_text(poses.read_text(encoding="utf-8") + STAR, encoding="utf-8")
    rhyme = rhymes_copy / "hands-up" / "rhyme.yaml"
    text = rhyme.read_text(encoding="utf-8")
    rhyme.write_text(text.replace("pose: arms_crossed", "pose: star_jump"), encoding="utf-8")
    shipped = load_classifier("mains-en-lair")
    library = load_library(rhymes_copy, Recognisable(Recogniser(shipped).pose_ids, "mains-en-lair"))
    assert "hands-up" not in library.rhymes and "mains-en-lair" in library.rhymes
    (error,) = library.errors
    assert error.loc == "lines[4].pose" and error.yaml_line is not None
    assert error.message.startswith(
        "rhyme 'hands-up' line 5 ('Cross your arms') asks for pose 'star_jump', which the "
        "classifier 'mains-en-lair' cannot recognise"
    ), error.message
    assert "python scripts/build_classifier.py" in error.message
    # Without a recogniser to check against, the pose library alone accepts it.
    assert {"mains-en-lair", "hands-up"} <= set(load_library(rhymes_copy).rhymes)
    code, out = run_validate(rhymes_copy, capsys)
    assert code == 1 and any("cannot recognise" in line for line in out), out


def test_a_pose_without_a_definition_is_refused(rhymes_copy: Path) -> None:
    poses = rhymes_copy / "poses.yaml"
    text = poses.read_text(encoding="utf-8")
    start = text.index("    definition:", text.index("  hands_on_head:"))
    end = text.index("\n", start) + 1
    poses.write_text(text[:start] + text[end:], encoding="utf-8")
    library = load_library(rhymes_copy)
    assert "hands_on_head" not in library.poses
    assert any(
        e.loc == "poses.hands_on_head.definition" and "Field required" in e.message
        for e in library.errors
    ), library.errors


def test_each_static_pose_has_a_target_and_every_fix_has_a_sentence_in_both_languages() -> None:
    library = load_library(RHYMES_DIR)
    for pose in library.poses.values():
        if pose.kind == "static":
            assert pose.target is not None and pose.target.hz is None, pose.id
        assert pose.fix_keys, f"{pose.id}: no coaching"
        for key in pose.fix_keys:
            assert set(library.fixes[key]) >= {"fr", "en"}, (pose.id, key)
    assert library.fix_phrase("left_arm_higher", "fr") == "Lève le bras gauche plus haut !"
    assert library.fix_phrase("left_arm_higher", "en") == "Raise your left arm higher!"
    assert library.fix_phrase("left_arm_higher", "de") == "Raise your left arm higher!"


def test_a_fix_without_its_english_sentence_is_a_load_error_naming_file_and_key(
    rhymes_copy: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    poses = rhymes_copy / "poses.yaml"
    text = poses.read_text(encoding="utf-8")
    broken = text.replace(', en: "Raise your left arm higher!"', "")
    assert broken != text
    poses.write_text(broken, encoding="utf-8")
    library = load_library(rhymes_copy)
    (error,) = library.errors
    assert error.loc == "fixes.left_arm_higher" and error.message == "needs en"
    assert error.yaml_line is not None and error.path == poses
    code, out = run_validate(poses, capsys)
    assert code == 1
    assert any(
        line.endswith(f"fixes.left_arm_higher: needs en (yaml line {error.yaml_line})")
        for line in out
    ), out


def test_a_target_that_does_not_fit_its_pose_is_refused_with_its_field(rhymes_copy: Path) -> None:
    poses = rhymes_copy / "poses.yaml"
    text = poses.read_text(encoding="utf-8")
    text = text.replace(
        "target: {arms: {shoulder: [130, 180], elbow: [0, 35]}}",
        "target: {arms: {shoulder: [180, 130], elbow: [0, 35]}}",
    )
    text = text.replace("target: {hz: [0.7, 2.5]}", "target: {arms: {elbow: [0, 30]}}")
    poses.write_text(text, encoding="utf-8")
    library = load_library(rhymes_copy)
    assert "hands_up" not in library.poses and "rolling_hands" not in library.poses
    messages = {e.loc: e.message for e in library.errors}
    assert messages["poses.hands_up.target.arms.shoulder"] == (
        "an angle range must be [low, high] with 0 <= low <= high <= 180"
    ), messages
    assert messages["poses.rolling_hands"] == (
        "target: a movement's target is its speed, hz: [low, high]"
    ), messages


def test_rhymes_list_gives_every_rhyme_its_lines_gestures_and_their_kind() -> None:
    """`comptine rhymes list --json`, as a tool outside the project reads it."""
    ran = subprocess.run(
        [sys.executable, "-m", "server", "rhymes", "list", "--json"],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
        cwd=REPO_ROOT,
    )
    assert ran.returncode == 0, ran.stderr
    listed = json.loads(ran.stdout)
    library = load_library(RHYMES_DIR)
    assert [r["id"] for r in listed] == list(library.rhymes)
    french = next(r for r in listed if r["id"] == "mains-en-lair")
    assert (french["title"], french["language"]) == ("Mains en l'air", "fr")
    assert french["level"] == 2 and "own text" in french["source"]
    assert french["lines"][0] == {"words": "Mains en l'air", "pose": "hands_up", "kind": "static"}
    kinds = {line["pose"]: line["kind"] for r in listed for line in r["lines"]}
    assert kinds["rolling_hands"] == "movement" and kinds["hands_on_head"] == "static"
    assert all(len(r["lines"]) == len(library.rhyme(r["id"]).lines) for r in listed)
