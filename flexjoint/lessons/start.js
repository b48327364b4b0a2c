// Twin of flexjoint/lessons/start.py: lesson 00's panel, the free release read at an instant,
// computed in the browser.

import { solve } from "../core/exact.js";
import { Joint } from "../core/model.js";
import { fmt } from "../core/pyformat.js";
import { real } from "../core/validate.js";
import { View } from "../view/panel.js";
import { anglePlot, timeGrid, twistPlot } from "./common.js";

/**
 * Lesson 0's panel for slider values {twist, time} (start.panel_view).
 * @param {{twist?: number, time?: number, k?: number}} values initial twist, rad; readout
 *   time (the cursor), s; stiffness, N m/rad
 * @returns {object} View
 */
export function panelView({ twist = 0.1, time = 0.1, k = 8.0 } = {}) {
  twist = real(twist, "twist", "rad");
  time = real(time, "time", "s");
  const r = solve(new Joint({ k }), timeGrid(), { theta0: twist });
  const at = r.at(time);
  return View(
    [twistPlot(r, { cursor: time }), anglePlot(r, { cursor: time })],
    `Free release from a ${fmt(twist, 3)} rad twist; the dotted line marks the readout ` +
    `time ${fmt(time, 2)} s, where the twist is ${fmt(at.twist)} rad.`,
    [["Motor coordinate θ (rad)", fmt(at.theta)], ["Load angle q (rad)", fmt(at.q)],
     ["Twist δ (rad)", fmt(at.twist)],
     ["Transmitted torque (N m)", fmt(at.transmitted_torque)],
     ["Stored energy (J)", fmt(at.stored_energy)]]);
}
