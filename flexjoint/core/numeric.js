// Twin of flexjoint/core/numeric.py: classical fourth-order Runge-Kutta integration of the two
// original equations (Jm theta'' = u - tau_s, Jl q'' = tau_s - load) with a fixed step, the
// same IEEE operations in the same order as Python's scalar inner loop (_rk4), so the states
// are the same numbers to the last bit; with simulate()'s validation and messages.
// (Python's RuntimeWarning beyond RK4's stability limit has no twin: the browser shows the
// growing twist instead.) Pure functions, no DOM, no dependencies besides the sibling modules.

import { CannotCompute, nonnegative, positive, real } from "./validate.js";
import { floatRepr, formatThousands } from "./pyformat.js";
import { requireJoint } from "./model.js";

/** Default RK4 step, s (numeric.DEFAULT_STEP). */
export const DEFAULT_STEP = 1e-4;
/** Most steps one simulate() call takes (numeric.MAX_STEPS). */
export const MAX_STEPS = 10000000;
/** RK4 is stable for an undamped oscillator while h omega_n <= 2 sqrt(2) (numeric.RK4_STABILITY_LIMIT). */
export const RK4_STABILITY_LIMIT = 2.0 * Math.sqrt(2.0);

/** Python's round(x) of a finite float: to the nearest integer, ties to even. */
function pyRound(x) {
  if (!Number.isFinite(x)) {
    throw new CannotCompute(Number.isNaN(x) ? "cannot convert float NaN to integer"
      : "cannot convert float infinity to integer", Number.isNaN(x) ? "ValueError" : "OverflowError");
  }
  const r = Math.round(x);
  return r - x === 0.5 && r % 2 !== 0 ? r - 1 : r;
}

/**
 * An RK4 trajectory on a uniform time grid (numeric.Trajectory): `t` (s) and the state
 * rows theta, q (rad), theta_dot, q_dot (rad/s), each a Float64Array of steps + 1 values.
 */
export class Trajectory {
  /**
   * @param {import("./model.js").Joint} joint
   * @param {Float64Array} t grid times 0, h, ..., duration, s
   * @param {Float64Array[]} state [theta, q, theta_dot, q_dot]
   * @param {number} u reflected motor torque, N m
   * @param {number} load signed load torque, N m
   * @param {number} h the step, s
   */
  constructor(joint, t, state, u, load, h) {
    this.joint = joint;
    this.t = t;
    this.state = state;
    this.u = u;
    this.load = load;
    this.h = h;
    Object.freeze(this);
  }

  /** Motor coordinate at each grid time, rad. @type {Float64Array} */
  get theta() { return this.state[0]; }
  /** Load angle at each grid time, rad. @type {Float64Array} */
  get q() { return this.state[1]; }
  /** Motor speed at each grid time, rad/s. @type {Float64Array} */
  get theta_dot() { return this.state[2]; }
  /** Load speed at each grid time, rad/s. @type {Float64Array} */
  get q_dot() { return this.state[3]; }

  /** The state at the last grid time, [theta, q, theta_dot, q_dot]. @type {number[]} */
  get final() {
    const n = this.t.length - 1;
    return this.state.map((row) => row[n]);
  }

  /** theta - q at each grid time, rad. @type {Float64Array} */
  get twist() {
    const [th, q] = this.state;
    const out = new Float64Array(th.length);
    for (let i = 0; i < th.length; i++) out[i] = th[i] - q[i];
    return out;
  }

  /** Coupling torque on the load, k (theta - q) + c (theta_dot - q_dot), N m. @type {Float64Array} */
  get transmitted_torque() {
    const [th, q, w, v] = this.state;
    const { k, c } = this.joint;
    const out = new Float64Array(th.length);
    for (let i = 0; i < th.length; i++) out[i] = k * (th[i] - q[i]) + c * (w[i] - v[i]);
    return out;
  }

  /** Kinetic plus spring energy, J. @type {Float64Array} */
  get stored_energy() {
    const [th, q, w, v] = this.state;
    const { k, Jm, Jl } = this.joint;
    const out = new Float64Array(th.length);
    for (let i = 0; i < th.length; i++) {
      const d = th[i] - q[i];
      out[i] = 0.5 * (Jm * (w[i] * w[i]) + Jl * (v[i] * v[i]) + k * (d * d));
    }
    return out;
  }
}

