// Twin of flexjoint/core/piecewise.py: the exact response to piecewise-constant torques, segment
// after segment of exact.js's constant-torque experiments, each started from the state in
// which the previous one ends; with segment_table's validation and messages.
//
// The state at a segment's end is Python's `Response(piece, end - start).state`, a product of
// numpy's (a (9, 6) @ (6, 1) matrix product, which numpy hands to its BLAS): here it is summed
// in the order and with the one fused multiply-add that the OpenBLAS kernel numpy ships with
// uses on x86-64 with AVX2 (lanes 0-3 multiplied and added pairwise, then the last two terms
// as fma(c4, x4, c5 x5)), so the chained experiments start from the very states Python's do;
// other row lengths (no net torque, an overdamped twist) are summed in order. Pure functions,
// no DOM, no dependencies besides the sibling modules.

import { CannotCompute, nonnegative, real, timesRange } from "./validate.js";
import { floatRepr, pyRepr } from "./pyformat.js";
import { solve } from "./exact.js";
import { fma } from "./libm.js";
import { requireJoint } from "./model.js";

/**
 * Validate a piecewise-constant torque history (piecewise.segment_table).
 * @param {Array<Array<number>>} segments [start s, u N m] or [start s, u N m, load N m] each;
 *   starts finite, strictly increasing, the first 0
 * @returns {Array<number[]>} rows [start, u, load]
 * @throws {CannotCompute} Python's messages, naming segments[i] and the unit.
 */
export function segmentTable(segments) {
  if (typeof segments === "string" || segments === null || typeof segments !== "object" ||
      typeof segments.length !== "number") {
    throw new CannotCompute(`segments must be a sequence of (start s, u N m[, load N m]) tuples, ` +
      `got ${pyRepr(segments)}`, "TypeError");
  }
  if (segments.length === 0) {
    throw new CannotCompute("segments must hold at least one (start s, u N m[, load N m]) tuple, " +
      "starting at 0 s");
  }
  const rows = [];
  for (let i = 0; i < segments.length; i++) {
    const seg = segments[i];
    if (typeof seg === "string" || seg === null || typeof seg !== "object" ||
        (seg.length !== 2 && seg.length !== 3)) {
      throw new CannotCompute(`segments[${i}] must be (start s, u N m) or (start s, u N m, ` +
        `load N m), got ${pyRepr(seg)}`, "TypeError");
    }
    const start = nonnegative(seg[0], `segments[${i}] start`, "s");
    const u = real(seg[1], `segments[${i}] u`, "N m");
    const load = seg.length === 3 ? real(seg[2], `segments[${i}] load`, "N m") : 0.0;
    if (i === 0 && start !== 0) {
      throw new CannotCompute(`segments[0] start (s) must be 0 (the experiment starts at ` +
        `t = 0), got ${pyRepr(seg[0])}`);
    }
    if (rows.length && start <= rows[rows.length - 1][0]) {
      throw new CannotCompute(`segments[${i}] start (s) must be later than segments[${i - 1}]'s ` +
        `${floatRepr(rows[rows.length - 1][0])}, got ${pyRepr(seg[0])}`);
    }
    rows.push([start, u, load]);
  }
  return rows;
}

/** [theta, q, theta_dot, q_dot] of a piece at one local time, as numpy's product sums them. */
function stateAt(piece, t) {
  const r = piece.at(t);
  const x = r._x;
  if (x.poly !== 3 || x.mode.size !== 3) return [r.theta, r.q, r.theta_dot, r.q_dot];
  const basis = x.mode.basis(Float64Array.of(t));
  const v = [1.0, t, t * t, basis[0][0], basis[1][0], basis[2][0]];
  const C = x.coefficients;
  const out = [];
  for (let row = 0; row < 4; row++) {
    const o = row * 6;
    const p0 = C[o] * v[0];
    const p1 = C[o + 1] * v[1];
    const p2 = C[o + 2] * v[2];
    const p3 = C[o + 3] * v[3];
    out.push(((p0 + p2) + (p1 + p3)) + fma(C[o + 4], v[4], C[o + 5] * v[5]));
  }
  return out;
}

/** Response fields the pieces' responses give (gathered over the segments). */
const FIELDS = ["theta", "q", "theta_dot", "q_dot", "twist", "twist_rate", "mean_angle", "mean_speed",
  "theta_ddot", "q_ddot", "spring_torque", "damper_torque", "transmitted_torque", "kinetic_energy",
  "spring_energy", "stored_energy", "relative_equilibrium_twist", "common_acceleration"];
/** Fields that count from t = 0 across the segments. */
const CUMULATIVE = ["motor_work", "load_work", "damper_loss_exact"];

/**
 * The exact response to piecewise-constant torques at some times (piecewise.PiecewiseResponse),
 * made by solvePiecewise(). Fields (Python's names) are Float64Arrays over the times, or
 * numbers for a number `t`; computed on first use.
 */
