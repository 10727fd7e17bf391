// The therapist's dashboard: session setup, live state, skeleton, scores, trials, commands.
// Modern JS (a laptop browser), no build step. Commands go over REST so each gets its answer
// (a 409 says why an action makes no sense now); live events come over /ws/dashboard.
"use strict";

const $ = (id) => document.getElementById(id);
const body = document.body;
const allowImages = body.dataset.allowImages === "true";

const OUTCOMES = ["independent_correct", "prompted_correct", "incorrect", "no_response", "skipped"];

// The verdicts in words (the codes are the server's); a code not listed reads as its words.
const OUTCOME_TEXT = {
  independent_correct: _("independent correct"), prompted_correct: _("prompted correct"),
  incorrect: _("incorrect"), no_response: _("no response"), skipped: _("skipped"),
};

function outcomeText(outcome) {
  return OUTCOME_TEXT[outcome] || String(outcome || "").replace(/_/g, " ");
}

const ui = {
  state: null,
  rhymes: [],
  poses: [],
  fixes: {}, // fix key -> language -> the robot's sentence (the pose library's table)
  trials: new Map(),
  muted: localStorage.getItem("comptine.muted") === "1",
  overrideOpen: false,
  // The trial the verdict row was opened on: its verdict lands there whatever the game does
  // meanwhile (the next line is never cut short by a verdict meant for the last).
  overrideTrial: null,
  lastOverride: null, // the trial whose verdict was just changed: what Undo undoes
  figure: new window.PepperFigure($("robot")),
  // The next session's proposed plan, for the child and rhyme picked (session-plan.js).
  plan: new window.ComptinePlan.PlanCard($("plan-box"), (id) => poseLabel(id)),
  lastObservation: 0,
  stateAt: Date.now(), // when the last state arrived (the timer counts on from there)
};

// "Pausing…", then "Paused" (or the refusal): command-feedback.js.
const feedback = new window.ComptineFeedback.Feedback(
  $("command-status"), $("command-error"), (busy, action) => setBusy(busy, action),
);

// ---------------------------------------------------------------- REST

function showError(id, err) {
  $(id).textContent = err ? String(err.message || err) : "";
  if (err) setTimeout(() => { if ($(id).textContent === String(err.message || err)) $(id).textContent = ""; }, 6000);
}

// ---------------------------------------------------------------- setup form

async function loadLibrary() {
  try {
    const [rhymes, errors, poses, fixes] = await Promise.all([
      api("GET", "/api/rhymes"), api("GET", "/api/rhymes/errors"), api("GET", "/api/poses"),
      api("GET", "/api/poses/fixes"),
    ]);
    ui.rhymes = rhymes;
    ui.poses = poses;
    ui.fixes = fixes;
    const select = $("rhyme-select");
    select.replaceChildren(...rhymes.map((r) => new Option(`${r.title} (${r.language})`, r.id)));
    if (rhymes.some((r) => r.id === "mains-en-lair")) select.value = "mains-en-lair";
    select.addEventListener("change", fillLanguages);
    fillLanguages();
    $("refused").replaceChildren(...errors.map((e) => {
      const li = document.createElement("li");
      li.textContent = _("Refused {rhyme}: {reason}", { rhyme: e.rhyme_id || e.file, reason: e.message });
      return li;
    }));
    renderScores(ui.lastScores || null);
    renderInterrupted();
    // The pose names arrived after the first state and trials, maybe: show them by name.
    if (ui.state) onState(ui.state);
    if (ui.trialsFor) loadTrials(ui.trialsFor);
  } catch (err) {
    showError("setup-error", err);
  }
}

function fillLanguages() {
  const rhyme = ui.rhymes.find((r) => r.id === $("rhyme-select").value);
  const langs = rhyme ? (rhyme.languages && rhyme.languages.length ? rhyme.languages : [rhyme.language]) : [];
  $("language-select").replaceChildren(...langs.map((l) => new Option(`${languageName(l)} (${l})`, l)));
  const child = ui.children && ui.children.get($("setup").child_id.value);
  const own = child && child.preferred_language;
  if (own && langs.includes(own)) $("language-select").value = own;
  warnAboutRhyme(rhyme, child, langs);
  showRhymeFacts(rhyme);
  ui.plan.load(child ? String(child.id) : null, rhyme ? rhyme.id : null);
}

// What the picked rhyme asks of the child before it is chosen: how long it is, how many of
// its lines are movements, its gestures by name, its level and how long the robot takes to
// sing it; for a child on record, which of its gestures would be new to them.
function showRhymeFacts(rhyme) {
  if (!rhyme) {
    $("rhyme-facts").textContent = "";
    $("rhyme-source").textContent = "";
    return;
  }
  // Each word on its own line: the catalogue's gathering misses a call inside another's.
  const lines = ngettext("{n} line", "{n} lines", rhyme.line_count);
  const movements = ngettext("{n} movement", "{n} movements", rhyme.movement_count || 0);
  const gestures = (rhyme.gestures || []).map(poseLabel).join(", ");
  const level = _("level {level} of 3", { level: rhyme.level });
  const sung = _("sung and shown in about {seconds} s", { seconds: Math.round(rhyme.shown_s || 0) });
  let text = _("{lines} · {movements} · {level} · {sung}: {gestures}", { lines, movements, level, sung, gestures });
  const child = ui.children && ui.children.get($("setup").child_id.value);
  const fits = child && ui.fits.get(String(child.id));
  const fit = fits && fits.get(rhyme.id);
  if (fit) {
    const fresh = fit.new_gestures;
    const newToChild = fresh.length
      ? ngettext("{n} new to {child}: {gestures}.", "{n} new to {child}: {gestures}.", fresh.length,
        { child: child.display_name, gestures: fresh.map(poseLabel).join(", ") })
      : _("{child} has met every one of them.", { child: child.display_name });
    text = _("{facts}. {new}", { facts: text, new: newToChild });
  }
  $("rhyme-facts").textContent = text;
  $("rhyme-source").textContent = _("Text: {source}", { source: rhyme.source });
}

// A language by its own name ("Français"), as every language menu names it; its code where the
// browser does not know it.
function languageName(code) {
  try {
    const name = new Intl.DisplayNames([code], { type: "language" }).of(code);
    return name && name !== code ? name.charAt(0).toLocaleUpperCase(code) + name.slice(1) : code;
  } catch {
    return code;
  }
}

// A rhyme the picked child would not understand, or one with too few lines to be a session,
// is said before Start (the form still lets the therapist choose it).
function warnAboutRhyme(rhyme, child, langs) {
  const notes = [];
  const own = child && child.preferred_language;
  if (rhyme && own && !langs.includes(own)) {
    notes.push(_("{rhyme} is sung in {languages}; {child}'s language is {language}.", {
      rhyme: rhyme.title, languages: langs.join(", "), child: child.display_name, language: own,
    }));
  }
  if (rhyme && rhyme.line_count < 2) {
    notes.push(ngettext("{rhyme} has {n} line only.", "{rhyme} has {n} lines only.", rhyme.line_count,
      { rhyme: rhyme.title }));
  }
  $("rhyme-warning").textContent = notes.join(" ");
  $("rhyme-warning").hidden = notes.length === 0;
}

