// wobble explore: the page. Everything it shows comes from the JSON API of this server
// (docs/explore.md); plots are uPlot (vendored, MIT), the heatmap is a canvas drawn under
// uPlot's axes, the animation a plain canvas.
"use strict";

const $ = (s) => document.querySelector(s);
const el = (tag, attrs = {}, ...kids) => {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === "class") e.className = v;
    else if (k === "text") e.textContent = v;
    else if (k === "style") for (const [p, x] of Object.entries(v)) e.style.setProperty(p, x); // CSSOM: allowed by the CSP
    else e.setAttribute(k, v);
  }
  for (const k of kids) e.append(k);
  return e;
};

// ---------- state ----------
const S = {
  meta: null,
  caseName: "",
  model: "delayed-pd",
  params: {},          // every numeric key → value (the case's or the defaults, overridden)
  x: "P:0:90:200",
  y: "D:-10:35:200",
  tEnd: 20,
  simulated: false,    // whether a simulation is shown (it follows the parameters then)
  chart: null,         // last chart response
  stability: null,
  sim: null,
};
// counters the end-to-end test reads
window.__explore = {
  requests: { chart: 0, stability: 0, simulate: 0 }, applied: { chart: 0, stability: 0, simulate: 0 }, errors: 0,
  state: S,
  // the chart's axis titles and series as uPlot draws them (on its canvas)
  chartAxes: () => (chartPlot ? chartPlot.axes.map((a) => a.label) : null),
  chartSeries: () => (chartPlot ? chartPlot.series.slice(1).map((x) => ({ label: x.label, stroke: typeof x.stroke === "function" ? x.stroke(chartPlot, 1) : x.stroke, width: x.width })) : null),
  busy: () => scheduled || [chartCh, stabCh, simCh].some((c) => c.busy),
  // the stable cell nearest the centroid of the stable cells, in values and page pixels
  stableCentre: () => {
    const c = S.chart; if (!c || !chartPlot) return null;
    const nx = c.x.points, ax = (a, i) => a.min + ((a.max - a.min) * i) / Math.max(1, a.points - 1);
    let sx = 0, sy = 0, n = 0;
    c.verdict.forEach((v, k) => { if (v === 0) { sx += k % nx; sy += Math.floor(k / nx); n++; } });
    if (!n) return null;
    let best = -1, bd = Infinity;
    c.verdict.forEach((v, k) => { if (v !== 0) return; const d = (k % nx - sx / n) ** 2 + (Math.floor(k / nx) - sy / n) ** 2; if (d < bd) { bd = d; best = k; } });
    const x = ax(c.x, best % nx), y = ax(c.y, Math.floor(best / nx));
    const r = chartPlot.over.getBoundingClientRect();
    return { value: [x, y], client: [r.left + chartPlot.valToPos(x, "x"), r.top + chartPlot.valToPos(y, "y")] };
  },
};

function baseParams() {
  const c = S.meta.cases.find((c) => c.name === S.caseName);
  return Object.assign({}, c ? c.params : S.meta.defaults);
}

function fmt(x, d = 6) {
  if (x === null || x === undefined || Number.isNaN(x)) return "—";
  if (x === 0) return "0";
  const a = Math.abs(x);
  if (a >= 1e5 || a < 1e-3) return x.toExponential(3);
  return Number(x.toPrecision(d)).toString();
}

// The query of the current parameters: the case, the model and every parameter that
// differs from the case's (or default) value.
function paramQuery(except = []) {
  const q = new URLSearchParams();
  if (S.caseName) q.set("case", S.caseName);
  q.set("model", S.model);
  const base = baseParams();
  for (const p of S.meta.params) {
    if (except.includes(p.key)) continue;
    const v = S.params[p.key];
    if (v !== base[p.key]) q.set(p.key, String(v));
  }
  if (S.params.spring !== base.spring) q.set("spring", S.params.spring);
  for (const k of ["kernel", "saturation"]) if (S.params[k] !== base[k]) q.set(k, S.params[k]);
  return q;
}

