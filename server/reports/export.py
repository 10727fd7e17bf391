"""Exports: trials as CSV in the layout of an ABA data sheet, and everything held about a
child as one versioned JSON document (the GDPR right of access and portability)."""

from __future__ import annotations

import csv
import io
from collections.abc import Iterable, Mapping
from datetime import datetime
from typing import Any

from server.reports.stats import filed_child_id
from server.reports.words import OUTCOME_SYMBOLS, prompt_level_name
from server.store.engine import DbSession
from server.store.models import SessionRow, TrialRow
from server.store.report_queries import (
    child_classifier_models,
    child_codes,
    child_pose_samples,
    child_programme_rows,
    child_row,
    child_session_rows,
    notes_by_session,
    row_dict,
    session_row,
    trials_by_session,
)

# Bumped when a field changes meaning or goes; new fields keep the version.
EXPORT_FORMAT = "comptine-child-export"
EXPORT_VERSION = 1

# One row per trial; trial and line are numbered from 1, as on a paper sheet. New columns go
# at the end (spreadsheets and scripts read the older ones by position).
CSV_HEADER = (
    "date",
    "session",
    "child_code",
    "rhyme",
    "trial",
    "line",
    "target_pose",
    "target_label",
    "prompt_level",
    "prompt",
    "outcome_code",
    "outcome",
    "latency_s",
    "confidence",
    "overridden_by",
    "cause",
    "similarity",
    "fix",
    "attention",
    "first_outcome",
    "verdict_changes",
    "start_rung",
    "delay_s",
)
# A trial's verdict changes share a cell, oldest first: "when by: from>to (reason)".
CHANGE_SEPARATOR = " | "
# The attention-getters of one trial share a cell, in the order they were tried.
ATTENTION_SEPARATOR = ";"


# A spreadsheet runs a cell that begins with one of these as a formula: a therapist's
# display name "=HYPERLINK(...)" would become a link on whoever opens the export.
FORMULA_STARTS = ("=", "+", "-", "@", "\t", "\r")


def _number(value: float | None, digits: int) -> str:
    return "" if value is None else f"{value:.{digits}f}"


def _change_text(change: dict[str, Any]) -> str:
    """One verdict change as the data sheet writes it, e.g. "2026-12-24T10:07:31 Ana:
    independent_correct>incorrect (she pointed)"."""
    at = str(change.get("at", ""))[:19]
    words = f"{at} {change.get('by', '')}: {change.get('from_outcome')}>{change.get('to_outcome')}"
    reason = change.get("reason")
    return f"{words} ({reason})" if reason else words


def text_cell(value: str | None) -> str:
    """A text cell a spreadsheet shows as text: one that could start a formula gets a
    leading apostrophe (OWASP's advice for CSV injection)."""
    text = value or ""
    return f"'{text}" if text.startswith(FORMULA_STARTS) else text


def _csv(
    rows: Iterable[tuple[SessionRow, TrialRow]],
    codes: Mapping[int, str],
    labels: Mapping[str, str],
    language: str,
) -> str:
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\r\n")
    writer.writerow(CSV_HEADER)
    for session, trial in rows:
        child_id = filed_child_id(session)
        writer.writerow(
            (
                f"{trial.started_at:%Y-%m-%d %H:%M:%S}",
                text_cell(session.id),
                text_cell(codes.get(child_id, "") if child_id is not None else ""),
                text_cell(session.rhyme_id),
                trial.index + 1,
                trial.line_index + 1,
                text_cell(trial.pose_id),
                text_cell(labels.get(trial.pose_id, trial.pose_id)),
                trial.prompt_level,
                prompt_level_name(trial.prompt_level, language),
                OUTCOME_SYMBOLS.get(trial.outcome, trial.outcome),
                trial.outcome,
                _number(trial.latency_s, 2),
                _number(trial.confidence, 3),
                text_cell(trial.overridden_by),
                text_cell(trial.cause),
                _number(trial.similarity, 3),
                text_cell(trial.fix),
                text_cell(ATTENTION_SEPARATOR.join(trial.attention or ())),
                text_cell(trial.override_from),
                text_cell(CHANGE_SEPARATOR.join(_change_text(c) for c in trial.changes or ())),
                trial.start_rung,
                _number(trial.delay_s, 1),
            )
        )
    return out.getvalue()