async function startSession(fields) {
  showError("setup-error", null);
  if (feedback.busy) return;
  if ((await askOverInterrupted()) !== "start") return;
  const started = await feedback.run("start", null, async () => {
    const created = await api("POST", "/api/sessions", fields);
    return api("POST", `/api/sessions/${created.session_id}/start`);
  }, $("setup-error"));
  if (started) {
    onState(started);
    loadTrials(started.session_id);
  }
}

$("setup").addEventListener("submit", (event) => {
  event.preventDefault();
  const form = new FormData($("setup"));
  startSession({
    child_id: form.get("child_id") ? Number(form.get("child_id")) : null,
    child_name: String(form.get("child_name") || "").trim(),
    rhyme_id: form.get("rhyme_id"),
    language: form.get("language") || null,
    response_window_s: Number(form.get("response_window_s")),
    hold_s: Number(form.get("hold_s")),
    allow_base_turn: form.get("allow_base_turn") === "on",
    plan: form.get("child_id") ? ui.plan.chosen() : null,
    start_points: form.get("child_id") ? ui.plan.chosenStarts() : null,
  });
});


// Children's records: picking one fills the name and the child's own timings (the server's
// defaults where the child has none); the session is then filed under the child.
async function loadChildren() {
  try {
    const children = await api("GET", "/api/children");
    ui.children = new Map(children.map((c) => [String(c.id), c]));
    const select = $("child-select");
    const picked = select.value;
    select.replaceChildren(select.options[0], ...children.map((c) => new Option(`${c.display_name} (${c.code})`, c.id)));
    select.value = ui.children.has(picked) ? picked : "";
  } catch (err) {
    showError("setup-error", err);
  }
}

$("child-select").addEventListener("change", () => {
  const form = $("setup");
  const child = ui.children && ui.children.get(form.child_id.value);
  if (!child) return;
  form.child_name.value = child.display_name;
  const timing = (name) => (child[name] === null ? form[name].defaultValue : child[name]);
  form.response_window_s.value = timing("response_window_s");
  form.hold_s.value = timing("hold_s");
  fillLanguages(); // the child's own language where the rhyme has it, a warning where not
  loadFits(form.child_id.value);
});

// Each rhyme against a child, by child id then rhyme id (GET /api/rhymes?child_id=): the
// gestures they have been scored on before, so the form names the ones that would be new.
ui.fits = new Map();

async function loadFits(childId) {
  if (!childId || ui.fits.has(childId)) return;
  try {
    const rhymes = await api("GET", `/api/rhymes?child_id=${encodeURIComponent(childId)}`);
    ui.fits.set(childId, new Map(rhymes.map((r) => [r.id, r.for_child])));
  } catch {
    return; // the facts say nothing of it; the form works as before
  }
  fillLanguages();
}

// Sessions the server stopped mid-play: "Resume" makes the same session live again at its
// next line (its trials and time kept) and starts it.
function renderInterrupted() {
  const open = ui.interrupted || [];
  $("resumable").hidden = open.length === 0;
  $("interrupted-list").replaceChildren(...open.map((s) => {
    const li = document.createElement("li");
    const who = s.child_code ? `${s.child_name} (${s.child_code})` : s.child_name;
    const when = formatWhen(s.started_at || s.created_at);
    // The rhyme by its title once the library has arrived (the two load side by side).
    const rhyme = (ui.rhymes || []).find((r) => r.id === s.rhyme_id);
    li.append(ngettext(
      "{who} — {rhyme}, {n} trial, stopped at line {line} of {lines}, {when}",
      "{who} — {rhyme}, {n} trials, stopped at line {line} of {lines}, {when}",
      s.trial_count,
      { who, rhyme: rhyme ? rhyme.title : s.rhyme_id, line: s.line_index + 1, lines: s.line_count, when },
    ), " ");
    const button = document.createElement("button");
    button.type = "button";
    button.className = "primary";
    button.textContent = _("Resume");
    button.dataset.resume = s.session_id;
    button.addEventListener("click", () => resumeStored(s.session_id, button));
    li.append(button);
    return li;
  }));
}

async function loadInterrupted() {
  try {
    const stored = await api("GET", "/api/history?status=interrupted&limit=10");
    ui.interrupted = stored.filter((s) => !s.resumed_by && s.line_index < s.line_count);
    renderInterrupted();
  } catch (err) {
    showError("resume-error", err);
  }
}

// Starting a session while an interrupted one waits asks first: Resume is the way on, a
// new session (or the one set up) only if the therapist says so. "start", "resume" or "".
function askOverInterrupted() {
  const open = ui.interrupted || [];
  if (!open.length) return Promise.resolve("start");
  const first = open[0];
  const rhyme = (ui.rhymes || []).find((r) => r.id === first.rhyme_id);
  $("interrupted-text").textContent = _(
    "{child}'s session ({rhyme}) stopped at line {line} of {lines}. Resume it at its next line, or start the other session anyway?",
    {
      child: first.child_name, rhyme: rhyme ? rhyme.title : first.rhyme_id,
      line: first.line_index + 1, lines: first.line_count,
    },
  );
  $("interrupted-resume").textContent = _("Resume {child}'s session", { child: first.child_name });
  const dialog = $("interrupted-dialog");
  dialog.returnValue = "";
  dialog.showModal();
  return new Promise((resolve) => {
    dialog.addEventListener("close", () => {
      const choice = dialog.returnValue;
      if (choice === "resume") {
        const button = document.querySelector(`#interrupted-list [data-resume="${first.session_id}"]`);
        if (button) resumeStored(first.session_id, button);
        resolve("resume");
      } else {
        resolve(choice === "start" ? "start" : "");
      }
    }, { once: true });
  });
}

async function resumeStored(storedId, button) {
  showError("resume-error", null);
  button.disabled = true;
  try {
    const created = await api("POST", `/api/history/${storedId}/resume`);
    const started = await api("POST", `/api/sessions/${created.session_id}/start`);
    onState(started);
    loadTrials(created.session_id);
  } catch (err) {
    showError("resume-error", err);
  } finally {
    loadInterrupted();
  }
}

// ---------------------------------------------------------------- commands

const sessionId = () => (ui.state && ui.state.session_id) || null;

