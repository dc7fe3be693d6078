// The dashboard's entry: a hash router over three read-only views (#/ the queue, #/jobs/N a
// job, #/runs/N a run). Each view gets its own element and an AbortSignal that is raised when
// it is left, so nothing it still awaits writes into the next one. Errors are shown on the
// page and kept in window.granlabErrors, which the browser test reads beside the console.
import { get, isAbort } from "./api.js";
import { queueView } from "./queue_view.js";
import { jobView } from "./job_view.js";
import { runView } from "./run_view.js";

window.granlabErrors = [];
let current = null;  // the AbortController of the view shown

function fail(e, root) {
  if (isAbort(e)) return;
  window.granlabErrors.push(String(e && e.message ? e.message : e));
  const p = Object.assign(document.createElement("p"), { className: "error", textContent: String(e.message || e) });
  (root || document.getElementById("view")).prepend(p);
}

window.addEventListener("error", (e) => window.granlabErrors.push(e.message));
window.addEventListener("unhandledrejection", (e) => fail(e.reason));

async function route() {
  if (current) current.abort();
  current = new AbortController();
  const signal = current.signal;
  const root = document.createElement("div");
  document.getElementById("view").replaceChildren(root);
  const m = location.hash.match(/^#\/(jobs|runs)\/(\d+)$/);
  try {
    if (!m) await queueView(root, signal);
    else if (m[1] === "jobs") await jobView(root, Number(m[2]), signal);
    else await runView(root, Number(m[2]), signal);
  } catch (e) {
    if (!signal.aborted) fail(e, root);
  }
}

async function serverLine() {
  const h = await get("/v1/health");
  document.getElementById("server-line").textContent =
    `granlabd ${h.version} · ${h.workers} workers · executor ${h.executor} · ` +
    (h.ready ? "ready" : "not ready");
}

window.addEventListener("hashchange", route);
serverLine().catch((e) => fail(e));
route();
