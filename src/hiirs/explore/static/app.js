// hiirs explore: the page. Every number comes from the server (/api/...), computed by the
// functions of the hiirs commands; this script only draws them (plotly.js) and keeps the
// values of the controls. window.hiirsExplore exposes the state and the last timings.
"use strict";

const S = {
  controls: {}, values: {}, seq: 0, circuitDrawn: "{}", circuitTimer: null, updates: 0, linear: null, modes: null, job: null, sim: null,
  timings: [], abort: null, info: null, progress: [], linearInFlight: false, pending: false, linearRequests: 0,
  // this page's designs: a newer one supersedes its older modes still computed (not another tab's)
  page: Math.random().toString(36).slice(2),
};
window.hiirsExplore = S;
const $ = (id) => document.getElementById(id);
const COLORS = {hiirs: "#0b5cad", traditional: "#c2561a"};

function fmt(v, d = 4) {
  if (v === null || v === undefined) return "–";
  if (typeof v !== "number") return String(v);
  if (v === 0) return "0";
  const a = Math.abs(v);
  return (a >= 1e5 || a < 1e-3) ? v.toExponential(d - 1) : Number(v.toPrecision(d)).toString();
}

function showErrors(lines) {
  $("errors").replaceChildren(...lines.map((t) => Object.assign(document.createElement("div"), {textContent: t})));
}

async function api(url, body, signal) {
  const opts = body === undefined ? {} : {method: "POST", headers: {"Content-Type": "application/json"},
    body: JSON.stringify(body)};
  const r = await fetch(url, {...opts, signal});
  const text = await r.text();
  let doc;
  try { doc = JSON.parse(text); } catch (e) { doc = null; }
  if (!r.ok) {
    const err = new Error(doc && doc.error ? doc.error : `${url}: HTTP ${r.status}`);
    err.key = doc && doc.key;
    throw err;
  }
  return doc === null ? text : doc;
}

function answeredAt(url, after) {
  // when the last answer to url (asked after `after`) arrived in full (Resource Timing), ms
  const all = performance.getEntriesByName(new URL(url, location.href).href).filter((e) => e.startTime >= after);
  const e = all[all.length - 1];
  return e ? e.responseEnd : NaN;
}

// ------------------------------------------------------------------ controls
function sliderValue(c, pos) {
  let v = c.value * Math.pow(4, (pos - 500) / 250);
  if (c.high !== null) v = Math.min(v, c.high);
  return Number(v.toPrecision(6));
}

function buildControls(list) {
  const groups = {};
  for (const c of list) {
    const parts = c.key.split(".");
    const g = parts.slice(0, parts.length - 1).join(".");
    (groups[g] = groups[g] || []).push(c);
  }
  const root = $("controls");
  root.replaceChildren();
  for (const [g, items] of Object.entries(groups)) {
    const box = document.createElement("div");
    box.className = "group";
    box.innerHTML = `<h3>${g}</h3>`;
    for (const c of items) box.appendChild(controlRow(c));
    root.appendChild(box);
  }
}

function controlRow(c) {
  S.controls[c.key] = c;
  const row = document.createElement("div");
  row.className = "control";
  row.dataset.key = c.key;
  const field = c.key.split(".").pop();
  row.innerHTML = `<label for="in-${c.key}" title="${c.key}">${field} [${c.unit}]</label>` +
    `<input type="text" id="in-${c.key}" data-key="${c.key}" value="${fmt(c.value, 6)}">` +
    (c.value > 0 ? `<input type="range" min="0" max="1000" value="500" data-key="${c.key}" aria-label="${c.key}">` : "") +
    `<div class="meta">configured ${fmt(c.value, 6)} ${c.unit}; bound ${c.bound_text}</div>`;
  const text = row.querySelector("input[type=text]");
  const slider = row.querySelector("input[type=range]");
  text.addEventListener("change", () => setValue(c.key, text.value.trim()));
  if (slider) {
    slider.addEventListener("input", () => {
      const v = sliderValue(c, Number(slider.value));
      text.value = fmt(v, 6);
      setValue(c.key, v);
    });
  }
  return row;
}

function setValue(key, given) {
  const c = S.controls[key];
  const num = typeof given === "number" ? given : (given !== "" && isFinite(Number(given)) ? Number(given) : given);
  if (num === c.value || given === "") delete S.values[key];
  else S.values[key] = num;
  const row = document.querySelector(`.control[data-key="${CSS.escape(key)}"]`);
  row.classList.toggle("changed", key in S.values);
  update();
}