// ---------- coalescing request channels ----------
// At most one request per channel in flight; while it runs only the newest request waits
// (older waiting ones are dropped), so a dragged slider never builds a queue of stale
// requests, neither here nor on the server. Responses arrive in the order sent, so each
// one applied is newer than what is shown. `cancel()` aborts the one in flight.
class Channel {
  constructor(name, apply) { this.name = name; this.apply = apply; this.busy = false; this.next = null; this.ctrl = null; this.shown = null; }
  request(url, ctx) {
    if (!this.busy && url === this.shown) return; // already on screen
    this.next = url; this.nextCtx = ctx;
    if (!this.busy) this.pump();
  }
  cancel() { this.next = null; if (this.ctrl) this.ctrl.abort(); }
  async pump() {
    this.busy = true;
    while (this.next) {
      const url = this.next, ctx = this.nextCtx; this.next = null;
      if (url === this.shown) continue;
      this.ctrl = new AbortController();
      window.__explore.requests[this.name]++;
      let ok = false, body = null, status = 0;
      try {
        const r = await fetch(url, { signal: this.ctrl.signal });
        status = r.status;
        body = await r.json();
        ok = r.ok;
      } catch (e) {
        if (e.name === "AbortError") continue;
        body = { error: String(e) };
      }
      if (ok) { this.shown = url; window.__explore.applied[this.name]++; this.apply(body, ctx); clearError(this.name); }
      else { this.shown = null; window.__explore.errors++; showError(this.name, body && body.error ? body.error : `HTTP ${status}`); }
    }
    this.busy = false; this.ctrl = null;
  }
}

const errors = {};
function showError(channel, msg) { errors[channel] = msg; renderErrors(); }
function clearError(channel) { delete errors[channel]; renderErrors(); }
function renderErrors() {
  const box = $("#error");
  // the same message from several endpoints is shown once
  const msgs = [...new Set(Object.values(errors))];
  box.hidden = msgs.length === 0;
  box.textContent = msgs.join(" · ");
  // what is on screen belongs to the last valid parameters: fade it, mark the field named
  document.body.classList.toggle("stale", msgs.length > 0);
  for (const { row } of Object.values(inputs)) row.classList.remove("invalid");
  for (const m of msgs) {
    const key = m.split(" = ")[0].trim();
    const hit = inputs[key] || inputs["initial." + key];
    if (hit) hit.row.classList.add("invalid");
  }
}

const chartCh = new Channel("chart", (b, params) => { S.chart = b; S.chartParams = params; drawChart(); });
const stabCh = new Channel("stability", (b) => { S.stability = b; renderStability(); });
const simCh = new Channel("simulate", (b) => { S.sim = b; renderSim(); });

// ---------- updates, batched per animation frame ----------
let scheduled = false;
function schedule() {
  if (scheduled) return;
  scheduled = true;
  requestAnimationFrame(() => { scheduled = false; update(); });
}

function axisKeys() { return [S.x.split(":")[0], S.y.split(":")[0]]; }

function update() {
  const q = paramQuery();
  writeUrl();
  stabCh.request("/api/stability?" + q);
  // the chart does not depend on the values of its own two axes
  const cq = paramQuery(axisKeys());
  cq.set("x", S.x); cq.set("y", S.y);
  chartCh.request("/api/chart?" + cq, Object.assign({}, S.params));
  if (S.chart) drawChart(); // move the marker at once
  if (S.simulated) {
    const sq = paramQuery(); sq.set("t_end", String(S.tEnd));
    simCh.request("/api/simulate?" + sq);
  }
  $("#dl-toml").href = "/api/params.toml?" + q;
}

function writeUrl() {
  const q = paramQuery();
  q.set("x", S.x); q.set("y", S.y);
  if (S.simulated) { q.set("sim", "1"); q.set("t_end", String(S.tEnd)); }
  history.replaceState(null, "", "?" + q);
}

function readUrl() {
  const q = new URLSearchParams(location.search);
  S.caseName = q.get("case") || "";
  if (!S.meta.cases.some((c) => c.name === S.caseName)) S.caseName = "";
  const c = S.meta.cases.find((c) => c.name === S.caseName);
  S.model = q.get("model") || (c ? c.model : "delayed-pd");
  S.params = baseParams();
  for (const p of S.meta.params) {
    if (q.has(p.key)) { const v = Number(q.get(p.key)); if (Number.isFinite(v)) S.params[p.key] = v; }
  }
  if (q.get("spring") === "linear" || q.get("spring") === "sinh") S.params.spring = q.get("spring");
  for (const k of ["kernel", "saturation"]) if (S.meta.controller[k].includes(q.get(k))) S.params[k] = q.get(k);
  if (q.get("x")) S.x = q.get("x");
  if (q.get("y")) S.y = q.get("y");
  if (q.get("t_end")) S.tEnd = Number(q.get("t_end")) || 20;
  S.simulated = q.get("sim") === "1";
}