async function command(action, data) {
  const id = sessionId();
  // One command at a time (no double-submits); the emergency stop never waits.
  if (feedback.busy && action !== "emergency-stop") return;
  // The stop goes over the open socket too, first: the server takes it there ahead of
  // everything (server/api/routes/ws.py), even when a new request would be refused (a flood of
  // connections, the login ended). The request below then brings the robot's answer.
  if (action === "emergency-stop" && socket) socket.send("command", { action: "emergency-stop" });
  if (action === "emergency-stop" && !id) {
    const report = await feedback.run(action, ui.state, () => api("POST", "/api/robot/emergency-stop"));
    if (report) showStop(report);
    return;
  }
  if (!id) {
    showError("command-error", new Error(_("No session: start one first.")));
    return;
  }
  // While latched nothing but the release does anything (the keys included); the server
  // refuses it too. A verdict is data: the server says whether it may land (it may not end
  // the trial in progress).
  const data_only = action === "override" || action === "undo-override";
  if (ui.state && ui.state.stop_latched && action !== "emergency-stop" && !data_only) {
    showError("command-error", new Error(_("The emergency stop is on: release it first.")));
    return;
  }
  const state = await feedback.run(action, ui.state, () => api("POST", `/api/sessions/${id}/${action}`, data));
  if (state && state.session_id) onState(state);
  if (state && state.robot_stop) showStop(state.robot_stop);
  return state;
}

// The button that shows a pending command (Pause and Resume share one).
function buttonOf(action) {
  if (action === "pause" || action === "resume") return $("btn-pause");
  if (action === "release") return $("release-stop");
  return document.querySelector(`#commands [data-action="${action}"]`);
}

// While a command is pending the others wait; the emergency stop stays enabled.
function setBusy(busy, action) {
  document.querySelectorAll("#commands .buttons button, #release-stop, #start-session, #override button")
    .forEach((button) => { button.disabled = busy; });
  document.querySelectorAll("button.pending").forEach((button) => button.classList.remove("pending"));
  const pressed = busy ? buttonOf(action) : null;
  if (pressed) pressed.classList.add("pending");
  if (!busy && ui.state) showLatch(ui.state);
}

// ---------------------------------------------------------------- the latched stop

// Whether the robot answered the last stop (false: "stop it by hand").
ui.stopAcknowledged = true;

function showStop(report) {
  if (report && typeof report.acknowledged === "boolean") ui.stopAcknowledged = report.acknowledged;
  if (ui.state) showLatch(ui.state);
}

function showLatch(state) {
  const latched = Boolean(state.stop_latched);
  const unreachable = !ui.stopAcknowledged
    || Boolean(state.alert && state.alert.kind === "robot_unreachable");
  document.body.classList.toggle("latched", latched);
  // The robot drawing's "STOP" says the latch, not a cut of a pause or a skip.
  if (ui.figure.stopped !== latched) {
    ui.figure.stopped = latched;
    ui.figure.draw();
  }
  $("stop-banner").hidden = !latched;
  $("stop-title").textContent = unreachable
    ? _("ROBOT UNREACHABLE — stop it by hand (emergency stop not confirmed)")
    : _("EMERGENCY STOP — the robot is stopped");
  $("stop-text").textContent = unreachable
    ? _("The robot did not confirm the stop: it may still move. Use its own stop or hold it, then release here.")
    : _("Nothing moves or speaks until you release the stop. Check the child and the robot first.");
  const release = _("Release the emergency stop first");
  // Start is for a session made but not started: once it has played, the bar says why not.
  const played = ["running", "paused", "ended"].includes(state.status);
  const start = document.querySelector('#commands [data-action="start"]');
  start.disabled = latched || feedback.busy || played;
  start.title = latched ? release
    : state.status === "ended" ? _("This session has ended: start the next one from the form")
    : played ? _("This session is already playing") : "";
  $("btn-pause").disabled = latched || feedback.busy;
  $("btn-pause").title = latched ? release : "";
  // Every other control too: only the release (and the stop itself) stays.
  document.querySelectorAll('#commands .buttons [data-action]:not([data-action="start"]):not(#btn-pause), #override button, #start-session')
    .forEach((button) => {
      button.disabled = latched || feedback.busy;
      button.title = latched ? release : "";
    });
  // An ended session has nothing left to control: its report is what comes next.
  const ended = state.status === "ended" && Boolean(state.session_id);
  if (ended) {
    for (const action of ["pause-resume", "repeat", "previous", "skip", "override-menu", "stop"]) {
      const button = document.querySelector(`#commands [data-action="${action}"]`);
      button.disabled = true;
      button.title = _("This session has ended: start the next one from the form");
    }
  }
  // Nothing before the first line (its key still answers why, as the server does).
  const previous = document.querySelector('#commands [data-action="previous"]');
  if (!latched && !ended && state.session_id && (state.line_index || 0) === 0) {
    previous.disabled = true;
    previous.title = _("This is the first line");
  }
  const report = $("report-link");
  report.hidden = !ended || state.private === true;
  if (ended) report.href = `/reports/sessions/${encodeURIComponent(state.session_id)}`;
  // A session of a child not shared with this account: Pause and Stop only (the server
  // refuses the rest too); its own therapist resumes it.
  if (state.private === true && state.session_id) {
    const mine = _("Not your session: only Pause and Stop");
    for (const action of ["start", "repeat", "previous", "skip", "override-menu"]) {
      const button = document.querySelector(`#commands [data-action="${action}"]`);
      if (button) { button.disabled = true; button.title = mine; }
    }
    if (isPaused(state)) {
      $("btn-pause").disabled = true;
      $("btn-pause").title = _("Not your session: its therapist resumes it");
    }
  }
  const why = $("paused-why");
  const reasons = state.paused_reasons || [];
  why.hidden = state.status !== "paused" || !reasons.length;
  why.textContent = _("Paused: {reasons}", { reasons: reasons.map((r) => PAUSE_TEXT[r] || r).join(", ") });
}

const PAUSE_TEXT = {
  emergency: _("emergency stop (release it, then resume)"), therapist: _("waiting for you to resume"),
  camera: _("camera lost"), robot: _("robot lost (resume once it is back)"),
  robot_error: _("robot error (resume to play the line again)"), absence: _("child out of view"),
  error: _("internal error"),
};

// The release names the stop the therapist saw when they opened the dialog: a stop pressed
// again since (another page, the watchdog) is not released by it.
async function releaseStop(stopId) {
  if (feedback.busy) return;
  const answer = await feedback.run("release", ui.state,
    () => api("POST", "/api/robot/release", { stop_id: stopId }));
  if (answer) ui.stopAcknowledged = true;
}

$("release-stop").addEventListener("click", () => {
  ui.releasing = ui.state ? ui.state.stop_id : null;
  $("release-dialog").showModal();
});
$("release-dialog").addEventListener("close", () => {
  if ($("release-dialog").returnValue === "release") releaseStop(ui.releasing);
});