export class PiecewiseResponse {
  /**
   * @param {Array} pieces one constant-torque Response per segment (internal)
   * @param {Array<number[]>} table rows [start, u, load]
   * @param {number|Float64Array|number[]} t times, s
   */
  constructor(pieces, table, t) {
    const { times, scalar } = timesRange(t, "t", "s");
    this._pieces = pieces;
    this._table = table;
    this._times = times;
    this._scalar = scalar;
    this._cache = {};
    const n = times.length;
    const segment = new Int32Array(n);
    for (let i = 0; i < n; i++) {
      let s = 0;
      while (s + 1 < table.length && table[s + 1][0] <= times[i]) s++;
      segment[i] = s;
    }
    this._segment = segment;
    this._groups = [];
    for (let s = 0; s < table.length; s++) {
      const where = [];
      for (let i = 0; i < n; i++) if (segment[i] === s) where.push(i);
      if (!where.length) continue;
      const local = Float64Array.from(where, (i) => times[i] - table[s][0]);
      this._groups.push([s, where, pieces[s].at(local)]);
    }
  }

  /**
   * The same history at other times (Python's `r(t)`).
   * @param {number|Float64Array|number[]} t s
   * @returns {PiecewiseResponse}
   */
  at(t) { return new PiecewiseResponse(this._pieces, this._table, t); }

  _shaped(a) { return this._scalar ? a[0] : a; }

  /** The joint. @type {import("./model.js").Joint} */
  get joint() { return this._pieces[0].joint; }
  /** Times, s. @type {number|Float64Array} */
  get t() { return this._shaped(this._times); }
  /** Start of each segment, s. @type {Float64Array} */
  get starts() { return Float64Array.from(this._table, (row) => row[0]); }
  /** Index of the segment each time falls in. @type {number|Int32Array} */
  get segment() { return this._scalar ? this._segment[0] : this._segment; }
  /** Stored energy at t = 0, J. @type {number} */
  get initial_energy() { return this._pieces[0].initial_energy; }
  /** Reflected motor torque in effect, N m. */
  get u() { return this._column(1); }
  /** Signed load torque in effect, N m. */
  get load() { return this._column(2); }
  /** motor_work - load_work - (stored - initial) - damper_loss_exact, J. */
  get energy_residual() {
    const mw = this._array("motor_work");
    const lw = this._array("load_work");
    const st = this._array("stored_energy");
    const dl = this._array("damper_loss_exact");
    const e0 = this.initial_energy;
    return this._shaped(Float64Array.from(mw, (m, i) => m - lw[i] - (st[i] - e0) - dl[i]));
  }

  _column(c) {
    return this._shaped(Float64Array.from(this._segment, (s) => this._table[s][c]));
  }

  _array(name) {
    if (!(name in this._cache)) {
      const out = new Float64Array(this._times.length);
      const offsets = CUMULATIVE.includes(name) ? this._ends(name) : null;
      for (const [s, where, r] of this._groups) {
        const v = r[name];
        for (let j = 0; j < where.length; j++) {
          out[where[j]] = typeof v === "number" ? v : v[j];
          if (offsets) out[where[j]] += offsets[s];
        }
      }
      this._cache[name] = out;
    }
    return this._cache[name];
  }

  /** `name` accumulated up to each segment's start (PiecewiseResponse._ends). */
  _ends(name) {
    const out = [0.0];
    let total = 0.0;
    for (let s = 0; s + 1 < this._table.length; s++) {
      total += this._pieces[s].at(this._table[s + 1][0] - this._table[s][0])[name];
      out.push(total);
    }
    return out;
  }
}
for (const name of [...FIELDS, ...CUMULATIVE]) {
  Object.defineProperty(PiecewiseResponse.prototype, name, {
    get() { return this._shaped(this._array(name)); },
  });
}

/**
 * Exact response of a flexible joint to piecewise-constant torques (piecewise.solve_piecewise).
 * @param {import("./model.js").Joint} joint
 * @param {number|Float64Array|number[]} t times, s (finite, >= 0)
 * @param {Array<Array<number>>} segments [start s, u N m(, load N m)] each
 * @param {{theta0?: number, q0?: number, theta_dot0?: number, q_dot0?: number}} [initial] rad, rad/s
 * @returns {PiecewiseResponse}
 * @throws {CannotCompute} Python's messages for a bad input.
 */
export function solvePiecewise(joint, t, segments, { theta0 = 0.0, q0 = 0.0, theta_dot0 = 0.0, q_dot0 = 0.0 } = {}) {
  requireJoint(joint);
  const table = segmentTable(segments);
  let state = [real(theta0, "theta0", "rad"), real(q0, "q0", "rad"), real(theta_dot0, "theta_dot0", "rad/s"),
    real(q_dot0, "q_dot0", "rad/s")];
  const pieces = [];
  for (let i = 0; i < table.length; i++) {
    const [start, u, load] = table[i];
    if (pieces.length) state = stateAt(pieces[pieces.length - 1], start - table[i - 1][0]);
    pieces.push(solve(joint, 0.0, { theta0: state[0], q0: state[1], theta_dot0: state[2], q_dot0: state[3], u, load }));
  }
  return new PiecewiseResponse(pieces, table, t);
}
