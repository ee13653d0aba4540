// The report page: reads the document in #ehtm-data and draws it. Tables
// sort by a click on a heading; the rows' check boxes show and hide a row in
// every plot and in the animation; the animation draws each row's arm from
// the geometry the document holds per frame (nothing is computed here but
// the view's rotation).
"use strict";
const D = JSON.parse(document.getElementById("ehtm-data").textContent);
const shown = new Set();
const plotDivs = [];
const ui = (id) => document.getElementById(id);

function show(id) { ui(id).classList.remove("hidden"); }

function cellText(v) {
  if (v === null || v === undefined) return "";
  return typeof v === "number" ? String(Number(v.toPrecision(6))) : v;
}

function makeTable(spec) {
  const wrap = document.createElement("div");
  const h = document.createElement("h2");
  h.textContent = spec.title;
  wrap.appendChild(h);
  const table = document.createElement("table");
  table.className = "data";
  const head = table.createTHead().insertRow();
  const body = table.createTBody();
  spec.columns.forEach((c, i) => {
    const th = document.createElement("th");
    th.textContent = c;
    th.addEventListener("click", () => sortTable(table, i, th));
    head.appendChild(th);
  });
  for (const row of spec.rows) {
    const tr = body.insertRow();
    row.forEach((v) => {
      const td = tr.insertCell();
      td.textContent = cellText(v);
      if (typeof v !== "number") td.className = "text";
    });
  }
  wrap.appendChild(table);
  return wrap;
}

function sortTable(table, column, th) {
  const up = !th.classList.contains("sorted-up");
  for (const other of table.tHead.rows[0].cells) other.classList.remove("sorted-up", "sorted-down");
  th.classList.add(up ? "sorted-up" : "sorted-down");
  const body = table.tBodies[0];
  const rows = Array.from(body.rows);
  const key = (tr) => {
    const text = tr.cells[column].textContent;
    const x = parseFloat(text);
    return text === "" ? null : (isNaN(x) ? text : x);
  };
  rows.sort((a, b) => {
    const x = key(a), y = key(b);
    if (x === null) return 1;
    if (y === null) return -1;
    const c = typeof x === "number" && typeof y === "number" ? x - y : String(x).localeCompare(String(y));
    return up ? c : -c;
  });
  for (const r of rows) body.appendChild(r);
}

// Row toggles ---------------------------------------------------------------

function rowNames() {
  const names = [];
  if (D.series) for (const r of D.series.rows) names.push(r.name);
  if (D.animation) for (const p of D.animation.panels) if (!names.includes(p.name)) names.push(p.name);
  return names;
}

function buildRowToggles() {
  const names = rowNames();
  if (names.length === 0) return;
  show("rows-section");
  for (const name of names) {
    shown.add(name);
    const label = document.createElement("label");
    const box = document.createElement("input");
    box.type = "checkbox";
    box.checked = true;
    box.dataset.row = name;
    box.addEventListener("change", () => {
      if (box.checked) shown.add(name); else shown.delete(name);
      applyRows();
    });
    label.appendChild(box);
    label.appendChild(document.createTextNode(" " + name));
    ui("row-toggles").appendChild(label);
  }
  const setAll = (on) => {
    for (const box of ui("row-toggles").querySelectorAll("input")) {
      box.checked = on;
      if (on) shown.add(box.dataset.row); else shown.delete(box.dataset.row);
    }
    applyRows();
  };
  ui("rows-all").addEventListener("click", () => setAll(true));
  ui("rows-none").addEventListener("click", () => setAll(false));
}

function applyRows() {
  for (const div of plotDivs) {
    Plotly.restyle(div, { visible: div.data.map((t) => (t.meta === "reference" || shown.has(t.meta)) ? true : false) });
  }
  for (const svg of document.querySelectorAll(".arm-panel")) {
    svg.classList.toggle("hidden", !shown.has(svg.dataset.row));
  }
}

// Plots over time -------------------------------------------------------------

function seriesTraces(plot) {
  const S = D.series;
  const column = plot.column || (ui("muscle").value + plot.per_muscle_suffix);
  const traces = [];
  if (plot.reference && S.reference) {
    traces.push({ x: S.reference.t_s, y: S.reference.value, name: S.reference.name, meta: "reference",
                  mode: "lines", line: { color: "black", dash: "dash", width: 2 } });
  }
  for (const r of S.rows) {
    traces.push({ x: r.t_s, y: r.columns[column] || [], name: r.name, meta: r.name, mode: "lines",
                  line: { width: 1.5 }, visible: shown.has(r.name) });
  }
  return traces;
}

