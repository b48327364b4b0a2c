// Twin of flexjoint/lessons/shaping.py's panel: lesson 10's torque step shaped for one
// stiffness driving a joint of another, the command, and both shapers' sensitivity to the
// stiffness with this setting marked, computed in the browser.

import { Joint } from "../core/model.js";
import { linspace } from "../core/numpy.js";
import { solvePiecewise } from "../core/piecewise.js";
import { floatRepr, fmt, formatFloat, pyRepr } from "../core/pyformat.js";
import { residualVibration, settlingTime, shapedStep, shaperSensitivity } from "../core/shaping.js";
import { CannotCompute, positive, real } from "../core/validate.js";
import { Curve, Plot } from "../view/chart.js";
import { View } from "../view/panel.js";
import { LESSON_TIMES, short } from "./common.js";

/** How lesson 10 draws each shaper: [legend, colour, line style] (shaping.SHAPER_STYLES). */
export const SHAPER_STYLES = Object.freeze({
  none: ["plain step", "reddish_purple", "-"],
  zv: ["ZV", "blue", "-"],
  zvd: ["ZVD", "bluish_green", [0, [7, 2.5]]],
});
/** The shaper kinds of the panel in slider order, and what the slider shows (shaping.SHAPER_CHOICES). */
export const SHAPER_CHOICES = Object.freeze([["none", "none"], ["zv", "ZV"], ["zvd", "ZVD"]]);

/**
 * The shaper that the panel's `kind` slider selects (shaping.shaper_choice).
 * @param {*} kind index into SHAPER_CHOICES (0, 1 or 2), dimensionless.
 * @returns {string[]} [name, label].
 * @throws {CannotCompute} `kind` is not one of the indices (Python's message).
 */
export function shaperChoice(kind) {
  const index = real(kind, "kind", "shaper index");
  if (!Number.isInteger(index) || index < 0 || index >= SHAPER_CHOICES.length) {
    throw new CannotCompute(`kind (shaper index) must be 0, 1 or 2 (none, ZV, ZVD), got ${floatRepr(index)}`);
  }
  return SHAPER_CHOICES[index];
}
/** Stiffnesses the panel's sliders offer, N m/rad (shaping.SHAPING_K_RANGE). */
export const SHAPING_K_RANGE = Object.freeze([2.0, 32.0]);
/** A residual vibration below this, rad, is rounding: shown as none (shaping._NO_RINGING). */
const NO_RINGING = 1e-12;

/**
 * The marker of one setting on sensitivityPlot (shaping.sensitivity_mark).
 * @param {number} x the ratio, or the true stiffness in N m/rad
 * @param {number} value relative residual vibration, a share (drawn in %)
 * @returns {object} Curve "now"
 */
export function sensitivityMark(x, value) {
  return Curve("now", "this setting", x, 100.0 * value, "black", { marker: "o" });
}

/**
 * ZV's and ZVD's residual vibration relative to the plain step against the stiffness error
 * (shaping.sensitivity_plot).
 * @param {import("../core/model.js").Joint} joint the assumed joint
 * @param {ArrayLike<number>} ratios true over assumed stiffness
 * @param {{limit?: number, against?: string, mark?: [number, number]|null}} [options]
 * @returns {object} Plot with curves zv, zvd (%), limit (and now)
 */
export function sensitivityPlot(joint, ratios, { limit = 0.05, against = "ratio", mark = null } = {}) {
  if (against !== "ratio" && against !== "stiffness") {
    throw new CannotCompute(`against must be 'ratio' or 'stiffness', got ${pyRepr(against)}`);
  }
  const r = Float64Array.from(ratios);
  const x = against === "ratio" ? r : r.map((v) => v * joint.k);
  const curves = ["zv", "zvd"].map((kind) => {
    const y = shaperSensitivity(joint, kind, r).map((v) => 100.0 * v);
    return Curve(kind, `${SHAPER_STYLES[kind][0]} shaper`, x, y, SHAPER_STYLES[kind][1],
      { linestyle: SHAPER_STYLES[kind][2] });
  });
  curves.push(Curve("limit", `${short(100 * limit)} % of the plain step's`, x, 100.0 * limit, "vermillion",
    { dashed: true }));
  if (mark !== null) curves.push(sensitivityMark(...mark));
  if (against === "ratio") return Plot(curves, "True / assumed stiffness (ratio)", "Residual vibration (% of plain step)");
  return Plot(curves, "True stiffness k (N m/rad)", "Vibration (%)");
}

// shaping._sensitivity_curves is cached per design in Python (functools.lru_cache(64)): so here.
const CURVES = new Map();

