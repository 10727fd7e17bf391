"""Reports as JSON-ready dicts, for the REST API and the pages' templates."""

from __future__ import annotations

from collections.abc import Mapping
from datetime import datetime
from typing import Any

from server.game.trials.score import Tally, close_percent
from server.i18n.catalogue import translate, translate_plural
from server.i18n.formats import date_text, moment_text
from server.reports.mastery import WhyNotYet
from server.reports.overrides import Override, shown_status
from server.reports.stats import ChildReport, SessionStats
from server.reports.trends import TargetTrend, trends
from server.reports.words import (
    OUTCOME_SYMBOLS,
    attention_names,
    cause_name,
    fix_text,
    how_it_ended,
    prompt_level_name,
    target_status,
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
        "programme": targets_json(report, labels, language=language),
    }


def why_text(why: WhyNotYet, language: str) -> str:
    """What a target misses before mastery, in ``language`` ("2 of 3 sessions; last session
    had 3 trials, 4 needed"): the children page's sentences (web/static/programme.js)."""
    parts = [
        translate_plural(
            language,
            "{streak} of {n} session",
            "{streak} of {n} sessions",
            why.sessions,
            streak=why.streak,
        )
    ]
    if why.too_few:
        parts.append(
            translate_plural(
                language,
                "last session had {n} trial, {min} needed",
                "last session had {n} trials, {min} needed",
                why.last_trials,
                min=why.min_trials,
            )
        )
    elif why.too_prompted:
        parts.append(
            translate(
                language,
                "last session {last} % independent, {share} % needed",
                last=why.last_percent,
                share=why.share_percent,
            )
        )
    return "; ".join(parts)


def _day(when: datetime, language: str) -> str:
    # In the server's time zone (the clinic's), as the pages write every moment.
    return date_text(when.astimezone(), language)


def _override_json(override: Override, language: str) -> dict[str, Any]:
    stored = override.stored
    return {
        "id": stored.id,
        "status": stored.status,
        "status_label": target_status(stored.status, language),
        "reason": stored.reason,
        "made_by": stored.made_by,
        "made_at": stored.made_at.isoformat(),
        "text": word("override_text", language).format(
            status=target_status(stored.status, language),
            who=stored.made_by,
            day=_day(stored.made_at, language),
            reason=stored.reason,
        ),
    }


def _per_rhyme(course: TargetTrend, rhyme_of: Mapping[str, str]) -> list[dict[str, Any]]:
    """The target's scored and independent trials in each rhyme it was played in, in the
    order first played: whether a gesture holds in other material (generalisation)."""
    found: dict[str, dict[str, Any]] = {}
    for point in course.points:
        if not point.scored:
            continue
        rhyme = rhyme_of.get(point.session_id, "")
        seen = found.setdefault(rhyme, {"rhyme_id": rhyme, "scored": 0, "independent": 0})
        seen["scored"] += point.scored
        seen["independent"] += point.independent
    return list(found.values())


def _target_json(
    course: TargetTrend, labels: Mapping[str, str], language: str, rhyme_of: Mapping[str, str]
) -> dict[str, Any]:
    found = course.target
    return {
        "gesture": found.gesture,
        "label": labels.get(found.gesture, found.gesture),
        "status": found.status,
        "status_label": target_status(found.status, language),
        "shown_status": shown_status(found, course.override),
        "since": found.since.isoformat(),
        "since_text": _day(found.since, language),
        "criterion_version": found.criterion_version,
        "why_not_yet": found.why_not_yet,
        "why_text": why_text(found.why, language) if found.why is not None else None,
        "override": _override_json(course.override, language) if course.override else None,
        "rhymes": _per_rhyme(course, rhyme_of),
        "phases": [
            {
                "session_id": p.session_id,
                "status": p.status,
                "status_label": target_status(p.status, language),
                "date": p.date.isoformat(),
                "date_text": _day(p.date, language),
            }
            for p in course.phases
        ],
        "sessions": [
            {
                "session_id": p.session_id,
                "scored": p.scored,
                "independent": p.independent,
                "share": _rounded(p.share),
                "start_rung": _rounded(p.start_rung, 2),
                "status": p.status,
            }
            for p in course.points
        ],
    }


def targets_json(
    report: ChildReport, labels: Mapping[str, str], *, language: str
) -> dict[str, Any]:
    """The child's targets as the clinic's report shows them: each one's status and since
    when (the programme's), the override in force, every change of status with its date,
    and per session its independent share and starting rung; and the mastered count after
    each session."""
    found = trends(report)
    rhyme_of = {session.session_id: session.rhyme_id for session in report.sessions}
    return {
        "targets": [_target_json(course, labels, language, rhyme_of) for course in found.targets],
        "mastered": [
            {
                "session_id": c.session_id,
                "targets": c.targets,
                "mastered": c.mastered,
                "held": c.held,
            }
            for c in found.mastered
        ],
    }
