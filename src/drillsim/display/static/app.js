// drillsim rig display. Everything the server sends is SI (angles in degrees, rotary speed in
// rev/min); the page converts with the factors of /api/units (the units layer).
"use strict";

const S = {
  meta: null, units: {}, system: "metric", token: null, ws: null,
  rows: [], maxRows: 20000, events: [], surveys: [], frame: null, trail: [],
  charts: {}, map: null, mapAt: 0, lastDraw: 0, windowH: 1,
};
const $ = (id) => document.getElementById(id);
const TRACK = () => S.meta.track;
const col = (name) => 1 + TRACK().indexOf(name);

// -- units ---------------------------------------------------------------------------------
function conv(channel, v) {
  if (v === null || v === undefined) return null;
  const u = S.units[S.system][channel];
  return u ? v * u.factor : v;
}
function unit(channel) { const u = S.units[S.system][channel]; return u ? u.unit : ""; }
function fmt(v, digits = 1) {
  if (v === null || v === undefined || Number.isNaN(v)) return "—";
  const a = Math.abs(v);
  if (a >= 1e5) return v.toExponential(3);
  if (a >= 1000) return v.toLocaleString("en", { maximumFractionDigits: 0 });
  return v.toFixed(digits);
}
// the channel whose unit a limit or roadmap field is shown in
const FIELD_CHANNEL = {
  wob: "wob", wob_min: "wob", wob_max: "wob", rpm: "surface_rpm", rpm_min: "surface_rpm",
  rpm_max: "surface_rpm", flow_rate: "flow_in", rop_max: "rop", torque_max: "surface_torque",
  dp_max: "motor_dp",
};
const LIMITER_CHANNEL = { wob: "wob_surface", rop: "rop", torque: "surface_torque", differential_pressure: "motor_dp" };
const PINT = { "N*m": "N*m", "kN*m": "kN*m", "kft*lbf": "kft*lbf", "ft*lbf": "ft*lbf" };

// -- start ---------------------------------------------------------------------------------
async function start() {
  const q = new URLSearchParams(location.search);
  S.token = q.get("token") || sessionStorage.getItem("drillsim-token");
  if (S.token) sessionStorage.setItem("drillsim-token", S.token);
  S.meta = await (await fetch("/api/meta")).json();
  for (const sys of ["metric", "field", "si"]) S.units[sys] = await (await fetch(`/api/units?system=${sys}`)).json();
  S.system = localStorage.getItem("drillsim-units") || "metric";
  $("units").value = S.system;
  $("well").textContent = `${S.meta.scenario} · run ${S.meta.run_id ?? "—"} · ${S.meta.driller ?? ""}`;
  $("mode").textContent = S.meta.mode;
  const writable = S.meta.writable && !!S.token;
  $("access").textContent = S.meta.mode === "replay" ? "replay: read-only" : (writable ? "driller (writes on)" : "viewer (read-only)");
  document.querySelectorAll("[data-write]").forEach((el) => { el.disabled = !writable; });
  $("livecontrols").hidden = S.meta.mode !== "live";
  $("replaycontrols").hidden = S.meta.mode !== "replay";
  if (S.meta.mode === "replay") $("seek").max = Math.max(1, Math.floor(S.meta.duration));
  bindUi();
  buildForms();
  buildCharts();
  connect();
  setInterval(redraw, 500);
}

function connect() {
  const ws = new WebSocket(`${location.protocol === "https:" ? "wss" : "ws"}://${location.host}/ws`);
  S.ws = ws;
  ws.onmessage = (ev) => {
    const msg = JSON.parse(ev.data);
    if (msg.type === "history") {
      S.rows = msg.rows; S.events = msg.events; S.surveys = msg.surveys; S.trail = [];
      drawEvents(); drawSurveys(); updateCharts(true);
    } else if (msg.type === "frame") {
      onFrame(msg);
    } else if (msg.type === "error") {
      say(`server: ${msg.reason}`, false);
    }
  };
  ws.onclose = () => { $("runstate").textContent = "disconnected"; setTimeout(connect, 2000); };
}