function resetAll() {
  S.values = {};
  for (const c of Object.values(S.controls)) {
    const row = document.querySelector(`.control[data-key="${CSS.escape(c.key)}"]`);
    row.classList.remove("changed", "bad");
    row.querySelector("input[type=text]").value = fmt(c.value, 6);
    const s = row.querySelector("input[type=range]");
    if (s) s.value = 500;
  }
  update();
}

function markBad(key) {
  document.querySelectorAll(".control.bad").forEach((r) => r.classList.remove("bad"));
  if (key && S.controls[key]) document.querySelector(`.control[data-key="${CSS.escape(key)}"]`).classList.add("bad");
}

function roadRequest() {
  const speeds = $("speeds").value.split(",").map((t) => t.trim()).filter((t) => t).map(Number);
  return {values: S.values, road_class: $("road-class").value, speeds, page: S.page};
}

// ------------------------------------------------------------------ linear views
async function drawCircuit() {
  // the schematic of the current design, redrawn once the page is idle (it shows the motors' loads)
  const key = JSON.stringify(S.values);
  if (key === S.circuitDrawn) return;
  try {
    const svg = await api("/api/circuit.svg", {values: S.values});
    if (JSON.stringify(S.values) !== key) return;
    const img = $("circuit-img");
    if (img.src.startsWith("blob:")) URL.revokeObjectURL(img.src);
    img.src = URL.createObjectURL(new Blob([svg], {type: "image/svg+xml"}));
    S.circuitDrawn = key;
  } catch (e) { /* a bad value is reported by the update itself */ }
}

function update() {
  // One linear request in flight at a time: the server computes one request after the other and
  // finishes a request the page has aborted, so the changes made meanwhile (a dragged slider) are
  // sent as one, the latest, when its answer arrives.
  if (S.linearInFlight) { S.pending = true; return; }
  runUpdate();
}

async function runUpdate() {
  const seq = ++S.seq;
  clearTimeout(S.circuitTimer);
  if (S.abort) S.abort.abort();
  const ctrl = new AbortController();
  S.abort = ctrl;
  const body = roadRequest();
  const t0 = performance.now();
  $("status").textContent = "computing…";
  try {
    S.linearInFlight = true;
    S.linearRequests += 1;
    // the response and the road views are asked for on their own: the one answered first is drawn
    // while the server computes the other. The server starts the modes once it has computed the
    // first (their workers would slow it); they are asked for when it has arrived and answered
    // when they are done
    const frfAsked = api("/api/linear", {...body, views: ["frf"]}, ctrl.signal);
    const roadAsked = api("/api/linear", {...body, views: ["road"]}, ctrl.signal);
    const firstAnswer = new Promise((ok) => { frfAsked.then(ok, ok); roadAsked.then(ok, ok); });
    const asked = firstAnswer.then(() => api("/api/modes", body, ctrl.signal));
    asked.catch(() => {});
    let drawing = 0;
    const drawn = (draw) => (part) => {   // drawn on arrival unless a newer update has begun
      if (seq !== S.seq) return part;
      const t = performance.now();
      draw(part);
      drawing += performance.now() - t;
      return part;
    };
    let frfPart, roadPart;
    try {
      [frfPart, roadPart] = await Promise.all([frfAsked.then(drawn((p) => drawFrf(p.frf))),
                                               roadAsked.then(drawn((p) => drawRoad(p.road)))]);
    } finally { S.linearInFlight = false; }
    if (seq !== S.seq) return;
    const lin = {frf: frfPart.frf, road: roadPart.road, sets: frfPart.sets, compute_s: frfPart.compute_s + roadPart.compute_s,
           served_s: [Math.min(frfPart.served_s[0], roadPart.served_s[0]), Math.max(frfPart.served_s[1], roadPart.served_s[1])]};
    S.linear = lin;
    if (S.pending) {   // newer values: these views are drawn, the newer ones asked for, not these modes
      S.pending = false;
      runUpdate();
      return;
    }
    const tDrawn = performance.now();
    const modes = await asked;
    if (seq !== S.seq) return;
    drawModes(modes.modes);
    S.modes = modes;
    await new Promise((ok) => requestAnimationFrame(() => requestAnimationFrame(ok)));
    const total = performance.now() - t0;
    // the server's span (first request in to last answer out, its clock), the trips and the
    // page's work until the last answer arrived, and the page's work after it: they add up to total
    const compute = 1e3 * (Math.max(lin.served_s[1], modes.served_s[1]) - Math.min(lin.served_s[0], modes.served_s[0]));
    const arrived = Math.max(answeredAt("/api/linear", t0), answeredAt("/api/modes", t0)) - t0;
    S.timings.push({total_ms: total, compute_ms: compute, transfer_ms: arrived - compute, draw_ms: total - arrived,
                    linear_ms: tDrawn - t0, linear_compute_ms: 1e3 * lin.compute_s, linear_draw_ms: drawing,
                    modes_wait_ms: 1e3 * modes.compute_s});
    markBad(null);
    showErrors([]);
    S.updates += 1;
    S.circuitTimer = setTimeout(drawCircuit, 1500);
    $("status").textContent = `updated in ${total.toFixed(0)} ms (computing ${compute.toFixed(0)} ms)`;
  } catch (e) {
    if (e.name === "AbortError" || seq !== S.seq) return;
    if (S.pending) { S.pending = false; runUpdate(); return; }   // an outdated design's error: the latest
    markBad(e.key);
    showErrors([e.message]);
    S.updates += 1;
    $("status").textContent = "not updated: see the message";
  }
}

