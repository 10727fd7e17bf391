// The account page: API tokens and the tablet's pairing address (dashboard JS, not the tablet's).
"use strict";

const tokenTable = document.querySelector("#tokens tbody");

function cell(text) {
  const td = document.createElement("td");
  td.textContent = text;
  return td;
}

async function loadTokens() {
  const tokens = await api("GET", "/api/auth/tokens");
  tokenTable.replaceChildren(
    ...tokens.map((t) => {
      const tr = document.createElement("tr");
      const when = (iso) => (iso ? formatWhen(iso) : _("never"));
      tr.append(cell(t.name), cell(`${t.prefix}…`), cell(when(t.created_at)), cell(when(t.last_used_at)));
      const action = document.createElement("td");
      if (t.revoked) {
        action.textContent = _("revoked");
      } else {
        const button = document.createElement("button");
        button.textContent = _("Revoke");
        button.onclick = async () => {
          await api("DELETE", `/api/auth/tokens/${t.id}`);
          await loadTokens();
        };
        action.append(button);
      }
      tr.append(action);
      return tr;
    }),
  );
}

document.getElementById("token-form").addEventListener("submit", async (event) => {
  event.preventDefault();
  const form = event.target;
  const made = await api("POST", "/api/auth/tokens", { name: form.name.value });
  const shown = document.getElementById("new-token");
  shown.querySelector("code").textContent = made.token;
  shown.hidden = false;
  form.reset();
  await loadTokens();
});

// ---------------------------------------------------------------- the tablet's pairing

function showPairing(pairing) {
  const link = document.getElementById("tablet-url");
  link.textContent = pairing.tablet_url;
  link.href = pairing.tablet_url;
  // A new query string: the browser fetches the new code (the answer is never cached).
  document.getElementById("pairing-qr").src = `${pairing.qr_url}?t=${Date.now()}`;
  document.getElementById("pairing-warning").hidden = pairing.reachable_from_tablet;
  const words = pairing.reason_words;
  document.getElementById("pairing-reason").textContent = words
    ? _(words.text, words.values)
    : pairing.reason || "";
}

function sayCopied(text, kind) {
  const status = document.getElementById("copy-status");
  status.textContent = text;
  status.dataset.kind = kind;
}

// navigator.clipboard exists on HTTPS and on localhost only: served over plain HTTP on the
// LAN (the usual clinic set-up), the address is selected for Ctrl+C instead.
async function copyPairing() {
  const link = document.getElementById("tablet-url");
  const url = link.textContent;
  if (navigator.clipboard && window.isSecureContext) {
    try {
      await navigator.clipboard.writeText(url);
      sayCopied(_("Copied"), "done");
      return;
    } catch (err) {
      // Refused (no permission, page not focused): fall back to the selection below.
    }
  }
  const range = document.createRange();
  range.selectNodeContents(link);
  const selection = window.getSelection();
  selection.removeAllRanges();
  selection.addRange(range);
  let copied = false;
  try {
    copied = document.execCommand("copy");
  } catch (err) {
    copied = false;
  }
  if (copied) sayCopied(_("Copied"), "done");
  else sayCopied(_("The address is selected: press Ctrl+C to copy it."), "fallback");
}

document.getElementById("copy-pairing").addEventListener("click", copyPairing);

// Only an admin's page has the button (server/auth/roles.py).
document.getElementById("rotate-pairing")?.addEventListener("click", async () => {
  if (!confirm(_("The tablet paired now will stop showing the game until it opens the new address. Go on?"))) {
    return;
  }
  showPairing(await api("POST", "/api/auth/pairing"));
  sayCopied(_("New address made: the old one no longer pairs."), "done");
});

loadTokens();
