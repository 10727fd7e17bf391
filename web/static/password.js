// The password form: a refusal keeps what was typed. The two new passwords are compared here
// first; then the form is sent by fetch, so the server's refusal (a wrong current password)
// is shown without reloading the page, which would empty every field. Without this script
// the form still works, as a plain post. Dashboard JS (modern), not the tablet's.
"use strict";

const form = document.getElementById("password");
const errorBox = document.getElementById("password-error");
const FIELDS = ["current_password", "new_password", "repeat_password"];
const MISMATCH = _("“New password” and “New password again” do not match: type the same new password in both.");

function refuse(message, invalid) {
  errorBox.textContent = message;
  errorBox.hidden = false;
  for (const name of FIELDS) {
    const input = form.elements[name];
    if (invalid.includes(name)) {
      input.setAttribute("aria-invalid", "true");
      input.setAttribute("aria-describedby", "password-error");
    } else {
      input.removeAttribute("aria-invalid");
      input.removeAttribute("aria-describedby");
    }
  }
  if (invalid.length) form.elements[invalid[invalid.length - 1]].focus();
}

// The server's page for a refusal: its message, and the fields it marked.
function refusalIn(html) {
  const page = new DOMParser().parseFromString(html, "text/html");
  const message = page.getElementById("password-error")?.textContent.trim();
  const invalid = FIELDS.filter((name) => page.querySelector(`[name=${name}][aria-invalid=true]`));
  return message ? { message, invalid } : null;
}

form.addEventListener("submit", async (event) => {
  event.preventDefault();
  if (form.elements.new_password.value !== form.elements.repeat_password.value) {
    refuse(MISMATCH, ["new_password", "repeat_password"]);
    return;
  }
  const button = form.querySelector("button[type=submit]");
  button.disabled = true;
  try {
    const answer = await fetch(form.action, {
      method: "POST",
      body: new URLSearchParams(new FormData(form)),
      credentials: "same-origin",
    });
    // Changed: the server redirected to the dashboard and set this browser's new login.
    if (answer.ok && answer.redirected) {
      window.location.assign(answer.url);
      return;
    }
    const refusal = answer.status === 422 ? refusalIn(await answer.text()) : null;
    if (refusal) refuse(refusal.message, refusal.invalid);
    else form.submit(); // anything else (a login that ended): the plain post says what
  } catch (err) {
    refuse(_("The server did not answer ({reason}): try again.", { reason: err.message }), []);
  } finally {
    button.disabled = false;
  }
});
