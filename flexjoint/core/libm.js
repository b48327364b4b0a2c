// Twin of the C library functions numpy and Python call, where a last-bit difference shows:
// exp and pow10 correctly rounded (glibc 2.36's exp and pow agree with the correctly rounded
// value in about 99.92 % and 99.99 % of arguments, V8's Math.exp and Math.pow in about 90 % and
// 91 %), fma (the exact fused multiply-add of a BLAS kernel's vfmadd) and pyHypot (Python 3.11's
// math.hypot, which is CPython's own compensated algorithm, not C's hypot). (The exact solution's
// tan needs no such twin: Math.tan's last bit, where it differs from glibc's, stays far inside
// what tests/js holds the views to, and it costs half as much.)
//
// How: a fast evaluation in double-double arithmetic (about 100 bits) whose result is returned
// only when its rounding is certain; otherwise an exact evaluation in BigInt fixed point with 256
// bits decides. Pure functions, no DOM, no dependencies.

// -- bits of a double ---------------------------------------------------------------------------

const F64 = new Float64Array(1);
const U32 = new Uint32Array(F64.buffer);   // U32[1] is the high word (little-endian)

/** 2**k for an integer -1022 <= k <= 1023, exactly. */
function pow2(k) {
  F64[0] = 0;
  U32[1] = (k + 1023) << 20;
  return F64[0];
}

/** x * 2**k, exactly while the result is a normal number. */
function ldexp(x, k) {
  while (k > 1000) { x *= pow2(1000); k -= 1000; }
  while (k < -1000) { x *= pow2(-1000); k += 1000; }
  return x * pow2(k);
}

/** Half the distance from h to its neighbour on the side of l (h normal, nonzero). */
function halfGap(h, l) {
  F64[0] = h;
  const power = U32[0] === 0 && (U32[1] & 0xfffff) === 0;
  U32[0] = 0;
  U32[1] &= 0x7ff00000;
  const top = F64[0];                      // 2**exponent(|h|)
  const half = top * 1.1102230246251565e-16; // ulp(h) / 2
  return power && l * h < 0 ? half / 2 : half;
}

/**
 * h when h = RN(h + l + d) for every |d| <= err, else NaN (the rounding is not certain).
 * @param {number} h
 * @param {number} l
 * @param {number} err
 * @returns {number}
 */
function certain(h, l, err) {
  if (h === 0 || !Number.isFinite(h)) return NaN;
  return Math.abs(l) + err < halfGap(h, l) ? h : NaN;
}

/** x = m * 2**e exactly, m a BigInt (signed), for a finite x. */
function exactParts(x) {
  F64[0] = x;
  const hi = U32[1];
  const lo = U32[0];
  const biased = (hi >>> 20) & 0x7ff;
  let m = (BigInt(hi & 0xfffff) << 32n) | BigInt(lo);
  let e;
  if (biased === 0) e = -1074;
  else { m |= 1n << 52n; e = biased - 1075; }
  return { m: hi >>> 31 ? -m : m, e };
}

function bitLength(n) {
  return n === 0n ? 0 : n.toString(2).length;
}

/**
 * The double nearest (n / d) * 2**k, ties to even (n, d BigInts, d != 0; a normal result).
 * @returns {number}
 */
function ratioToDouble(n, d, k = 0) {
  if (n === 0n) return 0;
  const negative = (n < 0n) !== (d < 0n);
  if (n < 0n) n = -n;
  if (d < 0n) d = -d;
  const shift = 66 - (bitLength(n) - bitLength(d));
  const num = shift >= 0 ? n << BigInt(shift) : n;
  const den = shift >= 0 ? d : d << BigInt(-shift);
  let q = num / den;
  if (q * den !== num) q |= 1n;            // a sticky bit: the rounding of Number() is exact
  const v = ldexp(Number(q), k - shift);
  return negative ? -v : v;
}

// -- fixed point with 256 bits: the exact path -----------------------------------------------------

const BITS = 256n;
const ONE = 1n << BITS;
const LN2_FIX = 0xb17217f7d1cf79abc9e3b39803f2f6af40f343267298b62d8a0d175b8baafa2cn;
const LN10_FIX = 0x24d763776aaa2b05ba95b58ae0b4c28a38a3fb3e76977e43a0f187a0807c0b5can;

/** round(x * 2**256) for a finite double x (exact when |x| >= 2**-204). */
function toFix(x) {
  const { m, e } = exactParts(x);
  const s = BigInt(e) + BITS;
  return s >= 0n ? m << s : m >> -s;
}

/** round(a / b) of BigInts, b > 0. */
function roundDiv(a, b) {
  const q = a / b;
  const r = a - q * b;
  if (2n * (r < 0n ? -r : r) >= b) return r < 0n ? q - 1n : q + 1n;
  return q;
}

