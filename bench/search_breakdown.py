"""Where an f_c search's cost went: one markdown row per run (frequency, purpose, solid stop,
side of the job's f_c, settle / transient / measured steps, CPU, steps/s), then the totals of
solid-stopped against full-length runs, runs below against above f_c, and settling against
the drive.

    search_breakdown.py DB_OR_URL JOB_ID [--json] [--token-file FILE]

DB_OR_URL is a granlabd address (http://127.0.0.1:8765: GET /v1/jobs/{id}, its runs and
their summaries, docs/api.md) or its SQLite file, which is opened read-only
(file:PATH?mode=ro), so it can be read while the daemon writes it.

CPU per phase comes from the run summary when the engine records it (`phases`: settle,
transient, measured, each with steps and cpu_seconds; the rest of the run's CPU, packing and dt
calibration, is shown as setup). Otherwise it is estimated and marked "est.": settling (setup
included) against the drive by the phases' wall time (the summary's drive steps/s against its
total wall time), the drive's transient against its measured cycles by their steps (cycle
count x steps per cycle)."""
import argparse
import json
import math
import os
import re
import sqlite3
import sys
import urllib.error
import urllib.parse
import urllib.request

PHASES = ("settle", "transient", "measured")
FC_EVENT = re.compile(r"f_c = ([0-9.eE+-]+) ± ([0-9.eE+-]+) Hz")


class ApiSource:
    def __init__(self, url, token=None):
        self.url = url.rstrip("/")
        self.token = token

    def get(self, path):
        req = urllib.request.Request(self.url + path)
        if self.token:
            req.add_header("Authorization", "Bearer " + self.token)
        try:
            with urllib.request.urlopen(req, timeout=60) as r:
                return json.loads(r.read())
        except urllib.error.HTTPError as e:
            if e.code == 409:  # no result yet
                return None
            raise SystemExit(f"{self.url}{path}: HTTP {e.code}: {e.read().decode(errors='replace')}")

    def job(self, job_id):
        j = self.get(f"/v1/jobs/{job_id}")
        return {"id": j["id"], "kind": j["kind"], "state": j["state"]}

    def runs(self, job_id):
        out = []
        for r in self.get(f"/v1/jobs/{job_id}/runs")["runs"]:
            full = self.get(f"/v1/runs/{r['id']}")
            out.append(run_record(r["id"], r["frequency"], r["purpose"], r["state"],
                                  r.get("cached_from"), r["cost"]["steps"],
                                  r["cost"]["cpu_seconds"], r["cost"]["wall_seconds"],
                                  full.get("summary"), full.get("scene")))
        return out

    def result(self, job_id):
        return self.get(f"/v1/jobs/{job_id}/result")

    def event_messages(self, job_id):
        return [e["message"] for e in self.get(f"/v1/jobs/{job_id}/events?after=0")["events"]]


class DbSource:
    def __init__(self, path):
        if not os.path.exists(path):
            raise SystemExit(f"DB_OR_URL: got {path!r}; allowed: an http(s):// address or an "
                             "existing granlabd SQLite file")
        uri = "file:" + urllib.parse.quote(os.path.abspath(path)) + "?mode=ro"
        self.db = sqlite3.connect(uri, uri=True)

    def job(self, job_id):
        row = self.db.execute("SELECT id, kind, state FROM jobs WHERE id = ?", (job_id,)).fetchone()
        if row is None:
            raise SystemExit(f"JOB_ID: got {job_id}; allowed: a job in the database "
                             f"(it has {self.db.execute('SELECT count(*) FROM jobs').fetchone()[0]})")
        return {"id": row[0], "kind": row[1], "state": row[2]}

    def runs(self, job_id):
        q = ("SELECT id, frequency, purpose, state, cached_from, steps, cpu_seconds, wall_seconds, "
             "summary, scene FROM runs WHERE job_id = ? ORDER BY id")
        return [run_record(*r[:8], json.loads(r[8]) if r[8] else None, json.loads(r[9]))
                for r in self.db.execute(q, (job_id,))]

    def result(self, job_id):
        row = self.db.execute("SELECT result FROM results WHERE job_id = ?", (job_id,)).fetchone()
        return json.loads(row[0]) if row else None

    def event_messages(self, job_id):
        return [m for (m,) in self.db.execute(
            "SELECT message FROM job_events WHERE job_id = ? ORDER BY id", (job_id,))]


def run_record(rid, f, purpose, state, cached_from, steps, cpu, wall, summary, scene):
    run = (scene or {}).get("run", {})
    return {"id": rid, "frequency": f, "purpose": purpose, "state": state,
            "cached_from": cached_from, "steps": steps or 0, "cpu_seconds": cpu or 0.0,
            "wall_seconds": wall or 0.0, "summary": summary if isinstance(summary, dict) else None,
            "transient_cycles": run.get("transient_cycles")}


