"""A temporary copy of the repository to follow a guide in, and the guide's code blocks.

A guide in docs/ names the file each code block belongs to in its info string:
```` ```python server/robot/backends/echo/robot.py ```` is the whole file, and
```` ```python tests/robot/contract/rigs.py (append) ```` is added at the file's end.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

from server.paths import REPO_ROOT

COPIED = ("server", "tests", "rhymes", "docs", "pyproject.toml")
_BLOCK = re.compile(
    r"^```python (?P<path>\S+)(?P<append> \(append\))?\n(?P<code>.*?)^```$", re.M | re.S
)


@dataclass(frozen=True)
class Block:
    """One code block of a guide: its file, whether it is appended, its text."""

    path: str
    append: bool
    code: str


def guide_blocks(guide: Path) -> list[Block]:
    """The code blocks of ``guide`` that name a file, in order."""
    text = guide.read_text(encoding="utf-8")
    return [Block(m["path"], bool(m["append"]), m["code"]) for m in _BLOCK.finditer(text)]


def copy_repository(target: Path) -> Path:
    """The parts of the repository the suite needs, copied under ``target`` (caches left out)."""
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc", ".mypy_cache", ".pytest_cache")
    for name in COPIED:
        source = REPO_ROOT / name
        if source.is_dir():
            shutil.copytree(source, target / name, ignore=ignore)
        else:
            shutil.copy2(source, target / name)
    return target


def apply_blocks(root: Path, blocks: list[Block]) -> None:
    """Write (or append) each block to its file under ``root``; new folders become packages."""
    for block in blocks:
        path = root / block.path
        path.parent.mkdir(parents=True, exist_ok=True)
        init = path.parent / "__init__.py"
        if path.suffix == ".py" and not init.exists():
            init.write_text("")
        if block.append:
            with path.open("a", encoding="utf-8") as out:
                out.write(block.code)
        else:
            path.write_text(block.code, encoding="utf-8")


def run_in(root: Path, *args: str, timeout: float = 600.0) -> subprocess.CompletedProcess[str]:
    """Run this Python (``-m`` module and arguments) in the copy, its ``server`` first."""
    env = dict(os.environ, PYTHONPATH=str(root))
    env.pop("PYTEST_XDIST_WORKER", None)
    return subprocess.run(
        [sys.executable, *args],
        cwd=root,
        env=env,
        capture_output=True,
        text=True,
        timeout=timeout,
        check=False,
    )
