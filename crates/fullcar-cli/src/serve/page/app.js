// The explorer's page: its fields come from the core's settings table (GET /api/settings),
// every number it draws from the API, which runs the same core as the `fullcar` command.
"use strict";

const explorer = {
  info: null, // GET /api/settings
  base: {}, // the car's settings, from the preset or the upload
  changes: {}, // what the fields changed over it
  road: { type: "paper-sine" },
  upload: null, // a road's file: {key: "profile_csv" | "crg", text, name}
  run: {},
  view: "run",
  last: {}, // the last answer of each view
  plots: {}, // the uPlot instances of each view
  inflight: {},
  busy: false,
  pending: false,
  updates: 0, // answers drawn, for tests to wait on
};
window.explorer = explorer;

const $ = (id) => document.getElementById(id);

function status(text) {
  $("status").textContent = text;
}

function showError(text) {
  $("error").textContent = text || "";
}

async function getJSON(path) {
  const response = await fetch(path);
  const data = await response.json();
  if (!response.ok) throw new Error(data.error);
  return data;
}

// POSTs a body for a view; a newer request of the same view cancels an older one.
async function post(path, body, view) {
  if (explorer.inflight[view]) explorer.inflight[view].abort();
  const controller = new AbortController();
  explorer.inflight[view] = controller;
  const response = await fetch(path, {
    method: "POST",
    headers: { "Content-Type": "application/json" },
    body: JSON.stringify(body),
    signal: controller.signal,
  });
  const data = await response.json();
  explorer.answered = performance.now();
  if (explorer.inflight[view] === controller) delete explorer.inflight[view];
  if (!response.ok) throw new Error(data.error);
  return data;
}

// ----- the car's fields, from the settings table -----

// The name that sets a row at every corner (a group, or a per-corner row's name without its
// digit), and the names it replaces.
function controlsOf(info) {
  const grouped = new Map();
  for (const [group, members] of Object.entries(info.groups)) {
    if (group.endsWith("_front") || group.endsWith("_rear")) continue;
    for (const m of members) if (!grouped.has(m)) grouped.set(m, group);
  }
  const seen = new Set();
  const controls = [];
  for (const s of info.settings) {
    let name = s.name;
    let members = [name];
    if (s.per_corner) {
      // `c_wnz_min`: the corners' names put the digit for the first `n`; its group sets all four.
      members = [1, 2, 3, 4].map((i) => s.name.replace("n", String(i)));
      name = Object.keys(info.groups).find((g) => grouped.get(members[0]) === g) || s.name;
    } else if (grouped.has(s.name)) {
      name = grouped.get(s.name);
      members = info.groups[name];
    }
    if (seen.has(name)) continue;
    seen.add(name);
    const replaced = new Set(members);
    for (const suffix of ["_front", "_rear"]) {
      if (info.groups[name + suffix]) replaced.add(name + suffix);
    }
    controls.push({ name, setting: s, members, replaced: [...replaced] });
  }
  return controls;
}

// Four significant digits: what a field shows is what is sent.
function round4(x) {
  return x === 0 ? 0 : Number(x.toPrecision(4));
}

// A slider's span: a quarter to four times the value on a log scale, within the allowed range;
// for a value of 0 (an element the paper's car has not), 0 to four times the typical value of
// Table 1's settings of the same unit.
function sliderSpan(control, value, info) {
  const s = control.setting;
  if (s.kind !== "number" || !isFinite(value)) return null;
  const r = s.range;
  if (value > 0) {
    const lo = Math.max(value / 4, r.above_min ? r.min * 1.0001 || value / 4 : r.min);
    const hi = Math.min(value * 4, r.max);
    if (lo > 0 && hi > lo) return { log: true, lo, hi };
  }
  if (value === 0) {
    const same = info.settings
      .filter((o) => o.section === "paper" && o.unit === s.unit && typeof o.default === "number" && o.default > 0)
      .map((o) => o.default)
      .sort((x, y) => x - y);
    if (same.length) {
      const typical = same[Math.floor(same.length / 2)];
      return { log: false, lo: Math.max(0, r.min), hi: Math.min(4 * typical, r.max) };
    }
  }
  return null;
}

function settingValue(control) {
  for (const source of [explorer.changes, explorer.base]) {
    if (control.name in source) return source[control.name];
    for (const m of control.members) if (m in source) return source[m];
  }
  const d = control.setting.default;
  return d === null || d === undefined ? "" : d;
}