function onFrame(f) {
  S.frame = f;
  if (f.rows && f.rows.length) {
    for (const r of f.rows) S.rows.push(r);
    if (S.rows.length > S.maxRows) S.rows.splice(0, S.rows.length - S.maxRows);
  }
  if (f.new_events && f.new_events.length) { S.events.push(...f.new_events); drawEvents(); }
  if (f.new_surveys && f.new_surveys.length) { S.surveys.push(...f.new_surveys); drawSurveys(); }
  const p = f.optimisation && f.optimisation.point;
  if (p && p[0] !== null && f.run.rig_state === 1) {
    S.trail.push(p); if (S.trail.length > 300) S.trail.shift();
  }
  drawHeader(f);
}

// -- header and big numbers ----------------------------------------------------------------
const BIG = [
  ["hole_depth", "Hole depth", 1], ["bit_depth", "Bit depth", 1], ["hookload", "Hookload", 0],
  ["wob_surface", "WOB", 1], ["surface_rpm", "RPM", 0], ["surface_torque", "Torque", 1],
  ["spp", "SPP", 0], ["flow_in", "Flow", 0], ["rop", "ROP", 1], ["mse", "MSE", 0],
];
function drawHeader(f) {
  const r = f.run;
  $("runstate").textContent = r.state; $("runstate").className = `pill ${r.state}`;
  $("rigstate").textContent = r.rig_state_name.replaceAll("_", " ");
  const h = f.t / 3600;
  $("simtime").textContent = `t ${h.toFixed(2)} h` + (r.speed ? ` · ${r.speed}x` : " · max");
  if (S.meta.mode === "live" && document.activeElement !== $("speed")) {
    const want = r.speed ? String(r.speed) : "max";
    if (![...$("speed").options].some((o) => o.value === want)) $("speed").add(new Option(`${want}x`, want));
    $("speed").value = want;
  }
  if (r.mitigation !== null && document.activeElement !== $("mitigation")) $("mitigation").checked = r.mitigation;
  if (r.optimiser !== null && document.activeElement !== $("optimiser")) $("optimiser").checked = r.optimiser;
  if (S.meta.mode === "replay" && document.activeElement !== $("seek")) $("seek").value = Math.floor(f.t);
  const v = f.values || {};
  $("numbers").innerHTML = BIG.map(([c, label, d]) =>
    `<div class="num" data-channel="${c}"><div class="label">${label}</div><span class="value">${fmt(conv(c, v[c]), d)}</span><span class="unit">${unit(c)}</span></div>`).join("");
  const open = S.events.filter((e) => e.severity >= 2 && !e.acked).length;
  $("alarmcount").textContent = open ? String(open) : "";
}

// -- the time tracks -----------------------------------------------------------------------
const TRACKS = [
  ["t_hook", "Hookload & WOB", [["hookload", "Hookload", "#4fb3ff", "l"], ["wob_surface", "WOB", "#3ecf8e", "r"], ["wob_setpoint", "WOB setpoint", "#ffd84f", "r"]]],
  ["t_rpm", "RPM & surface torque", [["surface_rpm", "RPM", "#4fb3ff", "l"], ["rpm_setpoint", "RPM setpoint", "#ffd84f", "l"], ["surface_torque", "Torque", "#ff8f5c", "r"]]],
  ["t_spp", "SPP & flow", [["spp", "SPP", "#c58bff", "l"], ["flow_in", "Flow in", "#3ecf8e", "r"]]],
  ["t_rop", "ROP & depth", [["rop", "ROP", "#3ecf8e", "l"], ["bit_depth", "Bit depth", "#4fb3ff", "r"], ["hole_depth", "Hole depth", "#ff8f5c", "r"]]],
];
function buildCharts() {
  for (const c of Object.values(S.charts)) c.destroy();
  S.charts = {};
  for (const [id, title, series] of TRACKS) {
    const el = $(id); el.innerHTML = "";
    const lUnit = unit(series.find((s) => s[3] === "l")[0]);
    const rUnit = unit(series.find((s) => s[3] === "r")[0]);
    const opts = {
      title, width: el.clientWidth - 8 || 600, height: 280,
      scales: { x: { time: false }, l: {}, r: {} },
      axes: [
        { stroke: "#8a99aa", grid: { stroke: "#2b3644" }, label: "time (h)" },
        { scale: "l", stroke: "#8a99aa", grid: { stroke: "#2b3644" }, label: lUnit },
        { scale: "r", side: 1, stroke: "#8a99aa", grid: { show: false }, label: rUnit },
      ],
      series: [{ label: "t (h)", value: (u, v) => (v == null ? "—" : v.toFixed(3)) },
        ...series.map(([c, label, color, side]) => ({ label: `${label} (${unit(c)})`, stroke: color, scale: side, width: 1.5,
          value: (u, v) => fmt(v, 1) }))],
    };
    S.charts[id] = new uPlot(opts, [[], ...series.map(() => [])], el);
    S.charts[id]._series = series;
  }
  updateCharts(true);
}
function updateCharts(force) {
  if (!S.meta || !Object.keys(S.charts).length) return;
  if (!force && !$("drilling").classList.contains("active")) return;
  let rows = S.rows;
  const w = S.windowH;
  if (w > 0 && rows.length) {
    const t1 = rows[rows.length - 1][0], t0 = t1 - w * 3600;
    let i = rows.length - 1; while (i > 0 && rows[i - 1][0] >= t0) i--;
    rows = rows.slice(i);
  }
  const x = rows.map((r) => r[0] / 3600);
  for (const [id, , series] of TRACKS) {
    const data = [x, ...series.map(([c]) => { const k = col(c); return rows.map((r) => conv(c, r[k])); })];
    S.charts[id].setData(data);
  }
}
window.addEventListener("resize", () => {
  for (const [id] of TRACKS) if (S.charts[id]) S.charts[id].setSize({ width: $(id).clientWidth - 8, height: 280 });
});

