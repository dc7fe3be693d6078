// The queue: every job, newest first, with its state, progress and ETA. Jobs that run are
// followed by their events' long poll; the list itself is read again to see new jobs.
import { get } from "./api.js";
import { followJob, progressCell } from "./live_job.js";

const LIST_EVERY_MS = 5000;
const FOLLOWED_AT_ONCE = 4;  // long polls hold connections; a browser has ~6 per server

function describe(job) {
  const r = job.request || {};
  const a = r.amplitude ?? r.scene?.drive?.amplitude;
  const parts = [];
  if (a !== undefined) parts.push(`A0 = ${(a * 100).toPrecision(3)} cm`);
  if (r.kind === "run" && r.scene?.drive) parts.push(`f = ${r.scene.drive.frequency} Hz`);
  if (r.accuracy) parts.push(`accuracy ${r.accuracy}`);
  if (r.label) parts.push(r.label);
  return parts.join(", ");
}

function row(job) {
  const tr = document.createElement("tr");
  tr.dataset.job = job.id;
  tr.dataset.state = job.state;
  const cells = [
    Object.assign(document.createElement("a"), { href: `#/jobs/${job.id}`, textContent: job.id }),
    job.kind, describe(job), job.state, progressCell(job), job.created.replace("T", " ").slice(0, 19)];
  for (const c of cells) {
    const td = document.createElement("td");
    if (c instanceof Node) td.appendChild(c); else td.textContent = c;
    tr.appendChild(td);
  }
  tr.children[3].className = "state " + job.state;
  return tr;
}

export function queueView(root) {
  root.innerHTML = `<h1>Jobs</h1><table id="jobs"><thead><tr><th>id</th><th>kind</th>
    <th>what</th><th>state</th><th>progress</th><th>submitted (UTC)</th></tr></thead>
    <tbody></tbody></table><p id="jobs-empty" hidden>No jobs yet: submit one with
    <code>granlab submit</code> or <code>granlab fc</code>.</p>`;
  const body = root.querySelector("tbody");
  const followed = new Map();
  let timer = null, stopped = false;

  const show = (job) => {
    const old = body.querySelector(`tr[data-job="${job.id}"]`);
    const fresh = row(job);
    if (old) old.replaceWith(fresh); else body.appendChild(fresh);
  };
  const refresh = async () => {
    try {
      const { jobs } = await get("/v1/jobs?limit=100");
      if (stopped) return;
      root.querySelector("#jobs-empty").hidden = jobs.length > 0;
      body.replaceChildren(...jobs.map(row));
      for (const job of jobs) {
        const active = job.state === "queued" || job.state === "running";
        if (active && !followed.has(job.id) && followed.size < FOLLOWED_AT_ONCE)
          followed.set(job.id, followJob(job.id, (j) => {
            show(j);
            if (!["queued", "running"].includes(j.state)) followed.delete(j.id);
          }));
      }
    } catch (e) {
      document.getElementById("server-line").textContent = "server not reachable: " + e.message;
    }
    if (!stopped) timer = setTimeout(refresh, LIST_EVERY_MS);
  };
  refresh();
  return () => { stopped = true; clearTimeout(timer); followed.forEach((f) => f.stop()); };
}
