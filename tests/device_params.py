"""Parameters for the devices' contract suites: one test case a registered kind, the NAOqi one
marked as a qi process and skipped without the ``qi`` package."""

from __future__ import annotations

import importlib.util
from collections.abc import Iterable, Mapping
from typing import Any

import pytest


def has_qi() -> bool:
    """Whether the optional ``qi`` package is installed (the fake Pepper needs it)."""
    return importlib.util.find_spec("qi") is not None


def device_params(names: Iterable[str]) -> list[Any]:
    """A ``pytest.param`` a device kind, named by it."""
    params: list[Any] = []
    for name in names:
        marks: list[Any] = []
        if name == "naoqi":
            # A fake Pepper in a process of its own (`make test-quick` leaves them out).
            marks = [
                pytest.mark.qi_process,
                pytest.mark.skipif(not has_qi(), reason="the qi package is not installed"),
            ]
        params.append(pytest.param(name, marks=marks, id=name))
    return params


def check_every_kind_has_a_rig(
    what: str, kinds: Iterable[str], rigs: Mapping[str, Any], where: str
) -> None:
    """Fail, naming them, when registered kinds have no rig in ``where`` (the contract suite
    would not run them)."""
    missing = [kind for kind in kinds if kind not in rigs]
    assert not missing, (
        f"{what} {missing} have no rig in {where}, so the contract suite cannot run them "
        "(docs/backends.md)"
    )