// -- ADR -----------------------------------------------------------------------------------
function buildForms() {
  const mk = (names, prefix) => names.map((n) =>
    `<div class="field"><label for="${prefix}_${n}">${n}</label><input id="${prefix}_${n}" data-name="${n}" placeholder="unchanged" data-write><span class="unit" data-unit="${n}"></span></div>`).join("");
  $("limitsfields").innerHTML = mk(S.meta.limits.driller, "lim");
  $("roadmapfields").innerHTML = mk(S.meta.limits.roadmap, "road");
  refreshFormUnits();
  if (!(S.meta.writable && S.token)) document.querySelectorAll("[data-write]").forEach((el) => { el.disabled = true; });
}
function refreshFormUnits() {
  document.querySelectorAll("[data-unit]").forEach((el) => { el.textContent = unit(FIELD_CHANNEL[el.dataset.unit]); });
}
function formValues(form) {
  const out = {};
  form.querySelectorAll("input[data-name]").forEach((el) => {
    const s = el.value.trim();
    if (!s) return;
    const n = el.dataset.name;
    if (s === "none" || s === "-") { out[n] = null; return; }
    // a bare number is in the display unit shown beside it; a number with a unit is taken as typed
    out[n] = /^[-+]?[0-9.eE+-]+$/.test(s) ? `${s} ${pintUnit(unit(FIELD_CHANNEL[n]))}` : s;
  });
  return out;
}
function pintUnit(u) { return PINT[u] || u.replaceAll("·", "*"); }
function drawAdr(f) {
  const a = f.adr; if (!a) return;
  $("limiters").innerHTML = `<tr><th>limiter</th><th>setpoint</th><th>reading</th><th>unit</th><th>reading / setpoint</th></tr>` +
    a.limiters.map((l) => {
      const c = LIMITER_CHANNEL[l.name];
      const share = l.setpoint ? Math.min(Math.max(l.reading / l.setpoint, 0), 1.2) : 0;
      return `<tr class="${l.active ? "lit" : ""}" data-limiter="${l.name}"><td>${l.name.replace("_", " ")}${l.active ? " ●" : ""}</td><td>${fmt(conv(c, l.setpoint), 2)}</td><td>${fmt(conv(c, l.reading), 2)}</td><td>${unit(c)}</td><td><div class="bar"><i style="width:${(share / 1.2) * 100}%"></i></div></td></tr>`;
    }).join("");
  for (const [n, v] of Object.entries(a.limits || {})) {
    const el = $(`lim_${n}`);
    if (el && document.activeElement !== el) el.placeholder = v === null ? "none" : fmt(conv(FIELD_CHANNEL[n], v), 2);
  }
  for (const [n, v] of Object.entries(a.roadmap || {})) {
    const el = $(`road_${n}`);
    if (el && document.activeElement !== el) el.placeholder = v === null ? "none" : fmt(conv(FIELD_CHANNEL[n], v), 2);
  }
  if (a.roadmap && a.roadmap.from_md !== undefined) $("roadfrom").textContent = `step from ${fmt(conv("hole_depth", a.roadmap.from_md), 0)} ${unit("hole_depth")} MD`;
}

