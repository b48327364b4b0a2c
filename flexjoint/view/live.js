// The browser side of flexjoint/view/live.py, the live view shared by every lesson's
// panel and the lab, and the twin of live.py's plot_spec.
//
// The browser computes. Every slider event -- an arrow key, PageUp/PageDown/Home/End, a
// drag, a typed value, a preset button, Reset -- calls the panel's browser view (the twin
// of its Python view function, registered by name with register()) and draws the result
// in the same task, before the next frame. Nothing waits for the kernel: it learns the
// values (the `values` trait) and Python stays the reference. With no kernel at all (a
// static page, a culled server, a kernel that died) the sliders still move: mount() runs
// the same view on a model of its own.
//
// Model traits: spec    the layout (title, intro, controls, buttons with the values they
//                       set, plots) and `view`, the name of the browser view, and `table`,
//                       data a view that is a numerical study looks its values up in
//               values  {control name: value}: the browser writes it on every move, the
//                       kernel when code moves a slider (panel.set, a button pressed there)

import { DASHED, hexColor } from "./style.js";
import { escapeHtml, readoutHtml } from "./panel.js";

let uid = 0;
const VIEWS = {};

/**
 * Make a browser view available to the live views whose spec names it.
 * @param {string} name the spec's `view` (a lesson's module name, e.g. "modal")
 * @param {function(object, object=): object} view (values, table) -> View (view/panel.js)
 */
export function register(name, view) {
  VIEWS[name] = view;
}

/** Pixels of one matplotlib dash unit on the canvas (matplotlib counts in line widths). */
const DASH_SCALE = 2.0;

function dash(curve) {
  let style = curve.linestyle;
  if (style === null || style === undefined) style = curve.dashed ? DASHED : "-";
  if (Array.isArray(style)) return style[1].map((d) => Math.round(DASH_SCALE * d * 10) / 10);
  return style === "-" || style === "solid" ? null : [2 * DASH_SCALE, 2 * DASH_SCALE];
}

/**
 * How the browser draws one Plot: live.py's plot_spec, the same JSON.
 * @param {object} plot a Plot (view/chart.js)
 * @param {string} key identifier of the plot in the page (data-plot)
 * @param {{title?: string, description?: string, cursor_label?: string}} [extra]
 * @returns {object}
 */
export function plotSpec(plot, key, { title = "", description = "", cursor_label = "" } = {}) {
  return {
    key, title, xlabel: plot.xlabel, ylabel: plot.ylabel, xscale: plot.xscale,
    yscale: plot.yscale, description, cursor_label: cursor_label || plot.cursor_label || "",
    series: plot.curves.map((c) => ({ key: c.key, label: c.label, color: hexColor(c.color),
                                     dash: dash(c), marker: Boolean(c.marker) })),
  };
}

/**
 * A curve's x and y broadcast against each other (numbers or arrays), as live.py's pack does.
 * @param {object} curve a Curve
 * @returns {Array<Float64Array>} [x, y], the same length
 */
export function curveData(curve) {
  const len = (v) => (typeof v === "number" ? 1 : v.length);
  const n = Math.max(len(curve.x), len(curve.y));
  const as = (v) => (typeof v === "number" ? new Float64Array(n).fill(v)
                     : v.length === n ? Float64Array.from(v) : new Float64Array(n).fill(v[0]));
  return [as(curve.x), as(curve.y)];
}

function fixed(v, decimals) {
  const s = Number(v).toFixed(decimals);
  return /^-0\.?0*$/.test(s) ? s.slice(1) : s;
}

function el(tag, className, text) {
  const e = document.createElement(tag);
  if (className) e.className = className;
  if (text !== undefined) e.textContent = text;
  return e;
}

// -- controls ------------------------------------------------------------------------
function shownValue(ctl, v) {
  if (ctl.options) {
    const i = ctl.values.indexOf(v);
    return i >= 0 ? ctl.options[i] : String(v);
  }
  return fixed(v, ctl.decimals);
}

