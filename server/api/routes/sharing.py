"""Sharing a child with another therapist: list, share, stop sharing.

A child is its owner's (the therapist who added it); its owner or an admin shares it with
another account by username. The router's own access check (server/api/guards/access.py) has
already answered 404 for a child the account does not see.
"""

from __future__ import annotations

from typing import Annotated, Any

from fastapi import APIRouter, Path
from fastapi.concurrency import run_in_threadpool

from server.api.guards.access import viewer_of
from server.api.guards.credentials import TherapistDep
from server.api.guards.socket_logins import SocketRecheckDep
from server.api.params import Id
from server.api.refusal import Refusal
from server.api.schemas.sharing import SharedWith
from server.deps import DbDep
from server.i18n.catalogue import N_
from server.store.access import grants, may_share, share, unshare

router = APIRouter(prefix="/api/children/{child_id}/shared-with", tags=["children"])
ERRORS: dict[int | str, dict[str, Any]] = {
    403: {"description": "Only the child's therapist or an admin shares the child"},
    404: {"description": "No such child, or no such account"},
}
Username = Annotated[str, Path(min_length=2, max_length=60, pattern=r"^[A-Za-z0-9._-]+$")]


def _owner_or_admin(db: DbDep, me: TherapistDep, child_id: int) -> None:
    if not may_share(db, viewer_of(me), child_id):
        raise Refusal(403, N_("only the child's therapist or an admin shares this child"))


@router.get("", response_model=list[SharedWith], responses=ERRORS)
def list_shares(child_id: Id, db: DbDep) -> Any:
    """The therapists the child is shared with, besides its own therapist."""
    return [SharedWith(**vars(g)) for g in grants(db, child_id)]


@router.put("/{username}", response_model=SharedWith, responses=ERRORS)
async def add_share(
    child_id: Id, username: Username, db: DbDep, me: TherapistDep, recheck: SocketRecheckDep
) -> Any:
    """Share the child with an account: it sees the child's record, sessions and reports,
    and runs sessions with them."""
    await run_in_threadpool(_owner_or_admin, db, me, child_id)
    try:
        made = await run_in_threadpool(share, db, child_id, username, by=me.therapist_id)
    except KeyError:
        raise Refusal(404, N_("no account {username}"), username=repr(username)) from None
    await recheck.now()  # their open dashboards see the child now
    return SharedWith(**vars(made))


@router.delete("/{username}", status_code=204, responses=ERRORS)
async def remove_share(
    child_id: Id,
    username: Username,
    db: DbDep,
    me: TherapistDep,
    recheck: SocketRecheckDep,
) -> None:
    """Stop sharing the child with an account (its open dashboards stop showing them)."""
    await run_in_threadpool(_owner_or_admin, db, me, child_id)
    listed = await run_in_threadpool(grants, db, child_id)
    found = next((g for g in listed if g.username == username.lower()), None)
    if found is None or not await run_in_threadpool(unshare, db, child_id, found.therapist_id):
        raise Refusal(
            404,
            N_("child {child_id} is not shared with {username}"),
            child_id=child_id,
            username=repr(username),
        )
    await recheck.now()