/**
 * Integrate the flexible joint with classical RK4 and a fixed step (numeric.simulate).
 * @param {import("./model.js").Joint} joint
 * @param {number} duration end time, s (>= 0), a whole number of steps h
 * @param {{theta0?: number, q0?: number, theta_dot0?: number, q_dot0?: number, u?: number,
 *   load?: number, h?: number}} [options] rad, rad/s, N m; h in s (default 1e-4)
 * @returns {Trajectory}
 * @throws {CannotCompute} Python's messages for a bad input or a duration that is not a
 *   whole number of steps.
 */
export function simulate(joint, duration, { theta0 = 0.0, q0 = 0.0, theta_dot0 = 0.0, q_dot0 = 0.0,
  u = 0.0, load = 0.0, h = DEFAULT_STEP } = {}) {
  const T = nonnegative(duration, "duration", "s");
  const step = positive(h, "h", "s");
  requireJoint(joint);
  const steps = pyRound(T / step);
  if (!(Math.abs(steps * step - T) <= 1e-12 + 1e-9 * step)) {
    throw new CannotCompute(
      `duration (s) must be a whole number of steps h = ${floatRepr(step)} s, got ${floatRepr(T)}`);
  }
  if (steps > MAX_STEPS) {
    throw new CannotCompute(
      `duration (s) = ${floatRepr(T)} with h = ${floatRepr(step)} s needs ${formatThousands(BigInt(steps))} ` +
      `RK4 steps (at most ${formatThousands(MAX_STEPS)}); use a shorter duration or a longer step h (s)`);
  }
  const y0 = [real(theta0, "theta0", "rad"), real(q0, "q0", "rad"), real(theta_dot0, "theta_dot0", "rad/s"),
    real(q_dot0, "q_dot0", "rad/s")];
  const uu = real(u, "u", "N m");
  const ll = real(load, "load", "N m");
  const t = new Float64Array(steps + 1);
  for (let i = 0; i <= steps; i++) t[i] = step * i;
  return new Trajectory(joint, t, rk4(joint, y0, uu, ll, step, steps), uu, ll, step);
}

/** numeric._rk4: the states of `steps` RK4 steps from y, in Python's order of operations. */
function rk4(joint, y, u, load, h, steps) {
  const { k, c, Jm, Jl } = joint;
  const half = 0.5 * h;
  const sixth = h / 6.0;
  let [th, q, w, v] = y;
  const TH = new Float64Array(steps + 1);
  const Q = new Float64Array(steps + 1);
  const W = new Float64Array(steps + 1);
  const V = new Float64Array(steps + 1);
  TH[0] = th; Q[0] = q; W[0] = w; V[0] = v;
  for (let i = 1; i <= steps; i++) {
    let tau = k * (th - q) + c * (w - v);
    const a1 = (u - tau) / Jm;
    const b1 = (tau - load) / Jl;
    const th2 = th + half * w;
    const q2 = q + half * v;
    const w2 = w + half * a1;
    const v2 = v + half * b1;
    tau = k * (th2 - q2) + c * (w2 - v2);
    const a2 = (u - tau) / Jm;
    const b2 = (tau - load) / Jl;
    const th3 = th + half * w2;
    const q3 = q + half * v2;
    const w3 = w + half * a2;
    const v3 = v + half * b2;
    tau = k * (th3 - q3) + c * (w3 - v3);
    const a3 = (u - tau) / Jm;
    const b3 = (tau - load) / Jl;
    const th4 = th + h * w3;
    const q4 = q + h * v3;
    const w4 = w + h * a3;
    const v4 = v + h * b3;
    tau = k * (th4 - q4) + c * (w4 - v4);
    const a4 = (u - tau) / Jm;
    const b4 = (tau - load) / Jl;
    th = th + sixth * (w + 2.0 * w2 + 2.0 * w3 + w4);
    q = q + sixth * (v + 2.0 * v2 + 2.0 * v3 + v4);
    w = w + sixth * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
    v = v + sixth * (b1 + 2.0 * b2 + 2.0 * b3 + b4);
    TH[i] = th; Q[i] = q; W[i] = w; V[i] = v;
  }
  return [TH, Q, W, V];
}
