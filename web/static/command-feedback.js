// The dashboard's command feedback: a command shows at once that it was taken ("Pausing…"),
// then when it took effect (a session state that shows it, from the reply or the socket), or
// the refusal's reason. While one is pending the other commands wait (no double-submits);
// the emergency stop never waits for anything.
// Modern JS (the therapist's laptop), no build step: window.ComptineFeedback.
"use strict";

(() => {
  const line = (state) => (state && typeof state.line_index === "number" ? state.line_index + 1 : "?");

  // Per action: what it says while pending, and, given the state before and a state after,
  // whether it took effect and what to say then.
  const ACTIONS = {
    start: {
      taken: () => _("Starting…"),
      done: (before, s) => (s.status === "running" || s.status === "paused") && (
        s.status === "running" ? _("Started: the robot greets the child")
          : _("Started, but paused: a device is missing")),
    },
    pause: { taken: () => _("Pausing…"), done: (before, s) => s.status === "paused" && _("Paused") },
    resume: {
      taken: () => _("Resuming…"),
      done: (before, s) => s.status === "running" && _("Playing again: line {n}", { n: line(s) }),
    },
    repeat: {
      taken: (before) => _("Repeating line {n}…", { n: line(before) }),
      // A line played again starts with its demonstration (while paused: on Resume).
      done: (before, s) => {
        if (s.line_index !== before.line_index) return false;
        if (s.status === "paused") return _("Line {n} starts again on Resume", { n: line(s) });
        return s.phase === "demonstrate" && (s.prompt_level || 0) === 0
          && _("Line {n} starts again: the robot demonstrates it again", { n: line(s) });
      },
    },
    skip: {
      taken: (before) => _("Skipping line {n}…", { n: line(before) }),
      done: (before, s) => (s.line_index > before.line_index || s.status === "paused"
        || s.status === "ended") && _("Skipped line {n}", { n: line(before) }),
    },
    previous: {
      taken: () => _("Going back a line…"),
      done: (before, s) => s.line_index < before.line_index && _("Back to line {n}", { n: line(s) }),
    },
    stop: {
      taken: () => _("Stopping the session…"),
      done: (before, s) => s.status === "ended" && _("Session stopped"),
    },
    // The trial's own words (which trial, which verdict) are the verdict row's: these say
    // only that the server took it.
    override: { taken: () => _("Changing the verdict…"), done: () => _("Verdict changed") },
    "undo-override": { taken: () => _("Undoing the change…"), done: () => _("Change undone") },
    "emergency-stop": {
      taken: () => _("Stopping the robot…"),
      done: (before, s) => s.stop_latched && (s.robot_stop && s.robot_stop.acknowledged === false
        ? _("Stop sent, not confirmed by the robot: stop it by hand")
        : _("Robot stopped: the stop holds until you release it")),
    },
    release: {
      taken: () => _("Releasing the stop…"),
      done: (before, s) => !s.stop_latched
        && _("Stop released: the robot stays still until you press Resume"),
    },
  };

  // A reply as a state: a session's snapshot, or the robot's answer to a stop or release.
  function asState(answer) {
    if (answer && answer.session_id) return answer;
    if (answer && typeof answer.latched === "boolean") return { stop_latched: answer.latched, robot_stop: answer };
    return null;
  }

  // How long an accepted command may wait for its state before the page says so.
  const EFFECT_TIMEOUT_MS = 8000;
  // How long "Started: the robot greets the child" stays: long enough to be read, not for the
  // whole session (the session card says where it stands from then on).
  const DONE_SHOWN_MS = 6000;

  class Feedback {
    /**
     * @param {HTMLElement} status where "Pausing…" and "Paused" are written
     * @param {HTMLElement} error where a refusal's reason is written
     * @param {function(boolean, string): void} onBusy told when a command starts and stops
     *     pending, with its action
     */
    constructor(status, error, onBusy) {
      this.status = status;
      this.error = error;
      this.onBusy = onBusy;
      this.pending = null;
      this.timer = null;
    }

    /** Whether a command waits for its effect (other commands are refused meanwhile). */
    get busy() {
      return this.pending !== null;
    }

    /**
     * Run ``send`` (the REST call) for ``action``, showing what happens.
     * @param {string} action one of the keys of ACTIONS
     * @param {Object|null} before the session's state when pressed
     * @param {function(): Promise<Object|null>} send makes the call; resolves to a state
     * @param {HTMLElement} [error] where a refusal goes (the constructor's by default)
     * @returns {Promise<Object|null>} the call's answer (null when refused)
     */
    async run(action, before, send, error) {
      const spec = ACTIONS[action];
      const pending = { action, spec, before: before || {}, answered: false, error: error || this.error };
      this.pending = pending;
      this.error.textContent = "";
      pending.error.textContent = "";
      this.show(spec.taken(pending.before), "pending");
      this.onBusy(true, action);
      clearTimeout(this.timer);
      this.timer = setTimeout(() => {
        if (this.pending === pending) {
          this.finish(_("{command} no change seen yet", { command: spec.taken(pending.before) }), "late");
        }
      }, EFFECT_TIMEOUT_MS);
      try {
        const answer = await send();
        if (this.pending !== pending) return answer;
        pending.answered = true;
        // The reply is the session just after the command: it may show the effect already.
        this.settle(asState(answer));
        return answer;
      } catch (err) {
        if (this.pending === pending) {
          this.finish("", "");
          pending.error.textContent = String(err.message || err);
        }
        return null;
      }
    }

    /** A session state arrived (socket or reply): the pending command may have taken effect. */
    settle(state) {
      const pending = this.pending;
      if (!pending || !pending.answered) return;
      const text = pending.spec.done(pending.before, state || {});
      if (text) this.finish(text, "done");
    }

    finish(text, kind) {
      this.pending = null;
      clearTimeout(this.timer);
      this.show(text, kind);
      this.onBusy(false, "");
      if (kind === "done") {
        this.timer = setTimeout(() => {
          if (this.pending === null && this.status.textContent === text) this.show("", "");
        }, DONE_SHOWN_MS);
      }
    }

    show(text, kind) {
      this.status.textContent = text;
      this.status.dataset.kind = kind;
    }
  }

  window.ComptineFeedback = { Feedback, ACTIONS };
})();