/**
 * Paused is the session's status: once resumed, the phase still says "paused" until the
 * robot has rested and the script plays again (seconds), and the button must already offer
 * Pause then.
 */
function isPaused(state) {
  return Boolean(state) && state.status === "paused";
}

function phaseText(state) {
  if (state.phase === "paused" && !isPaused(state)) return _("resuming");
  return PHASE_TEXT[state.phase] || state.phase || "—";
}

// A double press of Pause is one press: the second, landing after the first took effect,
// would resume at once what the therapist just paused.
const TOGGLE_AGAIN_MS = 400;
let lastToggle = -Infinity;

function pauseOrResume() {
  const now = performance.now();
  if (now - lastToggle < TOGGLE_AGAIN_MS) return;
  lastToggle = now;
  command(isPaused(ui.state) ? "resume" : "pause");
}

// Ending a session cannot be undone: the therapist says so first (an accidental click in
// the row of controls used to end it at once).
function stopSession() {
  const s = ui.state;
  const asked = s && !s.private && s.child_name
    ? _("End the session with {child} now?", { child: s.child_name }) : _("End the session now?");
  const left = s && typeof s.line_count === "number" && typeof s.line_index === "number"
    ? s.line_count - s.line_index : 0;
  const lines = left > 0
    ? ngettext("The {n} line not played yet will not be played.",
      "The {n} lines not played yet will not be played.", left)
    : "";
  // A dialog of the page's own, as the release's: the browser's confirm looked like an error.
  $("stop-session-text").textContent = [asked, lines, _("It cannot be resumed.")].filter(Boolean).join(" ");
  const dialog = $("stop-session-dialog");
  dialog.returnValue = "";
  dialog.addEventListener("close", () => { if (dialog.returnValue === "end") command("stop"); }, { once: true });
  dialog.showModal();
}

// The trial the verdict row opens on with O: the one in progress, else the last recorded.
function currentTrial() {
  const s = ui.state;
  if (s && typeof s.trial_index === "number") {
    return { index: s.trial_index, line_index: s.line_index, words: s.line ? s.line.words : "", live: true };
  }
  const last = [...trialRecords.keys()].sort((a, b) => b - a)[0];
  return last === undefined ? null : trialTarget(trialRecords.get(last));
}

function trialTarget(trial) {
  return { index: trial.index, line_index: trial.line_index, words: poseLabel(trial.pose_id), live: false };
}

// "Verdict for trial 3 — line 2, «Les mains en l'air» (in progress, opened 10:07:31)".
function targetText(target) {
  const values = {
    trial: target.index + 1, line: target.line_index + 1, words: target.words, time: formatTime(new Date()),
  };
  return target.live
    ? _("Verdict for trial {trial} — line {line}, «{words}» (in progress, opened {time}); keys 1–5:", values)
    : _("Verdict for trial {trial} — line {line}, «{words}» (recorded, opened {time}); keys 1–5:", values);
}

function toggleOverride(open, target) {
  const opening = open === undefined ? !ui.overrideOpen : open;
  ui.overrideOpen = opening;
  if (opening) {
    ui.overrideTrial = target || currentTrial();
    if (!ui.overrideTrial) {
      ui.overrideOpen = false;
      showError("command-error", new Error(_("No trial yet: the verdict row opens once a line is played.")));
    } else {
      $("override-target").textContent = targetText(ui.overrideTrial);
      $("override-reason").value = "";
    }
  } else {
    ui.overrideTrial = null;
  }
  $("override").hidden = !ui.overrideOpen;
}

async function override(outcome) {
  const target = ui.overrideTrial;
  if (!target) return;
  const reason = $("override-reason").value.trim();
  toggleOverride(false);
  const data = { outcome, trial: target.index };
  if (reason) data.reason = reason;
  const state = await command("override", data);
  if (state) {
    showOverrideDone(target, _("Trial {trial} (line {line}) set to {outcome}", {
      trial: target.index + 1, line: target.line_index + 1, outcome: outcomeText(outcome),
    }));
  }
}

function showOverrideDone(target, text) {
  ui.lastOverride = target;
  $("override-done-text").textContent = text;
  $("override-undo").hidden = false;
  $("override-done").hidden = false;
}

async function undoOverride() {
  const target = ui.lastOverride;
  if (!target) return;
  const state = await command("undo-override", { trial: target.index });
  if (state) {
    $("override-done-text").textContent = _("Trial {trial}: change undone", { trial: target.index + 1 });
    $("override-undo").hidden = true;
    ui.lastOverride = null;
  }
}

$("override-close").addEventListener("click", () => toggleOverride(false));
$("override-undo").addEventListener("click", undoOverride);
$("override-done-close").addEventListener("click", () => {
  $("override-done").hidden = true;
  ui.lastOverride = null;
});

document.querySelectorAll("#commands [data-action]").forEach((button) => {
  button.addEventListener("click", () => {
    const action = button.dataset.action;
    if (action === "pause-resume") pauseOrResume();
    else if (action === "override-menu") toggleOverride();
    else if (action === "stop") stopSession();
    else if (action === "start") askOverInterrupted().then((choice) => { if (choice === "start") command("start"); });
    else command(action);
  });
});
document.querySelectorAll("#override [data-outcome]").forEach((button) => {
  button.addEventListener("click", () => override(button.dataset.outcome));
});

document.addEventListener("keydown", (event) => {
  if (event.key === "Escape") { // always, even while typing: it stops the robot, and only that
    event.preventDefault();
    command("emergency-stop");
    return;
  }
  const tag = (event.target && event.target.tagName) || "";
  if (["INPUT", "SELECT", "TEXTAREA"].includes(tag) || event.ctrlKey || event.metaKey || event.altKey) return;
  const key = event.key.length === 1 ? event.key.toLowerCase() : event.key;
  if (ui.overrideOpen && key >= "1" && key <= "5") {
    override(OUTCOMES[Number(key) - 1]);
  } else if (key === " ") {
    pauseOrResume();
  } else if (key === "r") {
    command("repeat");
  } else if (key === "s" || key === "ArrowRight") {
    command("skip");
  } else if (key === "ArrowLeft") {
    command("previous");
  } else if (key === "o") {
    toggleOverride();
  } else {
    return;
  }
  event.preventDefault();
});

// ---------------------------------------------------------------- live state

const PHASE_TEXT = {
  idle: _("idle"), intro: _("greeting"), demonstrate: _("robot demonstrates"),
  respond: _("waiting for the child"), prompt: _("prompting"), praise: _("praise"),
  between: _("between lines"), paused: _("paused"), ended: _("ended"),
};

// The session's statuses (server/game/session/state.py), as the therapist reads them.
const STATUS_TEXT = {
  idle: _("idle"), ready: _("ready"), running: _("running"), paused: _("paused"), ended: _("ended"),
};

