"""The plan a child's next session proposes (server/reports/planning.py), from their
programme: a REST client gets it here and posts it, as it is or edited, with POST
/api/sessions; the set-up form shows it.

A plain ``def`` route: it reads the database, in FastAPI's threadpool.
"""

from __future__ import annotations

from typing import Annotated, Any

from fastapi import APIRouter, Query

from server.api.params import Id
from server.api.refusal import Refusal
from server.api.schemas.plan import PlannedLine, PlanProposal
from server.deps import DbDep, LibraryDep
from server.game.session.settings import SessionSettings
from server.i18n.catalogue import N_
from server.reports.planning import propose_plan
from server.reports.start_points import proposed_start_points

router = APIRouter(tags=["sessions"])
NOT_FOUND: dict[int | str, dict[str, Any]] = {404: {"description": "No such child or rhyme"}}


@router.get("/api/children/{child_id}/plan", response_model=PlanProposal, responses=NOT_FOUND)
def next_plan(
    child_id: Id,
    db: DbDep,
    library: LibraryDep,
    rhyme_id: Annotated[str, Query(min_length=1, max_length=80, description="the rhyme to play")],
    cap_s: Annotated[
        float | None,
        Query(
            gt=0,
            le=3600,
            description="the session's time cap in seconds (default: the child's session "
            "length, else ten minutes)",
        ),
    ] = None,
) -> PlanProposal:
    """The next session's proposed plan for this child and rhyme: targets being taught
    first, mastered ones as probes, the last trial on a likely success, and the pacing."""
    try:
        rhyme = library.rhyme(rhyme_id)
    except KeyError:
        raise Refusal(404, N_("no rhyme {rhyme_id}"), rhyme_id=repr(rhyme_id)) from None
    try:
        plan = propose_plan(db, child_id, rhyme, cap_s=cap_s)
    except KeyError:
        raise Refusal(404, N_("no child {child_id}"), child_id=child_id) from None
    steps = [
        PlannedLine(
            line=step.line,
            purpose=step.purpose,
            pose_id=rhyme.lines[step.line].pose,
            words=rhyme.lines[step.line].words,
        )
        for step in plan.steps
    ]
    top = int(SessionSettings.model_fields["prompt_rungs"].default)
    starts = proposed_start_points(db, child_id, [s.pose_id for s in steps], top)
    return PlanProposal(
        child_id=child_id, rhyme_id=rhyme.id, plan=plan, steps=steps, start_points=starts
    )
