"""A child's progress: JSON report, SVG charts, CSV data sheets, JSON export, erasure, and
the therapist's pages (progress report with the programme's targets, printable session
summary with the therapist's note).

Every route reads the store; ``?lang=fr|en`` picks the words (default: the child's preferred
language, else the server's). Database work runs in the thread pool; only the erasure, which
must check the live sessions first, is ``async``. matplotlib is warmed up on a thread of its
own when the server starts (see :func:`server.reports.charts.warm_up`), never on the loop.
"""

from __future__ import annotations

import contextlib
import logging
import threading
from collections.abc import AsyncIterator, Callable
from contextlib import asynccontextmanager
from dataclasses import dataclass
from datetime import UTC, datetime
from typing import Annotated, Any, TypeVar

from fastapi import APIRouter, Depends, FastAPI, HTTPException, Query, Request, Response
from fastapi.concurrency import run_in_threadpool
from fastapi.responses import HTMLResponse, JSONResponse

from server.api.guards.access import AdminDep
from server.api.params import Id
from server.api.refusal import Refusal
from server.api.schemas.notes import MAX_NOTE_CHARS
from server.api.templating import render
from server.deps import ClassifiersDep, DbDep, LibraryDep, ManagerDep, SettingsDep
from server.game.trials.score import SCORED_OUTCOMES
from server.i18n.catalogue import LANGUAGES, N_
from server.i18n.formats import moment_text
from server.reports.charts import (
    CHART_NAMES,
    PROGRAMME_CHARTS,
    forget_charts,
    render_chart,
    warm_up,
)
from server.reports.export import child_document, child_trials_csv, session_trials_csv
from server.reports.stats import ChildReport, SessionStats, child_report, session_summary
from server.reports.views import report_json, session_json
from server.reports.words import OUTCOME_SYMBOLS, words
from server.store.engine import DbSession, SessionFactory
from server.store.erasure import ChildInPlay, erase_child
from server.store.models import Child
from server.store.report_queries import child_row
from server.store.session_notes import read_note

logger = logging.getLogger(__name__)


def _warm_charts() -> None:
    try:
        warm_up()
    except Exception:  # a chart that fails will say so on its request; start-up goes on
        logger.exception("warming up the charts failed")


@asynccontextmanager
async def _lifespan(app: FastAPI) -> AsyncIterator[None]:
    """Start warming the charts up, and go on at once: nothing waits for it (the first
    chart asked for meanwhile waits for the drawing lock, not for the whole warm-up)."""
    del app
    threading.Thread(target=_warm_charts, name="chart-warm-up", daemon=True).start()
    yield


# The app includes this router: its lifespan runs within the app's, after the services.
router = APIRouter(lifespan=_lifespan)
Route = TypeVar("Route", bound=Callable[..., Any])

LangQuery = Annotated[
    str | None, Query(pattern=r"^[a-z]{2}$", description="fr or en; the interface's by default")
]
NOT_FOUND: dict[int | str, dict[str, Any]] = {404: {"description": "No such child or session"}}
# Excel opens a UTF-8 CSV as UTF-8 only with a byte-order mark (accents in pose labels).
CSV_BOM = "\ufeff"


@dataclass(frozen=True)
class Wording:
    """The language a report is written in, and the poses' names in it."""

    language: str
    labels: dict[str, str]


async def _wording(settings: SettingsDep, library: LibraryDep, lang: LangQuery = None) -> Wording:
    """The report's language: ``?lang=``, else the interface's (a report is the therapist's
    page; the child's and the rhyme's language are what the robot speaks)."""
    chosen = lang or settings.interface_language
    language = chosen if chosen in LANGUAGES else "en"
    labels = {pose_id: spec.label(language) for pose_id, spec in library.poses.items()}
    return Wording(language, labels)


WordingDep = Annotated[Wording, Depends(_wording)]


def _child(db: DbSession, child_id: int) -> Child:
    try:
        return child_row(db, child_id)
    except KeyError:
        raise Refusal(404, N_("no child {child_id}"), child_id=child_id) from None


def _report(sessions: SessionFactory, child_id: int) -> ChildReport:
    with sessions() as db:
        _child(db, child_id)  # a 404 for an unknown child
        return child_report(db, child_id)


