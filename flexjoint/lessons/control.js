// Twin of flexjoint/lessons/control.py's panel: lesson 11's PD loop on the motor or the load
// encoder, the load's step response and the pole map (the poles at 40 bandwidths, the zeros of
// N_y and this setting's poles, upper half-plane), with its readouts, computed in the browser.

import { pdLoop } from "../core/control.js";
import { geomspace, linspace } from "../core/numpy.js";
import { Joint } from "../core/model.js";
import { roots } from "../core/polynomial.js";
import { floatRepr, fmt } from "../core/pyformat.js";
import { DEFAULT_ZETA } from "../core/stability.js";
import { CannotCompute, real } from "../core/validate.js";
import { Curve, Plot } from "../view/chart.js";
import { View } from "../view/panel.js";
import { short } from "./common.js";

/** How lesson 11 draws each encoder's loop: [legend, colour, line style] (control.SENSOR_STYLES). */
export const SENSOR_STYLES = Object.freeze({
  motor: ["motor encoder (y = θ)", "motor", "-"],
  load: ["load encoder (y = q)", "load", [0, [6, 2]]],
});
/** The encoders of the panel in slider order (control.SENSOR_CHOICES). */
export const SENSOR_CHOICES = Object.freeze([["motor", "motor"], ["load", "load"]]);
/** Target bandwidths the panel's slider offers, rad/s (control.BANDWIDTH_RANGE). */
export const BANDWIDTH_RANGE = Object.freeze([1.0, 40.0]);
/** Times of the step responses, s (control.STEP_TIMES). */
export const STEP_TIMES = linspace(0.0, 3.0, 601);
const UNSTABLE_YLIM = [-1.0, 3.0];
const NO_OVERSHOOT = 1e-9;

/**
 * The encoder that the panel's `sensor` slider selects (control.sensor_choice).
 * @param {*} sensor index into SENSOR_CHOICES (0 motor, 1 load)
 * @returns {string} "motor" or "load"
 * @throws {CannotCompute} not one of the indices (Python's message)
 */
export function sensorChoice(sensor) {
  const index = real(sensor, "sensor", "encoder index");
  if (!Number.isInteger(index) || index < 0 || index >= SENSOR_CHOICES.length) {
    throw new CannotCompute(`sensor (encoder index) must be 0 or 1 (motor, load), got ${floatRepr(index)}`);
  }
  return SENSOR_CHOICES[index][0];
}

function upper(poles) {
  const up = poles.filter((z) => z.im >= 0.0);
  return [Float64Array.from(up, (z) => z.re), Float64Array.from(up, (z) => z.im)];
}

// control._locus is cached per setting in Python (functools.lru_cache(64)): so here.
const LOCI = new Map();

function locus(c, sensor, k, zeta) {
  const key = `${c} ${sensor} ${k} ${zeta}`;
  if (!LOCI.has(key)) {
    const joint = new Joint({ k, c });
    const x = [], y = [];
    for (const wb of geomspace(BANDWIDTH_RANGE[0], BANDWIDTH_RANGE[1], 40)) {
      const [re, im] = upper(pdLoop(joint, wb, sensor, zeta).poles);
      x.push(...re);
      y.push(...im);
    }
    if (LOCI.size >= 64) LOCI.delete(LOCI.keys().next().value);
    LOCI.set(key, [Float64Array.from(x), Float64Array.from(y)]);
  }
  return LOCI.get(key);
}

/**
 * The panel's pole map (control.pole_map).
 * @param {import("../core/control.js").PDLoop} loop
 * @returns {object} Plot with curves locus, zeros, poles
 */
