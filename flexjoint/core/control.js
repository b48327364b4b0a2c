// Twin of flexjoint/core/control.py (and its step response, loop_response.py): PD position
// control u = Kp (r - y) - Kd y' with the motor or the load encoder, tuned as a rigid body
// (Kp = J wb^2, Kd = 2 zeta J wb); its characteristic polynomial, its poles (the roots of the
// polynomial, polished by Newton's method as Python polishes its eigenvalues), stability by
// the closed-form critical bandwidth, the pole nearest the held load, and the exact step
// response by the matrix exponential of the augmented state matrix, the same steps as Python.
// Pure functions, no DOM, no dependencies besides the sibling modules.

import { expm } from "./expm.js";
import { requireJoint } from "./model.js";
import { cabs, cdiv, polyder, polyval, roots } from "./polynomial.js";
import { floatRepr } from "./pyformat.js";
import { DEFAULT_ZETA, checkSensor, checkZeta, criticalBandwidth, heldLoad } from "./stability.js";
import { CannotCompute, positive, real, timesRange } from "./validate.js";

/** Largest 1-norm of A t for which the step is the augmented exponential's column (loop_response._EARLY). */
const EARLY = 5.371920351148152 * 64;

/**
 * PD gains that give a rigid body of inertia Jm + Jl the bandwidth (control.pd_gains).
 * @param {import("./model.js").Joint} joint
 * @param {number} bandwidth omega_b, rad/s (> 0)
 * @param {number} [zeta=DEFAULT_ZETA]
 * @returns {{Kp: number, Kd: number}} N m/rad, N m s/rad
 */
export function pdGains(joint, bandwidth, zeta = DEFAULT_ZETA) {
  requireJoint(joint);
  const wb = positive(bandwidth, "bandwidth", "rad/s");
  const z = checkZeta(zeta);
  const J = joint.total_inertia;
  const Kp = J * wb * wb, Kd = 2.0 * z * J * wb;
  if (!(Kp > 0 && Kp < Infinity && Kd > 0 && Kd < Infinity)) {
    throw new CannotCompute(`bandwidth (rad/s) = ${floatRepr(bandwidth)} with zeta = ${floatRepr(zeta)} gives ` +
      `gains Kp = ${floatRepr(Kp)} N m/rad, Kd = ${floatRepr(Kd)} N m s/rad outside floating-point range`);
  }
  return { Kp, Kd };
}

/**
 * The closed loop's characteristic polynomial s^2 D + (Kd s + Kp) N_y, highest power first
 * (control._coefficients, unchecked gains).
 * @param {import("./model.js").Joint} j
 * @param {number} Kp N m/rad
 * @param {number} Kd N m s/rad
 * @param {string} sensor "motor" or "load"
 * @returns {Float64Array} [a4, a3, a2, a1, a0]
 */
export function characteristicPolynomial(j, Kp, Kd, sensor) {
  const { k, c, Jm, Jl } = j;
  const J = j.total_inertia;
  return sensor === "motor"
    ? Float64Array.of(Jm * Jl, c * J + Kd * Jl, k * J + Kp * Jl + Kd * c, Kp * c + Kd * k, Kp * k)
    : Float64Array.of(Jm * Jl, c * J, k * J + Kd * c, Kd * k + Kp * c, Kp * k);
}

/** Python's round(): to the nearest integer, a tie to the even one. */
function roundHalfEven(x) {
  const f = Math.floor(x);
  const d = x - f;
  if (d > 0.5) return f + 1;
  if (d < 0.5) return f;
  return f % 2 === 0 ? f : f + 1;
}

/** control._speed_scale: a power of two near sqrt(max |stiffness block|), 1/s. */
function speedScale(A) {
  let most = 0.0;
  for (const i of [2, 3]) for (const j of [0, 1]) most = Math.max(most, Math.abs(A[i * 4 + j]));
  return Math.pow(2, roundHalfEven(0.5 * Math.log2(most)));
}

/** control._sorted: by modulus, then imaginary part, then real part. */
function sortPoles(p) {
  return p.map((z) => [cabs(z), z]).sort((a, b) => (a[0] - b[0]) || (a[1].im - b[1].im) || (a[1].re - b[1].re))
    .map(([, z]) => z);
}

/**
 * The roots of the quartic `a`, each polished by Newton's method as control._poles polishes
 * its eigenvalues (at most four steps, each kept only where it shrinks the polynomial).
 * @param {Float64Array} a coefficients, highest power first
 * @returns {Array<{re: number, im: number}>} sorted as PDLoop.poles
 */
export function polishedRoots(a) {
  const p = roots(a);
  let scale = 0.0;
  for (const z of p) scale = Math.max(scale, cabs(z));
  let z = p.map((v) => ({ re: v.re / scale, im: v.im / scale }));
  const n = a.length - 1;
  let b = Array.from(a, (v, i) => v * Math.pow(scale, n - i));
  let most = 0.0;
  for (const v of b) most = Math.max(most, Math.abs(v));
  b = b.map((v) => v / most);
  const db = polyder(b);
  let value = z.map((v) => cabs(polyval(b, v)));
  for (let it = 0; it < 4; it++) {
    let any = false;
    const next = z.map((v, i) => {
      const step = cdiv(polyval(b, v), polyval(db, v));
      const ok = Number.isFinite(step.re) && Number.isFinite(step.im);
      const w = ok ? { re: v.re - step.re, im: v.im - step.im } : { re: v.re - 0.0, im: v.im - 0.0 };
      const nv = cabs(polyval(b, w));
      if (nv < value[i]) { any = true; value[i] = nv; return w; }
      return v;
    });
    if (!any) break;
    z = next;
  }
  return sortPoles(z.map((v) => ({ re: v.re * scale, im: v.im * scale })));
}