// ---------- controls ----------
const inputs = {};
function buildControls() {
  const box = $("#params");
  for (const p of S.meta.params) {
    const range = el("input", { type: "range", min: p.min, max: p.max, step: p.step, "aria-label": p.key, "data-key": p.key });
    const num = el("input", { type: "number", step: "any", "aria-label": p.key + " value", "data-key": p.key });
    const label = el("label", { title: `${p.meaning}; allowed: ${p.allowed}` }, p.symbol + " ", el("span", { class: "unit", text: `[${p.unit}]` }));
    const row = el("div", { class: "param", id: "param-" + p.key.replace(".", "-") }, label, range, num);
    box.append(row);
    inputs[p.key] = { range, num, row };
    range.addEventListener("input", () => { setParam(p.key, Number(range.value)); num.value = range.value; row.classList.remove("unset"); });
    num.addEventListener("input", () => { const v = Number(num.value); if (num.value !== "" && Number.isFinite(v)) { setParam(p.key, v); range.value = v; row.classList.remove("unset"); } });
  }
  const spring = el("select", { id: "spring", "aria-label": "spring law" }, el("option", { value: "sinh", text: "s_t sinh β (2.1.30)" }), el("option", { value: "linear", text: "s_t β (linear)" }));
  spring.addEventListener("change", () => { S.params.spring = spring.value; schedule(); });
  box.append(el("div", { class: "param" }, el("label", { text: "spring" }), spring));
  // the controller picker: the kernel and the saturation, the library's choices (/api/meta)
  for (const [k, label] of [["kernel", "kernel"], ["saturation", "saturation"]]) {
    const sel = el("select", { id: k, "aria-label": label });
    for (const name of S.meta.controller[k]) sel.append(el("option", { value: name, text: name }));
    sel.addEventListener("change", () => { S.params[k] = sel.value; schedule(); });
    box.append(el("div", { class: "param" }, el("label", { text: label }), sel));
  }
  const cs = $("#case");
  for (const c of S.meta.cases) cs.append(el("option", { value: c.name, text: `${c.name} — ${c.caption}`.slice(0, 70) }));
  cs.addEventListener("change", () => {
    S.caseName = cs.value;
    const c = S.meta.cases.find((c) => c.name === S.caseName);
    S.params = baseParams();
    if (c) S.model = c.model;
    syncControls(); schedule();
  });
  const ms = $("#model");
  for (const m of S.meta.models) ms.append(el("option", { value: m, text: m }));
  ms.addEventListener("change", () => {
    S.model = ms.value;
    // the gains do nothing without a skater: show the V–s_t plane of Fig. 2.4 instead
    const [xk, yk] = axisKeys();
    if (!S.model.includes("pd") && ["P", "D"].includes(xk) && ["P", "D"].includes(yk)) {
      S.x = "V:0:5:200"; S.y = "s_t:0:800:200"; syncControls();
    }
    schedule();
  });
  for (const ax of document.querySelectorAll(".axis")) {
    const key = ax.querySelector(".key");
    for (const p of S.meta.params) key.append(el("option", { value: p.key, text: p.symbol }));
    const onAxis = () => {
      const spec = [key.value, ax.querySelector(".min").value, ax.querySelector(".max").value, ax.querySelector(".points").value].join(":");
      if (ax.dataset.axis === "x") S.x = spec; else S.y = spec;
      schedule();
    };
    key.addEventListener("change", () => {
      const p = S.meta.params.find((p) => p.key === key.value);
      ax.querySelector(".min").value = p.min; ax.querySelector(".max").value = p.max;
      onAxis();
    });
    for (const i of ax.querySelectorAll("input")) i.addEventListener("change", onAxis);
  }
  $("#pd-chart").addEventListener("click", pdAroundSn);
  $("#delay-plane").addEventListener("click", delayPlane);
  $("#simulate").addEventListener("click", () => { S.simulated = true; schedule(); });
  $("#t_end").addEventListener("change", () => { const v = Number($("#t_end").value); if (v > 0) { S.tEnd = v; if (S.simulated) schedule(); } });
  $("#copy-link").addEventListener("click", () => { writeUrl(); navigator.clipboard && navigator.clipboard.writeText(location.href).catch(() => {}); $("#copy-link").textContent = "link copied"; setTimeout(() => ($("#copy-link").textContent = "link"), 1500); });
  $("#dl-chart").addEventListener("click", () => { if (S.chart) download(new Blob([JSON.stringify(S.chart)], { type: "application/json" }), "wobble-chart.json"); });
  $("#dl-figure").addEventListener("click", () => { if (chartPlot) chartPlot.ctx.canvas.toBlob((b) => download(b, "wobble-chart.png")); });
  $("#play").addEventListener("click", togglePlay);
  $("#anim-t").addEventListener("input", () => { stopPlay(); animT = (Number($("#anim-t").value) / 1000) * simEnd(); drawViews(); });
}

function download(blob, name) {
  const a = el("a", { href: URL.createObjectURL(blob), download: name });
  document.body.append(a); a.click(); a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}

function setParam(key, v) { S.params[key] = v; schedule(); }

// What an unset key means, in the number field's placeholder.
const UNSET_WORDS = { M_max: "no limit", phi_0: "no zone", kernel_order: "unset", window: "unset" };

