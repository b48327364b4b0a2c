// Twin of flexjoint/core/model.py: the Joint (k, c, Jm, Jl), its derived quantities with the same
// formulas, words and thresholds, and the same validation with the same messages
// (flexjoint.Joint.__post_init__ and require_joint); the gear reflection the lessons use
// (reflect_rotor_inertia, rotor_angle, motor_torque) and static_hold. Names follow Python
// (snake_case properties, camelCase functions) so a field reads the same in both. Units:
// docs/conventions.md.
// Pure functions, no DOM, no dependencies besides validate.js and pyformat.js.

import { CannotCompute, nonnegative, positive, pyDiv, real } from "./validate.js";
import { floatRepr, pyRepr, pyTypeName } from "./pyformat.js";

/**
 * Relative distance from zeta = 1 inside which Joint.regime is "critical" (model.py's
 * CRITICAL_TOLERANCE); the response is continuous across zeta = 1.
 */
export const CRITICAL_TOLERANCE = 1e-9;

const PARAMETERS = ["k", "c", "Jm", "Jl"];
const DEFAULTS = { c: 0.0, Jm: 0.02, Jl: 0.08 };

/**
 * A motor inertia and a load inertia joined by a torsional spring and damper (immutable,
 * validated on construction like flexjoint.Joint).
 *
 * `new Joint({k: 8, c: 0.2})`: k in N m/rad (> 0), c in N m s/rad (>= 0, default 0), Jm and
 * Jl in kg m^2 (> 0, defaults 0.02 and 0.08).
 */
export class Joint {
  /**
   * @param {{k: number, c?: number, Jm?: number, Jl?: number}} params
   * @throws {CannotCompute} Python's message: a parameter not a number (TypeError), not
   *   finite or out of range (ValueError), or the four together too extreme; a missing k or
   *   an unknown name as Python's TypeError of Joint.__init__.
   */
  constructor(params) {
    const given = params === null || params === undefined ? {} : params;
    for (const name of Object.keys(given)) {
      if (!PARAMETERS.includes(name)) {
        throw new CannotCompute(`Joint.__init__() got an unexpected keyword argument '${name}'`, "TypeError");
      }
    }
    if (given.k === undefined) {
      throw new CannotCompute("Joint.__init__() missing 1 required positional argument: 'k'", "TypeError");
    }
    const pick = (name) => (given[name] === undefined ? DEFAULTS[name] : given[name]);
    /** Torsional stiffness, N m/rad. */
    this.k = positive(given.k, "k", "N m/rad");
    /** Coupling damping, N m s/rad. */
    this.c = nonnegative(pick("c"), "c", "N m s/rad");
    /** Reflected motor inertia, kg m^2. */
    this.Jm = positive(pick("Jm"), "Jm", "kg m^2");
    /** Load inertia, kg m^2. */
    this.Jl = positive(pick("Jl"), "Jl", "kg m^2");
    // model.py builds (reduced_inertia, natural_frequency, critical_damping, damping_ratio,
    // (c/mu)**2 * 0.25) in that order; Python raises ZeroDivisionError on a zero divisor and
    // OverflowError when ** overflows, so the twin does too, with the same messages.
    const mu = this.reduced_inertia;
    const wn = Math.sqrt(pyDiv(this.k, mu));
    const crit = 2.0 * Math.sqrt(this.k * mu);
    const zeta = pyDiv(this.c, crit);
    let last = Infinity;
    if (this.c < 1e150) {
      const ratio = this.c / mu;
      const square = ratio * ratio;
      if (Number.isFinite(ratio) && !Number.isFinite(square)) {
        throw new CannotCompute("(34, 'Numerical result out of range')", "OverflowError");
      }
      last = square * 0.25;
    }
    const derived = [mu, wn, crit, zeta, last];
    if (!derived.every(Number.isFinite) || !(mu && wn && crit)) {
      throw new CannotCompute(
        `k (N m/rad) = ${floatRepr(this.k)}, c (N m s/rad) = ${floatRepr(this.c)}, Jm (kg m^2) = ` +
        `${floatRepr(this.Jm)} and Jl (kg m^2) = ${floatRepr(this.Jl)} are too extreme together: the ` +
        "natural frequency or damping ratio is not a finite, nonzero float");
    }
    Object.freeze(this);
  }

