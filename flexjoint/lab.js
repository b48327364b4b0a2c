// The flexible-joint lab's charts: canvas line charts fed by float32 bytes.
// Model traits: spec (titles, labels, series), data (float32 curves), cursor (s).
// Draws once per model message, always from the latest model state, so a
// burst of slider changes ends on the final value.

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

function niceStep(span, count) {
  const raw = span / Math.max(count, 1);
  const mag = Math.pow(10, Math.floor(Math.log10(raw)));
  const norm = raw / mag;
  const nice = norm < 1.5 ? 1 : norm < 3 ? 2 : norm < 7 ? 5 : 10;
  return nice * mag;
}

function yRange(arrays) {
  let lo = Infinity;
  let hi = -Infinity;
  for (const a of arrays) {
    for (let i = 0; i < a.length; i++) {
      const v = a[i];
      if (v < lo) lo = v;
      if (v > hi) hi = v;
    }
  }
  if (!isFinite(lo) || !isFinite(hi)) return [-1, 1];
  const mid = 0.5 * (lo + hi);
  const half = Math.max(0.5 * (hi - lo), 1e-3, Math.abs(mid) * 0.05);
  lo = mid - 1.08 * half;
  hi = mid + 1.08 * half;
  const step = niceStep(hi - lo, 4);
  return [Math.floor(lo / step) * step, Math.ceil(hi / step) * step, step];
}

function decimalsFor(step) {
  return Math.max(0, Math.min(6, Math.ceil(-Math.log10(step) + 1e-9)));
}

function fmtTick(v, step) {
  const d = decimalsFor(step);
  const s = v.toFixed(d);
  return /^-0\.?0*$/.test(s) ? s.slice(1) : s;
}

function drawPanel(canvas, size, panel, curves, spec, cursor) {
  // `size` comes from a ResizeObserver, so drawing never forces a page layout.
  const dpr = window.devicePixelRatio || 1;
  const width = Math.max(size.width || canvas.clientWidth || 0, 240);
  const height = size.height || canvas.clientHeight || 200;
  if (canvas.width !== Math.round(width * dpr) || canvas.height !== Math.round(height * dpr)) {
    canvas.width = Math.round(width * dpr);
    canvas.height = Math.round(height * dpr);
  }
  const ctx = canvas.getContext("2d");
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  ctx.fillStyle = "#ffffff";
  ctx.fillRect(0, 0, width, height);
  const m = { left: 62, right: 12, top: 10, bottom: 38 };
  const pw = width - m.left - m.right;
  const ph = height - m.top - m.bottom;
  const tEnd = spec.t_end;
  const [lo, hi, step] = yRange(curves);
  const X = (t) => m.left + (t / tEnd) * pw;
  const Y = (v) => m.top + (1 - (v - lo) / (hi - lo)) * ph;

  // Grid, ticks and tick labels.
  ctx.font = "11px sans-serif";
  ctx.fillStyle = "#333333";
  ctx.strokeStyle = "#e2e2e2";
  ctx.lineWidth = 1;
  ctx.textAlign = "right";
  ctx.textBaseline = "middle";
  for (let v = lo; v <= hi + step * 1e-6; v += step) {
    const y = Math.round(Y(v)) + 0.5;
    ctx.beginPath(); ctx.moveTo(m.left, y); ctx.lineTo(m.left + pw, y); ctx.stroke();
    ctx.fillText(fmtTick(v, step), m.left - 5, y);
  }
  ctx.textAlign = "center";
  ctx.textBaseline = "top";
  for (let k = 0; k <= 5; k++) {
    const t = (k / 5) * tEnd;
    const x = Math.round(X(t)) + 0.5;
    ctx.beginPath(); ctx.moveTo(x, m.top); ctx.lineTo(x, m.top + ph); ctx.stroke();
    ctx.fillText(t.toFixed(1), x, m.top + ph + 4);
  }
  ctx.strokeStyle = "#555555";
  ctx.strokeRect(m.left + 0.5, m.top + 0.5, pw, ph);
  // Axis labels.
  ctx.fillStyle = "#111111";
  ctx.font = "12px sans-serif";
  ctx.fillText(spec.xlabel, m.left + pw / 2, m.top + ph + 20);
  ctx.save();
  ctx.translate(13, m.top + ph / 2);
  ctx.rotate(-Math.PI / 2);
  ctx.textBaseline = "middle";
  ctx.fillText(panel.ylabel, 0, 0);
  ctx.restore();

  // Curves.
  ctx.save();
  ctx.beginPath(); ctx.rect(m.left, m.top, pw, ph); ctx.clip();
  ctx.lineWidth = 1.8;
  ctx.lineJoin = "round";
  panel.series.forEach((s, i) => {
    const a = curves[i];
    if (!a || a.length < 2) return;
    const dt = tEnd / (a.length - 1);
    ctx.strokeStyle = s.color;
    ctx.setLineDash(s.dashed ? [6, 4] : []);
    ctx.beginPath();
    ctx.moveTo(X(0), Y(a[0]));
    for (let j = 1; j < a.length; j++) ctx.lineTo(X(j * dt), Y(a[j]));
    ctx.stroke();
  });
  ctx.setLineDash([]);
  // Replay-time cursor.
  const xc = Math.round(X(Math.min(Math.max(cursor, 0), tEnd))) + 0.5;
  ctx.strokeStyle = spec.cursor_color;
  ctx.lineWidth = 1.2;
  ctx.beginPath(); ctx.moveTo(xc, m.top); ctx.lineTo(xc, m.top + ph); ctx.stroke();
  ctx.restore();
}

