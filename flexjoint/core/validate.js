// Twin of flexjoint/core/validate.py: the input validation every public function shares, with the
// same messages (they name the parameter, its unit and the bad value, as Python's repr shows
// it). A JavaScript number stands for a Python float, so a message shows 0 as "0.0".
//
// CannotCompute carries the Python exception's class name (`pyType`: "ValueError",
// "TypeError", "ZeroDivisionError", "OverflowError") and Python's `str(err)` as its message.
// Pure functions, no DOM, no dependencies besides pyformat.js.

import { floatRepr, pyRepr, pyTypeName } from "./pyformat.js";

/**
 * What the browser twin throws where Python raises ValueError, TypeError or ArithmeticError
 * (flexjoint.live.CANNOT_COMPUTE): the message equals Python's `str(err)`.
 */
export class CannotCompute extends Error {
  /**
   * @param {string} message Python's `str(err)`.
   * @param {string} [pyType="ValueError"] the Python exception's class name.
   */
  constructor(message, pyType = "ValueError") {
    super(message);
    this.name = "CannotCompute";
    /** The class name of the exception Python raises here, e.g. "ValueError". */
    this.pyType = pyType;
  }
}

function label(name, unit) {
  return unit ? `${name} (${unit})` : name;
}

/**
 * Python's `a / b` on floats: throws ZeroDivisionError's message when `b` is zero.
 * @param {number} a
 * @param {number} b
 * @returns {number}
 * @throws {CannotCompute} "float division by zero" (pyType "ZeroDivisionError").
 */
export function pyDiv(a, b) {
  if (b === 0) throw new CannotCompute("float division by zero", "ZeroDivisionError");
  return a / b;
}

/**
 * `validate.real`: `value` as a finite number, or a message naming `name` and `unit`.
 * @param {*} value a number (a bigint stands for a Python int).
 * @param {string} name parameter name.
 * @param {string} [unit=""] its unit.
 * @returns {number}
 * @throws {CannotCompute} TypeError for a non-number, ValueError for NaN or an infinity.
 */
export function real(value, name, unit = "") {
  if (typeof value === "number") {
    if (Number.isFinite(value)) return value;
    throw new CannotCompute(`${label(name, unit)} must be finite, got ${floatRepr(value)}`);
  }
  if (typeof value === "bigint") {
    const v = Number(value);
    if (!Number.isFinite(v)) throw new CannotCompute("int too large to convert to float", "OverflowError");
    return v;
  }
  throw new CannotCompute(
    `${label(name, unit)} must be a real number, got ${pyRepr(value)} of type ${pyTypeName(value)}`,
    "TypeError");
}

/**
 * `validate.positive`: a finite number > 0.
 * @param {*} value
 * @param {string} name
 * @param {string} [unit=""]
 * @returns {number}
 * @throws {CannotCompute}
 */
export function positive(value, name, unit = "") {
  const v = real(value, name, unit);
  if (v <= 0) throw new CannotCompute(`${label(name, unit)} must be greater than 0, got ${pyRepr(value)}`);
  return v;
}

/**
 * `validate.nonnegative`: a finite number >= 0 (-0 passes, as in Python).
 * @param {*} value
 * @param {string} name
 * @param {string} [unit=""]
 * @returns {number}
 * @throws {CannotCompute}
 */
export function nonnegative(value, name, unit = "") {
  const v = real(value, name, unit);
  if (v < 0) throw new CannotCompute(`${label(name, unit)} must be 0 or greater, got ${pyRepr(value)}`);
  return v;
}

/**
 * `validate.times_range`: finite times >= 0, their latest, and whether `t` was a scalar.
 *
 * Takes a number or a flat array (Array or typed array) of numbers; as numpy does, booleans
 * mixed with numbers count as 0 and 1, and an array of booleans alone is refused. Nested
 * arrays are refused (Python accepts a regular nested list as an array of any shape; the
 * browser twin works on flat arrays only, and says so).
 * @param {*} t times, s.
 * @param {string} [name="t"]
 * @param {string} [unit="s"]
 * @returns {{times: Float64Array, latest: number, scalar: boolean}} `latest` is 0 when empty.
 * @throws {CannotCompute}
 */
export function timesRange(t, name = "t", unit = "s") {
  let times;
  let scalar = false;
  const refuse = () => new CannotCompute(
    `${label(name, unit)} must be a number or an array of numbers, got ${pyRepr(t)}`, "TypeError");
  if (typeof t === "number" || typeof t === "bigint") {
    times = Float64Array.of(Number(t));
    scalar = true;
  } else if (t instanceof Float64Array) {
    times = t;
  } else if (ArrayBuffer.isView(t) && !(t instanceof DataView) && typeof t[0] !== "bigint") {
    times = Float64Array.from(t);
  } else if (Array.isArray(t)) {
    let numbers = 0;
    for (const v of t) {
      if (typeof v === "number" || typeof v === "bigint") numbers += 1;
      else if (typeof v !== "boolean") {
        if (Array.isArray(v) && t.every((w) => Array.isArray(w) && w.length === v.length)) {
          throw new CannotCompute(
            `${label(name, unit)} must be a number or a flat array of numbers in the browser ` +
            `twin (no nested arrays), got ${pyRepr(t)}`, "TypeError");
        }
        throw refuse();
      }
    }
    if (numbers === 0 && t.length > 0) throw refuse();   // all booleans: numpy's bool dtype
    times = Float64Array.from(t, Number);
  } else {
    throw refuse();
  }
  let lo = Infinity;
  let hi = -Infinity;
  for (let i = 0; i < times.length; i++) {
    const v = times[i];
    if (!Number.isFinite(v)) {
      throw new CannotCompute(`${label(name, unit)} must be finite, got np.float64(${floatRepr(v)})`);
    }
    if (v < lo) lo = v;
    if (v > hi) hi = v;
  }
  if (times.length === 0) { lo = 0; hi = 0; }
  if (lo < 0) {
    throw new CannotCompute(
      `${label(name, unit)} must be 0 or greater (the experiment starts at t = 0), got minimum ` +
      `${floatRepr(lo)}`);
  }
  return { times, latest: hi, scalar };
}