function setSetting(control, value) {
  for (const name of control.replaced) {
    delete explorer.base[name];
    delete explorer.changes[name];
  }
  if (value === "" || value === null) return;
  explorer.changes[control.name] = value;
}

function buildSettings() {
  const info = explorer.info;
  const box = $("settings");
  box.textContent = "";
  const sections = new Map();
  for (const control of controlsOf(info)) {
    const s = control.setting;
    if (s.kind === "table") continue;
    if (!sections.has(s.section)) {
      const details = document.createElement("details");
      if (s.section === "paper") details.open = true;
      const summary = document.createElement("summary");
      summary.textContent = s.section_title;
      details.append(summary);
      box.append(details);
      sections.set(s.section, details);
    }
    sections.get(s.section).append(settingField(control));
  }
}

function settingField(control) {
  const s = control.setting;
  const row = document.createElement("div");
  row.className = "setting";
  row.title = s.doc;
  const label = document.createElement("label");
  label.textContent = control.name + (s.unit ? ` (${s.unit})` : "");
  label.htmlFor = `field-${control.name}`;
  row.append(label);
  const value = settingValue(control);
  if (s.kind === "word") {
    const select = document.createElement("select");
    select.id = `field-${control.name}`;
    for (const w of s.words) select.append(new Option(w, w, false, w === value));
    select.addEventListener("change", () => {
      setSetting(control, select.value);
      changed();
    });
    row.append(select);
    return row;
  }
  const number = document.createElement("input");
  number.type = "number";
  number.step = "any";
  number.id = `field-${control.name}`;
  number.value = value;
  const span = sliderSpan(control, Number(value), explorer.info);
  let slider = null;
  if (span) {
    slider = document.createElement("input");
    slider.type = "range";
    slider.min = 0;
    slider.max = 1000;
    slider.id = `slider-${control.name}`;
    slider.setAttribute("aria-label", control.name);
    const toValue = (p) =>
      round4(span.log ? span.lo * Math.pow(span.hi / span.lo, p / 1000) : span.lo + ((span.hi - span.lo) * p) / 1000);
    const toPosition = (v) =>
      span.log ? (1000 * Math.log(v / span.lo)) / Math.log(span.hi / span.lo) : (1000 * (v - span.lo)) / (span.hi - span.lo);
    slider.value = toPosition(Number(value));
    slider.addEventListener("input", () => {
      const v = toValue(Number(slider.value));
      number.value = v;
      setSetting(control, v);
      changed();
    });
    number.addEventListener("change", () => {
      if (number.value !== "") slider.value = toPosition(Number(number.value));
    });
    row.append(slider);
  }
  number.addEventListener("change", () => {
    setSetting(control, number.value === "" ? "" : Number(number.value));
    changed();
  });
  row.append(number);
  return row;
}

function car() {
  return Object.assign({}, explorer.base, explorer.changes);
}

// ----- the road and the run -----

// A road's settings from its defaults as a road file: `key = value` lines.
function roadDefaults(type) {
  const toml = explorer.info.roads.find((r) => r.name === type).toml || "";
  const settings = [];
  for (const line of toml.split("\n")) {
    const m = line.match(/^\s*([A-Za-z_0-9]+)\s*=\s*(.+?)\s*$/);
    if (!m || m[1] === "type" || m[1] === "file") continue;
    let value = m[2];
    if (value.startsWith('"')) value = JSON.parse(value);
    settings.push([m[1], value]);
  }
  return settings;
}

function typed(text) {
  const t = String(text).trim();
  return t !== "" && !isNaN(Number(t)) ? Number(t) : t;
}

function buildRoad() {
  const type = $("road-type").value;
  explorer.road = { type };
  explorer.upload = null;
  const box = $("road-settings");
  box.textContent = "";
  for (const [key, value] of roadDefaults(type)) {
    const row = document.createElement("div");
    row.className = "setting";
    const label = document.createElement("label");
    label.textContent = key;
    label.htmlFor = `road-${key}`;
    const input = document.createElement("input");
    input.id = `road-${key}`;
    input.value = value;
    input.addEventListener("change", () => {
      if (input.value.trim() === "") delete explorer.road[key];
      else explorer.road[key] = typed(input.value);
      changed();
    });
    row.append(label, input);
    box.append(row);
  }
  const upload = type === "measured" || type === "crg";
  $("road-upload").hidden = !upload;
  $("road-file").value = "";
}

