// Twin of flexjoint/core/feedforward.py: the rest-to-rest path (the 9th-order polynomial and
// its derivatives, evaluated about the nearer end), the flat and the rigid feedforward torque,
// its peak, and the exact response of a joint to it -- the particular solution in the path's
// own derivatives plus the free twist of core/exact.js, the same operations in the same order
// as Python's series solution. Python solves moves much shorter than a period
// (T min(omega_n, k/c) < SERIES_FROM) with a matrix exponential instead; the browser refuses
// them (no lesson's panel reaches them). Units: docs/conventions.md.

import { solve } from "./exact.js";
import { pyHypot } from "./libm.js";
import { requireJoint } from "./model.js";
import { linspace } from "./numpy.js";
import { pyRepr } from "./pyformat.js";
import { CannotCompute, positive, real } from "./validate.js";

/** The plans (feedforward.KINDS). */
export const KINDS = Object.freeze(["flat", "rigid"]);
/** The normalised path s(tau), lowest power first (feedforward.PATH). */
export const PATH = Object.freeze([0, 0, 0, 0, 0, 126, -420, 540, -315, 70]);
/** T min(omega_n, k/c) from which the series solution is used (feedforward.SERIES_FROM). */
export const SERIES_FROM = 3.0;
const PEAK_GRID = 256;

function derivative(c) {
  const out = [];
  for (let i = 1; i < c.length; i++) out.push(i * c[i]);
  return out.length ? out : [0];
}

// s, s', ..., s^(9): integer coefficients (numpy's polyder), exact in floats
const DERIVATIVES = [PATH.slice()];
for (let m = 1; m < 10; m++) DERIVATIVES.push(derivative(DERIVATIVES[m - 1]));

function power(x, n) {
  let out = 1.0;
  for (let i = 0; i < n; i++) out = out * x;
  return out;
}

/** s^(m)(tau) for one tau in [0, 1], about the nearer end (feedforward._s). */
function sAt(m, tau) {
  if (m >= 10) return 0.0;
  const near = tau > 0.5;
  const x = near ? 1.0 - tau : tau;
  const c = DERIVATIVES[m];
  let v = c[c.length - 1] + x * 0;   // numpy's polyval (Horner)
  for (let i = 2; i <= c.length; i++) v = c[c.length - i] + v * x;
  if (m === 0) return near ? 1.0 - v : v;
  return m % 2 === 0 ? (near ? -v : v) : v;
}

function sOf(m, tau) { return Float64Array.from(tau, (x) => sAt(m, x)); }

/** sum gains[n] s^(n - shift)(tau) over n = 2, 3, 4, for one tau (feedforward._combine). */
function combineAt(gains, shift, tau) {
  let out = 0.0;
  for (let i = 0; i < 3; i++) {
    if (gains[i]) out = out + gains[i] * sAt(i + 2 - shift, tau);
  }
  return out;
}

/** The exact motion of one joint under one plan's torque, from rest at 0 (feedforward._Motion). */
class Motion {
  constructor(plan, joint) {
    this.plan = plan;
    this.joint = joint;
    const T = plan.duration, D = plan.distance;
    const J = joint.total_inertia, mu = joint.reduced_inertia, wn = joint.natural_frequency;
    this.sigma = joint.c / (2.0 * mu);
    const g = plan._gains;
    this._alpha = g.map((v) => v * (T * T * D / J));
    this._alphaRate = g.map((v) => v * (T * D / J));
    const model = plan.joint;
    const A = plan.kind === "flat" ? model.Jl * D / (model.k * T * T) : 0.0;
    this._A = A;
    const share = joint.Jl / J;
    const rho = [share * D * g[0] - joint.k * A, share * D * g[1] - joint.c * A / T,
      share * D * g[2] - mu * A / (T * T)];
    const rate = joint.c === 0.0 ? wn : Math.min(wn, joint.k / joint.c);
    if (!(T * rate >= SERIES_FROM)) {
      throw new CannotCompute(`the browser solves moves with T min(omega_n, k/c) >= ${SERIES_FROM} ` +
        `only (a move of ${pyRepr(T)} s on k = ${pyRepr(joint.k)} N m/rad is shorter); Python solves it`);
    }
    const k = joint.k, cT = joint.c / T, mT = mu / (T * T);
    const b = [1.0 / k, -(cT * (1.0 / k)) / k];
    for (let i = 0; i < 6; i++) b.push(-(cT * b[b.length - 1] + mT * b[b.length - 2]) / k);
    this._gamma = new Array(10).fill(0.0);
    for (let m = 2; m < 10; m++) {
      let total = 0.0;
      for (let i = 0; i < 3; i++) {
        const n = i + 2;
        if (m - n >= 0 && m - n <= 7) total = total + rho[i] * b[m - n];
      }
      this._gamma[m] = total;
    }
    const [x0, v0] = this._particular(Float64Array.of(0.0));
    this._free = solve(joint, 0.0, { theta0: -x0[0], theta_dot0: -v0[0] });
    const [tw, tr] = this._twistInside(Float64Array.of(T));
    this.endTwist = tw[0];
    this.endTwistRate = tr[0];
    if (!(Number.isFinite(this.endTwist) && Number.isFinite(this.endTwistRate))) {
      throw new CannotCompute(`the plan gives a twist outside floating-point range`);
    }
  }

