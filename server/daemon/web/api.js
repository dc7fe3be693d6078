// The page's only way to the server: the same /v1 API that granlab and scripts use, with the
// bearer token when the server has one (asked for once, kept in this tab's sessionStorage).
const TOKEN_KEY = "granlab-token";
let tokenWaiters = [];

function headers() {
  const t = sessionStorage.getItem(TOKEN_KEY);
  return t ? { Authorization: "Bearer " + t } : {};
}

// Shows the token form and resolves once a token has been entered.
function askForToken(message) {
  const form = document.getElementById("token-form");
  document.getElementById("token-error").textContent = message || "";
  form.hidden = false;
  return new Promise((resolve) => {
    tokenWaiters.push(resolve);
    form.onsubmit = (e) => {
      e.preventDefault();
      sessionStorage.setItem(TOKEN_KEY, document.getElementById("token-input").value.trim());
      form.hidden = true;
      const waiting = tokenWaiters;
      tokenWaiters = [];
      waiting.forEach((w) => w());
    };
  });
}

export class ApiError extends Error {
  constructor(status, problem) {
    super(problem && problem.detail ? problem.detail : "HTTP " + status);
    this.status = status;
  }
}

// GET path; `as`: "json" or "text". A 401 asks for the token and tries again.
export async function get(path, as = "json") {
  for (;;) {
    const r = await fetch(path, { headers: headers(), cache: "no-store" });
    if (r.status === 401) {
      const had = sessionStorage.getItem(TOKEN_KEY);
      sessionStorage.removeItem(TOKEN_KEY);
      await askForToken(had ? "that token is not this server's" : "");
      continue;
    }
    if (!r.ok) {
      let problem = null;
      try { problem = await r.json(); } catch (_) { /* not a problem document */ }
      throw new ApiError(r.status, problem);
    }
    return as === "json" ? r.json() : r.text();
  }
}
