"""Reading the library's YAML files and naming their errors.

Takes a file path; gives its data and node tree (parsed once, with libyaml when present),
and turns pydantic's validation errors into :class:`RhymeError` values that name the file,
the field path and the YAML line. The gestures', poses' and rhymes' loaders share it.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml
from pydantic import BaseModel, ConfigDict, ValidationError

Loc = tuple[str | int, ...]


class Strict(BaseModel):
    """A library model: unknown fields are errors (a typo is never silently ignored)."""

    model_config = ConfigDict(extra="forbid", frozen=True)


@dataclass(frozen=True)
class RhymeError:
    """One problem in a rhyme, pose or gesture file."""

    path: Path
    loc: str
    message: str
    yaml_line: int | None = None

    @classmethod
    def at(cls, path: Path, node: yaml.Node | None, loc: Loc, message: str) -> RhymeError:
        """The error at field ``loc`` of the file ``path`` parsed as ``node``."""
        return cls(path, format_loc(loc), message, yaml_line(node, loc))

    def __str__(self) -> str:
        where = f"{_display(self.path)}: {self.loc}: " if self.loc else f"{_display(self.path)}: "
        suffix = f" (yaml line {self.yaml_line})" if self.yaml_line else ""
        return f"{where}{self.message}{suffix}"


def _display(path: Path) -> str:
    try:
        return str(path.resolve().relative_to(Path.cwd()))
    except ValueError:
        return str(path)


def format_loc(loc: Loc) -> str:
    """A pydantic location as a field path: ``("lines", 3, "pose")`` -> ``lines[3].pose``."""
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += f".{part}" if out else str(part)
    return out


def yaml_line(node: yaml.Node | None, loc: Loc) -> int | None:
    """1-based YAML line of the node at ``loc`` (or of its nearest existing parent)."""
    if node is None:
        return None
    for part in loc:
        child: yaml.Node | None = None
        if isinstance(node, yaml.MappingNode):
            child = next((v for k, v in node.value if k.value == part), None)
        elif isinstance(node, yaml.SequenceNode) and isinstance(part, int):
            child = node.value[part] if part < len(node.value) else None
        if child is None:
            break
        node = child
    return node.start_mark.line + 1


# libyaml's parser when PyYAML was built with it (its wheels are): the pure-Python one takes
# a quarter of a second for the rhymes and poses, at every start-up.
_Loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def read_yaml(path: Path) -> tuple[Any, yaml.Node | None]:
    """The file's data and its node tree (for the line numbers of errors), parsed once."""
    loader = _Loader(path.read_text(encoding="utf-8"))
    try:
        node = loader.get_single_node()
        return (None if node is None else loader.construct_document(node)), node
    finally:
        loader.dispose()


def validation_errors(
    path: Path,
    exc: ValidationError,
    node: yaml.Node | None,
    prefix: Loc = (),
    what: str | None = None,
) -> list[RhymeError]:
    """Each of pydantic's errors as a :class:`RhymeError` at ``prefix`` + its location.

    With ``what`` (e.g. "pose 'hands_up'"), a missing field's message says who lacks it.
    """
    errors = []
    for err in exc.errors():
        loc = prefix + tuple(err["loc"])
        # Errors raised by a model validator carry the model's loc; strip pydantic's wording.
        message = str(err["msg"]).removeprefix("Value error, ")
        if what is not None and err["type"] == "missing" and err["loc"]:
            message += f": {what} needs {format_loc(tuple(err['loc']))}"
        errors.append(RhymeError(path, format_loc(loc), message, yaml_line(node, loc)))
    return errors