// -- optimisation window -------------------------------------------------------------------
function plotFrame(cv, xr, yr, pad = 50) {
  const ctx = cv.getContext("2d"), W = cv.width, H = cv.height;
  ctx.clearRect(0, 0, W, H);
  const X = (x) => pad + ((x - xr[0]) / (xr[1] - xr[0])) * (W - pad - 14);
  const Y = (y) => H - pad + 10 - ((y - yr[0]) / (yr[1] - yr[0])) * (H - pad - 10);
  ctx.strokeStyle = "#2b3644"; ctx.fillStyle = "#8a99aa"; ctx.font = "12px system-ui"; ctx.lineWidth = 1;
  for (let i = 0; i <= 5; i++) {
    const gx = xr[0] + (i / 5) * (xr[1] - xr[0]), gy = yr[0] + (i / 5) * (yr[1] - yr[0]);
    ctx.beginPath(); ctx.moveTo(X(gx), Y(yr[0])); ctx.lineTo(X(gx), Y(yr[1])); ctx.stroke();
    ctx.beginPath(); ctx.moveTo(X(xr[0]), Y(gy)); ctx.lineTo(X(xr[1]), Y(gy)); ctx.stroke();
    ctx.fillText(fmt(gx, 0), X(gx) - 10, H - pad + 26);
    ctx.fillText(fmt(gy, 0), 4, Y(gy) + 4);
  }
  return { ctx, X, Y, W, H };
}
function drawOptimisation(f) {
  const o = f.optimisation; const cv = $("window_plot");
  if (!o || !o.box) {
    const ctx = cv.getContext("2d"); ctx.clearRect(0, 0, cv.width, cv.height);
    ctx.fillStyle = "#8a99aa"; ctx.fillText(S.meta.mode === "replay" ? "the window is not recorded in the log: the trail and the best setpoints are" : "waiting for the optimiser's window…", 60, 60);
    drawBest(o); drawTrailOnly(cv, o); return;
  }
  const cw = (v) => conv("wob", v);
  const [wl, wh, rl, rh] = o.box;
  // up to the buckling WOB (the hard limit) when it is within three boxes' height
  const top = Math.max(wh * 1.3, Math.min((o.buckling_wob || 0) * 1.08, wh * 3));
  const xr = [Math.max(rl - 30, 0), rh + 30], yr = [0, cw(top)];
  const { ctx, X, Y, W, H } = plotFrame(cv, xr, yr);
  ctx.fillStyle = "#8a99aa";
  ctx.fillText(`RPM (rev/min)`, W / 2 - 30, H - 6);
  ctx.save(); ctx.translate(12, H / 2); ctx.rotate(-Math.PI / 2); ctx.fillText(`WOB (${unit("wob")})`, 0, 0); ctx.restore();
  if (S.map) { // stick-slip region from the torsional model
    const m = S.map, dw = (m.wob[1] - m.wob[0]) || 1, dr = (m.rpm[1] - m.rpm[0]) || 1;
    for (let i = 0; i < m.wob.length; i++) for (let j = 0; j < m.rpm.length; j++) {
      const s = m.sss[i][j]; if (s <= 0.5) continue;
      ctx.fillStyle = `rgba(255,92,92,${Math.min(0.15 + (s - 0.5) * 0.3, 0.55)})`;
      const x0 = X(m.rpm[j] - dr / 2), x1 = X(m.rpm[j] + dr / 2), y0 = Y(cw(m.wob[i] + dw / 2)), y1 = Y(cw(m.wob[i] - dw / 2));
      ctx.fillRect(x0, y0, x1 - x0, y1 - y0);
    }
  }
  ctx.strokeStyle = "#4fb3ff"; ctx.lineWidth = 2;
  ctx.strokeRect(X(rl), Y(cw(wh)), X(rh) - X(rl), Y(cw(wl)) - Y(cw(wh)));
  const hline = (v, color, label) => {
    if (v === null || v === undefined) return;
    ctx.strokeStyle = color; ctx.setLineDash([6, 4]); ctx.beginPath(); ctx.moveTo(X(xr[0]), Y(cw(v))); ctx.lineTo(X(xr[1]), Y(cw(v))); ctx.stroke(); ctx.setLineDash([]);
    ctx.fillStyle = color; ctx.fillText(label, X(xr[0]) + 4, Y(cw(v)) - 4);
  };
  hline(o.buckling_wob, "#ff5c5c", "helical buckling");
  hline(o.buckling_alarm_wob, "#f5b83d", "buckling alarm");
  if (o.torque_envelope && o.torque_envelope.length) {
    ctx.strokeStyle = "#c58bff"; ctx.lineWidth = 2; ctx.beginPath();
    o.torque_envelope.forEach(([n, w], i) => { const y = Y(Math.min(cw(w), yr[1])); i ? ctx.lineTo(X(n), y) : ctx.moveTo(X(n), y); });
    ctx.stroke();
  }
  ctx.fillStyle = "#ff5c5c";
  for (const [w, n] of o.learned_stick_slip || []) { ctx.beginPath(); ctx.arc(X(n), Y(cw(w)), 4, 0, 7); ctx.fill(); }
  ctx.strokeStyle = "rgba(255,216,79,.5)"; ctx.lineWidth = 1; ctx.beginPath();
  S.trail.forEach(([w, n], i) => { i ? ctx.lineTo(X(n), Y(cw(w))) : ctx.moveTo(X(n), Y(cw(w))); }); ctx.stroke();
  if (o.point && o.point[0] !== null) { ctx.fillStyle = "#ffd84f"; ctx.beginPath(); ctx.arc(X(o.point[1]), Y(cw(o.point[0])), 6, 0, 7); ctx.fill(); }
  drawBest(o);
}
function drawTrailOnly(cv, o) {
  if (!S.trail.length) return;
  const ws = S.trail.map((p) => conv("wob", p[0])), ns = S.trail.map((p) => p[1]);
  const xr = [Math.min(...ns) - 20, Math.max(...ns) + 20], yr = [0, Math.max(...ws) * 1.3 || 1];
  const { ctx, X, Y } = plotFrame(cv, xr, yr);
  ctx.strokeStyle = "rgba(255,216,79,.6)"; ctx.beginPath();
  S.trail.forEach(([w, n], i) => { i ? ctx.lineTo(X(n), Y(conv("wob", w))) : ctx.moveTo(X(n), Y(conv("wob", w))); }); ctx.stroke();
}
function drawBest(o) {
  if (!o) return;
  $("optinfo").innerHTML = [
    ["formation", o.formation == null ? "—" : escapeHtml(o.formation)],
    ["objective", o.objective === null || o.objective === undefined ? "—" : `${o.objective.toFixed(3)} (${o.objective_kind ?? ""})`],
    ["WOB setpoint", `${fmt(conv("wob", o.point && o.point[0]), 1)} ${unit("wob")}`],
    ["RPM setpoint", `${fmt(o.point && o.point[1], 0)} rev/min`],
    ["buckling WOB", `${fmt(conv("wob", o.buckling_wob), 1)} ${unit("wob")}`],
  ].map(([k, v]) => `<dt>${k}</dt><dd>${v}</dd>`).join("");
  const best = o.best || {};
  $("best").innerHTML = `<tr><th>formation</th><th>WOB (${unit("wob")})</th><th>RPM</th><th>objective</th></tr>` +
    Object.entries(best).map(([k, v]) => `<tr><td>${escapeHtml(k)}</td><td>${fmt(conv("wob", v.wob), 1)}</td><td>${fmt(v.rpm, 0)}</td><td>${v.objective == null ? "—" : v.objective.toFixed(3)}</td></tr>`).join("");
}
async function refreshMap() {
  if (S.meta.mode !== "live" || !$("optimisation").classList.contains("active")) return;
  if (Date.now() - S.mapAt < 15000) return;
  S.mapAt = Date.now();
  const r = await fetch("/api/optimisation/map");
  if (r.ok) S.map = await r.json();
}

