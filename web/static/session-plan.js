// The next session's proposed plan on the set-up form (GET /api/children/{id}/plan,
// server/reports/planning.py): what it teaches, probes and ends on, and its steps, each of
// which the therapist may take out. The new session follows it unless "Follow the plan" is
// unchecked (then the rhyme is played as written). Modern JS (the laptop's page).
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

  global.ComptinePlan = { PlanCard, tally };
})(window);
