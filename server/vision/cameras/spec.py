"""What the kinds' config classes share in reading and writing a ``--camera`` spec: a path that
must be there, a path argument; the bases of a kind written ``kind:PATH`` (:class:`PathSpec`)
and of one that takes no argument (:class:`BareSpec`). Plain pydantic: the settings import it
without OpenCV."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any, ClassVar, Self

from pydantic import AfterValidator, BaseModel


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


class PathSpec(BaseModel):
    """A kind written ``kind:PATH`` (``file``, ``replay``); each subclass narrows ``kind`` to
    its name and says what ``path`` holds. Its ``usage`` is ``kind:PATH``."""

    kind: str
    path: ExistingPath

    usage: ClassVar[str]

    @classmethod
    def __pydantic_init_subclass__(cls, **kwargs: Any) -> None:
        super().__pydantic_init_subclass__(**kwargs)
        cls.usage = f"{cls.model_fields['kind'].default}:PATH"

    @classmethod
    def from_arg(cls, arg: str) -> Self:
        """``kind:PATH``.

        Raises:
            ValueError: no path given, or nothing there.
        """
        return cls.model_validate({"path": path_arg(cls.model_fields["kind"].default, arg)})

    @property
    def spec(self) -> str:
        """``kind:PATH``."""
        return f"{self.kind}:{self.path}"


class BareSpec(BaseModel):
    """A kind that takes nothing after its name (``browser``, ``naoqi``); each subclass
    narrows ``kind`` to its name, which is also its ``usage``."""

    kind: str

    usage: ClassVar[str]

    @classmethod
    def __pydantic_init_subclass__(cls, **kwargs: Any) -> None:
        super().__pydantic_init_subclass__(**kwargs)
        cls.usage = cls.model_fields["kind"].default

    @classmethod
    def from_arg(cls, arg: str) -> Self | None:
        """The kind's default config; None when something follows its name (the registry
        then says the spec is unknown)."""
        return None if arg else cls.model_validate({})

    @property
    def spec(self) -> str:
        """The kind's name."""
        return self.kind
