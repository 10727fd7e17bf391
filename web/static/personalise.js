// The personalise page: capture a child's pose samples (the therapist keeps or discards each),
// train the child's classifier, activate it or revert to the shipped one. Modern JS, no build.
"use strict";

const $ = (id) => document.getElementById(id);
const body = document.body;
const childId = body.dataset.childId;
const target = Number(body.dataset.target);
const base = `/api/children/${childId}`;
const page = { capture: null, busy: false };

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
  button.textContent = "Asking…";
  button.setAttribute("aria-busy", "true");
  sayStatus(`Asking the robot to show ${label}…`, "pending");
  try {
    const asked = await api("POST", `${base}/samples/ask`, { pose_id: card.dataset.poseId });
    sayStatus(`The robot showed ${asked.label} and said “${asked.said}”`, "done");
  } catch (err) {
    sayStatus("", "");
    showError("sample-error", `The robot did not show ${label}: ${err.message || err}`);
  } finally {
    const latched = !$("stop-banner").hidden; // stopped meanwhile: nothing asks the robot
    for (const b of asks) b.disabled = latched;
    button.textContent = "Ask the robot";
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
    $("captured-label").textContent = `captured: ${label}`;
    $("keep").disabled = false;
    $("discard").disabled = false;
    sayStatus(`Captured ${label}: keep it only if the child really does the pose.`, "done");
    // The panel is sticky beside the list; on a short window it may still be off screen.
    $("capture-panel").scrollIntoView({ block: "nearest" });
  } catch (err) {
    sayStatus("", "");
    showError("sample-error", err);
  }
}

function clearCapture() {
  page.capture = null;
  window.ComptineSkeleton.draw($("captured"), null, { empty: "no capture" });
  $("captured-label").textContent = "no capture";
  $("keep").disabled = true;
  $("discard").disabled = true;
}

async function keep() {
  const capture = page.capture;
  if (!capture) return;
  try {
    await api("POST", `${base}/samples`, { pose_id: capture.pose_id, skeleton: capture.skeleton });
    clearCapture();
    sayStatus("Kept.", "done");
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
  head.insertCell().textContent = "truth \\ answer";
  for (const label of ev.labels) head.insertCell().textContent = label;
  ev.confusion.forEach((row, i) => {
    if (!row.some((v) => v > 0)) return;
    const tr = table.insertRow();
    tr.insertCell().textContent = ev.labels[i];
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
    const fromChild = Object.entries(ev.sources).filter(([, s]) => s === "child").map(([k]) => k);
    p.textContent = `${model.name}: ${ev.folds}-fold cross-validated accuracy ` +
      `${(100 * ev.accuracy).toFixed(1)} % on this child's samples (the shipped model: ` +
      `${(100 * ev.shipped_accuracy).toFixed(1)} %). Trained on the child: ${fromChild.join(", ")}.`;
    out.append(p, confusionTable(ev));
  } else {
    p.textContent = `${model.name}: uploaded.`;
    out.append(p);
    if (ev.on_samples) out.append(confusionTable(ev.on_samples));
  }
}

async function refreshModels() {
  const list = await api("GET", `${base}/classifiers`);
  const ul = $("models");
  ul.replaceChildren();
  for (const model of list.models.slice().reverse()) {
    const li = document.createElement("li");
    const acc = model.evaluation.accuracy;
    li.textContent = `${model.name}${acc !== undefined ? ` — ${(100 * acc).toFixed(1)} %` : ""}` +
      `${model.active ? " (active)" : ""}${model.in_use ? " — in use now" : ""} `;
    const show = Object.assign(document.createElement("button"), { type: "button", textContent: "Details" });
    show.onclick = () => showResult(model);
    li.append(show);
    if (!model.active) {
      const act = Object.assign(document.createElement("button"), { type: "button", textContent: "Activate" });
      act.onclick = () => modelAction(() => api("POST", `${base}/classifiers/${model.id}/activate`));
      li.append(act);
    }
    ul.append(li);
  }
  if (!list.active_id) {
    const li = document.createElement("li");
    li.textContent = `the shipped model (${list.shipped}) is in use for this child`;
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
  $("train").textContent = "Training…";
  await modelAction(() => api("POST", `${base}/classifiers/train`, {}));
  page.busy = false;
  $("train").disabled = false;
  $("train").textContent = "Train";
}

// ---------------------------------------------------------------- wiring

$("poses").addEventListener("click", (event) => {
  const button = event.target.closest("button[data-action]");
  if (button) poseAction(button.closest(".pose"), button);
});
$("keep").onclick = keep;
$("discard").onclick = () => {
  clearCapture();
  sayStatus("Discarded.", "done");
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
      $("stop-text").textContent = "The stop was sent but the robot did not confirm it: stop it by hand now.";
    }
  } catch (err) {
    $("stop-text").textContent = `The stop request failed (${err.message || err}): stop the robot by hand.`;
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
      empty: payload.person_visible === false ? "nobody in view" : "no skeleton",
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