function plotLayout(title, xLabel, yLabel) {
  return { title: { text: title }, margin: { t: 40, r: 10, b: 45, l: 60 },
           xaxis: { title: { text: xLabel } }, yaxis: { title: { text: yLabel } },
           legend: { font: { size: 10 } } };
}

const plotConfig = { displaylogo: false, responsive: true };

function buildSeriesPlots() {
  const S = D.series;
  if (!S || S.rows.length === 0) return;
  show("plots-section");
  const select = ui("muscle");
  for (const m of S.muscles || []) {
    const o = document.createElement("option");
    o.value = o.textContent = m;
    select.appendChild(o);
  }
  if (!S.muscles || S.muscles.length === 0) select.parentElement.classList.add("hidden");
  S.plots.forEach((plot, i) => {
    const div = document.createElement("div");
    div.className = "plot";
    div.id = "plot-" + i;
    div.dataset.column = plot.column || plot.per_muscle_suffix;
    ui("plots").appendChild(div);
    const title = () => plot.title + (plot.column ? "" : " (" + select.value + ")");
    Plotly.newPlot(div, seriesTraces(plot), plotLayout(title(), "t [s]", plot.y_label), plotConfig);
    plotDivs.push(div);
    if (!plot.column) {
      select.addEventListener("change", () => {
        Plotly.react(div, seriesTraces(plot), plotLayout(title(), "t [s]", plot.y_label), plotConfig);
      });
    }
  });
}

function buildFigures() {
  if (!D.figures || D.figures.length === 0) return;
  show("figures-section");
  D.figures.forEach((f, i) => {
    const div = document.createElement("div");
    div.className = "plot";
    div.id = "figure-" + i;
    ui("figures").appendChild(div);
    const layout = Object.assign(plotLayout(f.title, f.x_label || "", f.y_label || ""), f.layout || {});
    Plotly.newPlot(div, f.data, layout, plotConfig);
  });
}

// The arm moving --------------------------------------------------------------

const VIRIDIS = [[68, 1, 84], [59, 82, 139], [33, 145, 140], [94, 201, 98], [253, 231, 37]];
function colourOf(x) {
  const f = (Number.isFinite(x) ? Math.min(Math.max(x, 0), 1) : 0) * (VIRIDIS.length - 1);
  const i = Math.min(Math.floor(f), VIRIDIS.length - 2), w = f - i;
  const c = VIRIDIS[i].map((a, k) => Math.round(a + w * (VIRIDIS[i + 1][k] - a)));
  return "rgb(" + c.join(",") + ")";
}

const SVG = "http://www.w3.org/2000/svg";
const anim = { frame: 0, playing: false, last: null, t: 0 };

function project(x, y, z) {
  const az = ui("azimuth").value * Math.PI / 180, el = ui("elevation").value * Math.PI / 180;
  const X = x * Math.cos(az) + z * Math.sin(az);
  const Z = -x * Math.sin(az) + z * Math.cos(az);
  const Y = y * Math.cos(el) - Z * Math.sin(el);
  return [X, -Y];
}

function pointsAttr(flat) {
  const out = [];
  for (let k = 0; k + 2 < flat.length; k += 3) {
    const p = project(flat[k], flat[k + 1], flat[k + 2]);
    out.push(p[0].toFixed(2) + "," + p[1].toFixed(2));
  }
  return out.join(" ");
}

