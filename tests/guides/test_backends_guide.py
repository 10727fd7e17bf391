"""docs/backends.md, followed in a temporary copy of the repository: the echo robot and the
pattern camera it adds are chosen by the settings, type-check, and pass their contract
suites."""

from __future__ import annotations

import subprocess
from pathlib import Path

from server.paths import REPO_ROOT
from tests.guides.repo_copy import Block, apply_blocks, copy_repository, guide_blocks, run_in

GUIDE = REPO_ROOT / "docs" / "backends.md"
REGISTRY = "server/robot/backends/registry.py"
PACKAGES = {"echo": ["server/robot/backends/echo"], "pattern": ["server/vision/cameras/pattern"]}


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


def part_of_the_guide(tmp_path: Path, package: str, rigs: str) -> tuple[Path, list[Block]]:
    """A fresh copy of the repository, and the guide's blocks for one kind: its package's
    two modules (config, then code) and its rig."""
    blocks = [b for b in guide_blocks(GUIDE) if b.path.startswith(package) or b.path == rigs]
    assert [b.path.removeprefix(package) for b in blocks][-1] == rigs
    assert len(blocks) == 3 and blocks[0].path == f"{package}/config.py"
    return copy_repository(tmp_path / "repo"), blocks


def the_rig_step(
    root: Path, rig: list[Block], suite: str, what: str, kind: str, *, passed: int
) -> None:
    """Step 4 of the guide: registered without a rig, the contract suite names the kind;
    with the guide's rig, the new kind type-checks and passes the suite."""

    def pytest(select: str) -> subprocess.CompletedProcess[str]:
        return run_in(root, "-m", "pytest", "-q", "-p", "no:cacheprovider", suite, "-k", select)

    no_rig = pytest("has_a_rig")
    assert no_rig.returncode != 0
    assert f"{what} ['{kind}'] have no rig" in no_rig.stdout, no_rig.stdout[-2000:]
    apply_blocks(root, rig)
    typed = run_in(root, "-m", "mypy", "--no-incremental", *PACKAGES[kind])
    assert typed.returncode == 0, typed.stdout
    contract = pytest(f"{kind} or has_a_rig")
    assert contract.returncode == 0, contract.stdout[-3000:]
    assert f"{passed} passed" in contract.stdout, contract.stdout[-1000:]


def test_the_add_a_robot_guide_gives_a_backend_that_passes_the_contract(tmp_path: Path) -> None:
    root, blocks = part_of_the_guide(
        tmp_path, "server/robot/backends/echo", "tests/robot/contract/rigs.py"
    )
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

    the_rig_step(
        root, rig, "tests/robot/contract/test_backends.py", "robot backend(s)", "echo", passed=7
    )


def test_the_add_a_camera_guide_gives_a_source_that_passes_the_contract(tmp_path: Path) -> None:
    root, blocks = part_of_the_guide(
        tmp_path, "server/vision/cameras/pattern", "tests/vision/cameras/rigs.py"
    )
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

    the_rig_step(
        root,
        blocks[2:],
        "tests/vision/cameras/test_sources.py",
        "camera kind(s)",
        "pattern",
        passed=5,
    )
