"""The words and symbols of the reports: outcome codes of an ABA data sheet, prompt level
names (read from server/game/prompting/prompts.py, their one definition), causes, attention-getters,
fix sentences, and the few labels the charts and pages show, in French and English."""

from __future__ import annotations

from collections.abc import Mapping
from datetime import datetime

from server.game.prompting import prompts

# The data sheet's symbols; "S" for a line the therapist skipped (not a trial outcome).
OUTCOME_SYMBOLS: dict[str, str] = {
    "independent_correct": "+",
    "prompted_correct": "P",
    "incorrect": "-",
    "no_response": "NR",
    "skipped": "S",
}


_WORDS: dict[str, dict[str, str]] = {
    "en": {
        "independent_correct": "Independent",
        "prompted_correct": "Prompted",
        "incorrect": "Incorrect",
        "no_response": "No response",
        "skipped": "Skipped",
        "outcomes_title": "Responses per session",
        "poses_title": "Success per pose",
        "progress_title": "Prompting and latency over sessions",
        "share_of_trials": "Share of trials (%)",
        "mean_prompt": "Mean prompt level",
        "median_latency": "Median latency\nof successes (s)",
        "session": "Session",
        "no_data": "No trials yet",
        "no_causes": "No failed trial with a known cause",
        "no_similarity": "No similarity measured yet",
        "progress_report": "Progress report",
        "session_summary": "Session summary",
        "child": "Child",
        "code": "Code",
        "date": "Date",
        "rhyme": "Rhyme",
        "duration": "Duration",
        "status": "Status",
        "trials": "Trials",
        "trial": "Trial",
        "line": "Line",
        "pose": "Pose",
        "prompt": "Prompt",
        "outcome": "Outcome",
        "latency": "Latency (s)",
        "success": "Success",
        "sessions": "Sessions",
        "summary": "Summary",
        "no_sessions": "No session recorded for this child yet.",
        "download_csv": "Download trials (CSV)",
        "download_json": "Download all data (JSON)",
        "print": "Print",
        "erase": "Erase this child",
        "erase_warning": "This deletes the child and every session, trial, sample and model "
        "recorded about them. It cannot be undone. Type the child's code to confirm.",
        "cancel": "Cancel",
        "erase_confirm": "Erase for ever",
        "erase_mismatch": "That is not this child's code: type it exactly as it is written "
        "above the report.",
        "overridden": "changed by",
        "pending": "in progress",
        "correct_verdict": "Correct",
        "correct_title": "Correct the verdict of trial {n}",
        "correct_reason": "Why (kept with the change)",
        "correct_save": "Save the correction",
        "verdict_changes": "Changes of the verdict",
        "change_undone": "the change before undone",
        "back": "Back to the report",
        "legend": "+ independent, P prompted, - incorrect, NR no response, S skipped",
        "status_ready": "not started",
        "status_running": "playing",
        "status_paused": "paused",
        "status_ended": "ended",
        "status_interrupted": "interrupted",
        "ended_complete": "played to the end",
        "ended_tried": "played to the end (few lines right)",
        "ended_stopped": "stopped at line {n} of {m}",
        "interrupted_at": "interrupted at line {n} of {m}",
        "resumed": "resumed after {k} interruption(s), {t} waiting",
        "resumed_mark": "↻ resumed after an interruption",
        "cause_absent": "not in view",
        "cause_inattentive": "looking away",
        "cause_attempted": "tried another pose",
        "cause_no_movement": "did not move",
        "attention_name": "called the name",
        "attention_wave": "waved",
        "attention_sound": "played a sound",
        "attention_turn": "turned towards the child",
        "causes_title": "Why a trial failed, per session and per pose",
        "similarity_title": "How close the pose came, per pose over sessions",
        "causes_session_axis": "Failed trials",
        "similarity_axis": "Mean similarity (%)",
        "n_of_m": "{n} of {m}",
        "trials_skipped": "{n}, of which {k} skipped",
        "paused": "paused",
        "cause": "Why",
        "similarity": "How close",
        "fix": "To improve",
        "attention": "Attention",
        "visit": "visit {n}",
        "causes": "Causes",
        "close": "{p} % close",
    },
    "fr": {
        "independent_correct": "Seul",
        "prompted_correct": "Avec aide",
        "incorrect": "Incorrect",
        "no_response": "Pas de réponse",
        "skipped": "Passé",
        "outcomes_title": "Réponses par séance",
        "poses_title": "Réussite par posture",
        "progress_title": "Aide et temps de réponse au fil des séances",
        "share_of_trials": "Part des essais (%)",
        "mean_prompt": "Niveau d'aide moyen",
        "median_latency": "Temps de réponse médian\ndes réussites (s)",
        "session": "Séance",
        "no_data": "Pas encore d'essai",
        "no_causes": "Aucun échec dont la cause est connue",
        "no_similarity": "Pas encore de similarité mesurée",
        "progress_report": "Suivi des progrès",
        "session_summary": "Résumé de séance",
        "child": "Enfant",
        "code": "Code",
        "date": "Date",
        "rhyme": "Comptine",
        "duration": "Durée",
        "status": "État",
        "trials": "Essais",
        "trial": "Essai",
        "line": "Ligne",
        "pose": "Posture",
        "prompt": "Aide",
        "outcome": "Résultat",
        "latency": "Temps de réponse (s)",
        "success": "Réussite",
        "sessions": "Séances",
        "summary": "Résumé",
        "no_sessions": "Aucune séance enregistrée pour cet enfant.",
        "download_csv": "Télécharger les essais (CSV)",
        "download_json": "Télécharger toutes les données (JSON)",
        "print": "Imprimer",
        "erase": "Effacer cet enfant",
        "erase_warning": "Ceci efface l'enfant et toutes ses séances, essais, échantillons et "
        "modèles. C'est définitif. Tapez le code de l'enfant pour confirmer.",
        "cancel": "Annuler",
        "erase_confirm": "Effacer définitivement",
        "erase_mismatch": "Ce n'est pas le code de cet enfant : tapez-le exactement comme il est "
        "écrit en haut du suivi.",
        "overridden": "modifié par",
        "pending": "en cours",
        "correct_verdict": "Corriger",
        "correct_title": "Corriger le verdict de l’essai {n}",
        "correct_reason": "Pourquoi (gardé avec la correction)",
        "correct_save": "Enregistrer la correction",
        "verdict_changes": "Changements du verdict",
        "change_undone": "annulation du changement précédent",
        "back": "Retour au suivi",
        "legend": "+ seul, P avec aide, - incorrect, NR pas de réponse, S passé",
        "status_ready": "pas commencée",
        "status_running": "en cours",
        "status_paused": "en pause",
        "status_ended": "terminée",
        "status_interrupted": "interrompue",
        "ended_complete": "jouée jusqu’au bout",
        "ended_tried": "jouée jusqu’au bout (peu de lignes réussies)",
        "ended_stopped": "arrêtée à la ligne {n} sur {m}",
        "interrupted_at": "interrompue à la ligne {n} sur {m}",
        "resumed": "reprise après {k} interruption(s), {t} d’attente",
        "resumed_mark": "↻ reprise après une interruption",
        "cause_absent": "hors du champ",
        "cause_inattentive": "regardait ailleurs",
        "cause_attempted": "a essayé une autre posture",
        "cause_no_movement": "n'a pas bougé",
        "attention_name": "a appelé par le prénom",
        "attention_wave": "a fait coucou",
        "attention_sound": "a joué un son",
        "attention_turn": "s'est tourné vers l'enfant",
        "causes_title": "Pourquoi un essai a échoué, par séance et par posture",
        "similarity_title": "Proximité de la posture, par posture au fil des séances",
        "causes_session_axis": "Essais échoués",
        "similarity_axis": "Similarité moyenne (%)",
        "n_of_m": "{n} sur {m}",
        "trials_skipped": "{n}, dont passés : {k}",
        "paused": "en pause",
        "cause": "Pourquoi",
        "similarity": "Proximité",
        "fix": "À corriger",
        "attention": "Attention",
        "visit": "passage {n}",
        "causes": "Causes",
        "close": "proche à {p} %",
    },
}

