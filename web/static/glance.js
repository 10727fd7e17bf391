// The session at a glance: its timer (time played, paused time apart) and its running score,
// for the dashboard's session panel and command bar. Modern JS (the therapist's laptop), no
// build step: window.ComptineGlance.
"use strict";

(() => {
  /** "4:05" (or "1:02:03") for a number of seconds. */
  function clock(seconds) {
    const s = Math.max(0, Math.floor(seconds));
    const h = Math.floor(s / 3600);
    const mm = String(Math.floor((s % 3600) / 60));
    const ss = String(s % 60).padStart(2, "0");
    return h ? `${h}:${mm.padStart(2, "0")}:${ss}` : `${mm}:${ss}`;
  }

  /**
   * The timer as of now, from a state's ``timer`` and when that state arrived.
   * @param {{played_s: number, paused_s: number, counting: ?string}} timer
   * @param {number} receivedAt Date.now() when the state arrived
   * @returns {{played: number, paused: number, counting: ?string}} seconds
   */
  function elapsed(timer, receivedAt) {
    const t = timer || { played_s: 0, paused_s: 0, counting: null };
    const since = Math.max(0, (Date.now() - receivedAt) / 1000);
    return {
      played: t.played_s + (t.counting === "played" ? since : 0),
      paused: t.paused_s + (t.counting === "paused" ? since : 0),
      counting: t.counting,
    };
  }

  /**
   * "3 of 4 trials correct (2 independent), 1 skipped": the state's score, which the server
   * counts from the trial records as the reports do (server/game/trials/score.py). A skipped
   * line gave no opportunity: counted apart, left out of the share.
   * @param {?{counts: Object<string, number>, scored: number, correct: number}} score
   */
  function scoreText(score) {
    let text = _("no trial scored yet");
    if (score && score.scored) {
      const independent = score.counts.independent_correct || 0;
      text = score.correct
        ? ngettext(
          "{correct} of {n} trial correct ({independent} independent)",
          "{correct} of {n} trials correct ({independent} independent)",
          score.scored, { correct: score.correct, independent },
        )
        : ngettext("{correct} of {n} trial correct", "{correct} of {n} trials correct",
          score.scored, { correct: score.correct });
    }
    const skipped = score ? score.counts.skipped || 0 : 0;
    return skipped
      ? ngettext("{score}, {n} skipped", "{score}, {n} skipped", skipped, { score: text })
      : text;
  }

  window.ComptineGlance = { clock, elapsed, scoreText };
})();
