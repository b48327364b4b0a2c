// Twin of flexjoint/core/exact.py: the exact response of the flexible joint to constant torques u
// and load from any initial state [theta0, q0, theta_dot0, q_dot0], in every regime
// (undamped, underdamped, critical, overdamped; continuous through zeta = 1), with the same
// formulation as Python so that both agree to rounding:
//
//   * the split into the mean angle (constant acceleration (u - load)/J) and the twist
//     oscillator about twist_eq = (Jl u + Jm load)/(J k);
//   * the twist's change since t = 0 as x0 P + (v0 + sigma x0) Q with P = E C - 1 and Q = E S
//     written on the regime's basis: [E - 1, T^2 G, T G] with T = tan(wd t/2),
//     G = E/(1 + T^2) when the twist oscillates; [E - 1, E t] at gamma = 0;
//     [E - 1, E expm1(-2 gamma t)] when overdamped, E = exp(-s1 t), s1 = wn^2/(sigma + gamma);
//   * the joint's linear response map (the 9 inputs [theta0, q0, theta_dot0, q_dot0, twist0,
//     twist_rate0, x0, u, load] to the coefficients of 10 rows on [1, t, (t^2), *basis]).
//
// Sign conventions: twist = theta - q; a positive `load` applies the torque -load to the
// load. Field names are Python's (snake_case), units SI (docs/conventions.md). Array fields
// are Float64Array over the times; a number `t` gives numbers.
// Pure functions and one lazily-filled Response class; no DOM, no dependencies besides the
// sibling modules. The basis's tan is Math.tan: where its last bit differs from numpy's (glibc's,
// in about 3.6 % of arguments) the views still agree within what tests/js requires.

import { CannotCompute, positive, real, timesRange } from "./validate.js";
import { floatRepr } from "./pyformat.js";
import { linspace } from "./numpy.js";
import { requireJoint } from "./model.js";
import { exactDamperLoss, simpsonDamperLoss } from "./quadrature.js";

/** Longest Simpson interval of the lab's damper-loss ledger, s (exact.DEFAULT_QUADRATURE_STEP). */
export const DEFAULT_QUADRATURE_STEP = 0.002;

/** Keyword inputs of solve besides the joint and the times (exact._INPUTS). */
export const SOLVE_INPUTS = Object.freeze(["theta0", "q0", "theta_dot0", "q_dot0", "u", "load",
  "quadrature_step"]);

/** _coefficient_rows of exact.py: 50 numbers, row by row, each row over [1, t, t^2, P, Q]. */
function coefficientRows(joint, mode, theta0, q0, theta_dot0, q_dot0, twist0, twist_rate0, x0, u, load) {
  const J = joint.total_inertia;
  const a = (u - load) / J;
  const ad = (joint.Jm * theta_dot0 + joint.Jl * q_dot0) / J;
  const v0 = twist_rate0;
  const tq = v0 + mode.sigma * x0;
  const rq = mode.sigma * v0 + mode.wn2 * x0;
  const ms = joint.motor_share;
  const ls = joint.load_share;
  const k = joint.k;
  const c = joint.c;
  const tw0 = twist0;
  const ha = 0.5 * a;
  const [r0, r1, r2] = mode.root_weights;
  const msv = ms * v0;
  const msr = ms * rq;
  const lsv = ls * v0;
  const lsr = ls * rq;
  return [theta0, ad, ha, ms * x0, ms * tq,
    q0, ad, ha, -ls * x0, -ls * tq,
    theta_dot0, a, 0.0, msv, -msr,
    q_dot0, a, 0.0, -lsv, lsr,
    tw0, 0.0, 0.0, x0, tq,
    k * tw0 + c * v0, 0.0, 0.0, k * x0 + c * v0, k * tq - c * rq,
    r0 * theta_dot0, r0 * a, 0.0, r0 * msv, -r0 * msr,
    r1 * q_dot0, r1 * a, 0.0, -r1 * lsv, r1 * lsr,
    r2 * tw0, 0.0, 0.0, r2 * x0, r2 * tq,
    v0, 0.0, 0.0, v0, -rq];
}