// The attention-getters of server/game/session/getters.py, as the therapist reads them.
const ATTENTION_TEXT = {
  name: _("called the name"), wave: _("waved"), sound: _("a sound"), turn: _("turned toward the child"),
};

function onState(state) {
  ui.state = state;
  ui.stateAt = Date.now();
  // Seconds left in the response window, counted from when the snapshot arrived.
  const left = state.remaining_s;
  ui.deadlineAt = typeof left === "number" ? Date.now() / 1000 + left : null;
  const active = Boolean(state.session_id);
  const status = statusText(state);
  // The page is arranged by the moment (dashboard.css): before a session the form comes
  // first; once one is set up, plays or has ended, the session card does, and while it
  // plays the form for the next one waits out of the way.
  document.body.dataset.moment = !active ? "before"
    : state.status === "ready" ? "ready" : state.status === "ended" ? "after" : "during";
  $("session-status").textContent = status;
  $("bar-status").textContent = status;
  // A session of a child not shared with this account: where it stands, never who plays.
  const hidden = active && state.private === true;
  const who = hidden ? _("another therapist's child") : state.child_name;
  $("session-who").textContent = !active ? _("No session.")
    : hidden ? _("A session with a child not shared with you: Pause and Stop still work.")
      : `${state.child_name} — ${state.rhyme_title || state.rhyme_id} (${state.language})`;
  // The child's notes (what helps them), from their record, while their session is shown.
  const record = !hidden && state.child_id != null && ui.children ? ui.children.get(String(state.child_id)) : null;
  $("child-notes").textContent = record && record.notes ? _("Notes: {notes}", { notes: record.notes }) : "";
  $("child-notes").hidden = !(record && record.notes);
  const line = state.line || null;
  $("line-counter").textContent = lineText(state);
  $("bar-line").textContent = active ? `${who} · ${lineText(state, true)}` : _("no session");
  $("line-words").textContent = line ? line.words : "";
  $("line-pose").textContent = line ? poseLabel(line.pose_id) : "—";
  const pic = $("line-picture");
  // An ended session shows no line any more: its last picture would read as the next one.
  const over = state.status === "ended";
  pic.hidden = over || !(line && line.picture_url);
  if (line && line.picture_url && pic.getAttribute("src") !== line.picture_url) pic.src = line.picture_url;
  pic.classList.toggle("highlight", Boolean(state.highlight));
  $("phase").textContent = finished(state) && state.status !== "ended"
    ? _("saying goodbye") : phaseText(state);
  const rungs = document.querySelectorAll("#rungs li");
  // Rungs past the last named level repeat it (server/game/prompting/prompts.py).
  const rung = Math.min(state.prompt_level || 0, rungs.length - 1);
  rungs.forEach((li) => {
    const level = Number(li.dataset.level);
    li.classList.toggle("done", active && level < rung);
    li.classList.toggle("current", active && level === rung);
  });
  const tried = active && Array.isArray(state.attention) ? state.attention : [];
  $("attention-tried").hidden = tried.length === 0;
  $("attention-tried").textContent = _("Attention-getters on this line: {getters}", {
    getters: tried.map((k) => ATTENTION_TEXT[k] || k).join(", "),
  });
  setPill("pill-robot", state.robot_connected);
  setPill("pill-camera", state.camera_connected);
  $("btn-pause").firstChild.textContent = (isPaused(state) ? _("Resume") : _("Pause")) + " ";
  showBanner(state);
  showLatch(state);
  renderScores(ui.lastScores || null);
  renderGlance();
  renderLikeness(state.likeness || null);
  if (active && !hidden && ui.trialsFor !== state.session_id) loadTrials(state.session_id);
  // A new session's alerts start afresh: the earlier sessions' would pile up above them.
  if (active && ui.alertsFor !== state.session_id) {
    if (ui.alertsFor) $("alerts").replaceChildren();
    ui.alertsFor = state.session_id;
  }
  if (hidden) hideChild();
  // The last command's word ("Playing again: line 5") is stale once the session is over.
  const ended = state.status === "ended" && active;
  // (A Stop the therapist gave says so itself: "Session stopped".)
  if (ended && !ui.sawEnd && !feedback.busy) {
    $("command-status").textContent = _("The session has ended");
  }
  ui.sawEnd = ended;
  feedback.settle(state);
}

// ---------------------------------------------------------------- at a glance

// The timer (played, paused apart), the running score and the next line: glance.js.
function renderGlance() {
  const s = ui.state;
  const active = Boolean(s && s.session_id);
  const G = window.ComptineGlance;
  let timer = "—";
  let barTimer = "";
  if (active && s.timer && (s.timer.played_s || s.timer.paused_s || s.timer.counting)) {
    const t = G.elapsed(s.timer, ui.stateAt);
    const times = { played: G.clock(t.played), paused: G.clock(t.paused) };
    timer = t.paused >= 1 ? _("{played} played, {paused} paused", times) : _("{played} played", times);
    barTimer = t.paused >= 1 ? _("{played} played ({paused} paused)", times) : _("{played} played", times);
  }
  const score = active ? G.scoreText(s.score) : "—";
  const nextPose = s && s.next_line ? poseLabel(s.next_line.pose_id) : "";
  const next = active && s.status === "ended" ? "—" : active && s.next_line
    ? s.next_line.words + (nextPose !== s.next_line.words ? ` (${nextPose})` : "")
    : active && s.line ? _("none: this is the last line") : "—";
  $("session-timer").textContent = timer;
  $("session-score").textContent = score;
  $("next-line").textContent = next;
  $("bar-glance").textContent = active ? [barTimer, score, s.next_line ? _("next: {words}", { words: s.next_line.words }) : ""]
    .filter(Boolean).join(" · ") : "";
  // A session made but not started (the demo, or a resumed one) waits for the therapist.
  const ready = active && s.status === "ready";
  $("ready-hint").hidden = !ready;
  const start = document.querySelector('#commands [data-action="start"]');
  start.classList.toggle("start-now", ready);
}
setInterval(() => { if (ui.state && ui.state.timer && ui.state.timer.counting) renderGlance(); }, 1000);
// How close the child is to the line's pose while the window is open, and what to fix.
function renderLikeness(likeness) {
  $("likeness").hidden = !likeness;
  if (!likeness) return;
  const pct = Math.round(Math.max(0, Math.min(1, Number(likeness.score))) * 100);
  $("likeness-fill").style.width = `${pct}%`;
  $("likeness-value").textContent = _("{percent} %", { percent: Words.number(pct) });
  $("likeness-meter").setAttribute("aria-valuenow", String(pct));
  // The advice in the therapist's language (the state's is the robot's, in the rhyme's).
  const advice = likeness.fix ? window.TrialLog.fixText(likeness.fix, fixPhrases()) : "";
  $("likeness-advice").textContent = advice || _("On target.");
}

