// tetherdyn explorer: the page of `tetherdyn serve` (docs/serve.md). Plain JS and canvas; every
// number shown comes from the JSON API, which computes it with the library. The page only lays
// out, colours and draws. `window.td` exposes the state for the browser test.
"use strict";

const $ = (sel) => document.querySelector(sel);
const $$ = (sel) => Array.from(document.querySelectorAll(sel));
const form = $("#mission");

// The unit each text field's bare number is in (sent as "75mN"); a value with letters is sent
// as typed ("0.1N"), so every unit the CLI takes works here too.
const UNITS = {
  tension: "mN", mass: "kg", speed: "m/s", altitude: "km", length: "km",
  "friction-k": "", "feedback-lc": "km", "t-min": "mN", "t-max": "mN", "static-friction": "mN",
};
const NUMBERS = ["nd-tension", "nd-speed", "feedback-a", "feedback-b", "feedback-c"];
const BAND_COLORS = ["#3b528b", "#21918c", "#5ec962", "#b5de2b", "#fde725"];
const DNF_COLOR = "#e41a1c";
const FAILED_COLOR = "#000000";

const td = {
  redraws: 0, deploys: 0, grids: 0, latencies: [], lastMap: null, lastDeploy: null,
  lastGrid: null, lastRequest: null, errors: 0, selected: null,
};
window.td = td;

// By selector, not form.elements[name]: "length" is the collection's own property there.
function field(name) { return form.querySelector(`[name="${name}"]`); }
function mode() { return form.querySelector("input[name=mode]:checked").value; }

// ---- the request -------------------------------------------------------------------------------

function missionFields() {
  const f = {};
  const put = (name) => {
    const el = field(name);
    const v = el.value.trim();
    if (v === "") return;
    if (NUMBERS.includes(name)) {
      f[name] = Number(v);
      if (!Number.isFinite(f[name])) f[name] = v; // the server names the field
    } else if (name in UNITS) {
      f[name] = /^[-+]?[0-9.]+(e[-+]?[0-9]+)?$/i.test(v) ? v + UNITS[name] : v;
    }
  };
  if (mode() === "dim") ["tension", "mass", "speed", "altitude", "length"].forEach(put);
  else ["nd-tension", "nd-speed"].forEach(put);
  f.constants = field("constants").value;
  const law = field("law").value;
  if (law !== "constant") f.law = law;
  if (law === "quadratic") put("friction-k");
  if (law === "feedback") ["feedback-a", "feedback-b", "feedback-c", "feedback-lc", "t-min", "t-max"].forEach(put);
  const brake = field("brake").value;
  if (brake !== "locking") {
    f.brake = brake;
    put("static-friction");
  }
  return f;
}

function mapRequest() {
  const f = missionFields();
  f["ip-step"] = Number(field("ip-step").value);
  return f;
}

async function api(path, body, format) {
  const url = path + (format ? (path.includes("?") ? "&" : "?") + "format=" + format : "");
  const r = await fetch(url, {
    method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body),
  });
  if (format) return r;
  const j = await r.json();
  if (!r.ok) {
    const e = new Error(j.error || ("HTTP " + r.status));
    e.field = j.field || "";
    e.status = r.status;
    throw e;
  }
  return j;
}

// ---- errors next to their field ----------------------------------------------------------------

function clearErrors() {
  $$(".row.bad").forEach((r) => r.classList.remove("bad"));
  $$(".err").forEach((e) => { e.textContent = ""; });
}

function showError(e) {
  clearErrors();
  const row = e.field && form.querySelector(`.row[data-field="${e.field}"]`);
  if (row && !row.closest("[hidden]")) {
    row.classList.add("bad");
    row.querySelector(".err").textContent = e.message;
  } else {
    $("#form-error").textContent = e.message;
  }
}

// ---- the IP map --------------------------------------------------------------------------------

const fmt = (x, d) => (x === null || x === undefined ? "–" : Number(x).toFixed(d));
function setMetric(id, value, text) {
  const el = document.getElementById(id);
  el.textContent = text;
  el.dataset.value = String(value);
}