/** exact._TwistMode: the twist oscillator of a joint with its regime's basis. */
class TwistMode {
  constructor(joint) {
    const mu = joint.reduced_inertia;
    this.wn = joint.natural_frequency;
    this.wn2 = joint.k / mu;
    this.sigma = joint.c / (2.0 * mu);
    this.wd = joint.damped_frequency;
    this.oscillatory = !Number.isNaN(this.wd);
    let mix;
    if (this.oscillatory) {
      this.gamma = 0.0;
      this.rates = [this.wn, this.wn];
      mix = [[1.0, -2.0, 0.0], [0.0, 0.0, 2.0 / this.wd]];
    } else {
      this.wd = 0.0;
      this.gamma = Math.sqrt((this.sigma - this.wn) * (this.sigma + this.wn));
      this.s1 = this.wn2 / (this.sigma + this.gamma);
      this.s2 = this.sigma + this.gamma;
      this.rates = [this.s1, this.s2];
      mix = this.gamma === 0.0 ? [[1.0, 0.0], [0.0, 1.0]] : [[1.0, 0.5], [0.0, -0.5 / this.gamma]];
    }
    this.rate = this.oscillatory ? -this.sigma : -this.s1;
    this.halfWd = 0.5 * this.wd;
    this.fast = -2.0 * this.gamma;
    this.size = mix[0].length;
    this.root_weights = [joint.Jm, joint.Jl, joint.k].map((v) => Math.sqrt(0.5 * v));
    // base[r][b][i]: row r (10), poly-basis b (1, t, t^2, P, Q), unit input i (9), as Python
    // evaluates the formula on the rows of the identity.
    const units = [];
    for (let i = 0; i < 9; i++) {
      const e = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
      e[i] = 1.0;
      units.push(coefficientRows(joint, this, e[0], e[1], e[2], e[3], e[4], e[5], e[6], e[7], e[8]));
    }
    // response map for poly = 2 and 3: entry [(r * ncol + col) * 9 + i] = sum_b base * fold[b][col]
    this.responseMap = {};
    const size = this.size;
    for (const poly of [2, 3]) {
      const ncol = poly + size;
      const map = new Float64Array(10 * ncol * 9);
      for (let r = 0; r < 10; r++) {
        for (let i = 0; i < 9; i++) {
          const base = units[i];
          const o = 5 * r;
          for (let p = 0; p < poly; p++) map[(r * ncol + p) * 9 + i] = base[o + p];
          for (let j = 0; j < size; j++) {
            map[(r * ncol + poly + j) * 9 + i] = base[o + 3] * mix[0][j] + base[o + 4] * mix[1][j];
          }
        }
      }
      this.responseMap[poly] = map;
    }
  }

  /** The basis rows (Float64Array each) at times `t` (Float64Array). */
  basis(t) {
    const n = t.length;
    const rate = this.rate;
    if (this.oscillatory) {
      const Em1 = new Float64Array(n);
      const T2G = new Float64Array(n);
      const TG = new Float64Array(n);
      const half = this.halfWd;
      for (let i = 0; i < n; i++) {
        const em1 = Math.expm1(t[i] * rate);
        const T = Math.tan(t[i] * half);
        const T2 = T * T;
        const G = (em1 + 1.0) / (T2 + 1.0);
        Em1[i] = em1;
        T2G[i] = T2 * G;
        TG[i] = T * G;
      }
      return [Em1, T2G, TG];
    }
    const Em1 = new Float64Array(n);
    const R = new Float64Array(n);
    if (this.gamma === 0.0) {
      for (let i = 0; i < n; i++) {
        const em1 = Math.expm1(t[i] * rate);
        Em1[i] = em1;
        R[i] = (em1 + 1.0) * t[i];
      }
    } else {
      const fast = this.fast;
      for (let i = 0; i < n; i++) {
        const em1 = Math.expm1(t[i] * rate);
        Em1[i] = em1;
        R[i] = Math.expm1(t[i] * fast) * (em1 + 1.0);
      }
    }
    return [Em1, R];
  }