function valueText(ctl, v) {
  return shownValue(ctl, v) + (ctl.unit ? " " + ctl.unit : "");
}

function snap(ctl, raw) {
  if (ctl.options) return ctl.values[Math.max(0, Math.min(ctl.values.length - 1, Math.round(raw)))];
  const n = Math.round((raw - ctl.min) / ctl.step);
  const v = Math.min(ctl.max, Math.max(ctl.min, ctl.min + n * ctl.step));
  return Number(v.toFixed(ctl.decimals + 2));
}

function buildControls(spec, id, onChange, onFocus) {
  const box = el("div", "fj-controls");
  // Several columns where they fit, one where they do not (each slider keeps >= 250 px).
  if (spec.columns > 1) box.style.gridTemplateColumns = `repeat(auto-fit, minmax(min(100%, ${spec.layout === "lab" ? 22 : 37}em), 1fr))`;
  const rows = {};
  for (const ctl of spec.controls || []) {
    const row = el("div", "fj-control fj-slider-" + ctl.name);
    const inputId = `${id}-${ctl.name}`;
    const label = el("label", "fj-control-label", ctl.label);
    label.htmlFor = inputId;
    const input = el("input", "fj-range");
    input.type = "range";
    input.id = inputId;
    // Arrow keys move a focused slider: JupyterLab must not take them as notebook shortcuts
    // (its shortcut search stops at the first element carrying this attribute).
    input.setAttribute("data-lm-suppress-shortcuts", "true");
    if (ctl.options) {
      input.min = "0"; input.max = String(ctl.options.length - 1); input.step = "1";
    } else {
      input.min = String(ctl.min); input.max = String(ctl.max); input.step = String(ctl.step);
    }
    const output = el("output", "fj-shown");
    output.htmlFor = inputId;
    output.setAttribute("aria-hidden", "true");   // the slider's aria-valuetext says it
    row.append(label, input, output);
    let number = null;
    if (ctl.box) {
      number = el("input", "fj-number");
      number.type = "number";
      number.id = inputId + "-typed";
      number.setAttribute("data-lm-suppress-shortcuts", "true");
      number.step = String(ctl.step);
      number.min = String(ctl.min);
      number.max = String(ctl.max);
      number.setAttribute("aria-label", ctl.label + ", typed value");
      row.append(number);
      number.addEventListener("change", () => {
        const v = snap(ctl, Number(number.value));
        if (Number.isFinite(v)) onChange(ctl, v);
      });
    }
    input.addEventListener("input", () => onChange(ctl, snap(ctl, Number(input.value))));
    input.addEventListener("focus", () => onFocus(ctl));
    box.appendChild(row);
    rows[ctl.name] = { ctl, input, output, number };
  }
  return { box, rows };
}

function showValue(row, v) {
  const { ctl, input, output, number } = row;
  const pos = ctl.options ? String(Math.max(0, ctl.values.indexOf(v))) : String(v);
  // write only what differs: every write invalidates style and layout
  if (input.value !== pos) input.value = pos;
  const said = valueText(ctl, v), shown = shownValue(ctl, v);
  if (input.getAttribute("aria-valuetext") !== said) input.setAttribute("aria-valuetext", said);
  if (output.textContent !== shown) output.textContent = shown;
  if (number && document.activeElement !== number && number.value !== String(v)) number.value = String(v);
}

// -- readouts ------------------------------------------------------------------------
// The readouts sit in an aria-live region. Rewriting the whole box on every
// move would make a screen reader read all of it again (labels and notes
// included) and lay it all out again; instead the new HTML is parsed aside and
// only the text and attributes that differ are changed in place. Where the
// structure differs (an error message, another set of rows) the children are
// replaced.
function sameKind(a, b) { return a.nodeType === b.nodeType && a.nodeName === b.nodeName; }

function morphNode(old, next) {
  if (old.nodeType !== Node.ELEMENT_NODE) {
    if (old.nodeValue !== next.nodeValue) old.nodeValue = next.nodeValue;
    return;
  }
  for (const { name, value } of Array.from(next.attributes)) {
    if (old.getAttribute(name) !== value) old.setAttribute(name, value);
  }
  for (const { name } of Array.from(old.attributes)) {
    if (!next.hasAttribute(name)) old.removeAttribute(name);
  }
  morphChildren(old, next);
}