LANGUAGES = tuple(_WORDS)


def word(key: str, language: str) -> str:
    """``key`` in ``language`` (English when the language is not known)."""
    return _WORDS.get(language, _WORDS["en"])[key]


def words(language: str) -> dict[str, str]:
    """Every word in ``language`` (English when the language is not known), for templates."""
    return dict(_WORDS.get(language, _WORDS["en"]))


def prompt_level_name(level: int, language: str = "en") -> str:
    """The prompt level's name, from the one definition (server/game/prompting/prompts.py)."""
    if level < 0:
        return str(level)
    return prompts.prompt_level_name(level, language)


def cause_name(cause: str | None, language: str = "en") -> str:
    """Why a trial failed, in words ('' for none; the key itself when not known)."""
    if not cause:
        return ""
    return _WORDS.get(language, _WORDS["en"]).get(f"cause_{cause}", cause)


def attention_names(kinds: list[str] | tuple[str, ...], language: str = "en") -> str:
    """The attention-getters tried, in order and in words, e.g. 'called the name, waved'."""
    table = _WORDS.get(language, _WORDS["en"])
    return ", ".join(table.get(f"attention_{kind}", kind) for kind in kinds)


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


def date_text(when: datetime, language: str, *, year: bool = True) -> str:
    """A day as the reports write it in ``language``: 2026-12-24 in English, 24/12/2026 in
    French (without ``year``: 12-24, 24/12), tables and charts alike."""
    if language == "fr":
        return f"{when:%d/%m/%Y}" if year else f"{when:%d/%m}"
    return f"{when:%Y-%m-%d}" if year else f"{when:%m-%d}"


def moment_text(when: datetime, language: str) -> str:
    """A day and a time as the reports write it: 2026-12-24 10:07, 24/12/2026 10:07."""
    return f"{date_text(when, language)} {when:%H:%M}"


def how_it_ended(
    status: str,
    ending: str | None,
    line: int,
    line_count: int,
    language: str,
) -> str:
    """How a stored session stands or ended, in words: played to the end, stopped at line 4
    of 8, interrupted at line 3 of 8, playing..."""
    w = _WORDS.get(language, _WORDS["en"])
    if status == "ended" and ending is not None:
        return w[f"ended_{ending}"].format(n=line, m=line_count)
    if status == "interrupted":
        return w["interrupted_at"].format(n=line, m=line_count)
    return w.get(f"status_{status}", status)
