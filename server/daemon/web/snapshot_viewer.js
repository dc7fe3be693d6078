// A run's particle frames drawn on a canvas: each grain a disc of its radius, coloured by its
// speed, with a slider and play. Frames are read as the API's LAMMPS dump text.
import { get, maxOf } from "./api.js";
import { formatNumber } from "./plot.js";

const MAX_FRAMES = 400;  // what one page loads; granlab frames and granlab movie take them all

export function parseDump(text) {
  const lines = text.split("\n");
  const at = (tag) => lines.findIndex((l) => l.startsWith("ITEM: " + tag));
  const step = Number(lines[at("TIMESTEP") + 1]);
  const n = Number(lines[at("NUMBER OF ATOMS") + 1]);
  const b = at("BOX BOUNDS");
  const [xlo, xhi] = lines[b + 1].split(/\s+/).map(Number);
  const a = at("ATOMS");
  const cols = lines[a].split(/\s+/).slice(2);
  const col = Object.fromEntries(cols.map((c, i) => [c, i]));
  const grains = [];
  for (let i = 0; i < n; i++) {
    const v = lines[a + 1 + i].trim().split(/\s+/).map(Number);
    grains.push({ x: v[col.x], y: v[col.y], r: v[col.radius],
                  speed: Math.hypot(v[col.vx], v[col.vy]) });
  }
  return { step, xlo, xhi, grains };
}

// Blue (still) to red (fastest of the loaded frames).
function colour(s) {
  const h = 240 * (1 - Math.min(1, Math.max(0, s)));
  return `hsl(${h}, 85%, 48%)`;
}

export async function snapshotViewer(parent, runId, signal) {
  const { frames } = await get(`/v1/runs/${runId}/frames`, "json", signal);
  if (!frames.length) {
    parent.innerHTML = `<p>This run stored no frames: give its scene
      <code>output.snapshots</code> (docs/scene.md) to see the layer.</p>`;
    return;
  }
  const shown = frames.slice(0, MAX_FRAMES);
  parent.innerHTML = `<canvas id="layer" width="960" height="300"></canvas>
    <div class="viewer-controls"><button id="play">play</button>
    <input id="frame" type="range" min="0" max="${shown.length - 1}" value="0">
    <span id="frame-caption">loading frames…</span></div>`;
  const canvas = parent.querySelector("#layer"), ctx = canvas.getContext("2d");
  const slider = parent.querySelector("#frame"), caption = parent.querySelector("#frame-caption");
  const loaded = [];
  for (const f of shown) {
    loaded.push(parseDump(await get(`/v1/runs/${runId}/frames/${f.k}?format=dump`, "text", signal)));
    caption.textContent = `loading frames: ${loaded.length} of ${shown.length}`;
  }
  const vmax = maxOf(loaded.map((d) => maxOf(d.grains.map((g) => g.speed))), 1e-12);
  const ymax = maxOf(loaded.map((d) => maxOf(d.grains.map((g) => g.y + g.r))), 1e-6);
  // As wide as the page allows, as high as the highest grain of any frame needs.
  const width = loaded[0].xhi - loaded[0].xlo;
  canvas.height = Math.min(420, Math.max(120, 20 + 1.05 * ymax * canvas.width / width));
  const of = frames.length > shown.length ? ` (the first ${shown.length} of ${frames.length})` : "";
  const draw = (k) => {
    const d = loaded[k], f = frames[k];
    const scale = Math.min(canvas.width / (d.xhi - d.xlo), (canvas.height - 20) / (1.05 * ymax));
    ctx.clearRect(0, 0, canvas.width, canvas.height);
    const y0 = canvas.height - 10;
    ctx.fillStyle = "#555";
    ctx.fillRect(0, y0, (d.xhi - d.xlo) * scale, 3);
    for (const g of d.grains) {
      ctx.beginPath();
      ctx.arc((g.x - d.xlo) * scale, y0 - g.y * scale, Math.max(0.5, g.r * scale), 0, 2 * Math.PI);
      ctx.fillStyle = colour(g.speed / vmax);
      ctx.fill();
    }
    caption.textContent = `frame ${k + 1}/${loaded.length}${of} · t = ${f.time.toFixed(4)} s · cycle ` +
      `${f.cycle}, phase ${f.phase.toFixed(2)} · colour: speed, blue 0 to red ${formatNumber(vmax)} m/s`;
  };
  slider.oninput = () => draw(Number(slider.value));
  let timer = null;
  const stop = () => { clearInterval(timer); timer = null; };
  signal.addEventListener("abort", stop);
  parent.querySelector("#play").onclick = (e) => {
    if (timer) { stop(); e.target.textContent = "play"; return; }
    e.target.textContent = "pause";
    timer = setInterval(() => {
      slider.value = (Number(slider.value) + 1) % loaded.length;
      draw(Number(slider.value));
    }, 80);
  };
  draw(0);
}