function ipLayout(m) {
  const thetas = [...new Set(m.ips.map((r) => r.theta0_deg))];
  const phis = [...new Set(m.ips.map((r) => r.phi0_deg))];
  const c = $("#ipmap");
  const pad = { l: 40, b: 30, t: 6, r: 6 };
  const w = (c.width - pad.l - pad.r) / thetas.length;
  const h = (c.height - pad.t - pad.b) / phis.length;
  return { thetas, phis, pad, w, h, c };
}

function drawMap(m) {
  const L = ipLayout(m);
  const g = L.c.getContext("2d");
  g.clearRect(0, 0, L.c.width, L.c.height);
  const ti = new Map(L.thetas.map((t, i) => [t, i]));
  const pi = new Map(L.phis.map((p, i) => [p, i]));
  m.ips.forEach((r, k) => {
    let color = BAND_COLORS[m.bands[k]];
    if (r.outcome === "did_not_finish") color = DNF_COLOR;
    if (r.outcome === "integration_failed") color = FAILED_COLOR;
    g.fillStyle = color;
    const x = L.pad.l + ti.get(r.theta0_deg) * L.w;
    const y = L.c.height - L.pad.b - (pi.get(r.phi0_deg) + 1) * L.h;
    g.fillRect(x, y, Math.ceil(L.w), Math.ceil(L.h));
  });
  if (td.selected) {
    const i = ti.get(td.selected[0]), j = pi.get(td.selected[1]);
    if (i !== undefined && j !== undefined) {
      g.strokeStyle = "#ff00ff"; g.lineWidth = 2;
      g.strokeRect(L.pad.l + i * L.w, L.c.height - L.pad.b - (j + 1) * L.h, L.w, L.h);
    }
  }
  g.fillStyle = "#333"; g.font = "11px sans-serif"; g.textAlign = "center";
  const tx = [L.thetas[0], 0, L.thetas[L.thetas.length - 1]];
  tx.forEach((t) => {
    const i = L.thetas.indexOf(t);
    if (i >= 0) g.fillText(t + "°", L.pad.l + (i + 0.5) * L.w, L.c.height - L.pad.b + 14);
  });
  g.fillText("theta0", L.pad.l + (L.c.width - L.pad.l) / 2, L.c.height - 4);
  g.textAlign = "right";
  [L.phis[0], 0, L.phis[L.phis.length - 1]].forEach((p) => {
    const j = L.phis.indexOf(p);
    if (j >= 0) g.fillText(p + "°", L.pad.l - 4, L.c.height - L.pad.b - (j + 0.5) * L.h + 4);
  });
  g.save(); g.translate(10, (L.c.height - L.pad.b) / 2); g.rotate(-Math.PI / 2);
  g.textAlign = "center"; g.fillText("phi0", 0, 0); g.restore();
}

function drawLegend(m) {
  const counts = [0, 0, 0, 0, 0];
  let dnf = 0;
  m.ips.forEach((r, k) => { if (r.outcome === "did_not_finish") dnf++; else counts[m.bands[k]]++; });
  const rows = m.band_labels.map((l, i) => `<div><i style="background:${BAND_COLORS[i]}"></i>${l} of Lf: ${counts[i]}</div>`);
  rows.push(`<div><i style="background:${DNF_COLOR}"></i>did not finish: ${dnf}</div>`);
  $("#legend").innerHTML = rows.join("");
}

function ipAt(ev) {
  const m = td.lastMap;
  if (!m) return null;
  const L = ipLayout(m);
  const rect = L.c.getBoundingClientRect();
  const x = (ev.clientX - rect.left) * (L.c.width / rect.width);
  const y = (ev.clientY - rect.top) * (L.c.height / rect.height);
  const i = Math.floor((x - L.pad.l) / L.w);
  const j = Math.floor((L.c.height - L.pad.b - y) / L.h);
  if (i < 0 || j < 0 || i >= L.thetas.length || j >= L.phis.length) return null;
  const th = L.thetas[i], ph = L.phis[j];
  const k = m.ips.findIndex((r) => r.theta0_deg === th && r.phi0_deg === ph);
  return k < 0 ? null : { row: m.ips[k], band: m.bands[k] };
}

