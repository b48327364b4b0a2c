// Twin of flexjoint/lessons/twist.py: lesson 02's panel, the static hold and the balanced-torques
// start from zero twist, computed in the browser.

import { solve } from "../core/exact.js";
import { Joint, staticHold } from "../core/model.js";
import { fmt } from "../core/pyformat.js";
import { View } from "../view/panel.js";
import { anglePlot, timeGrid, twistPlot } from "./common.js";

/** numpy.argmax(numpy.abs(x)): the first index of the largest magnitude (NaN wins, as in numpy). */
function argmaxAbs(x) {
  let best = 0;
  let top = -Infinity;
  for (let i = 0; i < x.length; i++) {
    const a = Math.abs(x[i]);
    if (Number.isNaN(a)) return i;
    if (a > top) {
      top = a;
      best = i;
    }
  }
  return best;
}

/**
 * Lesson 2's panel for slider values {load, k} (twist.panel_view).
 * @param {{load?: number, k?: number, c?: number}} values signed load torque (the motor
 *   applies u = load), N m; stiffness, N m/rad; coupling damping, N m s/rad
 * @returns {object} View
 */
export function panelView({ load = 0.5, k = 8.0, c = 0.2 } = {}) {
  const joint = new Joint({ k, c });
  const hold = staticHold(joint, load);
  const r = solve(joint, timeGrid(), { u: load, load });
  const twist = r.twist;
  const peak = twist[argmaxAbs(twist)];
  const ratio = hold.twist !== 0 ? fmt(peak / hold.twist, 3) : "n/a";
  return View(
    [twistPlot(r), anglePlot(r)],
    `Balanced torques of ${fmt(load, 2)} N m applied to an untwisted joint at k = ` +
    `${fmt(k, 1)} N m/rad: the twist overshoots to ${fmt(peak, 4)} rad before settling ` +
    `at the static twist ${fmt(hold.twist, 5)} rad.`,
    [["Holding motor torque u (N m)", fmt(hold.u)],
     ["Static twist δ = τl/k (rad)", fmt(hold.twist)],
     ["Static twist (degrees)", fmt(hold.twist * (180.0 / Math.PI), 3)],
     ["Spring energy at the hold (J)", fmt(hold.spring_energy)],
     ["Peak twist from zero twist (rad)", fmt(peak)],
     ["Peak / static twist", ratio],
     ["Twist at 0.1 s from zero twist (rad)", fmt(r.at(0.1).twist)]]);
}
