// Twin of flexjoint/core/quadrature.py: the damper-loss integral  integral_0^t c*twist_rate(s)^2 ds
// by composite Simpson (the lab's ledger, intervals no longer than h) and by composite
// 10-point Gauss-Legendre on panels sized to the twist mode's rates (the "exact" loss), with
// the same node counts, panel edges, limits and messages. The twist rate is a callable, as in
// Python: twistRateAt(times: Float64Array) -> Float64Array (rad/s).
// Pure functions, no DOM, no dependencies besides validate.js and pyformat.js.

import { CannotCompute, nonnegative, positive, pyDiv, timesRange } from "./validate.js";
import { floatRepr, formatGeneral, formatThousands } from "./pyformat.js";

/** Most integrand evaluations one damper-loss call may make (quadrature.MAX_QUADRATURE_NODES). */
export const MAX_QUADRATURE_NODES = 50000000;

/** numpy.polynomial.legendre.leggauss(10) nodes on [-1, 1], exactly as numpy gives them. */
export const GL_NODES = Object.freeze([-0.9739065285171717, -0.8650633666889845, -0.6794095682990244,
  -0.4333953941292472, -0.14887433898163122, 0.14887433898163122, 0.4333953941292472,
  0.6794095682990244, 0.8650633666889845, 0.9739065285171717]);
/** numpy.polynomial.legendre.leggauss(10) weights, exactly as numpy gives them. */
export const GL_WEIGHTS = Object.freeze([0.06667134430868814, 0.1494513491505804, 0.219086362515982,
  0.2692667193099965, 0.2955242247147528, 0.2955242247147528, 0.2692667193099965,
  0.219086362515982, 0.1494513491505804, 0.06667134430868814]);
const GL_ORDER = 10;
const PANEL_REACH = 4.0;

/**
 * Simpson interval counts on [0, t]: even, each interval no longer than h (0 where t = 0).
 * @param {Float64Array} t end times, s (>= 0), length n.
 * @param {number} h longest interval, s (> 0).
 * @returns {Float64Array} length n, integer counts.
 */
export function simpsonIntervals(t, h) {
  const out = new Float64Array(t.length);
  for (let i = 0; i < t.length; i++) {
    const n = Math.ceil(t[i] / h * (1.0 - 1e-12));
    out[i] = n + (n % 2);
  }
  return out;
}

/**
 * Damper loss by composite Simpson with the smallest even number of equal intervals <= h, J.
 * @param {number} c coupling damping, N m s/rad (>= 0).
 * @param {function(Float64Array): Float64Array} twistRateAt twist rate, rad/s, at times, s.
 * @param {number|Float64Array|number[]} t upper limits, s (>= 0).
 * @param {number} [h=0.002] longest interval, s (> 0).
 * @returns {Float64Array|number} loss, J: a number for a number `t`, else one per limit.
 * @throws {CannotCompute} bad inputs, or more than MAX_QUADRATURE_NODES evaluations.
 */
export function simpsonDamperLoss(c, twistRateAt, t, h = 0.002) {
  c = nonnegative(c, "c", "N m s/rad");
  h = positive(h, "quadrature_step", "s");
  const { times, latest, scalar } = timesRange(t);
  const out = new Float64Array(times.length);
  if (c === 0 || times.length === 0) return scalar ? out[0] : out;
  const counts = simpsonIntervals(times, h);
  let total = times.length;
  for (let i = 0; i < counts.length; i++) total += counts[i];
  if (total > MAX_QUADRATURE_NODES) {
    throw new CannotCompute(
      `quadrature_step (s) = ${floatRepr(h)} is too short for times up to ${floatRepr(latest)}` +
      ` s: Simpson's rule would evaluate ${formatThousands(total)} points (at most ` +
      `${formatThousands(MAX_QUADRATURE_NODES)}); use a longer quadrature_step or fewer/shorter times`);
  }
  for (let i = 0; i < times.length; i++) {
    const n = counts[i];
    if (n === 0) continue;
    const tt = times[i];
    const nodes = new Float64Array(n + 1);
    for (let j = 0; j <= n; j++) nodes[j] = tt * (j / n);
    const f = twistRateAt(nodes);
    // weights 1, 4, 2, 4, ..., 2, 4, 1
    let sum = f[0] * f[0];
    for (let j = 1; j < n; j++) sum += f[j] * f[j] * (j % 2 === 1 ? 4.0 : 2.0);
    sum += f[n] * f[n];
    out[i] = sum * (tt / (3.0 * n));
  }
  for (let i = 0; i < out.length; i++) out[i] = c * out[i];
  return scalar ? out[0] : out;
}

