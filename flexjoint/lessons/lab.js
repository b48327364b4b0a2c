// Twin of flexjoint/lessons/lab.py's computing part (LabState): the lab's controls and their ranges
// (CONTROLS, Settings' validation and messages), the one-second grid GRID, CHART_STRIDE,
// and everything one frame shows: the chart series on the grid (LabState.series), the
// readouts at the replay time, the status sentence, the regime line, the formatted readout
// rows and plain-text report, the readouts' and regime line's HTML (readout_html,
// status_html) and the charts' description (LabState.description), all identical to Python's.
// Pure functions, no DOM, no dependencies besides the sibling modules.

import { CannotCompute } from "../core/validate.js";
import { cumulativeDamperLoss } from "../core/energy.js";
import { linspace } from "../core/numpy.js";
import { solve } from "../core/exact.js";
import { Joint } from "../core/model.js";
import { floatRepr, fmt, formatGeneral, pyRepr } from "../core/pyformat.js";
import { LAB_ENERGY_ROWS, LAB_READOUT_ROWS, labReadoutRows, labReport, readouts, regimeText } from "../core/readouts.js";
import { Curve, Plot } from "../view/chart.js";
import { View } from "../view/panel.js";

/** Length of every lab experiment, s (lab.DURATION). */
export const DURATION = 1.0;
/** Number of instants of the lab's grid (lab.GRID has shape (1001,)). */
export const GRID_POINTS = 1001;
/** Every CHART_STRIDE-th instant of the grid goes to the charts (lab.CHART_STRIDE). */
export const CHART_STRIDE = 2;

/**
 * The lab's sliders, in display order (lab.CONTROLS): name, label, unit, low, high, step,
 * decimals.
 */
export const CONTROLS = Object.freeze([
  ["k", "Stiffness k", "N m/rad", 1.0, 32.0, 0.5, 1],
  ["c", "Coupling damping c", "N m s/rad", 0.0, 1.5, 0.01, 2],
  ["twist", "Initial twist", "rad", -0.2, 0.2, 0.0025, 4],
  ["u", "Reflected motor torque u", "N m", -1.0, 1.0, 0.05, 2],
  ["load", "Signed load torque \u03c4l", "N m", -1.0, 1.0, 0.05, 2],
  ["theta_dot0", "Initial motor speed", "rad/s", -5.0, 5.0, 0.1, 1],
  ["q_dot0", "Initial load speed", "rad/s", -5.0, 5.0, 0.1, 1],
  ["time", "Replay time", "s", 0.0, DURATION, 0.01, 2],
].map(([name, label, unit, low, high, step, decimals]) =>
  Object.freeze({ name, label, unit, low, high, step, decimals })));

/** Settings' defaults: the free release read at 0.10 s (lab.Settings()). */
export const DEFAULT_SETTINGS = Object.freeze({ k: 8.0, c: 0.0, twist: 0.1, u: 0.0, load: 0.0,
  theta_dot0: 0.0, q_dot0: 0.0, time: 0.1 });

const REGIME_COLORS = Object.freeze({ undamped: "#0072B2", underdamped: "#009E73",
  critical: "#D55E00", overdamped: "#CC79A7" });

/** The charts' energy curves (lab.PANELS[2]): key, legend label. */
const ENERGY_CURVES = [["stored", "Stored energy"], ["loss", "Cumulative damper loss"],
  ["motor_work", "Motor input work"], ["load_work", "Signed load work"]];

/**
 * The lab's one-second grid, numpy.linspace(0, 1, 1001) exactly (lab.GRID).
 * @returns {Float64Array} length 1001, s.
 */
export function labGrid() {
  return linspace(0.0, DURATION, GRID_POINTS);
}

/**
 * Validated lab settings (lab.Settings): the defaults with `values` over them, each a
 * number inside its slider's range.
 * @param {Object<string, number>} [values] any of k (N m/rad), c (N m s/rad), twist (rad),
 *   u, load (N m), theta_dot0, q_dot0 (rad/s), time (s).
 * @returns {Readonly<Object<string, number>>}
 * @throws {CannotCompute} an unknown control, a non-number or a value outside the range,
 *   with Python's message.
 */
