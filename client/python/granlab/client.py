"""granlab.Client: granlabd's HTTP API over one requests session. Jobs come back as Job futures,
results as values, series and runs as pandas DataFrames, frames as NumPy arrays."""
from __future__ import annotations

import io
import os
from dataclasses import dataclass
from typing import Any, Dict, List, Mapping, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt
import pandas as pd
import requests

from . import _address
from .errors import ConnectionFailed, InvalidArgument, api_error
from .jobs import Job

Length = Union[str, float]

_QUANTITIES = ("time", "cycle", "e_kin", "t_gran", "e_rot", "vx_mean", "vy_mean", "y_mean",
               "contacts")
_STATES = ("queued", "running", "succeeded", "failed", "cancelled")
_AUDIT_ACTIONS = ("submit", "cancel", "prune", "backup")


@dataclass(frozen=True)
class Frame:
    """One stored particle frame: when it was taken, and one array per column of the LAMMPS
    dump (id, type, x, y, z, vx, vy, vz, omegaz, radius, mass, contacts)."""
    k: int
    step: int
    time: float
    cycle: int
    phase: str
    columns: Dict[str, npt.NDArray[np.float64]]


def _scene_fields(scene: Dict[str, Any], fields: Mapping[str, Any]) -> Dict[str, Any]:
    """Dotted fields ("contact.kn") set into a copy of the scene, as the CLI's --set does."""
    out: Dict[str, Any] = {k: v for k, v in scene.items()}
    for key, value in fields.items():
        parts = key.split(".")
        node = out
        for p in parts[:-1]:
            child = node.get(p)
            node[p] = dict(child) if isinstance(child, dict) else {}
            node = node[p]
        node[parts[-1]] = value
    return out


