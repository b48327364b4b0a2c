// Twin of flexjoint/lessons/damping.py: lesson 04's panel, the released twist for one damping
// with its regime named, computed in the browser.

import { solve } from "../core/exact.js";
import { Joint } from "../core/model.js";
import { fmt, formatFloat } from "../core/pyformat.js";
import { status } from "../core/readouts.js";
import { real } from "../core/validate.js";
import { Curve, Plot } from "../view/chart.js";
import { View } from "../view/panel.js";
import { REGIME_LINESTYLES } from "../view/style.js";
import { LESSON_TIMES } from "./common.js";

/**
 * Lesson 4's panel for slider values {k, c} (damping.panel_view).
 * @param {{k?: number, c?: number, twist?: number}} values stiffness, N m/rad; coupling
 *   damping, N m s/rad; initial twist, rad (theta0 = twist, q0 = 0, at rest, no torques)
 * @returns {object} View
 */
export function panelView({ k = 8.0, c = 0.2, twist = 0.1 } = {}) {
  twist = real(twist, "twist", "rad");
  const joint = new Joint({ k, c });
  const t = LESSON_TIMES;
  const r = solve(joint, t, { theta0: twist });
  const free = solve(joint.replace({ c: 0.0 }), t, { theta0: twist });
  const reach = 1.05 * Math.abs(twist);
  const regime = joint.regime;
  const chartPlots = [Plot(
    [Curve("twist", `twist, ${regime}`, t, r.twist, regime, { linestyle: REGIME_LINESTYLES[regime] }),
     Curve("undamped", "undamped, same k", t, free.twist, "undamped",
           { linestyle: REGIME_LINESTYLES.undamped })],
    "Time (s)", "Twist (rad)", { cursor: 0.1, ylim: [-reach, reach] })];
  const at = r.at(0.1);
  const description = `Twist released from ${formatFloat(twist, "g")} rad with k = ${formatFloat(k, "g")} ` +
    `N m/rad and c = ${formatFloat(c, "g")} N m s/rad: ${joint.regime} (ζ = ` +
    `${fmt(joint.damping_ratio, 3)}), with the undamped swing dotted behind it.`;
  const readouts = [
    ["Damping ratio ζ", fmt(joint.damping_ratio)],
    ["Critical damping c_crit (N m s/rad)", fmt(joint.critical_damping)],
    ["Regime", joint.regime],
    ["Natural frequency fn (Hz)", fmt(joint.natural_frequency_hz)],
    ["Twist δ at 0.1 s (rad)", fmt(at.twist)],
    ["Mean angle α at 0.1 s (rad)", fmt(at.mean_angle)],
  ];
  return View(chartPlots, description, readouts, status(r));
}