def _summary(sessions: SessionFactory, session_id: str) -> SessionStats:
    with sessions() as db:
        try:
            stats = session_summary(db, session_id)
        except KeyError:
            raise Refusal(
                404, N_("no stored session {session_id}"), session_id=repr(session_id)
            ) from None
        return stats


def _csv_response(text: str, filename: str) -> Response:
    return Response(
        CSV_BOM + text,
        media_type="text/csv; charset=utf-8",
        headers={"Content-Disposition": f'attachment; filename="{filename}"'},
    )


@router.get("/api/children/{child_id}/report", tags=["reports"], responses=NOT_FOUND)
def child_report_json(child_id: Id, db: DbDep, wording: WordingDep) -> Any:
    """A child's progress over every session: totals, per session, per pose.

    Shares are of scored trials (skipped lines are left out); latency is of correct responses.
    """
    report, language = _report(db, child_id), wording.language
    return report_json(report, wording.labels, language=language)


@router.get(
    "/api/children/{child_id}/charts/{name}.{fmt}",
    tags=["reports"],
    responses={**NOT_FOUND, 200: {"content": {"image/svg+xml": {}, "image/png": {}}}},
    response_class=Response,
)
def child_chart(child_id: Id, name: str, fmt: str, db: DbDep, wording: WordingDep) -> Response:
    """One chart of a child's progress (outcomes, poses, progress) as SVG, or PNG."""
    if name not in CHART_NAMES:
        raise Refusal(
            404,
            N_("no chart {name}: try {CHART_NAMES}"),
            name=repr(name),
            CHART_NAMES=", ".join(CHART_NAMES),
        )
    if fmt not in ("svg", "png"):
        raise Refusal(404, N_("charts are .svg or .png, not .{fmt}"), fmt=fmt)
    report, language = _report(db, child_id), wording.language
    body = render_chart(name, report, wording.labels, language, "png" if fmt == "png" else "svg")
    return Response(body, media_type="image/svg+xml" if fmt == "svg" else "image/png")


def _csv_route(path: str) -> Callable[[Route], Route]:
    """A GET route answering with an ABA data sheet (CSV), documented as such."""
    return router.get(
        path,
        tags=["reports"],
        responses={**NOT_FOUND, 200: {"content": {"text/csv": {}}}},
        response_class=Response,
    )


@_csv_route("/api/children/{child_id}/trials.csv")
def child_csv(child_id: Id, db: DbDep, wording: WordingDep) -> Response:
    """Every trial of a child as an ABA data sheet: one row per trial, a header row."""
    with db() as session:
        child = _child(session, child_id)
        language = wording.language
        text = child_trials_csv(session, child_id, wording.labels, language)
        return _csv_response(text, f"comptine-{child.code}-trials.csv")


@_csv_route("/api/sessions/{session_id}/trials.csv")
def session_csv(session_id: str, db: DbDep, wording: WordingDep) -> Response:
    """One stored session's trials as an ABA data sheet."""
    stats = _summary(db, session_id)
    with db() as session:
        text = session_trials_csv(session, stats.session_id, wording.labels, wording.language)
    return _csv_response(text, f"comptine-session-{session_id}.csv")


@router.get("/api/children/{child_id}/export.json", tags=["reports"], responses=NOT_FOUND)
def child_export(child_id: Id, db: DbDep) -> JSONResponse:
    """Everything held about a child (record, sessions and trials, pose samples, classifier
    models with their evaluations), as one versioned JSON document."""
    with db() as session:
        child = _child(session, child_id)
        document = child_document(session, child_id, exported_at=datetime.now(UTC))
        filename = f"comptine-{child.code}.json"
    return JSONResponse(
        document, headers={"Content-Disposition": f'attachment; filename="{filename}"'}
    )


