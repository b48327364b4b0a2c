// Twin of numpy's polynomial functions the course's views use: numpy.roots (the eigenvalues of
// the balanced companion matrix, here by the real Francis double-shift QR iteration of EISPACK's
// hqr, so real roots come out exactly real and complex ones as exact conjugate pairs, as
// LAPACK's do), numpy.polyval and numpy.polyder on complex numbers. A complex number is
// {re, im}; coefficients are highest power first. Pure functions, no DOM, no dependencies.

import { CannotCompute } from "./validate.js";

/**
 * A complex number {re, im}.
 * @param {number} re
 * @param {number} [im=0]
 * @returns {{re: number, im: number}}
 */
export function complex(re, im = 0.0) {
  return { re, im };
}

function mul(a, b) {
  return { re: a.re * b.re - a.im * b.im, im: a.re * b.im + a.im * b.re };
}

/**
 * a / b for complex numbers (Smith's algorithm, as numpy's).
 * @param {{re: number, im: number}} a
 * @param {{re: number, im: number}} b
 * @returns {{re: number, im: number}}
 */
export function cdiv(a, b) {
  const abr = Math.abs(b.re), abi = Math.abs(b.im);
  if (abr >= abi) {
    if (abr === 0 && abi === 0) return { re: a.re / abr, im: a.im / abi };
    const rat = b.im / b.re;
    const scl = 1.0 / (b.re + b.im * rat);
    return { re: (a.re + a.im * rat) * scl, im: (a.im - a.re * rat) * scl };
  }
  const rat = b.re / b.im;
  const scl = 1.0 / (b.im + b.re * rat);
  return { re: (a.re * rat + a.im) * scl, im: (a.im * rat - a.re) * scl };
}

/**
 * |z|, numpy.abs of a complex number.
 * @param {{re: number, im: number}} z
 * @returns {number}
 */
export function cabs(z) {
  return Math.hypot(z.re, z.im);
}

/**
 * numpy.polyval(p, z) for real coefficients and a complex z (Horner's rule).
 * @param {ArrayLike<number>} p coefficients, highest power first
 * @param {{re: number, im: number}} z
 * @returns {{re: number, im: number}}
 */
export function polyval(p, z) {
  let y = { re: 0.0, im: 0.0 };
  for (let i = 0; i < p.length; i++) {
    y = mul(y, z);
    y = { re: y.re + p[i], im: y.im };
  }
  return y;
}

/**
 * numpy.polyder(p): the derivative's coefficients, highest power first.
 * @param {ArrayLike<number>} p
 * @returns {Float64Array}
 */
export function polyder(p) {
  const n = p.length - 1;
  const out = new Float64Array(Math.max(n, 1));
  for (let i = 0; i < n; i++) out[i] = p[i] * (n - i);
  return out;
}

// EISPACK's balanc (radix 2) on a flat row-major n x n matrix, in place.
function balance(a, n) {
  let done = false;
  while (!done) {
    done = true;
    for (let i = 0; i < n; i++) {
      let r = 0.0, c = 0.0;
      for (let j = 0; j < n; j++) {
        if (j !== i) { c += Math.abs(a[j * n + i]); r += Math.abs(a[i * n + j]); }
      }
      if (c !== 0 && r !== 0) {
        let g = r / 2, f = 1.0;
        const s = c + r;
        while (c < g) { f *= 2; c *= 4; }
        g = r * 2;
        while (c > g) { f /= 2; c /= 4; }
        if ((c + r) / f < 0.95 * s) {
          done = false;
          g = 1.0 / f;
          for (let j = 0; j < n; j++) a[i * n + j] *= g;
          for (let j = 0; j < n; j++) a[j * n + i] *= f;
        }
      }
    }
  }
}

const sign = (a, b) => (b >= 0 ? Math.abs(a) : -Math.abs(a));