export function poleMap(loop) {
  const j = loop.joint;
  const [lx, ly] = locus(j.c, loop.sensor, j.k, loop.zeta);
  let zx, zy, zlabel;
  if (loop.sensor === "motor") {
    [zx, zy] = upper(roots([j.Jl, j.c, j.k]));
    zlabel = "zeros of N_θ (held load)";
  } else {
    [zx, zy] = j.c > 0 ? [Float64Array.of(-j.k / j.c), Float64Array.of(0.0)] : [new Float64Array(0), new Float64Array(0)];
    zlabel = "zero of N_q (−k/c)";
  }
  const [px, py] = upper(loop.poles);
  const color = SENSOR_STYLES[loop.sensor][1];
  return Plot([Curve("locus", "poles as ωb grows", lx, ly, "sky_blue", { marker: "." }),
    Curve("zeros", zlabel, zx, zy, "bluish_green", { marker: "o" }),
    Curve("poles", "poles at this ωb", px, py, color, { marker: "o" })],
  "Real part σ (1/s)", "Imaginary part ω (rad/s)");
}

/**
 * Lesson 11's panel for slider values {bandwidth, c, sensor} (control.panel_view).
 * @param {{bandwidth?: number, c?: number, sensor?: number, k?: number, zeta?: number, r?: number}} values
 *   bandwidth in rad/s, c in N m s/rad, sensor an index of SENSOR_CHOICES, k in N m/rad, r in rad
 * @returns {object} View
 */
export function panelView({ bandwidth = 8.0, c = 0.2, sensor = 0.0, k = 8.0, zeta = DEFAULT_ZETA, r = 1.0 } = {}) {
  const name = sensorChoice(sensor);
  const joint = new Joint({ k, c });
  const loop = pdLoop(joint, bandwidth, name, zeta);
  r = real(r, "r", "rad");
  const t = STEP_TIMES;
  const s = loop.step(t, r);
  const [label] = SENSOR_STYLES[name];
  const step = Plot([Curve("q", "load angle q", t, s.q, "load"),
    Curve("theta", "motor coordinate θ", t, s.theta, "motor", { linestyle: [0, [1, 1.5]] }),
    Curve("reference", "reference r", t, r, "reference", { dashed: true })],
  "Time (s)", "Angle (rad)",
  { ylim: loop.stable ? null : [r * UNSTABLE_YLIM[0], r * UNSTABLE_YLIM[1]] });
  const h = loop.held;
  const wc = loop.critical_bandwidth;
  let critical;
  if (name === "motor") critical = "none (stable)";
  else if (wc === 0.0) critical = "0 (c = 0)";
  else critical = fmt(wc, 3);
  let overshoot;
  if (loop.stable) {
    let most = -Infinity;
    for (const v of s.q) if (v > most) most = v;
    const over = most / r - 1.0;
    overshoot = over > NO_OVERSHOOT ? fmt(100.0 * over, 1) : "none";
  } else {
    overshoot = "unbounded";
  }
  const readouts = [
    ["Encoder", name],
    ["Kp = J ωb² (N m/rad)", fmt(loop.Kp, 3)],
    ["Kd = 2 ζc J ωb (N m s/rad)", fmt(loop.Kd, 3)],
    ["Closed loop", loop.stable ? "stable" : "unstable"],
    ["Critical bandwidth ωc (rad/s)", critical],
    ["Held load: ωa (rad/s)", fmt(h.antiresonance, 3)],
    ["Held load: damping ζa", fmt(h.damping_ratio, 4)],
    ["Pole nearest it: |p| (rad/s)", fmt(loop.load_pole_frequency, 3)],
    ["Pole nearest it: damping", fmt(loop.load_pole_damping, 4)],
    ["Load overshoot (%)", overshoot],
  ];
  const state = loop.stable ? "stable" : "unstable";
  const description = `PD control with the ${label} at ωb = ${short(bandwidth)} rad/s, c = ` +
    `${short(c)} N m s/rad: the loop is ${state}; the load's step response ` +
    "(top) and the closed-loop poles in the upper half-plane (bottom).";
  return View([step, poleMap(loop)], description, readouts,
    `Kp = ${fmt(loop.Kp, 3)} N m/rad, Kd = ${fmt(loop.Kd, 3)} N m s/rad.`);
}
