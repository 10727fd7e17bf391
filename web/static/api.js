// The REST helper of the therapist's pages (modern JS: not loaded by the tablet).
"use strict";

// The words come from words.js (web/templates/_words.html, loaded first); on a page that does
// not load it, the English words, their {placeholders} filled in.
if (typeof window._ !== "function") {
  window._ = (message, values) =>
    message.replace(/\{(\w+)\}/g, (whole, name) => (values && name in values ? String(values[name]) : whole));
}

/**
 * Call the API with the page's login cookie; JSON in and out.
 * @param {string} method
 * @param {string} path
 * @param {Object} [data] the JSON body
 * @returns {Promise<any>} the decoded answer (null when empty)
 * @throws {Error} the server's reason when it refused
 */
async function api(method, path, data) {
  const init = { method, headers: {} };
  if (data !== undefined) {
    init.headers["Content-Type"] = "application/json";
    init.body = JSON.stringify(data);
  }
  const res = await fetch(path, init);
  const text = await res.text();
  const json = text ? JSON.parse(text) : null;
  if (!res.ok) {
    throw new Error(reason(json) || `${res.status} ${res.statusText}`);
  }
  return json;
}

/**
 * The server's reason in a refusal: FastAPI's detail, as a sentence. A field the server
 * refused is named as the form names it ("Birth year: must be between 1996 and 2026"), not
 * as the code does ("birth_year: Value error, ...").
 */
function reason(json) {
  if (!json || json.detail === undefined) return "";
  if (json.words) return serverSentence(json.words);
  if (typeof json.detail === "string") return json.detail;
  if (Array.isArray(json.detail)) return json.detail.map(fieldReason).join(_("; "));
  return JSON.stringify(json.detail);
}

// A sentence the server wrote as words (a refusal, server/api/refusal.py; an alert,
// server/events.py) in the page's language: its values too where the catalogue has them
// ("the session is {status}": "running").
function serverSentence(words) {
  const values = {};
  for (const [name, value] of Object.entries(words.values || {})) values[name] = _(value);
  return _(words.text, values);
}

// The fields the pages' forms send, named as the forms' labels name them; another field is
// named from its code name ("pose_id": "Pose id").
function fieldLabel(field) {
  const labels = {
    display_name: _("Display name"),
    code: _("Code"),
    birth_year: _("Birth year"),
    notes: _("Notes"),
    preferred_language: _("Language"),
    response_window_s: _("Response window (s)"),
    hold_s: _("Hold (s)"),
    username: _("Username"),
    name: _("Name"),
    pose_id: _("Pose"),
    current_password: _("Current password"),
    new_password: _("New password"),
  };
  if (Object.hasOwn(labels, field)) return labels[field];
  const words = field.replace(/_/g, " ");
  return words ? `${words[0].toUpperCase()}${words.slice(1)}` : "";
}

function fieldReason(d) {
  const code = String((d.loc || []).slice(-1)[0] ?? "");
  const field = code.replace(/_/g, " ");
  let msg = String(d.msg || "").replace(/^(Value|Assertion) error, /, "");
  if (field) msg = msg.replace(new RegExp(`^${field} `, "i"), ""); // "Birth year: birth year must..."
  const label = code ? fieldLabel(code) : "";
  return label ? _("{field}: {reason}", { field: label, reason: msg }) : msg;
}

/** A moment as every page writes it, in this computer's time: "2026-12-22 14:05" in English,
 * as the page's language writes it otherwise ("22/12/2026 14:05" in French). */
function formatWhen(value) {
  const d = value instanceof Date ? value : new Date(value);
  if (window.Words && Words.language !== "en") return Words.dateTime(d);
  const two = (n) => String(n).padStart(2, "0");
  return `${d.getFullYear()}-${two(d.getMonth() + 1)}-${two(d.getDate())} ${two(d.getHours())}:${two(d.getMinutes())}`;
}

/** A time of today, to the second: "14:05:09". */
function formatTime(value) {
  const d = value instanceof Date ? value : new Date(value);
  if (window.Words && Words.language !== "en") return Words.time(d);
  const two = (n) => String(n).padStart(2, "0");
  return `${two(d.getHours())}:${two(d.getMinutes())}:${two(d.getSeconds())}`;
}

// A login in use lives on: the server renews it on a request once half its lifetime is
// left. A dashboard driven over its socket sends no request for hours, so while someone
// uses the page (a key, a click) it asks the server now and then, which renews the login
// and its cookie; a page left alone lets its login end as it should.
const KEEP_LOGIN_EVERY_MS = 5 * 60 * 1000;
let usedSinceKept = false;
for (const type of ["pointerdown", "keydown"]) {
  addEventListener(type, () => { usedSinceKept = true; }, { capture: true, passive: true });
}
setInterval(() => {
  if (!usedSinceKept) return;
  usedSinceKept = false;
  fetch("/api/auth/me", { cache: "no-store" }).catch(() => {}); // offline: the banner says so
}, KEEP_LOGIN_EVERY_MS);