  /**
   * The basis rows on an evenly spaced grid from 0 made by linspace(0, stop, n): the same
   * rows as basis(t) to a few units in the last place of each row's scale, for fewer
   * transcendental calls. E - 1 = expm1(rate t) is evaluated at every instant, exactly as
   * basis() does (its rounding is what every row carries, so it must be Python's); the
   * oscillation's half angle (T^2 G = E sin^2, T G = E sin cos, T = tan(wd t/2)) and the
   * overdamped fast factor expm1(-2 gamma t) are evaluated every LINSPACE_ANCHOR-th instant
   * and, between, from that anchor and the step's own factor (a rotation; expm1(a + d) =
   * ea + ed + ea ed), so nothing accumulates from one instant to the next. Only for grids
   * built by linspace from 0 (Response.onLinspace).
   * @param {Float64Array} t linspace(0, stop, n), n >= 2, s.
   * @param {Float64Array[]} [into] rows of length n to fill (three), instead of new ones.
   * @returns {Float64Array[]} the basis rows, each of length n.
   */
  basisOnLinspace(t, into) {
    const n = t.length;
    const A = Math.min(LINSPACE_ANCHOR, n);
    const h = t[1];
    const rate = this.rate;
    const row = (i) => (into ? into[i] : new Float64Array(n));
    const Em1 = row(0);
    for (let i = 0; i < n; i++) Em1[i] = Math.expm1(t[i] * rate);
    if (this.oscillatory) {
      const half = this.halfWd;
      const cs = new Float64Array(A);
      const sn = new Float64Array(A);
      for (let s = 0; s < A; s++) {
        cs[s] = Math.cos(half * (s * h));
        sn[s] = Math.sin(half * (s * h));
      }
      const T2G = row(1);
      const TG = row(2);
      for (let a = 0; a < n; a += A) {
        const phi = t[a] * half;
        const sa = Math.sin(phi);
        const ca = Math.cos(phi);
        const m = Math.min(A, n - a);
        for (let s = 0; s < m; s++) {
          const E = Em1[a + s] + 1.0;
          const sin = sa * cs[s] + ca * sn[s];
          const cos = ca * cs[s] - sa * sn[s];
          T2G[a + s] = E * (sin * sin);
          TG[a + s] = E * (sin * cos);
        }
      }
      return [Em1, T2G, TG];
    }
    const R = row(1);
    if (this.gamma === 0.0) {
      for (let i = 0; i < n; i++) R[i] = (Em1[i] + 1.0) * t[i];
      return [Em1, R];
    }
    const fast = this.fast;
    const fs = new Float64Array(A);
    for (let s = 0; s < A; s++) fs[s] = Math.expm1(fast * (s * h));
    for (let a = 0; a < n; a += A) {
      const fa = Math.expm1(t[a] * fast);
      const m = Math.min(A, n - a);
      for (let s = 0; s < m; s++) R[a + s] = (fa + fs[s] + fa * fs[s]) * (Em1[a + s] + 1.0);
    }
    return [Em1, R];
  }
}

/** Instants from one exactly evaluated anchor to the next in TwistMode.basisOnLinspace. */
const LINSPACE_ANCHOR = 16;