function buildRun() {
  const box = $("run-settings");
  const run = explorer.info.run;
  explorer.run = { speed: run.speed, duration: run.duration, dt: run.dt };
  const fields = [
    ["speed", "m/s", 1, 50, 0.1],
    ["duration", "s", null],
    ["dt", "s", null],
  ];
  for (const [key, unit, lo, hi, step] of fields) {
    const row = document.createElement("div");
    row.className = "setting";
    const label = document.createElement("label");
    label.textContent = `${key} (${unit})`;
    label.htmlFor = `run-${key}`;
    row.append(label);
    const number = document.createElement("input");
    number.type = "number";
    number.step = "any";
    number.id = `run-${key}`;
    number.value = explorer.run[key];
    if (lo !== null) {
      const slider = document.createElement("input");
      slider.type = "range";
      Object.assign(slider, { min: lo, max: hi, step, value: explorer.run[key] });
      slider.id = `slider-run-${key}`;
      slider.setAttribute("aria-label", key);
      slider.addEventListener("input", () => {
        number.value = slider.value;
        explorer.run[key] = Number(slider.value);
        changed();
      });
      number.addEventListener("change", () => (slider.value = number.value));
      row.append(slider);
    }
    number.addEventListener("change", () => {
      explorer.run[key] = Number(number.value);
      changed();
    });
    row.append(number);
    box.append(row);
  }
}

function roadBody() {
  const road = Object.assign({}, explorer.road);
  if (explorer.upload) {
    road[explorer.upload.key] = explorer.upload.text;
    if (explorer.upload.key === "crg") road.crg_name = explorer.upload.name;
  }
  return road;
}

// ----- plots -----

const COLOURS = ["#1f5fa8", "#c0392b", "#2e8b57", "#b8860b", "#6a3d9a", "#444"];

function plot(view, index, title, xLabel, yLabel, x, series, options = {}) {
  const box = $(`${view}-plots`);
  explorer.plots[view] = explorer.plots[view] || [];
  // Two plots a row on a wide screen, one on a narrow one.
  const columns = box.clientWidth > 1000 ? 2 : 1;
  const width = Math.max(320, Math.floor((box.clientWidth - 12 * (columns - 1)) / columns) - 4);
  box.style.gridTemplateColumns = `repeat(${columns}, 1fr)`;
  const data = [x, ...series.map((s) => s.y)];
  const existing = explorer.plots[view][index];
  if (existing && existing.series.length === series.length + 1 && existing.title === title) {
    existing.setData(data);
    return existing;
  }
  if (existing) existing.destroy();
  const chart = new uPlot(
    {
      title,
      width,
      height: options.height || 220,
      scales: { x: { time: false, distr: options.logX ? 3 : 1 }, y: { distr: options.logY ? 3 : 1 } },
      // A log axis labelled at its decades only, 1e-4 rather than 0.0001 (or uPlot's 0).
      axes: [{ label: xLabel }, options.logY ? { label: yLabel, size: 70, values: (u, ticks) => ticks.map(decade) } : { label: yLabel, size: 70 }],
      series: [{ label: xLabel }, ...series.map((s, i) => ({ label: s.label, stroke: COLOURS[i % COLOURS.length], width: 1.5 }))],
    },
    data,
    box
  );
  explorer.plots[view][index] = chart;
  return chart;
}

function decade(t) {
  const e = Math.log10(t);
  if (!isFinite(e) || Math.abs(e - Math.round(e)) > 1e-9) return "";
  const k = Math.round(e);
  return k >= -2 && k <= 4 ? String(Number((10 ** k).toPrecision(1))) : `1e${k}`;
}

function clearPlots(view) {
  for (const chart of explorer.plots[view] || []) chart.destroy();
  explorer.plots[view] = [];
  $(`${view}-plots`).textContent = "";
}

function number(x, digits = 4) {
  if (x === null || x === undefined) return "–";
  if (typeof x !== "number") return String(x);
  if (x === 0) return "0";
  return Math.abs(x) >= 1e-3 && Math.abs(x) < 1e5 ? String(Number(x.toPrecision(digits))) : x.toExponential(digits - 1);
}

// ----- the views -----

const RUN_SIGNALS = [
  "t", "a_wz", "a_wy", "r_dz_ddot", "r_dy_ddot", "r_cz_ddot", "r_dz", "r_cz", "r_1",
  "tyre_load_w1", "tyre_load_w2", "tyre_load_w3", "tyre_load_w4", "theta_cy", "theta_cx",
];