def recorded_phases(summary):
    """Per-phase steps and CPU when the engine wrote them, else None."""
    p = summary.get("phases")
    if isinstance(p, dict) and all(isinstance(p.get(k), dict) and "cpu_seconds" in p[k]
                                   for k in PHASES):
        return {k: {"steps": p[k].get("steps"), "cpu": p[k]["cpu_seconds"]} for k in PHASES}
    return None


def step_split(run, summary):
    """settle, transient, measured steps: the drive cut at its transient cycles."""
    settle, drive = summary.get("settle_steps", 0), summary.get("drive_steps", 0)
    dt, f, cycles = summary.get("dt"), run["frequency"], run["transient_cycles"] or 0
    transient = min(drive, round(cycles / (f * dt))) if dt else 0
    return {"settle": settle, "transient": transient, "measured": drive - transient}


def phase_costs(run):
    """Per phase: steps and CPU seconds, and whether the CPU split is measured or estimated."""
    zero = {k: {"steps": 0, "cpu": 0.0} for k in PHASES + ("setup",)}
    s = run["summary"]
    if run["cached_from"] is not None or s is None or (run["state"] != "succeeded"
                                                       and not run["steps"]):
        return zero, "none"  # a cached run cost nothing; an unfinished one has no summary yet
    steps = step_split(run, s)
    rec = recorded_phases(s)
    if rec:
        out = {k: {"steps": steps[k] if rec[k]["steps"] is None else rec[k]["steps"],
                   "cpu": rec[k]["cpu"]} for k in PHASES}
        out["setup"] = {"steps": 0, "cpu": run["cpu_seconds"] - sum(v["cpu"] for v in out.values())}
        return out, "recorded"
    total_steps = sum(steps.values())
    cpu = run["cpu_seconds"]
    # Settle against drive by wall time when the summary has the drive's own speed.
    sps, wall = s.get("steps_per_second") or 0, s.get("wall_seconds") or 0
    drive_steps = steps["transient"] + steps["measured"]
    drive_wall = drive_steps / sps if sps > 0 else math.nan
    if wall > 0 and 0 <= drive_wall <= wall:
        drive_cpu, how = cpu * drive_wall / wall, "est. (wall, steps)"
    else:
        drive_cpu = cpu * drive_steps / total_steps if total_steps else 0.0
        how = "est. (steps)"
    out = {"settle": {"steps": steps["settle"], "cpu": cpu - drive_cpu},
           "setup": {"steps": 0, "cpu": 0.0}}
    for k in ("transient", "measured"):
        share = steps[k] / drive_steps if drive_steps else 0.0
        out[k] = {"steps": steps[k], "cpu": drive_cpu * share}
    return out, how


def job_fc(result, messages):
    """The job's f_c: its result's, else the planner's latest estimate in the events."""
    for a in (result or {}).get("amplitudes", []):
        if a.get("fc"):
            return a["fc"]["value"], a["fc"]["sigma"], "the job's result"
    for m in reversed(messages):
        hit = FC_EVENT.search(m)
        if hit:
            return float(hit.group(1)), float(hit.group(2)), "the planner's latest event"
    return None, None, None


def breakdown(src, job_id):
    job = src.job(job_id)
    runs = src.runs(job_id)
    result = src.result(job_id) if job["state"] in ("succeeded", "failed") else None
    fc, fc_sigma, fc_from = job_fc(result, src.event_messages(job_id))
    rows = []
    for r in runs:
        phases, how = phase_costs(r)
        s = r["summary"] or {}
        ended = r["state"] in ("succeeded", "failed", "cancelled")
        rows.append({
            "id": r["id"], "frequency": r["frequency"], "purpose": r["purpose"], "state": r["state"],
            "cached_from": r["cached_from"], "solid_stop": "solid_stop" in s, "ended": ended,
            "settle_reused": bool(s.get("settle_reused")),
            "side": None if fc is None else ("below" if r["frequency"] < fc else "above"),
            "steps": r["steps"], "cpu_seconds": r["cpu_seconds"], "wall_seconds": r["wall_seconds"],
            "phases": phases, "cpu_split": how})
    totals = {}

    def add(name, row):
        t = totals.setdefault(name, {"runs": 0, "steps": 0, "cpu_seconds": 0.0})
        t["runs"] += 1
        t["steps"] += row["steps"]
        t["cpu_seconds"] += row["cpu_seconds"]

    for row in rows:
        add("all", row)
        if row["cached_from"] is not None:
            add("cached", row)
        elif not row["ended"]:
            add("not ended", row)
        else:
            add("solid-stopped" if row["solid_stop"] else "full length", row)
        if row["side"]:
            add(f"{row['side']} f_c", row)
    phases = {k: {"steps": sum(r["phases"][k]["steps"] for r in rows),
                  "cpu_seconds": sum(r["phases"][k]["cpu"] for r in rows)}
              for k in PHASES + ("setup",)}
    phases["drive"] = {q: phases["transient"][q] + phases["measured"][q]
                       for q in ("steps", "cpu_seconds")}
    return {"job": job, "fc": None if fc is None else {"value": fc, "sigma": fc_sigma, "from": fc_from},
            "runs": rows, "totals": totals, "phases": phases,
            "job_cost": (result or {}).get("cost")}


