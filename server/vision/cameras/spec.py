"""What the kinds' config classes share in reading a ``--camera`` spec: a path that must be
there, a path argument, a kind that takes no argument. Plain pydantic: the settings import it
without OpenCV."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, TypeVar

from pydantic import AfterValidator


def _existing(path: Path) -> Path:
    path = path.expanduser()
    if not path.exists():
        raise ValueError(f"there is no file or folder at {path}")
    return path


ExistingPath = Annotated[Path, AfterValidator(_existing)]
"""A file or folder that is there (``~`` expanded)."""


def path_arg(kind: str, arg: str) -> Path:
    """The path of a ``kind:PATH`` spec.

    Raises:
        ValueError: no path given.
    """
    if not arg:
        raise ValueError(f"{kind} needs a path, e.g. {kind}:/path/to/it")
    return Path(arg)


Config = TypeVar("Config")


def bare(config: type[Config], arg: str) -> Config | None:
    """The default config of a kind that takes nothing after its name; None when something
    follows (the registry then says the spec is unknown)."""
    return None if arg else config()