function runBody() {
  return {
    car: car(),
    road: roadBody(),
    speed: explorer.run.speed,
    duration: explorer.run.duration,
    dt: explorer.run.dt,
    signals: RUN_SIGNALS,
  };
}

const views = {
  async run() {
    const a = await post("/api/simulate", runBody(), "run");
    const h = a.history;
    plot("run", 0, "Seat accelerations", "t (s)", "m/s²", h.t, [
      { label: "r_dz_ddot", y: h.r_dz_ddot },
      { label: "r_dy_ddot", y: h.r_dy_ddot },
      { label: "a_wz (Wk)", y: h.a_wz },
      { label: "a_wy (Wd)", y: h.a_wy },
    ]);
    plot("run", 1, "Body vertical acceleration", "t (s)", "m/s²", h.t, [{ label: "r_cz_ddot", y: h.r_cz_ddot }]);
    plot("run", 2, "Dynamic tyre loads", "t (s)", "N", h.t, [1, 2, 3, 4].map((w) => ({ label: `tyre_load_w${w}`, y: h[`tyre_load_w${w}`] })));
    plot("run", 3, "Displacements", "t (s)", "m", h.t, [
      { label: "r_dz (seat)", y: h.r_dz },
      { label: "r_cz (body)", y: h.r_cz },
      { label: "r_1 (road, wheel 1)", y: h.r_1 },
    ]);
    plot("run", 4, "Pitch and roll", "t (s)", "rad", h.t, [
      { label: "theta_cy", y: h.theta_cy },
      { label: "theta_cx", y: h.theta_cx },
    ]);
    const c = a.columns;
    const rows = [
      ["max |r_dz_ddot| (seat)", c.max_abs_r_dz_ddot, "m/s²", "peak-seat-z"],
      ["max |r_dy_ddot| (seat)", c.max_abs_r_dy_ddot, "m/s²"],
      ["max |r_cz_ddot| (body)", c.max_abs_r_cz_ddot, "m/s²"],
      ["a_v (ISO 2631-1)", a.comfort && a.comfort.a_v, "m/s²", "a-v"],
      ["comfort", a.comfort && a.comfort.band, ""],
      ["max dynamic tyre load", a.road_holding && Math.max(...a.road_holding.peak_dynamic_load_n), "N"],
      ["wheels leave the road", a.road_holding && a.road_holding.leaves_road ? `wheel ${a.road_holding.leaves_road.wheel} at ${number(a.road_holding.leaves_road.time_s)} s` : "no", ""],
    ];
    const table = $("run-metrics");
    table.textContent = "";
    for (const [name, value, unit, id] of rows) {
      const cell = document.createElement("div");
      const strong = document.createElement("strong");
      strong.textContent = number(value);
      if (id) strong.id = id;
      cell.append(`${name}: `, strong, unit ? ` ${unit}` : "");
      table.append(cell);
    }
    const warnings = $("run-warnings");
    warnings.textContent = "";
    for (const w of a.warnings) {
      const li = document.createElement("li");
      li.textContent = w;
      warnings.append(li);
    }
    return { command: a.run.command, toml: a.car_toml };
  },

  async sweep() {
    const body = runBody();
    delete body.signals;
    delete body.speed;
    Object.assign(body, { param: "speed", from: 3, to: 50, step: 0.1, outputs: ["peaks"] });
    const a = await post("/api/sweep", body, "sweep");
    const column = (name) => a.rows.map((r) => r[a.columns.indexOf(name)]);
    const v = column("speed");
    plot("sweep", 0, "Peak accelerations against speed", "v (m/s)", "m/s²", v, [
      { label: "max |r_dz_ddot| (seat)", y: column("max_abs_r_dz_ddot") },
      { label: "max |r_cz_ddot| (body)", y: column("max_abs_r_cz_ddot") },
    ]);
    plot("sweep", 1, "Peak displacements against speed", "v (m/s)", "m", v, [
      { label: "max |r_dz| (seat)", y: column("max_abs_r_dz") },
      { label: "max |r_cz| (body)", y: column("max_abs_r_cz") },
    ]);
    return { command: a.run.command, toml: a.car_toml };
  },

  async tradeoff() {
    const name = $("tradeoff-param").value;
    const control = controlsOf(explorer.info).find((c) => c.name === name);
    const centre = Number(settingValue(control));
    const values = [];
    for (let i = -4; i <= 4; i++) values.push(round4(centre * Math.pow(2, i / 2)));
    const body = runBody();
    delete body.signals;
    const c = Object.assign({}, body.car);
    for (const m of control.replaced) delete c[m];
    Object.assign(body, { car: c, param: name, values, outputs: ["comfort", "road-holding"] });
    const a = await post("/api/sweep", body, "tradeoff");
    const column = (n) => a.rows.map((r) => r[a.columns.indexOf(n)]);
    const loads = a.rows.map((r) => {
      let sum = 0;
      for (let w = 1; w <= 4; w++) sum += r[a.columns.indexOf(`tyre_load_rms_w${w}`)];
      return sum / 4;
    });
    scatter($("tradeoff-plots"), loads, column("a_v"), values, name, control.setting.unit, centre);
    explorer.last.tradeoffPoints = { loads, a_v: column("a_v"), values };
    return { command: a.run.command, toml: a.car_toml };
  },

  async modes() {
    const a = await post("/api/modes", { car: car() }, "modes");
    const table = $("modes-table");
    table.textContent = "";
    const head = table.insertRow();
    for (const h of ["", "f (Hz)", "v = 2λf (m/s)", "what moves (undamped modes: click one to draw it)"]) {
      const th = document.createElement("th");
      th.textContent = h;
      head.append(th);
    }
    const undamped = a.modes.filter((m) => m.kind === "undamped");
    undamped.forEach((m, i) => {
      const row = table.insertRow();
      row.dataset.index = i;
      for (const text of [m.number, number(m.frequency_hz), number(m.resonant_speed_m_per_s), m.label]) {
        row.insertCell().textContent = text;
      }
      row.addEventListener("click", () => animate(a, i));
    });
    // The damped modes, as `fullcar modes` lists them: frequency and damping ratio.
    const damped = $("modes-damped");
    damped.textContent = "Damped: " + a.modes
      .filter((m) => m.kind === "damped" && m.character === "oscillatory")
      .map((m) => `${number(m.frequency_hz)} Hz (ζ ${number(m.damping_ratio, 2)})`)
      .join(", ");
    // The first elastic mode unless one was chosen (the first is the lateral drift, rigid).
    const first = Math.max(0, undamped.findIndex((m) => m.character !== "rigid"));
    animate(a, explorer.modeIndex !== undefined && explorer.modeIndex < undamped.length ? explorer.modeIndex : first);
    return { command: a.command, toml: a.car_toml };
  },

  async frf() {
    const body = {
      car: car(),
      response: $("frf-response").value,
      input: $("frf-input").value,
      points: 300,
    };
    if (body.input === "paper-road") body.speed = explorer.run.speed;
    const a = await post("/api/frf", body, "frf");
    const f = a.columns.f_hz;
    plot("frf", 0, `|H| of ${a.response} to ${a.input}`, "f (Hz)", `(${a.unit})/m`, f, [{ label: "|H|", y: a.columns.magnitude }], { logX: true, logY: true });
    plot("frf", 1, "Phase, unwrapped", "f (Hz)", "°", f, [{ label: "phase", y: a.columns.phase_deg }], { logX: true });
    return { command: a.command, toml: a.car_toml };
  },

  async spectral() {
    const random = ["iso8608", "measured"].includes(explorer.road.type);
    const body = { car: car(), road: random ? roadBody() : { type: "iso8608" }, speed: explorer.run.speed };
    const a = await post("/api/spectral", body, "spectral");
    // Eight decades below each panel's peak are drawn, as `fullcar spectral --psd` draws them:
    // the notches of the rear wheels' delay reach far lower.
    const clip = (series) => {
      const peak = Math.max(...series.flatMap((s) => s.y.filter((v) => isFinite(v))));
      return series.map((s) => ({ label: s.label, y: s.y.map((v) => (v < peak * 1e-8 ? null : v)) }));
    };
    const p = a.psd;
    $("spectral-road").textContent = `On ${a.road} at ${a.speed} m/s; the band in time ${number(a.band_hz[0])} to ${number(a.band_hz[1])} Hz.`;
    plot("spectral", 0, "The seat's accelerations", "f (Hz)", "PSD ((m/s²)²/Hz)", p.f_hz, clip([
      { label: "r_dz_ddot", y: p.r_dz_ddot_psd },
      { label: "a_wz (Wk)", y: p.a_wz_psd },
      { label: "r_dy_ddot", y: p.r_dy_ddot_psd },
      { label: "a_wy (Wd)", y: p.a_wy_psd },
    ]), { logX: true, logY: true });
    plot("spectral", 1, "The tyres' dynamic loads", "f (Hz)", "PSD (N²/Hz)", p.f_hz,
      clip([1, 2, 3, 4].map((w) => ({ label: `wheel ${w}`, y: p[`tyre_load_w${w}_psd`] }))), { logX: true, logY: true });
    const c = a.columns;
    const box = $("spectral-metrics");
    box.textContent = "";
    for (const [name, unit] of [["a_wz_rms", "m/s²"], ["a_wy_rms", "m/s²"], ["a_v", "m/s²"], ["tyre_load_rms_w1", "N"], ["tyre_load_rms_w3", "N"], ["deflection_rms_w1", "m"]]) {
      const cell = document.createElement("div");
      const strong = document.createElement("strong");
      strong.textContent = number(c[name]);
      cell.append(`${name}: `, strong, ` ${unit}`);
      box.append(cell);
    }
    return { command: a.command, toml: a.car_toml };
  },
};