$("#ipmap").addEventListener("mousemove", (ev) => {
  const hit = ipAt(ev);
  const tip = $("#tip");
  if (!hit) { tip.hidden = true; return; }
  const r = hit.row;
  const len = r.final_length_m !== null
    ? `${fmt(r.final_length_m, 1)} m (${fmt(100 * r.final_length_fraction, 2)} % of Lf)`
    : `${fmt(100 * r.final_length_fraction, 2)} % of Lf`;
  tip.textContent = `theta0 = ${r.theta0_deg}°, phi0 = ${r.phi0_deg}°\nfinal length ${len}\noutcome ${r.outcome}`;
  const panel = tip.parentElement.getBoundingClientRect();
  tip.style.left = (ev.clientX - panel.left + 14) + "px";
  tip.style.top = (ev.clientY - panel.top + 14) + "px";
  tip.hidden = false;
});
$("#ipmap").addEventListener("mouseleave", () => { $("#tip").hidden = true; });
$("#ipmap").addEventListener("click", (ev) => {
  const hit = ipAt(ev);
  if (hit) loadDeploy(hit.row.theta0_deg, hit.row.phi0_deg);
});

// One map request in flight at a time: a change while one runs is sent when it returns, so a
// moving slider never queues stale work on the server.
let inFlight = false;
let pending = null; // time of the oldest change not yet sent
td.idle = () => !inFlight && pending === null;
async function redraw(changedAt) {
  if (inFlight) {
    if (pending === null) pending = changedAt;
    return;
  }
  inFlight = true;
  const req = mapRequest();
  td.lastRequest = req;
  saveState();
  try {
    const m = await api("/api/map", req);
    td.lastMap = m;
    clearErrors();
    drawMap(m);
    drawLegend(m);
    const s = m.summary;
    setMetric("ad", s.ad, fmt(s.ad, 2) + " %");
    setMetric("pfd", s.pfd, fmt(s.pfd, 2) + " %");
    setMetric("ad-sa", s.ad_solid_angle, fmt(s.ad_solid_angle, 2) + " %");
    setMetric("pfd-sa", s.pfd_solid_angle, fmt(s.pfd_solid_angle, 2) + " %");
    $("#nd").textContent = `${s.nd_tension.toPrecision(5)}, ${s.nd_speed.toPrecision(5)}`;
    const ms = performance.now() - changedAt;
    td.latencies.push(ms);
    td.redraws++;
    $("#status").textContent = `${s.label}: ${s.n_ips} IPs, redrawn ${ms.toFixed(0)} ms after the change (computed in ${(1000 * s.runtime_s).toFixed(0)} ms)`;
    drawHeatmaps();
    if (td.selected) loadDeploy(td.selected[0], td.selected[1]);
  } catch (e) {
    td.errors++;
    showError(e);
    $("#status").textContent = "not computed: " + e.message;
  } finally {
    inFlight = false;
    if (pending !== null) {
      const t = pending;
      pending = null;
      redraw(t);
    }
  }
}

// ---- the deployment ----------------------------------------------------------------------------

function linePlot(canvas, xs, ys, title, xlabel) {
  const g = canvas.getContext("2d");
  const W = canvas.width, H = canvas.height, pad = { l: 52, r: 8, t: 16, b: 24 };
  g.clearRect(0, 0, W, H);
  const fin = (a) => a.filter((v) => v !== null && Number.isFinite(v));
  const xf = fin(xs), yf = fin(ys);
  let [x0, x1] = [Math.min(...xf), Math.max(...xf)];
  let [y0, y1] = [Math.min(...yf), Math.max(...yf)];
  if (!(x1 > x0)) x1 = x0 + 1;
  if (!(y1 > y0)) { y0 -= 0.5; y1 += 0.5; }
  const X = (x) => pad.l + ((x - x0) / (x1 - x0)) * (W - pad.l - pad.r);
  const Y = (y) => H - pad.b - ((y - y0) / (y1 - y0)) * (H - pad.t - pad.b);
  g.strokeStyle = "#999"; g.lineWidth = 1;
  g.strokeRect(pad.l, pad.t, W - pad.l - pad.r, H - pad.t - pad.b);
  g.strokeStyle = "#24364b"; g.lineWidth = 1.5; g.beginPath();
  let started = false;
  xs.forEach((x, i) => {
    const y = ys[i];
    if (x === null || y === null || !Number.isFinite(y)) return;
    if (!started) { g.moveTo(X(x), Y(y)); started = true; } else g.lineTo(X(x), Y(y));
  });
  g.stroke();
  g.fillStyle = "#333"; g.font = "11px sans-serif";
  g.textAlign = "left"; g.fillText(title, pad.l, 11);
  g.textAlign = "right";
  g.fillText(y1.toPrecision(3), pad.l - 3, pad.t + 8);
  g.fillText(y0.toPrecision(3), pad.l - 3, H - pad.b);
  g.textAlign = "center";
  g.fillText(`${x0.toPrecision(3)} … ${x1.toPrecision(3)} ${xlabel}`, (pad.l + W) / 2, H - 6);
}

