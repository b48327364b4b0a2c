// Twin of flexjoint/core/stability.py: which PD loops on the joint are stable (the motor
// encoder's at every gain, the load encoder's below the critical bandwidth, the one positive
// root of the Routh-Hurwitz cubic, bisected to adjacent floats) and the held load a stiff
// motor loop leaves; the same closed forms in the same order, so the same numbers to the last
// bit. Pure functions, no DOM, no dependencies besides the sibling modules.

import { pyHypot } from "./libm.js";
import { requireJoint } from "./model.js";
import { pyRepr } from "./pyformat.js";
import { CannotCompute, positive } from "./validate.js";

/** The encoders a loop can read (stability.SENSORS). */
export const SENSORS = Object.freeze(["motor", "load"]);
/** Damping ratio of the rigid-body tuning when none is given (stability.DEFAULT_ZETA). */
export const DEFAULT_ZETA = 0.7;

/**
 * stability._sensor: `sensor` if it names an encoder, else Python's message.
 * @param {*} sensor
 * @returns {string}
 * @throws {CannotCompute}
 */
export function checkSensor(sensor) {
  if (typeof sensor !== "string" || !SENSORS.includes(sensor)) {
    throw new CannotCompute(`sensor must be one of ${SENSORS.map(pyRepr).join(", ")} (the encoder ` +
      `the loop reads), got ${pyRepr(sensor)}`);
  }
  return sensor;
}

/**
 * stability._zeta: the tuning's damping ratio as a finite number > 0.
 * @param {*} zeta
 * @returns {number}
 * @throws {CannotCompute}
 */
export function checkZeta(zeta) {
  return positive(zeta, "zeta", "damping ratio of the tuning, dimensionless");
}

/**
 * stability._bisect: bisect f (f(lo) > 0 >= f(hi)) until lo and hi are adjacent floats.
 * @param {function(number): number} f
 * @param {number} lo
 * @param {number} hi
 * @returns {number} hi
 */
export function bisect(f, lo, hi) {
  for (;;) {
    const mid = 0.5 * (lo + hi);
    if (!(lo < mid && mid < hi)) return hi;
    if (f(mid) > 0.0) lo = mid;
    else hi = mid;
  }
}

/**
 * The load swinging on the spring against a motor held still (stability.held_load).
 * @param {import("./model.js").Joint} joint
 * @returns {{antiresonance: number, damping_ratio: number, pole: {re: number, im: number}, bandwidth: number}}
 *   rad/s, dimensionless, 1/s, rad/s
 */
export function heldLoad(joint) {
  requireJoint(joint);
  const wa = joint.antiresonance;
  const za = joint.c / (2.0 * Math.sqrt(joint.k * joint.Jl));
  const pole = za < 1.0 ? { re: -za * wa, im: wa * Math.sqrt((1.0 - za) * (1.0 + za)) }
    : { re: -wa / (za + Math.sqrt((za - 1.0) * (za + 1.0))), im: 0.0 };
  const g = 1.0 + 2.0 * za * za;
  return { antiresonance: wa, damping_ratio: za, pole, bandwidth: wa * Math.sqrt(g + pyHypot(g, 1.0)) };
}

/**
 * The bandwidth above which the PD loop is unstable, rad/s (stability.critical_bandwidth).
 * @param {import("./model.js").Joint} joint
 * @param {string} sensor "motor" or "load"
 * @param {number} [zeta=DEFAULT_ZETA]
 * @returns {number} Infinity (motor), 0 (load, c = 0) or omega_a x_c
 */
export function criticalBandwidth(joint, sensor, zeta = DEFAULT_ZETA) {
  requireJoint(joint);
  checkSensor(sensor);
  const z = checkZeta(zeta);
  if (sensor === "motor") return Infinity;
  if (joint.c === 0.0) return 0.0;
  const za = joint.c / (2.0 * Math.sqrt(joint.k * joint.Jl));
  const rho = joint.Jm / joint.total_inertia;
  const c0 = z * za, c1 = z * z * (4.0 * za * za - rho), c2 = 2.0 * z * za * (2.0 * za * za - rho);
  const c3 = -rho * za * za;
  const P = (x) => ((c3 * x + c2) * x + c1) * x + c0;
  let lo = 1.0, hi = 1.0;
  if (P(1.0) > 0.0) {
    while (P(hi) > 0.0) { lo = hi; hi = 2.0 * hi; }
  } else {
    while (P(lo) <= 0.0) { hi = lo; lo = 0.5 * lo; }
  }
  return joint.antiresonance * bisect(P, lo, hi);
}