export function labSettings(values = {}) {
  const names = CONTROLS.map((ctl) => ctl.name);
  const unknown = Object.keys(values).filter((n) => !names.includes(n)).sort();
  if (unknown.length) {
    throw new CannotCompute(`unknown lab control(s) [${unknown.map(pyRepr).join(", ")}]; known: ` +
      names.join(", "));
  }
  const out = {};
  for (const ctl of CONTROLS) {
    const value = values[ctl.name] === undefined ? DEFAULT_SETTINGS[ctl.name] : values[ctl.name];
    if (typeof value !== "number" && typeof value !== "bigint") {
      throw new CannotCompute(`${ctl.name} (${ctl.unit}) must be a real number, got ${pyRepr(value)}`, "TypeError");
    }
    const v = Number(value);
    if (!(ctl.low <= v && v <= ctl.high)) {
      throw new CannotCompute(`${ctl.name} (${ctl.unit}) must lie in the lab's range ` +
        `[${floatRepr(ctl.low)}, ${floatRepr(ctl.high)}], got ${pyRepr(value)}`);
    }
    out[ctl.name] = v;
  }
  return Object.freeze(out);
}

/** Python's html.escape(s, quote=True). */
function escapeHtml(s) {
  return s.replace(/&/g, "&amp;").replace(/</g, "&lt;").replace(/>/g, "&gt;")
    .replace(/"/g, "&quot;").replace(/'/g, "&#x27;");
}

/**
 * The readouts, energy table and status as the lab's HTML fragment (lab.readout_html).
 * @param {Object} values from readouts() at the replay time.
 * @param {number} time the replay time, s.
 * @param {string} regime the joint's regime.
 * @returns {string}
 */
export function readoutHtml(values, time, regime) {
  const t = fmt(time, 2);
  const cells = LAB_READOUT_ROWS.map(([key, label, unit]) =>
    `<div class="fj-readout" aria-atomic="true"><span class="fj-label">${escapeHtml(label)}` +
    `${unit ? ` (${escapeHtml(unit)})` : ""}</span>` +
    `<span class="fj-value" data-key="${key}">${fmt(values[key])}</span></div>`).join("");
  const rows = LAB_ENERGY_ROWS.map(([key, label]) =>
    `<tr aria-atomic="true"><th scope="row">${label}</th><td data-key="${key}">` +
    `${fmt(values[key])}</td></tr>`).join("");
  return `<div class="fj-readouts" data-time="${t}">` +
    `<h4>Readouts at ${t} s</h4><div class="fj-grid">${cells}</div>` +
    `<p class="fj-status" data-key="status" data-regime="${regime}">` +
    `${escapeHtml(values.status)}</p>` +
    `<h4>Energy and work at ${t} s (J)</h4><table class="fj-energy">${rows}</table>` +
    "<p class=\"fj-note\">The ledger closes: the motor's work, less the signed load work, " +
    "is what the joint gained in stored energy plus what the damper took. A negative " +
    "signed load work is energy handed in by the load. The loss is summed on its own by " +
    "Simpson's rule on 0.002 s intervals, so the residual measures that rule and " +
    "rounding, nothing else.</p></div>";
}

/**
 * The regime line above the lab's buttons as HTML (lab.status_html).
 * @param {import("./model.js").Joint} joint
 * @returns {string}
 */
export function statusHtml(joint) {
  const regime = joint.regime;
  return `<p class="fj-regime-line" data-regime="${regime}" ` +
    `style="border-left:6px solid ${REGIME_COLORS[regime]};padding-left:6px">` +
    `${escapeHtml(regimeText(joint))}</p>`;
}

/**
 * The charts' one-sentence description (LabState.description).
 * @param {Object<string, number>} settings from labSettings().
 * @param {Object<string, Float64Array>} series from labFrame(): stored, loss, motor_work, load_work (J).
 * @returns {string}
 */
export function labDescription(settings, series) {
  const s = settings;
  let text = "Twist (with its dashed relative equilibrium), motor and load angles, and " +
    `stored energy, damper loss and work over one second for k = ${formatGeneral(s.k)} N m/rad, ` +
    `c = ${formatGeneral(s.c)} N m s/rad, initial twist ${formatGeneral(s.twist)} rad, u = ${formatGeneral(s.u)} N m and ` +
    `load torque ${formatGeneral(s.load)} N m; the dotted black line marks the replay time ` +
    `${fmt(s.time, 2)} s.`;
  const zero = [];
  for (const [key, label] of ENERGY_CURVES) {
    const values = series[key];
    let peak = 0.0;
    for (let i = 0; i < values.length; i++) peak = Math.max(peak, Math.abs(values[i]));
    if (peak === 0) zero.push(label.toLowerCase());
  }
  if (zero.length > 1) {
    text += ` The ${zero.slice(0, -1).join(", ")} and ${zero[zero.length - 1]} are zero throughout and ` +
      "overlap along 0 J.";
  }
  return text;
}

/**
 * Every other CHART_STRIDE-th value, as the lab sends its curves (GRID[::stride]).
 * @param {Float64Array} values
 * @param {number} [stride=CHART_STRIDE]
 * @returns {Float64Array}
 */
export function strided(values, stride = CHART_STRIDE) {
  const out = new Float64Array(Math.ceil(values.length / stride));
  for (let i = 0; i < out.length; i++) out[i] = values[i * stride];
  return out;
}

/**
 * Everything one lab frame computes for its settings (a LabState after update()).
 * @param {Object<string, number>} [values] the controls (see labSettings()).
 * @returns {{settings: Object, joint: Joint, response: import("./exact.js").Response,
 *   t: Float64Array, series: Object<string, Float64Array>, values: Object, status: string,
 *   regime: string, regimeText: string, rows: Object, report: string, readoutHtml: string,
 *   statusHtml: string, description: string}} `t` and each series have 1001 points (s; rad
 *   for twist, twist_eq, theta, q; J for stored, loss, motor_work, load_work); `values` are
 *   the readouts at the replay time.
 * @throws {CannotCompute} settings the lab refuses, with Python's message.
 */
export function labFrame(values = {}) {
  const settings = labSettings(values);
  const joint = new Joint({ k: settings.k, c: settings.c });
  // the grid is linspace's: its basis can be evaluated the cheaper way (Response.onLinspace)
  const response = solve(joint, 0.0, { theta0: settings.twist, theta_dot0: settings.theta_dot0,
    q_dot0: settings.q_dot0, u: settings.u, load: settings.load }).onLinspace(DURATION, GRID_POINTS);
  const t = response.t;
  const series = {
    twist: response.twist,
    twist_eq: new Float64Array(t.length).fill(response.relative_equilibrium_twist),
    theta: response.theta,
    q: response.q,
    stored: response.stored_energy,
    loss: cumulativeDamperLoss(response),
    motor_work: response.motor_work,
    load_work: response.load_work,
  };
  const readoutValues = readouts(response.at(settings.time));
  return {
    settings, joint, response, t, series,
    values: readoutValues,
    status: readoutValues.status,
    regime: joint.regime,
    regimeText: regimeText(joint),
    rows: labReadoutRows(readoutValues),
    report: labReport(readoutValues, settings.time, joint),
    readoutHtml: readoutHtml(readoutValues, settings.time, joint.regime),
    statusHtml: statusHtml(joint),
    description: labDescription(settings, series),
  };
}

/** The lab's three charts (lab.PANELS): key, title, y label, curves (key, legend, colour, dashed). */
const PANELS = Object.freeze([
  ["twist", "Spring twist", "Twist (rad)", [
    ["twist", "Spring twist δ = θ − q", "twist", false],
    ["twist_eq", "Relative-equilibrium twist", "reference", true]]],
  ["angles", "Motor and load angles", "Angle (rad)", [
    ["theta", "Motor coordinate θ (joint side)", "motor", false],
    ["q", "Load angle q", "load", false]]],
  ["energy", "Stored energy and the work done", "Energy (J)", [
    ["stored", "Stored energy", "stored", false],
    ["loss", "Cumulative damper loss", "loss", false],
    ["motor_work", "Motor input work", "motor_work", false],
    ["load_work", "Signed load work", "load_work", true]]],
]);

/**
 * What the lab shows for these control values (lab.panel_view): the three charts at every
 * CHART_STRIDE-th instant, the description, the lab's readouts and regime line as HTML.
 * @param {object} values lab controls (k, c, twist, u, load, theta_dot0, q_dot0, time)
 * @returns {object} View (view/panel.js)
 */
export function panelView(values = {}) {
  const f = labFrame(values);
  const t = strided(f.t);
  const t0 = f.settings.time;
  const plots = PANELS.map(([, , ylabel, curves]) => Plot(
    curves.map(([key, label, colour, dashed]) => Curve(key, label, t, strided(f.series[key]), colour, { dashed })),
    "Time (s)", ylabel, { cursor: t0, cursor_label: `Replay time ${fmt(t0, 2)} s` }));
  return View(plots, f.description, [], "", { readouts_html: f.readoutHtml, status_html: f.statusHtml });
}
