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
      const when = (iso) => (iso ? new Date(iso).toLocaleString() : "never");
      tr.append(cell(t.name), cell(`${t.prefix}…`), cell(when(t.created_at)), cell(when(t.last_used_at)));
      const action = document.createElement("td");
      if (t.revoked) {
        action.textContent = "revoked";
      } else {
        const button = document.createElement("button");
        button.textContent = "Revoke";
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

// Only an admin's page has the button (server/auth/roles.py).
document.getElementById("rotate-pairing")?.addEventListener("click", async () => {
  if (!confirm("The tablet paired now will stop showing the game until it opens the new address. Go on?")) {
    return;
  }
  const pairing = await api("POST", "/api/auth/pairing");
  document.getElementById("tablet-url").textContent = pairing.tablet_url;
});

loadTokens();