function morphChildren(old, next) {
  const a = Array.from(old.childNodes), b = Array.from(next.childNodes);
  if (a.length !== b.length || a.some((n, i) => !sameKind(n, b[i]))) { old.replaceChildren(...b); return; }
  a.forEach((n, i) => morphNode(n, b[i]));
}

function morphHTML(box, html) {
  const parsed = document.createElement("template");
  parsed.innerHTML = html;
  morphChildren(box, parsed.content);
}

// -- charts --------------------------------------------------------------------------
function autoRange(min, max, log) {
  if (min == null || max == null || !isFinite(min) || !isFinite(max)) return log ? [1e-3, 1] : [-1, 1];
  if (log) {
    const lo = Math.pow(10, Math.floor(Math.log10(min)));
    let hi = Math.pow(10, Math.ceil(Math.log10(max)));
    return [lo, hi > lo ? hi : lo * 10];
  }
  const mid = 0.5 * (min + max);
  const half = Math.max(0.5 * (max - min), 1e-3, Math.abs(mid) * 0.05) * 1.08;
  return [mid - half, mid + half];
}

function drawCursor(u, x, color) {
  if (x == null) return;
  const left = u.valToPos(x, "x", true);
  if (!isFinite(left)) return;
  const { ctx, bbox } = u;
  ctx.save();
  ctx.strokeStyle = color;
  ctx.lineWidth = 1.5 * (window.devicePixelRatio || 1);
  ctx.setLineDash([2, 3].map((d) => d * (window.devicePixelRatio || 1)));
  ctx.beginPath();
  ctx.moveTo(Math.round(left) + 0.5, bbox.top);
  ctx.lineTo(Math.round(left) + 0.5, bbox.top + bbox.height);
  ctx.stroke();
  ctx.restore();
}

// Tick labels of a log axis: decades as 1e-7 (uPlot's default rounds small ones to 0).
function logTicks(u, splits) {
  return splits.map((v) => (v == null ? "" : Math.abs(Math.log10(v)) < 3 ? String(v)
                                                 : v.toExponential(0).replace("+", "")));
}

function plotOptions(spec, plot, p, width, state, syncKey) {
  const xlog = plot.xscale === "log";
  const ylog = plot.yscale === "log";
  const shown = (digits) => (u, v) => (v == null ? "" : "= " + Number(v.toPrecision(digits)).toString());
  const series = [{ label: plot.xlabel, value: shown(4) }];
  for (const s of plot.series) {
    const one = {
      label: s.label, stroke: s.color, width: s.marker ? 0 : 2,
      value: shown(5),
    };
    if (s.dash) one.dash = s.dash;
    if (s.marker) {
      one.paths = () => null;
      one.points = { show: true, size: 9, stroke: s.color, fill: s.color, width: 1 };
    } else {
      one.points = { show: false };
    }
    series.push(one);
  }
  return {
    width, height: spec.plot_height || 170,
    series,
    scales: {
      x: { time: false, distr: xlog ? 3 : 1, log: 10,
           range: (u, min, max) => (plot.xlim ? plot.xlim : xlog ? autoRange(min, max, true) : [min, max]) },
      y: { distr: ylog ? 3 : 1, log: 10,
           range: (u, min, max) => state.limits[p] || autoRange(min, max, ylog) },
    },
    axes: [
      Object.assign({ label: plot.xlabel, stroke: "#222222", labelSize: 18, size: 34,
        grid: { stroke: "#e4e4e4", width: 1 }, ticks: { stroke: "#bbbbbb", width: 1 } },
        xlog ? { values: logTicks } : {}),
      Object.assign({ label: plot.ylabel, stroke: "#222222", labelSize: 18, size: 62,
        grid: { stroke: "#e4e4e4", width: 1 }, ticks: { stroke: "#bbbbbb", width: 1 } },
        ylog ? { values: logTicks } : {}),
    ],
    legend: { live: true, markers: { width: 3, dash: (u, i) => (u.series[i].dash ? "dashed" : "solid") } },
    cursor: { sync: { key: syncKey }, drag: { x: false, y: false }, points: { size: 7 } },
    hooks: { draw: [(u) => drawCursor(u, state.cursors[p], spec.cursor_color || "#000000")] },
  };
}