function drawFrf(frf) {
  const traces = frf.series.map((s) => ({
    x: frf.f_hz, y: s.abs, type: "scatter", mode: "lines", name: `${s.suspension} ${s.name}`,
    meta: {suspension: s.suspension, name: s.name, unit: s.unit},
    line: {color: COLORS[s.suspension], dash: s.road === frf.series[0].road ? "solid" : "dot",
           width: s.role === "heave" ? 2 : 1},
    yaxis: s.role === "heave" ? "y" : "y2",
  }));
  Plotly.react("plot-frf", traces, {
    margin: {t: 10, r: 10, b: 40, l: 60}, legend: {font: {size: 10}},
    xaxis: {type: "log", title: "frequency [Hz]"},
    yaxis: {type: "log", title: "heave [m/s^2 per m]", domain: [0.52, 1]},
    yaxis2: {type: "log", title: "rotation [rad/s^2 per m]", domain: [0, 0.46]},
  }, {displaylogo: false, responsive: true});
}

function drawModes(view) {
  const traces = [];
  const rows = ["<tr><th>car</th><th>mode</th><th>f_n [Hz]</th><th>zeta</th><th>eigenvalue [1/s]</th><th>certificate</th></tr>"];
  for (const [car, res] of Object.entries(view.suspensions)) {
    const ms = res.modes.concat(res.hydraulic_modes.map((m) => ({...m, label: "hydraulic"})));
    traces.push({x: ms.map((m) => m.eigenvalue.re), y: ms.map((m) => m.eigenvalue.im), text: ms.map((m) => m.label),
      type: "scatter", mode: "markers+text", textposition: "top center", name: car, meta: {suspension: car},
      marker: {color: COLORS[car], size: 9, symbol: res.holds ? "circle" : "x"}});
    const cert = res.holds ? `<span class="ok">holds</span>` : `<span class="bad">NOT certified</span>`;
    for (const m of ms) {
      rows.push(`<tr><td>${car}</td><td>${m.label}</td><td>${fmt(m.frequency_hz)}</td><td>${fmt(m.damping_ratio, 3)}</td>` +
        `<td>${fmt(m.eigenvalue.re)} ${m.eigenvalue.im < 0 ? "-" : "+"} ${fmt(Math.abs(m.eigenvalue.im))}i</td><td>${cert}</td></tr>`);
    }
    rows.push(`<tr><td colspan="6">${car}: found ${res.certificate.found} of ${res.certificate.expected} eigenvalues; ` +
      `${res.certificate.note}</td></tr>`);
  }
  $("modes-table").innerHTML = rows.join("");
  $("modes-warnings").replaceChildren(...view.warnings.map((t) => Object.assign(document.createElement("div"), {textContent: t})));
  Plotly.react("plot-modes", traces, {margin: {t: 10, r: 10, b: 40, l: 55},
    xaxis: {title: "Re s [1/s]", zeroline: true}, yaxis: {title: "Im s [rad/s]"}}, {displaylogo: false, responsive: true});
}