/** exact._Experiment: a joint, an initial state and constant torques (all but the times). */
class Experiment {
  constructor(joint, inputs) {
    this.joint = requireJoint(joint);
    const units = ["rad", "rad", "rad/s", "rad/s", "N m", "N m"];
    const names = ["theta0", "q0", "theta_dot0", "q_dot0", "u", "load"];
    for (let i = 0; i < names.length; i++) {
      const v = inputs[names[i]];
      this[names[i]] = real(v === undefined ? 0.0 : v, names[i], units[i]);
    }
    const h = inputs.quadrature_step;
    this.quadrature_step = positive(h === undefined ? DEFAULT_QUADRATURE_STEP : h, "quadrature_step", "s");
    const J = joint.total_inertia;
    this.mode = new TwistMode(joint);
    this.common_acceleration = (this.u - this.load) / J;
    this.relative_equilibrium_twist = (joint.Jl * this.u + joint.Jm * this.load) / (J * joint.k);
    this.alpha0 = (joint.Jm * this.theta0 + joint.Jl * this.q0) / J;
    this.alpha_dot0 = (joint.Jm * this.theta_dot0 + joint.Jl * this.q_dot0) / J;
    this.twist0 = this.theta0 - this.q0;
    this.twist_rate0 = this.theta_dot0 - this.q_dot0;
    this.x0 = this.twist0 - this.relative_equilibrium_twist;
    this.v0 = this.twist_rate0;
    this.poly = this.common_acceleration ? 3 : 2;
    this.checkedUntil = 0.0;
    // coefficients = response_map[poly] @ inputs, shape (10, poly + nb), row-major
    const vector = [this.theta0, this.q0, this.theta_dot0, this.q_dot0, this.twist0,
      this.twist_rate0, this.x0, this.u, this.load];
    const map = this.mode.responseMap[this.poly];
    this.ncol = this.poly + this.mode.size;
    this.coefficients = new Float64Array(10 * this.ncol);
    for (let row = 0; row < this.coefficients.length; row++) {
      let s = 0.0;
      for (let i = 0; i < 9; i++) s += map[row * 9 + i] * vector[i];
      this.coefficients[row] = s;
    }
    const e0 = this.coefficients[6 * this.ncol];
    const e1 = this.coefficients[7 * this.ncol];
    const e2 = this.coefficients[8 * this.ncol];
    this.initial_energy = e0 * e0 + e1 * e1 + e2 * e2;
    this.twistRateAt = (times) => this.changeAt(times, 9, this.twist_rate0);
  }

  /** Refuse a response that would overflow by time T, s (_Experiment.check_range). */
  checkRange(T) {
    const j = this.joint;
    const m = this.mode;
    const ax0 = Math.abs(this.x0);
    const av0 = Math.abs(this.v0);
    const twist = Math.abs(this.twist0) + Math.abs(this.relative_equilibrium_twist) + ax0 +
      (av0 + m.sigma * ax0) * T;
    const rate = av0 * (1.0 + m.sigma * T) + m.wn2 * ax0 * T;
    const a = Math.abs(this.common_acceleration);
    const angle = Math.abs(this.theta0) + Math.abs(this.q0) + Math.abs(this.alpha_dot0) * T + a * T * T + twist;
    const speed = Math.abs(this.alpha_dot0) + a * T + rate;
    const energy = j.total_inertia * speed * speed + j.k * twist * twist +
      (Math.abs(this.u) + Math.abs(this.load)) * angle + j.c * rate * rate * T;
    if (!(energy < 1e300)) {
      throw new CannotCompute(
        `the response would leave floating-point range by t = ${floatRepr(T)} s: reduce the ` +
        "torques u and load (N m), the initial speeds (rad/s) or angles (rad), or " +
        "the time t (s)");
    }
    this.checkedUntil = T;
  }

  /** start + (row's basis weights) . basis at times: the twist (row 4) or its rate (row 9). */
  changeAt(times, row, start) {
    const basis = this.mode.basis(times);
    return this.combine(basis, row, start);
  }