/** e^(X / 2**256) as E * 2**(k - 256): X a fixed-point BigInt. */
function expFix(X) {
  const k = roundDiv(X, LN2_FIX);
  const R = X - k * LN2_FIX;
  let term = ONE;
  let sum = ONE;
  for (let n = 1n; term !== 0n; n++) {
    term = ((term * R) >> BITS) / n;
    sum += term;
  }
  return { E: sum, k: Number(k) };
}

function slowExp(X) {
  const { E, k } = expFix(X);
  return ratioToDouble(E, 1n, k - 256);
}

// -- double-double arithmetic ----------------------------------------------------------------------

const SPLITTER = 134217729.0;  // 2**27 + 1

// The fast paths keep their double-double intermediates in these module-private slots (no
// allocation per call): a value is (H, L) with |L| <= ulp(H)/2.
let H = 0.0;
let L = 0.0;

/** (H, L) = (ah + al) * (bh + bl). */
function mulDD(ah, al, bh, bl) {
  const p = ah * bh;
  let t = SPLITTER * ah;
  const ahh = t - (t - ah);
  const ahl = ah - ahh;
  t = SPLITTER * bh;
  const bhh = t - (t - bh);
  const bhl = bh - bhh;
  const e = ((ahh * bhh - p) + ahh * bhl + ahl * bhh) + ahl * bhl + (ah * bl + al * bh);
  H = p + e;
  L = e - (H - p);
}

/** (H, L) = (ah + al) + (bh + bl). */
function addDD(ah, al, bh, bl) {
  const s = ah + bh;
  const v = s - ah;
  const e = ((ah - (s - v)) + (bh - v)) + al + bl;
  H = s + e;
  L = e - (H - s);
}

/** (H, L) = (ah + al) / (bh + bl). */
const INV_FACT_HI = new Float64Array(28);
const INV_FACT_LO = new Float64Array(28);
{
  let f = 1n;
  for (let n = 0; n < 28; n++) {
    if (n > 0) f *= BigInt(n);
    const hi = ratioToDouble(1n, f);
    const { m, e } = exactParts(hi);
    // 1/f - m 2**e = (2**-e - m f) / (f 2**-e)
    INV_FACT_HI[n] = hi;
    INV_FACT_LO[n] = ratioToDouble((1n << BigInt(-e)) - m * f, f << BigInt(-e));
  }
}

const LN2_1 = 0.6931471805599453;
const LN2_2 = 2.3190468138462996e-17;
const LN2_3 = 5.707708438416212e-34;
const INV_LN2 = 1.4426950408889634;
const LN10_1 = 2.302585092994046;
const LN10_2 = -2.1707562233822494e-16;

/** e^(xh + xl) as (H, L) * 2**k, |xh| <= 745, to about 2**-100 relative; returns k. */
function expDD(xh, xl) {
  const k = Math.round(xh * INV_LN2);
  // r = xh + xl - k ln2, ln2 = LN2_1 + LN2_2 + LN2_3
  const p1 = k * LN2_1;
  let t = SPLITTER * k;
  const kh = t - (t - k);
  const kl = k - kh;
  t = SPLITTER * LN2_1;
  const lh = t - (t - LN2_1);
  const ll = LN2_1 - lh;
  const e1 = ((kh * lh - p1) + kh * ll + kl * lh) + kl * ll;
  const s = xh - p1;                       // exact (Sterbenz)
  addDD(s, xl - k * LN2_3, -e1, -(k * LN2_2));
  const rh = H;
  const rl = L;
  // Horner: sum r^n / n!
  let sh = INV_FACT_HI[27];
  let sl = INV_FACT_LO[27];
  for (let n = 26; n >= 0; n--) {
    mulDD(sh, sl, rh, rl);
    addDD(H, L, INV_FACT_HI[n], INV_FACT_LO[n]);
    sh = H;
    sl = L;
  }
  return k;
}

// -- the functions ---------------------------------------------------------------------------------

/**
 * e^x correctly rounded (glibc's exp, as Python's math.exp and numpy.exp call it).
 * @param {number} x
 * @returns {number}
 */
export function exp(x) {
  if (!(Math.abs(x) < 708)) return Math.exp(x);   // NaN, infinities, overflow, subnormals
  if (Math.abs(x) < 5.551115123125783e-17) return 1.0;
  const k = expDD(x, 0.0);
  const v = certain(H, L, Math.abs(H) * 1e-29);
  return Number.isNaN(v) ? slowExp(toFix(x)) : ldexp(v, k);
}

/**
 * 10**y correctly rounded (numpy.power(10.0, y), which calls glibc's pow).
 * @param {number} y |y| < 300
 * @returns {number}
 */
