// The programme card of the children page: the child's targets, each one's status and since
// when, why it is not mastered yet, the criterion (a setting of the child, changed over
// PATCH /api/children/{id}) and its history, and the therapist's overrides.
// Everything over /api/children/{id}/programme; children.js shows it for the child edited.
"use strict";

const Programme = (() => {
  const el = (id) => document.getElementById(id);
  const card = el("programme");
  const overrideForm = el("override-form");
  const criterionForm = el("criterion-form");
  // The statuses in a programme's order, in the page's language.
  const STATUSES = {
    baseline: _("baseline"),
    acquisition: _("acquisition"),
    mastered: _("mastered"),
    maintenance: _("maintenance"),
  };
  const STATES = {
    in_force: _("in force"),
    withdrawn: _("withdrawn"),
    replaced: _("replaced by a newer one"),
    lapsed: _("lapsed: a later session changed the computed status"),
  };
  let childId = null;
  let shown = null;

  // The gestures' names in the page's language (GET /api/poses), once they arrive; the id
  // in words until then.
  const language = Words.language || document.body.dataset.interfaceLanguage || "en";
  let names = new Map();
  api("GET", "/api/poses").then((poses) => {
    names = new Map(poses.map((p) => [p.id, p.labels[language] || p.labels.en || p.id]));
    if (shown) {
      renderTargets(shown);
      renderOverrides(shown);
    }
  }).catch(() => {});

  function gestureName(id) {
    return names.get(id) || id.replace(/_/g, " ");
  }

  // A day as formatWhen writes it (api.js), without the time: 2026-12-22, 22/12/2026.
  function day(value) {
    return formatWhen(value).split(" ")[0];
  }

  function criterionWords(c) {
    return _("{version}: {share} % of a gesture's trials independent, at least {min} trials a session, {sessions} sessions in a row", {
      version: c.version, share: Words.number(100 * c.share), min: c.min_trials, sessions: c.sessions,
    });
  }

  // "2 of 3 sessions; last session had 3 trials, 4 needed", in the page's language.
  function whyWords(why) {
    const parts = [ngettext("{streak} of {n} session", "{streak} of {n} sessions", why.sessions, { streak: why.streak })];
    if (why.too_few) {
      parts.push(ngettext("last session had {n} trial, {min} needed", "last session had {n} trials, {min} needed", why.last_trials, { min: why.min_trials }));
    } else if (why.too_prompted) {
      parts.push(_("last session {last} % independent, {share} % needed", { last: why.last_percent, share: why.share_percent }));
    }
    return parts.join("; ");
  }

  function cell(tr, text, className) {
    const td = tr.insertCell();
    td.textContent = text;
    if (className) td.className = className;
    return td;
  }

  function renderCriteria(body) {
    const select = el("criterion");
    select.replaceChildren(...body.presets.map((c) => new Option(c.version, c.version)));
    select.value = body.criterion.version;
    el("criterion-said").textContent = criterionWords(body.criterion);
    const last = body.criteria.length - 1;
    el("criteria-history").replaceChildren(...body.criteria.map((c, i) => {
      const li = document.createElement("li");
      const from = c.since ? _("from {when}, chosen by {who}", { when: formatWhen(c.since), who: c.by }) : _("the default, from the start");
      li.textContent = `${c.version} — ${from}${i === last ? ` (${_("in force")})` : ""}`;
      if (i !== last) li.className = "past";
      return li;
    }));
  }

  function renderTargets(body) {
    el("targets-empty").hidden = body.targets.length > 0;
    el("targets").replaceChildren(...body.targets.map((t) => {
      const tr = document.createElement("tr");
      tr.dataset.gesture = t.gesture;
      cell(tr, gestureName(t.gesture));
      const status = cell(tr, STATUSES[t.shown_status] || t.shown_status, "target-status");
      if (t.override) {
        const note = document.createElement("span");
        note.className = "overridden";
        note.textContent = _("set by {who} (computed: {status})", { who: t.override.made_by, status: STATUSES[t.status] || t.status });
        note.title = t.override.reason;
        status.append(note);
      }
      cell(tr, day(t.override ? t.override.made_at : t.since), "since");
      cell(tr, t.criterion_version);
      cell(tr, t.why ? whyWords(t.why) : "—", "why");
      return tr;
    }));
    const gesture = overrideForm.elements.gesture;
    gesture.replaceChildren(...body.targets.map((t) => new Option(gestureName(t.gesture), t.gesture)));
    overrideForm.elements.status.replaceChildren(...Object.entries(STATUSES).map(([key, words]) => new Option(words, key)));
    overrideForm.hidden = body.targets.length === 0;
  }

  function renderOverrides(body) {
    if (!body.overrides.length) {
      const none = document.createElement("li");
      none.className = "muted";
      none.textContent = _("No override: every status is the one computed from the trials.");
      el("overrides").replaceChildren(none);
      return;
    }
    el("overrides").replaceChildren(...body.overrides.slice().reverse().map((o) => {
      const li = document.createElement("li");
      li.textContent = _("{gesture} set to {status} on {when} by {who}: “{reason}” — {state}", {
        gesture: gestureName(o.gesture), status: STATUSES[o.status] || o.status, when: formatWhen(o.made_at),
        who: o.made_by, reason: o.reason, state: STATES[o.state] || o.state,
      });
      if (o.state !== "in_force") li.className = "past";
      if (o.state === "in_force") {
        const withdraw = document.createElement("button");
        withdraw.type = "button";
        withdraw.textContent = _("Withdraw");
        withdraw.addEventListener("click", () => act("DELETE", `/programme/overrides/${o.id}`));
        li.append(withdraw);
      }
      return li;
    }));
  }

  async function load() {
    const asked = childId;
    try {
      const body = await api("GET", `/api/children/${asked}/programme`);
      if (asked !== childId) return; // another child was opened meanwhile
      shown = body;
      renderCriteria(body);
      renderTargets(body);
      renderOverrides(body);
      el("programme-error").textContent = "";
    } catch (err) {
      el("programme-error").textContent = String(err.message || err);
    }
  }

  async function act(method, path, data) {
    el("programme-error").textContent = "";
    try {
      // path: after the child's own address ("" is the child's record, its settings).
      await api(method, `/api/children/${childId}${path}`, data);
      await load();
      return true;
    } catch (err) {
      el("programme-error").textContent = String(err.message || err);
      return false;
    }
  }

  criterionForm.addEventListener("submit", (event) => {
    event.preventDefault();
    const version = el("criterion").value;
    if (shown && version !== shown.criterion.version) act("PATCH", "", { mastery_criterion: version });
  });

  overrideForm.addEventListener("submit", async (event) => {
    event.preventDefault();
    const data = new FormData(overrideForm);
    const done = await act("POST", "/programme/overrides", {
      gesture: data.get("gesture"), status: data.get("status"), reason: String(data.get("reason") || "").trim(),
    });
    if (done) overrideForm.elements.reason.value = "";
  });

  return {
    /** Show the programme of child ``child`` (a record of /api/children). */
    show(child) {
      childId = child.id;
      shown = null;
      el("programme-child").textContent = `${child.display_name} (${child.code})`;
      card.hidden = false;
      load();
    },
    hide() {
      childId = null;
      card.hidden = true;
    },
  };
})();
