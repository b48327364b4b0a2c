// Twin of flexjoint/lessons/common.py: the course's time grids and the plots of a response
// against time that several lessons' panels share (same keys, labels, colours, styles).

import { linspace } from "../core/numpy.js";
import { formatFloat } from "../core/pyformat.js";
import { Curve, Plot } from "../view/chart.js";

/** Times of lessons 4, 5 and 10: 0 to 1 s every 1 ms (common.LESSON_TIMES). */
export const LESSON_TIMES = linspace(0.0, 1.0, 1001);

/**
 * Evenly spaced times 0 .. duration, s (common.time_grid).
 * @param {number} [duration=1.0] last time, s (> 0)
 * @param {number} [points=501]
 * @returns {Float64Array} shape (points,)
 */
export function timeGrid(duration = 1.0, points = 501) {
  if (!(duration > 0)) throw new Error(`duration (s) must be greater than 0, got ${duration}`);
  return linspace(0.0, duration, points);
}

/**
 * Fields of the Response `r` against its times, as one Plot (common.over_time).
 * @param {object} r a Response on a 1-D grid
 * @param {string} ylabel with its unit
 * @param {number|null} cursor time of the dotted line, s
 * @param {Array<[string, string, string, string, boolean]>} curves (key, legend, field, colour, dashed)
 * @returns {object} Plot
 */
export function overTime(r, ylabel, cursor, curves) {
  return Plot(curves.map(([key, label, field, color, dashed]) => Curve(key, label, r.t, r[field], color, { dashed })),
              "Time (s)", ylabel, { cursor });
}

/**
 * Motor coordinate and load angle (and the mean angle) against time (common.angle_plot).
 * @param {object} r a Response on a 1-D grid
 * @param {{cursor?: number|null, mean?: boolean}} [options]
 * @returns {object} Plot with keys theta, q (and mean), rad
 */
export function anglePlot(r, { cursor = null, mean = true } = {}) {
  const curves = [["theta", "Motor coordinate θ (joint side)", "theta", "motor", false],
                  ["q", "Load angle q", "q", "load", false]];
  if (mean) curves.push(["mean", "Mean angle α", "mean_angle", "mean", true]);
  return overTime(r, "Angle (rad)", cursor, curves);
}

/**
 * Twist and its relative-equilibrium reference against time (common.twist_plot).
 * @param {object} r a Response on a 1-D grid
 * @param {{cursor?: number|null}} [options]
 * @returns {object} Plot with keys twist, equilibrium (dashed), rad
 */
export function twistPlot(r, { cursor = null } = {}) {
  return overTime(r, "Twist (rad)", cursor, [
    ["twist", "Twist δ = θ − q", "twist", "twist", false],
    ["equilibrium", "Relative equilibrium δ_eq", "relative_equilibrium_twist", "reference", true]]);
}

/**
 * Spring, damper and transmitted torque on the load against time (common.torque_plot).
 * @param {object} r a Response on a 1-D grid
 * @param {{cursor?: number|null}} [options]
 * @returns {object} Plot with keys spring, damper, transmitted, N m
 */
export function torquePlot(r, { cursor = null } = {}) {
  return overTime(r, "Torque on the load (N m)", cursor, [
    ["spring", "Spring kδ", "spring_torque", "spring", false],
    ["damper", "Damper cδ̇", "damper_torque", "loss", true],
    ["transmitted", "Transmitted τs", "transmitted_torque", "stored", false]]);
}

/**
 * A parameter the caller chose, written as briefly as it was given: Python's f"{value:g}".
 * @param {number} value
 * @returns {string}
 */
export function short(value) {
  return formatFloat(value, "g");
}
