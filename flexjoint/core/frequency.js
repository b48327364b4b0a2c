// Twin of flexjoint/core/frequency.py: the steady-state response of the joint to a harmonic
// motor torque u = exp(j omega t), with the same transfer functions evaluated the same way
// (below the resonance as written, above it divided by omega^2; numpy's complex division),
// the magnitude (also in dB), the principal and the continuous phase (the sum of the phases of
// the factors, not an unwrapping of samples) and load_per_motor = |q/theta|. A complex array
// is {re, im}, two Float64Arrays; a number omega gives numbers. Pure functions, no DOM, no
// dependencies besides the sibling modules.

import { CannotCompute } from "./validate.js";
import { floatRepr, pyRepr } from "./pyformat.js";
import { requireJoint } from "./model.js";

/** The responses frequencyResponse returns, each per N m of motor torque (frequency.OUTPUTS). */
export const OUTPUTS = Object.freeze(["theta", "q", "twist"]);

const RAD2DEG = 180.0 / Math.PI;

/** validate.values for omega: a flat Float64Array of finite numbers and whether it was a number. */
function omegaValues(omega) {
  const label = "omega (rad/s)";
  let w;
  let scalar = false;
  if (typeof omega === "number") {
    w = Float64Array.of(omega);
    scalar = true;
  } else if (omega instanceof Float64Array) {
    w = omega;
  } else if (Array.isArray(omega) && omega.every((v) => typeof v === "number")) {
    w = Float64Array.from(omega);
  } else {
    throw new CannotCompute(`${label} must be a number or an array of numbers, got ${pyRepr(omega)}`, "TypeError");
  }
  let lo = Infinity;
  for (let i = 0; i < w.length; i++) {
    if (!Number.isFinite(w[i])) throw new CannotCompute(`${label} must be finite, got np.float64(${floatRepr(w[i])})`);
    if (w[i] < lo) lo = w[i];
  }
  if (w.length && lo < 0) throw new CannotCompute(`${label} must be 0 or greater, got ${floatRepr(lo)}`);
  return { w, scalar };
}

/** numpy's complex division (a_re + j a_im) / (b_re + j b_im), written into out[i]. */
function divide(ar, ai, br, bi, outRe, outIm, i) {
  const abr = Math.abs(br);
  const abi = Math.abs(bi);
  if (abr >= abi) {
    if (abr === 0 && abi === 0) {
      outRe[i] = ar / abr;
      outIm[i] = ai / abr;
    } else {
      const rat = bi / br;
      const scl = 1.0 / (br + bi * rat);
      outRe[i] = (ar + ai * rat) * scl;
      outIm[i] = (ai - ar * rat) * scl;
    }
  } else {
    const rat = br / bi;
    const scl = 1.0 / (bi + br * rat);
    outRe[i] = (ar * rat + ai) * scl;
    outIm[i] = (ai * rat - ar) * scl;
  }
}

/** frequency._powers at one frequency: [a, b, cc, g], the factors of 1, omega, omega^2, 1/omega^2. */
function powers(wn, w) {
  if (w > wn) {
    const r = 1.0 / w;
    const r2 = r * r;
    return [r2, r, 1.0, r2];
  }
  return [1.0, w, w * w, 1.0 / (w * w)];
}

/**
 * The steady-state response of a joint to u = exp(j omega t) (frequency.FrequencyResponse).
 * Fields: joint, omega (rad/s), theta, q, twist ({re, im}, rad/(N m)).
 */
export class FrequencyResponse {
  /**
   * @param {import("./model.js").Joint} joint
   * @param {Float64Array} omega rad/s
   * @param {boolean} scalar whether omega was a number (results are numbers then)
   */
  constructor(joint, omega, scalar) {
    this.joint = joint;
    this._omega = omega;
    this._scalar = scalar;
    const n = omega.length;
    const J = joint.total_inertia;
    const JmJl = joint.Jm * joint.Jl;
    const { k, c, Jl } = joint;
    const kJ = k * J;
    const cJ = c * J;
    const wn = joint.natural_frequency;
    const make = () => ({ re: new Float64Array(n), im: new Float64Array(n) });
    const theta = make();
    const q = make();
    const twist = make();
    const ratio = make();
    for (let i = 0; i < n; i++) {
      const [a, b, cc, g] = powers(wn, omega[i]);
      let dr = kJ * a - JmJl * cc;
      let di = cJ * b;
      const resonant = dr === 0 && di === 0;
      if (resonant) { dr = 1.0; di = 0.0; }
      divide(Jl * a, 0.0, dr, di, twist.re, twist.im, i);
      const nums = [[k * a - Jl * cc, c * b, theta], [k * a, c * b, q]];
      for (const [nr, ni, out] of nums) {
        divide(nr, ni, dr, di, ratio.re, ratio.im, i);
        out.re[i] = -ratio.re[i] * g;
        out.im[i] = -ratio.im[i] * g;
      }
      if (!Number.isFinite(g)) {                       // omega = 0: the limits as omega -> 0+
        theta.re[i] = -Infinity; theta.im[i] = -0.0;
        q.re[i] = -Infinity; q.im[i] = 0.0;
      }
      if (resonant) {
        for (const v of [theta, q, twist]) { v.re[i] = Infinity; v.im[i] = 0.0; }
      }
    }
    this._values = { theta, q, twist };
  }

