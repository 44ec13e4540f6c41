// The dashboard page: reads the server's JSON stream on /ws (snapshot, attitudes, stations,
// status) and draws the selected tool. No framework and nothing fetched from elsewhere.
"use strict";

const TRAIL_LENGTH = 24;          // toolface readings kept as the fading trail
const TREND_SECONDS = 300;        // trends of the last 5 minutes
const STALE_AFTER_S = 3;          // no attitude for this long: say so
const TOOLFACE_SWITCH_DEG = 2;    // inclination at which gravity toolface takes over

const state = {
  config: { north: "true", vs_azimuth_deg: 0 },
  tools: new Map(),   // id -> { latest, trail: [], trend: [] }
  stations: {},       // id -> rows
  selected: null,
  status: null,
  connected: false,
};

const $ = (id) => document.getElementById(id);
const fmt = (v, digits = 1) => (v === null || v === undefined || !isFinite(v)) ? "–" : Number(v).toFixed(digits);
const svgNs = "http://www.w3.org/2000/svg";

function tool(id) {
  if (!state.tools.has(id)) state.tools.set(id, { latest: null, trail: [], trend: [] });
  return state.tools.get(id);
}

function onAttitude(a, nowMs) {
  const t = tool(a.tool);
  t.latest = a;
  if (a.tf !== null) {
    t.trail.push(a.tf);
    if (t.trail.length > TRAIL_LENGTH) t.trail.shift();
  }
  t.trend.push({ t: nowMs, inc: a.inc, azi: a.azi, tf: a.tf });
  while (t.trend.length && t.trend[0].t < nowMs - TREND_SECONDS * 1000) t.trend.shift();
}

function refreshToolList() {
  const select = $("tool");
  const ids = [...state.tools.keys()].sort();
  if (state.selected === null || !state.tools.has(state.selected)) state.selected = ids[0] ?? null;
  const current = [...select.options].map((o) => o.value);
  if (current.join("\n") !== ids.join("\n")) {
    select.replaceChildren(...ids.map((id) => new Option(id, id, false, id === state.selected)));
  }
  select.value = state.selected ?? "";
  select.disabled = ids.length < 2;
}

function handle(message) {
  const now = Date.now();
  switch (message.type) {
    case "snapshot":
      state.config = message.config;
      for (const a of message.attitudes) onAttitude(a, now);
      state.stations = message.stations;
      for (const id of Object.keys(message.stations)) tool(id);
      state.status = message;
      break;
    case "attitudes":
      for (const a of message.items) onAttitude(a, now);
      break;
    case "stations":
      tool(message.tool);
      state.stations[message.tool] = message.rows;
      break;
    case "status":
      state.status = message;
      for (const id of Object.keys(message.attitude_age_s)) tool(id);
      break;
    default:
      return;
  }
  refreshToolList();
  render();
}

// ---- drawing ---------------------------------------------------------------------------
function el(name, attrs, text) {
  const e = document.createElementNS(svgNs, name);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  if (text !== undefined) e.textContent = text;
  return e;
}

function polar(deg, r) {
  const rad = (deg * Math.PI) / 180;
  return [r * Math.sin(rad), -r * Math.cos(rad)];
}

function drawDial(t) {
  const svg = $("dial");
  const parts = [el("circle", { r: 108, fill: "#0f151d", stroke: "#263243", "stroke-width": 2 })];
  for (let d = 0; d < 360; d += 10) {
    const major = d % 30 === 0;
    const [x1, y1] = polar(d, major ? 92 : 100);
    const [x2, y2] = polar(d, 107);
    parts.push(el("line", { x1, y1, x2, y2, stroke: major ? "#7f8da0" : "#3a4758", "stroke-width": major ? 2 : 1 }));
    if (major) {
      const [tx, ty] = polar(d, 80);
      parts.push(el("text", { x: tx, y: ty + 4, "text-anchor": "middle", style: "font-size:11px" },
        d === 0 ? (t && t.latest && t.latest.tf_kind === "magnetic" ? "N" : "HS") : String(d)));
    }
  }
  if (t) {
    const n = t.trail.length;
    t.trail.forEach((deg, i) => {
      const [x, y] = polar(deg, 62);
      const alpha = ((i + 1) / n) * 0.8;
      parts.push(el("circle", { cx: x, cy: y, r: 4 + (3 * (i + 1)) / n, fill: `rgba(79,195,247,${alpha.toFixed(2)})` }));
    });
    const tf = t.latest ? t.latest.tf : null;
    if (tf !== null && tf !== undefined) {
      const [x, y] = polar(tf, 70);
      parts.push(el("line", { x1: 0, y1: 0, x2: x, y2: y, stroke: "#ffffff", "stroke-width": 4, "stroke-linecap": "round" }));
      parts.push(el("circle", { cx: x, cy: y, r: 8, fill: "#ffffff" }));
    }
    parts.push(el("circle", { r: 5, fill: "#4fc3f7" }));
  }
  svg.replaceChildren(...parts);
}