function syncControls() {
  for (const p of S.meta.params) {
    const v = S.params[p.key];
    // a key without a value (no torque limit, no dead zone, no kernel order or window) is
    // not sent until moved: the number field says so and the slider is dimmed
    const unset = v === null || v === undefined;
    const { range, num, row } = inputs[p.key];
    num.value = unset ? "" : v;
    num.placeholder = unset ? (UNSET_WORDS[p.key] || "none") : "";
    if (!unset) range.value = v;
    row.classList.toggle("unset", unset);
  }
  $("#spring").value = S.params.spring;
  $("#kernel").value = S.params.kernel; $("#saturation").value = S.params.saturation;
  $("#case").value = S.caseName;
  $("#model").value = S.model;
  for (const ax of document.querySelectorAll(".axis")) {
    const [k, lo, hi, n] = (ax.dataset.axis === "x" ? S.x : S.y).split(":");
    ax.querySelector(".key").value = k; ax.querySelector(".min").value = lo;
    ax.querySelector(".max").value = hi; ax.querySelector(".points").value = n;
  }
  $("#t_end").value = S.tEnd;
}

// The delayed skater's P–D plane around the saddle-node line P_SN (3.4.11) of the
// stability report: P from 0 to 2 P_SN, D from −P_SN/4 to 3 P_SN/4 (in N m s, the
// stable domain of Figs 3.10–3.11 starts at P_SN and lies in this box for 1 ≤ V ≤ 4 m/s).
function pdAroundSn() {
  S.model = "delayed-pd";
  const c = S.stability && S.stability.critical;
  const psn = c && c.P_sn > 0 ? c.P_sn : 45;
  S.x = `P:0:${fmt(2 * psn, 4)}:200`;
  S.y = `D:${fmt(-0.25 * psn, 3)}:${fmt(0.75 * psn, 3)}:200`;
  syncControls(); schedule();
}

// The (τ_P, τ_D) delay plane of the separate reflex delays (docs/controllers.md): both
// axes from 0 to twice the present τ, the one-delay skater on its diagonal.
function delayPlane() {
  S.model = "delayed-pd";
  const top = fmt(Math.max(2 * (S.params.tau || 0.3), 0.1), 3);
  S.x = `tau_P:0:${top}:150`;
  S.y = `tau_D:0:${top}:150`;
  syncControls(); schedule();
}

// ---------- the chart ----------
const COLORS = {
  stable0: [199, 233, 192], marginal: [161, 217, 155], u1: [253, 208, 162], u2: [253, 141, 60], u3: [217, 72, 1],
  essential: [188, 189, 220], undecided: [189, 189, 189],
};
const OVERLAY_COLORS = { sn: "#000", neutral: "#777", hopf: ["#0b3d91", "#6a1b9a", "#00695c", "#ad1457"], s_t_c: "#000", crossing: "#000", crossing_tick: "#000" };
// line widths [px] by overlay kind (the CLI figure's for the delay plane's curves and ticks)
const OVERLAY_WIDTHS = { neutral: 1, crossing: 2.5, crossing_tick: 1.5 };

function cellColor(code, n) {
  if (code === 0) return COLORS.stable0;
  if (code === 1) return COLORS.marginal;
  if (code === 4) return COLORS.essential;
  if (code === 5) return COLORS.undecided;
  if (n === null) return COLORS.u3;
  return n <= 1 ? COLORS.u1 : n === 2 ? COLORS.u2 : COLORS.u3;
}

let heat = null; // offscreen canvas of the cells
function buildHeat(c) {
  const nx = c.x.points, ny = c.y.points;
  const cv = document.createElement("canvas"); cv.width = nx; cv.height = ny;
  const ctx = cv.getContext("2d");
  const img = ctx.createImageData(nx, ny);
  for (let j = 0; j < ny; j++) for (let i = 0; i < nx; i++) {
    const k = j * nx + i;
    const col = cellColor(c.verdict[k], c.unstable[k]);
    const o = ((ny - 1 - j) * nx + i) * 4;
    img.data[o] = col[0]; img.data[o + 1] = col[1]; img.data[o + 2] = col[2]; img.data[o + 3] = 255;
  }
  ctx.putImageData(img, 0, 0);
  return cv;
}

let chartPlot = null;
function chartSize() { const w = $("#chart").clientWidth || 640; return { width: Math.max(260, w), height: Math.max(240, Math.round(w * 0.62)) }; }

// a parameter as the library's metadata writes it on an axis: `τ_P (s)` (/api/meta's label)
function labelOf(key) { const p = S.meta.params.find((p) => p.key === key); return p ? p.label : key; }
function symbolOnly(key) { const p = S.meta.params.find((p) => p.key === key); return p ? p.symbol : key; }