/**
 * Panel edges on [0, tMax]: doubling from the fast time scale to the slow one, then uniform
 * (quadrature._panel_edges).
 * @param {number} tMax latest time, s (> 0).
 * @param {number[]} rates (slow, fast) moduli of the mode's exponents, 1/s.
 * @returns {Float64Array} increasing edges from 0, the last >= tMax.
 * @throws {CannotCompute} more than MAX_QUADRATURE_NODES / 10 panels.
 */
export function panelEdges(tMax, rates) {
  const slow = Math.min(...rates);
  const fast = Math.max(...rates);
  const longest = pyDiv(PANEL_REACH, 2.0 * slow);
  const shortest = Math.min(longest, pyDiv(PANEL_REACH, 2.0 * fast));
  const nGeo = longest > shortest ? Math.floor(Math.log2(longest / shortest)) + 1 : 1;
  const geo = [0.0];
  for (let i = 0; i < nGeo; i++) geo.push(shortest * 2.0 ** i);
  const kept = geo.filter((v) => v < tMax);
  const start = kept[kept.length - 1];
  const nUni = Math.ceil((tMax - start) / longest);
  if (nUni * GL_ORDER > MAX_QUADRATURE_NODES) {
    throw new CannotCompute(
      `t (s) up to ${floatRepr(tMax)} is too long for the exact damper loss of this joint: ` +
      `${formatThousands(nUni)} quadrature panels of ${formatGeneral(longest, 3)} s would be needed (at most ` +
      `${formatThousands(MAX_QUADRATURE_NODES / GL_ORDER)}); use shorter times`);
  }
  const edges = new Float64Array(kept.length + nUni);
  edges.set(kept);
  for (let i = 1; i <= nUni; i++) edges[kept.length + i - 1] = start + longest * i;
  edges[edges.length - 1] = Math.max(edges[edges.length - 1], tMax);
  return edges;
}

/**
 * 10-point Gauss-Legendre of twistRate**2 over each [a[i], b[i]].
 * @returns {Float64Array}
 */
function gaussPower(twistRateAt, a, b) {
  const m = a.length;
  const nodes = new Float64Array(m * GL_ORDER);
  const half = new Float64Array(m);
  for (let i = 0; i < m; i++) {
    const h = 0.5 * (b[i] - a[i]);
    const mid = 0.5 * (a[i] + b[i]);
    half[i] = h;
    for (let j = 0; j < GL_ORDER; j++) nodes[i * GL_ORDER + j] = mid + h * GL_NODES[j];
  }
  const r = twistRateAt(nodes);
  const out = new Float64Array(m);
  for (let i = 0; i < m; i++) {
    let s = 0.0;
    for (let j = 0; j < GL_ORDER; j++) {
      const v = r[i * GL_ORDER + j];
      s += v * v * GL_WEIGHTS[j];
    }
    out[i] = s * half[i];
  }
  return out;
}

/**
 * Damper loss to near machine precision by composite Gauss-Legendre, J
 * (quadrature.exact_damper_loss).
 * @param {number} c coupling damping, N m s/rad (>= 0).
 * @param {function(Float64Array): Float64Array} twistRateAt twist rate, rad/s, at times, s.
 * @param {number|Float64Array|number[]} t upper limits, s (>= 0).
 * @param {number[]} rates (slow, fast) moduli of the mode's exponents, 1/s (> 0).
 * @returns {Float64Array|number} loss, J: a number for a number `t`, else one per limit.
 * @throws {CannotCompute}
 */
export function exactDamperLoss(c, twistRateAt, t, rates) {
  c = nonnegative(c, "c", "N m s/rad");
  const { times, latest, scalar } = timesRange(t);
  const n = times.length;
  const out = new Float64Array(n);
  if (c === 0 || n === 0 || !(latest > 0)) return scalar ? out[0] : out;
  const edges = panelEdges(latest, rates);
  const panels = edges.length - 1;
  const whole = gaussPower(twistRateAt, edges.subarray(0, panels), edges.subarray(1));
  const cumulative = new Float64Array(panels + 1);
  for (let i = 0; i < panels; i++) cumulative[i + 1] = cumulative[i] + whole[i];
  // np.clip(np.searchsorted(edges, t, side="right") - 1, 0, edges.size - 2)
  const index = new Int32Array(n);
  const starts = new Float64Array(n);
  for (let i = 0; i < n; i++) {
    let lo = 0;
    let hi = edges.length;
    while (lo < hi) {
      const mid = (lo + hi) >>> 1;
      if (edges[mid] <= times[i]) lo = mid + 1; else hi = mid;
    }
    const k = Math.min(Math.max(lo - 1, 0), panels - 1);
    index[i] = k;
    starts[i] = edges[k];
  }
  const partial = gaussPower(twistRateAt, starts, times);
  for (let i = 0; i < n; i++) out[i] = c * (cumulative[index[i]] + partial[i]);
  return scalar ? out[0] : out;
}
