// Twin of flexjoint/lessons/ringdown.py: lesson 09's panel (ringdown_fit_plot, panel_view), the
// tap test measured in the browser and the least-squares fit looked up in the table Python
// computed for every setting of the sliders (ringdown.panel_table): the same plots, numbers
// and words.

import { RingdownFit, decrementEstimate, ringdownMeasurement } from "../core/identify.js";
import { Joint } from "../core/model.js";
import { fmt } from "../core/pyformat.js";
import { CannotCompute, nonnegative, positive } from "../core/validate.js";
import { Curve, Plot } from "../view/chart.js";
import { View } from "../view/panel.js";
import { short } from "./common.js";

const DOTTED = [0, [1.5, 1.5]];

/** ringdown._envelope: A exp(-sigma (t - t0)), rad. */
function envelope(fit, t) {
  const sigma = fit.zeta * fit.natural_frequency;
  return Float64Array.from(t, (ti) => fit.amplitude * Math.exp(-sigma * (ti - fit.t0)));
}

/**
 * A measured twist with its fitted decay, envelope and the turning points used
 * (ringdown.ringdown_fit_plot).
 * @param {Float64Array} t sample times, s
 * @param {Float64Array} twist measured twist, rad
 * @param {RingdownFit|null} [fit=null] the fit of this trace; without it the fit's curves are empty
 * @returns {object} Plot with keys measured, fit, upper, lower, turns; rad against s
 */
export function ringdownFitPlot(t, twist, fit = null) {
  const empty = new Float64Array(0);
  let ft = empty;
  let fitted = empty;
  let upper = empty;
  let lower = empty;
  let tx = empty;
  let ty = empty;
  if (fit !== null) {
    ft = t;
    fitted = fit.decay(t);
    const env = envelope(fit, t);
    upper = env.map((e) => fit.offset + e);
    lower = env.map((e) => fit.offset - e);
    tx = Float64Array.from(fit.peaks, (i) => t[i]);
    ty = Float64Array.from(fit.peaks, (i) => twist[i]);
  }
  return Plot([Curve("measured", "measured twist", t, twist, "twist"),
               Curve("fit", "least-squares decay", ft, fitted, "black", { dashed: true }),
               Curve("upper", "envelope offset + A e^(−σt)", ft, upper, "vermillion", { linestyle: DOTTED }),
               Curve("lower", "envelope offset − A e^(−σt)", ft, lower, "vermillion", { linestyle: DOTTED }),
               Curve("turns", "turning points used", tx, ty, "reddish_purple", { marker: "o" })],
              "Time (s)", "Twist (rad)");
}

/** Index of `value` in the table's `name` grid, or a message naming the grid. */
function gridIndex(table, name, unit, value) {
  const i = table[name].indexOf(value);
  if (i < 0) {
    throw new CannotCompute(`${name} (${unit}) = ${short(value)} is not one of the panel's values ` +
      `${table[name].map(short).join(", ")}`);
  }
  return i;
}

/**
 * What identify_ringdown made of the tap test at one setting, from ringdown.panel_table.
 * @param {object} table the panel's table
 * @param {number} noise mrad
 * @param {number} duration s
 * @param {number} c N m s/rad
 * @returns {{fit: RingdownFit|null, message: string|null}} the fit, or the ValueError's message
 * @throws {CannotCompute} a value outside the table's grid
 */
export function lookUpFit(table, noise, duration, c) {
  const index = (gridIndex(table, "noise", "mrad", noise) * table.duration.length +
    gridIndex(table, "duration", "s", duration)) * table.c.length + gridIndex(table, "c", "N m s/rad", c);
  const entry = table.fits[index];
  if ("refused" in entry) return { fit: null, message: table.reasons[entry.refused] };
  const fields = { peaks: entry.peaks };
  table.fields.forEach((name, i) => { fields[name] = entry.fit[i]; });
  return { fit: new RingdownFit(fields), message: null };
}

/**
 * Lesson 9's panel for slider values {noise, duration, c} (ringdown.panel_view).
 * @param {{noise?: number, duration?: number, c?: number, k?: number}} values noise in mrad,
 *   duration in s, c in N m s/rad, k in N m/rad (the table's)
 * @param {object} table ringdown.panel_table: the fits for every setting on its grid
 * @returns {object} View
 * @throws {CannotCompute} a setting the table does not hold
 */
export function panelView({ noise = 0.5, duration = 1.0, c = 0.2, k = 8.0 } = {}, table) {
  noise = nonnegative(noise, "noise", "mrad");
  duration = positive(duration, "duration", "s");
  const joint = new Joint({ k, c });
  if (k !== table.k) throw new CannotCompute(`k (N m/rad) = ${short(k)} is not the table's ${short(table.k)}`);
  const { t, twist } = ringdownMeasurement(joint, 1e-3 * noise, duration, table.normal);
  const { fit, message } = lookUpFit(table, noise, duration, c);
  const zeta = joint.damping_ratio;
  const truth = 2.0 * Math.PI * zeta / Math.sqrt(1.0 - zeta * zeta);
  const setting = `Tap test at k = ${short(k)} N m/rad, c = ${short(c)} N m s/rad, ${short(noise)} mrad of noise ` +
    `on each encoder, ${short(duration)} s recorded`;
  if (fit === null) {
    const reason = message.startsWith("twist (rad): ") ? message.slice("twist (rad): ".length) : message;
    const blank = fmt(null);
    const readouts = [["Turning points used", blank], ["Log decrement δ_log, fit", blank],
                      ["δ_log of the true joint", fmt(truth)],
                      ["Damped frequency fd, fit (Hz)", blank],
                      ["Stiffness k, fit (N m/rad)", blank], ["Error of k (%)", blank],
                      ["Damping c, fit (N m s/rad)", blank], ["Error of c (%)", blank],
                      ["k from the turning points (N m/rad)", blank],
                      ["c from the turning points (N m s/rad)", blank]];
    return View([ringdownFitPlot(t, twist)],
                `${setting}: the fit refuses the trace, so only the measured twist is drawn.`,
                readouts, `The fit refused the trace: ${reason}.`);
  }
  const [kHand, cHand] = decrementEstimate(fit.log_decrement_initial, fit.damped_frequency_initial,
                                           joint.reduced_inertia);
  const readouts = [
    ["Turning points used", String(fit.n_peaks)],
    ["Log decrement δ_log, fit", fmt(fit.log_decrement, 4)],
    ["δ_log of the true joint", fmt(truth)],
    ["Damped frequency fd, fit (Hz)", fmt(fit.damped_frequency / (2.0 * Math.PI), 4)],
    ["Stiffness k, fit (N m/rad)", fmt(fit.k, 4)],
    ["Error of k (%)", fmt(100.0 * (fit.k / k - 1.0), 2)],
    ["Damping c, fit (N m s/rad)", fmt(fit.c, 4)],
    ["Error of c (%)", fmt(100.0 * (fit.c / c - 1.0), 2)],
    ["k from the turning points (N m/rad)", fmt(kHand, 4)],
    ["c from the turning points (N m s/rad)", fmt(cHand, 4)],
  ];
  return View([ringdownFitPlot(t, twist, fit)],
              `${setting}: the least-squares decay gives k = ${fmt(fit.k, 3)} N m/rad and ` +
              `c = ${fmt(fit.c, 4)} N m s/rad from ${fit.n_peaks} turning points and every ` +
              "sample.",
              readouts,
              `The fit misses the true joint by ${fmt(100 * Math.abs(fit.k / k - 1), 2)} % in k and ` +
              `${fmt(100 * Math.abs(fit.c / c - 1), 2)} % in c.`);
}