class Client:
    """A connection to granlabd. `server` and `token` default as the CLI's do (GRANLAB_SERVER,
    ~/.config/granlab/config.json, http://127.0.0.1:8765). Use it as a context manager, or call
    close(); one HTTP session is reused for every request."""

    def __init__(self, server: Optional[str] = None, token: Optional[str] = None,
                 timeout: float = 90.0) -> None:
        self.server, self._token = _address.resolve(server, token)
        self.timeout = timeout
        self._session = requests.Session()
        if self._token:
            self._session.headers["Authorization"] = f"Bearer {self._token}"

    def __enter__(self) -> "Client":
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()

    def close(self) -> None:
        self._session.close()

    def __repr__(self) -> str:
        return f"<granlab.Client {self.server}>"

    # --- HTTP -------------------------------------------------------------------------------
    def _request(self, method: str, path: str, *, params: Optional[Dict[str, Any]] = None,
                 body: Any = None, timeout: Optional[float] = None,
                 stream: bool = False) -> requests.Response:
        try:
            r = self._session.request(method, self.server + path, params=params,
                                      json=body if method == "POST" else None,
                                      timeout=timeout or self.timeout, stream=stream)
        except requests.ConnectionError as e:
            raise ConnectionFailed(self.server, str(e.args[0] if e.args else e)) from e
        except requests.Timeout as e:
            raise ConnectionFailed(self.server, f"no answer within {timeout or self.timeout} s") from e
        if r.status_code >= 400:
            try:
                problem: Any = r.json()
            except ValueError:
                problem = r.text
            raise api_error(r.status_code, problem)
        return r

    def _get(self, path: str, params: Optional[Dict[str, Any]] = None,
             timeout: Optional[float] = None) -> Any:
        return self._request("GET", path, params=params, timeout=timeout).json()

    def _post(self, path: str, body: Any) -> Any:
        return self._request("POST", path, body=body).json()

    # --- the service --------------------------------------------------------------------------
    def health(self) -> Dict[str, Any]:
        return dict(self._get("/v1/health"))

    def presets(self) -> List[Dict[str, Any]]:
        """The accuracy presets: knobs, measured error and cost (granlab presets)."""
        return list(self._get("/v1/presets")["presets"])

    # --- jobs ---------------------------------------------------------------------------------
    def submit(self, request: Dict[str, Any]) -> Job:
        """POST /v1/jobs with a request as docs/api.md writes it."""
        if not isinstance(request, dict) or request.get("kind") not in ("run", "sweep", "fc_search"):
            raise InvalidArgument("request.kind", request.get("kind") if isinstance(request, dict)
                                  else request, '"run", "sweep" or "fc_search"')
        return Job(self, self._post("/v1/jobs", request))

    def fc(self, amplitude: Length = "3cm", accuracy: Optional[str] = "quick",
           tolerance: Union[str, float, None] = None, scene: Optional[Dict[str, Any]] = None,
           set: Optional[Mapping[str, Any]] = None, max_runs: Optional[int] = None,
           exponent_points: Optional[int] = None, **fields: Any) -> Job:
        """An f_c search at one amplitude, as `granlab fc`: the ristow1997 scene (or `scene`)
        with the accuracy preset, and fields set as `set={"contact.kn": 1e6}` or as keywords
        with "__" for the dot (`contact__kn=1e6`). The tolerance defaults to the preset's."""
        body: Dict[str, Any] = {"kind": "fc_search",
                                "scene": self._scene(scene, accuracy, set, fields),
                                "amplitude": _address.length(amplitude, "amplitude")}
        if tolerance is not None:
            body["tolerance"] = _address.fraction(tolerance, "tolerance")
        if max_runs is not None:
            body["max_runs"] = max_runs
        if exponent_points is not None:
            body["exponent_points"] = exponent_points
        return self.submit(body)

    def sweep(self, scene: Optional[Dict[str, Any]] = None, amplitudes: Sequence[Length] = ("3cm",),
              frequencies: Sequence[float] = (), accuracy: Optional[str] = None,
              chain: bool = False, set: Optional[Mapping[str, Any]] = None, **fields: Any) -> Job:
        """One run per (amplitude, frequency), as `granlab submit --amplitudes … --frequencies …`;
        `chain=True` runs the frequencies in order, each from the previous run's end state."""
        if not frequencies:
            raise InvalidArgument("frequencies", list(frequencies), "at least one frequency (Hz)")
        for i, f in enumerate(frequencies):
            if not isinstance(f, (int, float)) or isinstance(f, bool) or not f > 0:
                raise InvalidArgument(f"frequencies[{i}]", f, "a number > 0 (Hz)")
        body: Dict[str, Any] = {"kind": "sweep", "scene": self._scene(scene, accuracy, set, fields),
                                "amplitudes": [_address.length(a, f"amplitudes[{i}]")
                                               for i, a in enumerate(amplitudes)],
                                "frequencies": [float(f) for f in frequencies]}
        if chain:
            body["chain"] = True
        return self.submit(body)

    @staticmethod
    def _scene(scene: Optional[Dict[str, Any]], accuracy: Optional[str],
               set: Optional[Mapping[str, Any]], fields: Mapping[str, Any]) -> Dict[str, Any]:
        s: Dict[str, Any] = dict(scene) if scene is not None else {"preset": "ristow1997"}
        if accuracy is not None:
            s["accuracy"] = accuracy
        dotted = dict(set or {})
        dotted.update({k.replace("__", "."): v for k, v in fields.items()})
        return _scene_fields(s, dotted)

    def job(self, job_id: int) -> Job:
        return Job(self, self._get(f"/v1/jobs/{int(job_id)}"))

    def jobs(self, state: Optional[str] = None, limit: int = 100) -> List[Job]:
        """The newest jobs first, at most `limit`, of one state if given."""
        if state is not None and state not in _STATES:
            raise InvalidArgument("state", state, ", ".join(_STATES))
        if not 1 <= limit <= 500:
            raise InvalidArgument("limit", limit, "1 to 500 (the server's page)")
        params: Dict[str, Any] = {"limit": limit}
        if state:
            params["state"] = state
        return [Job(self, j) for j in self._get("/v1/jobs", params)["jobs"]]

    # --- runs ---------------------------------------------------------------------------------
    def run(self, run_id: int) -> Dict[str, Any]:
        """GET /v1/runs/{id}: the run with its canonical scene and the engine's summary."""
        return dict(self._get(f"/v1/runs/{int(run_id)}"))

    def series(self, run: int, quantities: Sequence[str] = ("time", "e_kin", "t_gran"),
               every: int = 1) -> pd.DataFrame:
        """A run's sampled time series, one column per quantity after `step`: read from the
        API's CSV stream straight into the DataFrame (the reply is not held twice)."""
        for q in quantities:
            if q not in _QUANTITIES and q != "step":
                raise InvalidArgument("quantities", q, ", ".join(_QUANTITIES))
        if not isinstance(every, int) or every < 1:
            raise InvalidArgument("every", every, "an integer ≥ 1")
        r = self._request("GET", f"/v1/runs/{int(run)}/series", stream=True,
                          params={"quantity": ",".join(quantities), "every": every,
                                  "format": "csv"})
        r.raw.decode_content = True
        try:
            return pd.read_csv(r.raw, engine="c")
        finally:
            r.close()

    def frames(self, run: int) -> List[Frame]:
        """A run's stored particle frames (scenes with output.snapshots), as arrays."""
        out = []
        listing = self._get(f"/v1/runs/{int(run)}/frames")
        for f in listing.get("frames", []):
            text = self._request("GET", f"/v1/runs/{int(run)}/frames/{f['k']}",
                                 params={"format": "dump"}).text
            lines = text.splitlines()
            head = next(i for i, line in enumerate(lines) if line.startswith("ITEM: ATOMS"))
            names = lines[head].split()[2:]
            data = np.loadtxt(io.StringIO("\n".join(lines[head + 1:])), ndmin=2)
            out.append(Frame(int(f["k"]), int(f["step"]), float(f["time"]), int(f["cycle"]),
                             str(f["phase"]),
                             {n: data[:, i] for i, n in enumerate(names)}))
        return out

    # --- the server's admin (role admin when the server has named tokens) ---------------------
    def backup(self, path: Union[str, "os.PathLike[str]"]) -> int:
        """A consistent copy of the server's database, taken while it runs, written to `path`
        (as path + ".partial", renamed when whole; an existing file is never replaced). Its
        bytes. Restore with granlabd --restore FILE."""
        target = os.fspath(path)
        if os.path.exists(target):
            raise InvalidArgument("path", target, "a file that does not exist yet")
        partial = target + ".partial"
        r = self._request("POST", "/v1/admin/backup", body={}, timeout=3600, stream=True)
        try:
            with open(partial, "wb") as f:
                for chunk in r.iter_content(1 << 20):
                    f.write(chunk)
        finally:
            r.close()
        os.replace(partial, target)
        return os.path.getsize(target)

    def prune(self, samples_older_than: Union[str, float]) -> Dict[str, Any]:
        """Drops the samples of runs that ended longer ago than this ("90d", "12h", "30m",
        "45s" or seconds); their results, cycle means, cost and frames stay. What went."""
        seconds = _address.duration(samples_older_than, "samples_older_than")
        return dict(self._request("POST", "/v1/admin/prune",
                                  body={"samples_older_than_seconds": seconds},
                                  timeout=3600).json())

    def audit(self, user: Optional[str] = None, action: Optional[str] = None,
              limit: int = 100) -> pd.DataFrame:
        """The audit log's newest `limit` entries, oldest first: time, user, role, action,
        target, status and detail (a dict) per row."""
        if action is not None and action not in _AUDIT_ACTIONS:
            raise InvalidArgument("action", action, ", ".join(_AUDIT_ACTIONS))
        if not isinstance(limit, int) or not 1 <= limit <= 1000:
            raise InvalidArgument("limit", limit, "1 to 1000 (the server's page)")
        params: Dict[str, Any] = {"limit": limit}
        if user is not None:
            params["user"] = user
        if action is not None:
            params["action"] = action
        entries = list(reversed(self._get("/v1/admin/audit", params)["entries"]))
        columns = ["id", "time", "user", "role", "action", "target", "status", "detail"]
        frame = pd.DataFrame(entries, columns=columns)
        frame["time"] = pd.to_datetime(frame["time"], utc=True)
        return frame
