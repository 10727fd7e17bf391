// The personalise page: capture a child's pose samples (the therapist keeps or discards each),
// train the child's classifier, activate it or revert to the shipped one. Modern JS, no build.
"use strict";

const $ = (id) => document.getElementById(id);
const body = document.body;
const childId = body.dataset.childId;
const target = Number(body.dataset.target);
const base = `/api/children/${childId}`;
const page = { capture: null, busy: false };

// A pose's name as the page shows it (its card), from the id the answers give.
function poseName(id) {
  if (id === "none") return _("no pose");
  const card = [...document.querySelectorAll(".pose")].find((c) => c.dataset.poseId === id);
  return card ? card.querySelector("strong").textContent : id;
}

/** A share (0.25) as a percentage with one decimal, as the page's language writes it. */
function percent(share) {
  return Words.number(100 * share, 1);
}

function showError(id, err) {
  $(id).textContent = err ? String(err.message || err) : "";
}

async function refreshSamples() {
  const list = await api("GET", `${base}/samples`);
  for (const el of document.querySelectorAll("[data-count]")) {
    const n = list.counts[el.dataset.count] || 0;
    el.textContent = `${n} / ${target}`;
    el.classList.toggle("done", n >= target);
  }
}

// ---------------------------------------------------------------- capture

// What the last Ask or Capture did, in the camera panel's live region (always in view).
function sayStatus(text, kind) {
  const status = $("pose-status");
  status.textContent = text;
  status.dataset.kind = kind || "";
}

// The robot shows the pose and asks the child: seconds on a real Pepper, so the button says
// it is working, every Ask waits (the robot does one thing at a time), then the outcome.
async function askRobot(card, button) {
  const label = card.querySelector("strong").textContent;
  const asks = document.querySelectorAll("button[data-action=ask]");
  for (const b of asks) b.disabled = true;
  button.textContent = _("Asking…");
  button.setAttribute("aria-busy", "true");
  sayStatus(_("Asking the robot to show {pose}…", { pose: label }), "pending");
  try {
    const asked = await api("POST", `${base}/samples/ask`, { pose_id: card.dataset.poseId });
    // The pose as the page names it; what the robot said, in the language it spoke.
    sayStatus(_("The robot showed {pose} and said “{said}”", { pose: label, said: asked.said }), "done");
  } catch (err) {
    sayStatus("", "");
    showError("sample-error", _("The robot did not show {pose}: {reason}", { pose: label, reason: err.message || err }));
  } finally {
    const latched = !$("stop-banner").hidden; // stopped meanwhile: nothing asks the robot
    for (const b of asks) b.disabled = latched;
    button.textContent = _("Ask the robot");
    button.removeAttribute("aria-busy");
  }
}

async function poseAction(card, button) {
  showError("sample-error", null);
  if (button.dataset.action === "ask") {
    await askRobot(card, button);
    return;
  }
  const label = card.querySelector("strong").textContent;
  try {
    const capture = await api("POST", `${base}/samples/capture`, { pose_id: card.dataset.poseId });
    page.capture = capture;
    for (const c of document.querySelectorAll(".pose")) c.classList.toggle("selected", c === card);
    window.ComptineSkeleton.draw($("captured"), capture.joints);
    $("captured-label").textContent = _("captured: {pose}", { pose: label });
    $("keep").disabled = false;
    $("discard").disabled = false;
    sayStatus(_("Captured {pose}: keep it only if the child really does the pose.", { pose: label }), "done");
    // The panel is sticky beside the list; on a short window it may still be off screen.
    $("capture-panel").scrollIntoView({ block: "nearest" });
  } catch (err) {
    sayStatus("", "");
    showError("sample-error", err);
  }
}

function clearCapture() {
  page.capture = null;
  window.ComptineSkeleton.draw($("captured"), null, { empty: _("no capture") });
  $("captured-label").textContent = _("no capture");
  $("keep").disabled = true;
  $("discard").disabled = true;
}

async function keep() {
  const capture = page.capture;
  if (!capture) return;
  try {
    await api("POST", `${base}/samples`, { pose_id: capture.pose_id, skeleton: capture.skeleton });
    clearCapture();
    sayStatus(_("Kept."), "done");
    await refreshSamples();
  } catch (err) {
    showError("sample-error", err);
  }
}

// ---------------------------------------------------------------- classifiers

function confusionTable(ev) {
  const table = document.createElement("table");
  table.className = "confusion";
  const head = table.insertRow();
  head.insertCell().textContent = _("truth \\ answer");
  for (const label of ev.labels) head.insertCell().textContent = poseName(label);
  ev.confusion.forEach((row, i) => {
    if (!row.some((v) => v > 0)) return;
    const tr = table.insertRow();
    tr.insertCell().textContent = poseName(ev.labels[i]);
    row.forEach((v, j) => {
      const td = tr.insertCell();
      td.textContent = v;
      if (i === j) td.className = "diag";
    });
  });
  return table;
}

