// Twin of flexjoint/lessons/energy.py: lesson 05's panel, the energy ledger of the free release
// for one damping, computed in the browser.

import { solve } from "../core/exact.js";
import { Joint } from "../core/model.js";
import { spacing } from "../core/numpy.js";
import { fmt, formatFloat } from "../core/pyformat.js";
import { orderBound } from "../core/readouts.js";
import { real } from "../core/validate.js";
import { Curve, Plot } from "../view/chart.js";
import { View } from "../view/panel.js";
import { LESSON_TIMES } from "./common.js";

/** Without a damper the residual is rounding alone, within this many last places of the
 * initial energy (energy.ROUNDING_ULPS). */
export const ROUNDING_ULPS = 64;

/** The residual as "-3.05e-10" or, with no damper, "< 1e-15" (energy._residual_text). */
function residualText(residual, c, initialEnergy) {
  if (c === 0.0) return orderBound(ROUNDING_ULPS * spacing(initialEnergy));
  return formatFloat(residual, ".2e");
}

/**
 * Lesson 5's panel for slider values {c, time} (energy.panel_view).
 * @param {{c?: number, time?: number, twist?: number}} values coupling damping, N m s/rad;
 *   replay time of the ledger's readouts, s; initial twist, rad (k = 8 N m/rad, at rest,
 *   no torques)
 * @returns {object} View
 */
export function panelView({ c = 0.2, time = 0.1, twist = 0.1 } = {}) {
  time = real(time, "time", "s");
  twist = real(twist, "twist", "rad");
  const joint = new Joint({ k: 8.0, c });
  const t = LESSON_TIMES;
  const r = solve(joint, t, { theta0: twist });
  const top = 1.05 * r.initial_energy;
  const loss = r.damper_loss;
  const stored = r.stored_energy;
  const chartPlots = [Plot(
    [Curve("kinetic", "kinetic", t, r.kinetic_energy, "kinetic"),
     Curve("spring", "spring", t, r.spring_energy, "spring"),
     Curve("loss", "damper loss", t, loss, "loss"),
     Curve("total", "stored + loss", t, stored.map((e, i) => e + loss[i]), "black", { dashed: true })],
    "Time (s)", "Energy (J)", { cursor: time, ylim: [-0.02 * top, top] })];
  const at = r.at(time);
  const g = (x) => formatFloat(x, "g");
  const description = `Energy of the free release of ${g(twist)} rad with c = ${g(c)} N m s/rad: ` +
    `at ${g(time)} s the joint stores ${fmt(at.stored_energy)} J and the damper ` +
    `has taken ${fmt(at.damper_loss)} J of the initial ` +
    `${fmt(at.initial_energy)} J.`;
  const readouts = [
    [`Kinetic energy at ${g(time)} s (J)`, fmt(at.kinetic_energy)],
    ["Spring energy (J)", fmt(at.spring_energy)],
    ["Stored energy (J)", fmt(at.stored_energy)],
    ["Damper loss, Simpson (J)", fmt(at.damper_loss)],
    ["Damper loss, exact (J)", fmt(at.damper_loss_exact)],
    ["Motor work (J)", fmt(at.motor_work)],
    ["Signed load work (J)", fmt(at.load_work)],
    ["Energy balance residual (J)", residualText(at.energy_residual, c, at.initial_energy)],
  ];
  const note = c === 0.0
    ? "No damper, no external torque: the stored energy never changes."
    : `Stored energy plus damper loss: ${fmt(at.stored_energy + at.damper_loss)} J, ` +
      `the initial ${fmt(at.initial_energy)} J up to the Simpson residual.`;
  return View(chartPlots, description, readouts, note);
}
