// One run: what it was and cost, its E_kin over time and over one drive cycle (each measured
// cycle faint, their mean bold), and its particle frames.
import { get } from "./api.js";
import { plot, formatNumber } from "./plot.js";
import { formatDuration } from "./live_job.js";
import { snapshotViewer } from "./snapshot_viewer.js";

const MAX_SAMPLES = 20000;  // what the page reads of a series (every N-th sample beyond)

// e_kin against the phase τ = t f − cycle over the measured cycles (the transient ones are
// not part of the run's E_kin): one series per cycle, and the mean in each phase bin, as many
// bins as the most samples any cycle has.
export function phaseResolved(columns, frequency, firstCycle, cycles) {
  const byCycle = new Map();
  columns.time.forEach((t, i) => {
    const c = columns.cycle[i];
    if (c < firstCycle || c >= firstCycle + cycles) return;
    if (!byCycle.has(c)) byCycle.set(c, []);
    byCycle.get(c).push({ x: t * frequency - c, y: columns.e_kin[i] });
  });
  let bins = 1;
  for (const p of byCycle.values()) bins = Math.max(bins, p.length);
  const sum = new Array(bins).fill(0), count = new Array(bins).fill(0);
  for (const p of byCycle.values())
    for (const { x, y } of p) {
      const b = Math.min(bins - 1, Math.round(x * bins) % bins);
      sum[b] += y;
      count[b]++;
    }
  const mean = [];
  for (let b = 0; b < bins; b++) if (count[b]) mean.push({ x: b / bins, y: sum[b] / count[b] });
  return { cycles: [...byCycle.values()], mean };
}

export async function runView(root, id, signal) {
  root.innerHTML = `<h1>Run ${id}</h1><div id="run-head"></div>
    <div id="run-figures" class="figures"></div><h2>The layer</h2><div id="viewer"></div>`;
  const run = await get(`/v1/runs/${id}`, "json", signal);
  const s = run.summary || {};
  const spec = run.scene?.run || {};
  const head = root.querySelector("#run-head");
  head.innerHTML = `<p><a id="job-link"></a> · <span id="run-state"></span> ·
    A0 = ${Number(run.amplitude)} m · f = ${formatNumber(run.frequency)} Hz ·
    ${formatNumber(s.steps ?? 0)} steps at dt = ${formatNumber(s.dt ?? 0)} s ·
    ${formatNumber(s.steps_per_second ?? 0)} steps/s · CPU ${formatDuration(run.cost?.cpu_seconds)}</p>
    <p class="hash"></p>`;
  Object.assign(head.querySelector("#job-link"), { href: `#/jobs/${run.job_id}`, textContent: `job ${run.job_id}` });
  Object.assign(head.querySelector("#run-state"), { className: `state ${run.state}`, textContent: run.state });
  head.querySelector(".hash").textContent = `scene ${run.scene_hash}`;
  const figures = root.querySelector("#run-figures");
  if (run.samples_pruned) {
    // Pruned (granlab prune): the series is gone, its results and cycle means are not.
    figures.textContent = `Samples pruned on ${run.samples_pruned}: the run's results, cycle means and cost are kept.`;
    figures.className = "figures samples-pruned";
    await snapshotViewer(root.querySelector("#viewer"), id, signal);
    return;
  }
  const planned = (spec.samples_per_cycle ?? 100) * ((spec.transient_cycles ?? 0) + (spec.measured_cycles ?? 1));
  const every = Math.max(1, Math.ceil(planned / MAX_SAMPLES));
  const series = await get(`/v1/runs/${id}/series?quantity=time,cycle,e_kin&every=${every}`, "json", signal);
  const c = series.columns;
  if (series.count > 0) {
    plot(figures, { title: "E_kin over the run", xlabel: "t (s)", ylabel: "E_kin (J)",
                    series: [{ radius: 0, line: true, points: c.time.map((t, i) => ({ x: t, y: c.e_kin[i] })) }] });
    const { cycles, mean } = phaseResolved(c, run.frequency, spec.transient_cycles ?? 0,
                                           spec.measured_cycles ?? 1);
    if (cycles.length)
      plot(figures, { title: "E_kin over one drive cycle", xlabel: "phase τ (periods)",
                      ylabel: "E_kin (J)", className: "plot-phase",
                      series: cycles.slice(0, 50).map((p) => ({ radius: 0, line: true, color: "#b7c9dd", points: p }))
                        .concat([{ label: `mean of ${cycles.length} measured cycles`, radius: 0, line: true,
                                   color: "#1f3f6f", points: mean }]) });
  } else {
    figures.textContent = "No samples (yet).";
  }
  await snapshotViewer(root.querySelector("#viewer"), id, signal);
}
