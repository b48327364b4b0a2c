// Twin of flexjoint/core/shaping.py: zero-vibration input shapers (ZV, ZVD) for the joint's
// twist mode, the residual vibration a torque history leaves (the amplitude of the twist's
// oscillation once the command is complete), the sensitivity of a shaper to a wrong stiffness,
// the plain or shaped step's segments and the settling time; the same formulas, validation and
// messages as Python (exp correctly rounded as glibc's, math.hypot as CPython's). Pure
// functions, no DOM, no dependencies besides the sibling modules.

import { CannotCompute, real } from "./validate.js";
import { floatRepr, formatFloat, pyRepr } from "./pyformat.js";
import { exp, pyHypot } from "./libm.js";
import { requireJoint } from "./model.js";
import { solvePiecewise } from "./piecewise.js";

/** The shapers shaper() designs (shaping.KINDS). */
export const KINDS = Object.freeze(["zv", "zvd"]);

/** The damped frequency of `joint`, rad/s, or Python's message naming `name`. */
function oscillating(joint, name) {
  const wd = joint.damped_frequency;
  if (Number.isNaN(wd)) {
    throw new CannotCompute(
      `${name}: the damping ratio zeta = ${formatFloat(joint.damping_ratio, ".6g")} (c = ${floatRepr(joint.c)} ` +
      `N m s/rad, k = ${floatRepr(joint.k)} N m/rad) is 1 or more, so the twist does not ` +
      "oscillate: there is no vibration to cancel or measure");
  }
  return wd;
}

/**
 * Impulse times and amplitudes of a zero-vibration input shaper (shaping.Shaper).
 */
export class Shaper {
  /**
   * @param {string} kind "zv" or "zvd"
   * @param {Float64Array} times impulse times, s (the first is 0)
   * @param {Float64Array} amplitudes dimensionless, summing to 1
   * @param {number} damped_frequency omega_d designed for, rad/s
   * @param {number} damping_ratio zeta designed for
   */
  constructor(kind, times, amplitudes, damped_frequency, damping_ratio) {
    this.kind = kind;
    this.times = times;
    this.amplitudes = amplitudes;
    this.delay = times[times.length - 1];
    this.damped_frequency = damped_frequency;
    this.damping_ratio = damping_ratio;
    Object.freeze(this);
  }

  /**
   * A torque step of size u, shaped: [start s, torque N m] per stair (Shaper.shape_step).
   * @param {number} u N m
   * @returns {Array<[number, number]>} the last stair is exactly u
   */
  shapeStep(u) {
    const size = real(u, "u", "N m");
    const out = [];
    let sum = 0.0;
    for (let i = 0; i < this.amplitudes.length; i++) {
      sum += this.amplitudes[i];
      out.push([this.times[i], size * sum]);
    }
    out[out.length - 1][1] = size;
    return out;
  }
}

/**
 * Design a zero-vibration input shaper for a joint's twist mode (shaping.shaper).
 * @param {import("./model.js").Joint} joint 0 <= zeta < 1
 * @param {string} [kind="zv"] "zv" or "zvd"
 * @returns {Shaper}
 * @throws {CannotCompute} an unknown kind or a twist that does not oscillate.
 */
export function shaper(joint, kind = "zv") {
  requireJoint(joint);
  if (!KINDS.includes(kind)) {
    throw new CannotCompute(`kind must be one of ${KINDS.map(pyRepr).join(", ")}, got ${pyRepr(kind)}`);
  }
  const wd = oscillating(joint, "joint");
  const sigma = joint.c / (2.0 * joint.reduced_inertia);
  const K = exp(-Math.PI * sigma / wd);
  const half = Math.PI / wd;
  let amplitudes;
  let times;
  if (kind === "zv") {
    amplitudes = Float64Array.of(1.0 / (1.0 + K), K / (1.0 + K));
    times = Float64Array.of(0.0, half);
  } else {
    const d = (1.0 + K) * (1.0 + K);
    amplitudes = Float64Array.of(1.0 / d, (2.0 * K) / d, (K * K) / d);
    times = Float64Array.of(0.0, half, 2.0 * half);
  }
  return new Shaper(kind, times, amplitudes, wd, joint.damping_ratio);
}

/**
 * Amplitude of the twist oscillation a torque history leaves, rad (shaping.residual_vibration).
 * @param {import("./model.js").Joint} joint zeta < 1
 * @param {Array<Array<number>>} segments as for solvePiecewise
 * @param {{theta0?: number, q0?: number, theta_dot0?: number, q_dot0?: number}} [initial]
 * @returns {number} R = hypot(x, (v + sigma x)/omega_d) at the last segment's start
 */