function drawTrend(id, samples, key, label, range) {
  const svg = $(id);
  const w = 600, h = 90, now = Date.now();
  const parts = [el("text", { x: 6, y: 14 }, label)];
  for (const f of [0.25, 0.5, 0.75]) parts.push(el("line", { x1: 0, x2: w, y1: h * f, y2: h * f, stroke: "#1b2430" }));
  const values = samples.map((s) => s[key]).filter((v) => v !== null && isFinite(v));
  let lo = range ? range[0] : Math.min(...values), hi = range ? range[1] : Math.max(...values);
  if (!range) { const pad = Math.max(0.5, (hi - lo) * 0.1); lo -= pad; hi += pad; }
  let path = "", pen = false, last = null;
  for (const s of samples) {
    const v = s[key];
    if (v === null || !isFinite(v)) { pen = false; continue; }
    const x = w - ((now - s.t) / (TREND_SECONDS * 1000)) * w;
    const y = h - ((v - lo) / (hi - lo || 1)) * h;
    // A wrap of a circular value (359 -> 1) is a jump, not a line across the plot.
    const jump = range && last !== null && Math.abs(v - last) > 180;
    path += `${pen && !jump ? "L" : "M"}${x.toFixed(1)},${y.toFixed(1)}`;
    pen = true; last = v;
  }
  if (path) parts.push(el("path", { d: path, fill: "none", stroke: "#4fc3f7", "stroke-width": 1.5, "vector-effect": "non-scaling-stroke" }));
  if (values.length) parts.push(el("text", { x: w - 6, y: 14, "text-anchor": "end" }, `${fmt(lo)} … ${fmt(hi)}`));
  svg.replaceChildren(...parts);
}

function drawPath(id, points, xKey, yKey, xLabel, yLabel, yDown) {
  const svg = $(id);
  const size = 300, m = 30;
  const used = points.filter((p) => !p.excluded && p[xKey] !== undefined);
  const parts = [];
  const xs = used.map((p) => p[xKey]).concat([0]);
  const ys = used.map((p) => p[yKey]).concat([0]);
  let x0 = Math.min(...xs), x1 = Math.max(...xs), y0 = Math.min(...ys), y1 = Math.max(...ys);
  const span = Math.max(x1 - x0, y1 - y0, 10) * 1.1;
  const cx = (x0 + x1) / 2, cy = (y0 + y1) / 2;
  const sx = (v) => m + ((v - (cx - span / 2)) / span) * (size - 2 * m);
  const sy = (v) => yDown ? m + ((v - (cy - span / 2)) / span) * (size - 2 * m)
                          : size - m - ((v - (cy - span / 2)) / span) * (size - 2 * m);
  parts.push(el("rect", { x: m, y: m, width: size - 2 * m, height: size - 2 * m, fill: "none", stroke: "#263243" }));
  parts.push(el("text", { x: size / 2, y: size - 8, "text-anchor": "middle" }, xLabel));
  parts.push(el("text", { x: 10, y: size / 2, transform: `rotate(-90 10 ${size / 2})`, "text-anchor": "middle" }, yLabel));
  parts.push(el("text", { x: m, y: m - 6 }, `${fmt(span, 0)} m across`));
  if (used.length) {
    const d = used.map((p, i) => `${i ? "L" : "M"}${sx(p[xKey]).toFixed(1)},${sy(p[yKey]).toFixed(1)}`).join("");
    parts.push(el("path", { d, fill: "none", stroke: "#4fc3f7", "stroke-width": 2 }));
    for (const p of used) parts.push(el("circle", { cx: sx(p[xKey]), cy: sy(p[yKey]), r: 3, fill: "#ffffff" }));
  }
  svg.replaceChildren(...parts);
}

function setQc(id, ok, known) {
  const e = $(id);
  e.textContent = !known ? "–" : ok ? "OK" : "FAIL";
  e.className = "qc " + (!known ? "" : ok ? "ok" : "bad");
}