function columns(plot, ylog) {
  const pairs = plot.curves.map(curveData);
  const x0 = pairs.length ? pairs[0][0] : new Float64Array(0);
  const sameX = pairs.every(([x]) => x.length === x0.length && x.every((v, i) => v === x0[i]));
  let data = sameX ? [x0, ...pairs.map(([, y]) => y)]
                   : uPlot.join(pairs.map(([x, y]) => [Array.from(x), Array.from(y)]));
  if (ylog) data = data.map((a, i) => (i === 0 ? a : Array.from(a, (v) => (v > 0 ? v : null))));
  return data;
}

// What "Cannot compute" says, as live.py's LiveView has always said it.
function refusal(err) {
  return `<p><b>Cannot compute:</b> ${escapeHtml(err.message)}</p>`;
}

// The chart layout the view draws: the view's own plot specs, with the titles, per-plot
// descriptions and cursor labels the Python spec gives (the lab's).
function chartSpecs(spec, view) {
  return view.plots.map((plot, i) => {
    const fixedPart = (spec.plots || [])[i] || {};
    return plotSpec(plot, fixedPart.key || `plot${i}`, {
      title: fixedPart.title || "", description: fixedPart.description || "",
      cursor_label: fixedPart.cursor_label || "" });
  });
}

// -- the view ------------------------------------------------------------------------
function live(model, host) {
  uid += 1;     // ids unique in the page, even if the module is evaluated once per view
  const id = `fj-live-${uid}-${Math.random().toString(36).slice(2, 8)}`;
  const root = el("div", "fj-live");
  host.appendChild(root);
  let spec = model.get("spec") || {};
  let values = Object.assign({}, model.get("values") || {});
  let rows = {}, plots = [], shownSpecs = "", frames = 0, sending = 0, resize = null;
  let readoutBox = null, statusBox = null, descBox = null, chartBox = null;
  const shown = { readouts: null, status: null };
  const state = { cursors: [], limits: [] };

  function setText(box, key, html) {
    if (shown[key] !== html) { morphHTML(box, html); shown[key] = html; }
  }

  // Tell the kernel the values; at most once a frame however fast a drag goes.
  function sync() {
    if (sending) return;
    sending = requestAnimationFrame(() => {
      sending = 0;
      model.set("values", Object.assign({}, values));
      model.save_changes();
    });
  }

  function onChange(ctl, v) {
    values = Object.assign({}, values, { [ctl.name]: v });
    showValue(rows[ctl.name], v);
    update();
    sync();
  }

  function press(button) {
    values = Object.assign({}, values, button.values || {});
    showValues();
    update();
    sync();
  }

  function showValues() {
    for (const name in rows) if (name in values) showValue(rows[name], values[name]);
  }

  function buildCharts(specs) {
    for (const p of plots) p.u.destroy();
    plots = [];
    chartBox.textContent = "";
    const syncKey = id + "-sync";
    const width = chartWidth();
    specs.forEach((plot, p) => {
      const fig = el("figure", "fj-chart");
      fig.dataset.plot = plot.key;
      if (plot.title) fig.appendChild(el("figcaption", "fj-chart-title", plot.title));
      const holder = el("div", "fj-plot");
      fig.appendChild(holder);
      let own = null;
      if (plot.description) { own = el("p", "fj-description fj-plot-description"); own.id = `${id}-d${p}`; }
      if (plot.cursor_label) {
        const key = el("p", "fj-cursor-key");
        const sw = el("span", "fj-swatch fj-cursor-swatch");
        sw.setAttribute("aria-hidden", "true");
        key.append(sw, document.createTextNode(plot.cursor_label));
        fig.appendChild(key);
      }
      if (own) fig.appendChild(own);
      chartBox.appendChild(fig);
      const empty = [[], ...plot.series.map(() => [])];
      const u = new uPlot(plotOptions(spec, plot, p, width, state, syncKey), empty, holder);
      const wrap = u.root.querySelector(".u-wrap") || u.root;
      wrap.setAttribute("role", "img");
      wrap.setAttribute("aria-label", (plot.title ? plot.title + ": " : "") +
                        `${plot.ylabel} against ${plot.xlabel}`);
      wrap.setAttribute("aria-describedby", own ? `${own.id} ${descBox.id}` : descBox.id);
      plots.push({ u, plot, own });
    });
    chartBox.appendChild(descBox);
  }

  // Charts as wide as their column allows (the readouts keep theirs beside them), never
  // wider than the spec asks.
  function chartWidth() {
    const most = spec.chart_width || 560;
    const room = chartBox && chartBox.clientWidth ? chartBox.clientWidth : most;
    return Math.max(240, Math.min(most, Math.floor(room)));
  }

  function draw(view) {
    const specs = chartSpecs(spec, view);
    const text = JSON.stringify(specs);
    if (text !== shownSpecs) { buildCharts(specs); shownSpecs = text; }
    state.cursors = view.plots.map((p) => (p.cursor === null || p.cursor === undefined ? null : p.cursor));
    state.limits = view.plots.map((p) => (p.ylim ? [p.ylim[0], p.ylim[1]] : null));
    plots.forEach(({ u, plot, own }, p) => {
      u.setData(columns(view.plots[p], plot.yscale === "log"), true);
      if (own) {
        const t = state.cursors[p];
        own.textContent = plot.description.replaceAll("{t}", t === null ? "" : fixed(t, 2));
      }
    });
    descBox.textContent = view.description || "";
    frames += 1;
    root.dataset.frame = String(frames);
    const cursor = state.cursors.find((c) => c !== null);
    if (cursor !== undefined) root.dataset.cursor = fixed(cursor, 2);
  }

  // Compute and show the view of the current values: charts, description, readouts, status.
  function update() {
    const view = VIEWS[spec.view];
    if (!view) {
      setText(readoutBox, "readouts", refusal(new Error(`this page has no browser view "${spec.view}"`)));
      return;
    }
    let result;
    try {
      result = view(values, spec.table);
    } catch (err) {        // a value the view refuses (only a tampered page can send one)
      setText(readoutBox, "readouts", refusal(err));
      return;
    }
    draw(result);
    setText(readoutBox, "readouts", readoutHtml(result));
    setText(statusBox, "status", result.status_html || "");
  }

  function build() {
    // A new spec lays the view out again; the control that had the focus gets it back.
    const active = document.activeElement;
    const refocus = active && root.contains(active) && active.id ? active.id : null;
    for (const p of plots) p.u.destroy();
    plots = [];
    shownSpecs = "";
    root.textContent = "";
    shown.readouts = shown.status = null;
    spec = model.get("spec") || {};
    root.className = "fj-live fj-layout-" + (spec.layout || "panel");
    if (spec.title) root.appendChild(el("h3", "fj-title", spec.title));
    if (spec.intro) { const intro = el("div", "fj-intro"); intro.innerHTML = spec.intro; root.appendChild(intro); }
    const controls = buildControls(spec, id, onChange, () => {});
    rows = controls.rows;
    const controlArea = el("div", "fj-control-area");
    controlArea.appendChild(controls.box);
    statusBox = el("div", "fj-status-line");
    statusBox.setAttribute("aria-live", "polite");
    controlArea.appendChild(statusBox);
    if (spec.buttons && spec.buttons.length) {
      const bar = el("div", "fj-buttons");
      bar.setAttribute("role", "group");
      bar.setAttribute("aria-label", spec.buttons_label || "Presets");
      for (const b of spec.buttons) {
        const button = el("button", "fj-button fj-preset-" + b.name, b.label);
        button.type = "button";
        button.id = `${id}-button-${b.name}`;
        button.setAttribute("data-lm-suppress-shortcuts", "true");
        if (b.title) button.title = b.title;
        button.addEventListener("click", () => press(b));
        bar.appendChild(button);
      }
      controlArea.appendChild(bar);
    }
    // Two columns: the controls and the charts, and beside them the readouts, which stay in
    // sight (sticky) while any slider of the view is on the screen; one column only where
    // the view itself is too narrow for both (live.css).
    const frame = el("div", "fj-frame");
    const main = el("div", "fj-main");
    main.appendChild(controlArea);
    chartBox = el("div", "fj-charts");
    chartBox.style.maxWidth = (spec.chart_width || 560) + "px";
    descBox = el("p", "fj-description");
    descBox.id = id + "-description";
    main.appendChild(chartBox);
    const side = el("div", "fj-side");
    readoutBox = el("div", "fj-readout-box");
    readoutBox.setAttribute("aria-live", "polite");
    readoutBox.setAttribute("role", "region");
    readoutBox.setAttribute("aria-label", spec.readouts_label || "Readouts");
    side.appendChild(readoutBox);
    frame.append(main, side);
    root.appendChild(frame);
    showValues();
    update();
    const again = refocus && document.getElementById(refocus);
    if (again) again.focus({ preventScroll: true });
  }

  // The kernel moved a slider (panel.set, a button pressed from code), or echoes ours.
  function onValues() {
    const next = model.get("values") || {};
    const names = Object.keys(next);
    if (names.length === Object.keys(values).length && names.every((n) => next[n] === values[n])) return;
    values = Object.assign({}, next);
    showValues();
    update();
  }

  model.on("change:spec", build);
  model.on("change:values", onValues);
  build();
  if (typeof ResizeObserver !== "undefined") {
    let lastWidth = 0;
    resize = new ResizeObserver(() => {
      const w = chartWidth();
      if (w === lastWidth) return;
      lastWidth = w;
      for (const { u } of plots) u.setSize({ width: w, height: u.height });
    });
    resize.observe(chartBox);
  }
  root.dataset.ready = "true";
  return () => {
    model.off("change:spec", build);
    model.off("change:values", onValues);
    if (resize) resize.disconnect();
    if (sending) cancelAnimationFrame(sending);
    for (const p of plots) p.u.destroy();
  };
}

