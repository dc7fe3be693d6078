"""A granlabd job as a future: its state and progress, a wait fed by the daemon's events long
poll (with a tqdm bar), its result as values, its runs as a table, and as_completed."""
from __future__ import annotations

import time
from typing import TYPE_CHECKING, Any, Dict, Iterable, Iterator, List, Optional

import pandas as pd

from .errors import ConnectionFailed, GranlabError
from .results import JobResult

if TYPE_CHECKING:
    from .client import Client

TERMINAL = ("succeeded", "failed", "cancelled")


class WaitTimeout(GranlabError, TimeoutError):
    """wait(timeout=...) ran out; the job goes on."""


class Job:
    """One job. Its attributes are as last read; `refresh()` (or `state`, `progress`) reads
    again."""

    def __init__(self, client: "Client", body: Dict[str, Any]) -> None:
        self._client = client
        self._body = body
        self.id: int = int(body["id"])
        self.kind: str = str(body.get("kind", ""))
        self._last_event = 0

    def __repr__(self) -> str:
        return f"<granlab.Job {self.id} {self.kind} {self._body.get('state')}>"

    def refresh(self) -> "Job":
        self._body = self._client._get(f"/v1/jobs/{self.id}")
        return self

    @property
    def state(self) -> str:
        if self._body.get("state") not in TERMINAL:
            self.refresh()
        return str(self._body["state"])

    @property
    def progress(self) -> Dict[str, Any]:
        if self._body.get("state") not in TERMINAL:
            self.refresh()
        return dict(self._body.get("progress") or {})

    @property
    def error(self) -> Optional[str]:
        e = self._body.get("error")
        return str(e) if e else None

    def done(self) -> bool:
        return self.state in TERMINAL

    def _poll(self, wait: int) -> List[Dict[str, Any]]:
        """One long poll: the events after the last seen, held up to `wait` s by the server."""
        r = self._client._get(f"/v1/jobs/{self.id}/events",
                              {"after": self._last_event, "wait": wait},
                              timeout=wait + 30)
        self._last_event = int(r.get("last_event_id", self._last_event))
        if isinstance(r.get("job"), dict):
            self._body = r["job"]
        return list(r.get("events", []))

    def events(self, timeout: Optional[float] = None) -> Iterator[Dict[str, Any]]:
        """The job's events as they come, until it ends (or `timeout` s pass)."""
        deadline = None if timeout is None else time.monotonic() + timeout
        while True:
            left = None if deadline is None else deadline - time.monotonic()
            if left is not None and left <= 0:
                raise WaitTimeout(f"job {self.id} still {self._body.get('state')} after {timeout} s")
            for e in self._poll_retrying(int(min(30, left if left is not None else 30))):
                yield e
            if self._body.get("state") in TERMINAL:
                return

    def _poll_retrying(self, wait: int) -> List[Dict[str, Any]]:
        # A daemon that restarts meanwhile comes back with the same jobs: retry until it does.
        try:
            return self._poll(max(wait, 0))
        except ConnectionFailed:
            time.sleep(1.0)
            return []

    def wait(self, timeout: Optional[float] = None, progress: bool = True) -> "Job":
        """Until the job ends; a tqdm bar of its steps when `progress`. Ctrl-C stops waiting and
        leaves the job running. Raises WaitTimeout after `timeout` s."""
        bar = None
        if progress:
            from tqdm.auto import tqdm
            bar = tqdm(total=1.0, desc=f"job {self.id}", unit="", bar_format=(
                "{desc}: {percentage:3.0f}%|{bar}| {postfix}"))
        try:
            for _ in self.events(timeout):
                self._show(bar)
            self._show(bar)
        finally:
            if bar is not None:
                bar.close()
        return self

    def _show(self, bar: Any) -> None:
        if bar is None:
            return
        p = self._body.get("progress") or {}
        planned = float(p.get("steps_planned") or 0)
        done = float(p.get("steps_done") or 0)
        bar.n = min(done / planned, 1.0) if planned > 0 else 0.0
        more = "+" if p.get("more_runs_possible") else ""
        bar.set_postfix_str(f"{self._body.get('state')}, runs {p.get('runs_done', 0)}/"
                            f"{p.get('runs_planned', 0)}{more}", refresh=False)
        bar.refresh()

    def result(self, timeout: Optional[float] = None) -> JobResult:
        """The analysed result, waiting (quietly) for the job to end first. A cancelled job, and a
        failed one without a result, raise the server's Conflict."""
        if self._body.get("state") not in TERMINAL:
            self.wait(timeout, progress=False)
        return JobResult.of(self._client._get(f"/v1/jobs/{self.id}/result"))

    def cancel(self) -> "Job":
        self._body = self._client._post(f"/v1/jobs/{self.id}/cancel", None)
        return self

    def runs(self) -> pd.DataFrame:
        """One row per run: id, A0 (m), f (Hz), state, T_gran and E_kin with σ, CPU, cached."""
        rows = []
        for r in self._client._get(f"/v1/jobs/{self.id}/runs")["runs"]:
            t, e = r.get("t_gran") or {}, r.get("e_kin") or {}
            rows.append({"id": r["id"], "amplitude": r["amplitude"], "frequency": r["frequency"],
                         "state": r["state"], "purpose": r.get("purpose"),
                         "t_gran": t.get("value"), "t_gran_sigma": t.get("sigma"),
                         "e_kin": e.get("value"), "e_kin_sigma": e.get("sigma"),
                         "cpu_seconds": (r.get("cost") or {}).get("cpu_seconds"),
                         "cached": bool(r.get("cached"))})
        columns = ["id", "amplitude", "frequency", "state", "purpose", "t_gran", "t_gran_sigma",
                   "e_kin", "e_kin_sigma", "cpu_seconds", "cached"]
        return pd.DataFrame(rows, columns=columns).astype(
            {"t_gran": float, "t_gran_sigma": float, "e_kin": float, "e_kin_sigma": float,
             "cpu_seconds": float})


def as_completed(jobs: Iterable[Job], timeout: Optional[float] = None) -> Iterator[Job]:
    """The jobs in the order they end (those already ended first). Long-polls the oldest
    pending one, looking at the others between polls."""
    pending = list(jobs)
    deadline = None if timeout is None else time.monotonic() + timeout
    while pending:
        for j in [j for j in pending if j.done()]:
            pending.remove(j)
            yield j
        if not pending:
            return
        left = None if deadline is None else deadline - time.monotonic()
        if left is not None and left <= 0:
            raise WaitTimeout(f"{len(pending)} jobs still running after {timeout} s")
        pending[0]._poll_retrying(int(min(2, left if left is not None else 2)))
