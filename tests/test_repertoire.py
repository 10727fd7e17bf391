"""The repertoire: the shipped rhymes together (languages, gestures, sources, levels), the
`source` field refused when missing, and `comptine rhymes list --json` as tools read it."""

from __future__ import annotations

import argparse
import json
import shutil
from collections import Counter
from pathlib import Path

import pytest

from server.commands.rhymes import list_rhymes, validate
from server.library.loading import WHOLE_BODY_MOVEMENTS, RhymeLibrary, load_library
from server.library.rhymes import Recognisable
from server.paths import RHYMES_DIR
from server.vision.recognition.classifier import load_classifier
from server.vision.recognition.moves import MOVEMENT_CLASSES
from server.vision.recognition.recogniser import Recogniser

# The project's own texts; every other rhyme is a traditional one in the public domain.
OWN_TEXTS = {"mains-en-lair", "hands-up"}


@pytest.fixture(scope="module")
def library() -> RhymeLibrary:
    return load_library(RHYMES_DIR)


@pytest.fixture
def rhymes_copy(tmp_path: Path) -> Path:
    """A writable copy of the shipped rhymes folder."""
    return Path(shutil.copytree(RHYMES_DIR, tmp_path / "rhymes"))


def run_validate(path: Path, capsys: pytest.CaptureFixture[str]) -> tuple[int, list[str]]:
    code = validate(argparse.Namespace(path=path))
    return code, capsys.readouterr().out.splitlines()


def write_rhyme(rhymes: Path, rhyme_id: str, body: str) -> Path:
    folder = rhymes / rhyme_id
    folder.mkdir()
    path = folder / "rhyme.yaml"
    path.write_text(body, encoding="utf-8")
    return path


def test_the_library_loads_without_errors_even_against_the_shipped_recogniser(
    library: RhymeLibrary,
) -> None:
    assert library.errors == []
    known = Recogniser(load_classifier("mains-en-lair")).pose_ids
    checked = load_library(RHYMES_DIR, Recognisable(known, "mains-en-lair"))
    assert checked.errors == [] and set(checked.rhymes) == set(library.rhymes)


def test_at_least_eight_rhymes_and_three_in_each_language(library: RhymeLibrary) -> None:
    assert len(library.rhymes) >= 8
    languages = Counter(rhyme.language for rhyme in library.rhymes.values())
    assert languages["fr"] >= 3 and languages["en"] >= 3, languages


def test_every_movement_and_every_static_pose_is_asked_for_by_some_line(
    library: RhymeLibrary,
) -> None:
    used = {line.pose for rhyme in library.rhymes.values() for line in rhyme.lines}
    movements = {pid for pid, pose in library.poses.items() if pose.kind == "movement"}
    statics = {pid for pid, pose in library.poses.items() if pose.kind == "static"}
    assert len(movements) >= 13 and len(statics) >= 7
    assert movements - used == set()
    assert statics - used == set()
    # The new rhymes alone use every movement (the two first ones only roll the hands).
    new = {
        line.pose
        for rid, rhyme in library.rhymes.items()
        if rid not in OWN_TEXTS
        for line in rhyme.lines
    }
    assert movements - {"rolling_hands"} <= new


def test_every_rhyme_names_its_source(library: RhymeLibrary) -> None:
    for rid, rhyme in library.rhymes.items():
        assert rhyme.source.strip(), rid
        if rid in OWN_TEXTS:
            assert "own text" in rhyme.source, rid
        else:
            assert "public domain" in rhyme.source, rid
            assert "Traditional" in rhyme.source, rid
            assert "Adapted for the game" in rhyme.source, rid


def test_lines_are_short_spoken_and_shown_by_their_pictogram(library: RhymeLibrary) -> None:
    for rid, rhyme in library.rhymes.items():
        if rid in OWN_TEXTS:
            continue
        assert rhyme.intro and "{name}" in rhyme.intro, rid
        assert rhyme.outro and "{name}" in rhyme.outro, rid
        for line in rhyme.lines:
            assert 1 <= len(line.words.split()) <= 8, (rid, line.words)
            assert library.audio_for(rhyme, line) is None, (rid, line.words)
            assert library.picture_url(rhyme, line) == library.poses[line.pose].line_picture


