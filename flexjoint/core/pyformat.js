// Twin of Python's own number formatting, and of readouts.py's `fmt` and `NO_VALUE`: the built-ins that
// flexjoint's readouts and messages rely on: `format(x, spec)` of a float for the specs
// "", "r", "f", ".Nf", "e", ".Ne", "g", ".Ng" (and "," for an int), and `repr()` of a float,
// str, None, bool, list or dict, with `type(x).__name__`.
//
// Every result is the exact string CPython 3.11 prints. Fixed and exponent notation round
// the exact binary value half-to-even (Python) where JavaScript's toFixed/toExponential
// round an exact tie away from zero: format(0.0625, ".3f") is "0.062", not "0.063".
// A JavaScript number stands for a Python float throughout: pyRepr(1) is "1.0".
// Pure functions, no DOM, no dependencies.

/** What text shows for a readout without a value (None or NaN): an em dash. */
export const NO_VALUE = "\u2014";

const TWO52 = 4503599627370496n;

/**
 * Exact binary value of a finite, non-zero |x| as `m * 2**e` (m a positive BigInt).
 * @param {number} x finite, non-zero.
 * @returns {{m: bigint, e: number}}
 */
function exactBinary(x) {
  const view = new DataView(new ArrayBuffer(8));
  view.setFloat64(0, Math.abs(x));
  const hi = view.getUint32(0);
  const lo = view.getUint32(4);
  const biased = hi >>> 20;
  const frac = (BigInt(hi & 0xfffff) << 32n) | BigInt(lo);
  if (biased === 0) return { m: frac, e: -1074 };            // subnormal
  return { m: frac | TWO52, e: biased - 1075 };
}

/**
 * `round(m * 2**e * 10**k)` to the nearest integer, ties to even, exactly.
 * @returns {bigint}
 */
function roundScaled(m, e, k) {
  let num = m;
  let den = 1n;
  if (e >= 0) num <<= BigInt(e); else den <<= BigInt(-e);
  if (k >= 0) num *= 10n ** BigInt(k); else den *= 10n ** BigInt(-k);
  const q = num / den;
  const twice = 2n * (num - q * den);
  if (twice > den || (twice === den && (q & 1n) === 1n)) return q + 1n;
  return q;
}

/** Whether m * 2**e >= 10**k, exactly. */
function atLeastPowerOfTen(m, e, k) {
  let lhs = m;
  let rhs = 1n;
  if (e >= 0) lhs <<= BigInt(e); else rhs <<= BigInt(-e);
  if (k >= 0) rhs *= 10n ** BigInt(k); else lhs *= 10n ** BigInt(-k);
  return lhs >= rhs;
}

/**
 * The decimal digits of `|x|` rounded half-to-even to `p + 1` significant digits.
 * @param {number} x finite, non-zero.
 * @param {number} p digits after the first one (>= 0).
 * @returns {{digits: string, exp: number}} `digits` has p + 1 characters; |x| ~ d.ddd * 10**exp.
 */
function significant(x, p) {
  const { m, e } = exactBinary(x);
  // the exact decimal exponent: 10**exp <= |x| < 10**(exp + 1) (log10 only estimates it)
  let exp = Math.floor(Math.log10(Math.abs(x)));
  while (!atLeastPowerOfTen(m, e, exp)) exp -= 1;
  while (atLeastPowerOfTen(m, e, exp + 1)) exp += 1;
  const n = roundScaled(m, e, p - exp);
  if (n === 10n ** BigInt(p + 1)) return { digits: (n / 10n).toString(), exp: exp + 1 };  // 9.99.. -> 10.0..
  return { digits: n.toString(), exp };
}

function expSuffix(exp) {
  const a = Math.abs(exp);
  return (exp < 0 ? "e-" : "e+") + (a < 10 ? "0" + a : String(a));
}

function nonFinite(x) {
  if (Number.isNaN(x)) return "nan";
  return x > 0 ? "inf" : "-inf";
}

function negative(x) {
  return x < 0 || Object.is(x, -0);
}

/**
 * `format(x, ".Nf")`: fixed notation with `decimals` digits after the point.
 * @param {number} x any float.
 * @param {number} decimals >= 0.
 * @returns {string}
 */
