"""Reports as JSON-ready dicts, for the REST API and the pages' templates."""

from __future__ import annotations

from collections.abc import Mapping
from datetime import datetime
from typing import Any

from server.game.trials.score import Tally, close_percent
from server.i18n.formats import moment_text
from server.reports.stats import ChildReport, SessionStats
from server.reports.words import (
    OUTCOME_SYMBOLS,
    attention_names,
    cause_name,
    fix_text,
    how_it_ended,
    prompt_level_name,
    word,
)


def _rounded(value: float | None, digits: int = 3) -> float | None:
    return None if value is None else round(value, digits)


def tally_json(tally: Tally) -> dict[str, Any]:
    """Counts per outcome, every trial, the scored ones and the shares (None when nothing was
    scored)."""
    return {
        "counts": tally.counts,
        "total": tally.total,
        "skipped": tally.counts["skipped"],
        "scored": tally.scored,
        "success": _rounded(tally.success),
        "independent": _rounded(tally.share("independent_correct")),
        "prompted": _rounded(tally.share("prompted_correct")),
        "incorrect": _rounded(tally.share("incorrect")),
        "no_response": _rounded(tally.share("no_response")),
    }


def session_json(
    stats: SessionStats,
    labels: Mapping[str, str],
    *,
    language: str,
    trials: bool = False,
    phrases: Mapping[str, str] | None = None,
) -> dict[str, Any]:
    """One session's figures (and its trials, when asked).

    Args:
        stats: the session's figures.
        labels: pose id to label, in ``language``.
        language: of the words (prompt, outcome, cause, attention).
        trials: list each trial too.
        phrases: fix key to sentence in ``language`` (the pose library's phrase table), if
            any; without one a fix reads as its key in plain words.
    """
    payload: dict[str, Any] = {
        "session_id": stats.session_id,
        "child_id": stats.child_id,
        "child_name": stats.child_name,
        "rhyme_id": stats.rhyme_id,
        "language": stats.language,
        "status": stats.status,
        "how_it_ended": how_it_ended(
            stats.status, stats.ending, stats.line, stats.line_count, language
        ),
        "ending": stats.ending,
        "interruptions": stats.interruptions,
        "interrupted_s": _rounded(stats.interrupted_s, 1),
        # In the server's time zone (the clinic's), as the pages write every moment.
        "date": stats.date.astimezone().isoformat(),
        "date_text": moment_text(stats.date.astimezone(), language),
        "duration_s": _rounded(stats.duration_s, 1),
        "paused_s": _rounded(stats.paused_s, 1),
        **tally_json(stats.tally),
        "mean_prompt_level": _rounded(stats.mean_prompt_level, 2),
        "median_latency_s": _rounded(stats.median_latency_s, 2),
        "causes": stats.causes,
        "similarity": {pose: _rounded(v) for pose, v in stats.similarity.items()},
    }
    if trials:
        payload["trials"] = [
            {
                "trial": t.number,
                "line": t.line,
                "pose_id": t.pose_id,
                "pose_label": labels.get(t.pose_id, t.pose_id),
                "prompt_level": t.prompt_level,
                "prompt": prompt_level_name(t.prompt_level, language),
                "start_rung": t.start_rung,
                "delay_s": t.delay_s,
                "outcome": t.outcome,
                "outcome_code": OUTCOME_SYMBOLS.get(t.outcome, t.outcome),
                "outcome_label": word(t.outcome, language),
                "latency_s": _rounded(t.latency_s, 2),
                "confidence": _rounded(t.confidence),
                "overridden_by": t.overridden_by,
                "override_from": t.override_from,
                "changes": [
                    {
                        **change,
                        "from_label": word(str(change.get("from_outcome")), language),
                        "to_label": word(str(change.get("to_outcome")), language),
                        "at_text": moment_text(
                            datetime.fromisoformat(str(change["at"])).astimezone(), language
                        ),
                    }
                    for change in t.changes
                ],
                "response_pose": t.response_pose,
                "started_at": t.started_at.isoformat(),
                "visit": t.visit,
                "cause": t.cause,
                "cause_label": cause_name(t.cause, language),
                "similarity": _rounded(t.similarity),
                "close_percent": None if t.similarity is None else close_percent(t.similarity),
                "fix": t.fix,
                "fix_text": fix_text(t.fix, phrases),
                "attention": list(t.attention),
                "attention_text": attention_names(t.attention, language),
            }
            for t in stats.trials
        ]
    return payload


def report_json(report: ChildReport, labels: Mapping[str, str], *, language: str) -> dict[str, Any]:
    """A child's progress report: totals, per session (oldest first), per pose."""
    return {
        "child": {"id": report.child_id, "code": report.code, "display_name": report.display_name},
        "language": language,
        "total": tally_json(report.total),
        "sessions": [session_json(s, labels, language=language) for s in report.sessions],
        "poses": [
            {
                "pose_id": p.pose_id,
                "label": labels.get(p.pose_id, p.pose_id),
                **tally_json(p.tally),
                "causes": p.causes,
            }
            for p in report.poses
        ],
    }