// -- directional ---------------------------------------------------------------------------
function drawDirectional(f) {
  const plan = S.meta.plan; if (!plan) return;
  const az = (plan.vs_azimuth * Math.PI) / 180, ca = Math.cos(az), sa = Math.sin(az);
  const vs = (n, e) => n * ca + e * sa;
  const L = (v) => conv("hole_depth", v);
  const kN = col("north"), kE = col("east"), kT = col("tvd");
  const act = S.rows.filter((r) => r[kT] !== null && r[kT] > 0);
  const pv = plan.north.map((n, i) => vs(n, plan.east[i]));
  const allVs = pv.concat(act.map((r) => vs(r[kN], r[kE])));
  const allT = plan.tvd.concat(act.map((r) => r[kT]));
  // vertical section
  let xr = [Math.min(0, ...allVs) - 20, Math.max(...allVs) + 50].map(L), yr = [L(Math.max(...allT) + 50), L(Math.min(...allT) - 10)];
  let g = plotFrame($("vs_plot"), xr, yr, 46);
  const line = (g, xs, ys, color, w = 2) => { g.ctx.strokeStyle = color; g.ctx.lineWidth = w; g.ctx.beginPath(); xs.forEach((x, i) => (i ? g.ctx.lineTo(g.X(x), g.Y(ys[i])) : g.ctx.moveTo(g.X(x), g.Y(ys[i])))); g.ctx.stroke(); };
  const dot = (g, x, y, color, r = 4) => { g.ctx.fillStyle = color; g.ctx.beginPath(); g.ctx.arc(g.X(x), g.Y(y), r, 0, 7); g.ctx.fill(); };
  line(g, pv.map(L), plan.tvd.map(L), "#4fb3ff");
  line(g, act.map((r) => L(vs(r[kN], r[kE]))), act.map((r) => L(r[kT])), "#ffd84f", 2);
  for (const t of plan.targets) dot(g, L(vs(t.north, t.east)), L(t.tvd), "#3ecf8e", 6);
  const d = f.directional || {};
  if (d.projection) dot(g, L(vs(d.projection[0], d.projection[1])), L(d.projection[2]), "#c58bff", 5);
  g.ctx.fillStyle = "#8a99aa"; g.ctx.fillText(`VS (${unit("hole_depth")}) at ${plan.vs_azimuth.toFixed(0)}° · TVD down`, 50, 14);
  // plan view
  const allN = plan.north.concat(act.map((r) => r[kN])), allE = plan.east.concat(act.map((r) => r[kE]));
  const span = Math.max(Math.max(...allN) - Math.min(...allN), Math.max(...allE) - Math.min(...allE), 50) * 1.15;
  const cn = (Math.max(...allN) + Math.min(...allN)) / 2, ce = (Math.max(...allE) + Math.min(...allE)) / 2;
  xr = [L(ce - span / 2), L(ce + span / 2)]; yr = [L(cn - span / 2), L(cn + span / 2)];
  g = plotFrame($("plan_plot"), xr, yr, 46);
  line(g, plan.east.map(L), plan.north.map(L), "#4fb3ff");
  line(g, act.map((r) => L(r[kE])), act.map((r) => L(r[kN])), "#ffd84f", 2);
  for (const t of plan.targets) dot(g, L(t.east), L(t.north), "#3ecf8e", 6);
  if (d.projection) dot(g, L(d.projection[1]), L(d.projection[0]), "#c58bff", 5);
  g.ctx.fillStyle = "#8a99aa"; g.ctx.fillText(`east → / north ↑ (${unit("hole_depth")})`, 50, 14);
  drawToolface(d);
  const tp = d.to_plan || {}, nt = d.next_target;
  $("dirinfo").innerHTML = [
    ["inclination", `${fmt(d.inc, 2)}°`], ["azimuth", `${fmt(d.azi, 2)}°`],
    ["to plan", `${fmt(L(tp.distance), 2)} ${unit("hole_depth")}`],
    ["direction to plan", `${fmt(tp.direction, 0)}° (toolface)`],
    ["next target", nt ? escapeHtml(nt.name) : "—"],
    ["distance to it", nt ? `${fmt(L(nt.distance), 1)} ${unit("hole_depth")}` : "—"],
    ["DLS needed", nt ? `${fmt(nt.dls_needed, 2)}°/30 m` : "—"],
    ["steering ratio", fmt(d.steering_ratio, 2)],
    ["slide share", d.slide_share == null ? "—" : `${(d.slide_share * 100).toFixed(1)} %`],
  ].map(([k, v]) => `<dt>${k}</dt><dd>${v}</dd>`).join("");
}
function drawToolface(d) {
  const cv = $("tf_dial"), ctx = cv.getContext("2d"), c = cv.width / 2, R = c - 18;
  ctx.clearRect(0, 0, cv.width, cv.height);
  ctx.strokeStyle = "#2b3644"; ctx.lineWidth = 2; ctx.beginPath(); ctx.arc(c, c, R, 0, 7); ctx.stroke();
  ctx.fillStyle = "#8a99aa"; ctx.font = "12px system-ui";
  [["HS", 0], ["R", 90], ["LS", 180], ["L", 270]].forEach(([s, a]) => {
    const r = (a * Math.PI) / 180; ctx.fillText(s, c + (R + 9) * Math.sin(r) - 6, c - (R + 9) * Math.cos(r) + 4);
  });
  const hand = (deg, color, len) => {
    if (deg === null || deg === undefined) return;
    const r = (deg * Math.PI) / 180; ctx.strokeStyle = color; ctx.lineWidth = 4; ctx.beginPath();
    ctx.moveTo(c, c); ctx.lineTo(c + len * Math.sin(r), c - len * Math.cos(r)); ctx.stroke();
  };
  hand(d.toolface_command, "#4fb3ff", R - 4);
  hand(d.toolface_measured, "#ffd84f", R - 24);
  ctx.fillStyle = "#4fb3ff"; ctx.fillText(`cmd ${fmt(d.toolface_command, 0)}°`, 6, cv.height - 6);
  ctx.fillStyle = "#ffd84f"; ctx.fillText(`MWD ${fmt(d.toolface_measured, 0)}°`, cv.width - 80, cv.height - 6);
}
function drawSurveys() {
  const L = (v) => conv("hole_depth", v);
  $("surveys").innerHTML = `<tr><th>time (h)</th><th>MD (${unit("hole_depth")})</th><th>inc (°)</th><th>azi (°)</th><th>QC</th></tr>` +
    S.surveys.slice(-200).reverse().map((s) => `<tr><td>${(s.t / 3600).toFixed(2)}</td><td>${fmt(L(s.md), 1)}</td><td>${fmt(s.inc, 2)}</td><td>${fmt(s.azi, 2)}</td><td class="${s.accepted ? "ok" : "bad"}">${s.accepted ? "accepted" : "rejected"}</td></tr>`).join("");
}

