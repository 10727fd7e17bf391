// The report pages: the print buttons, and the "Erase this child" dialog (the therapist
// types the code). No inline handlers: the pages' CSP allows only the server's own script files.
// The pages' words come from the templates (server/reports/words.py); this script's own
// through words.js (web/templates/_words.html, loaded first).
"use strict";

// What a refused request says: the server's reason when it gives one, else its status.
function refusal(detail, status) {
  return detail || _("error {status}", { status });
}

// A request that got no answer at all (the server down, the network gone).
function unanswered(exc) {
  return _("The server did not answer ({reason}): try again.", { reason: exc.message || String(exc) });
}

(() => {
  for (const button of document.querySelectorAll("[data-print]")) {
    button.addEventListener("click", () => window.print());
  }
})();

(() => {
  const dialog = document.getElementById("erase-dialog");
  if (!dialog) return;
  const form = document.getElementById("erase-form");
  const error = document.getElementById("erase-error");
  const childId = dialog.dataset.child;

  document.getElementById("erase-open").addEventListener("click", () => {
    error.textContent = "";
    form.reset();
    dialog.showModal();
  });
  document.getElementById("erase-cancel").addEventListener("click", () => dialog.close());

  form.addEventListener("submit", async (event) => {
    event.preventDefault();
    const code = form.elements.code.value.trim();
    const url = `/api/children/${childId}?confirm=${encodeURIComponent(code)}`;
    try {
      const response = await fetch(url, { method: "DELETE" });
      if (response.status === 204) {
        dialog.close();
        window.location.assign("/dashboard");
        return;
      }
      const body = await response.json().catch(() => ({}));
      // The server asks for the code in its API's words (?confirm=...): the page says it in
      // the therapist's. Any other refusal (a session still playing) is its own sentence.
      const mismatch = response.status === 409 && /confirm=/.test(String(body.detail || ""));
      error.textContent = mismatch ? dialog.dataset.mismatch : refusal(body.detail, response.status);
    } catch (exc) {
      error.textContent = unanswered(exc);
    }
  });
})();

// A change sent as JSON; the page is drawn again from what the server stored, or the
// refusal's reason (or why there was no answer) said in ``error``.
async function sendAndReload(method, url, body, error) {
  try {
    const response = await fetch(url, {
      method,
      headers: { "Content-Type": "application/json" },
      body: JSON.stringify(body),
    });
    if (response.ok) {
      window.location.reload();
      return;
    }
    const answer = await response.json().catch(() => ({}));
    const detail = Array.isArray(answer.detail) ? answer.detail.map((d) => d.msg).join(_("; ")) : answer.detail;
    error.textContent = refusal(detail, response.status);
  } catch (exc) {
    error.textContent = unanswered(exc);
  }
}

// A stored trial's verdict corrected, with the reason: the server keeps every change with
// the trial, and the page is drawn again from what it stored.
(() => {
  const dialog = document.getElementById("correct-dialog");
  if (!dialog) return;
  const form = document.getElementById("correct-form");
  const error = document.getElementById("correct-error");
  let trial = null;

  for (const button of document.querySelectorAll("[data-correct]")) {
    button.addEventListener("click", () => {
      trial = button.dataset.correct;
      form.reset();
      form.elements.outcome.value = button.dataset.outcome;
      error.textContent = "";
      document.getElementById("correct-heading").textContent = dialog.dataset.title.replace("{n}", Words.number(Number(trial)));
      dialog.showModal();
    });
  }
  document.getElementById("correct-cancel").addEventListener("click", () => dialog.close());

  form.addEventListener("submit", async (event) => {
    event.preventDefault();
    const url = `/api/history/${encodeURIComponent(dialog.dataset.session)}/trials/${trial}/verdict`;
    const body = { outcome: form.elements.outcome.value, reason: form.elements.reason.value.trim() };
    await sendAndReload("POST", url, body, error);
  });
})();

// The therapist's note on the session: saved over PUT /api/history/{id}/note, which keeps
// every version; the page is drawn again from what the server stored.
(() => {
  const section = document.getElementById("note");
  if (!section) return;
  const form = document.getElementById("note-form");
  const error = document.getElementById("note-error");

  form.addEventListener("submit", async (event) => {
    event.preventDefault();
    error.textContent = "";
    const url = `/api/history/${encodeURIComponent(section.dataset.session)}/note`;
    await sendAndReload("PUT", url, { text: form.elements.text.value }, error);
  });
})();