function drawDeploy(d) {
  const rows = d.rows;
  const dim = rows.length > 0 && rows[0].t_s !== null;
  const t = rows.map((r) => (dim ? r.t_s : r.t_nd));
  const tl = dim ? "t (s)" : "t~";
  const col = (a, b) => rows.map((r) => (dim ? r[a] : r[b]));
  linePlot($("#plot-length"), t, col("length_m", "length_frac"), dim ? "L (m)" : "L~", tl);
  linePlot($("#plot-rate"), t, col("length_rate_m_s", "length_rate_nd"), dim ? "L' (m/s)" : "L~'", tl);
  linePlot($("#plot-theta"), t, rows.map((r) => r.theta_deg), "theta (deg)", tl);
  linePlot($("#plot-phi"), t, rows.map((r) => r.phi_deg), "phi (deg)", tl);
  linePlot($("#plot-tension"), t, col("tension_n", "tension_nd"), dim ? "tension (N)" : "T~", tl);
  // The path in the orbital frame, in units of Lf: y (along the orbit) across, x (radial) up.
  linePlot($("#plot-path"), d.path_nd.map((p) => p[1]), d.path_nd.map((p) => p[0]),
    "end body: x (radial) vs y (along track), units of Lf", "y");
  const s = d.summary;
  const len = s.final_length_m !== null ? `${fmt(s.final_length_m, 1)} m` : `${fmt(100 * s.final_length_fraction, 2)} % of Lf`;
  $("#deploy-summary").textContent = `outcome ${s.outcome}, final length ${len}, ${rows.length} samples`;
  $("#deploy-ip").textContent = `theta0 = ${d.theta0_deg}°, phi0 = ${d.phi0_deg}°`;
}

async function loadDeploy(theta, phi) {
  td.selected = [theta, phi];
  saveState();
  const req = Object.assign(missionFields(), { theta, phi });
  try {
    const d = await api("/api/deploy", req);
    td.lastDeploy = d;
    $("#deploy").hidden = false;
    drawDeploy(d);
    if (td.lastMap) drawMap(td.lastMap);
    td.deploys++;
  } catch (e) {
    td.errors++;
    showError(e);
  }
}

// ---- the design space --------------------------------------------------------------------------

function gridRequest() {
  const n = Number($("#grid-points").value);
  const f = { points: n, log: true, "ip-step": Number(field("ip-step").value) };
  const law = field("law").value;
  if (field("brake").value !== "locking") f.brake = field("brake").value;
  return { f, law };
}

function heatColor(v) {
  // A viridis-like ramp over 0..100 %.
  const stops = [[68, 1, 84], [59, 82, 139], [33, 145, 140], [94, 201, 98], [253, 231, 37]];
  const x = Math.max(0, Math.min(1, v / 100)) * (stops.length - 1);
  const i = Math.min(stops.length - 2, Math.floor(x)), f = x - i;
  const c = stops[i].map((a, k) => Math.round(a + f * (stops[i + 1][k] - a)));
  return `rgb(${c[0]},${c[1]},${c[2]})`;
}

function heatLayout(c, grid) {
  const pad = { l: 46, b: 30, t: 6, r: 6 };
  const nt = grid.axes.nd_tension.points, ns = grid.axes.nd_speed.points;
  return { pad, nt, ns, w: (c.width - pad.l - pad.r) / ns, h: (c.height - pad.t - pad.b) / nt };
}