function render() {
  const id = state.selected;
  const t = id !== null ? state.tools.get(id) : null;
  const a = t ? t.latest : null;
  $("azi-north").textContent = state.config.north;
  $("vs-label").textContent = `VS along ${fmt(state.config.vs_azimuth_deg)}°`;
  $("inc-value").textContent = fmt(a && a.inc);
  $("azi-value").textContent = fmt(a && a.azi);
  $("tf-value").textContent = fmt(a && a.tf);
  const kind = a ? a.tf_kind : null;
  $("tf-kind").textContent = kind ? `${kind} (${kind === "gravity" ? "GTF" : "MTF"})` : "–";
  $("tf-short").textContent = kind ? (kind === "gravity" ? "GTF" : "MTF") : "";
  $("field-value").textContent = fmt(a && a.field_nT, 0);
  $("dip-value").textContent = fmt(a && a.dip, 2);
  setQc("field-qc", a && a.field_ok, !!a);
  setQc("dip-qc", a && a.dip_ok, !!a);
  $("qc-text").textContent = a ? a.qc_text : "–";
  $("model").textContent = a ? a.model : "–";
  $("seq").textContent = a ? a.seq : "–";
  const inc = a ? a.inc : null;
  const marker = inc === null || inc === undefined ? 0 : Math.min(10, Math.max(0, inc)) * 10;
  $("switch-marker").style.left = `${marker}%`;
  $("switch-text").textContent = inc === null || inc === undefined ? `toolface switch at ${TOOLFACE_SWITCH_DEG}° inclination`
    : `inc ${fmt(inc)}° ${inc >= TOOLFACE_SWITCH_DEG ? "≥" : "<"} ${TOOLFACE_SWITCH_DEG}° switch: ${kind} toolface`;
  drawDial(t);
  const trend = t ? t.trend : [];
  drawTrend("trend-inc", trend, "inc", "Inclination °", null);
  drawTrend("trend-azi", trend, "azi", `Azimuth (${state.config.north}) °`, [0, 360]);
  drawTrend("trend-tf", trend, "tf", "Toolface °", [0, 360]);
  renderStations(id !== null ? state.stations[id] || [] : []);
  renderStatus();
}

function renderStations(rows) {
  const body = $("stations").tBodies[0];
  $("station-count").textContent = rows.length ? `${rows.length}` : "none yet";
  body.replaceChildren(...rows.map((r) => {
    const tr = document.createElement("tr");
    if (r.excluded) { tr.className = "excluded"; tr.title = `excluded: ${r.reason}`; }
    const cells = [fmt(r.md, 2), fmt(r.inc, 2), fmt(r.azi, 2), fmt(r.tvd, 2), fmt(r.n, 2), fmt(r.e, 2), fmt(r.dls, 2),
      r.excluded ? `${r.qc} · ${r.reason}` : r.qc];
    cells.forEach((c, i) => {
      const td = document.createElement("td");
      td.textContent = c;
      if (i === cells.length - 1 && r.excluded) td.className = "reason";
      tr.appendChild(td);
    });
    return tr;
  }));
  drawPath("plan", rows, "e", "n", "East m", "North m", false);
  drawPath("section", rows, "vs", "tvd", "Vertical section m", "TVD m", true);
}

function ago(s) {
  if (s === null || s === undefined) return "never";
  return s < 1 ? "now" : `${Math.round(s)}\u00a0s\u00a0ago`;
}

function renderStatus() {
  const st = state.status;
  const stale = $("stale");
  const conn = $("connection");
  conn.textContent = state.connected ? "live" : "dashboard disconnected";
  conn.className = "badge " + (state.connected ? "ok" : "bad");
  let message = "";
  if (!state.connected) {
    message = "no connection to the dashboard";
  } else if (st && state.selected !== null) {
    const age = st.attitude_age_s[state.selected];
    if (age === null || age === undefined) message = `no attitude from ${state.selected} yet`;
    else if (age >= STALE_AFTER_S) message = `no attitude for ${Math.floor(age)} s`;
  } else if (st) {
    message = "no tool on the bus";
  }
  stale.hidden = message === "";
  stale.textContent = message;
  if (st && st.depth) {
    $("depth-value").textContent = fmt(st.depth.bit_m, 2);
  }
  const body = $("health").tBodies[0];
  body.replaceChildren(...(st ? st.health : []).map((h) => {
    const tr = document.createElement("tr");
    const cells = [h.service, h.alive ? "alive" : "silent", h.received, h.rejected, h.published, h.qc_flagged, ago(h.age_s)];
    cells.forEach((c, i) => {
      const td = document.createElement("td");
      td.textContent = c;
      if (i === 1) td.className = h.alive ? "alive" : "dead";
      tr.appendChild(td);
    });
    if (h.detail) tr.title = h.detail;
    return tr;
  }));
}

// ---- the stream --------------------------------------------------------------------------
function connect() {
  const ws = new WebSocket(`${location.protocol === "https:" ? "wss" : "ws"}://${location.host}/ws`);
  ws.onopen = () => { state.connected = true; renderStatus(); };
  ws.onmessage = (event) => {
    try { handle(JSON.parse(event.data)); } catch (e) { console.error("bad message", e); }
  };
  ws.onclose = () => {
    state.connected = false;
    renderStatus();
    setTimeout(connect, 2000);
  };
}

$("tool").addEventListener("change", (e) => { state.selected = e.target.value; render(); });
render();
connect();
