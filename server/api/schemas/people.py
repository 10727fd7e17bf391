"""Bodies of /api/people: who is in view and the therapist's pick of the child."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict, Field


class ChildPick(BaseModel):
    """The person the therapist says is the child."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)

    person_id: int = Field(ge=1, description="A person id in view (the live view's label).")


class PeopleView(BaseModel):
    """Who is in view and which of them is the child."""

    in_view: list[int] = Field(description="Person ids on the latest frame.")
    child_id: int | None = Field(description="The child's person id; None before one is chosen.")
    child_state: str = Field(description="locked (in view), lost, or waiting (none chosen).")