  /**
   * A new validated joint with some parameters changed (Joint.replace).
   * @param {{k?: number, c?: number, Jm?: number, Jl?: number}} changes
   * @returns {Joint}
   */
  replace(changes) {
    return new Joint({ k: this.k, c: this.c, Jm: this.Jm, Jl: this.Jl, ...changes });
  }

  /** Python's repr: "Joint(k=8.0, c=0.0, Jm=0.02, Jl=0.08)". @returns {string} */
  toString() {
    return `Joint(k=${floatRepr(this.k)}, c=${floatRepr(this.c)}, Jm=${floatRepr(this.Jm)}, Jl=${floatRepr(this.Jl)})`;
  }

  /** Jm + Jl, kg m^2. @type {number} */
  get total_inertia() { return this.Jm + this.Jl; }

  /** mu = Jm Jl / (Jm + Jl), kg m^2: the inertia of the twist mode. @type {number} */
  get reduced_inertia() { return this.Jm * this.Jl / (this.Jm + this.Jl); }

  /** Jl / (Jm + Jl), dimensionless: theta = alpha + motor_share * twist. @type {number} */
  get motor_share() { return this.Jl / (this.Jm + this.Jl); }

  /** Jm / (Jm + Jl), dimensionless: q = alpha - load_share * twist. @type {number} */
  get load_share() { return this.Jm / (this.Jm + this.Jl); }

  /** sqrt(k/mu), rad/s. @type {number} */
  get natural_frequency() { return Math.sqrt(this.k / this.reduced_inertia); }

  /** Natural frequency, Hz. @type {number} */
  get natural_frequency_hz() { return this.natural_frequency / (2.0 * Math.PI); }

  /** 2 pi / omega_n, s. @type {number} */
  get period() { return 2.0 * Math.PI / this.natural_frequency; }

  /** 2 sqrt(k mu), N m s/rad: the damping that makes zeta = 1. @type {number} */
  get critical_damping() { return 2.0 * Math.sqrt(this.k * this.reduced_inertia); }

  /** zeta = c / (2 sqrt(k mu)), dimensionless. @type {number} */
  get damping_ratio() { return this.c / this.critical_damping; }

  /**
   * sqrt((omega_n - sigma)(omega_n + sigma)), rad/s, sigma = c/(2 mu); NaN exactly when the
   * solver treats the twist as not oscillating. @type {number}
   */
  get damped_frequency() {
    const wn = this.natural_frequency;
    const sigma = this.c / (2.0 * this.reduced_inertia);
    const wd2 = (wn - sigma) * (wn + sigma);
    return wd2 > 0.0 ? Math.sqrt(wd2) : NaN;
  }

  /** Damped frequency, Hz; NaN when zeta >= 1. @type {number} */
  get damped_frequency_hz() { return this.damped_frequency / (2.0 * Math.PI); }

  /** Motor-side antiresonance sqrt(k/Jl), rad/s. @type {number} */
  get antiresonance() { return Math.sqrt(this.k / this.Jl); }

  /** Antiresonance, Hz. @type {number} */
  get antiresonance_hz() { return this.antiresonance / (2.0 * Math.PI); }

  /**
   * "undamped" (c == 0), "underdamped", "critical" (|zeta - 1| <= CRITICAL_TOLERANCE) or
   * "overdamped". @type {string}
   */
  get regime() {
    const zeta = this.damping_ratio;
    if (this.c === 0) return "undamped";
    if (Math.abs(zeta - 1.0) <= CRITICAL_TOLERANCE) return "critical";
    return zeta < 1.0 ? "underdamped" : "overdamped";
  }
}

/**
 * model.require_joint: `joint` if it is a Joint, else Python's TypeError message.
 * @param {*} joint
 * @param {string} [name="joint"]
 * @returns {Joint}
 * @throws {CannotCompute}
 */
export function requireJoint(joint, name = "joint") {
  if (!(joint instanceof Joint)) {
    throw new CannotCompute(
      `${name} must be a flexjoint.Joint (e.g. Joint(k=8.0)), got ${pyRepr(joint)} of type ` +
      `${pyTypeName(joint)}`, "TypeError");
  }
  return joint;
}

