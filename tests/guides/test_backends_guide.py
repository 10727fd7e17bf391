"""docs/backends.md, followed in a temporary copy of the repository: the echo robot and the
pattern camera it adds are chosen by the settings, type-check, and pass their contract
suites."""

from __future__ import annotations

from pathlib import Path

from server.paths import REPO_ROOT
from tests.guides.repo_copy import apply_blocks, copy_repository, guide_blocks, run_in

GUIDE = REPO_ROOT / "docs" / "backends.md"
REGISTRY = "server/robot/backends/registry.py"


def register(root: Path, registry: str, last: str, new: str, module: str) -> None:
    """Step 3 of the guide: the config class ``new`` imported from ``module`` and added to
    the registry's union after its ``last`` member."""
    path = root / registry
    text = path.read_text()
    anchor = f"Annotated[{last}]"
    assert anchor in text, f"{registry} no longer has the union the guide's step 3 edits"
    text = text.replace(anchor, f"{anchor}\n    | Annotated[{new}]")
    first_import = text.index("from server.")
    name = new.split(",")[0]
    text = text[:first_import] + f"from {module} import {name}\n" + text[first_import:]
    path.write_text(text)


def test_the_add_a_robot_guide_gives_a_backend_that_passes_the_contract(tmp_path: Path) -> None:
    blocks = [b for b in guide_blocks(GUIDE) if "robot" in b.path]
    assert [b.path for b in blocks] == [
        "server/robot/backends/echo/config.py",
        "server/robot/backends/echo/robot.py",
        "tests/robot/contract/rigs.py",
    ]
    root = copy_repository(tmp_path / "repo")
    code, rig = blocks[:2], blocks[2:]
    apply_blocks(root, code)

    # Before it is registered, the settings refuse it, saying which robots there are.
    chosen = "from server.config import Settings; print(type(Settings().robot).__name__)"
    refused = run_in(
        root, "-c", f"import os; os.environ['COMPTINE_ROBOT__TYPE'] = 'echo'; {chosen}"
    )
    assert refused.returncode != 0 and "sim" in refused.stderr and "naoqi" in refused.stderr

    register(
        root,
        REGISTRY,
        'NaoqiRobotConfig, Tag("naoqi")',
        'EchoRobotConfig, Tag("echo")',
        "server.robot.backends.echo.config",
    )
    picked = run_in(
        root,
        "-c",
        "import os; os.environ['COMPTINE_ROBOT__TYPE'] = 'echo'\n"
        "from server.config import Settings\n"
        "from server.robot.backends.registry import make_robot\n"
        "from server.events import null_publish\n"
        "print(type(make_robot(Settings().robot, null_publish)).__name__)",
    )
    assert picked.returncode == 0, picked.stderr
    assert picked.stdout.strip() == "EchoRobot"

    # Registered without a rig: the contract suite says what is missing.
    no_rig = run_in(
        root, "-m", "pytest", "-q", "-p", "no:cacheprovider", "tests/robot/contract", "-k", "rig"
    )
    assert no_rig.returncode != 0
    assert (
        "robot backend(s) ['echo'] have no rig in tests/robot/contract/rigs.py" in no_rig.stdout
    ), no_rig.stdout[-2000:]

    apply_blocks(root, rig)
    typed = run_in(root, "-m", "mypy", "--no-incremental", "server/robot/backends/echo")
    assert typed.returncode == 0, typed.stdout

    contract = run_in(
        root,
        "-m",
        "pytest",
        "-q",
        "-p",
        "no:cacheprovider",
        "-p",
        "no:randomly",
        "tests/robot/contract",
        "-k",
        "echo or rig",
    )
    assert contract.returncode == 0, contract.stdout[-3000:]
    assert "7 passed" in contract.stdout, contract.stdout[-1000:]


def test_the_add_a_camera_guide_gives_a_source_that_passes_the_contract(tmp_path: Path) -> None:
    blocks = [b for b in guide_blocks(GUIDE) if "cameras" in b.path]
    assert [b.path for b in blocks] == [
        "server/vision/cameras/pattern/config.py",
        "server/vision/cameras/pattern/source.py",
        "tests/vision/cameras/rigs.py",
    ]
    root = copy_repository(tmp_path / "repo")
    apply_blocks(root, blocks[:2])
    spec = "from server.config import Settings; print(Settings(camera='pattern:15').camera)"
    refused = run_in(root, "-c", spec)
    assert refused.returncode != 0 and "unknown camera 'pattern:15'" in refused.stderr

    register(
        root,
        "server/vision/cameras/registry.py",
        'ReplayConfig, Tag("replay")',
        'PatternConfig, Tag("pattern")',
        "server.vision.cameras.pattern.config",
    )
    picked = run_in(root, "-c", spec)
    assert picked.returncode == 0, picked.stderr
    assert picked.stdout.strip() == "kind='pattern' fps=15"
    helped = run_in(root, "-m", "server", "serve", "--help")
    assert "pattern[:FPS]" in helped.stdout

    no_rig = run_in(
        root, "-m", "pytest", "-q", "-p", "no:cacheprovider", "tests/vision/cameras", "-k", "rig"
    )
    assert "camera kind(s) ['pattern'] have no rig" in no_rig.stdout, no_rig.stdout[-2000:]

    apply_blocks(root, blocks[2:])
    typed = run_in(root, "-m", "mypy", "--no-incremental", "server/vision/cameras/pattern")
    assert typed.returncode == 0, typed.stdout
    contract = run_in(
        root,
        "-m",
        "pytest",
        "-q",
        "-p",
        "no:cacheprovider",
        "tests/vision/cameras",
        "-k",
        "pattern or rig",
    )
    assert contract.returncode == 0, contract.stdout[-3000:]
    assert "5 passed" in contract.stdout, contract.stdout[-1000:]