function drawHeat(c, grid, key) {
  const g = c.getContext("2d");
  const L = heatLayout(c, grid);
  g.clearRect(0, 0, c.width, c.height);
  grid.points.forEach((p) => {
    const it = Math.floor(p.index / L.ns), is = p.index % L.ns;
    g.fillStyle = heatColor(p[key]);
    g.fillRect(L.pad.l + is * L.w, c.height - L.pad.b - (it + 1) * L.h, Math.ceil(L.w), Math.ceil(L.h));
  });
  const ax = grid.axes;
  g.fillStyle = "#333"; g.font = "11px sans-serif"; g.textAlign = "center";
  g.fillText(`L~'0 ${ax.nd_speed.min} … ${ax.nd_speed.max} (log)`, (L.pad.l + c.width) / 2, c.height - 8);
  g.save(); g.translate(12, (c.height - L.pad.b) / 2); g.rotate(-Math.PI / 2);
  g.fillText(`T~0 ${ax.nd_tension.min} … ${ax.nd_tension.max} (log)`, 0, 0); g.restore();
  // The current mission, placed on the log axes.
  const m = td.lastMap;
  if (m) {
    const pos = (v, a) => (Math.log(v) - Math.log(a.min)) / (Math.log(a.max) - Math.log(a.min));
    const fx = pos(m.summary.nd_speed, ax.nd_speed), fy = pos(m.summary.nd_tension, ax.nd_tension);
    if (fx >= 0 && fx <= 1 && fy >= 0 && fy <= 1) {
      const x = L.pad.l + (fx * (L.ns - 1) + 0.5) * L.w;
      const y = c.height - L.pad.b - (fy * (L.nt - 1) + 0.5) * L.h;
      g.strokeStyle = "#ff00ff"; g.lineWidth = 2;
      g.beginPath(); g.arc(x, y, 6, 0, 2 * Math.PI); g.stroke();
    }
  }
}

function drawHeatmaps() {
  if (!td.lastGrid) return;
  drawHeat($("#heat-ad"), td.lastGrid, "ad");
  drawHeat($("#heat-pfd"), td.lastGrid, "pfd");
}

const gridCache = new Map();
async function computeGrid() {
  const { f } = gridRequest();
  const key = JSON.stringify(f);
  if (gridCache.has(key)) {
    td.lastGrid = gridCache.get(key);
    drawHeatmaps();
    return;
  }
  const job = "g" + Math.random().toString(36).slice(2, 12);
  const bar = $("#grid-progress");
  bar.hidden = false; bar.value = 0;
  $("#grid-status").textContent = "computing…";
  $("#grid-go").disabled = true;
  const poll = setInterval(async () => {
    try {
      const p = await (await fetch("/api/progress?job=" + job)).json();
      if (p.state === "running" && p.total > 0) bar.value = p.done / p.total;
    } catch (e) { /* the next poll tries again */ }
  }, 250);
  try {
    const t0 = performance.now();
    const g = await api("/api/grid?job=" + job, f);
    gridCache.set(key, g);
    td.lastGrid = g;
    td.grids++;
    drawHeatmaps();
    $("#grid-status").textContent = `${g.points_total} points x ${g.ips_per_point} IPs in ${((performance.now() - t0) / 1000).toFixed(1)} s`;
  } catch (e) {
    td.errors++;
    $("#grid-status").textContent = "not computed: " + e.message;
  } finally {
    clearInterval(poll);
    bar.hidden = true;
    $("#grid-go").disabled = false;
  }
}
$("#grid-go").addEventListener("click", computeGrid);

function heatClick(ev) {
  const grid = td.lastGrid;
  if (!grid) return;
  const c = ev.currentTarget;
  const L = heatLayout(c, grid);
  const rect = c.getBoundingClientRect();
  const x = (ev.clientX - rect.left) * (c.width / rect.width);
  const y = (ev.clientY - rect.top) * (c.height / rect.height);
  const is = Math.floor((x - L.pad.l) / L.w), it = Math.floor((c.height - L.pad.b - y) / L.h);
  if (is < 0 || it < 0 || is >= L.ns || it >= L.nt) return;
  const p = grid.points[it * L.ns + is];
  form.querySelector("input[name=mode][value=nd]").checked = true;
  field("nd-tension").value = String(p.nd_tension);
  field("nd-speed").value = String(p.nd_speed);
  field("law").value = "constant";
  syncVisibility();
  syncSliders();
  redraw(performance.now());
}
$("#heat-ad").addEventListener("click", heatClick);
$("#heat-pfd").addEventListener("click", heatClick);