function drawChart() {
  const c = S.chart;
  if (!c) return;
  const keyChanged = !chartPlot || chartPlot.__sig !== `${c.x.key}|${c.y.key}|${c.x.min}|${c.x.max}|${c.y.min}|${c.y.max}|${chartData(c).length}|${c.model}`;
  if (chartPlot && chartPlot.__data !== c) { heat = buildHeat(c); }
  if (!chartPlot || keyChanged) {
    heat = buildHeat(c);
    if (chartPlot) chartPlot.destroy();
    const dx = (c.x.max - c.x.min) / Math.max(1, c.x.points - 1), dy = (c.y.max - c.y.min) / Math.max(1, c.y.points - 1);
    const series = [{}];
    const hopfSeen = {};
    // one series per unbroken piece of an overlay: uPlot's facet mode draws across a null
    // (the delay plane's ticks were joined into a saw)
    for (const o of c.overlays) for (const _ of pieces(o)) {
      let stroke = OVERLAY_COLORS[o.kind];
      if (o.kind === "hopf") { const k = Number(o.label.split("k = ")[1]) || 0; stroke = OVERLAY_COLORS.hopf[k % 4]; hopfSeen[k] = true; }
      series.push({ label: o.label, stroke, width: OVERLAY_WIDTHS[o.kind] || 2, dash: o.kind === "neutral" ? [4, 4] : undefined, paths: uPlot.paths.linear(), points: { show: false }, facets: [{ scale: "x", auto: false }, { scale: "y", auto: false }] });
    }
    // uPlot's facet mode needs one data series: a chart without overlays (the delay plane,
    // any plane the library draws no curve on) gets an empty, hidden one
    if (series.length === 1) series.push({ show: false, paths: uPlot.paths.linear(), points: { show: false }, facets: [{ scale: "x", auto: false }, { scale: "y", auto: false }] });
    const opts = Object.assign(chartSize(), {
      mode: 2,
      legend: { show: false },
      cursor: { drag: { x: false, y: false, setScale: false }, points: { show: false } },
      scales: { x: { time: false, auto: false, range: [c.x.min - dx / 2, c.x.max + dx / 2] }, y: { auto: false, range: [c.y.min - dy / 2, c.y.max + dy / 2] } },
      axes: [{ label: labelOf(c.x.key), grid: { stroke: "rgba(0,0,0,0.08)" } }, { label: labelOf(c.y.key), grid: { stroke: "rgba(0,0,0,0.08)" } }],
      series,
      hooks: {
        drawClear: [(u) => {
          if (!heat) return;
          const cc = u.__chart;
          const ddx = (cc.x.max - cc.x.min) / Math.max(1, cc.x.points - 1), ddy = (cc.y.max - cc.y.min) / Math.max(1, cc.y.points - 1);
          const l = u.valToPos(cc.x.min - ddx / 2, "x", true), r = u.valToPos(cc.x.max + ddx / 2, "x", true);
          const t = u.valToPos(cc.y.max + ddy / 2, "y", true), b = u.valToPos(cc.y.min - ddy / 2, "y", true);
          const ctx = u.ctx; ctx.save(); ctx.imageSmoothingEnabled = false;
          ctx.beginPath(); ctx.rect(u.bbox.left, u.bbox.top, u.bbox.width, u.bbox.height); ctx.clip();
          ctx.drawImage(heat, l, t, r - l, b - t); ctx.restore();
        }],
        draw: [(u) => {
          // the current point of the two axes' parameters
          const cc = u.__chart, x = S.params[cc.x.key], y = S.params[cc.y.key];
          dot(u, x, y, 7, "#ffeb3b", "#111");
        }],
      },
    });
    chartPlot = new uPlot(opts, chartData(c), $("#chart"));
    chartPlot.__sig = `${c.x.key}|${c.y.key}|${c.x.min}|${c.x.max}|${c.y.min}|${c.y.max}|${chartData(c).length}|${c.model}`;
    chartPlot.over.addEventListener("click", onChartClick);
    renderChartLegend(c);
  } else {
    chartPlot.setData(chartData(c), false);
  }
  chartPlot.__chart = c; chartPlot.__data = c;
  chartPlot.redraw(false, false);
  const counts = Object.entries(c.counts).filter(([, n]) => n > 0).map(([k, n]) => `${k} ${n}`).join(", ");
  $("#chart-title").textContent = `${c.model}: stability in the ${symbolOnly(c.x.key)}–${symbolOnly(c.y.key)} plane (${c.x.points} × ${c.y.points})`;
  $("#chart-status").textContent = (c.notes && c.notes.length) ? `${counts} — ${c.notes.join("; ")}` : counts;
  document.body.dataset.chartVersion = String(window.__explore.applied.chart);
}

