// The children page: list children, add one, change a child's settings.
// Modern JS (the therapist's laptop), no build step; everything over /api/children.
"use strict";

const $ = (id) => document.getElementById(id);
const form = $("child-form");
// Optional fields: an empty input means "none" (the server's default for a timing).
const OPTIONAL = ["birth_year", "preferred_language", "response_window_s", "hold_s", "session_minutes"];
const NUMBERS = new Set(["birth_year", "response_window_s", "hold_s", "session_minutes"]);
let children = [];

function cell(text) {
  const td = document.createElement("td");
  td.textContent = text === null || text === undefined || text === "" ? "—" : String(text);
  return td;
}

// A number of seconds as the page's language writes it, with the decimals it has (8, 0,5).
function seconds(value) {
  if (value === null || value === undefined || value === "") return "";
  const n = Number(value);
  if (!Number.isFinite(n)) return String(value);
  return Words.number(n, (String(n).split(".")[1] || "").length);
}

function link(href, text) {
  const a = document.createElement("a");
  a.href = href;
  a.textContent = text;
  return a;
}

function render() {
  const editing = form.elements.id.value;
  $("children-count").textContent = `(${children.length})`;
  $("children-empty").hidden = children.length > 0;
  $("children").replaceChildren(...children.map((child) => {
    const tr = document.createElement("tr");
    tr.dataset.id = child.id;
    if (String(child.id) === editing) tr.className = "editing";
    const last = child.last_session_at ? formatWhen(child.last_session_at) : "";
    tr.append(
      cell(child.code), cell(child.display_name), cell(child.birth_year),
      cell(child.preferred_language), cell(seconds(child.response_window_s)), cell(seconds(child.hold_s)),
      cell(child.session_count), cell(last),
    );
    const actions = document.createElement("td");
    actions.className = "actions";
    const edit = document.createElement("button");
    edit.type = "button";
    edit.textContent = _("Edit");
    edit.addEventListener("click", () => startEdit(child));
    actions.append(
      link(`/reports/children/${child.id}`, _("Report")),
      link(`/children/${child.id}/personalise`, _("Personalise")),
      edit,
    );
    tr.append(actions);
    return tr;
  }));
}

async function load() {
  try {
    children = await api("GET", "/api/children");
    $("list-error").textContent = "";
    render();
  } catch (err) {
    $("list-error").textContent = String(err.message || err);
  }
}

function startEdit(child) {
  form.reset();
  form.elements.id.value = child.id;
  keepLanguage(child.preferred_language);
  for (const name of ["display_name", "code", "notes", ...OPTIONAL]) {
    const value = child[name];
    form.elements[name].value = value === null || value === undefined ? "" : value;
  }
  $("form-title").textContent = _("Edit {name} ({code})", { name: child.display_name, code: child.code });
  $("save-child").textContent = _("Save changes");
  $("cancel-edit").hidden = false;
  $("form-error").textContent = "";
  render();
  loadShares(child.id);
  Programme.show(child);
  form.elements.display_name.focus();
}

// ---------------------------------------------------------------- sharing

const sharing = $("sharing");

async function loadShares(childId) {
  sharing.hidden = false;
  sharing.dataset.child = childId;
  $("share-error").textContent = "";
  try {
    renderShares(await api("GET", `/api/children/${childId}/shared-with`));
  } catch (err) {
    $("share-error").textContent = String(err.message || err);
  }
}

function renderShares(grants) {
  const childId = sharing.dataset.child;
  if (!grants.length) {
    const none = document.createElement("li");
    none.className = "muted";
    none.textContent = _("Nobody else yet.");
    $("shared-list").replaceChildren(none);
    return;
  }
  $("shared-list").replaceChildren(...grants.map((grant) => {
    const li = document.createElement("li");
    li.textContent = `${grant.name} (${grant.username}) `;
    const remove = document.createElement("button");
    remove.type = "button";
    remove.textContent = _("Stop sharing");
    remove.addEventListener("click", async () => {
      try {
        await api("DELETE", `/api/children/${childId}/shared-with/${encodeURIComponent(grant.username)}`);
        await loadShares(childId);
      } catch (err) {
        $("share-error").textContent = String(err.message || err);
      }
    });
    li.append(remove);
    return li;
  }));
}

sharing.addEventListener("submit", async (event) => {
  event.preventDefault();
  const childId = sharing.dataset.child;
  const username = sharing.elements.username.value.trim();
  try {
    await api("PUT", `/api/children/${childId}/shared-with/${encodeURIComponent(username)}`);
    sharing.elements.username.value = "";
    await loadShares(childId);
  } catch (err) {
    $("share-error").textContent = String(err.message || err);
  }
});

// A language set over the API that the page's list lacks stays choosable (and is kept).
function keepLanguage(code) {
  const select = form.elements.preferred_language;
  if (code && ![...select.options].some((o) => o.value === code)) select.add(new Option(code, code));
}

function stopEdit() {
  form.reset();
  form.elements.id.value = "";
  $("form-title").textContent = _("Add a child");
  $("save-child").textContent = _("Add child");
  $("cancel-edit").hidden = true;
  sharing.hidden = true;
  Programme.hide();
  render();
}

function body() {
  const data = new FormData(form);
  const out = { display_name: String(data.get("display_name") || "").trim() };
  const code = String(data.get("code") || "").trim();
  if (code) out.code = code;
  out.notes = String(data.get("notes") || "");
  for (const name of OPTIONAL) {
    const raw = String(data.get(name) || "").trim();
    out[name] = raw === "" ? null : NUMBERS.has(name) ? Number(raw) : raw;
  }
  return out;
}

form.addEventListener("submit", async (event) => {
  event.preventDefault();
  $("form-error").textContent = "";
  $("form-done").textContent = "";
  const id = form.elements.id.value;
  try {
    const saved = id
      ? await api("PATCH", `/api/children/${id}`, body())
      : await api("POST", "/api/children", body());
    const named = { name: saved.display_name, code: saved.code };
    $("form-done").textContent = id ? _("Saved {name} ({code}).", named) : _("Added {name} as {code}.", named);
    stopEdit();
    await load();
  } catch (err) {
    $("form-error").textContent = String(err.message || err);
  }
});

$("cancel-edit").addEventListener("click", stopEdit);
// The server's default timings, in the hint and as the empty fields' placeholders.
for (const span of document.querySelectorAll("[data-seconds]")) span.textContent = seconds(span.dataset.seconds);
for (const name of ["response_window_s", "hold_s"]) {
  const input = form.elements[name];
  input.placeholder = seconds(input.placeholder);
}
load();