function drawRoad(road) {
  const rms = [];
  for (const [car, values] of Object.entries(road.rms)) {
    for (const q of ["heave_acc_rms", "roll_acc_rms", "pitch_acc_rms"]) {
      if (!(q in values)) continue;
      rms.push({x: road.speeds_kmh, y: values[q], type: "scatter", mode: "lines+markers", name: `${car} ${q}`,
        meta: {suspension: car, quantity: q, unit: road.units[car][q]},
        line: {color: COLORS[car], dash: q === "heave_acc_rms" ? "solid" : q === "roll_acc_rms" ? "dash" : "dot"}});
    }
  }
  Plotly.react("plot-rms", rms, {margin: {t: 24, r: 10, b: 40, l: 55}, title: {text: `class ${road.road_class}: RMS body accelerations`, font: {size: 12}},
    xaxis: {title: "speed [km/h]"}, yaxis: {title: "[m/s^2] or [rad/s^2]"}, legend: {font: {size: 10}}},
    {displaylogo: false, responsive: true});
  Plotly.react("plot-power", [
    {x: road.speeds_kmh, y: road.power.total_harvested_w, type: "scatter", mode: "lines+markers", name: "harvested",
     meta: {quantity: "total_harvested_w", unit: "W"}, line: {color: COLORS.hiirs}},
    {x: road.speeds_kmh, y: road.power.total_input_w, type: "scatter", mode: "lines", name: "from the road",
     meta: {quantity: "total_input_w", unit: "W"}, line: {color: "#888", dash: "dot"}},
  ], {margin: {t: 24, r: 10, b: 40, l: 55}, title: {text: "HIIRS: mean power", font: {size: 12}},
      xaxis: {title: "speed [km/h]"}, yaxis: {title: "power [W]", type: "log"}, legend: {font: {size: 10}}},
  {displaylogo: false, responsive: true});
}

// ------------------------------------------------------------------ simulation
async function simulate() {
  if (S.job) await cancel();
  $("statlin").textContent = "";
  S.progress = [];
  $("sim-progress").value = 0;
  $("sim-state").textContent = "starting…";
  try {
    const started = await api("/api/simulate", {values: S.values, road_class: $("road-class").value,
      speed: Number($("sim-speed").value), duration: Number($("sim-duration").value),
      linear: $("sim-laws").value === "linear", charge_pressure: $("sim-charge").value.trim() || null});
    showErrors([]);
    S.job = started.id;
    S.sim = null;
    showStatlin(started.statlin);
    $("cancel").disabled = false;
    poll(started.id);
  } catch (e) {
    showErrors([e.message]);
    $("sim-state").textContent = "not started";
  }
}

function showStatlin(st) {
  if (st.error) { $("statlin").textContent = `statistical linearisation: ${st.error}`; return; }
  $("statlin").textContent = `statistical linearisation (estimate, class ${st.road_class}, ${fmt(st.speed_kmh)} km/h): ` +
    `harvested ${fmt(st.harvested_power)} W, heave ${fmt(st.heave_acc_rms)} m/s^2 RMS, roll ${fmt(st.roll_acc_rms)} ` +
    `rad/s^2 RMS (${st.iterations} iterations)`;
}

async function poll(id) {
  while (S.job === id) {
    let st;
    try { st = await api(`/api/jobs/${id}`); } catch (e) { showErrors([e.message]); return; }
    if (S.job !== id) return;
    S.progress.push(st.done_s);
    $("sim-progress").value = st.total_s ? st.done_s / st.total_s : 0;
    $("sim-state").textContent = st.note && !st.done_s ? `${st.state}: ${st.note}`
      : `${st.state}: ${fmt(st.done_s, 3)} of ${fmt(st.total_s, 3)} s simulated`;
    if (st.state === "done") { S.job = null; S.lastJob = id; $("cancel").disabled = true; drawSim(st.result); return; }
    if (st.state !== "running") {
      S.job = null; $("cancel").disabled = true;
      if (st.error) showErrors([`simulation: ${st.error}`]);
      return;
    }
    await new Promise((ok) => setTimeout(ok, 200));
  }
}

async function cancel() {
  const id = S.job;
  if (!id) return;
  S.job = null;
  $("cancel").disabled = true;
  try {
    const st = await api(`/api/jobs/${id}/cancel`, {});
    $("sim-state").textContent = st.state;
  } catch (e) { showErrors([e.message]); }
}

function flatten(obj, prefix, out) {
  for (const [k, v] of Object.entries(obj)) {
    const key = prefix ? `${prefix}.${k}` : k;
    if (v !== null && typeof v === "object" && !Array.isArray(v)) flatten(v, key, out);
    else out.push([key, Array.isArray(v) ? v.map((x) => fmt(x)).join(", ") : v]);
  }
  return out;
}