function sensitivityCurves(kAssumed, c) {
  const key = `${kAssumed} ${c}`;
  if (!CURVES.has(key)) {
    const [lo, hi] = SHAPING_K_RANGE;
    const ratios = linspace(lo / kAssumed, hi / kAssumed, 121);
    if (CURVES.size >= 64) CURVES.delete(CURVES.keys().next().value);
    CURVES.set(key, sensitivityPlot(new Joint({ k: kAssumed, c }), ratios, { against: "stiffness" }));
  }
  return CURVES.get(key);
}

/**
 * Lesson 10's panel for slider values {k_assumed, k_true, kind} (shaping.panel_view).
 * @param {{k_assumed?: number, k_true?: number, kind?: number, c?: number, u?: number}} values
 *   stiffnesses in N m/rad, kind an index of SHAPER_CHOICES, c in N m s/rad, u in N m
 * @returns {object} View
 */
export function panelView({ k_assumed = 8.0, k_true = 8.0, kind = 1.0, c = 0.2, u = 1.0 } = {}) {
  k_assumed = positive(k_assumed, "k_assumed", "N m/rad");
  k_true = positive(k_true, "k_true", "N m/rad");
  const [name, label] = shaperChoice(kind);
  const assumed = new Joint({ k: k_assumed, c });
  const trueJoint = new Joint({ k: k_true, c });
  const segments = shapedStep(assumed, name, u);
  const plainSegments = [[0.0, u]];
  const t = LESSON_TIMES;
  const shaped = solvePiecewise(trueJoint, t, segments);
  const plain = solvePiecewise(trueJoint, t, plainSegments);
  const vibration = residualVibration(trueJoint, segments);
  const R = vibration < NO_RINGING ? 0.0 : vibration;   // rounding, as shaping.py
  const R0 = residualVibration(trueJoint, plainSegments);
  const eqs = shaped.relative_equilibrium_twist;
  const eq = eqs[eqs.length - 1];
  const [, color, style] = SHAPER_STYLES[name];
  const legend = name === "none" ? "plain step (no shaper)" : `${label}-shaped step`;
  const shapedTwist = shaped.twist;
  const twistPlot = Plot([
    Curve("plain", "plain step", t, plain.twist, "reddish_purple", { linestyle: [0, [1, 1.5]] }),
    Curve("shaped", legend, t, shapedTwist, color, { linestyle: style }),
    Curve("equilibrium", "equilibrium twist", t, eq, "reference", { dashed: true })],
  "Time (s)", "Twist (rad)");
  const torquePlot = Plot([Curve("command", legend, t, shaped.u, color, { linestyle: style })],
    "Time (s)", "Torque u (N m)");
  const ratio = k_true / k_assumed;
  const base = sensitivityCurves(k_assumed, c);
  const sensitivity = { ...base, curves: [...base.curves, sensitivityMark(k_true, R / R0)] };
  const settle = settlingTime(t, shapedTwist, eq);
  const times = segments.map(([s]) => s);
  let previous = 0.0;
  const amplitudes = segments.map(([, v]) => {
    const a = (v - previous) / u;
    previous = v;
    return a;
  });
  const g = (x) => formatFloat(x, "g");
  const readouts = [
    ["Shaper", label],
    ["Designed for fd (Hz)", fmt(assumed.damped_frequency_hz, 4)],
    ["True fd (Hz)", fmt(trueJoint.damped_frequency_hz, 4)],
    ["Impulse amplitudes", amplitudes.map((a) => fmt(a, 4)).join(" / ")],
    ["Impulse times (s)", times.map((s) => fmt(s, 4)).join(" / ")],
    ["Command complete after (s)", fmt(times[times.length - 1], 4)],
    ["Residual vibration R (rad)", fmt(R)],
    ["R relative to the plain step (%)", fmt(100.0 * R / R0, 2)],
    ["Twist within ±5 % of δ_eq from (s)", Number.isFinite(settle) ? fmt(settle, 3) : `> ${g(t[t.length - 1])}`],
  ];
  const how = name === "none" ? "unshaped" : `${label}-shaped for k = ${g(k_assumed)} N m/rad`;
  const description = `A ${g(u)} N m torque step, ${how}, drives a joint of k = ${g(k_true)} N m/rad: ` +
    `it leaves ${fmt(100 * R / R0, 1)} % of the plain step's ringing (${fmt(R, 4)} rad).`;
  return View([twistPlot, torquePlot, sensitivity], description, readouts,
    `True / assumed stiffness = ${fmt(ratio, 3)}.`);
}
