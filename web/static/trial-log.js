// The dashboard's trial log in words: why a trial failed, how close the held pose came and
// what to fix, the attention-getters the robot tried, and which visit of its line a trial was
// (Skip then Previous plays a line twice). Pure functions of the REST trial records
// (GET /api/sessions/{id}/trials, the "trial" topic); dashboard.js draws the rows.
// Modern JS (the laptop's page).
"use strict";

(function (global) {
  const CAUSES = {
    absent: _("not in view"),
    inattentive: _("looking away"),
    attempted: _("tried another pose"),
    no_movement: _("did not move"),
  };
  const ATTENTION = {
    name: _("called the name"),
    wave: _("waved"),
    sound: _("played a sound"),
    turn: _("turned towards the child"),
  };
  const SUCCESSES = ["independent_correct", "prompted_correct"];

  /**
   * Why a trial failed, in words ("" when it did not, or nothing was seen). An attempt with
   * no other pose held moved toward the target without getting there (its "how close" says
   * how far: server/game/prompting/closeness.py).
   */
  function causeText(trial) {
    if (trial.cause === "attempted" && !trial.response_pose) return _("tried, not there yet");
    return trial.cause ? CAUSES[trial.cause] || trial.cause : "";
  }

  /**
   * The fix to name, as words: the phrase for it when a table is given (fix key to sentence),
   * else the key in plain words ("left_arm_higher" -> "left arm higher").
   * The one place the dashboard turns a fix key into words.
   */
  function fixText(fix, phrases) {
    if (!fix) return "";
    if (phrases && phrases[fix]) return phrases[fix];
    return fix.replace(/_/g, " ");
  }

  /** "72 % close — left arm higher", "" without a similarity. */
  function closeText(trial, phrases) {
    if (trial.similarity === null || trial.similarity === undefined) return "";
    const fix = fixText(trial.fix, phrases);
    // Halves rounded up, the sum server/game/trials/score.py::close_percent does on the same value.
    const percent = Words.number(Math.floor(trial.similarity * 100 + 0.5));
    return fix ? _("{percent} % close — {fix}", { percent, fix }) : _("{percent} % close", { percent });
  }

  const OUTCOME_WORDS = {
    independent_correct: _("independent correct"),
    prompted_correct: _("prompted correct"),
    incorrect: _("incorrect"),
    no_response: _("no response"),
    skipped: _("skipped"),
  };

  /** A verdict in words ("no response"); an unknown code as its plain words. */
  function outcomeText(outcome) {
    return OUTCOME_WORDS[outcome] || String(outcome || "").replace(/_/g, " ");
  }

  /**
   * Who changed the verdict and from what, in words: "was no response; changed by Ana", or
   * "set by Ana while the line played" (an override before the robot's own verdict).
   */
  function overrideText(trial) {
    if (!trial.overridden_by) return "";
    const from = trial.override_from;
    const who = trial.overridden_by;
    if (!from || from === "pending") return _("set by {who} while the line played", { who });
    return _("was {outcome}; changed by {who}", { outcome: outcomeText(from), who });
  }

  /** The attention-getters tried, in order: "called the name → waved". */
  function attentionText(trial) {
    return (trial.attention || []).map((kind) => ATTENTION[kind] || kind).join(" → ");
  }

  /**
   * The recogniser's confidence, shown for a success only: there it is the confidence of the
   * pose held. For a failed trial it is the target's best score during the window, which
   * reads as certainty next to "no response": the similarity says how close it came instead.
   */
  function confidenceText(trial) {
    if (!SUCCESSES.includes(trial.outcome)) return "—";
    return trial.confidence === null || trial.confidence === undefined
      ? "—"
      : Words.number(Number(trial.confidence), 2);
  }

  /**
   * The line of a trial, numbered from 1, with its visit when the line is played again:
   * "3", or "3 (visit 2)" (the report's words, server/reports/views.py).
   * @param {Object} trial the record.
   * @param {Object[]} trials every record of the session (any order).
   */
  function lineText(trial, trials) {
    const line = trial.line_index ?? 0;
    const same = trials.filter((t) => (t.line_index ?? 0) === line).map((t) => t.index);
    const visit = same.filter((index) => index <= trial.index).length;
    const number = line + 1;
    // As the report writes it: a line played again says which visit, the first says nothing.
    return visit > 1 ? _("{line} (visit {visit})", { line: number, visit }) : String(number);
  }

  global.TrialLog = {
    causeText, fixText, closeText, attentionText, confidenceText, lineText, overrideText,
    outcomeText,
  };
})(window);