// the pieces of an overlay between its nulls, each [xs, ys]
function pieces(o) {
  const out = [];
  let xs = [], ys = [];
  for (const p of o.points) {
    if (p) { xs.push(p[0]); ys.push(p[1]); continue; }
    if (xs.length) out.push([xs, ys]);
    xs = []; ys = [];
  }
  if (xs.length) out.push([xs, ys]);
  return out;
}

function chartData(c) {
  const data = [null];
  for (const o of c.overlays) for (const piece of pieces(o)) data.push(piece);
  if (data.length === 1) data.push([[], []]);
  return data;
}

// a marker at (x, y) in plot values, drawn on uPlot's canvas, clipped to the plot area
function dot(u, x, y, r, fill, stroke) {
  if (!Number.isFinite(x) || !Number.isFinite(y)) return;
  const px = u.valToPos(x, "x", true), py = u.valToPos(y, "y", true), d = devicePixelRatio || 1;
  const b = u.bbox;
  if (px < b.left - 1 || px > b.left + b.width + 1 || py < b.top - 1 || py > b.top + b.height + 1) return;
  const ctx = u.ctx; ctx.save();
  ctx.beginPath(); ctx.arc(px, py, r * d, 0, 2 * Math.PI);
  ctx.fillStyle = fill; ctx.fill(); ctx.lineWidth = 1.5 * d; ctx.strokeStyle = stroke; ctx.stroke();
  ctx.restore();
}

function renderChartLegend(c) {
  const box = $("#chart-legend"); box.textContent = "";
  const sw = (rgb, text) => el("span", {}, el("span", { class: "sw", style: { background: `rgb(${rgb.join(",")})` } }), text);
  box.append(sw(COLORS.stable0, "stable (0 roots in Re λ > 0)"), sw(COLORS.marginal, "marginally stable"), sw(COLORS.u1, "1 unstable root"), sw(COLORS.u2, "2"), sw(COLORS.u3, "≥ 3"), sw(COLORS.essential, "essentially unstable (|d̃| ≥ 1)"), sw(COLORS.undecided, "undecided"));
  const seen = new Set();
  for (const o of c.overlays) {
    if (seen.has(o.label)) continue; seen.add(o.label);
    let stroke = OVERLAY_COLORS[o.kind];
    if (o.kind === "hopf") stroke = OVERLAY_COLORS.hopf[(Number(o.label.split("k = ")[1]) || 0) % 4];
    box.append(el("span", {}, el("span", { class: "ln", style: { "border-color": stroke } }), o.label));
  }
}

function onChartClick() {
  const u = chartPlot, c = S.chart;
  if (!u || !c || u.cursor.left < 0) return;
  const x = u.posToVal(u.cursor.left, "x"), y = u.posToVal(u.cursor.top, "y");
  const round = (v, a) => { const step = (a.max - a.min) / Math.max(1, a.points - 1) / 10; return step > 0 ? Number((Math.round(v / step) * step).toPrecision(8)) : v; };
  S.params[c.x.key] = round(x, c.x); S.params[c.y.key] = round(y, c.y);
  S.simulated = true;
  syncControls(); schedule();
}

// ---------- verdict, critical values, roots ----------
let rootsPlot = null;
const rootsRange = { x: [-1, 1], y: [-1, 1] };
function renderStability() {
  const s = S.stability;
  const v = $("#verdict");
  v.textContent = s.verdict;
  v.className = "verdict " + (s.verdict.endsWith("stable") && !s.verdict.includes("unstable") ? "stable" : "unstable");
  document.body.dataset.verdict = s.verdict;
  const t = s.thesis;
  const changed = [...paramQuery().keys()].filter((k) => k !== "case" && k !== "model");
  const claim = t ? `case ${t.case}: the thesis states “${t.stated ?? "—"}”` : "";
  $("#thesis").textContent = !t ? `unstable roots: ${s.unstable_root_count ?? "undefined"}`
    : changed.length ? `${claim} for its own parameters; here ${changed.join(", ")} differ from them`
      : `${claim} (${t.agree === true ? "agrees" : t.agree === false ? "disagrees" : "no linear claim"})${t.note ? " — " + t.note : ""}`;
  const tb = $("#critical tbody"); tb.textContent = "";
  for (const [k, val] of Object.entries(s.critical)) {
    const d = s.distance_to_critical[k];
    const why = s.critical_absent[k];
    tb.append(el("tr", { title: why || "" }, el("td", { text: k }), el("td", { class: "num", text: val === null ? "absent" : fmt(val) }), el("td", { class: "num", text: d ? `${d.parameter} − it = ${fmt(d.difference, 4)}` : "" })));
  }
  const re = s.rightmost_roots.map((z) => z.re), im = s.rightmost_roots.map((z) => z.im);
  const ext = (a, pad) => { const lo = Math.min(0, ...a), hi = Math.max(0, ...a); const w = Math.max(hi - lo, 1e-3); return [lo - pad * w, hi + pad * w]; };
  const xr = ext(re, 0.15), yr = ext(im, 0.1);
  rootsRange.x = xr; rootsRange.y = yr;
  const data = [null, [[0, 0], [yr[0], yr[1]]]];
  if (!rootsPlot) {
    rootsPlot = new uPlot({
      width: 330, height: 240, mode: 2, legend: { show: false }, cursor: { show: false },
      scales: { x: { time: false, auto: false, range: () => rootsRange.x }, y: { auto: false, range: () => rootsRange.y } },
      axes: [{ label: "Re λ [1/s]" }, { label: "Im λ [1/s]" }],
      series: [{}, { label: "Re λ = 0", stroke: "#555", width: 1, paths: uPlot.paths.linear(), points: { show: false }, facets: [{ scale: "x", auto: false }, { scale: "y", auto: false }] }],
      hooks: { draw: [(u) => { for (const z of S.stability.rightmost_roots) dot(u, z.re, z.im, 5, z.re > 0 ? "#c62828" : "#1565c0", "#222"); }] },
    }, data, $("#roots"));
  } else rootsPlot.setData(data);
}

