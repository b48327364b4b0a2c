// Twin of flexjoint/lessons/modal.py: lesson 03's panel, the two coordinates with their
// mean angle and the twist about its centre, computed in the browser.

import { solve } from "../core/exact.js";
import { Joint } from "../core/model.js";
import { fmt } from "../core/pyformat.js";
import { real } from "../core/validate.js";
import { View } from "../view/panel.js";
import { anglePlot, overTime, timeGrid } from "./common.js";

/**
 * The two coordinates with their mean (top) and the twist about its centre (bottom).
 * @param {object} r a Response on a 1-D grid
 * @param {{cursor?: number|null}} [options]
 * @returns {Array<object>} two Plots (modal.modal_plots)
 */
export function modalPlots(r, { cursor = null } = {}) {
  return [anglePlot(r, { cursor, mean: true }),
          overTime(r, "Twist (rad)", cursor, [
            ["twist", "Twist δ", "twist", "twist", false],
            ["equilibrium", "Centre of the twist δ_eq", "relative_equilibrium_twist", "reference", true]])];
}

/**
 * Lesson 3's panel for slider values {k, u, load} (modal.panel_view).
 * @param {{k?: number, u?: number, load?: number, twist?: number}} values k in N m/rad, torques in N m, twist in rad
 * @returns {object} View
 */
export function panelView({ k = 8.0, u = 0.0, load = 0.0, twist = 0.1 } = {}) {
  twist = real(twist, "twist", "rad");
  const joint = new Joint({ k });
  const r = solve(joint, timeGrid(), { theta0: twist, u, load });
  const half = r.at(joint.period / 2);
  return View(
    modalPlots(r),
    `Top: θ and q with their mean angle α, which moves with acceleration ` +
    `${fmt(r.common_acceleration, 3)} rad/s²; bottom: the twist δ oscillates at ` +
    `${fmt(joint.natural_frequency_hz, 3)} Hz about its centre δ_eq = ` +
    `${fmt(r.relative_equilibrium_twist, 4)} rad.`,
    [["Reduced inertia μ (kg m²)", fmt(joint.reduced_inertia)],
     ["Natural frequency ωn (rad/s)", fmt(joint.natural_frequency)],
     ["Natural frequency (Hz)", fmt(joint.natural_frequency_hz)],
     ["Period (s)", fmt(joint.period)],
     ["Initial mean angle α (rad)", fmt(r.at(0.0).mean_angle)],
     ["Relative equilibrium δ_eq (rad)", fmt(r.relative_equilibrium_twist)],
     ["Common acceleration (rad/s²)", fmt(r.common_acceleration)],
     ["θ after half a period (rad)", fmt(half.theta)],
     ["q after half a period (rad)", fmt(half.q)]]);
}
