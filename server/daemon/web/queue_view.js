// The queue: every job, newest first, with its state, progress and ETA. Jobs that run are
// followed by their events' long poll; the list itself is read again to see new jobs.
import { get, isAbort } from "./api.js";
import { followJob, progressCell } from "./live_job.js";

const LIST_EVERY_MS = 5000;
const FOLLOWED_AT_ONCE = 4;  // long polls hold connections; a browser has ~6 per server

function cm(a) { return `${(a * 100).toPrecision(3)} cm`; }

function describe(job) {
  const r = job.request || {};
  const parts = [];
  if (Array.isArray(r.amplitudes)) parts.push(`A0 = ${r.amplitudes.map(cm).join(", ")}`);
  else if (r.amplitude !== undefined) parts.push(`A0 = ${cm(r.amplitude)}`);
  else if (r.scene?.drive?.amplitude !== undefined) parts.push(`A0 = ${cm(r.scene.drive.amplitude)}`);
  if (r.kind === "run" && r.scene?.drive) parts.push(`f = ${r.scene.drive.frequency} Hz`);
  if (r.accuracy || r.scene?.accuracy) parts.push(`accuracy ${r.accuracy || r.scene.accuracy}`);
  if (r.label) parts.push(r.label);
  return parts.join(", ");
}

function row(job) {
  const tr = document.createElement("tr");
  tr.dataset.job = job.id;
  tr.dataset.state = job.state;
  const cells = [
    Object.assign(document.createElement("a"), { href: `#/jobs/${job.id}`, textContent: job.id }),
    job.kind, describe(job), job.state, progressCell(job), job.created.replace("T", " ").slice(0, 19),
    job.owner || "–"];
  for (const c of cells) {
    const td = document.createElement("td");
    if (c instanceof Node) td.appendChild(c); else td.textContent = c;
    tr.appendChild(td);
  }
  tr.children[3].className = "state " + job.state;
  return tr;
}

export function queueView(root, signal) {
  root.innerHTML = `<h1>Jobs</h1><p id="jobs-problem" class="error" hidden></p>
    <table id="jobs"><thead><tr><th>id</th><th>kind</th>
    <th>what</th><th>state</th><th>progress</th><th>submitted (UTC)</th><th>by</th></tr></thead>
    <tbody></tbody></table><p id="jobs-empty" hidden>No jobs yet: submit one with
    <code>granlab submit</code> or <code>granlab fc</code>.</p>`;
  const body = root.querySelector("tbody"), problem = root.querySelector("#jobs-problem");
  const followed = new Set();
  let timer = null;
  signal.addEventListener("abort", () => clearTimeout(timer));

  const show = (job) => {
    const old = body.querySelector(`tr[data-job="${job.id}"]`);
    if (old) old.replaceWith(row(job));
  };
  const refresh = async () => {
    try {
      const { jobs } = await get("/v1/jobs?limit=100", "json", signal);
      problem.hidden = true;
      root.querySelector("#jobs-empty").hidden = jobs.length > 0;
      body.replaceChildren(...jobs.map(row));
      for (const job of jobs) {
        const active = job.state === "queued" || job.state === "running";
        if (active && !followed.has(job.id) && followed.size < FOLLOWED_AT_ONCE) {
          followed.add(job.id);
          followJob(job.id, show, signal).finally(() => followed.delete(job.id));
        }
      }
    } catch (e) {
      if (isAbort(e)) return;
      problem.textContent = "could not read the job list: " + e.message;
      problem.hidden = false;
    }
    if (!signal.aborted) timer = setTimeout(refresh, LIST_EVERY_MS);
  };
  refresh();
}
