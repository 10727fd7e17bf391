"""The lock (requirements/*.txt): what `make` installs is exactly what was tested, and what
pyproject.toml asks for."""

from __future__ import annotations

import re
import tomllib
from importlib import metadata
from pathlib import Path

import pytest
from packaging.markers import Marker
from packaging.requirements import Requirement
from packaging.utils import canonicalize_name

from server.paths import REPO_ROOT

LOCKS = REPO_ROOT / "requirements"
# A pin's first line: name==version, then an environment marker, if any, after ';'.
PIN = re.compile(r"^([A-Za-z0-9_.\-]+)==([^\s;\\]+)\s*(?:;\s*([^\\]+?))?\s*\\?$", re.MULTILINE)


def pins(lock: Path) -> dict[str, str]:
    """The versions ``lock`` pins for this interpreter and platform, by canonical name."""
    found: dict[str, str] = {}
    for name, version, marker in PIN.findall(lock.read_text(encoding="utf-8")):
        if not marker or Marker(marker).evaluate():
            found[canonicalize_name(name)] = version
    return found


def test_every_pin_carries_hashes() -> None:
    for lock in ("dev.txt", "runtime.txt", "tools.txt"):
        text = (LOCKS / lock).read_text(encoding="utf-8")
        blocks = re.split(r"\n(?=[A-Za-z0-9])", text.split("\n", 2)[2])
        assert PIN.search(text), f"{lock} pins nothing"
        for block in blocks:
            if block.strip() and not block.startswith("#"):
                assert "--hash=sha256:" in block, f"{lock}: no hash for {block.splitlines()[0]}"


def test_the_environment_is_exactly_the_lock() -> None:
    locked = pins(LOCKS / "dev.txt")
    installed = {
        canonicalize_name(d.metadata["Name"]): d.version
        for d in metadata.distributions()
        if canonicalize_name(d.metadata["Name"]) != "comptine"
    }
    wrong = {n: (v, locked.get(n)) for n, v in installed.items() if locked.get(n) != v}
    missing = sorted(locked.keys() - installed.keys())
    assert not wrong and not missing, (
        f"installed (version, locked version): {wrong}; locked but not installed: {missing}. "
        "Rebuild the environment from the lock: rm -rf .venv && make test"
    )


@pytest.mark.parametrize(
    "lock, extras", [("dev.txt", None), ("runtime.txt", {"naoqi", "postgres"})]
)
def test_the_lock_satisfies_pyproject(lock: str, extras: set[str] | None) -> None:
    project = tomllib.loads((REPO_ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]
    optional: dict[str, list[str]] = project["optional-dependencies"]
    wanted = list(project["dependencies"])
    for extra, requirements in optional.items():
        if extras is None or extra in extras:
            wanted += requirements
    locked = pins(LOCKS / lock)
    for text in wanted:
        requirement = Requirement(text)
        if requirement.marker is not None and not requirement.marker.evaluate():
            continue
        version = locked.get(canonicalize_name(requirement.name))
        assert version is not None, f"{lock} does not pin {requirement.name}: run `make lock`"
        assert requirement.specifier.contains(version, prereleases=True), (
            f"{lock} pins {requirement.name}=={version}, outside {text!r}: run `make lock`"
        )
