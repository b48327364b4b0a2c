// Twin of flexjoint/core/expm.py: the matrix exponential of one small square matrix by scaling
// and squaring with the degree-13 Pade approximant (Higham 2005, Algorithm 2.3), the same steps
// as Python's (the 1-norm, the power-of-two scaling, the approximant, an LU solve with partial
// pivoting, the squarings). A matrix is a flat row-major Float64Array. Pure functions, no DOM.

/** Coefficients b_0 .. b_13 of the degree-13 Pade approximant of exp (expm._B). */
const B = [64764752532480000.0, 32382376266240000.0, 7771770303897600.0, 1187353796428800.0,
  129060195264000.0, 10559470521600.0, 670442572800.0, 33522128640.0, 1323241920.0,
  40840800.0, 960960.0, 16380.0, 182.0, 1.0];
/** Largest 1-norm for which the approximant needs no scaling (expm._THETA13). */
const THETA13 = 5.371920351148152;

function matmul(a, b, m) {
  const out = new Float64Array(m * m);
  for (let i = 0; i < m; i++) {
    for (let k = 0; k < m; k++) {
      const aik = a[i * m + k];
      if (aik === 0) continue;
      for (let j = 0; j < m; j++) out[i * m + j] += aik * b[k * m + j];
    }
  }
  return out;
}

// sum_i c[i] * X[i] (+ d * I)
function combine(terms, m, identity = 0.0) {
  const out = new Float64Array(m * m);
  for (const [c, X] of terms) for (let i = 0; i < m * m; i++) out[i] += c * X[i];
  for (let i = 0; i < m; i++) out[i * m + i] += identity;
  return out;
}

// Solve P X = Q for X (LU with partial pivoting), P and Q m x m.
function solve(P, Q, m) {
  const a = Float64Array.from(P);
  const x = Float64Array.from(Q);
  for (let col = 0; col < m; col++) {
    let pivot = col;
    for (let r = col + 1; r < m; r++) if (Math.abs(a[r * m + col]) > Math.abs(a[pivot * m + col])) pivot = r;
    if (pivot !== col) {
      for (let j = 0; j < m; j++) {
        [a[col * m + j], a[pivot * m + j]] = [a[pivot * m + j], a[col * m + j]];
        [x[col * m + j], x[pivot * m + j]] = [x[pivot * m + j], x[col * m + j]];
      }
    }
    const d = a[col * m + col];
    for (let r = col + 1; r < m; r++) {
      const f = a[r * m + col] / d;
      if (f === 0) continue;
      for (let j = col; j < m; j++) a[r * m + j] -= f * a[col * m + j];
      for (let j = 0; j < m; j++) x[r * m + j] -= f * x[col * m + j];
    }
  }
  for (let col = m - 1; col >= 0; col--) {
    const d = a[col * m + col];
    for (let j = 0; j < m; j++) {
      let s = x[col * m + j];
      for (let k = col + 1; k < m; k++) s -= a[col * m + k] * x[k * m + j];
      x[col * m + j] = s / d;
    }
  }
  return x;
}

/**
 * exp(M) of one square matrix (expm.expm of a stack of one).
 * @param {Float64Array} M flat row-major, m x m, finite
 * @param {number} m its size
 * @returns {Float64Array} flat row-major m x m; entries overflow to Infinity only where the
 *   exact exponential leaves floating-point range
 */
export function expm(M, m) {
  let norm = 0.0;
  for (let j = 0; j < m; j++) {
    let s = 0.0;
    for (let i = 0; i < m; i++) s += Math.abs(M[i * m + j]);
    if (s > norm) norm = s;
  }
  const s = norm > THETA13 ? Math.ceil(Math.log2(norm / THETA13)) : 0;
  const scale = Math.pow(2, -s);
  const X = M.map((v) => v * scale);
  const X2 = matmul(X, X, m);
  const X4 = matmul(X2, X2, m);
  const X6 = matmul(X4, X2, m);
  const U = matmul(X, combine([[1.0, matmul(X6, combine([[B[13], X6], [B[11], X4], [B[9], X2]], m), m)],
    [B[7], X6], [B[5], X4], [B[3], X2]], m, B[1]), m);
  const V = combine([[1.0, matmul(X6, combine([[B[12], X6], [B[10], X4], [B[8], X2]], m), m)],
    [B[6], X6], [B[4], X4], [B[2], X2]], m, B[0]);
  let R = solve(combine([[1.0, V], [-1.0, U]], m), combine([[1.0, V], [1.0, U]], m), m);
  for (let j = 0; j < s; j++) R = matmul(R, R, m);
  return R;
}
