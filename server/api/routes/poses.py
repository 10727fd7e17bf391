"""The pose library."""

from __future__ import annotations

import logging

from fastapi import APIRouter

from server.api.schemas.poses import PoseOut
from server.deps import LibraryDep

logger = logging.getLogger(__name__)

router = APIRouter(prefix="/api/poses", tags=["poses"])


@router.get("", response_model=list[PoseOut])
def list_poses(library: LibraryDep) -> list[PoseOut]:
    """List the poses a rhyme line may ask for."""
    return [PoseOut.model_validate(p) for p in library.poses.values()]


@router.get("/fixes", response_model=dict[str, dict[str, str]])
def list_fixes(library: LibraryDep) -> dict[str, dict[str, str]]:
    """The fix phrase table: what the robot says for each fix key, per language."""
    return library.fixes