// Comfort against road holding: one point per value of the setting, the car's own ringed.
function scatter(box, x, y, labels, name, unit, centre) {
  box.textContent = "";
  const canvas = document.createElement("canvas");
  canvas.width = Math.max(360, box.clientWidth - 10);
  canvas.height = 380;
  canvas.id = "tradeoff-canvas";
  box.append(canvas);
  const g = canvas.getContext("2d");
  const pad = { l: 80, r: 20, t: 30, b: 50 };
  const finite = (v) => v.filter((z) => isFinite(z));
  // The data's span with a margin of 8 % on each side.
  const span = (v) => {
    const [lo, hi] = [Math.min(...finite(v)), Math.max(...finite(v))];
    const m = 0.08 * (hi - lo || Math.abs(lo) || 1);
    return [lo - m, hi + m];
  };
  const [x0, x1] = span(x);
  const [y0, y1] = span(y);
  const sx = (v) => pad.l + ((v - x0) / (x1 - x0 || 1)) * (canvas.width - pad.l - pad.r);
  const sy = (v) => canvas.height - pad.b - ((v - y0) / (y1 - y0 || 1)) * (canvas.height - pad.t - pad.b);
  g.font = "12px sans-serif";
  g.strokeStyle = "#888";
  g.strokeRect(pad.l, pad.t, canvas.width - pad.l - pad.r, canvas.height - pad.t - pad.b);
  g.fillStyle = "#222";
  g.fillText(`${name} from ${number(labels[0])} to ${number(labels[labels.length - 1])} ${unit}`, pad.l, 18);
  g.fillText("r.m.s. dynamic tyre load, mean of the wheels (N)", pad.l, canvas.height - 12);
  g.save();
  g.translate(14, canvas.height / 2 + 30);
  g.rotate(-Math.PI / 2);
  g.fillText("a_v (m/s²)", 0, 0);
  g.restore();
  // Five ticks on each axis.
  g.strokeStyle = "#e4e4e4";
  for (let k = 0; k <= 4; k++) {
    const xv = x0 + ((x1 - x0) * k) / 4;
    const yv = y0 + ((y1 - y0) * k) / 4;
    g.beginPath();
    g.moveTo(sx(xv), pad.t);
    g.lineTo(sx(xv), canvas.height - pad.b);
    g.moveTo(pad.l, sy(yv));
    g.lineTo(canvas.width - pad.r, sy(yv));
    g.stroke();
    g.fillText(number(xv, 3), sx(xv) - 14, canvas.height - pad.b + 16);
    g.fillText(number(yv, 3), 30, sy(yv) + 4);
  }
  g.strokeStyle = COLOURS[0];
  g.beginPath();
  x.forEach((xi, i) => (i ? g.lineTo(sx(xi), sy(y[i])) : g.moveTo(sx(xi), sy(y[i]))));
  g.stroke();
  x.forEach((xi, i) => {
    g.fillStyle = COLOURS[0];
    g.beginPath();
    g.arc(sx(xi), sy(y[i]), 4, 0, 2 * Math.PI);
    g.fill();
    if (labels[i] === round4(centre)) {
      g.strokeStyle = COLOURS[1];
      g.beginPath();
      g.arc(sx(xi), sy(y[i]), 8, 0, 2 * Math.PI);
      g.stroke();
      g.strokeStyle = COLOURS[0];
    }
    g.fillStyle = "#555";
    g.fillText(number(labels[i], 3), sx(xi) + 6, sy(y[i]) - 6);
  });
}