// Past the last line the session only says goodbye: no "Line 9 of 8", no "running".
function finished(state) {
  const total = state.line_count || 0;
  const goodbye = state.status === "running" && state.phase === "ended";
  return Boolean(state.session_id) && (goodbye || (total > 0 && state.line_index >= total));
}

function statusText(state) {
  if (!state.session_id) return STATUS_TEXT.idle;
  if (state.status === "ended") return STATUS_TEXT.ended;
  if (finished(state)) return _("saying goodbye");
  return STATUS_TEXT[state.status || "idle"] || state.status;
}

// Where the session stands; short: for the command bar (its status says the rest).
function lineText(state, short) {
  const total = state.line_count || state.lines || null;
  if (!state.session_id || state.line_index === undefined || state.line_index === null) return "";
  if (finished(state)) {
    if (short) return ngettext("all {n} line played", "all {n} lines played", total);
    return state.status === "ended"
      ? ngettext("Ended: all {n} line played", "Ended: all {n} lines played", total)
      : ngettext("Saying goodbye: all {n} line played", "Saying goodbye: all {n} lines played", total);
  }
  const at = { line: state.line_index + 1, lines: total };
  if (state.status === "ended") {
    return total ? _("Ended at line {line} of {lines}", at) : _("Ended at line {line}", at);
  }
  return total ? _("Line {line} of {lines}", at) : _("Line {line}", at);
}

function showBanner(state) {
  const banner = $("alert-banner");
  let text = "";
  let prompt = false;
  const stopAlert = state.alert && ["emergency_stop", "robot_unreachable"].includes(state.alert.kind);
  if (state.alert && !(stopAlert && state.stop_latched)) { // the stop banner says it already
    text = typeof state.alert === "string" ? state.alert : alertText(state.alert) || alertKindText(state.alert.kind);
    prompt = typeof state.alert === "object" && /prompt/.test(state.alert.kind || "");
  } else if (state.session_id && state.phase === "prompt" && state.prompt_level >= 3) {
    text = _("Therapist prompt: model the pose or guide the child's arms now.");
    prompt = true;
  }
  banner.hidden = !text;
  banner.textContent = text;
  banner.classList.toggle("prompt", prompt);
  if (state.alert && state.alert.kind === "heading_unknown") banner.append(setDownButton(banner));
}

// Where the base faces is unknown: the therapist puts the robot back facing its place and
// says so here (refused while a session plays: the answer says to pause first).
function setDownButton(banner) {
  const button = document.createElement("button");
  button.type = "button";
  button.id = "set-down";
  button.textContent = _("The robot is back in its place");
  button.addEventListener("click", async () => {
    button.disabled = true;
    try {
      await api("POST", "/api/robot/set-down");
      banner.textContent = _("Thank you: the robot faces its place again, base turns are allowed.");
    } catch (err) {
      button.disabled = false;
      showError("command-error", err);
    }
  });
  return button;
}

function setPill(id, ok) {
  if (ok === undefined || ok === null) return;
  $(id).classList.toggle("ok", Boolean(ok));
  $(id).classList.toggle("bad", !ok);
}

function tickCountdown() {
  const s = ui.state;
  const el = $("countdown");
  // remaining_s is counted from the snapshot's arrival; deadline is wall-clock (epoch) seconds.
  const end = ui.deadlineAt || (s && s.deadline > 1e9 ? s.deadline : null);
  if (s && end && (s.phase === "respond" || s.phase === "prompt")) {
    const left = Math.max(0, end - Date.now() / 1000);
    el.textContent = _("{s} s left", { s: Words.number(left, 1) });
  } else {
    el.textContent = "";
  }
}
setInterval(tickCountdown, 200);

// ---------------------------------------------------------------- alerts

// The server numbers its alerts and sends its latest ones again on (re)connect.
ui.alertsSeen = new Set();

// The alerts' kinds in the therapist's words (the kinds are the server's ids); a kind not
// listed here reads as its words, never as an id.
const ALERT_KIND_TEXT = {
  child_chosen: _("Child chosen"), child_picked: _("Child picked"), child_lost: _("Child out of view"),
  child_reacquired: _("Child back in view"), child_unconfirmed: _("Who is the child?"),
  child_pick_failed: _("Pick not applied"), emergency_stop: _("Emergency stop"),
  stop_released: _("Stop released"), robot_unreachable: _("Robot unreachable"),
  stop_not_kept: _("Stop not kept on disk"), heading_unknown: _("Base turns off"),
  prompt_request: _("Your prompt"), attention: _("Attention"), store_error: _("Not saved"),
  error: _("Error"), camera: _("Camera"), camera_lost: _("Camera lost"), camera_back: _("Camera back"),
  robot_lost: _("Robot lost"), robot_back: _("Robot back"), robot_error: _("Robot error"),
  absence: _("Absence"),
};

function alertKindText(kind) {
  if (!kind) return "";
  const words = String(kind).replace(/_/g, " ");
  return ALERT_KIND_TEXT[kind] || words.charAt(0).toUpperCase() + words.slice(1);
}

// An alert's sentence in the page's language: the server sends the English sentence as written
// with its values (``words``, server/events.py), which the catalogue translates; the filled-in
// English ``message`` where it sends no words.
function alertText(alert) {
  const words = alert && alert.words;
  if (words && typeof words.text === "string" && words.text) return serverSentence(words);
  return String((alert && alert.message) || "");
}

function onAlert(alert) {
  if (alert.id !== undefined) {
    if (ui.alertsSeen.has(alert.id)) return;
    ui.alertsSeen.add(alert.id);
  }
  const li = document.createElement("li");
  const time = document.createElement("time");
  time.className = "time";
  const at = typeof alert.at === "number" ? new Date(alert.at * 1000) : new Date();
  time.dateTime = at.toISOString();
  time.textContent = formatTime(at);
  const kind = alertKindText(alert.kind);
  // "Emergency stop: Emergency stop: ..." when the message names its kind already.
  const message = alertText(alert);
  const named = kind && message.toLowerCase().startsWith(kind.toLowerCase());
  li.append(time, kind && !named ? _("{kind}: {message}", { kind, message }) : message);
  $("alerts").prepend(li);
  while ($("alerts").children.length > 50) $("alerts").lastChild.remove();
}

// ---------------------------------------------------------------- trials

// The shown session's records by index: a row's line says which visit of the line it was.
const trialRecords = new Map();

async function loadTrials(id) {
  ui.trialsFor = id;
  ui.trials.clear();
  trialRecords.clear();
  $("trials").replaceChildren();
  renderRecentTrials();
  try {
    const trials = await api("GET", `/api/sessions/${id}/trials`);
    trials.forEach(onTrial);
  } catch (err) {
    showError("command-error", err);
  }
}

