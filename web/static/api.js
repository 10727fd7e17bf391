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

/** The server's reason in a refusal: FastAPI's detail, as a sentence. */
function reason(json) {
  if (!json || json.detail === undefined) return "";
  if (typeof json.detail === "string") return json.detail;
  if (Array.isArray(json.detail)) {
    return json.detail.map((d) => `${(d.loc || []).slice(1).join(".")}: ${d.msg}`).join("; ");
  }
  return JSON.stringify(json.detail);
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
