// The report pages: the print buttons, and the "Erase this child" dialog (the therapist
// types the code). No inline handlers: the pages' CSP allows only scripts from /static.
"use strict";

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
      error.textContent = mismatch ? dialog.dataset.mismatch : body.detail || `error ${response.status}`;
    } catch (exc) {
      error.textContent = String(exc);
    }
  });
})();