  _particular(tau) {
    const e = new Float64Array(tau.length), rate = new Float64Array(tau.length);
    for (let m = 2; m < 10; m++) {
      const g = this._gamma[m];
      for (let i = 0; i < tau.length; i++) {
        e[i] = e[i] + g * sAt(m, tau[i]);
        rate[i] = rate[i] + g * sAt(m + 1, tau[i]);
      }
    }
    const T = this.plan.duration;
    return [e, rate.map((v) => v / T)];
  }

  _twistInside(t) {
    const T = this.plan.duration, A = this._A;
    const tau = t.map((v) => v / T);
    const [e, rate] = this._particular(tau);
    const free = this._free.at(t);
    const ft = free.twist, fr = free.twist_rate;
    const twist = new Float64Array(t.length), twistRate = new Float64Array(t.length);
    for (let i = 0; i < t.length; i++) {
      twist[i] = A * sAt(2, tau[i]) + (e[i] + ft[i]);
      twistRate[i] = A * sAt(3, tau[i]) / T + (rate[i] + fr[i]);
    }
    return [twist, twistRate];
  }

  get finalAngle() { return combineAt(this._alpha, 2, 1.0); }

  /** {theta, q, theta_dot, q_dot, twist, twist_rate} at times t (Float64Array, >= 0). */
  states(t) {
    const T = this.plan.duration, j = this.joint, n = t.length;
    const inside = [], after = [];
    for (let i = 0; i < n; i++) (t[i] <= T ? inside : after).push(i);
    const twist = new Float64Array(n), rate = new Float64Array(n);
    const alpha = new Float64Array(n), alphaDot = new Float64Array(n);
    const tin = Float64Array.from(inside, (i) => t[i]);
    const [tw, tr] = this._twistInside(tin);
    inside.forEach((i, a) => {
      const tau = t[i] / T;
      twist[i] = tw[a];
      rate[i] = tr[a];
      alpha[i] = combineAt(this._alpha, 2, tau);
      alphaDot[i] = combineAt(this._alphaRate, 1, tau);
    });
    if (after.length) {
      const free = solve(j, Float64Array.from(after, (i) => t[i] - T),
        { theta0: this.endTwist, theta_dot0: this.endTwistRate });
      const ft = free.twist, fr = free.twist_rate, fa = this.finalAngle;
      after.forEach((i, a) => {
        twist[i] = ft[a];
        rate[i] = fr[a];
        alpha[i] = fa;
        alphaDot[i] = 0.0;
      });
    }
    const ms = j.motor_share, ls = j.load_share;
    const out = { theta: new Float64Array(n), q: new Float64Array(n), theta_dot: new Float64Array(n),
      q_dot: new Float64Array(n), twist, twist_rate: rate };
    for (let i = 0; i < n; i++) {
      out.theta[i] = alpha[i] + ms * twist[i];
      out.q[i] = alpha[i] - ls * twist[i];
      out.theta_dot[i] = alphaDot[i] + ms * rate[i];
      out.q_dot[i] = alphaDot[i] - ls * rate[i];
    }
    return out;
  }

  /** What the move leaves (feedforward.MoveOutcome, the fields the lessons read). */
  outcome() {
    const j = this.joint, plan = this.plan;
    const s = this.states(Float64Array.of(plan.duration));
    const wd = j.damped_frequency;
    const x = this.endTwist, v = this.endTwistRate;
    const R = Number.isNaN(wd) ? NaN : pyHypot(x, (v + this.sigma * x) / wd);
    return { joint: j, end_state: [s.theta[0], s.q[0], s.theta_dot[0], s.q_dot[0]],
      load_error: s.q[0] - plan.distance, final_angle: this.finalAngle, residual_twist: R,
      residual_load: j.load_share * R, peak_torque: plan.peak_torque };
  }
}

/**
 * A planned rest-to-rest move of the load and its torque (feedforward.Feedforward).
 */
