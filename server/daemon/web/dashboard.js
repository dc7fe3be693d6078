// The dashboard's entry: a hash router over three read-only views (#/ the queue, #/jobs/N a
// job, #/runs/N a run). Errors are shown on the page and kept in window.granlabErrors, which
// the browser test reads beside the console.
import { get } from "./api.js";
import { queueView } from "./queue_view.js";
import { jobView } from "./job_view.js";
import { runView } from "./run_view.js";

window.granlabErrors = [];
let leave = null;

function fail(e) {
  window.granlabErrors.push(String(e && e.message ? e.message : e));
  const p = Object.assign(document.createElement("p"), { className: "error", textContent: String(e.message || e) });
  document.getElementById("view").prepend(p);
}

window.addEventListener("error", (e) => window.granlabErrors.push(e.message));
window.addEventListener("unhandledrejection", (e) => fail(e.reason));

async function route() {
  if (leave) leave();
  leave = null;
  const root = document.getElementById("view");
  root.replaceChildren();
  const m = location.hash.match(/^#\/(jobs|runs)\/(\d+)$/);
  try {
    if (!m) leave = queueView(root);
    else if (m[1] === "jobs") leave = jobView(root, Number(m[2]));
    else await runView(root, Number(m[2]));
  } catch (e) {
    fail(e);
  }
}

async function serverLine() {
  const h = await get("/v1/health");
  document.getElementById("server-line").textContent =
    `granlabd ${h.version} · ${h.workers} workers · executor ${h.executor} · ` +
    (h.ready ? "ready" : "not ready");
}

window.addEventListener("hashchange", route);
serverLine().catch(fail);
route();