// EISPACK's hqr: the eigenvalues of an upper Hessenberg matrix (flat, n x n, destroyed).
function hqr(a, n) {
  const A = (i, j) => a[i * n + j];
  const set = (i, j, v) => { a[i * n + j] = v; };
  const wr = new Float64Array(n), wi = new Float64Array(n);
  let anorm = 0.0;
  for (let i = 0; i < n; i++) for (let j = Math.max(i - 1, 0); j < n; j++) anorm += Math.abs(A(i, j));
  let nn = n - 1, t = 0.0;
  let p = 0, q = 0, r = 0, s = 0, w = 0, x = 0, y = 0, z = 0;
  while (nn >= 0) {
    let its = 0, l;
    do {
      for (l = nn; l >= 1; l--) {
        s = Math.abs(A(l - 1, l - 1)) + Math.abs(A(l, l));
        if (s === 0) s = anorm;
        if (Math.abs(A(l, l - 1)) + s === s) { set(l, l - 1, 0.0); break; }
      }
      x = A(nn, nn);
      if (l === nn) {
        wr[nn] = x + t; wi[nn] = 0.0; nn -= 1;
      } else {
        y = A(nn - 1, nn - 1);
        w = A(nn, nn - 1) * A(nn - 1, nn);
        if (l === nn - 1) {
          p = 0.5 * (y - x);
          q = p * p + w;
          z = Math.sqrt(Math.abs(q));
          x += t;
          if (q >= 0.0) {
            z = p + sign(z, p);
            wr[nn - 1] = wr[nn] = x + z;
            if (z) wr[nn] = x - w / z;
            wi[nn - 1] = wi[nn] = 0.0;
          } else {
            wr[nn - 1] = wr[nn] = x + p;
            wi[nn] = z;
            wi[nn - 1] = -z;
          }
          nn -= 2;
        } else {
          if (its === 60) throw new CannotCompute("roots: the QR iteration did not converge");
          if (its === 10 || its === 20) {
            t += x;
            for (let i = 0; i <= nn; i++) set(i, i, A(i, i) - x);
            s = Math.abs(A(nn, nn - 1)) + Math.abs(A(nn - 1, nn - 2));
            y = x = 0.75 * s;
            w = -0.4375 * s * s;
          }
          its += 1;
          let m;
          for (m = nn - 2; m >= l; m--) {
            z = A(m, m);
            r = x - z;
            s = y - z;
            p = (r * s - w) / A(m + 1, m) + A(m, m + 1);
            q = A(m + 1, m + 1) - z - r - s;
            r = A(m + 2, m + 1);
            s = Math.abs(p) + Math.abs(q) + Math.abs(r);
            p /= s; q /= s; r /= s;
            if (m === l) break;
            const u = Math.abs(A(m, m - 1)) * (Math.abs(q) + Math.abs(r));
            const v = Math.abs(p) * (Math.abs(A(m - 1, m - 1)) + Math.abs(z) + Math.abs(A(m + 1, m + 1)));
            if (u + v === v) break;
          }
          for (let i = m + 2; i <= nn; i++) {
            set(i, i - 2, 0.0);
            if (i !== m + 2) set(i, i - 3, 0.0);
          }
          for (let k = m; k <= nn - 1; k++) {
            if (k !== m) {
              p = A(k, k - 1);
              q = A(k + 1, k - 1);
              r = 0.0;
              if (k !== nn - 1) r = A(k + 2, k - 1);
              x = Math.abs(p) + Math.abs(q) + Math.abs(r);
              if (x !== 0.0) { p /= x; q /= x; r /= x; }
            }
            s = sign(Math.sqrt(p * p + q * q + r * r), p);
            if (s !== 0) {
              if (k === m) {
                if (l !== m) set(k, k - 1, -A(k, k - 1));
              } else {
                set(k, k - 1, -s * x);
              }
              p += s;
              x = p / s; y = q / s; z = r / s; q /= p; r /= p;
              for (let j = k; j <= nn; j++) {
                p = A(k, j) + q * A(k + 1, j);
                if (k !== nn - 1) { p += r * A(k + 2, j); set(k + 2, j, A(k + 2, j) - p * z); }
                set(k + 1, j, A(k + 1, j) - p * y);
                set(k, j, A(k, j) - p * x);
              }
              const mmin = nn < k + 3 ? nn : k + 3;
              for (let i = l; i <= mmin; i++) {
                p = x * A(i, k) + y * A(i, k + 1);
                if (k !== nn - 1) { p += z * A(i, k + 2); set(i, k + 2, A(i, k + 2) - p * r); }
                set(i, k + 1, A(i, k + 1) - p * q);
                set(i, k, A(i, k) - p);
              }
            }
          }
        }
      }
    } while (l < nn - 1);
  }
  return { wr, wi };
}

/**
 * numpy.roots(p): the roots of a polynomial with real coefficients, highest power first.
 *
 * The eigenvalues of its balanced companion matrix, so the same roots as numpy's to about
 * the rounding of the eigenvalue problem (in another order: compare them sorted).
 * @param {ArrayLike<number>} p finite coefficients
 * @returns {Array<{re: number, im: number}>} length: the degree once leading zeros are dropped
 */
export function roots(p) {
  let lo = 0, hi = p.length;
  while (lo < hi && p[lo] === 0) lo += 1;
  while (hi > lo && p[hi - 1] === 0) hi -= 1;
  const trailing = p.length - hi;
  const c = Array.from(p).slice(lo, hi);
  const n = c.length - 1;
  const out = [];
  if (n >= 1) {
    const a = new Float64Array(n * n);
    for (let j = 0; j < n; j++) a[j] = -c[j + 1] / c[0];
    for (let i = 1; i < n; i++) a[i * n + i - 1] = 1.0;
    balance(a, n);
    const { wr, wi } = hqr(a, n);
    for (let i = 0; i < n; i++) out.push({ re: wr[i], im: wi[i] });
  }
  for (let i = 0; i < trailing; i++) out.push({ re: 0.0, im: 0.0 });
  return out;
}
