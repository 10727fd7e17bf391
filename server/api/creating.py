"""Creating a session from the web side, shared by /api/sessions and /api/history's resume:
what the manager refuses becomes an HTTP error, and a rhyme the child's own classifier cannot
judge is refused before a session exists."""

from __future__ import annotations

from fastapi import HTTPException

from server.api.refusal import Refusal
from server.game.manager import JournalUnavailable, OpenConflict, SessionManager
from server.game.session.engine import GameSession, SessionSettings
from server.game.session.state import Resume
from server.i18n.catalogue import N_
from server.library.loading import RhymeLibrary
from server.personal.switch import ClassifierSwitch
from server.vision.recognition.recogniser import Recogniser


async def create_or_refuse(
    manager: SessionManager,
    settings: SessionSettings,
    *,
    start_line: int = 0,
    resume: Resume | None = None,
) -> GameSession:
    """Create a session; a row the database refused becomes an HTTP error.

    Raises:
        HTTPException: 409 what it refers to was erased meanwhile; 503 the database failed.
    """
    try:
        return await manager.create(settings, start_line=start_line, resume=resume)
    except OpenConflict as exc:
        raise HTTPException(409, f"no session created: {exc.message}") from None
    except JournalUnavailable as exc:
        raise HTTPException(503, f"no session created: {exc.message}") from None


def check_child_classifier(
    classifiers: ClassifierSwitch | None, library: RhymeLibrary, settings: SessionSettings
) -> None:
    """Refuse a rhyme the child's own classifier cannot judge (it would never see the pose).

    Raises:
        Refusal: 409 naming the rhyme, the line and the pose.
    """
    switch, child_id = classifiers, settings.child_id
    found = switch.model_for(child_id) if switch is not None and child_id is not None else None
    if found is None:
        return
    name, clf = found
    known = set(Recogniser(clf).pose_ids)
    rhyme = library.rhyme(settings.rhyme_id)
    for i, line in enumerate(rhyme.lines):
        if line.pose not in known:
            raise Refusal(
                409,
                N_(
                    "no session created: rhyme {rhyme} line {line} ({words}) asks for pose "
                    "{pose}, which this child's classifier {classifier} cannot recognise; train "
                    "it again with that pose or revert the child to the shipped classifier"
                ),
                rhyme=repr(rhyme.id),
                line=i + 1,
                words=repr(line.words),
                pose=repr(line.pose),
                classifier=repr(name),
            )