@router.delete(
    "/api/children/{child_id}",
    tags=["children"],
    status_code=204,
    response_class=Response,
    responses={
        **NOT_FOUND,
        403: {"description": "Only an admin erases a child"},
        409: {"description": "Not confirmed, or a session of the child is not over"},
    },
)
async def erase(
    child_id: Id,
    db: DbDep,
    manager: ManagerDep,
    classifiers: ClassifiersDep,
    admin: AdminDep,
    confirm: Annotated[str | None, Query(description="the child's code, to confirm")] = None,
) -> Response:
    """Erase a child and everything recorded about them, for ever (confirm with their code).
    Only an admin erases (403 otherwise)."""
    del admin  # the dependency is the check
    sessions = db

    def code_of() -> str:
        with sessions() as db:
            return _child(db, child_id).code

    code = await run_in_threadpool(code_of)
    if confirm != code:
        raise HTTPException(
            409,
            f"erasing child {child_id} deletes every session, trial, sample and model about "
            "them: repeat the child's code as ?confirm=<code> to go ahead"
            + (" (the code given does not match)" if confirm else ""),
        )
    live = manager.live_session_of(child_id)
    if live is not None:
        raise Refusal(
            409,
            N_("session {session_id} of this child is {status}: stop it first"),
            session_id=live.session_id,
            status=live.status,
        )
    try:
        await run_in_threadpool(erase_child, sessions, child_id)
    except KeyError:
        raise Refusal(404, N_("no child {child_id}"), child_id=child_id) from None
    except ChildInPlay as exc:  # on another server sharing the database
        raise Refusal(409, N_("{error}: stop it first"), error=exc) from None
    if classifiers is not None:
        # The child's own classifier, loaded for their sessions, goes with their data.
        classifiers.set_model(child_id, None)
    manager.forget_child(child_id)  # nor their ended sessions, held in memory
    forget_charts()  # nor the charts drawn from their data
    return Response(status_code=204)


def _page_route(path: str) -> Callable[[Route], Route]:
    """A GET route answering with a report page (HTML, left out of /docs)."""
    return router.get(path, response_class=HTMLResponse, include_in_schema=False)


def _render(request: Request, template: str, language: str, **context: Any) -> HTMLResponse:
    """A report page in ``language``: its template gets the words and the language too."""
    context = {"w": words(language), **context}
    return render(request, template, context, language=language)


@_page_route("/reports/children/{child_id}")
def child_page(
    request: Request, child_id: Id, db: DbDep, library: LibraryDep, wording: WordingDep
) -> HTMLResponse:
    """The progress report page: the targets (status, since when, overrides, changes) with
    their charts, the other charts, a table per session, downloads, erasure."""
    report, language = _report(db, child_id), wording.language
    return _render(
        request,
        "report_child.html",
        language,
        report=report_json(report, wording.labels, language=language),
        charts=[name for name in CHART_NAMES if name not in PROGRAMME_CHARTS],
        programme_charts=PROGRAMME_CHARTS,
        rhymes={r.id: r.title for r in library.rhymes.values()},
    )


@_page_route("/reports/sessions/{session_id}")
def session_page(
    request: Request, session_id: str, db: DbDep, library: LibraryDep, wording: WordingDep
) -> HTMLResponse:
    """The printable one-page summary of a stored session, with the therapist's note."""
    stats, language, labels = _summary(db, session_id), wording.language, wording.labels
    try:
        versions = read_note(db, stats.session_id)
    except KeyError:  # erased meanwhile: the summary read before stands
        versions = []
    child = None
    if stats.child_id is not None:
        with db() as session, contextlib.suppress(KeyError):  # no such child: none shown
            found = child_row(session, stats.child_id)
            child = {"id": found.id, "code": found.code, "display_name": found.display_name}
    rhyme = library.rhymes.get(stats.rhyme_id)
    return _render(
        request,
        "report_session.html",
        language,
        child=child,
        session=session_json(
            stats,
            labels,
            language=language,
            trials=True,
            phrases=library.fix_phrases(language),
        ),
        rhyme_title=rhyme.title if rhyme is not None else stats.rhyme_id,
        outcomes=[*SCORED_OUTCOMES, "skipped"],
        symbols=OUTCOME_SYMBOLS,
        note=[
            {
                "text": v.text,
                "written_by": v.written_by,
                "at": v.written_at.astimezone().isoformat(),
                "at_text": moment_text(v.written_at.astimezone(), language),
            }
            for v in reversed(versions)  # the note now first, then the versions before
        ],
        note_max=MAX_NOTE_CHARS,
    )