export function formatFixed(x, decimals) {
  if (!Number.isFinite(x)) return nonFinite(x);
  const sign = negative(x) ? "-" : "";
  const a = Math.abs(x);
  if (a === 0) return sign + (decimals > 0 ? "0." + "0".repeat(decimals) : "0");
  // toFixed is exact except that it rounds a tie up and leaves fixed notation at 1e21.
  // |x| * 2**(decimals + 1) is an odd integer exactly when |x| lies halfway between two
  // results (the scaling by a power of two is exact).
  if (a < 1e21 && decimals <= 100) {
    const scaled = a * 2 ** (decimals + 1);
    if (!(Number.isInteger(scaled) && scaled % 2 === 1)) return sign + a.toFixed(decimals);
  }
  const { m, e } = exactBinary(a);
  const s = roundScaled(m, e, decimals).toString();
  if (decimals === 0) return sign + s;
  const padded = s.length <= decimals ? "0".repeat(decimals - s.length + 1) + s : s;
  return sign + padded.slice(0, padded.length - decimals) + "." + padded.slice(-decimals);
}

/**
 * `format(x, ".Ne")`: exponent notation with `decimals` digits after the point.
 * @param {number} x any float.
 * @param {number} decimals >= 0.
 * @returns {string} e.g. "1.50e-05".
 */
export function formatExponent(x, decimals) {
  if (!Number.isFinite(x)) return nonFinite(x);
  const sign = negative(x) ? "-" : "";
  if (x === 0) return sign + "0" + (decimals > 0 ? "." + "0".repeat(decimals) : "") + "e+00";
  const { digits, exp } = significant(x, decimals);
  const mantissa = decimals > 0 ? digits[0] + "." + digits.slice(1) : digits;
  return sign + mantissa + expSuffix(exp);
}

/**
 * `format(x, ".Ng")`: general notation with `precision` significant digits (Python's rules:
 * exponent notation when the exponent is < -4 or >= precision, trailing zeros removed).
 * @param {number} x any float.
 * @param {number} [precision=6] significant digits (0 counts as 1).
 * @returns {string} e.g. "1e-05", "0.0001", "1.5e+16", "-0", "inf".
 */
export function formatGeneral(x, precision = 6) {
  if (!Number.isFinite(x)) return nonFinite(x);
  const p = precision === 0 ? 1 : precision;
  const sign = negative(x) ? "-" : "";
  if (x === 0) return sign + "0";
  const { digits, exp } = significant(x, p - 1);
  if (exp >= -4 && exp < p) {
    let text;
    if (exp >= 0) {
      text = digits.slice(0, exp + 1) + "." + digits.slice(exp + 1);
    } else {
      text = "0." + "0".repeat(-exp - 1) + digits;
    }
    if (text.includes(".")) text = text.replace(/0+$/, "").replace(/\.$/, "");
    return sign + text;
  }
  let mantissa = digits[0] + "." + digits.slice(1);
  mantissa = mantissa.replace(/0+$/, "").replace(/\.$/, "");
  return sign + mantissa + expSuffix(exp);
}

/**
 * `repr(x)` (and `str(x)`, `format(x, "")`) of a Python float: the shortest digits that read
 * back as `x`, fixed notation for 1e-4 <= |x| < 1e16, else exponent notation.
 * @param {number} x any float.
 * @returns {string} e.g. "1.0", "-0.0", "1e-05", "1e+16", "0.1", "inf", "nan".
 */
export function floatRepr(x) {
  if (!Number.isFinite(x)) return nonFinite(x);
  const sign = negative(x) ? "-" : "";
  if (x === 0) return sign + "0.0";
  // String() gives the shortest round-trip digits, the same choice as Python's repr.
  const s = String(Math.abs(x));
  const cut = s.indexOf("e");
  let mantissa = cut < 0 ? s : s.slice(0, cut);
  let point = mantissa.indexOf(".");
  if (point < 0) point = mantissa.length;
  let digits = mantissa.replace(".", "");
  let pointPos = point + (cut < 0 ? 0 : Number(s.slice(cut + 1)));
  const lead = digits.match(/^0*/)[0].length;
  digits = digits.slice(lead);
  pointPos -= lead;
  digits = digits.replace(/0+$/, "");
  // |x| = 0.DIGITS * 10**pointPos; Python's repr switches at -4 < pointPos <= 16.
  if (pointPos > -4 && pointPos <= 16) {
    if (pointPos <= 0) return sign + "0." + "0".repeat(-pointPos) + digits;
    if (pointPos >= digits.length) return sign + digits + "0".repeat(pointPos - digits.length) + ".0";
    return sign + digits.slice(0, pointPos) + "." + digits.slice(pointPos);
  }
  const m = digits.length > 1 ? digits[0] + "." + digits.slice(1) : digits;
  return sign + m + expSuffix(pointPos - 1);
}

/**
 * `format(x, spec)` of a Python float for the specs flexjoint uses.
 * @param {number} x any float.
 * @param {string} spec "", "r" (repr), "f"/".Nf", "e"/".Ne", "g"/".Ng".
 * @returns {string}
 * @throws {Error} a spec outside that list (a programming error, not a user's).
 */
