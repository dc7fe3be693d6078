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

// The largest of many values: Math.max(...a) fails beyond ~10^5 arguments.
export function maxOf(values, start = -Infinity) {
  let m = start;
  for (const v of values) if (v > m) m = v;
  return m;
}

export function minOf(values, start = Infinity) {
  let m = start;
  for (const v of values) if (v < m) m = v;
  return m;
}

export function isAbort(e) {
  return e && e.name === "AbortError";
}

export class ApiError extends Error {
  constructor(status, problem) {
    super(problem && problem.detail ? problem.detail : "HTTP " + status);
    this.status = status;
  }
}

// GET path; `as`: "json" or "text"; `signal` aborts it (the view that asked was left). A 401
// asks for the token and tries again.
export async function get(path, as = "json", signal = undefined) {
  for (;;) {
    const sent = sessionStorage.getItem(TOKEN_KEY);
    const r = await fetch(path, { headers: headers(), cache: "no-store", signal });
    if (r.status === 401) {
      // A late 401 for a token already replaced says nothing about the new one.
      if (sessionStorage.getItem(TOKEN_KEY) === sent) {
        sessionStorage.removeItem(TOKEN_KEY);
        await askForToken(sent ? "that token is not this server's" : "");
      }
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
