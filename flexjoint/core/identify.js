// Twin of flexjoint/core/identify.py's lesson-09 experiment: the tap test as two noisy encoders
// record it (ringdown_measurement, with numpy's standard normals handed over, since the
// browser has no numpy generator), the hand method (decrement_estimate) and a fit's decay
// (RingdownFit.decay). The least-squares fit itself (identify_ringdown, scipy) has no twin:
// a browser view looks its results up in a table Python computed.
// Pure functions, no DOM, no dependencies besides the sibling modules.

import { solve } from "./exact.js";
import { linspace } from "./numpy.js";
import { CannotCompute } from "./validate.js";

/** A tap on the load: the load's speed just after it, rad/s (identify.TAP_SPEED). */
export const TAP_SPEED = 2.0;
/** Sample rate of lesson 9's encoders, Hz (identify.RINGDOWN_RATE). */
export const RINGDOWN_RATE = 1000;

/**
 * Python's round(x) of a float to an int: the nearest integer, ties to even.
 * @param {number} x finite
 * @returns {number}
 */
function roundHalfEven(x) {
  const r = Math.round(x);
  return r - x === 0.5 && r % 2 !== 0 ? r - 1 : r;
}

/**
 * Lesson 9's tap test, measured: sample times and the noisy twist (identify.ringdown_measurement).
 * The joint is at rest when a tap gives the load TAP_SPEED; both encoders sample at
 * RINGDOWN_RATE and add `noise` times numpy's standard normals: `normal` holds
 * `default_rng(seed).standard_normal(2 m)` for some m >= n, and standard_normal((2, n)) is
 * its first 2 n numbers, row by row (the motor's n, then the load's).
 * @param {import("./model.js").Joint} joint the true joint
 * @param {number} noise standard deviation of each encoder's noise, rad (>= 0)
 * @param {number} duration length of the record, s
 * @param {ArrayLike<number>} normal standard normals, at least 2 n of them
 * @returns {{t: Float64Array, twist: Float64Array}} times (s) and measured motor coordinate
 *   minus measured load angle (rad), n = round(duration RINGDOWN_RATE) + 1 samples
 * @throws {CannotCompute} fewer than 2 n standard normals
 */
export function ringdownMeasurement(joint, noise, duration, normal) {
  const n = roundHalfEven(duration * RINGDOWN_RATE) + 1;
  if (normal.length < 2 * n) {
    throw new CannotCompute(`a record of ${n} samples needs ${2 * n} standard normals, got ${normal.length}`);
  }
  const t = linspace(0.0, duration, n);
  const r = solve(joint, t, { q_dot0: TAP_SPEED });
  const theta = r.theta;
  const q = r.q;
  const twist = new Float64Array(n);
  for (let i = 0; i < n; i++) twist[i] = (theta[i] + noise * normal[i]) - (q[i] + noise * normal[n + i]);
  return { t, twist };
}

/**
 * Stiffness and damping from a log decrement and a damped frequency, the hand method
 * (identify.decrement_estimate). Python squares with `**`, C's pow, which may differ from
 * the product used here by one unit in the last place.
 * @param {number} logDecrement ln of the ratio of two peaks one damped period apart
 * @param {number} dampedFrequency 2 pi / Td, rad/s
 * @param {number} reducedInertia mu = Jm Jl / (Jm + Jl), kg m^2
 * @returns {[number, number]} k (N m/rad) and c (N m s/rad)
 */
export function decrementEstimate(logDecrement, dampedFrequency, reducedInertia) {
  const delta = logDecrement;
  const zeta = delta / Math.sqrt(4.0 * (Math.PI * Math.PI) + delta * delta);
  const wn = dampedFrequency / Math.sqrt(1.0 - zeta * zeta);
  const k = reducedInertia * (wn * wn);
  return [k, 2.0 * zeta * Math.sqrt(k * reducedInertia)];
}

/**
 * A fit of a free decay of the twist as identify_ringdown returned it (identify.RingdownFit),
 * made from its attributes (Python's names), not computed here.
 */
export class RingdownFit {
  /**
   * @param {object} fields k, c, zeta, natural_frequency, damped_frequency, log_decrement,
   *   log_decrement_initial, damped_frequency_initial, offset, amplitude, phase, t0 (SI units,
   *   as RingdownFit's) and peaks (indices of the turning points used)
   */
  constructor(fields) {
    Object.assign(this, fields);
    /** How many turning points the log decrement used. */
    this.n_peaks = fields.peaks.length;
    Object.freeze(this);
  }

  /**
   * The fitted decay at times `t`, rad (RingdownFit.decay):
   * offset + amplitude exp(-sigma (t - t0)) cos(omega_d (t - t0) + phase).
   * @param {ArrayLike<number>} t times, s
   * @returns {Float64Array}
   */
  decay(t) {
    const sigma = this.zeta * this.natural_frequency;
    const out = new Float64Array(t.length);
    for (let i = 0; i < t.length; i++) {
      const tau = t[i] - this.t0;
      out[i] = this.offset + this.amplitude * Math.exp(-sigma * tau) * Math.cos(this.damped_frequency * tau + this.phase);
    }
    return out;
  }
}