export function formatFloat(x, spec) {
  if (spec === "" || spec === "r") return floatRepr(x);
  const match = /^(?:\.(\d+))?([feg])$/.exec(spec);
  if (match === null) throw new Error(`pyformat: unsupported format spec ${JSON.stringify(spec)}`);
  const precision = match[1] === undefined ? 6 : Number(match[1]);
  if (match[2] === "f") return formatFixed(x, precision);
  if (match[2] === "e") return formatExponent(x, precision);
  return formatGeneral(x, precision);
}

/**
 * `format(n, ",")` of a Python int: digits grouped by threes with commas.
 * @param {number|bigint} n an integer.
 * @returns {string} e.g. "50,000,000".
 */
export function formatThousands(n) {
  const s = BigInt(n).toString();
  const neg = s.startsWith("-");
  const digits = neg ? s.slice(1) : s;
  const groups = [];
  for (let end = digits.length; end > 0; end -= 3) groups.unshift(digits.slice(Math.max(0, end - 3), end));
  return (neg ? "-" : "") + groups.join(",");
}

const NON_PRINTABLE = /[\p{Cc}\p{Cf}\p{Cs}\p{Co}\p{Cn}\p{Zl}\p{Zp}]|(?! )\p{Zs}/u;

function strRepr(s) {
  const quote = s.includes("'") && !s.includes('"') ? '"' : "'";
  let out = quote;
  for (const ch of s) {
    const code = ch.codePointAt(0);
    if (ch === "\\") out += "\\\\";
    else if (ch === quote) out += "\\" + quote;
    else if (ch === "\t") out += "\\t";
    else if (ch === "\n") out += "\\n";
    else if (ch === "\r") out += "\\r";
    else if (code < 0x20 || code === 0x7f) out += "\\x" + code.toString(16).padStart(2, "0");
    else if (code < 0x7f || !NON_PRINTABLE.test(ch)) out += ch;
    else if (code <= 0xff) out += "\\x" + code.toString(16).padStart(2, "0");
    else if (code <= 0xffff) out += "\\u" + code.toString(16).padStart(4, "0");
    else out += "\\U" + code.toString(16).padStart(8, "0");
  }
  return out + quote;
}

/**
 * `repr()` of the Python value a JavaScript value stands for (as JSON maps them): a number
 * is a float, a string a str, null/undefined None, a boolean a bool, an array or typed array
 * a list, a plain object a dict; a bigint is an int.
 * @param {*} value
 * @returns {string} e.g. "-1.0", "'abc'", "None", "True", "[1.0, 'a']", "{'a': 1.0}".
 */
export function pyRepr(value) {
  if (typeof value === "number") return floatRepr(value);
  if (typeof value === "bigint") return value.toString();
  if (typeof value === "string") return strRepr(value);
  if (typeof value === "boolean") return value ? "True" : "False";
  if (value === null || value === undefined) return "None";
  if (Array.isArray(value) || ArrayBuffer.isView(value)) {
    return "[" + Array.from(value, pyRepr).join(", ") + "]";
  }
  if (typeof value === "object") {
    return "{" + Object.entries(value).map(([k, v]) => strRepr(k) + ": " + pyRepr(v)).join(", ") + "}";
  }
  return strRepr(String(value));
}

/**
 * `type(x).__name__` of the Python value a JavaScript value stands for (see {@link pyRepr}).
 * @param {*} value
 * @returns {string} "float", "int", "str", "bool", "NoneType", "list", "dict" or "object".
 */
export function pyTypeName(value) {
  if (typeof value === "number") return "float";
  if (typeof value === "bigint") return "int";
  if (typeof value === "string") return "str";
  if (typeof value === "boolean") return "bool";
  if (value === null || value === undefined) return "NoneType";
  if (Array.isArray(value) || ArrayBuffer.isView(value)) return "list";
  if (typeof value === "object" && Object.getPrototypeOf(value) === Object.prototype) return "dict";
  return "object";
}

/**
 * The twin of `flexjoint.fmt`: fixed decimals, never "-0.000000", an em dash for no value.
 * @param {number|null|undefined} value the number; null, undefined or NaN give NO_VALUE.
 * @param {number} [digits=6] decimals.
 * @returns {string} e.g. fmt(-0) is "0.000000", fmt(3.4169699) is "3.416970", fmt(NaN) is "—".
 */
export function fmt(value, digits = 6) {
  if (value === null || value === undefined || Number.isNaN(value)) return NO_VALUE;
  const text = formatFixed(value, digits);
  // Python: text[1:] if text.startswith("-") and not text.strip("-0.") else text
  return text.startsWith("-") && /^[-0.]*$/.test(text) ? text.slice(1) : text;
}