// The selected mode's shape, drawn moving: a side view and a front view of the car.
function animate(answer, index) {
  explorer.modeIndex = index;
  for (const row of $("modes-table").rows) row.classList.toggle("selected", row.dataset.index === String(index));
  const shape = answer.shapes[index];
  const q = Object.fromEntries(answer.coordinates.map((name, i) => [name, shape[i]]));
  const g = answer.geometry;
  const canvas = $("mode-canvas");
  const ctx = canvas.getContext("2d");
  if (explorer.animation) cancelAnimationFrame(explorer.animation);
  const start = performance.now();
  const frequency = answer.modes.filter((m) => m.kind === "undamped")[index].frequency_hz;
  // Drawn at a fixed pace (one cycle a second), whatever the mode's frequency.
  const frame = (now) => {
    const phase = Math.sin((2 * Math.PI * (now - start)) / 1000);
    draw(ctx, canvas, q, g, phase, frequency);
    explorer.animation = requestAnimationFrame(frame);
  };
  explorer.animation = requestAnimationFrame(frame);
}

function draw(ctx, canvas, q, g, phase, frequency) {
  const w = canvas.width / 2;
  const h = canvas.height;
  ctx.clearRect(0, 0, canvas.width, h);
  ctx.font = "12px sans-serif";
  ctx.fillStyle = "#222";
  ctx.fillText(`side view (front to the right)   ${number(frequency)} Hz`, 10, 16);
  ctx.fillText("front view (the car's left to the right)", w + 10, 16);
  const span = Math.max(g.a + g.b, g.c + g.d) * 1.3;
  const scale = (w - 30) / span;
  const amplitude = 0.12 * span; // the largest coordinate drawn at 12 % of the car
  const z = (name) => amplitude * phase * (q[name] || 0);
  const ground = h - 40;
  const body = ground - 1.1 * scale;
  // Side view: x forward to the right; the body's height at x is r_cz − x θ_cy.
  const x0 = w / 2;
  const sideX = (x) => x0 + x * scale;
  const line = (points, colour, width = 3) => {
    ctx.strokeStyle = colour;
    ctx.lineWidth = width;
    ctx.beginPath();
    points.forEach(([x, y], i) => (i ? ctx.lineTo(x, y) : ctx.moveTo(x, y)));
    ctx.stroke();
  };
  const bodyAt = (x) => z("r_cz") - amplitude * phase * x * (q.theta_cy || 0);
  line([[sideX(-g.b), body - bodyAt(-g.b) * scale], [sideX(g.a), body - bodyAt(g.a) * scale]], "#1f5fa8", 6);
  for (const [x, wheel] of [[g.a, "r_w1z"], [-g.b, "r_w3z"]]) {
    const y = ground - 0.35 * scale - z(wheel) * scale;
    ctx.strokeStyle = "#333";
    ctx.lineWidth = 3;
    ctx.beginPath();
    ctx.arc(sideX(x), y, 0.3 * scale, 0, 2 * Math.PI);
    ctx.stroke();
    line([[sideX(x), y], [sideX(x), body - bodyAt(x) * scale]], "#999", 1.5);
  }
  const seat = body - 0.35 * scale - z("r_dz") * scale;
  line([[sideX(g.e) - 10, seat], [sideX(g.e) + 10, seat]], "#c0392b", 5);
  line([[sideX(g.e), seat], [sideX(g.e), body - bodyAt(g.e) * scale]], "#c0392b", 1);
  line([[10, ground], [w - 10, ground]], "#bbb", 1);
  // Front view: the car's y (to its left) to the right; the body's height at y is r_cz + y θ_cx,
  // its lateral place r_cy (the roll about the centre of mass drawn as a tilt).
  const fx = (y) => w + w / 2 + y * scale;
  const roll = (y) => z("r_cz") + amplitude * phase * y * (q.theta_cx || 0);
  const lateral = z("r_cy") * scale;
  line([[fx(-g.c) + lateral, body - roll(-g.c) * scale], [fx(g.d) + lateral, body - roll(g.d) * scale]], "#1f5fa8", 6);
  for (const [y, wz, wy] of [[-g.c, "r_w1z", "r_w1y"], [g.d, "r_w2z", "r_w2y"]]) {
    const top = ground - 0.6 * scale - z(wz) * scale;
    const x = fx(y) + z(wy) * scale;
    line([[x, top], [x, ground - z(wz) * scale]], "#333", 10);
    line([[x, top], [fx(y) + lateral, body - roll(y) * scale]], "#999", 1.5);
  }
  const seatX = fx(g.f) + z("r_dy") * scale;
  const seatY = body - 0.35 * scale - z("r_dz") * scale;
  line([[seatX - 10, seatY], [seatX + 10, seatY]], "#c0392b", 5);
  line([[w + 10, ground], [2 * w - 10, ground]], "#bbb", 1);
}