// ---------- simulation ----------
let phiPlot = null, mcPlot = null, pathPlot = null;
function renderSim() {
  const r = S.sim, s = r.samples, sum = r.summary;
  $("#sim-status").textContent = `${r.model}, ${sum.ending} at t = ${fmt(sum.t_final, 5)} s; max |φ| = ${fmt(sum.max_abs_phi, 4)} rad; ${sum.accepted_steps} steps`;
  document.body.dataset.simEnding = sum.ending;
  const w = Math.max(240, ($("#plot-phi").clientWidth || 380));
  const ts = (id, y, label, stroke, old) => {
    const data = [s.t, y];
    if (old) { old.setData(data); return old; }
    return new uPlot({ width: w, height: 200, legend: { show: false }, scales: { x: { time: false } }, axes: [{ label: "t [s]" }, { label }], series: [{}, { stroke, width: 1.5 }] }, data, $(id));
  };
  phiPlot = ts("#plot-phi", s.phi, "φ [rad]", "#1565c0", phiPlot);
  mcPlot = ts("#plot-mc", s.M_c, "M_c [N m]", "#6a1b9a", mcPlot);
  const pdata = [null, [s.X, s.Y]];
  if (pathPlot) pathPlot.setData(pdata);
  else pathPlot = new uPlot({ width: w, height: 200, mode: 2, legend: { show: false }, cursor: { show: false }, scales: { x: { time: false } }, axes: [{ label: "X [m]" }, { label: "Y [m]" }], series: [{}, { stroke: "#2e7d32", width: 1.5, paths: uPlot.paths.linear(), points: { show: false }, facets: [{ scale: "x", auto: true }, { scale: "y", auto: true }] }] }, pdata, $("#plot-path"));
  animT = 0; $("#anim-t").value = 0; drawViews();
  document.body.dataset.simVersion = String(window.__explore.applied.simulate);
}

// ---------- animation ----------
let animT = 0, playing = false, lastFrame = 0;
function simEnd() { return S.sim ? S.sim.samples.t[S.sim.samples.t.length - 1] : 1; }
function togglePlay() { if (playing) stopPlay(); else { if (animT >= simEnd()) animT = 0; playing = true; lastFrame = performance.now(); $("#play").textContent = "pause"; requestAnimationFrame(frame); } }
function stopPlay() { playing = false; $("#play").textContent = "play"; }
function frame(now) {
  if (!playing) return;
  animT += (now - lastFrame) / 1000; lastFrame = now;
  if (animT >= simEnd()) { animT = simEnd(); stopPlay(); }
  $("#anim-t").value = Math.round((animT / simEnd()) * 1000);
  drawViews();
  if (playing) requestAnimationFrame(frame);
}

function sampleAt(t) {
  const s = S.sim.samples, n = s.t.length;
  const f = Math.min(n - 1, Math.max(0, (t / simEnd()) * (n - 1)));
  const i = Math.min(n - 2, Math.floor(f)), a = f - i;
  const lerp = (k) => s[k][i] * (1 - a) + s[k][i + 1] * a;
  return { t, phi: lerp("phi"), psi: lerp("psi"), X: lerp("X"), Y: lerp("Y"), beta: lerp("beta"), i };
}

