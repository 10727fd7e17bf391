"""docs/poses.md, followed: a dummy pose added to a temporary copy of the repository.

The guide's own example (its YAML entry and its generator line) goes into the copy, and its
commands run there with the copy first on PYTHONPATH, so the copy's library is the one
loaded. The build is run with `--check` (its check and pictograms, in seconds): the full
retrain takes minutes and would change the copy's model only.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from server.library.poses import POSES_FILE, load_poses
from server.paths import REPO_ROOT, RHYMES_DIR

GUIDE = REPO_ROOT / "docs" / "poses.md"
CHECK = "python scripts/build_classifier.py --check"
VALIDATE = "comptine rhymes validate"
GENERATORS_TABLE = "GENERATORS: dict[str, Generator] = {\n"


def _block(text: str, language: str) -> str:
    """The guide's first fenced block in ``language``, less its list item's indent."""
    found = re.search(rf"^( *)```{language}\n(.*?)\n *```", text, re.S | re.M)
    assert found is not None, f"docs/poses.md has no {language} block"
    indent = len(found.group(1))
    return "\n".join(row[indent:] for row in found.group(2).splitlines())


@pytest.fixture(scope="module")
def guide() -> str:
    text = GUIDE.read_text(encoding="utf-8")
    assert CHECK in text and VALIDATE in text  # the commands run below are the guide's
    return text


@pytest.fixture(scope="module")
def copy(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The repository without its history, environments and caches."""
    root = tmp_path_factory.mktemp("guide") / "repo"
    ignore = shutil.ignore_patterns(
        ".git", ".venv", "__pycache__", ".mypy_cache", ".ruff_cache", ".hypothesis", "build"
    )
    shutil.copytree(REPO_ROOT, root, ignore=ignore)
    return root


def _run(copy: Path, command: str | list[str]) -> subprocess.CompletedProcess[str]:
    """A documented command in the copy, with the copy's `server` package imported."""
    args = command.split() if isinstance(command, str) else list(command)
    if args[0] == "python":
        args[0] = sys.executable
    elif args[0] == "comptine":
        args = [sys.executable, "-m", "server", *args[1:]]
    env = {
        **os.environ,
        "PYTHONPATH": os.pathsep.join([str(copy), os.environ.get("PYTHONPATH", "")]),
    }
    return subprocess.run(
        args, cwd=copy, env=env, capture_output=True, text=True, timeout=240, check=False
    )


def _pose_id(entry: str) -> str:
    return entry.splitlines()[0].strip().rstrip(":")


def test_a_static_pose_is_one_entry_its_generator_and_one_build(guide: str, copy: Path) -> None:
    entry, generator = _block(guide, "yaml"), _block(guide, "python")
    pose_id = _pose_id(entry)
    poses = copy / "rhymes" / POSES_FILE
    tops = [row for row in poses.read_text(encoding="utf-8").splitlines() if row[:1].isalpha()]
    assert tops[-1] == "poses:"  # the entry goes at the end of the file, under `poses:`
    # Step 1, the entry alone: the build's check names the pose and the part it lacks.
    poses.write_text(poses.read_text(encoding="utf-8") + entry + "\n", encoding="utf-8")
    missing = _run(copy, CHECK)
    assert missing.returncode == 1, missing.stdout + missing.stderr
    assert (
        f"poses.{pose_id}.generator: pose {pose_id!r} names the generator {pose_id!r}, which "
        "server/vision/synthetic/generators.py does not define"
    ) in missing.stdout, missing.stdout
    # Step 2, its generator; step 3, the build (its check).
    table = copy / "server" / "vision" / "synthetic" / "generators.py"
    code = table.read_text(encoding="utf-8")
    assert GENERATORS_TABLE in code
    table.write_text(
        code.replace(
            GENERATORS_TABLE, GENERATORS_TABLE + textwrap.indent(generator, "    ") + "\n"
        ),
        encoding="utf-8",
    )
    built = _run(copy, CHECK)
    assert built.returncode == 0, built.stdout + built.stderr
    line = next(row for row in built.stdout.splitlines() if row.startswith(f"{pose_id}:"))
    assert f"static, generator {pose_id}, pictogram drawn" in line and "judged" in line, line
    assert (copy / "web" / "static" / "pictograms" / f"{pose_id}.svg").is_file()
    # Step 4: the copy's library loads it, its vision draws it, and validate passes.
    loaded = _run(
        copy,
        [
            "python",
            "-c",
            "from server.library.shipped import shipped_poses;"
            "from server.vision.synthetic.generators import POSE_SPECS;"
            f"print(shipped_poses()[{pose_id!r}].generator, POSE_SPECS[{pose_id!r}].pose_id)",
        ],
    )
    assert loaded.stdout.split() == [pose_id, pose_id], loaded.stdout + loaded.stderr
    validated = _run(copy, VALIDATE)
    assert validated.returncode == 0, validated.stdout
    assert "0 error(s)" in validated.stdout, validated.stdout
    # The shipped tree is untouched.
    assert pose_id not in load_poses(RHYMES_DIR / POSES_FILE)[0]


@pytest.mark.parametrize(
    ("removed", "sentence"),
    [
        ("generator", "Field required: pose {pose!r} needs generator"),
        ("near_body", "pose {pose!r} needs near_body: true or false"),
        ("definition", "Field required: pose {pose!r} needs definition"),
    ],
)
def test_an_incomplete_entry_is_refused_with_a_sentence_naming_the_pose_and_the_field(
    guide: str, tmp_path: Path, removed: str, sentence: str
) -> None:
    entry = "\n".join(
        row for row in _block(guide, "yaml").splitlines() if not row.strip().startswith(removed)
    )
    pose = _pose_id(entry)
    poses = tmp_path / POSES_FILE
    poses.write_text(
        (RHYMES_DIR / POSES_FILE).read_text(encoding="utf-8") + entry + "\n", encoding="utf-8"
    )
    loaded, errors, refused = load_poses(poses)
    assert refused == {pose} and pose not in loaded
    (error,) = errors
    assert error.loc.startswith(f"poses.{pose}"), str(error)
    assert sentence.format(pose=pose) in error.message, str(error)
    assert str(error).startswith(f"{poses}: poses.{pose}") and "yaml line" in str(error)
