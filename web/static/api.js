// The REST helper of the therapist's pages (modern JS: not loaded by the tablet).
"use strict";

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
  if (typeof json.detail === "string") return json.detail;
  if (Array.isArray(json.detail)) return json.detail.map(fieldReason).join("; ");
  return JSON.stringify(json.detail);
}

function fieldReason(d) {
  const field = String((d.loc || []).slice(-1)[0] ?? "").replace(/_/g, " ");
  let msg = String(d.msg || "").replace(/^(Value|Assertion) error, /, "");
  msg = msg.replace(new RegExp(`^${field} `, "i"), ""); // "Birth year: birth year must..."
  const named = field ? `${field[0].toUpperCase()}${field.slice(1)}: ` : "";
  return `${named}${msg}`;
}

/** A moment as every page writes it, in this computer's time: "2026-12-22 14:05". */
function formatWhen(value) {
  const d = value instanceof Date ? value : new Date(value);
  const two = (n) => String(n).padStart(2, "0");
  return `${d.getFullYear()}-${two(d.getMonth() + 1)}-${two(d.getDate())} ${two(d.getHours())}:${two(d.getMinutes())}`;
}

/** A time of today, to the second: "14:05:09". */
function formatTime(value) {
  const d = value instanceof Date ? value : new Date(value);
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