// A model for a page without a kernel: the same get/set/on/off/save_changes as anywidget's.
function localModel(state) {
  const data = Object.assign({}, state);
  const handlers = {};
  return {
    get: (name) => data[name],
    set: (name, value) => {
      data[name] = value;
      for (const h of handlers["change:" + name] || []) h();
    },
    on: (event, h) => { (handlers[event] = handlers[event] || []).push(h); },
    off: (event, h) => { handlers[event] = (handlers[event] || []).filter((x) => x !== h); },
    save_changes: () => {},
    send: () => {},
  };
}

/**
 * anywidget's entry: draw the live view of `model` into `el`.
 * @param {{model: object, el: HTMLElement}} args
 * @returns {function(): void} cleanup
 */
export function render({ model, el: host }) {
  return live(model, host);
}

/**
 * Draw a live view with no kernel behind it (a static page): the same view, its own model.
 * @param {HTMLElement} host where it goes
 * @param {{spec: object, values: object}} state what live.py's LiveView would hold
 * @returns {function(): void} cleanup
 */
export function mount(host, state) {
  return live(localModel(state), host);
}

/**
 * Mount a live view in every `.fj-mount` of `root`, from the JSON of its data-fj-state.
 * @param {ParentNode} root e.g. document
 * @returns {number} how many views were mounted
 */
export function mountAll(root) {
  let n = 0;
  for (const box of root.querySelectorAll(".fj-mount[data-fj-state]")) {
    if (box.dataset.mounted) continue;
    box.dataset.mounted = "true";
    mount(box, JSON.parse(box.dataset.fjState));
    n += 1;
  }
  return n;
}