// The therapist's language (COMPTINE_INTERFACE_LANGUAGE): pose names and advice follow it;
// the line's words stay in the rhyme's language (what the robot sings).
const UI_LANGUAGE = Words.language || document.body.dataset.interfaceLanguage || "en";

// A pose's label in the interface's language (its id when the library does not know it).
function poseLabel(id) {
  const pose = ui.poses.find((p) => p.id === id);
  const labels = (pose && pose.labels) || {};
  return labels[UI_LANGUAGE] || labels.en || Object.values(labels)[0] || id;
}

// A prompt level as the ladder names it ("2 gestural"): the names come from the server's one
// definition (server/game/prompting/prompts.py), rendered into the ladder of the page.
function promptLevelText(level) {
  const rungs = [...document.querySelectorAll("#rungs li")];
  const n = Number(level) || 0;
  const li = rungs[Math.min(n, rungs.length - 1)];
  return li ? `${n} ${li.dataset.name}` : String(n);
}

// What the child held, when it was not the pose asked for (an incorrect trial, mostly).
function heldText(trial) {
  const held = trial.response_pose;
  if (!held || held === trial.pose_id) return "";
  if (held === "none") return " " + _("(held: no pose)");
  // The pose's name in the interface's language, never its id.
  return " " + _("(held: {pose})", { pose: poseLabel(held) });
}

function onTrial(trial) {
  if (ui.state && trial.session_id !== ui.state.session_id) return;
  trialRecords.set(trial.index, trial);
  // A second visit of a line changes how its first row reads too ("3, 1st visit").
  for (const t of trialRecords.values()) {
    if ((t.line_index ?? 0) === (trial.line_index ?? 0)) renderTrial(t);
  }
  renderGlance();
  renderRecentTrials();
}

// The last three trials in the session card, newest first: in view during the session on a
// small screen, where the trial log is below the fold.
const RECENT_TRIALS = 3;

function renderRecentTrials() {
  const log = window.TrialLog;
  const all = [...trialRecords.values()];
  const recent = all.sort((a, b) => b.index - a.index).slice(0, RECENT_TRIALS);
  $("recent-trials").hidden = recent.length === 0;
  $("recent-trials").replaceChildren(...recent.map((trial) => {
    const li = document.createElement("li");
    const outcome = document.createElement("span");
    outcome.className = `outcome outcome-${trial.outcome}`;
    outcome.textContent = outcomeText(trial.outcome);
    li.append(_("#{trial} · line {line} · {pose}:", {
      trial: trial.index + 1, line: log.lineText(trial, all), pose: poseLabel(trial.pose_id),
    }), " ", outcome);
    return li;
  }));
}

// Each fix's sentence in the interface's language, English otherwise (the robot says it in
// the session's; the therapist reads it in theirs).
function fixPhrases() {
  return Object.fromEntries(
    Object.entries(ui.fixes).map(([key, table]) => [key, table[UI_LANGUAGE] || table.en]),
  );
}

// One row of the log: the outcome with its cause, how close the pose came, the attempts.
function renderTrial(trial) {
  const log = window.TrialLog;
  const fmt = (v, d) => (v === null || v === undefined ? "—" : Words.number(Number(v), d));
  const cause = log.causeText(trial);
  const cells = [
    trial.index + 1, log.lineText(trial, [...trialRecords.values()]), poseLabel(trial.pose_id),
    promptLevelText(trial.prompt_level),
    outcomeText(trial.outcome) + heldText(trial) + (cause ? ` — ${cause}` : ""),
    log.closeText(trial, fixPhrases()) || "—", fmt(trial.latency_s, 2), log.confidenceText(trial),
    log.attentionText(trial) || "—",
    log.overrideText(trial),
  ];
  let row = ui.trials.get(trial.index);
  if (!row) {
    row = document.createElement("tr");
    ui.trials.set(trial.index, row);
    const after = [...ui.trials.keys()].filter((k) => k > trial.index).sort((a, b) => a - b)[0];
    $("trials").insertBefore(row, after === undefined ? null : ui.trials.get(after));
  }
  row.replaceChildren(...cells.map((c, i) => {
    const td = document.createElement("td");
    td.textContent = String(c);
    if (i === 4) td.className = `outcome-${trial.outcome}`;
    return td;
  }));
  // Any recorded trial's verdict can be changed again (the server keeps every change).
  const changes = (trial.changes || []).length;
  const last = row.lastChild;
  if (changes > 1) last.append(" ", ngettext("({n} change)", "({n} changes)", changes));
  const change = document.createElement("button");
  change.type = "button";
  change.className = "change-verdict";
  change.textContent = _("Change…");
  change.setAttribute("aria-label", _("Change the verdict of trial {trial}", { trial: trial.index + 1 }));
  change.addEventListener("click", () => toggleOverride(true, trialTarget(trial)));
  last.append(change);
}

// ---------------------------------------------------------------- skeleton and scores

const skeletonCanvas = $("skeleton");

// A session whose child is not shared with this account: the last skeleton, scores and
// trial log seen before it are taken off the page, not left to look live.
function hideChild() {
  ui.lastObs = null;
  ui.lastScores = null;
  window.ComptineSkeleton.draw(skeletonCanvas, null, {
    width: 640, height: 480, empty: _("not shown: this child is not shared with you"),
  });
  $("obs-child").textContent = _("child: not shown");
  $("obs-label").textContent = "—";
  $("obs-conf").textContent = "";
  renderScores(null);
  if (ui.trialsFor !== null) {
    ui.trialsFor = null; // loaded again if the child is shared meanwhile
    ui.trials.clear();
    trialRecords.clear();
    $("trials").replaceChildren();
    renderRecentTrials();
  }
}

function drawSkeleton(obs) {
  // Everyone in view, the child highlighted (people-view.js); older servers: the child only.
  if (obs && Array.isArray(obs.people)) {
    window.ComptinePeople.draw(skeletonCanvas, obs);
    return;
  }
  window.ComptineSkeleton.draw(skeletonCanvas, (obs && obs.skeleton) || null, {
    width: (obs && (obs.width || obs.image_width)) || 640,
    height: (obs && (obs.height || obs.image_height)) || 480,
    empty: obs && obs.person_visible === false ? _("nobody in view") : _("no skeleton"),
  });
}

