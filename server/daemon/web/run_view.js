// One run: what it was and cost, its E_kin over time and over one drive cycle (each measured
// cycle faint, their mean bold), and its particle frames.
import { get } from "./api.js";
import { plot, formatNumber } from "./plot.js";
import { formatDuration } from "./live_job.js";
import { snapshotViewer } from "./snapshot_viewer.js";

// e_kin against the phase τ = t f − cycle: one series per cycle and the mean in each phase bin.
export function phaseResolved(columns, frequency) {
  const byCycle = new Map(), bins = new Map();
  columns.time.forEach((t, i) => {
    const c = columns.cycle[i], tau = t * frequency - c, e = columns.e_kin[i];
    if (!byCycle.has(c)) byCycle.set(c, []);
    byCycle.get(c).push({ x: tau, y: e });
    const b = Math.round(tau * 50) / 50;
    if (!bins.has(b)) bins.set(b, []);
    bins.get(b).push(e);
  });
  const mean = [...bins.entries()].sort((a, b) => a[0] - b[0])
    .map(([x, v]) => ({ x, y: v.reduce((s, y) => s + y, 0) / v.length }));
  return { cycles: [...byCycle.values()], mean };
}

export async function runView(root, id) {
  root.innerHTML = `<h1>Run ${id}</h1><div id="run-head"></div>
    <div id="run-figures" class="figures"></div><h2>The layer</h2><div id="viewer"></div>`;
  const run = await get(`/v1/runs/${id}`);
  const s = run.summary || {};
  const head = root.querySelector("#run-head");
  head.innerHTML = `<p><a href="#/jobs/${run.job_id}">job ${run.job_id}</a> ·
    <span class="state ${run.state}">${run.state}</span> · A0 = ${run.amplitude} m ·
    f = ${formatNumber(run.frequency)} Hz · ${formatNumber(s.steps ?? 0)} steps at
    dt = ${formatNumber(s.dt ?? 0)} s · ${formatNumber(s.steps_per_second ?? 0)} steps/s ·
    CPU ${formatDuration(run.cost?.cpu_seconds)}</p><p class="hash">scene ${run.scene_hash}</p>`;
  const figures = root.querySelector("#run-figures");
  const series = await get(`/v1/runs/${id}/series?quantity=time,cycle,e_kin`);
  const c = series.columns;
  if (series.count > 0) {
    const every = Math.max(1, Math.floor(series.count / 2000));
    plot(figures, { title: "E_kin over the run", xlabel: "t (s)", ylabel: "E_kin (J)",
                    series: [{ radius: 0, line: true,
                               points: c.time.filter((_, i) => i % every === 0)
                                 .map((t, j) => ({ x: t, y: c.e_kin[j * every] })) }] });
    const { cycles, mean } = phaseResolved(c, run.frequency);
    plot(figures, { title: "E_kin over one drive cycle", xlabel: "phase τ (periods)",
                    ylabel: "E_kin (J)", className: "plot-phase",
                    series: cycles.map((p) => ({ radius: 0, line: true, color: "#b7c9dd", points: p }))
                      .concat([{ label: `mean of ${cycles.length} cycles`, radius: 0, line: true,
                                 color: "#1f3f6f", points: mean }]) });
  } else {
    figures.textContent = "No samples (yet).";
  }
  await snapshotViewer(root.querySelector("#viewer"), id);
}