function buildAnimation() {
  const A = D.animation;
  if (!A || A.panels.length === 0 || A.t_s.length === 0) return;
  show("animation-section");
  ui("animation-note").textContent = A.note || "";
  const slider = ui("time-slider");
  slider.min = A.t_s[0];
  slider.max = A.t_s[A.t_s.length - 1];
  slider.step = A.t_s.length > 1 ? (A.t_s[1] - A.t_s[0]) : 1;
  for (const c of A.colour) {
    const o = document.createElement("option");
    o.value = c.key;
    o.textContent = c.label;
    ui("colour-by").appendChild(o);
  }
  ui("colour-bar").style.background = "linear-gradient(to right," + VIRIDIS.map((c) => "rgb(" + c.join(",") + ")").join(",") + ")";
  for (const panel of A.panels) {
    const svg = document.createElementNS(SVG, "svg");
    svg.classList.add("arm-panel");
    svg.dataset.row = panel.name;
    svg.setAttribute("viewBox", [-panel.radius_mm, -panel.radius_mm, 2 * panel.radius_mm, 2 * panel.radius_mm].join(" "));
    const title = document.createElementNS(SVG, "text");
    title.setAttribute("x", -panel.radius_mm + 4);
    title.setAttribute("y", -panel.radius_mm + panel.radius_mm / 8);
    title.setAttribute("font-size", panel.radius_mm / 10);
    title.textContent = panel.name;
    svg.appendChild(title);
    const polyline = (kind, name, width) => {
      const line = document.createElementNS(SVG, "polyline");
      line.classList.add(kind);
      line.dataset.name = name;
      line.style.strokeWidth = width;
      const tip = document.createElementNS(SVG, "title");
      tip.textContent = name;
      line.appendChild(tip);
      svg.appendChild(line);
    };
    panel.bodies.forEach((name) => polyline("body", name, panel.radius_mm / 30));
    A.muscles.forEach((name) => polyline("muscle", name, panel.radius_mm / 120));
    ui("panels").appendChild(svg);
    panel.svg = svg;
  }
  slider.addEventListener("input", () => { anim.playing = false; ui("play").textContent = "play"; setTime(parseFloat(slider.value)); });
  for (const id of ["colour-by", "azimuth", "elevation"]) ui(id).addEventListener("input", () => draw());
  ui("colour-by").addEventListener("change", () => draw());
  ui("play").addEventListener("click", () => {
    anim.playing = !anim.playing;
    ui("play").textContent = anim.playing ? "pause" : "play";
    anim.last = null;
    if (anim.playing) requestAnimationFrame(tick);
  });
  setTime(A.t_s[0]);
}

function frameAt(t) {
  const T = D.animation.t_s;
  let lo = 0, hi = T.length - 1;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (T[mid] <= t) lo = mid; else hi = mid;
  }
  return Math.abs(T[hi] - t) < Math.abs(T[lo] - t) ? hi : lo;
}

function setTime(t) {
  anim.t = t;
  anim.frame = frameAt(t);
  draw();
}

function draw() {
  const A = D.animation;
  const i = anim.frame;
  const colour = A.colour.find((c) => c.key === ui("colour-by").value) || A.colour[0];
  ui("colour-range").textContent = " 0 to " + colour.max + " " + (colour.unit || "");
  ui("time-label").textContent = A.t_s[i].toFixed(3) + " s";
  ui("time-slider").value = A.t_s[i];
  for (const panel of A.panels) {
    const f = panel.frames[i];
    const bodies = panel.svg.querySelectorAll(".body");
    bodies.forEach((line, k) => line.setAttribute("points", pointsAttr(f.b[k])));
    const muscles = panel.svg.querySelectorAll(".muscle");
    muscles.forEach((line, k) => {
      line.setAttribute("points", pointsAttr(f.m[k]));
      line.style.stroke = colourOf(f[colour.key][k] / colour.max);
    });
  }
}

function tick(now) {
  if (!anim.playing) return;
  const A = D.animation;
  if (anim.last !== null) {
    let t = anim.t + (now - anim.last) / 1000 * parseFloat(ui("speed").value);
    if (t > A.t_s[A.t_s.length - 1]) t = A.t_s[0];
    anim.t = t;
    anim.frame = frameAt(t);
    draw();
  }
  anim.last = now;
  requestAnimationFrame(tick);
}

// The page --------------------------------------------------------------------

ui("title").textContent = D.title || "ehtm report";
document.title = D.title || "ehtm report";
ui("subtitle").textContent = D.subtitle || "";
buildRowToggles();
buildAnimation();
buildSeriesPlots();
buildFigures();
if (D.tables && D.tables.length > 0) {
  show("tables-section");
  for (const t of D.tables) ui("tables").appendChild(makeTable(t));
}
window.ehtmReport = { document: D, setTime: setTime, plots: plotDivs, ready: true };