export function pow10(y) {
  if (!(Math.abs(y) < 300)) return Math.pow(10, y);
  if (y === 0) return 1.0;
  // y ln10 as a double-double
  const p = y * LN10_1;
  let t = SPLITTER * y;
  const yh = t - (t - y);
  const yl = y - yh;
  t = SPLITTER * LN10_1;
  const lh = t - (t - LN10_1);
  const ll = LN10_1 - lh;
  const e = ((yh * lh - p) + yh * ll + yl * lh) + yl * ll + y * LN10_2;
  const xh = p + e;
  const xl = e - (xh - p);
  const k = expDD(xh, xl);
  const v = certain(H, L, Math.abs(H) * 1e-28);
  if (!Number.isNaN(v)) return ldexp(v, k);
  const { m, e: ex } = exactParts(y);
  const X = ex >= 0 ? (m * LN10_FIX) << BigInt(ex) : (m * LN10_FIX) >> BigInt(-ex);
  return slowExp(X);
}

/**
 * The exact fused multiply-add a*b + c, rounded once (C's fma, a BLAS kernel's vfmadd).
 * @param {number} a
 * @param {number} b
 * @param {number} c
 * @returns {number} finite operands of moderate size (|a|, |b| < 2**996).
 */
export function fma(a, b, c) {
  const p = a * b;
  if (!Number.isFinite(p) || !Number.isFinite(c)) return p + c;
  let t = SPLITTER * a;
  const ah = t - (t - a);
  const al = a - ah;
  t = SPLITTER * b;
  const bh = t - (t - b);
  const bl = b - bh;
  const pe = ((ah * bh - p) + ah * bl + al * bh) + al * bl;   // a b = p + pe exactly
  let s = p + c;
  let v = s - p;
  const se = (p - (s - v)) + (c - v);                         // p + c = s + se exactly
  const u = se + pe;
  v = u - se;
  const w = (se - (u - v)) + (pe - v);                        // se + pe = u + w exactly
  const r = s + u;
  v = r - s;
  const d = (s - (r - v)) + (u - v);                          // s + u = r + d exactly
  if (!Number.isFinite(r)) return r;
  const sure = r === 0 ? NaN : certain(r, d + w, Math.abs(d + w) * 2.3e-16 + 1e-300);
  if (!Number.isNaN(sure)) return sure;
  const A = exactParts(a);
  const B = exactParts(b);
  const C = exactParts(c);
  const ep = A.e + B.e;
  const low = Math.min(ep, C.e);
  const num = ((A.m * B.m) << BigInt(ep - low)) + (C.m << BigInt(C.e - low));
  return ratioToDouble(num, 1n, low);
}

/**
 * Python 3.11's math.hypot(x, y): CPython's vector_norm (scaled, compensated sum of squares
 * and a corrected square root), which is not C's hypot.
 * @param {number} x
 * @param {number} y
 * @returns {number}
 */
export function pyHypot(x, y) {
  const a = Math.abs(x);
  const b = Math.abs(y);
  if (a === Infinity || b === Infinity) return Infinity;
  if (Number.isNaN(a) || Number.isNaN(b)) return NaN;
  const max = a > b ? a : b;
  if (max === 0) return max;
  // frexp(max): max = f 2**maxE, 0.5 <= f < 1
  F64[0] = max;
  const biased = (U32[1] >>> 20) & 0x7ff;
  let maxE = biased - 1022;
  if (biased === 0) {
    const { m, e } = exactParts(max);
    maxE = bitLength(m) + e;
  }
  if (maxE < -1023) {                                // divide by max instead of scaling
    let csum = 1.0;
    let frac1 = 0.0;
    for (const v of [a, b]) {
      let q = v / max;
      q *= q;
      const old = csum;
      csum += q;
      frac1 += (old - csum) + q;
    }
    return max * Math.sqrt(csum - 1.0 + frac1);
  }
  const scale = ldexp(1.0, -maxE);
  let csum = 1.0;
  let frac1 = 0.0;
  let frac2 = 0.0;
  let frac3 = 0.0;
  let old;
  let hi;
  let lo;
  let q;
  let t;
  for (const v of [a, b]) {
    q = v * scale;
    t = q * SPLITTER;
    hi = t - (t - q);
    lo = q - hi;
    q = hi * hi;
    old = csum; csum += q; frac1 += (old - csum) + q;
    q = 2.0 * hi * lo;
    old = csum; csum += q; frac2 += (old - csum) + q;
    frac3 += lo * lo;
  }
  const h = Math.sqrt(csum - 1.0 + (frac1 + frac2 + frac3));
  q = h;
  t = q * SPLITTER;
  hi = t - (t - q);
  lo = q - hi;
  q = -hi * hi;
  old = csum; csum += q; frac1 += (old - csum) + q;
  q = -2.0 * hi * lo;
  old = csum; csum += q; frac2 += (old - csum) + q;
  q = -lo * lo;
  old = csum; csum += q; frac3 += (old - csum) + q;
  q = csum - 1.0 + (frac1 + frac2 + frac3);
  return (h + q / (2.0 * h)) / scale;
}
