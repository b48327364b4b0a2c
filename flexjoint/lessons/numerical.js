// Twin of flexjoint/lessons/numerical.py's panel: lesson 06's RK4 twist error for one step
// against the exact twist of the free release, computed in the browser.

import { simulate } from "../core/numeric.js";
import { preset, presetJoint, solvePreset } from "../core/presets.js";
import { fmt, formatFloat } from "../core/pyformat.js";
import { Curve, Plot } from "../view/chart.js";
import { View } from "../view/panel.js";

/** RK4 steps offered by lesson 6's slider, s (numerical.RK4_PANEL_STEPS). */
export const RK4_PANEL_STEPS = Object.freeze([0.02, 0.01, 0.005, 0.0025, 0.002, 0.001, 0.0005, 0.00025, 0.0001]);

/** Whole decades around the positive values (numerical._decades): [lo, hi]. */
function decades(values) {
  let min = Infinity;
  let max = -Infinity;
  for (let i = 0; i < values.length; i++) {
    const v = values[i];
    if (v > 0) {
      if (v < min) min = v;
      if (v > max) max = v;
    }
  }
  if (min === Infinity) return [1e-16, 1.0];
  const lo = 10.0 ** Math.floor(Math.log10(min));
  const hi = 10.0 ** Math.ceil(Math.log10(max));
  return [lo, hi > lo ? hi : 10 * lo];
}

/** |rk4 twist - exact twist| on the trajectory's grid. */
function twistError(run, p) {
  const rk = run.twist;
  const exact = solvePreset(p, run.t).twist;
  const out = new Float64Array(rk.length);
  for (let i = 0; i < rk.length; i++) out[i] = Math.abs(rk[i] - exact[i]);
  return { error: out, rk, exact };
}

/**
 * Lesson 6's panel for slider values {h} (numerical.panel_view): the free release's twist
 * error under RK4 with step h against the exact solution.
 * @param {{h?: number, duration?: number}} values h and duration in s
 * @returns {object} View
 */
export function panelView({ h = 0.005, duration = 0.5 } = {}) {
  const p = preset("free");
  const joint = presetJoint(p);
  const run = simulate(joint, duration, { h, theta0: p.twist });
  const half = simulate(joint, duration, { h: h / 2, theta0: p.twist });
  const { error, rk, exact } = twistError(run, p);
  let worst = -Infinity;
  for (let i = 0; i < error.length; i++) worst = Math.max(worst, error[i]);
  const halfError = twistError(half, p).error;
  let worstHalf = -Infinity;
  for (let i = 0; i < halfError.length; i++) worstHalf = Math.max(worstHalf, halfError[i]);
  const i = Math.round(0.1 / h);
  const t = run.t;
  const later = t.subarray(1);      // t > 0: every grid time but the first
  const laterError = error.subarray(1);
  const plots = [Plot([Curve("error", "|RK4 − exact| twist", later, laterError, "twist")],
    "Time (s)", "Twist error (rad)", { yscale: "log", cursor: 0.1, ylim: decades(laterError) })];
  const g = (x) => formatFloat(x, "g");
  const description = `Twist error of RK4 with h = ${g(h)} s (${t.length - 1} steps) on the free ` +
    `release: the largest over ${g(duration)} s is ${formatFloat(worst, ".2e")} rad.`;
  const readouts = [
    ["RK4 twist δ at 0.1 s (rad)", fmt(rk[i])],
    ["Exact twist δ at 0.1 s (rad)", fmt(exact[i])],
    ["Error at 0.1 s (rad)", formatFloat(error[i], ".2e")],
    [`Largest error over ${g(duration)} s (rad)`, formatFloat(worst, ".2e")],
    ["Error shrinks when h is halved by", `${formatFloat(worst / worstHalf, ".1f")}x`],
  ];
  return View(plots, description, readouts,
    "Fourth order: halving the step should divide the error by about 16.");
}
