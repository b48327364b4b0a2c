// The shared live view of the lessons' panels and the lab (flexjoint/live.py).
// live.py prepends the vendored uPlot dist file, which defines `uPlot` in this module.
//
// Model traits:
//   spec      the layout: title, intro, controls, buttons, plots (axes, scales, series)
//   values    {control name: value}; the browser writes it, the kernel answers it
//   request   sequence number the browser sends with each change of `values`
//   data      float32 curves; frame.index says where each series' x and y start
//   frame     {index, cursors, limits, description, ack} for `data`
//   readouts  HTML of the readouts (written into an aria-live region)
//   status    HTML of a status line (e.g. the lab's regime line)
//   ahead     {name, entries: [{values, readouts, status}]}: the readouts one
//             step either side along one slider, sent before they are asked for
//
// One change is in flight at a time: a key press sends `values` at once, and
// later changes wait until the kernel has answered (frame.ack), then only the
// latest is sent. A burst of presses ends on the final value, never queued.
//
// A key press that lands on an entry of `ahead` shows that entry's readouts in
// the same frame; the kernel's answer to the press follows and is what stays.
// When a slider gains focus the browser tells the kernel, which then looks
// ahead along it.

let uid = 0;

function floats(value) {
  if (!value) return new Float32Array(0);
  if (value instanceof ArrayBuffer) return new Float32Array(value);
  if (ArrayBuffer.isView(value)) {
    const { buffer, byteOffset, byteLength } = value;
    if (byteOffset % 4 === 0) return new Float32Array(buffer, byteOffset, byteLength >> 2);
    return new Float32Array(buffer.slice(byteOffset, byteOffset + byteLength));
  }
  return new Float32Array(0);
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

// The same slider values, up to float rounding (the kernel's neighbours are
// made in Python, the browser's values here).
function sameValues(a, b) {
  for (const name in a) {
    const x = a[name], y = b[name];
    if (!(Math.abs(x - y) <= 1e-9 * Math.max(1, Math.abs(x), Math.abs(y)))) return false;
  }
  return true;
}

// Exactly the same values: what Backbone sees as no change (nothing would be sent).
function equalValues(a, b) {
  const names = Object.keys(a);
  return names.length === Object.keys(b).length && names.every((n) => a[n] === b[n]);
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

function columns(all, cols, ylog) {
  const sub = (off, n) => all.subarray(off, off + n);
  const sameX = cols.every((c) => c[0] === cols[0][0] && c[2] === cols[0][2]);
  let data;
  if (sameX) {
    data = [sub(cols[0][0], cols[0][2]), ...cols.map(([, yo, n]) => sub(yo, n))];
  } else {
    data = uPlot.join(cols.map(([xo, yo, n]) => [Array.from(sub(xo, n)), Array.from(sub(yo, n))]));
  }
  if (ylog) data = data.map((a, i) => (i === 0 ? a : Array.from(a, (v) => (v > 0 ? v : null))));
  return data;
}

// -- the view ------------------------------------------------------------------------
function render({ model, el: host }) {
  uid += 1;     // ids unique in the page, even if the module is evaluated once per view
  const id = `fj-live-${uid}-${Math.random().toString(36).slice(2, 8)}`;
  const root = el("div", "fj-live");
  host.appendChild(root);
  const state = { cursors: [], limits: [], plots: [] };
  let rows = {};
  let readoutBox = null, statusBox = null, descBox = null, chartBox = null;
  let shownText = { readouts: null, status: null };   // the HTML the boxes hold now
  let frames = 0;
  let inflight = 0, inflightValues = null, pending = null, watchdog = 0, sent = 0;
  let ahead = model.get("ahead") || {};
  let early = null;      // the values whose readouts show before the kernel has answered them

  function sendValues(values) {
    if (inflight) { pending = values; return; }
    if (equalValues(values, model.get("values") || {})) {
      // A burst that came back to the values the kernel has: nothing to ask (a request
      // alone would never be answered), and its answer to them is what to show.
      showText();
      return;
    }
    sent += 1;
    inflight = sent;
    inflightValues = values;
    model.set("values", values);
    model.set("request", sent);
    model.save_changes();
    clearTimeout(watchdog);
    watchdog = setTimeout(release, 4000);   // a busy or restarted kernel never blocks the sliders
  }

  function release() {
    inflight = 0;
    if (pending) { const v = pending; pending = null; sendValues(v); }
  }

  function onChange(ctl, v) {
    const values = Object.assign({}, pending || model.get("values"));
    values[ctl.name] = v;
    showValue(rows[ctl.name], v);
    if (!showAhead(values)) early = null;
    sendValues(values);
  }

  function onFocus(ctl) {
    if (ahead.name !== ctl.name) model.send({ event: "focus", name: ctl.name });
  }

  // Show the readouts of `values` from `ahead`, if it holds them.
  function showAhead(values) {
    const hit = (ahead.entries || []).find((e) => sameValues(e.values, values));
    if (!hit) return false;
    setText(hit.readouts, hit.status);
    early = values;
    return true;
  }

  function onAhead() {
    ahead = model.get("ahead") || {};
    root.dataset.ahead = ahead.name || "";
    const unanswered = pending || (inflight ? inflightValues : null);
    if (unanswered && early !== unanswered) showAhead(unanswered);
  }

  function build() {
    // A new spec (e.g. another chart key) lays the view out again; the control that
    // had the focus gets it back, so a keyboard user goes on where they were.
    const active = document.activeElement;
    const refocus = active && root.contains(active) && active.id ? active.id : null;
    for (const p of state.plots) p.u.destroy();
    state.plots = [];
    root.textContent = "";
    shownText = { readouts: null, status: null };
    early = null;
    root.dataset.ahead = ahead.name || "";
    const spec = model.get("spec") || {};
    root.className = "fj-live fj-layout-" + (spec.layout || "panel");
    if (spec.title) root.appendChild(el("h3", "fj-title", spec.title));
    if (spec.intro) { const intro = el("div", "fj-intro"); intro.innerHTML = spec.intro; root.appendChild(intro); }
    const controls = buildControls(spec, id, onChange, onFocus);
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
        button.addEventListener("click", () => model.send({ event: "button", name: b.name }));
        bar.appendChild(button);
      }
      controlArea.appendChild(bar);
    }
    root.appendChild(controlArea);

    const body = el("div", "fj-body");
    chartBox = el("div", "fj-charts");
    chartBox.style.width = (spec.chart_width || 560) + "px";
    descBox = el("p", "fj-description");
    descBox.id = id + "-description";
    const syncKey = id + "-sync";
    (spec.plots || []).forEach((plot, p) => {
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
      const width = spec.chart_width || 560;
      const empty = [[], ...plot.series.map(() => [])];
      const u = new uPlot(plotOptions(spec, plot, p, width, state, syncKey), empty, holder);
      const wrap = u.root.querySelector(".u-wrap") || u.root;
      wrap.setAttribute("role", "img");
      wrap.setAttribute("aria-label", (plot.title ? plot.title + ": " : "") +
                        `${plot.ylabel} against ${plot.xlabel}`);
      wrap.setAttribute("aria-describedby", own ? `${own.id} ${descBox.id}` : descBox.id);
      state.plots.push({ u, plot, own });
    });
    chartBox.appendChild(descBox);
    body.appendChild(chartBox);
    readoutBox = el("div", "fj-readout-box");
    readoutBox.setAttribute("aria-live", "polite");
    readoutBox.setAttribute("role", "region");
    readoutBox.setAttribute("aria-label", spec.readouts_label || "Readouts");
    body.appendChild(readoutBox);
    root.appendChild(body);
    showAll();
    draw();
    const again = refocus && document.getElementById(refocus);
    if (again) again.focus({ preventScroll: true });
  }

  // The newest values: a change still waiting to go out beats the model's (the kernel's
  // update, or the values in flight).
  function showValues() {
    const values = pending || model.get("values") || {};
    for (const name in rows) if (name in values) showValue(rows[name], values[name]);
  }

  function setText(readouts, status) {
    if (shownText.readouts !== readouts) { morphHTML(readoutBox, readouts); shownText.readouts = readouts; }
    if (shownText.status !== status) { morphHTML(statusBox, status); shownText.status = status; }
  }

  // The kernel's readouts answer the values in flight; where the page already
  // shows those of newer values (from `ahead`), they wait for their own answer.
  function showText() {
    if (pending && early === pending) return;
    setText(model.get("readouts") || "", model.get("status") || "");
    early = null;
  }

  function showAll() { showValues(); showText(); }

  function draw() {
    const frame = model.get("frame") || {};
    const all = floats(model.get("data"));
    state.cursors = frame.cursors || [];
    state.limits = frame.limits || [];
    const index = frame.index || [];
    state.plots.forEach(({ u, plot, own }, p) => {
      if (!index[p]) return;
      u.setData(columns(all, index[p], plot.yscale === "log"), true);
      if (own) {
        const t = state.cursors[p];
        own.textContent = plot.description.replaceAll("{t}", t == null ? "" : fixed(t, 2));
      }
    });
    descBox.textContent = frame.description || "";
    const cursor = state.cursors.find((c) => c != null);
    queueMicrotask(() => {          // after uPlot's own (microtask) redraw
      frames += 1;
      root.dataset.frame = String(frames);
      if (cursor != null) root.dataset.cursor = fixed(cursor, 2);
    });
    if (frame.ack !== undefined && inflight && frame.ack >= inflight) {
      clearTimeout(watchdog);
      release();
    }
  }

  const onValues = () => showValues();
  const onText = () => showText();
  model.on("change:spec", build);
  model.on("change:frame", draw);
  model.on("change:values", onValues);
  model.on("change:readouts", onText);
  model.on("change:status", onText);
  model.on("change:ahead", onAhead);
  build();
  return () => {
    model.off("change:spec", build);
    model.off("change:frame", draw);
    model.off("change:values", onValues);
    model.off("change:readouts", onText);
    model.off("change:status", onText);
    model.off("change:ahead", onAhead);
    clearTimeout(watchdog);
    for (const p of state.plots) p.u.destroy();
  };
}

export default { render };
