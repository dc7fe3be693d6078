// Small SVG charts drawn here rather than by a library: the page must work on an offline lab
// server, and points with error bars, a fitted line and a marked f_c are all it needs.
import { maxOf, minOf } from "./api.js";

const NS = "http://www.w3.org/2000/svg";
const MARGIN = { left: 70, right: 16, top: 28, bottom: 44 };

function el(name, attrs, parent, text) {
  const e = document.createElementNS(NS, name);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  if (text !== undefined) e.textContent = text;
  if (parent) parent.appendChild(e);
  return e;
}

export function formatNumber(v) {
  if (v === 0) return "0";
  const a = Math.abs(v);
  return a >= 1e-3 && a < 1e4 ? String(Number(v.toPrecision(3))) : v.toExponential(1);
}

function niceTicks(lo, hi, count) {
  const raw = (hi - lo) / count;
  const mag = Math.pow(10, Math.floor(Math.log10(raw)));
  const step = [1, 2, 5, 10].map((m) => m * mag).find((s) => s >= raw) || raw;
  const ticks = [];
  for (let t = Math.ceil(lo / step) * step; t <= hi + step * 1e-9; t += step) ticks.push(t);
  return ticks;
}

function logTicks(lo, hi) {
  const ticks = [];
  for (let e = Math.floor(Math.log10(lo)); e <= Math.ceil(Math.log10(hi)); e++)
    for (const m of hi / lo < 1000 ? [1, 2, 5] : [1]) {
      const t = m * Math.pow(10, e);
      if (t >= lo && t <= hi) ticks.push(t);
    }
  return ticks;
}

// One axis: data range (padded) to pixels; log axes keep positive values only.
function scale(values, log, from, to) {
  let v = values.filter((x) => Number.isFinite(x) && (!log || x > 0));
  if (v.length === 0) v = log ? [1, 10] : [0, 1];
  let lo = minOf(v), hi = maxOf(v);
  if (log) { lo = Math.log10(lo); hi = Math.log10(hi); }
  if (hi === lo) { lo -= 0.5; hi += 0.5; }
  const pad = 0.06 * (hi - lo);
  lo -= pad; hi += pad;
  const f = (x) => from + ((log ? Math.log10(x) : x) - lo) / (hi - lo) * (to - from);
  f.ticks = log ? logTicks(10 ** lo, 10 ** hi) : niceTicks(lo, hi, 5);
  f.lo = log ? 10 ** lo : lo;
  f.hi = log ? 10 ** hi : hi;
  return f;
}

// spec: {title, xlabel, ylabel, logx, logy, width, height, className,
//   series: [{label, color, points: [{x, y, sy}]} | {label, color, fn: x => y, from, to}],
//   vlines: [{x, label, color}]}
export function plot(parent, spec) {
  const W = spec.width || 460, H = spec.height || 300;
  const svg = el("svg", { viewBox: `0 0 ${W} ${H}`, width: W, height: H,
                          class: "plot " + (spec.className || "") }, parent);
  const pts = spec.series.filter((s) => s.points).flatMap((s) => s.points);
  const xs = pts.map((p) => p.x).concat((spec.vlines || []).map((v) => v.x));
  const ys = pts.flatMap((p) => [p.y - (p.sy || 0), p.y + (p.sy || 0)])
    .filter((y) => !spec.logy || y > 0);
  const X = scale(xs, spec.logx, MARGIN.left, W - MARGIN.right);
  const Y = scale(ys.length ? ys : pts.map((p) => p.y), spec.logy, H - MARGIN.bottom, MARGIN.top);
  const frame = el("g", { class: "axes" }, svg);
  el("rect", { x: MARGIN.left, y: MARGIN.top, width: W - MARGIN.left - MARGIN.right,
               height: H - MARGIN.top - MARGIN.bottom, fill: "none", stroke: "#888" }, frame);
  for (const t of X.ticks) {
    el("line", { x1: X(t), x2: X(t), y1: H - MARGIN.bottom, y2: H - MARGIN.bottom + 4,
                 stroke: "#888" }, frame);
    el("text", { x: X(t), y: H - MARGIN.bottom + 16, "text-anchor": "middle" }, frame,
       formatNumber(t));
  }
  for (const t of Y.ticks) {
    el("line", { x1: MARGIN.left - 4, x2: MARGIN.left, y1: Y(t), y2: Y(t), stroke: "#888" }, frame);
    el("text", { x: MARGIN.left - 6, y: Y(t) + 4, "text-anchor": "end" }, frame, formatNumber(t));
  }
  el("text", { x: (MARGIN.left + W - MARGIN.right) / 2, y: H - 8, "text-anchor": "middle" },
     frame, spec.xlabel || "");
  el("text", { x: 14, y: (MARGIN.top + H - MARGIN.bottom) / 2, "text-anchor": "middle",
               transform: `rotate(-90 14 ${(MARGIN.top + H - MARGIN.bottom) / 2})` },
     frame, spec.ylabel || "");
  if (spec.title) el("text", { x: MARGIN.left, y: 18, class: "title" }, frame, spec.title);
  const clip = "clip" + Math.random().toString(36).slice(2);
  el("rect", { x: MARGIN.left, y: MARGIN.top, width: W - MARGIN.left - MARGIN.right,
               height: H - MARGIN.top - MARGIN.bottom },
     el("clipPath", { id: clip }, el("defs", {}, svg)));
  const body = el("g", { "clip-path": `url(#${clip})` }, svg);
  for (const v of spec.vlines || []) {
    el("line", { x1: X(v.x), x2: X(v.x), y1: MARGIN.top, y2: H - MARGIN.bottom,
                 stroke: v.color || "red", "stroke-dasharray": "5 4", class: "vline" }, body);
    el("text", { x: X(v.x) + 4, y: H - MARGIN.bottom - 6, fill: v.color || "red" }, body,
       v.label || "");
  }
  let legendY = MARGIN.top + 14;
  for (const s of spec.series) {
    const color = s.color || "#1f6fb4";
    if (s.fn) {
      const lo = s.from ?? X.lo, hi = s.to ?? X.hi, d = [];
      for (let i = 0; i <= 100; i++) {
        const x = spec.logx ? lo * (hi / lo) ** (i / 100) : lo + (hi - lo) * i / 100;
        const y = s.fn(x);
        if (Number.isFinite(y) && (!spec.logy || y > 0)) d.push(`${X(x)},${Y(y)}`);
      }
      if (d.length > 1)
        el("polyline", { points: d.join(" "), fill: "none", stroke: color, "stroke-width": 2,
                         class: "fit" }, body);
    } else {
      const g = el("g", { class: "points", fill: color, stroke: color }, body);
      for (const p of s.points) {
        if (spec.logy && !(p.y > 0)) continue;
        if (p.sy) {
          const lo = spec.logy ? Math.max(p.y - p.sy, p.y / 100) : p.y - p.sy;
          el("line", { x1: X(p.x), x2: X(p.x), y1: Y(lo), y2: Y(p.y + p.sy) }, g);
        }
        if (s.radius !== 0) el("circle", { cx: X(p.x), cy: Y(p.y), r: s.radius || 3.5 }, g);
      }
      if (s.line && s.points.length > 1)
        el("polyline", { points: s.points.map((p) => `${X(p.x)},${Y(p.y)}`).join(" "),
                         fill: "none", "stroke-width": 1.2 }, g);
    }
    if (s.label) {
      el("text", { x: MARGIN.left + 6, y: legendY, fill: color, class: "legend" }, svg, s.label);
      legendY += 15;
    }
  }
  return svg;
}
