"""Request and response bodies of /api/children (what /docs shows)."""

from __future__ import annotations

import logging
from datetime import date
from typing import Annotated

from pydantic import AfterValidator, BaseModel, ConfigDict, Field

from server.reports.mastery import PRESETS

logger = logging.getLogger(__name__)

# A child in therapy was born within this many years; an older year is a typing mistake.
MAX_AGE_YEARS = 30


def _plausible_birth_year(year: int | None) -> int | None:
    if year is None:
        return None
    this_year = date.today().year
    if not this_year - MAX_AGE_YEARS <= year <= this_year:
        raise ValueError(f"birth year must be between {this_year - MAX_AGE_YEARS} and {this_year}")
    return year


BirthYear = Annotated[int | None, AfterValidator(_plausible_birth_year)]


def _preset(version: str | None) -> str | None:
    if version is not None and version not in PRESETS:
        raise ValueError(f"no criterion {version}: choose one of {', '.join(PRESETS)}")
    return version


CriterionVersion = Annotated[
    str | None,
    AfterValidator(_preset),
    Field(description=f"the mastery criterion from now on, one of {', '.join(PRESETS)}"),
]
Code = Annotated[
    str,
    Field(
        min_length=2,
        max_length=32,
        pattern=r"^[A-Za-z0-9][A-Za-z0-9_-]*$",
        description="pseudonymous code for records (letters, digits, - and _), e.g. C-7K2Q",
    ),
]
Language = Annotated[
    str | None, Field(pattern=r"^[a-z]{2}$", description="two lowercase letters, e.g. fr")
]
DisplayName = Annotated[
    str, Field(min_length=1, max_length=60, description="the name the robot uses")
]
Notes = Annotated[str, Field(max_length=4000)]
Window = Annotated[
    float | None,
    # strict: a number, never a boolean taken for 0 or 1
    Field(gt=0, le=120, strict=True, description="seconds; the server's default when null"),
]
Minutes = Annotated[
    int | None,
    Field(
        ge=1,
        le=60,
        strict=True,
        description="the time cap of the child's planned sessions, minutes; 10 when null",
    ),
]
Hold = Annotated[
    float | None,
    Field(ge=0, le=10, strict=True, description="seconds; the server's default when null"),
]


class ChildCreate(BaseModel):
    """A new child; the code is generated when left out."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False, str_strip_whitespace=True)

    code: Code | None = None
    display_name: DisplayName
    birth_year: BirthYear = None
    notes: Notes = ""
    preferred_language: Language = None
    response_window_s: Window = None
    hold_s: Hold = None
    session_minutes: Minutes = None


class ChildUpdate(BaseModel):
    """Fields to change; those left out are kept, a null clears an optional one."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False, str_strip_whitespace=True)

    code: Code | None = Field(default=None, description="null or left out: unchanged")
    display_name: DisplayName | None = Field(default=None, description="null: unchanged")
    birth_year: BirthYear = None
    notes: Notes | None = Field(default=None, description="null: unchanged")
    preferred_language: Language = None
    response_window_s: Window = None
    hold_s: Hold = None
    session_minutes: Minutes = None
    # A change is kept with its date (server/store/criteria.py): never cleared, only changed.
    mastery_criterion: CriterionVersion = None

    def changes(self) -> dict[str, object]:
        """The fields the request set; a null name, code, notes or criterion means
        "unchanged"."""
        required = {"code", "display_name", "notes", "mastery_criterion"}
        return {
            name: value
            for name, value in self.model_dump(exclude_unset=True).items()
            if not (name in required and value is None)
        }
