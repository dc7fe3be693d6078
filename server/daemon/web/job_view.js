// One job: its state and progress (live), its events, the figures once it has a result, what
// it cost and which of the paper's settings it shortcut, and its runs.
import { get, ApiError, isAbort } from "./api.js";
import { followJob, progressCell, formatDuration } from "./live_job.js";
import { jobFigures } from "./job_figures.js";
import { formatNumber } from "./plot.js";

function table(headers, rows) {
  const t = document.createElement("table");
  t.innerHTML = `<thead><tr>${headers.map((h) => `<th>${h}</th>`).join("")}</tr></thead>`;
  const body = t.createTBody();
  for (const r of rows) {
    const tr = body.insertRow();
    for (const c of r) {
      const td = tr.insertCell();
      if (c instanceof Node) td.appendChild(c); else td.textContent = c ?? "–";
    }
  }
  return t;
}

function value(q) {
  if (!q) return "–";
  return q.sigma ? `${formatNumber(q.value)} ± ${formatNumber(q.sigma)}` : formatNumber(q.value);
}

function runLink(r) {
  return Object.assign(document.createElement("a"), { href: `#/runs/${r.id}`, textContent: r.id });
}

function costSection(root, cost) {
  if (!cost) return;
  const rows = [["CPU time", formatDuration(cost.cpu_seconds)],
                ["wall time", formatDuration(cost.wall_seconds)],
                ["runs (cached)", `${cost.runs} (${cost.cached_runs})`],
                ["steps", formatNumber(cost.steps)]];
  if (cost.solid_stops !== undefined) rows.push(["solid / converged stops", `${cost.solid_stops} / ${cost.converged_stops}`]);
  root.querySelector("#cost").replaceChildren(table(["cost", ""], rows));
  const sc = cost.shortcuts || [];
  root.querySelector("#shortcuts").replaceChildren(sc.length
    ? table(["shortcut: knob", "this job", "the paper"], sc.map((s) => [s.knob, String(s.value), String(s.paper)]))
    : Object.assign(document.createElement("p"), { textContent: "No shortcuts: the paper's settings." }));
}

export function jobView(root, id, signal) {
  root.innerHTML = `<h1>Job ${id}</h1><div id="job-head"></div>
    <section id="summary"></section><div id="figures" class="figures"></div>
    <div class="columns"><div id="cost"></div><div id="shortcuts"></div></div>
    <h2>Runs</h2><div id="runs"></div><h2>Events</h2><ol id="events"></ol>`;
  let shownResult = false;
  const head = root.querySelector("#job-head");
  // One read of the runs at a time, and one more if asked meanwhile: events come a run at a
  // time, and overlapping answers could land out of order.
  let reading = null, again = false;
  const readRuns = async () => {
    const { runs } = await get(`/v1/jobs/${id}/runs`, "json", signal);
    root.querySelector("#runs").replaceChildren(table(
      ["run", "purpose", "A0 (m)", "f (Hz)", "state", "T_gran (J)", "E_kin (J)", "CPU", "cached from"],
      runs.map((r) => [runLink(r), r.purpose, r.amplitude, formatNumber(r.frequency),
        r.samples_pruned ? `${r.state} (samples pruned)` : r.state,
                       value(r.t_gran), value(r.e_kin), formatDuration(r.cost?.cpu_seconds),
                       r.cached_from ?? ""])));
    return runs;
  };
  const showRuns = () => {
    if (reading) { again = true; return reading; }
    reading = readRuns().finally(() => {
      reading = null;
      if (again && !signal.aborted) { again = false; showRuns().catch(() => {}); }
    });
    return reading;
  };
  const showResult = async () => {
    shownResult = true;
    let result;
    try {
      result = await get(`/v1/jobs/${id}/result`, "json", signal);
    } catch (e) {
      if (e instanceof ApiError && e.status === 409) return;  // failed or cancelled: no result
      throw e;
    }
    const runs = await readRuns();
    const s = root.querySelector("#summary");
    if (result.amplitudes) {
      s.replaceChildren(table(["A0", "f_c (Hz)", "λ (E_kin)", "λ (T_gran)", "points"],
        result.amplitudes.map((a) => [`${(a.amplitude * 100).toPrecision(3)} cm`, value(a.fc),
          value(a.exponents?.e_kin), value(a.exponents?.t_gran), a.points])));
      jobFigures(root.querySelector("#figures"), result, runs);
    }
    costSection(root, result.cost);
  };
  const problem = (e) => {
    if (isAbort(e) || signal.aborted) return;
    head.replaceChildren(Object.assign(document.createElement("p"),
      { className: "error", textContent: e.message }));
  };
  return followJob(id, (job, events) => {
    const line = document.createElement("p");
    line.className = "job-line";
    const state = Object.assign(document.createElement("span"),
      { className: `state ${job.state}`, id: "job-state", textContent: job.state });
    line.append(state, ` ${job.kind}`);
    head.replaceChildren(line, progressCell(job));
    if (job.error) head.append(Object.assign(document.createElement("p"), { className: "error", textContent: job.error }));
    const list = root.querySelector("#events");
    for (const e of events) {
      const what = e.message.startsWith(e.state) ? e.message : `${e.state}: ${e.message}`;
      list.prepend(Object.assign(document.createElement("li"),
        { textContent: `${e.time.replace("T", " ").slice(0, 19)}  ${what}` }));
    }
    if (events.length) showRuns().catch(problem);
    if (!shownResult && ["succeeded", "failed", "cancelled"].includes(job.state))
      showResult().catch(problem);
  }, signal, problem);
}
