// Follows a job the way scripts are told to (docs/api.md): a long poll on its events, asking
// for those after the last one seen. Every answer carries the job, so its progress is fresh
// at least every WAIT seconds and its state changes show at once.
import { get, ApiError, isAbort } from "./api.js";

const WAIT = 2;

function retryable(e) {  // the server restarting or busy, not a request it refuses
  return !(e instanceof ApiError) || e.status === 429 || e.status >= 500;
}

// Calls onUpdate(job, newEvents) until the job ends, `signal` aborts (the view was left) or
// the server refuses (onError(e): no such job, say).
export async function followJob(id, onUpdate, signal, onError = () => {}) {
  let after = 0;
  while (!signal.aborted) {
    let r;
    try {
      r = await get(`/v1/jobs/${id}/events?after=${after}&wait=${WAIT}`, "json", signal);
    } catch (e) {
      if (isAbort(e) || signal.aborted) return;
      if (!retryable(e)) return onError(e);
      await new Promise((ok) => setTimeout(ok, 3000));
      continue;
    }
    after = r.last_event_id;
    onUpdate(r.job, r.events);
    if (["succeeded", "failed", "cancelled"].includes(r.job.state)) return;
  }
}

export function progressText(job) {
  const p = job.progress || {};
  const frac = p.steps_planned > 0 ? p.steps_done / p.steps_planned : 0;
  const runs = `runs ${p.runs_done}/${p.runs_planned}${p.more_runs_possible ? "+" : ""}`;
  return { fraction: Math.min(1, frac), runs, eta: formatDuration(p.eta_seconds) };
}

export function formatDuration(s) {
  if (s === null || s === undefined || !Number.isFinite(s)) return "–";
  if (s < 90) return `${Math.round(s)} s`;
  if (s < 5400) return `${Math.round(s / 60)} min`;
  return `${(s / 3600).toFixed(1)} h`;
}

// A progress bar and its text, as one element.
export function progressCell(job) {
  const { fraction, runs, eta } = progressText(job);
  const cell = document.createElement("div");
  cell.className = "progress";
  const bar = document.createElement("div");
  bar.className = "bar";
  bar.style.width = `${(100 * fraction).toFixed(1)}%`;
  const text = document.createElement("span");
  text.className = "progress-text";
  text.textContent = `${(100 * fraction).toFixed(1)} % · ${runs} · ETA ${eta}`;
  cell.append(bar, text);
  return cell;
}