def _codes(db: DbSession, sessions: Iterable[SessionRow]) -> dict[int, str]:
    return child_codes(db, [i for i in {filed_child_id(s) for s in sessions} if i is not None])


def _trial_rows(db: DbSession, sessions: list[SessionRow]) -> list[tuple[SessionRow, TrialRow]]:
    by_id = {s.id: s for s in sessions}
    if not by_id:
        return []
    trials = trials_by_session(db, list(by_id))
    rows = [(by_id[sid], t) for sid, found in trials.items() for t in found]
    rows.sort(
        key=lambda pair: (pair[0].started_at or pair[0].created_at, pair[0].id, pair[1].index)
    )
    return rows


def session_trials_csv(
    db: DbSession, session_id: str, labels: Mapping[str, str], language: str = "en"
) -> str:
    """One stored session's trials as a data sheet (header, then one row per trial).

    Args:
        db: a database session.
        session_id: the stored session.
        labels: pose id to the label written next to it.
        language: of the prompt level names (the codes and outcome names stay English).

    Raises:
        KeyError: no such session.
    """
    session = session_row(db, session_id)
    return _csv(_trial_rows(db, [session]), _codes(db, [session]), labels, language)


def child_trials_csv(
    db: DbSession, child_id: int, labels: Mapping[str, str], language: str = "en"
) -> str:
    """Every trial of a child's sessions as a data sheet, oldest session first.

    Raises:
        KeyError: no such child.
    """
    child_row(db, child_id)  # KeyError when there is none
    sessions = child_session_rows(db, child_id)
    return _csv(_trial_rows(db, sessions), _codes(db, sessions), labels, language)


def child_document(db: DbSession, child_id: int, *, exported_at: datetime) -> dict[str, Any]:
    """Everything held about a child, as one JSON-ready document.

    Sections: ``child`` (the row), ``sessions`` (each with its ``trials`` and its ``notes``,
    every version), ``pose_samples`` (skeletons, never images), ``classifier_models`` (with
    their evaluations), ``mastery_criteria`` (each change of the child's criterion) and
    ``target_overrides`` (the therapist's overrides of a status, withdrawn ones included).

    Args:
        db: a database session.
        child_id: the child.
        exported_at: written in the document (the caller's clock, so tests can fix it).

    Raises:
        KeyError: no such child.
    """
    child = child_row(db, child_id)
    sessions = child_session_rows(db, child_id, in_order=True)
    trials = {
        sid: [row_dict(t, leave_out=("session_id",)) for t in found]
        for sid, found in trials_by_session(db, [s.id for s in sessions]).items()
    }
    notes = notes_by_session(db, [s.id for s in sessions])
    samples = child_pose_samples(db, child_id)
    models = child_classifier_models(db, child_id)
    criteria, overrides = child_programme_rows(db, child_id)
    return {
        "format": EXPORT_FORMAT,
        "version": EXPORT_VERSION,
        "exported_at": exported_at.isoformat(),
        "child": row_dict(child),
        "sessions": [
            {
                **row_dict(s),
                "trials": trials[s.id],
                "notes": [row_dict(n, leave_out=("session_id",)) for n in notes[s.id]],
            }
            for s in sessions
        ],
        "pose_samples": [row_dict(s) for s in samples],
        "classifier_models": [row_dict(m) for m in models],
        "mastery_criteria": [row_dict(c, leave_out=("child_id",)) for c in criteria],
        "target_overrides": [row_dict(o, leave_out=("child_id",)) for o in overrides],
    }