// ---- downloads ---------------------------------------------------------------------------------

$$("a[data-dl]").forEach((a) => a.addEventListener("click", async (ev) => {
  ev.preventDefault();
  const what = a.dataset.dl, format = a.dataset.format;
  let path, body;
  if (what === "map") { path = "/api/map"; body = mapRequest(); }
  else if (what === "deploy") {
    if (!td.selected) return;
    path = "/api/deploy"; body = Object.assign(missionFields(), { theta: td.selected[0], phi: td.selected[1] });
  } else { path = "/api/grid"; body = gridRequest().f; }
  const r = await api(path, body, format);
  if (!r.ok) { $("#status").textContent = "download failed: HTTP " + r.status; return; }
  const blob = await r.blob();
  const link = document.createElement("a");
  link.href = URL.createObjectURL(blob);
  link.download = a.textContent;
  document.body.appendChild(link);
  link.click();
  link.remove();
  setTimeout(() => URL.revokeObjectURL(link.href), 1000);
}));

// ---- sliders, visibility, page state in the URL ------------------------------------------------

function syncVisibility() {
  const md = mode(), law = field("law").value, brake = field("brake").value;
  $$("[data-mode]").forEach((g) => { g.hidden = g.dataset.mode !== md; });
  $$("[data-law]").forEach((g) => { g.hidden = g.dataset.law !== law; });
  $$("[data-brake]").forEach((g) => { g.hidden = g.dataset.brake !== brake; });
}

// Sliders are logarithmic between data-min and data-max, over 1000 steps.
function sliderToValue(s) {
  const a = Math.log(Number(s.dataset.min)), b = Math.log(Number(s.dataset.max));
  return Math.exp(a + (Number(s.value) / 1000) * (b - a));
}
function valueToSlider(s, v) {
  const a = Math.log(Number(s.dataset.min)), b = Math.log(Number(s.dataset.max));
  return Math.round((1000 * (Math.log(v) - a)) / (b - a));
}
function syncSliders() {
  $$("input[type=range][data-for]").forEach((s) => {
    const v = Number(field(s.dataset.for).value);
    if (Number.isFinite(v) && v > 0) s.value = valueToSlider(s, v);
  });
}
$$("input[type=range][data-for]").forEach((s) => {
  s.min = 0; s.max = 1000; s.step = 1;
  s.addEventListener("input", () => {
    const t = performance.now();
    field(s.dataset.for).value = String(Number(sliderToValue(s).toPrecision(4)));
    redraw(t);
  });
});
form.addEventListener("change", (ev) => {
  if (ev.target.type === "range") return;
  const t = performance.now();
  syncVisibility();
  syncSliders();
  redraw(t);
});

const STATE_FIELDS = ["tension", "mass", "speed", "altitude", "length", "nd-tension", "nd-speed",
  "constants", "law", "friction-k", "feedback-a", "feedback-b", "feedback-c", "feedback-lc",
  "t-min", "t-max", "brake", "static-friction", "ip-step"];

function saveState() {
  const p = new URLSearchParams();
  p.set("mode", mode());
  STATE_FIELDS.forEach((n) => { const v = field(n).value; if (v !== "") p.set(n, v); });
  if (td.selected) p.set("ip", td.selected.join(","));
  history.replaceState(null, "", "#" + p.toString());
}

function loadState() {
  const p = new URLSearchParams(location.hash.slice(1));
  if (p.has("mode")) {
    const r = form.querySelector(`input[name=mode][value="${p.get("mode")}"]`);
    if (r) r.checked = true;
  }
  STATE_FIELDS.forEach((n) => { if (p.has(n)) field(n).value = p.get(n); });
  if (p.has("ip")) {
    const [a, b] = p.get("ip").split(",").map(Number);
    if (Number.isFinite(a) && Number.isFinite(b)) td.selected = [a, b];
  }
}

loadState();
syncVisibility();
syncSliders();
redraw(performance.now());