  combine(basis, row, start, into) {
    const n = basis[0].length;
    const out = into || new Float64Array(n);
    const base = row * this.ncol + this.poly;
    const w0 = this.coefficients[base];
    const w1 = this.coefficients[base + 1];
    const b0 = basis[0];
    const b1 = basis[1];
    if (basis.length === 3) {
      const w2 = this.coefficients[base + 2];
      const b2 = basis[2];
      for (let i = 0; i < n; i++) out[i] = start + ((w0 * b0[i] + w1 * b1[i]) + w2 * b2[i]);
    } else {
      for (let i = 0; i < n; i++) out[i] = start + (w0 * b0[i] + w1 * b1[i]);
    }
    return out;
  }
}

function mapArray(a, f) {
  const out = new Float64Array(a.length);
  for (let i = 0; i < a.length; i++) out[i] = f(a[i], i);
  return out;
}

/**
 * The exact response of one experiment at some times (exact.Response). Made by solve();
 * every field is computed on first use and kept. Array fields are Float64Array of the
 * times' length (a number `t` gives numbers); angles rad, speeds rad/s, accelerations
 * rad/s^2, torques N m, energies and work J.
 */
export class Response {
  /**
   * @param {Experiment} experiment internal (use solve()).
   * @param {*} t times, s.
   * @param {boolean} [evenlySpaced=false] `t` was made by linspace from 0 (onLinspace()).
   */
  constructor(experiment, t, evenlySpaced = false) {
    const { times, latest, scalar } = timesRange(t, "t", "s");
    this._x = experiment;
    this._times = times;
    this._even = evenlySpaced && times.length >= 2;
    this._scalar = scalar;
    this._cache = {};
    if (latest > experiment.checkedUntil) experiment.checkRange(latest);
  }

  /**
   * The same experiment at other times (Python's `response(t)`).
   * @param {number|Float64Array|number[]} t times, s (finite, >= 0).
   * @returns {Response}
   */
  at(t) { return new Response(this._x, t); }

  /**
   * The same experiment with some inputs changed, validated and solved afresh
   * (Response.replace).
   * @param {{t?: number|Float64Array|number[], joint?: import("./model.js").Joint,
   *   theta0?: number, q0?: number, theta_dot0?: number, q_dot0?: number, u?: number,
   *   load?: number, quadrature_step?: number}} changes s, rad, rad/s, N m.
   * @returns {Response}
   * @throws {CannotCompute} a name that is not an input (Python's TypeError message), or
   *   whatever solve() refuses.
   */
  replace(changes) {
    const known = ["t", "joint", ...SOLVE_INPUTS];
    const unknown = Object.keys(changes).filter((n) => !known.includes(n)).sort();
    if (unknown.length) {
      throw new CannotCompute(`replace() got unknown input(s) ${unknown.join(", ")}; ` +
        `it takes t, joint, ${SOLVE_INPUTS.join(", ")}`, "TypeError");
    }
    const inputs = {};
    for (const name of SOLVE_INPUTS) inputs[name] = name in changes ? changes[name] : this._x[name];
    return solve("joint" in changes ? changes.joint : this._x.joint, "t" in changes ? changes.t : this.t, inputs);
  }

  _shaped(array) { return this._scalar ? array[0] : array; }

  /**
   * The same experiment on linspace(0, stop, n), its basis evaluated the cheaper way such a
   * grid allows (TwistMode.basisOnLinspace): every field as at(linspace(0, stop, n)) gives
   * it, to a few units in the last place of its scale. The lab's frame uses it for its grid
   * and its damper-loss curve's fine grid.
   * @param {number} stop last time, s (finite, >= 0).
   * @param {number} n number of instants (>= 2).
   * @returns {Response}
   */
  onLinspace(stop, n) { return new Response(this._x, linspace(0.0, stop, n), true); }