// -- alarms and events ---------------------------------------------------------------------
function drawEvents() {
  const only = $("alarmsonly").checked;
  const evs = S.events.filter((e) => !only || e.severity >= 1).slice(-500).reverse();
  const writable = S.meta.writable && !!S.token;
  $("events").innerHTML = `<tr><th>#</th><th>severity</th><th>time (h)</th><th>MD (${unit("hole_depth")})</th><th>kind</th><th style="text-align:left">what</th><th></th></tr>` +
    evs.map((e) => `<tr class="sev${e.severity} ${e.acked ? "acked" : ""}"><td>${e.id}</td><td>${["info", "notice", "warning", "alarm"][e.severity]}</td><td>${(e.t / 3600).toFixed(2)}</td><td>${fmt(conv("hole_depth", e.md), 1)}</td><td>${escapeHtml(e.kind)}</td><td style="text-align:left">${escapeHtml(e.message)}</td><td>${e.severity >= 1 && !e.acked && writable ? `<button data-ack="${e.id}">ack</button>` : (e.acked ? "acked" : "")}</td></tr>`).join("");
  document.querySelectorAll("[data-ack]").forEach((b) => { b.onclick = () => write(`/api/events/${b.dataset.ack}/ack`, {}, () => { const e = S.events[+b.dataset.ack]; if (e) e.acked = true; drawEvents(); }); });
}
// every text of the scenario's or the run's (names, event messages) goes into markup through
// this: a formation called "<img onerror=...>" in a shared scenario file is shown, not run
function escapeHtml(s) { return String(s).replace(/[&<>"']/g, (c) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;", "'": "&#39;" }[c])); }