  _shaped(array) { return this._scalar ? array[0] : array; }

  /** Angular frequencies, rad/s. @type {number|Float64Array} */
  get omega() { return this._shaped(this._omega); }
  /** Motor coordinate per motor torque, rad/(N m). @type {{re, im}} */
  get theta() { return this._complex("theta"); }
  /** Load angle per motor torque, rad/(N m). @type {{re, im}} */
  get q() { return this._complex("q"); }
  /** theta - q per motor torque, rad/(N m). @type {{re, im}} */
  get twist() { return this._complex("twist"); }

  _complex(output) {
    const v = this._values[output];
    return this._scalar ? { re: v.re[0], im: v.im[0] } : v;
  }

  _get(output) {
    if (!OUTPUTS.includes(output)) {
      throw new CannotCompute(`output must be one of ${OUTPUTS.map(pyRepr).join(", ")}, got ${pyRepr(output)}`);
    }
    return this._values[output];
  }

  /**
   * |G(j omega)| of one response, rad/(N m) (FrequencyResponse.magnitude).
   * @param {string} [output="theta"] theta, q or twist
   * @returns {number|Float64Array}
   */
  magnitude(output = "theta") {
    const v = this._get(output);
    const out = new Float64Array(v.re.length);
    for (let i = 0; i < out.length; i++) out[i] = Math.hypot(v.re[i], v.im[i]);
    return this._shaped(out);
  }

  /**
   * 20 log10 |G| in dB (FrequencyResponse.magnitude_db).
   * @param {string} [output="theta"]
   * @returns {number|Float64Array}
   */
  magnitude_db(output = "theta") {
    const v = this._get(output);
    const out = new Float64Array(v.re.length);
    for (let i = 0; i < out.length; i++) out[i] = 20.0 * Math.log10(Math.hypot(v.re[i], v.im[i]));
    return this._shaped(out);
  }

  /**
   * The phase relative to the torque, rad (FrequencyResponse.phase): the principal value,
   * or with `unwrapped` the continuous phase of a Bode plot.
   * @param {string} [output="theta"]
   * @param {{unwrapped?: boolean}} [options]
   * @returns {number|Float64Array}
   */
  phase(output = "theta", { unwrapped = false } = {}) {
    const v = this._get(output);
    const n = v.re.length;
    const out = new Float64Array(n);
    if (!unwrapped) {
      for (let i = 0; i < n; i++) out[i] = Math.atan2(v.im[i], v.re[i]);
      return this._shaped(out);
    }
    const j = this.joint;
    const J = j.total_inertia;
    const cJ = j.c * J;
    const kJ = j.k * J;
    const JmJl = j.Jm * j.Jl;
    const wn = j.natural_frequency;
    for (let i = 0; i < n; i++) {
      const [a, b, cc] = powers(wn, this._omega[i]);
      const den = Math.atan2(cJ * b, kJ * a - JmJl * cc);
      if (output === "twist") { out[i] = -den; continue; }
      const num = output === "theta" ? Math.atan2(j.c * b, j.k * a - j.Jl * cc) : Math.atan2(j.c * b, j.k * a);
      out[i] = num - Math.PI - den;
    }
    return this._shaped(out);
  }

  /**
   * The continuous phase in degrees (FrequencyResponse.phase_deg).
   * @param {string} [output="theta"]
   * @returns {number|Float64Array}
   */
  phase_deg(output = "theta") {
    const p = this.phase(output, { unwrapped: true });
    if (typeof p === "number") return p * RAD2DEG;
    for (let i = 0; i < p.length; i++) p[i] *= RAD2DEG;
    return p;
  }
}

/**
 * Exact steady-state response of a joint to a harmonic motor torque (frequency.frequency_response).
 * @param {import("./model.js").Joint} joint
 * @param {number|Float64Array|number[]} omega rad/s, finite, >= 0
 * @returns {FrequencyResponse}
 * @throws {CannotCompute} Python's message for a joint that is not one or a bad omega.
 */
export function frequencyResponse(joint, omega) {
  requireJoint(joint);
  const { w, scalar } = omegaValues(omega);
  return new FrequencyResponse(joint, w, scalar);
}

/**
 * |q/theta|: how far the load moves per radian of motor motion (frequency.load_per_motor).
 * @param {import("./model.js").Joint} joint
 * @param {number|Float64Array|number[]} omega rad/s
 * @returns {number|Float64Array} rad/rad
 */
export function loadPerMotor(joint, omega) {
  const fr = frequencyResponse(joint, omega);
  const q = fr._values.q;
  const th = fr._values.theta;
  const n = q.re.length;
  const re = new Float64Array(n);
  const im = new Float64Array(n);
  const out = new Float64Array(n);
  for (let i = 0; i < n; i++) {
    divide(q.re[i], q.im[i], th.re[i], th.im[i], re, im, i);
    out[i] = Math.hypot(re[i], im[i]);
  }
  return fr._shaped(out);
}