export function residualVibration(joint, segments, initial = {}) {
  requireJoint(joint);
  const wd = oscillating(joint, "joint");
  const tableEnd = solvePiecewise(joint, 0.0, segments, initial);
  const starts = tableEnd.starts;
  const end = tableEnd.at(starts[starts.length - 1]);
  const x = end.twist - end.relative_equilibrium_twist;
  const v = end.twist_rate;
  const sigma = joint.c / (2.0 * joint.reduced_inertia);
  return pyHypot(x, (v + sigma * x) / wd);
}

/**
 * Residual vibration of a shaped step on joints k_true = ratio k, over that of the plain
 * step (shaping.shaper_sensitivity).
 * @param {import("./model.js").Joint} joint the joint the shaper is designed for
 * @param {string} [kind="zv"]
 * @param {number|ArrayLike<number>} [ratios=[0.5, 0.75, 1.0, 1.25, 1.5]] > 0
 * @returns {number|Float64Array} dimensionless, the shape of `ratios`
 */
export function shaperSensitivity(joint, kind = "zv", ratios = [0.5, 0.75, 1.0, 1.25, 1.5]) {
  const design = shaper(joint, kind);
  const unit = "true over assumed stiffness, dimensionless";
  const scalar = typeof ratios === "number";
  const r = scalar ? Float64Array.of(ratios) : Float64Array.from(ratios);
  let lo = Infinity;
  for (let i = 0; i < r.length; i++) {
    if (!Number.isFinite(r[i])) throw new CannotCompute(`ratios (${unit}) must be finite, got np.float64(${floatRepr(r[i])})`);
    lo = Math.min(lo, r[i]);
  }
  if (r.length && lo <= 0) throw new CannotCompute(`ratios (${unit}) must be greater than 0, got ${floatRepr(lo)}`);
  const steps = design.shapeStep(1.0);
  const out = new Float64Array(r.length);
  for (let i = 0; i < r.length; i++) {
    const trueJoint = joint.replace({ k: r[i] * joint.k });
    oscillating(trueJoint, `ratios: at ratio ${floatRepr(r[i])} the true joint`);
    out[i] = residualVibration(trueJoint, steps) / residualVibration(trueJoint, [[0.0, 1.0]]);
  }
  return scalar ? out[0] : out;
}

/**
 * The torque segments of a step of u, plain ("none") or shaped for `joint` (shaping.shaped_step).
 * @param {import("./model.js").Joint} joint
 * @param {string} kind "none", "zv" or "zvd"
 * @param {number} [u=1.0] N m
 * @returns {Array<[number, number]>}
 */
export function shapedStep(joint, kind, u = 1.0) {
  if (kind === "none") return [[0.0, u]];
  return shaper(joint, kind).shapeStep(u);
}

/**
 * When the twist enters, for good, the band +-band |equilibrium| about it, s (shaping.settling_time).
 * @param {ArrayLike<number>} t s
 * @param {ArrayLike<number>} twist rad
 * @param {number} equilibrium rad
 * @param {number} [band=0.05]
 * @returns {number} t[0] if it never leaves, Infinity if still outside at the end
 */
export function settlingTime(t, twist, equilibrium, band = 0.05) {
  const limit = band * Math.abs(equilibrium);
  let last = -1;
  for (let i = 0; i < twist.length; i++) if (Math.abs(twist[i] - equilibrium) > limit) last = i;
  if (last < 0) return t[0];
  return last + 1 < t.length ? t[last + 1] : Infinity;
}

/**
 * The run of ratios around 1 over which a sensitivity stays within `limit` (shaping.tolerance_band).
 * @param {ArrayLike<number>} ratios increasing
 * @param {ArrayLike<number>} values relative vibration at each ratio
 * @param {number} [limit=0.05]
 * @returns {[number, number]}
 */
export function toleranceBand(ratios, values, limit = 0.05) {
  let i = 0;
  for (let j = 1; j < ratios.length; j++) if (Math.abs(ratios[j] - 1.0) < Math.abs(ratios[i] - 1.0)) i = j;
  if (values[i] > limit) {
    throw new CannotCompute(`values exceed limit ${floatRepr(limit)} at the ratio nearest 1 (np.float64(${floatRepr(ratios[i])}))`);
  }
  let lo = i;
  let hi = i;
  while (lo > 0 && values[lo - 1] <= limit) lo--;
  while (hi < ratios.length - 1 && values[hi + 1] <= limit) hi++;
  return [ratios[lo], ratios[hi]];
}
