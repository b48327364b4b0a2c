// Twin of flexjoint/core/energy.py's cumulative_damper_loss: the damper loss from 0 to every instant
// of an evenly spaced response (the lab's energy chart), by Simpson panels on a fine grid
// made exactly as numpy.linspace makes it.
// Pure functions, no DOM, no dependencies besides validate.js (exact.js's Response gives the rates).

import { CannotCompute } from "./validate.js";


/** The fine grid's arrays, kept for the next call of the same size (module-private). */
let kept = null;

function fineScratch(n) {
  if (kept === null || kept.t.length !== n) {
    kept = { t: new Float64Array(n), rate: new Float64Array(n),
      rows: [new Float64Array(n), new Float64Array(n), new Float64Array(n)] };
  }
  return kept;
}

/**
 * Damper loss from 0 to every instant of an evenly spaced response, J
 * (energy.cumulative_damper_loss): each grid interval split into `substeps` Simpson panels
 * of two sub-intervals, from the exact twist rate, accumulated.
 * @param {import("./exact.js").Response} response on evenly spaced times from 0, length n >= 2.
 * @param {number} [substeps=2] Simpson panels per grid interval.
 * @returns {Float64Array} length n, 0 at t = 0.
 * @throws {CannotCompute} the times are not evenly spaced from 0 (Python's message).
 */
export function cumulativeDamperLoss(response, substeps = 2) {
  const t = response.t;
  const bad = () => new CannotCompute("cumulative_damper_loss needs evenly spaced times t (s) from 0");
  if (typeof t === "number" || t.length < 2 || t[0] !== 0) throw bad();
  const d0 = t[1] - t[0];
  for (let i = 1; i < t.length; i++) {
    // np.allclose(np.diff(t), d0): |d - d0| <= 1e-8 + 1e-5 |d0|
    if (!(Math.abs((t[i] - t[i - 1]) - d0) <= 1e-8 + 1e-5 * Math.abs(d0))) throw bad();
  }
  const out = new Float64Array(t.length);
  const c = response.joint.c;
  if (c === 0) return out;
  const panels = 2 * substeps;
  // The fine grid is linspace's, so its twist rate can come from the cheaper evenly spaced
  // basis (exact.js, Response.twistRateOnLinspace): the same values to a few last places,
  // in arrays kept from one call to the next.
  const scratch = fineScratch((t.length - 1) * panels + 1);
  const power = response.twistRateOnLinspace(t[t.length - 1], scratch);
  const fine = scratch.t;
  for (let i = 0; i < power.length; i++) power[i] = c * power[i] * power[i];
  const h = fine[1] - fine[0];
  const third = h / 3.0;
  let total = 0.0;
  for (let i = 0; i < t.length - 1; i++) {
    let interval = 0.0;
    for (let s = 0; s < substeps; s++) {
      const j = 2 * (i * substeps + s);
      const pair = (power[j] + 4.0 * power[j + 1] + power[j + 2]) * third;
      interval = s === 0 ? pair : interval + pair;
    }
    total += interval;
    out[i + 1] = total;
  }
  return out;
}
