// The next session's proposed plan on the set-up form (GET /api/children/{id}/plan,
// server/reports/planning.py): what it teaches, probes and ends on, and its steps, each of
// which the therapist may take out; and where each gesture starts on the prompt ladder (from
// the child's history), which the therapist may change for this session. The new session
// follows the plan unless "Follow the plan" is unchecked (then the rhyme is played as
// written). Modern JS (the laptop's page).
"use strict";

(function (global) {
  const PURPOSES = {
    baseline: _("baseline"),
    acquisition: _("teaching"),
    probe: _("probe"),
    last: _("to end on"),
  };

  /** The plan's steps counted by purpose, in the order they first come. */
  function tally(steps) {
    const counts = new Map();
    for (const step of steps) counts.set(step.purpose, (counts.get(step.purpose) || 0) + 1);
    return [...counts.entries()].map(([purpose, n]) => ({ purpose, n }));
  }

  class PlanCard {
    /**
     * @param {HTMLElement} box the card's element (holds #plan-follow, #plan-summary, #plan-steps)
     * @param {(id: string) => string} label a gesture's name in the page's language
     */
    constructor(box, label) {
      this.box = box;
      this.label = label;
      this.proposal = null;
      this.key = null;
    }

    /** Fetch and show the plan for this child and rhyme (hidden without a child). */
    async load(childId, rhymeId) {
      const key = childId && rhymeId ? `${childId}|${rhymeId}` : null;
      if (key === this.key) return;
      this.key = key;
      this.proposal = null;
      this.box.hidden = true;
      if (!key) return;
      try {
        const query = new URLSearchParams({ rhyme_id: rhymeId });
        const proposal = await api("GET", `/api/children/${encodeURIComponent(childId)}/plan?${query}`);
        if (this.key !== key) return; // another child or rhyme was picked meanwhile
        this.proposal = proposal;
        this.render();
      } catch {
        this.box.hidden = true; // the form works without a plan: the rhyme as written
      }
    }

    /**
     * Where each gesture starts this session, as POST /api/sessions takes it, or null (no
     * proposal: the server proposes from the child's history itself).
     */
    chosenStarts() {
      if (!this.proposal) return null;
      const starts = {};
      for (const select of this.box.querySelectorAll("#plan-starts select")) {
        const rung = Number(select.value);
        const proposed = this.proposal.start_points[select.name];
        // The proposed time delay goes with the proposed rung; a rung chosen here starts
        // without one (the prompt at once).
        const delay = proposed && proposed.rung === rung ? proposed.delay_s : 0;
        if (rung > 0) starts[select.name] = { rung, delay_s: delay };
      }
      return starts;
    }

    /** The plan the new session plays, or null (none, or not followed). */
    chosen() {
      if (!this.proposal || !this.box.querySelector("#plan-follow").checked) return null;
      return this.proposal.plan;
    }

    remove(index) {
      const { plan, steps } = this.proposal;
      if (plan.steps.length <= 1) return; // a plan keeps one step at least
      plan.steps.splice(index, 1);
      steps.splice(index, 1);
      this.render();
    }

    render() {
      const { plan, steps } = this.proposal;
      this.box.hidden = false;
      const parts = tally(steps).map((t) => _("{n} {purpose}", {
        n: t.n, purpose: PURPOSES[t.purpose] || t.purpose,
      }));
      const minutes = Math.round(plan.cap_s / 60);
      const last = steps[steps.length - 1];
      this.box.querySelector("#plan-summary").textContent = ngettext(
        "{n} trial, at most {minutes} min: {parts}; the last on {gesture}.",
        "{n} trials, at most {minutes} min: {parts}; the last on {gesture}.",
        steps.length, { minutes, parts: parts.join(", "), gesture: this.label(last.pose_id) },
      );
      this.renderStarts(steps);
      const list = this.box.querySelector("#plan-steps");
      list.replaceChildren(...steps.map((step, i) => {
        const li = document.createElement("li");
        li.textContent = `${this.label(step.pose_id)} — ${PURPOSES[step.purpose] || step.purpose} `;
        const out = document.createElement("button");
        out.type = "button";
        out.className = "link";
        out.textContent = _("take out");
        out.setAttribute("aria-label", _("Take out step {n}", { n: i + 1 }));
        out.addEventListener("click", () => this.remove(i));
        out.disabled = steps.length <= 1;
        li.append(out);
        return li;
      }));
    }
  }

  /** The prompt ladder's levels by number, as the dashboard's ladder names them. */
  function levels() {
    return [...document.querySelectorAll("#rungs li[data-level]")].map((li) => ({
      number: Number(li.dataset.level), name: li.dataset.name,
    }));
  }

  PlanCard.prototype.renderStarts = function renderStarts(steps) {
    const gestures = [...new Set(steps.map((s) => s.pose_id))];
    const starts = this.proposal.start_points;
    const list = this.box.querySelector("#plan-starts");
    list.replaceChildren(...gestures.map((id) => {
      const label = document.createElement("label");
      const select = document.createElement("select");
      select.name = id;
      for (const level of levels()) select.append(new Option(`${level.number} ${level.name}`, level.number));
      select.value = String(starts[id] ? starts[id].rung : 0);
      // Each word on its own line: the catalogue's gathering misses a call inside another's.
      const waits = _("waits {seconds} s first", { seconds: starts[id] ? starts[id].delay_s : 0 });
      const delay = starts[id] && starts[id].delay_s ? ` (${waits})` : "";
      label.append(`${this.label(id)}${delay} `, select);
      return label;
    }));
  };

  global.ComptinePlan = { PlanCard, tally };
})(window);