function render({ model, el }) {
  const root = document.createElement("div");
  root.className = "fj-charts";
  el.appendChild(root);
  let panels = [];
  let frame = 0;
  let pending = 0;

  function build() {
    root.textContent = "";
    const spec = model.get("spec") || { panels: [] };
    panels = spec.panels.map((panel) => {
      const fig = document.createElement("figure");
      fig.className = "fj-chart";
      fig.dataset.panel = panel.key;
      const title = document.createElement("figcaption");
      title.className = "fj-chart-title";
      title.textContent = panel.title;
      const canvas = document.createElement("canvas");
      canvas.setAttribute("role", "img");
      const legend = document.createElement("ul");
      legend.className = "fj-legend";
      for (const s of panel.series) {
        const li = document.createElement("li");
        const sw = document.createElement("span");
        sw.className = "fj-swatch" + (s.dashed ? " fj-dashed" : "");
        sw.style.borderTopColor = s.color;
        li.appendChild(sw);
        li.appendChild(document.createTextNode(s.label));
        legend.appendChild(li);
      }
      const cur = document.createElement("li");
      const csw = document.createElement("span");
      csw.className = "fj-swatch fj-cursor";
      csw.style.borderTopColor = spec.cursor_color;
      cur.appendChild(csw);
      cur.appendChild(document.createTextNode("Replay time"));
      legend.appendChild(cur);
      const desc = document.createElement("p");
      desc.className = "fj-description";
      fig.append(title, canvas, legend, desc);
      root.appendChild(fig);
      const p = { panel, canvas, desc, size: { width: 0, height: 0 } };
      if (resize) resize.observe(canvas);
      return p;
    });
  }

  function draw() {
    pending = 0;
    const spec = model.get("spec");
    if (!spec || !spec.panels) return;
    const all = floats(model.get("data"));
    const cursor = model.get("cursor");
    const n = spec.n;
    let offset = 0;
    const tText = cursor.toFixed(2);
    for (const p of panels) {
      const curves = p.panel.series.map(() => {
        const a = all.length >= (offset + 1) * n ? all.subarray(offset * n, (offset + 1) * n) : new Float32Array(0);
        offset += 1;
        return a;
      });
      drawPanel(p.canvas, p.size, p.panel, curves, spec, cursor);
      const text = p.panel.description.replaceAll("{t}", tText);
      p.desc.textContent = text;
      p.canvas.setAttribute("aria-label", p.panel.title + ". " + text);
    }
    frame += 1;
    root.dataset.frame = String(frame);
    root.dataset.cursor = tText;
  }

  // One draw per model message (hold_sync delivers data and cursor together).
  // A zero-delay task runs after the message's change events and after the
  // readout update that the kernel sent just before, so drawing never holds
  // the readouts back.
  function schedule() {
    if (pending) return;
    pending = setTimeout(draw, 0);
  }

  const resize = typeof ResizeObserver !== "undefined" ? new ResizeObserver((entries) => {
    for (const entry of entries) {
      const p = panels.find((q) => q.canvas === entry.target);
      if (p) p.size = { width: entry.contentRect.width, height: entry.contentRect.height };
    }
    schedule();
  }) : null;
  build();
  draw();
  const onSpec = () => { if (resize) resize.disconnect(); build(); schedule(); };
  model.on("change:spec", onSpec);
  model.on("change:data", schedule);
  model.on("change:cursor", schedule);
  return () => {
    model.off("change:spec", onSpec);
    model.off("change:data", schedule);
    model.off("change:cursor", schedule);
    if (resize) resize.disconnect();
    if (pending) clearTimeout(pending);
    pending = 0;
  };
}

export default { render };