// ----- updates -----

// A change is sent at once when no request is under way, else as soon as it ends (the
// latest state, once): a slider dragged is answered as fast as the server runs.
function changed() {
  explorer.pending = true;
  if (!explorer.busy) pump();
}

async function pump() {
  explorer.busy = true;
  while (explorer.pending) {
    explorer.pending = false;
    await update();
  }
  explorer.busy = false;
}

async function update() {
  const view = explorer.view;
  const started = performance.now();
  status("computing…");
  try {
    const shown = await views[view]();
    explorer.last[view] = shown;
    $("command").textContent = shown.command || "";
    $("car-toml").textContent = shown.toml || "";
    showError("");
    explorer.latency = performance.now() - started;
    // Where the time went: the request and its answer read, then the drawing.
    explorer.phases = { answer: explorer.answered - started, draw: performance.now() - explorer.answered };
    status(`${view}: ${Math.round(explorer.latency)} ms`);
    explorer.updates += 1;
  } catch (error) {
    if (error.name === "AbortError") return;
    showError(error.message);
    status("");
    explorer.updates += 1;
  }
}

function showView(view) {
  explorer.view = view;
  for (const button of document.querySelectorAll("#tabs button")) button.classList.toggle("active", button.dataset.view === view);
  for (const section of document.querySelectorAll(".view")) section.hidden = section.id !== `view-${view}`;
  changed();
}