function showResult(model) {
  const ev = model.evaluation;
  const out = $("result");
  out.replaceChildren();
  const p = document.createElement("p");
  if (ev.accuracy !== undefined && ev.source !== "upload") {
    const fromChild = Object.entries(ev.sources).filter(([, s]) => s === "child").map(([k]) => poseName(k));
    p.textContent = _(
      "{name}: {folds}-fold cross-validated accuracy {accuracy} % on this child's samples (the shipped model: {shipped} %). Trained on the child: {poses}.",
      {
        name: model.name,
        folds: ev.folds,
        accuracy: percent(ev.accuracy),
        shipped: percent(ev.shipped_accuracy),
        poses: fromChild.length ? fromChild.join(", ") : _("no pose"),
      },
    );
    out.append(p, confusionTable(ev));
  } else {
    p.textContent = _("{name}: uploaded.", { name: model.name });
    out.append(p);
    if (ev.on_samples) out.append(confusionTable(ev.on_samples));
  }
}

// A model in the list: its name, its accuracy when it has one, whether it is the child's
// (active) and whether the camera uses it now, each state a sentence of its own.
function modelLine(name, accuracy, active, inUse) {
  const line = accuracy === undefined ? name : _("{name} — {accuracy} %", { name, accuracy: percent(accuracy) });
  if (active && inUse) return _("{model} (active) — in use now", { model: line });
  if (active) return _("{model} (active)", { model: line });
  if (inUse) return _("{model} — in use now", { model: line });
  return line;
}

async function refreshModels() {
  const list = await api("GET", `${base}/classifiers`);
  const ul = $("models");
  ul.replaceChildren();
  for (const model of list.models.slice().reverse()) {
    const li = document.createElement("li");
    const acc = model.evaluation.accuracy;
    li.textContent = `${modelLine(model.name, acc, model.active, model.in_use)} `;
    const show = Object.assign(document.createElement("button"), { type: "button", textContent: _("Details") });
    show.onclick = () => showResult(model);
    li.append(show);
    if (!model.active) {
      const act = Object.assign(document.createElement("button"), { type: "button", textContent: _("Activate") });
      act.onclick = () => modelAction(() => api("POST", `${base}/classifiers/${model.id}/activate`));
      li.append(act);
    }
    ul.append(li);
  }
  if (!list.active_id) {
    const li = document.createElement("li");
    li.textContent = _("the shipped model ({name}) is in use for this child", { name: list.shipped });
    ul.append(li);
  }
}

async function modelAction(fn) {
  showError("model-error", null);
  try {
    const answer = await fn();
    if (answer && answer.evaluation) showResult(answer);
    await refreshModels();
  } catch (err) {
    showError("model-error", err);
  }
}

async function train() {
  if (page.busy) return;
  page.busy = true;
  $("train").disabled = true;
  $("train").textContent = _("Training…");
  await modelAction(() => api("POST", `${base}/classifiers/train`, {}));
  page.busy = false;
  $("train").disabled = false;
  $("train").textContent = _("Train");
}

// ---------------------------------------------------------------- wiring

$("poses").addEventListener("click", (event) => {
  const button = event.target.closest("button[data-action]");
  if (button) poseAction(button.closest(".pose"), button);
});
$("keep").onclick = keep;
$("discard").onclick = () => {
  clearCapture();
  sayStatus(_("Discarded."), "done");
};
$("train").onclick = train;
$("revert").onclick = () => modelAction(() => api("POST", `${base}/classifiers/revert`));

// The emergency stop: over the open socket first (the server takes it ahead of everything),
// then the request, whose answer says whether the robot confirmed it. Never refused, even
// once the login has ended (the stop has a door of its own).
async function emergencyStop() {
  const socket = window.comptinePersonalise && window.comptinePersonalise.socket;
  if (socket) socket.send("command", { action: "emergency-stop" });
  showStopped(true);
  try {
    const report = await api("POST", "/api/robot/emergency-stop");
    if (report && report.acknowledged === false) {
      $("stop-text").textContent = _("The stop was sent but the robot did not confirm it: stop it by hand now.");
    }
  } catch (err) {
    $("stop-text").textContent = _("The stop request failed ({reason}): stop the robot by hand.", { reason: err.message || err });
  }
}

function showStopped(latched) {
  $("stop-banner").hidden = !latched;
  for (const b of document.querySelectorAll("button[data-action=ask]")) b.disabled = latched || page.busy;
}

$("btn-estop").addEventListener("click", emergencyStop);
document.addEventListener("keydown", (event) => {
  if (event.key === "Escape") { // always, even while typing: it stops the robot, and only that
    event.preventDefault();
    emergencyStop();
  }
});

function onMessage(topic, payload) {
  if (topic === "state" && typeof payload.stop_latched === "boolean") showStopped(payload.stop_latched);
  if (topic === "observation") {
    window.ComptineSkeleton.draw($("live"), payload.skeleton, {
      empty: payload.person_visible === false ? _("nobody in view") : _("no skeleton"),
    });
  }
}

function setPill(connected) {
  $("pill-socket").classList.toggle("ok", connected);
}

window.comptinePersonalise = {
  page,
  socket: new window.ComptineSocket(body.dataset.ws, onMessage, () => ({ speech: false }), setPill),
};
clearCapture();
refreshSamples().catch((err) => showError("sample-error", err));
refreshModels().catch((err) => showError("model-error", err));
