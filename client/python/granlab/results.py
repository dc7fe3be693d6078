"""A job's result as values: every {value, sigma} of the API is one Estimate; an f_c search or
a sweep gives one AmplitudeResult per amplitude, with the scaling over amplitudes and the cost."""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional

import pandas as pd


@dataclass(frozen=True)
class Estimate:
    """A measured number and its standard error (sigma may be unknown: NaN)."""
    value: float
    sigma: float = math.nan

    @staticmethod
    def of(j: Any) -> Optional["Estimate"]:
        """The API's {"value", "sigma"} (None for null or a null value)."""
        if not isinstance(j, dict) or not isinstance(j.get("value"), (int, float)):
            return None
        s = j.get("sigma")
        return Estimate(float(j["value"]), float(s) if isinstance(s, (int, float)) else math.nan)

    def __str__(self) -> str:
        return f"{self.value:.4g}" + ("" if math.isnan(self.sigma) else f" ± {self.sigma:.2g}")


@dataclass(frozen=True)
class Shortcut:
    """Where a scene departs from the paper's settings: knob, its value, the paper's."""
    knob: str
    value: Any
    paper: Any


@dataclass(frozen=True)
class Cost:
    cpu_seconds: float
    wall_seconds: float
    runs: int
    cached_runs: int
    steps: float
    shortcuts: List[Shortcut] = field(default_factory=list)

    @staticmethod
    def of(j: Any) -> "Cost":
        j = j if isinstance(j, dict) else {}
        return Cost(float(j.get("cpu_seconds", 0.0)), float(j.get("wall_seconds", 0.0)),
                    int(j.get("runs", 0)), int(j.get("cached_runs", 0)), float(j.get("steps", 0)),
                    [Shortcut(s["knob"], s.get("value"), s.get("paper"))
                     for s in j.get("shortcuts", []) if isinstance(s, dict)])


@dataclass(frozen=True)
class AmplitudeResult:
    """f_c and the exponents at one amplitude; `reason` says why f_c is missing when it is."""
    amplitude: float  # m
    fc: Optional[Estimate]
    lambda_e_kin: Optional[Estimate]
    lambda_t_gran: Optional[Estimate]
    points: int
    reason: Optional[str] = None
    analysis: Dict[str, Any] = field(default_factory=dict, repr=False)


@dataclass(frozen=True)
class Scaling:
    """f_c against A0: the log-log slope (the paper: -1/2), A0 f_c² and Γ'_c as means."""
    slope: Optional[Estimate]
    a0_fc2: Optional[Estimate]  # m Hz²
    gamma_c: Optional[Estimate]

    @staticmethod
    def of(j: Any) -> Optional["Scaling"]:
        if not isinstance(j, dict):
            return None
        return Scaling(Estimate.of(j.get("slope")), Estimate.of(j.get("a0_fc2")),
                       Estimate.of(j.get("gamma_c")))


@dataclass(frozen=True)
class JobResult:
    """GET /v1/jobs/{id}/result, typed. `raw` keeps the whole reply."""
    job_id: int
    kind: str
    state: str
    amplitudes: List[AmplitudeResult]
    scaling: Optional[Scaling]
    cost: Cost
    converged: Optional[bool] = None
    raw: Dict[str, Any] = field(default_factory=dict, repr=False)

    @staticmethod
    def of(j: Dict[str, Any]) -> "JobResult":
        amps = []
        for a in j.get("amplitudes", []) or []:
            ex = a.get("exponents") or {}
            fc_analysis = (a.get("analysis") or {}).get("fc") or {}
            amps.append(AmplitudeResult(
                float(a.get("amplitude", math.nan)), Estimate.of(a.get("fc")),
                Estimate.of(ex.get("e_kin")), Estimate.of(ex.get("t_gran")),
                int(a.get("points", 0)), fc_analysis.get("reason"), a.get("analysis") or {}))
        search = j.get("search")
        return JobResult(int(j["job_id"]), str(j["kind"]), str(j.get("state", "")), amps,
                         Scaling.of(j.get("scaling")), Cost.of(j.get("cost")),
                         search.get("converged") if isinstance(search, dict) else None, j)

    def to_dataframe(self) -> pd.DataFrame:
        """One row per amplitude: A0 (m), f_c and λ(E_kin), λ(T_gran), each with its σ."""
        def v(e: Optional[Estimate]) -> float:
            return e.value if e else math.nan

        def s(e: Optional[Estimate]) -> float:
            return e.sigma if e else math.nan
        return pd.DataFrame(
            [{"amplitude": a.amplitude, "fc": v(a.fc), "fc_sigma": s(a.fc),
              "lambda_e_kin": v(a.lambda_e_kin), "lambda_e_kin_sigma": s(a.lambda_e_kin),
              "lambda_t_gran": v(a.lambda_t_gran), "lambda_t_gran_sigma": s(a.lambda_t_gran),
              "points": a.points} for a in self.amplitudes],
            columns=["amplitude", "fc", "fc_sigma", "lambda_e_kin", "lambda_e_kin_sigma",
                     "lambda_t_gran", "lambda_t_gran_sigma", "points"])