def markdown(b):
    out = []
    w = out.append
    j = b["job"]
    fc = b["fc"]
    w(f"# Job {j['id']} ({j['kind']}, {j['state']})\n")
    w(f"f_c = {fc['value']:.4f} ± {fc['sigma']:.4f} Hz (from {fc['from']})\n" if fc else
      "f_c: not known yet (no result and no estimate in the events)\n")
    w("| run | f (Hz) | purpose | state | solid stop | vs f_c | settle steps | transient steps | "
      "measured steps | CPU (s) | CPU settle / transient / measured (s) | CPU split | steps/s |")
    w("|---:|---:|---|---|---|---|---:|---:|---:|---:|---|---|---:|")
    for r in b["runs"]:
        p = r["phases"]
        state = f"cached from {r['cached_from']}" if r["cached_from"] is not None else r["state"]
        sps = r["steps"] / r["cpu_seconds"] if r["cpu_seconds"] > 0 else None
        w(f"| {r['id']} | {r['frequency']:.4f} | {r['purpose']} | {state} | "
          f"{'yes' if r['solid_stop'] else 'no'} | {r['side'] or '?'} | "
          f"{p['settle']['steps']:,}{' (layer reused)' if r['settle_reused'] else ''} | "
          f"{p['transient']['steps']:,} | {p['measured']['steps']:,} | "
          f"{r['cpu_seconds']:.1f} | {p['settle']['cpu']:.1f} / {p['transient']['cpu']:.1f} / "
          f"{p['measured']['cpu']:.1f} | {r['cpu_split']} | {'—' if sps is None else f'{sps:,.0f}'} |")
    w("\nsteps/s: the run's steps over its CPU seconds. CPU split \"est.\": not recorded by the "
      "engine; settling (with the setup) against the drive by the phases' wall time, transient "
      "against measured cycles by their steps. \"recorded\": the engine's per-phase CPU; the "
      "rest of the run's CPU is setup (packing, dt calibration).\n")
    total_cpu = b["totals"]["all"]["cpu_seconds"] if "all" in b["totals"] else 0.0
    w("| runs | count | steps | CPU (s) | share of CPU |")
    w("|---|---:|---:|---:|---:|")
    for name in ("all", "solid-stopped", "full length", "cached", "not ended", "below f_c",
                 "above f_c"):
        t = b["totals"].get(name)
        if t:
            share = 100 * t["cpu_seconds"] / total_cpu if total_cpu else 0.0
            w(f"| {name} | {t['runs']} | {t['steps']:,} | {t['cpu_seconds']:.1f} | {share:.1f} % |")
    w("\n| phase | steps | CPU (s) | share of CPU |")
    w("|---|---:|---:|---:|")
    for name in ("setup", "settle", "transient", "measured", "drive"):
        t = b["phases"][name]
        if name == "setup" and not t["cpu_seconds"]:
            continue
        share = 100 * t["cpu_seconds"] / total_cpu if total_cpu else 0.0
        w(f"| {name} | {t['steps']:,} | {t['cpu_seconds']:.1f} | {share:.1f} % |")
    c = b["job_cost"]
    if c:
        w(f"\nThe job's own cost (its result): {c['runs']} runs, {c['steps']:,} steps, "
          f"{c['cpu_seconds']:.1f} CPU s, {c['wall_seconds']:.0f} s wall.")
    return "\n".join(out)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("source", metavar="DB_OR_URL")
    ap.add_argument("job_id", metavar="JOB_ID", type=int)
    ap.add_argument("--json", action="store_true", help="the same figures as JSON")
    ap.add_argument("--token-file", help="the daemon's token (default: GRANLAB_TOKEN_FILE, "
                                         "GRANLAB_TOKEN)")
    a = ap.parse_args(argv)
    if a.source.startswith(("http://", "https://")):
        token_file = a.token_file or os.environ.get("GRANLAB_TOKEN_FILE")
        token = (open(token_file).readline().strip() if token_file
                 else os.environ.get("GRANLAB_TOKEN"))
        src = ApiSource(a.source, token)
    else:
        src = DbSource(a.source)
    b = breakdown(src, a.job_id)
    print(json.dumps(b, indent=1) if a.json else markdown(b))


if __name__ == "__main__":
    sys.exit(main())