// -- writes --------------------------------------------------------------------------------
async function write(path, body, then) {
  const r = await fetch(path, { method: "POST", headers: { "Content-Type": "application/json", Authorization: `Bearer ${S.token}` }, body: JSON.stringify(body) });
  const out = await r.json().catch(() => ({ accepted: false, reason: `HTTP ${r.status}` }));
  if (out.accepted) {
    const ch = out.result && out.result.changes;
    say(ch && ch.length ? "accepted: " + ch.map((c) => `${c.what} ${show(c.old)} → ${show(c.new)}`).join("; ") : "accepted", true);
    if (then) then(out);
  } else say(`refused: ${out.reason}`, false);
  return out;
}
function show(v) { return v === null ? "none" : typeof v === "number" ? Number(v.toPrecision(6)) : String(v); }
function say(text, ok) {
  const m = $("message"); m.hidden = false; m.textContent = text; m.className = `message ${ok ? "ok" : "refused"}`;
  clearTimeout(say._t); say._t = setTimeout(() => { m.hidden = true; }, 12000);
}

function bindUi() {
  document.querySelectorAll(".tab").forEach((b) => {
    b.onclick = () => {
      document.querySelectorAll(".tab").forEach((x) => x.classList.toggle("active", x === b));
      document.querySelectorAll(".screen").forEach((s) => s.classList.toggle("active", s.id === b.dataset.screen));
      if (b.dataset.screen === "drilling") { window.dispatchEvent(new Event("resize")); updateCharts(true); }
      redraw(true);
    };
  });
  $("units").onchange = () => {
    S.system = $("units").value; localStorage.setItem("drillsim-units", S.system);
    buildCharts(); refreshFormUnits(); drawSurveys(); drawEvents(); if (S.frame) drawHeader(S.frame); redraw(true);
  };
  $("window").onchange = () => { S.windowH = parseFloat($("window").value); updateCharts(true); };
  $("pause").onclick = () => write("/api/run/pause", {});
  $("resume").onclick = () => write("/api/run/resume", {});
  $("stop").onclick = () => { if (confirm("Stop the run? It is recorded as stopped.")) write("/api/run/stop", {}); };
  $("speed").onchange = () => write("/api/speed", { speed: $("speed").value === "max" ? null : parseFloat($("speed").value) });
  $("mitigation").onchange = () => write("/api/mitigation", { on: $("mitigation").checked });
  $("optimiser").onchange = () => write("/api/optimiser", { on: $("optimiser").checked });
  $("alarmsonly").onchange = drawEvents;
  $("limitsform").onsubmit = (ev) => { ev.preventDefault(); write("/api/limits", formValues($("limitsform")), () => $("limitsform").reset()); };
  $("roadmapform").onsubmit = (ev) => { ev.preventDefault(); write("/api/roadmap", formValues($("roadmapform")), () => $("roadmapform").reset()); };
  const rs = (o) => S.ws && S.ws.readyState === 1 && S.ws.send(JSON.stringify({ type: "replay", ...o }));
  $("rplay").onclick = () => rs({ action: "play" });
  $("rpause").onclick = () => rs({ action: "pause" });
  $("rspeed").onchange = () => rs({ action: "speed", speed: parseFloat($("rspeed").value) });
  $("seek").onchange = () => rs({ action: "seek", t: parseFloat($("seek").value) });
}

function redraw(force) {
  const f = S.frame; if (!f) return;
  const active = document.querySelector(".screen.active").id;
  if (active === "drilling") updateCharts(true);
  else if (active === "adr") drawAdr(f);
  else if (active === "optimisation") { refreshMap(); drawOptimisation(f); }
  else if (active === "directional") drawDirectional(f);
}

start().catch((e) => say(`the display could not start: ${e}`, false));
