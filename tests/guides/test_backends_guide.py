"""docs/backends.md, followed in a temporary copy of the repository: the echo robot it adds
is chosen by the settings, type-checks against the Robot Protocol, and passes the backends'
contract suite."""

from __future__ import annotations

from pathlib import Path

from server.paths import REPO_ROOT
from tests.guides.repo_copy import apply_blocks, copy_repository, guide_blocks, run_in

GUIDE = REPO_ROOT / "docs" / "backends.md"
REGISTRY = "server/robot/backends/registry.py"


def register_echo(root: Path) -> None:
    """Step 3 of the guide: the config class imported and added to the union."""
    path = root / REGISTRY
    text = path.read_text()
    anchor = 'Annotated[NaoqiRobotConfig, Tag("naoqi")]'
    assert anchor in text, f"{REGISTRY} no longer has the union the guide's step 3 edits"
    text = text.replace(anchor, anchor + '\n    | Annotated[EchoRobotConfig, Tag("echo")]')
    text = text.replace(
        "from server.robot.backends.naoqi.config import",
        "from server.robot.backends.echo.config import EchoRobotConfig\n"
        "from server.robot.backends.naoqi.config import",
    )
    path.write_text(text)


def test_the_add_a_robot_guide_gives_a_backend_that_passes_the_contract(tmp_path: Path) -> None:
    blocks = guide_blocks(GUIDE)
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

    register_echo(root)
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