function drawViews() {
  if (!S.sim) return;
  const st = sampleAt(animT), g = S.sim.geometry, s = S.sim.samples;
  $("#anim-label").textContent = `t = ${animT.toFixed(2)} s`;
  // top view: a 6 m window that follows S; the trail of the path; the board (length 2l)
  // at heading ψ with S a ahead of its centre; the skater's mass point C displaced
  // sideways by h sin φ
  const top = $("#view-top"), c = top.getContext("2d"), W = top.width, H = top.height, sc = W / 6;
  c.clearRect(0, 0, W, H);
  const px = (x, y) => [W / 2 + (x - st.X) * sc, H / 2 - (y - st.Y) * sc];
  c.strokeStyle = "#ddd"; c.lineWidth = 1;
  for (let gx = Math.floor(st.X - 4); gx <= st.X + 4; gx++) { const [a] = px(gx, 0); c.beginPath(); c.moveTo(a, 0); c.lineTo(a, H); c.stroke(); }
  for (let gy = Math.floor(st.Y - 3); gy <= st.Y + 3; gy++) { const [, b] = px(0, gy); c.beginPath(); c.moveTo(0, b); c.lineTo(W, b); c.stroke(); }
  c.strokeStyle = "#2e7d32"; c.lineWidth = 1.5; c.beginPath();
  for (let k = 0; k <= st.i; k++) { const [a, b] = px(s.X[k], s.Y[k]); if (k === 0) c.moveTo(a, b); else c.lineTo(a, b); }
  c.stroke();
  const [sx, sy] = px(st.X, st.Y);
  c.save(); c.translate(sx, sy); c.rotate(-st.psi);
  c.fillStyle = "#8d6e63"; c.strokeStyle = "#3e2723";
  const L = g.l * sc, B = 0.11 * sc, A = g.a * sc;
  c.beginPath(); c.rect(-L - A, -B, 2 * L, 2 * B); c.fill(); c.stroke();
  c.fillStyle = "#333"; for (const wx of [-L - A + 0.12 * sc, L - A - 0.12 * sc]) for (const wy of [-B, B]) { c.beginPath(); c.arc(wx, wy, 3, 0, 7); c.fill(); }
  // C: h sin φ to the side (left of the heading for φ > 0)
  const cy = -g.h * Math.sin(st.phi) * sc;
  c.strokeStyle = "#1565c0"; c.lineWidth = 2; c.beginPath(); c.moveTo(0, 0); c.lineTo(0, cy); c.stroke();
  c.fillStyle = "#1565c0"; c.beginPath(); c.arc(0, cy, 6, 0, 7); c.fill();
  c.restore();
  c.fillStyle = "#555"; c.font = "11px sans-serif"; c.fillText(`X = ${st.X.toFixed(2)} m, Y = ${st.Y.toFixed(2)} m, ψ = ${st.psi.toFixed(3)} rad`, 6, H - 6);
  // rear view: the board tilted by β about its axis, the skater (S to C, length h) at φ
  const rear = $("#view-rear"), r = rear.getContext("2d"), RW = rear.width, RH = rear.height, rs = (RH * 0.75) / Math.max(g.h, 0.2);
  r.clearRect(0, 0, RW, RH);
  const gy = RH - 20;
  r.strokeStyle = "#999"; r.beginPath(); r.moveTo(0, gy); r.lineTo(RW, gy); r.stroke();
  const ox = RW / 2, oy = gy - 12;
  r.save(); r.translate(ox, oy); r.rotate(-st.beta);
  r.fillStyle = "#8d6e63"; r.fillRect(-0.11 * rs, -4, 0.22 * rs, 8); r.restore();
  r.fillStyle = "#333"; for (const wx of [-0.09 * rs, 0.09 * rs]) { r.beginPath(); r.arc(ox + wx, gy - 5, 5, 0, 7); r.fill(); }
  const ex = ox - g.h * Math.sin(st.phi) * rs, ey = oy - g.h * Math.cos(st.phi) * rs;
  r.strokeStyle = "#1565c0"; r.lineWidth = 3; r.beginPath(); r.moveTo(ox, oy); r.lineTo(ex, ey); r.stroke();
  r.fillStyle = "#1565c0"; r.beginPath(); r.arc(ex, ey, 9, 0, 7); r.fill();
  r.fillStyle = "#555"; r.font = "11px sans-serif"; r.fillText(`φ = ${st.phi.toFixed(3)}, β = ${st.beta.toFixed(3)} rad`, 6, 14);
}

// ---------- start ----------
async function start() {
  const r = await fetch("/api/meta");
  S.meta = await r.json();
  readUrl();
  buildControls();
  syncControls();
  update();
  window.addEventListener("popstate", () => { readUrl(); syncControls(); schedule(); });
}
start();
