// Twin of flexjoint/lessons/feedforward.py's panel: lesson 12's rest-to-rest move, planned with
// rigid or flexible feedforward for one stiffness and driving a joint of another -- the load's
// path, the twist and the torque, and what the move leaves -- computed in the browser.

import { flatFeedforward, rigidFeedforward } from "../core/feedforward.js";
import { Joint } from "../core/model.js";
import { linspace } from "../core/numpy.js";
import { floatRepr, fmt } from "../core/pyformat.js";
import { CannotCompute, positive, real } from "../core/validate.js";
import { Curve, Plot } from "../view/chart.js";
import { View } from "../view/panel.js";
import { short } from "./common.js";

/** How lesson 12 draws each plan: [legend, colour, line style] (feedforward.PLAN_STYLES). */
export const PLAN_STYLES = Object.freeze({
  rigid: ["rigid feedforward", "reddish_purple", [0, [7, 2.5]]],
  flat: ["flexible feedforward", "blue", "-"],
});
/** Times of the panel: 0 to 1.5 s every 1 ms (feedforward.PANEL_TIMES). */
export const PANEL_TIMES = linspace(0.0, 1.5, 1501);
/** The plans in slider order and what the slider shows (feedforward.PLAN_CHOICES). */
export const PLAN_CHOICES = Object.freeze([["rigid", "rigid"], ["flat", "flexible"]]);
const ROUNDING = 1e-12;

const clean = (x) => (Math.abs(x) < ROUNDING ? 0.0 : x);

/**
 * The plan that the panel's `plan` slider selects (feedforward.plan_choice).
 * @param {*} plan index into PLAN_CHOICES (0 or 1)
 * @returns {string[]} [kind, label]
 * @throws {CannotCompute} not one of the indices (Python's message)
 */
export function planChoice(plan) {
  const index = real(plan, "plan", "plan index");
  if (!Number.isInteger(index) || index < 0 || index >= PLAN_CHOICES.length) {
    throw new CannotCompute(`plan (plan index) must be 0 or 1 (rigid, flexible), got ${floatRepr(index)}`);
  }
  return PLAN_CHOICES[index];
}

/**
 * Lesson 12's panel for {duration, k_model, k_true, plan} (feedforward.panel_view).
 * @param {{duration?: number, k_model?: number, k_true?: number, plan?: number, c?: number,
 *   distance?: number}} values s, N m/rad, a PLAN_CHOICES index, N m s/rad, rad
 * @returns {object} View
 */
export function panelView({ duration = 0.3, k_model = 8.0, k_true = 8.0, plan = 1.0, c = 0.2,
  distance = 0.5 } = {}) {
  duration = positive(duration, "duration", "s");
  k_model = positive(k_model, "k_model", "N m/rad");
  k_true = positive(k_true, "k_true", "N m/rad");
  const [kind, label] = planChoice(plan);
  const model = new Joint({ k: k_model, c });
  const trueJoint = new Joint({ k: k_true, c });
  const move = (kind === "flat" ? flatFeedforward : rigidFeedforward)(model, distance, duration);
  const t = PANEL_TIMES;
  const r = move.response(t, trueJoint);
  const o = r.outcome;
  const planned = move.plannedState(t);
  const [legend, color, style] = PLAN_STYLES[kind];
  const plannedTwist = planned[0].map((v, i) => v - planned[1][i]);
  const loadPlot = Plot([
    Curve("planned_q", "planned load path", t, planned[1], "reference", { dashed: true }),
    Curve("q", "load angle q", t, r.q, "load"),
    Curve("theta", "motor coordinate θ", t, r.theta, "motor")],
  "Time (s)", "Angle (rad)", { cursor: duration });
  const twistPlot = Plot([
    Curve("planned_twist", "planned twist", t, plannedTwist, "reference", { dashed: true }),
    Curve("twist", "twist δ", t, r.twist, "twist")],
  "Time (s)", "Twist (rad)", { cursor: duration });
  const torquePlot = Plot([Curve("torque", legend, t, r.u, color, { linestyle: style })],
    "Time (s)", "Torque u (N m)", { cursor: duration });
  const R = clean(o.residual_twist), error = clean(o.load_error);
  const readouts = [
    ["Plan", label],
    ["Model k (N m/rad)", fmt(k_model, 1)],
    ["True k (N m/rad)", fmt(k_true, 1)],
    ["Residual twist R (rad)", fmt(R)],
    ["Load swing after T (rad)", fmt(clean(o.residual_load))],
    ["Load error at T (mrad)", fmt(1000.0 * error, 3)],
    ["Peak torque (N m)", fmt(o.peak_torque, 4)],
  ];
  const description = `A ${short(distance)} rad move in ${short(duration)} s, ${legend} for k = ` +
    `${short(k_model)} N m/rad, drives a joint of k = ${short(k_true)} N m/rad: ` +
    `${fmt(R, 4)} rad of twist left ringing, the load ${fmt(error, 4)} rad off at T, ` +
    `peak torque ${fmt(o.peak_torque, 3)} N m.`;
  return View([loadPlot, twistPlot, torquePlot], description, readouts,
    `True / model stiffness = ${fmt(k_true / k_model, 3)}.`);
}