  /**
   * The twist rate on linspace(0, stop, n), rad/s, written into `scratch`'s arrays (as
   * onLinspace(stop, n).twist_rate, without allocating): for a caller that redoes it on every
   * frame and needs only the numbers (cumulativeDamperLoss), since fresh arrays each frame
   * make a busy page's browser collect garbage far more often.
   * @param {number} stop last time, s (finite, >= 0, within the times already checked).
   * @param {{t: Float64Array, rows: Float64Array[], rate: Float64Array}} scratch arrays of
   *   length n >= 2 (three rows).
   * @returns {Float64Array} `scratch.rate`, filled.
   */
  twistRateOnLinspace(stop, scratch) {
    const x = this._x;
    const t = linspace(0.0, stop, scratch.t.length, scratch.t);
    if (stop > x.checkedUntil) x.checkRange(stop);
    return x.combine(x.mode.basisOnLinspace(t, scratch.rows), 9, x.twist_rate0, scratch.rate);
  }

  /** @type {import("./model.js").Joint} */
  get joint() { return this._x.joint; }
  /** Times, s: a number or a Float64Array. */
  get t() { return this._scalar ? this._times[0] : this._times; }
  /** Initial motor coordinate, rad. @type {number} */
  get theta0() { return this._x.theta0; }
  /** Initial load angle, rad. @type {number} */
  get q0() { return this._x.q0; }
  /** Initial motor speed, rad/s. @type {number} */
  get theta_dot0() { return this._x.theta_dot0; }
  /** Initial load speed, rad/s. @type {number} */
  get q_dot0() { return this._x.q_dot0; }
  /** Reflected motor torque, N m. @type {number} */
  get u() { return this._x.u; }
  /** Signed load torque, N m (the load feels -load). @type {number} */
  get load() { return this._x.load; }
  /** Longest Simpson interval of damper_loss, s. @type {number} */
  get quadrature_step() { return this._x.quadrature_step; }
  /** (Jl u + Jm load) / ((Jm + Jl) k), rad. @type {number} */
  get relative_equilibrium_twist() { return this._x.relative_equilibrium_twist; }
  /** (u - load) / (Jm + Jl), rad/s^2. @type {number} */
  get common_acceleration() { return this._x.common_acceleration; }
  /** Stored energy at t = 0, J. @type {number} */
  get initial_energy() { return this._x.initial_energy; }

  /** The mode's basis rows at the times (shared by every field). */
  get _basis() {
    if (this._basisRows === undefined) {
      const mode = this._x.mode;
      this._basisRows = this._even ? mode.basisOnLinspace(this._times) : mode.basis(this._times);
    }
    return this._basisRows;
  }

  /**
   * Row r of coefficients[:9] @ [1, t, (t^2), *basis] (exact.Response._products): theta, q,
   * theta_dot, q_dot, twist, tau_s, sqrt(Jm/2) theta_dot, sqrt(Jl/2) q_dot, sqrt(k/2) twist.
   * Each row is computed on first use (they are independent, so the values do not depend
   * on which rows are asked for).
   */
  _product(r) {
    if (this._productRows === undefined) this._productRows = new Array(9);
    if (this._productRows[r] === undefined) this._productRows[r] = this._computeProduct(r);
    return this._productRows[r];
  }

  _computeProduct(r) {
    const x = this._x;
    const t = this._times;
    const n = t.length;
    const basis = this._basis;
    const nb = basis.length;
    const C = x.coefficients;
    const row = new Float64Array(n);
    const o = r * x.ncol;
    const c0 = C[o];
    const c1 = C[o + 1];
    const cb = o + x.poly;
    const d0 = C[cb];
    const d1 = C[cb + 1];
    const b0 = basis[0];
    const b1 = basis[1];
    if (x.poly === 3) {
      const c2 = C[o + 2];
      if (nb === 3) {
        const d2 = C[cb + 2];
        const b2 = basis[2];
        for (let i = 0; i < n; i++) {
          const ti = t[i];
          row[i] = c0 + c1 * ti + c2 * (ti * ti) + d0 * b0[i] + d1 * b1[i] + d2 * b2[i];
        }
      } else {
        for (let i = 0; i < n; i++) {
          const ti = t[i];
          row[i] = c0 + c1 * ti + c2 * (ti * ti) + d0 * b0[i] + d1 * b1[i];
        }
      }
    } else if (nb === 3) {
      const d2 = C[cb + 2];
      const b2 = basis[2];
      for (let i = 0; i < n; i++) row[i] = c0 + c1 * t[i] + d0 * b0[i] + d1 * b1[i] + d2 * b2[i];
    } else {
      for (let i = 0; i < n; i++) row[i] = c0 + c1 * t[i] + d0 * b0[i] + d1 * b1[i];
    }
    return row;
  }