export class Feedforward {
  /**
   * @param {import("./model.js").Joint} joint the model the plan is made for
   * @param {number} distance D, rad
   * @param {number} duration T, s (> 0)
   * @param {string} kind "flat" or "rigid"
   */
  constructor(joint, distance, duration, kind) {
    this.joint = requireJoint(joint);
    this.distance = real(distance, "distance", "rad");
    this.duration = positive(duration, "duration", "s");
    if (!KINDS.includes(kind)) {
      throw new CannotCompute(`kind must be one of 'flat', 'rigid', got ${pyRepr(kind)}`);
    }
    this.kind = kind;
    const j = this.joint, T = this.duration, J = j.total_inertia;
    const g = [J / power(T, 2), j.c * J / (j.k * power(T, 3)), j.Jm * j.Jl / (j.k * power(T, 4))];
    this._gains = kind === "flat" ? g : [g[0], 0.0, 0.0];
    if (!this._gains.every(Number.isFinite)) {
      throw new CannotCompute(`distance (rad) = ${pyRepr(distance)} in duration (s) = ` +
        `${pyRepr(duration)} needs a torque outside floating-point range`);
    }
    this.peak_torque = this._peak();
  }

  _peak() {
    const gains = this._gains;
    const slope = (tau) => combineAt(gains, -1, tau);
    const grid = linspace(0.0, 1.0, PEAK_GRID + 1);
    const f = grid.map(slope);
    const candidates = [];
    for (let i = 0; i < grid.length; i++) if (f[i] === 0.0) candidates.push(grid[i]);
    const los = [], his = [];
    for (let i = 0; i < PEAK_GRID; i++) {
      if (!(f[i] * f[i + 1] < 0.0)) continue;
      let lo = grid[i], hi = grid[i + 1], flo = f[i];
      for (let n = 0; n < 80; n++) {
        const mid = 0.5 * (lo + hi);
        if (mid === lo || mid === hi) break;  // adjacent floats: more halving changes nothing
        const fm = slope(mid);
        if ((fm < 0.0) === (flo < 0.0)) {
          lo = mid;
          flo = fm;
        } else {
          hi = mid;
        }
      }
      los.push(lo);
      his.push(hi);
    }
    candidates.push(...los, ...his);
    let peak = 0.0;
    for (const tau of candidates) peak = Math.max(peak, Math.abs(this.distance * combineAt(gains, 0, tau)));
    return peak;
  }

  /**
   * The path y or one of its derivatives at times t (Feedforward.path).
   * @param {Float64Array} t times, s
   * @param {number} [order=0] 0 .. 4
   * @returns {Float64Array} rad, rad/s, ...
   */
  path(t, order = 0) {
    const T = this.duration, scale = this.distance / power(T, order);
    return Float64Array.from(t, (v) => {
      const value = sAt(order, Math.min(Math.max(v / T, 0.0), 1.0)) * scale;
      return order && !(v > 0.0 && v < T) ? 0.0 : value;
    });
  }

  /**
   * The planned motor torque u at times t, N m (Feedforward.torque).
   * @param {Float64Array} t times, s
   * @returns {Float64Array}
   */
  torque(t) {
    const T = this.duration;
    return Float64Array.from(t, (v) => (v > 0.0 && v < T
      ? this.distance * combineAt(this._gains, 0, Math.min(Math.max(v / T, 0.0), 1.0)) : 0.0));
  }

  /**
   * The motion the plan expects of its model joint (Feedforward.planned_state).
   * @param {Float64Array} t times, s
   * @returns {Float64Array[]} [theta, q, theta_dot, q_dot]
   */
  plannedState(t) {
    const y = [0, 1, 2, 3].map((n) => this.path(t, n));
    if (this.kind === "rigid") return [y[0], y[0], y[1], y[1]];
    const j = this.joint, a = j.c / j.k, b = j.Jl / j.k;
    const q = y[0].map((v, i) => v + a * y[1][i]);
    const qd = y[1].map((v, i) => v + a * y[2][i]);
    return [q.map((v, i) => v + b * y[2][i]), q, qd.map((v, i) => v + b * y[3][i]), qd];
  }

  /**
   * Exact motion of a joint under this plan's torque, from rest at 0 (Feedforward.response).
   * @param {Float64Array} t times, s (>= 0)
   * @param {import("./model.js").Joint} [joint] the joint that moves; the plan's by default
   * @returns {object} {t, theta, q, theta_dot, q_dot, twist, twist_rate, u, outcome}
   */
  response(t, joint = null) {
    const motion = new Motion(this, joint === null ? this.joint : requireJoint(joint));
    const out = motion.states(Float64Array.from(t));
    return { t, ...out, u: this.torque(t), outcome: motion.outcome() };
  }

  /**
   * What the move leaves on a joint (Feedforward.outcome).
   * @param {import("./model.js").Joint} [joint]
   * @returns {object} the MoveOutcome's fields
   */
  outcome(joint = null) {
    return new Motion(this, joint === null ? this.joint : requireJoint(joint)).outcome();
  }
}

/** flexjoint.flat_feedforward. */
export function flatFeedforward(joint, distance, duration) {
  return new Feedforward(joint, distance, duration, "flat");
}

/** flexjoint.rigid_feedforward. */
export function rigidFeedforward(joint, distance, duration) {
  return new Feedforward(joint, distance, duration, "rigid");
}