async function loadCar(body) {
  const a = await post("/api/car", body, "car");
  explorer.base = a.settings;
  explorer.changes = {};
  buildSettings();
  $("car-errors").textContent = "";
  changed();
}

async function start() {
  const info = await getJSON("/api/settings");
  explorer.info = info;
  $("version").textContent = info.version;
  const preset = $("car-preset");
  preset.append(new Option("Table 1 (the paper's car)", ""));
  for (const name of Object.keys(info.examples)) preset.append(new Option(`examples/${name}`, name));
  preset.addEventListener("change", () => {
    const toml = preset.value ? info.examples[preset.value] : "";
    loadCar({ car: toml }).catch((e) => ($("car-errors").textContent = e.message));
  });
  $("car-file").addEventListener("change", async () => {
    const file = $("car-file").files[0];
    if (!file) return;
    try {
      await loadCar({ car: await file.text() });
    } catch (e) {
      $("car-errors").textContent = `${file.name}: ${e.message}`;
    }
  });
  const roadType = $("road-type");
  for (const { name } of info.roads) roadType.append(new Option(name, name));
  roadType.addEventListener("change", () => {
    buildRoad();
    changed();
  });
  $("road-file").addEventListener("change", async () => {
    const file = $("road-file").files[0];
    if (!file) return;
    explorer.upload = { key: roadType.value === "crg" ? "crg" : "profile_csv", text: await file.text(), name: file.name };
    changed();
  });
  for (const r of info.frf_responses) $("frf-response").append(new Option(r, r, false, r === "r_dz_ddot"));
  for (const [name] of info.frf_inputs) $("frf-input").append(new Option(name, name));
  for (const c of controlsOf(info)) {
    if (c.setting.section === "paper" && c.setting.kind === "number" && /N/.test(c.setting.unit)) {
      $("tradeoff-param").append(new Option(c.name, c.name, false, c.name === "c_wz"));
    }
  }
  $("tradeoff-param").addEventListener("change", changed);
  $("frf-response").addEventListener("change", changed);
  $("frf-input").addEventListener("change", changed);
  for (const button of document.querySelectorAll("#tabs button")) button.addEventListener("click", () => showView(button.dataset.view));
  buildSettings();
  buildRoad();
  buildRun();
  changed();
}

start().catch((error) => showError(`the explorer could not start: ${error.message}`));