/**
 * A flexible joint under PD position control with one encoder (control.PDLoop).
 */
export class PDLoop {
  /**
   * @param {import("./model.js").Joint} joint
   * @param {number} bandwidth omega_b, rad/s
   * @param {string} [sensor="motor"] "motor" or "load"
   * @param {number} [zeta=DEFAULT_ZETA]
   */
  constructor(joint, bandwidth, sensor = "motor", zeta = DEFAULT_ZETA) {
    this.joint = requireJoint(joint);
    this.sensor = checkSensor(sensor);
    const { Kp, Kd } = pdGains(joint, bandwidth, zeta);
    this.Kp = Kp;
    this.Kd = Kd;
    this.bandwidth = bandwidth;
    this.zeta = zeta;
    this.characteristic = characteristicPolynomial(joint, Kp, Kd, sensor);
    const { k, c, Jm, Jl } = joint;
    const motor = sensor === "motor" ? [-(k + Kp) / Jm, k / Jm, -(c + Kd) / Jm, c / Jm]
      : [-k / Jm, (k - Kp) / Jm, -c / Jm, (c - Kd) / Jm];
    this.state_matrix = Float64Array.of(0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, ...motor,
      k / Jl, -k / Jl, c / Jl, -c / Jl);
    this.input_matrix = Float64Array.of(0.0, 0.0, Kp / Jm, 0.0);
    this.poles = polishedRoots(this.characteristic);
    this.critical_bandwidth = criticalBandwidth(joint, sensor, zeta);
    this.stable = bandwidth < this.critical_bandwidth;
    this.held = heldLoad(joint);
    const h = this.held.pole;
    let best = null, dist = Infinity;
    for (const p of this.poles) {
      const d = cabs({ re: p.re - h.re, im: p.im - h.im });
      if (d < dist) { dist = d; best = p; }
    }
    this.load_pole = best;
    this.load_pole_frequency = cabs(best);
    this.load_pole_damping = -best.re / this.load_pole_frequency;
  }

  /**
   * Exact response to a reference step r at t = 0, from rest (control.PDLoop.step).
   * @param {number|ArrayLike<number>} t times, s (>= 0)
   * @param {number} [r=1.0] rad
   * @returns {{t: Float64Array, theta: Float64Array, q: Float64Array, theta_dot: Float64Array, q_dot: Float64Array}}
   */
  step(t, r = 1.0) {
    const size = real(r, "r", "rad");
    const { times, latest } = timesRange(t, "t", "s");
    const n = times.length;
    const x = [new Float64Array(n), new Float64Array(n), new Float64Array(n), new Float64Array(n)];
    if (n && size !== 0.0) {
      const A = this.state_matrix;
      const w = speedScale(A);
      const S = [1.0, 1.0, w, w];
      const As = new Float64Array(16);
      for (let i = 0; i < 4; i++) for (let j = 0; j < 4; j++) As[i * 4 + j] = A[i * 4 + j] * (S[j] / S[i]);
      const bs = this.input_matrix.map((v, i) => v / S[i]);
      let norm = 0.0;
      for (let j = 0; j < 4; j++) {
        let s = 0.0;
        for (let i = 0; i < 4; i++) s += Math.abs(As[i * 4 + j]);
        norm = Math.max(norm, s);
      }
      const rest = [size, size, 0.0, 0.0];
      for (let m = 0; m < n; m++) {
        const tm = times[m];
        if (norm * tm <= EARLY) {
          const M = new Float64Array(25);
          for (let i = 0; i < 4; i++) {
            for (let j = 0; j < 4; j++) M[i * 5 + j] = As[i * 4 + j] * tm;
            M[i * 5 + 4] = (bs[i] * size) * tm;
          }
          const E = expm(M, 5);
          for (let i = 0; i < 4; i++) x[i][m] = E[i * 5 + 4];
        } else {
          const M = As.map((v) => v * tm);
          const E = expm(M, 4);
          for (let i = 0; i < 4; i++) {
            let s = 0.0;
            for (let j = 0; j < 4; j++) s += E[i * 4 + j] * rest[j];
            x[i][m] = rest[i] - s;
          }
        }
        for (let i = 2; i < 4; i++) x[i][m] *= w;
        for (let i = 0; i < 4; i++) {
          if (!Number.isFinite(x[i][m])) {
            throw new CannotCompute(`t (s): the unstable loop's response leaves floating-point range by ` +
              `t = ${floatRepr(latest)} s; ask for earlier times`);
          }
        }
      }
    }
    return { t: times, theta: x[0], q: x[1], theta_dot: x[2], q_dot: x[3] };
  }
}

/**
 * A flexible joint under PD control tuned for a bandwidth (control.pd_loop).
 * @param {import("./model.js").Joint} joint
 * @param {number} bandwidth rad/s
 * @param {string} [sensor="motor"]
 * @param {number} [zeta=DEFAULT_ZETA]
 * @returns {PDLoop}
 */
export function pdLoop(joint, bandwidth, sensor = "motor", zeta = DEFAULT_ZETA) {
  return new PDLoop(joint, bandwidth, sensor, zeta);
}