  /** Motor coordinate on the joint side, rad. */
  get theta() { return this._field("theta"); }
  /** Load angle, rad. */
  get q() { return this._field("q"); }
  /** Motor speed, rad/s. */
  get theta_dot() { return this._field("theta_dot"); }
  /** Load speed, rad/s. */
  get q_dot() { return this._field("q_dot"); }
  /** [theta, q, theta_dot, q_dot] (rad, rad/s), each shaped as its field. @type {Array} */
  get state() { return [this.theta, this.q, this.theta_dot, this.q_dot]; }
  /** Motor acceleration (u - tau_s)/Jm, rad/s^2. */
  get theta_ddot() { return this._field("theta_ddot"); }
  /** Load acceleration (tau_s - load)/Jl, rad/s^2. */
  get q_ddot() { return this._field("q_ddot"); }
  /** Twist theta - q, rad. */
  get twist() { return this._field("twist"); }
  /** Twist rate theta_dot - q_dot, rad/s. */
  get twist_rate() { return this._field("twist_rate"); }
  /** Inertia-weighted mean angle (Jm theta + Jl q)/(Jm + Jl), rad. */
  get mean_angle() { return this._field("mean_angle"); }
  /** Rate of the mean angle, rad/s. */
  get mean_speed() { return this._field("mean_speed"); }
  /** Spring torque k twist, N m. */
  get spring_torque() { return this._field("spring_torque"); }
  /** Damper torque c twist_rate, N m. */
  get damper_torque() { return this._field("damper_torque"); }
  /** Coupling torque on the load (spring + damper), N m: a row of the state's product. */
  get transmitted_torque() { return this._field("transmitted_torque"); }
  /** (Jm theta_dot^2 + Jl q_dot^2)/2, J. */
  get kinetic_energy() { return this._field("kinetic_energy"); }
  /** k twist^2 / 2, J. */
  get spring_energy() { return this._field("spring_energy"); }
  /** Kinetic plus spring energy, J: the squares of the root-weighted rows, summed. */
  get stored_energy() { return this._field("stored_energy"); }
  /** Work of the motor torque u (theta - theta0), J. */
  get motor_work() { return this._field("motor_work"); }
  /** Signed load work load (q - q0), J (negative when the load supplies energy). */
  get load_work() { return this._field("load_work"); }
  /** Damper loss by composite Simpson, intervals <= quadrature_step, J. */
  get damper_loss() { return this._field("damper_loss"); }
  /** Damper loss by composite Gauss-Legendre of the exact twist rate, J. */
  get damper_loss_exact() { return this._field("damper_loss_exact"); }
  /** motor_work - load_work - (stored_energy - initial_energy) - damper_loss, J. */
  get energy_residual() { return this._field("energy_residual"); }

  /**
   * The energy balance's residual for a given damper loss, J.
   * @param {number|Float64Array} loss J, a number or one per time.
   * @returns {number|Float64Array}
   */
  energy_residual_with(loss) {
    const n = this._times.length;
    const array = typeof loss === "number" ? new Float64Array(n).fill(loss) : loss;
    return this._shaped(this._residual(array));
  }

  /** A field by name, a number for a number `t`, else a Float64Array (kept once computed). */
  _field(name) { return this._shaped(this._array(name)); }