/** model._ratio: the gear ratio N as a finite number > 0, or Python's message. */
function ratio(N) {
  return positive(N, "N", "gear ratio, dimensionless");
}

/**
 * numpy.asarray(x, dtype=float)[()] for the numbers and arrays of numbers the twins pass: a
 * number stays a number, an array or typed array becomes a Float64Array (a copy).
 * Anything else is refused: Python would let numpy coerce it (None to nan, True to 1.0), which
 * the browser twin does not mirror.
 */
function asFloats(x, name, unit) {
  if (typeof x === "number") return x;
  if (Array.isArray(x) && x.every((v) => typeof v === "number")) return Float64Array.from(x);
  if (ArrayBuffer.isView(x) && !(x instanceof DataView) && typeof x[0] !== "bigint") return Float64Array.from(x);
  throw new CannotCompute(
    `${name} (${unit}) must be a number or an array of numbers in the browser twin, got ${pyRepr(x)}`,
    "TypeError");
}

/** x (number or Float64Array) times or divided by the number n, elementwise. */
function scaled(x, f) {
  return typeof x === "number" ? f(x) : x.map(f);
}

/**
 * Rotor inertia seen on the joint side of an ideal gear, N**2 * J_rotor, kg m^2
 * (model.reflect_rotor_inertia: (N * N) * J_rotor, N validated first).
 * @param {number} J_rotor physical rotor inertia, kg m^2 (> 0).
 * @param {number} N gear ratio (rotor turns per joint turn), dimensionless (> 0).
 * @returns {number} Jm, kg m^2.
 * @throws {CannotCompute} Python's message: N or J_rotor not a finite number > 0, or a
 *   product outside floating-point range (0 or infinite).
 */
export function reflectRotorInertia(J_rotor, N) {
  const n = ratio(N);
  const Jm = n * n * positive(J_rotor, "J_rotor", "kg m^2");
  if (!(Jm > 0.0 && Jm < Infinity)) {
    throw new CannotCompute(`N (gear ratio) = ${floatRepr(n)} and J_rotor (kg m^2) = ${pyRepr(J_rotor)} give a ` +
      "reflected inertia outside floating-point range");
  }
  return Jm;
}

/**
 * Physical rotor angle from the joint-side coordinate, phi = N * theta, rad (model.rotor_angle;
 * the same for speeds: N * theta_dot, rad/s).
 * @param {number|Float64Array|number[]} theta motor coordinate on the joint side, rad.
 * @param {number} N gear ratio, dimensionless (> 0).
 * @returns {number|Float64Array} phi, rad, a number for a number `theta`.
 * @throws {CannotCompute} N not a finite number > 0 (Python's message, checked first), or
 *   `theta` not a number or an array of numbers.
 */
export function rotorAngle(theta, N) {
  const n = ratio(N);
  return scaled(asFloats(theta, "theta", "rad"), (v) => n * v);
}

/**
 * Physical rotor torque from the reflected torque, tau_motor = u / N, N m (model.motor_torque).
 * @param {number|Float64Array|number[]} u reflected motor torque on the joint side, N m.
 * @param {number} N gear ratio, dimensionless (> 0).
 * @returns {number|Float64Array} tau_motor, N m, a number for a number `u`.
 * @throws {CannotCompute} `u` not a number or an array of numbers (checked first, as
 *   Python converts it first), or N not a finite number > 0 (Python's message).
 */
export function motorTorque(u, N) {
  const x = asFloats(u, "u", "N m");
  const n = ratio(N);
  return scaled(x, (v) => v / n);
}

/**
 * The equilibrium that holds a constant load still (model.static_hold): u = load,
 * twist = load / k, spring energy 0.5 k twist^2.
 * @param {Joint} joint
 * @param {number} load signed load torque, N m.
 * @returns {{u: number, twist: number, spring_energy: number}} N m, rad, J (frozen, the
 *   fields of Python's StaticHold).
 * @throws {CannotCompute} `joint` not a Joint, or `load` not a finite number (Python's
 *   messages).
 */
export function staticHold(joint, load) {
  requireJoint(joint);
  const tau = real(load, "load", "N m");
  const twist = tau / joint.k;
  return Object.freeze({ u: tau, twist, spring_energy: 0.5 * joint.k * twist * twist });
}