def test_a_rhyme_without_a_source_is_refused_naming_the_file_and_the_field(
    rhymes_copy: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(rhymes_copy.parent)
    path = rhymes_copy / "pat-a-cake" / "rhyme.yaml"
    text = path.read_text(encoding="utf-8")
    start = text.index("source:")
    end = text.index("intro:")
    path.write_text(text[:start] + text[end:], encoding="utf-8")
    write_rhyme(
        rhymes_copy,
        "empty-source",
        "title: Empty\nlanguage: en\nsource: ''\nlines:\n  - words: Up\n    pose: hands_up\n",
    )
    code, out = run_validate(Path("rhymes"), capsys)
    assert code == 1
    for rid in ("pat-a-cake", "empty-source"):
        assert any(
            o.startswith(f"rhymes/{rid}/rhyme.yaml: source: the rhyme's source is missing or empty")
            for o in out
        ), (rid, out)
    library = load_library(rhymes_copy)
    assert "pat-a-cake" not in library.rhymes and "empty-source" not in library.rhymes
    assert "jack-be-nimble" in library.rhymes  # refused alone
    (error,) = [e for e in library.errors if e.path == path]
    assert error.loc == "source" and error.yaml_line is not None


def test_a_line_naming_an_unknown_pose_is_refused_naming_the_file_and_the_field(
    rhymes_copy: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(rhymes_copy.parent)
    path = rhymes_copy / "frere-jacques" / "rhyme.yaml"
    text = path.read_text(encoding="utf-8")
    broken = text.replace("pose: knock", "pose: knok").replace(
        "    pose: clap", "    pose: clap\n    picture: bell.png"
    )
    assert broken != text
    path.write_text(broken, encoding="utf-8")
    code, out = run_validate(path, capsys)
    assert code == 1
    assert any(
        o.startswith(
            "rhymes/frere-jacques/rhyme.yaml: lines[3].pose: unknown pose 'knok': no gesture "
            "of that id in poses.yaml (did you mean 'knock'?)"
        )
        for o in out
    ), out
    assert any(
        o.startswith(
            "rhymes/frere-jacques/rhyme.yaml: lines[4].picture: no file 'bell.png' in "
            "frere-jacques/ (the line's picture is missing)"
        )
        for o in out
    ), out
    assert out[-1] == "0 rhyme(s) valid, 2 error(s) in 1 file(s)"


def _level_of(rhymes: Path, poses: list[str]) -> int:
    lines = "".join(f"  - words: Now\n    pose: {pose}\n" for pose in poses)
    write_rhyme(rhymes, "levels", f"title: L\nlanguage: en\nsource: test\nlines:\n{lines}")
    library = load_library(rhymes)
    level = library.level(library.rhyme("levels"))
    shutil.rmtree(rhymes / "levels")
    return level


def test_the_level_follows_the_movements_of_the_lines(rhymes_copy: Path) -> None:
    assert _level_of(rhymes_copy, ["hands_up", "hands_on_head", "arms_crossed"]) == 1
    assert _level_of(rhymes_copy, ["hands_up", "clap", "arms_crossed", "wave"]) == 2
    assert _level_of(rhymes_copy, ["hands_up", "clap", "wave"]) == 3  # mostly movements
    assert _level_of(rhymes_copy, ["hands_up", "hands_on_head", "bow"]) == 3  # whole body


def test_the_whole_body_movements_are_the_body_recognisers(library: RhymeLibrary) -> None:
    body = {
        cls.generator
        for cls in MOVEMENT_CLASSES
        if cls.__module__ == "server.vision.recognition.moves.body"
    }
    by_generator = {pose.generator: pid for pid, pose in library.poses.items()}
    assert {by_generator[g] for g in body} == WHOLE_BODY_MOVEMENTS


def test_rhymes_list_json_gives_each_rhyme_its_fields(
    library: RhymeLibrary, capsys: pytest.CaptureFixture[str]
) -> None:
    assert list_rhymes(argparse.Namespace(json=True)) == 0
    listed = json.loads(capsys.readouterr().out)
    assert [r["id"] for r in listed] == list(library.rhymes)
    for entry in listed:
        assert set(entry) == {"id", "title", "language", "source", "level", "shown_s", "lines"}
        assert entry["shown_s"] > 0
        rhyme = library.rhyme(entry["id"])
        assert (entry["title"], entry["language"], entry["source"]) == (
            rhyme.title,
            rhyme.language,
            rhyme.source,
        )
        assert entry["level"] in (1, 2, 3)
        assert [(line["words"], line["pose"]) for line in entry["lines"]] == [
            (line.words, line.pose) for line in rhyme.lines
        ]
        for line in entry["lines"]:
            assert set(line) == {"words", "pose", "kind"}
            assert line["kind"] == library.poses[line["pose"]].kind
    levels = {entry["id"]: entry["level"] for entry in listed}
    assert levels["mains-en-lair"] == 2  # one movement in eight lines
    assert levels["jack-be-nimble"] == 3  # all movements, whole body
    assert levels["frere-jacques"] == 2  # half movements, none of the whole body
