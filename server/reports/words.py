"""The words and symbols of the reports: outcome codes of an ABA data sheet, prompt level
names (read from server/game/prompting/prompts.py, their one definition), causes, attention-getters,
fix sentences, and the few labels the charts and pages show: each key's English words, which
the catalogues translate (locale/; server/i18n/catalogue.py)."""

from __future__ import annotations

from collections.abc import Mapping

from server.game.prompting import prompts
from server.i18n.catalogue import N_, translate
from server.i18n.catalogue import words as catalogue_words

# The data sheet's symbols; "S" for a line the therapist skipped (not a trial outcome).
OUTCOME_SYMBOLS: dict[str, str] = {
    "independent_correct": "+",
    "prompted_correct": "P",
    "incorrect": "-",
    "no_response": "NR",
    "skipped": "S",
}


# Keys are also looked up by value (an outcome, "pending" for a trial in progress; a cause):
# a key no code names may still be in use.
_WORDS: dict[str, str] = {
    "independent_correct": N_("Independent"),
    "prompted_correct": N_("Prompted"),
    "incorrect": N_("Incorrect"),
    "no_response": N_("No response"),
    "skipped": N_("Skipped"),
    "outcomes_title": N_("Responses per session"),
    "poses_title": N_("Success per pose"),
    "progress_title": N_("Prompting and latency over sessions"),
    "share_of_trials": N_("Share of trials (%)"),
    "mean_prompt": N_("Mean prompt level"),
    "median_latency": N_("Median latency\nof successes (s)"),
    "session": N_("Session"),
    "no_data": N_("No trials yet"),
    "no_causes": N_("No failed trial with a known cause"),
    "no_similarity": N_("No similarity measured yet"),
    "progress_report": N_("Progress report"),
    "session_summary": N_("Session summary"),
    "child": N_("Child"),
    "code": N_("Code"),
    "date": N_("Date"),
    "rhyme": N_("Rhyme"),
    "duration": N_("Duration"),
    "status": N_("Status"),
    "trials": N_("Trials"),
    "trial": N_("Trial"),
    "line": N_("Line"),
    "pose": N_("Pose"),
    "prompt": N_("Prompt"),
    "outcome": N_("Outcome"),
    "latency": N_("Latency (s)"),
    "success": N_("Success"),
    "sessions": N_("Sessions"),
    "summary": N_("Summary"),
    "no_sessions": N_("No session recorded for this child yet."),
    "download_csv": N_("Download trials (CSV)"),
    "download_json": N_("Download all data (JSON)"),
    "print": N_("Print"),
    "erase": N_("Erase this child"),
    "erase_warning": N_(
        "This deletes the child and every session, trial, sample and model recorded about them. It cannot be undone. Type the child's code to confirm."
    ),
    "cancel": N_("Cancel"),
    "erase_confirm": N_("Erase for ever"),
    "erase_mismatch": N_(
        "That is not this child's code: type it exactly as it is written above the report."
    ),
    "pending": N_("in progress"),
    "correct_verdict": N_("Correct"),
    "correct_title": N_("Correct the verdict of trial {n}"),
    "correct_reason": N_("Why (kept with the change)"),
    "correct_save": N_("Save the correction"),
    "verdict_changes": N_("Changes of the verdict"),
    "change_undone": N_("the change before undone"),
    "back": N_("Back to the report"),
    "legend": N_("+ independent, P prompted, - incorrect, NR no response, S skipped"),
    "status_ready": N_("not started"),
    "status_running": N_("playing"),
    "status_paused": N_("paused"),
    "status_ended": N_("ended"),
    "status_interrupted": N_("interrupted"),
    "ended_complete": N_("played to the end"),
    "ended_tried": N_("played to the end (few lines right)"),
    "ended_stopped": N_("stopped at line {n} of {m}"),
    "interrupted_at": N_("interrupted at line {n} of {m}"),
    "resumed_mark": N_("↻ resumed after an interruption"),
    "cause_absent": N_("not in view"),
    "cause_inattentive": N_("looking away"),
    "cause_attempted": N_("tried another pose"),
    "cause_no_movement": N_("did not move"),
    "attention_name": N_("called the name"),
    "attention_wave": N_("waved"),
    "attention_sound": N_("played a sound"),
    "attention_turn": N_("turned towards the child"),
    "causes_title": N_("Why a trial failed, per session and per pose"),
    "similarity_title": N_("How close the pose came, per pose over sessions"),
    "causes_session_axis": N_("Failed trials"),
    "similarity_axis": N_("Mean similarity (%)"),
    "n_of_m": N_("{n} of {m}"),
    "cause": N_("Why"),
    "similarity": N_("How close"),
    "fix": N_("To improve"),
    "attention": N_("Attention"),
    "visit": N_("visit {n}"),
    "causes": N_("Causes"),
    "close": N_("{p} % close"),
    # The programme: targets, their statuses, their course over sessions (issue 31 point 5).
    "target_baseline": N_("baseline"),
    "target_acquisition": N_("acquisition"),
    "target_mastered": N_("mastered"),
    "target_maintenance": N_("maintenance"),
    "targets": N_("Targets"),
    "target": N_("Target"),
    "since": N_("Since"),
    "criterion": N_("Criterion"),
    "status_changes": N_("Status changes"),
    "per_rhyme": N_("In each rhyme"),
    "independent_of": N_("{independent} of {scored} independent"),
    "why_not_yet": N_("Not mastered yet"),
    "override": N_("Override"),
    "override_text": N_("set to {status} by {who}, {day}: “{reason}”"),
    "no_targets": N_("No target scored yet"),
    "targets_title": N_("Each target over sessions: independent responses and starting rung"),
    "target_row": N_("{label}: {status} since {day}"),
    "target_row_override": N_("{label}: {status} since {day} (set to {shown} by the therapist)"),
    "independent_axis": N_("Independent (%)"),
    "start_rung_axis": N_("Starting rung"),
    "independent_line": N_(
        "Independent correct (share of the gesture's trials; count over each point)"
    ),
    "start_rung_line": N_("Starting rung (mean of the gesture's trials)"),
    "phase_line": N_("Status changed"),
    "mastered_title": N_("Targets mastered, cumulative, over sessions"),
    "mastered_axis": N_("Targets"),
    "targets_line": N_("Targets scored so far"),
    "mastered_line": N_("Mastered so far (of the targets scored)"),
    "held_line": N_("Mastered and holding after the session"),
    "all_responses": N_("Every response, over sessions"),
    "session_note": N_("Session note"),
    "note_empty": N_("No note for this session."),
    "note_edit": N_("Write or edit the note"),
    "note_save": N_("Save the note"),
    "note_help": N_(
        "Free text, kept with the session; every version is kept. At most {n} characters."
    ),
    "note_versions": N_("Earlier versions"),
    "note_written": N_("{who}, {when}"),
    "note_cleared": N_("(cleared)"),
}