function renderScores(scores) {
  const target = ui.state && ui.state.line ? ui.state.line.pose_id : null;
  const seen = ui.lastLabel || null;
  // A fixed order (the ids sorted), whatever order the library or the scores come in; no
  // rows until the library has come (a pose is shown by its name, never its id).
  const ids = ui.poses.map((p) => p.id).sort();
  const box = $("scores");
  // Rebuilt when the rows or their names change (the library arrives after the first scores).
  const key = `${ui.poses.length}|${ids.join(",")}`;
  if (box.dataset.key !== key) {
    box.dataset.key = key;
    box.replaceChildren(...ids.map((id) => {
      const row = document.createElement("div");
      row.className = "bar";
      row.dataset.pose = id;
      row.innerHTML = '<span class="name"></span><span class="track"><span class="fill"></span></span><span class="value"></span>';
      row.querySelector(".name").textContent = poseLabel(id);
      row.querySelector(".name").title = _("Pose id: {id}", { id });
      return row;
    }));
  }
  for (const row of box.children) {
    const id = row.dataset.pose;
    const v = scores && scores[id] !== undefined ? Number(scores[id]) : 0;
    row.querySelector(".fill").style.width = `${Math.round(Math.max(0, Math.min(1, v)) * 100)}%`;
    row.querySelector(".value").textContent = scores ? Words.number(v, 2) : "";
    row.classList.toggle("target", id === target);
    row.classList.toggle("seen", id === seen);
  }
}

window.ComptinePeople.enablePicking(skeletonCanvas, () => ui.lastObs, (err, picked) => {
  showError("command-error", err);
  if (picked) $("obs-child").textContent = _("child: person {id}", { id: picked.child_id });
});

function onObservation(obs) {
  ui.lastObservation = Date.now();
  ui.lastObs = obs;
  if (obs.child_id !== undefined) {
    $("obs-child").textContent = obs.child_id === null ? _("child: not chosen")
      : obs.child_state === "lost" ? _("child: person {id} (not in view)", { id: obs.child_id })
        : _("child: person {id}", { id: obs.child_id });
  }
  drawSkeleton(obs);
  const scores = obs.scores && obs.scores.scores ? obs.scores.scores : obs.scores;
  ui.lastScores = scores || null;
  ui.lastLabel = obs.label || (obs.scores && obs.scores.label) || null;
  const conf = obs.confidence ?? (obs.scores && obs.scores.confidence);
  // "none" is the recogniser finding no pose: its confidence would read as certainty.
  const nothing = ui.lastLabel === "none";
  $("obs-label").textContent = nothing ? _("nothing recognised") : ui.lastLabel ? poseLabel(ui.lastLabel) : "—";
  $("obs-conf").textContent = !nothing && conf !== undefined && conf !== null
    ? _("(score {score})", { score: Words.number(Number(conf), 2) }) : "";
  renderScores(ui.lastScores);
}

function refreshPreview() {
  if (!allowImages) return;
  const img = $("preview");
  const next = new Image();
  next.onload = () => { img.src = next.src; img.hidden = false; setTimeout(refreshPreview, 200); };
  next.onerror = () => { img.hidden = true; setTimeout(refreshPreview, 1000); };
  next.src = `/api/camera/preview.jpg?t=${Date.now()}`;
}

// ---------------------------------------------------------------- robot and voice

function onRobot(event) {
  ui.figure.handle(event);
  if (event.action === "stop" && !(ui.state && ui.state.stop_latched)) {
    ui.figure.stopped = false;
    ui.figure.draw();
  }
  if (event.action === "speak") $("robot-said").textContent = _("“{words}”", { words: event.text });
  window.ComptineVoice.handle(event, ui.muted);
}

function renderVoice() {
  $("voice").textContent = ui.muted ? _("Robot voice here: off") : _("Robot voice here: on");
}

$("voice").addEventListener("click", () => {
  ui.muted = !ui.muted;
  localStorage.setItem("comptine.muted", ui.muted ? "1" : "0");
  window.ComptineVoice.unlock();
  if (ui.muted) window.ComptineVoice.handle({ action: "stop" }, true);
  renderVoice();
  socket.send("hello", { speech: !ui.muted });
});
document.addEventListener("pointerdown", () => window.ComptineVoice.unlock(), { once: true });

// ---------------------------------------------------------------- socket

function onMessage(topic, payload) {
  switch (topic) {
    case "state": onState(payload); break;
    case "trial": onTrial(payload); break;
    case "observation": onObservation(payload); break;
    case "robot": onRobot(payload); break;
    case "alert": onAlert(payload); break;
    case "praise": $("robot-said").textContent = _("“{words}”", { words: payload.text }); break;
    case "clients": {
      const tablets = payload.tablet || 0;
      $("pill-tablet").textContent = ngettext("tablet: {n}", "tablet: {n}", tablets);
      setPill("pill-tablet", tablets > 0);
      break;
    }
    case "error":
      showError("command-error", payload.words ? serverSentence(payload.words) : payload.reason);
      break;
    default: break;
  }
}

// A lost server is a full-width warning, not a small label: the page may look like a
// running session while nothing it shows is true any more. Shown after a second, so a
// reconnect in passing does not flash it.
let lostTimer = null;
function serverReachable(connected, why) {
  setPill("pill-socket", connected);
  clearTimeout(lostTimer);
  if (why === "login_ended") {
    // The server answers; this page's login does not: the stop still works (its own door),
    // everything else asks to log in again. Not the lost-server warning.
    window.ComptineVoice.silence();
    $("login-ended").hidden = false;
    body.classList.add("login-ended");
    return;
  }
  // The simulated robot's voice is this page's: with the server gone nobody could cut it.
  if (!connected) window.ComptineVoice.silence();
  if (connected) {
    $("server-lost").hidden = true;
    body.classList.remove("server-lost");
    // A server back after a crash has interrupted what it was playing: show it at once.
    loadInterrupted();
    return;
  }
  lostTimer = setTimeout(() => {
    $("server-lost").hidden = false;
    body.classList.add("server-lost");
  }, 1000);
}

const socket = new window.ComptineSocket(
  body.dataset.ws, onMessage, () => ({ speech: !ui.muted }), serverReachable,
);
window.comptineDashboard = { ui, socket, command };

// ---------------------------------------------------------------- browser camera

// With `--camera browser` this page's own camera feeds the recogniser: ~8 JPEG frames a
// second over the socket. The frames go to the server only, never stored.
async function startBrowserCamera() {
  if (body.dataset.camera !== "browser" || !navigator.mediaDevices) return;
  try {
    const stream = await navigator.mediaDevices.getUserMedia({ video: { width: 640, height: 480 } });
    const video = Object.assign(document.createElement("video"), { muted: true, playsInline: true });
    video.srcObject = stream;
    await video.play();
    const grab = Object.assign(document.createElement("canvas"), { width: 640, height: 480 });
    const g = grab.getContext("2d");
    setInterval(() => {
      g.drawImage(video, 0, 0, grab.width, grab.height);
      socket.send("camera_frame", { jpeg: grab.toDataURL("image/jpeg", 0.7) });
    }, 125);
  } catch (err) {
    onAlert({ kind: "camera", message: _("This page's camera cannot start: {reason}", { reason: err.message }) });
  }
}

renderVoice();
startBrowserCamera();
loadLibrary();
loadChildren();
loadInterrupted();
refreshPreview();
drawSkeleton(null);
