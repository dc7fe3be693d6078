// A sweep's or f_c search's figures from its result and runs: T_gran and E_kin against f with
// f_c and the T_gran line, the log–log exponent fits, f_c against A0 when there are several.
import { maxOf } from "./api.js";
import { plot, formatNumber } from "./plot.js";

const COLORS = ["#1f6fb4", "#d2691e", "#2e8b57", "#8b3a9e", "#b8860b", "#c0392b"];

function sigma(q) { return q && q.sigma !== null && q.sigma !== undefined ? q.sigma : 0; }

function pointsOf(runs, a0, key) {
  return runs.filter((r) => r.state === "succeeded" && r.amplitude === a0 && r[key])
    .map((r) => ({ x: r.frequency, y: r[key].value, sy: sigma(r[key]) }))
    .sort((p, q) => p.x - q.x);
}

function cm(a0) { return `${(a0 * 100).toPrecision(3)} cm`; }

export function jobFigures(parent, result, runs) {
  const amps = result.amplitudes || [];
  const tgran = [], ekin = [], vlines = [];
  amps.forEach((a, i) => {
    const color = COLORS[i % COLORS.length];
    tgran.push({ label: `T_gran, A0 = ${cm(a.amplitude)}`, color,
                 points: pointsOf(runs, a.amplitude, "t_gran") });
    ekin.push({ label: `E_kin, A0 = ${cm(a.amplitude)}`, color,
                points: pointsOf(runs, a.amplitude, "e_kin") });
    const fc = a.analysis && a.analysis.fc;
    if (fc && fc.determinable) {
      const b = fc.line.slope.value, c = fc.line.intercept.value, f0 = fc.fc.value;
      const fmax = maxOf(tgran[tgran.length - 1].points.map((p) => p.x), f0);
      tgran.push({ color, fn: (x) => c + b * x, from: f0, to: fmax });
      vlines.push({ x: f0, color: "#c0392b",
                    label: `f_c = ${f0.toFixed(3)} ± ${formatNumber(fc.fc.sigma_total ?? fc.fc.sigma)} Hz` });
    }
  });
  plot(parent, { title: "granular temperature", xlabel: "f (Hz)", ylabel: "T_gran (J)",
                 series: tgran, vlines, className: "plot-fc" });
  plot(parent, { title: "kinetic energy", xlabel: "f (Hz)", ylabel: "E_kin (J)",
                 series: ekin, vlines, className: "plot-ekin" });
  for (const [key, name] of [["exponent_e_kin", "E_kin"], ["exponent_t_gran", "T_gran"]]) {
    const series = [];
    amps.forEach((a, i) => {
      const e = a.analysis && a.analysis[key];
      if (!e || !e.determinable) return;
      const color = COLORS[i % COLORS.length];
      const lam = e.exponent.value, amp = e.amplitude.value;
      series.push({ color, label: `A0 = ${cm(a.amplitude)}: λ = ${lam.toFixed(3)} ± ${formatNumber(e.exponent.sigma)}`,
                    points: e.used.map((u) => ({ x: u.epsilon, y: u.value })) });
      series.push({ color, fn: (x) => amp * Math.pow(x, lam) });
    });
    if (series.length)
      plot(parent, { title: `${name} ∝ ε^λ`, xlabel: "ε = (f − f_c)/f_c", ylabel: `${name} (J)`,
                     logx: true, logy: true, series, className: "plot-exponent" });
  }
  const withFc = amps.filter((a) => a.fc);
  if (withFc.length >= 2)
    plot(parent, { title: "f_c against the amplitude", xlabel: "A0 (m)", ylabel: "f_c (Hz)",
                   logx: true, logy: true, className: "plot-scaling",
                   series: [{ label: "f_c", points: withFc.map((a) => ({ x: a.amplitude, y: a.fc.value,
                                                                       sy: sigma(a.fc) })) }] });
}