def word(key: str, language: str) -> str:
    """``key``'s words in ``language`` (English when the catalogues lack the language)."""
    return translate(language, _WORDS[key])


def words(language: str) -> dict[str, str]:
    """Every key's words in ``language``, for templates."""
    return catalogue_words(language, _WORDS)


def target_status(status: str, language: str) -> str:
    """A target's status (baseline, acquisition, mastered, maintenance) in ``language``."""
    text = _WORDS.get(f"target_{status}")
    return translate(language, text) if text else status


def prompt_level_name(level: int, language: str = "en") -> str:
    """The prompt level's name, from the one definition (server/game/prompting/prompts.py)."""
    if level < 0:
        return str(level)
    return prompts.prompt_level_name(level, language)


def cause_name(cause: str | None, language: str = "en") -> str:
    """Why a trial failed, in words ('' for none; the key itself when not known)."""
    if not cause:
        return ""
    text = _WORDS.get(f"cause_{cause}")
    return translate(language, text) if text else cause


def attention_names(kinds: list[str] | tuple[str, ...], language: str = "en") -> str:
    """The attention-getters tried, in order and in words, e.g. 'called the name, waved'."""
    named = (_WORDS.get(f"attention_{kind}") for kind in kinds)
    return ", ".join(
        translate(language, text) if text else kind for text, kind in zip(named, kinds, strict=True)
    )


def fix_text(fix: str | None, phrases: Mapping[str, str] | None = None) -> str:
    """The fix to name, as a sentence: the pose library's phrase for it when one is given
    (``phrases``: fix key to sentence, in the page's language), else the key in plain words
    ('left_arm_higher' -> 'left arm higher'). '' for none.

    The one place a fix key becomes words, so a phrase table plugs in here alone.
    """
    if not fix:
        return ""
    if phrases and fix in phrases:
        return phrases[fix]
    return fix.replace("_", " ")


def how_it_ended(
    status: str,
    ending: str | None,
    line: int,
    line_count: int,
    language: str,
) -> str:
    """How a stored session stands or ended, in words: played to the end, stopped at line 4
    of 8, interrupted at line 3 of 8, playing..."""
    if status == "ended" and ending is not None:
        return translate(language, _WORDS[f"ended_{ending}"], n=line, m=line_count)
    if status == "interrupted":
        return translate(language, _WORDS["interrupted_at"], n=line, m=line_count)
    text = _WORDS.get(f"status_{status}")
    return translate(language, text) if text else status