function cell(v) {
  if (v !== null && typeof v === "object") {
    return Array.isArray(v) ? v.map(cell).join(", ") : Object.entries(v).map(([k, x]) => `${k} ${cell(x)}`).join(", ");
  }
  return fmt(v);
}

function table(id, pairs, units) {
  $(id).innerHTML = pairs.map(([k, v]) => `<tr><td>${k}</td><td>${cell(v)}</td><td>${(units && units[k]) || ""}</td></tr>`).join("");
}

function drawSim(res) {
  S.sim = res;
  const tr = res.traces;
  const traces = tr.series.map((s) => ({x: tr.t, y: s.values, name: `${s.name} [${s.unit}]`, type: "scatter", mode: "lines",
    yaxis: s.name.endsWith("_acc") ? "y" : s.name.startsWith("pressure[") ? "y2" : "y3",
    visible: s.name.startsWith("pressure[") && !/motor|hp|lp/.test(s.name) ? "legendonly" : true}));
  Plotly.react("plot-sim", traces, {margin: {t: 10, r: 10, b: 40, l: 60}, legend: {font: {size: 10}},
    xaxis: {title: "time [s]"}, yaxis: {title: "acceleration", domain: [0.68, 1]},
    yaxis2: {title: "pressure [Pa]", domain: [0.34, 0.64]}, yaxis3: {title: "motor", domain: [0, 0.3]}},
  {displaylogo: false, responsive: true});
  const sm = res.summary;
  table("sim-summary", Object.entries(sm.values).concat([["window [s]", sm.window_s.join(" – ")],
    ["cavitation time [s]", sm.cavitation_time_s], ["reverse rotation time [s]", sm.reverse_rotation_time_s],
    ["wall time [s]", res.run.wall_time_s]]), sm.units);
  table("sim-energy", sm.energy ? flatten(sm.energy, "", []) : [["energy balance", "not integrated"]]);
  $("sim-state").textContent = `done: ${fmt(res.run.duration_s)} s simulated in ${fmt(res.run.wall_time_s, 3)} s (${res.run.engine})`;
}

// ------------------------------------------------------------------ exports
async function download(url, body, name) {
  try {
    const r = await fetch(url, {method: "POST", headers: {"Content-Type": "application/json"}, body: JSON.stringify(body)});
    const text = await r.text();
    if (!r.ok) throw new Error(JSON.parse(text).error);
    const a = Object.assign(document.createElement("a"), {href: URL.createObjectURL(new Blob([text])), download: name});
    document.body.appendChild(a);
    a.click();
    a.remove();
  } catch (e) { showErrors([e.message]); }
}

function exportButtons() {
  for (const span of document.querySelectorAll(".exports")) {
    const view = span.dataset.view;
    for (const fmtName of ["csv", "json"]) {
      const b = Object.assign(document.createElement("button"), {type: "button", textContent: fmtName.toUpperCase()});
      b.dataset.export = `${view}.${fmtName}`;
      b.addEventListener("click", () => download(`/api/export/${view}.${fmtName}`,
        {...roadRequest(), job: S.lastJob}, `${view}.${fmtName}`));
      span.appendChild(b);
    }
  }
}

// ------------------------------------------------------------------ start
async function start() {
  const info = await api("/api/controls");
  S.info = info;
  $("design-name").textContent = info.name;
  document.title = `hiirs explore: ${info.name}`;
  buildControls(info.controls);
  $("road-class").replaceChildren(...info.road_classes.map((c) => Object.assign(document.createElement("option"),
    {value: c, textContent: c, selected: c === "B"})));
  $("speeds").value = info.speeds_kmh.join(", ");
  $("sim-duration").value = info.duration_s;
  $("circuit-img").src = "/api/circuit.svg";
  $("road-class").addEventListener("change", update);
  $("speeds").addEventListener("change", update);
  $("filter").addEventListener("input", () => {
    const q = $("filter").value.toLowerCase();
    document.querySelectorAll(".control").forEach((r) => { r.style.display = r.dataset.key.toLowerCase().includes(q) ? "" : "none"; });
  });
  $("reset-all").addEventListener("click", resetAll);
  $("export-toml").addEventListener("click", () => download("/api/export/toml", {values: S.values}, "design.toml"));
  $("simulate").addEventListener("click", simulate);
  $("cancel").addEventListener("click", cancel);
  window.addEventListener("pagehide", () => { if (S.job) navigator.sendBeacon(`/api/jobs/${S.job}/cancel`, "{}"); });
  exportButtons();
  await update();
}

start().catch((e) => showErrors([e.message]));