  /** A field's Float64Array over the times, computed once. */
  _array(name) {
    if (!(name in this._cache)) this._cache[name] = FIELDS[name](this, this._x);
    return this._cache[name];
  }

  _residual(loss) {
    const mw = this._array("motor_work");
    const lw = this._array("load_work");
    const stored = this._array("stored_energy");
    const e0 = this._x.initial_energy;
    return mapArray(mw, (m, i) => m - lw[i] - (stored[i] - e0) - loss[i]);
  }
}

/** How each array field of Response is computed (exact.Response's properties). */
const FIELDS = {
  theta: (r) => r._product(0),
  q: (r) => r._product(1),
  theta_dot: (r) => r._product(2),
  q_dot: (r) => r._product(3),
  transmitted_torque: (r) => r._product(5),
  twist: (r, x) => x.combine(r._basis, 4, x.twist0),
  twist_rate: (r, x) => x.combine(r._basis, 9, x.twist_rate0),
  mean_angle: (r, x) => mapArray(r._times, (t) => x.alpha0 + t * (x.alpha_dot0 + 0.5 * x.common_acceleration * t)),
  mean_speed: (r, x) => mapArray(r._times, (t) => x.alpha_dot0 + x.common_acceleration * t),
  theta_ddot: (r, x) => mapArray(r._product(5), (tau) => (x.u - tau) / x.joint.Jm),
  q_ddot: (r, x) => mapArray(r._product(5), (tau) => (tau - x.load) / x.joint.Jl),
  spring_torque: (r, x) => mapArray(r._array("twist"), (v) => x.joint.k * v),
  damper_torque: (r, x) => mapArray(r._array("twist_rate"), (v) => x.joint.c * v),
  kinetic_energy: (r, x) => {
    const td = r._product(2);
    const qd = r._product(3);
    const { Jm, Jl } = x.joint;
    return mapArray(td, (v, i) => 0.5 * (Jm * (v * v) + Jl * (qd[i] * qd[i])));
  },
  spring_energy: (r, x) => {
    const half = 0.5 * x.joint.k;
    return mapArray(r._array("twist"), (v) => half * (v * v));
  },
  stored_energy: (r) => {
    const p6 = r._product(6);
    const p7 = r._product(7);
    const p8 = r._product(8);
    return mapArray(p6, (a, i) => a * a + p7[i] * p7[i] + p8[i] * p8[i]);
  },
  motor_work: (r, x) => mapArray(r._product(0), (v) => x.u * (v - x.theta0)),
  load_work: (r, x) => mapArray(r._product(1), (v) => x.load * (v - x.q0)),
  damper_loss: (r, x) => simpsonDamperLoss(x.joint.c, x.twistRateAt, r._times, x.quadrature_step),
  damper_loss_exact: (r, x) => exactDamperLoss(x.joint.c, x.twistRateAt, r._times, x.mode.rates),
  energy_residual: (r) => r._residual(r._array("damper_loss")),
};

/**
 * Exact response of a flexible joint to constant torques (flexjoint.solve).
 * @param {import("./model.js").Joint} joint stiffness, damping and the two inertias.
 * @param {number|Float64Array|number[]} t times, s (finite, >= 0): a number gives number fields.
 * @param {{theta0?: number, q0?: number, theta_dot0?: number, q_dot0?: number, u?: number,
 *   load?: number, quadrature_step?: number}} [inputs] rad, rad/s, N m and s; default 0
 *   (quadrature_step 0.002 s).
 * @returns {Response}
 * @throws {CannotCompute} Python's message for an input that is not a number, not finite or
 *   out of range, or a response that would leave floating-point range.
 */
export function solve(joint, t, inputs = {}) {
  for (const name of Object.keys(inputs)) {
    if (!SOLVE_INPUTS.includes(name)) {
      throw new CannotCompute(`solve() got an unexpected keyword argument '${name}'`, "TypeError");
    }
  }
  return new Response(new Experiment(joint, inputs), t);
}
