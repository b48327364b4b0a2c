// Twin of flexjoint/lessons/encoder.py's panel: lesson 08's Bode plot of the motor coordinate
// and the load angle per motor torque, with its readouts, computed in the browser.

import { frequencyResponse, loadPerMotor } from "../core/frequency.js";
import { Joint } from "../core/model.js";
import { geomspace, unique } from "../core/numpy.js";
import { floatRepr, fmt } from "../core/pyformat.js";
import { CannotCompute, positive } from "../core/validate.js";
import { Curve, Plot } from "../view/chart.js";
import { View } from "../view/panel.js";
import { short } from "./common.js";

/** Frequencies of lesson 8's Bode plots, rad/s: geomspace(1, 1000, 481) (encoder.BODE_OMEGA). */
export const BODE_OMEGA = geomspace(1.0, 1000.0, 481);

/**
 * `omega` with the joint's antiresonance and resonance added, sorted (encoder.bode_omega).
 * @param {import("../core/model.js").Joint} joint
 * @param {ArrayLike<number>} [omega=BODE_OMEGA] rad/s
 * @returns {Float64Array} rad/s
 */
export function bodeOmega(joint, omega = BODE_OMEGA) {
  const w = new Float64Array(omega.length + 2);
  w.set(omega);
  w[omega.length] = joint.antiresonance;
  w[omega.length + 1] = joint.natural_frequency;
  return unique(w);
}

function extremes(a) {
  let lo = Infinity;
  let hi = -Infinity;
  for (let i = 0; i < a.length; i++) {
    if (a[i] < lo) lo = a[i];
    if (a[i] > hi) hi = a[i];
  }
  return [lo, hi];
}

/**
 * Bode magnitude (dB) and continuous phase (deg) of theta/u and q/u (encoder.bode_plots).
 * @param {import("../core/model.js").Joint} joint a damped joint (c > 0)
 * @param {ArrayLike<number>} [omega=BODE_OMEGA] rad/s
 * @returns {Array<object>} [magnitude Plot, phase Plot]
 * @throws {CannotCompute} an undamped joint (Python's message).
 */
export function bodePlots(joint, omega = BODE_OMEGA) {
  if (!(joint.c > 0.0)) {
    throw new CannotCompute(`c (N m s/rad) must be greater than 0 for a Bode plot (without ` +
      `damping the peak is infinite), got ${floatRepr(joint.c)}`);
  }
  const w = bodeOmega(joint, omega);
  const fr = frequencyResponse(joint, w);
  const marks = frequencyResponse(joint, [joint.antiresonance, joint.natural_frequency]);
  const at = marks.magnitude_db("theta");
  const thetaDb = fr.magnitude_db("theta");
  const qDb = fr.magnitude_db("q");
  const [thetaMin, thetaMax] = extremes(thetaDb);
  const qMax = extremes(qDb)[1];
  const limits = [10.0 * Math.floor((thetaMin - 20.0) / 10.0),
    10.0 * Math.ceil((Math.max(thetaMax, qMax) + 5.0) / 10.0)];
  const magnitude = Plot([
    Curve("theta_mag", "motor θ/u", w, thetaDb, "motor"),
    Curve("q_mag", "load q/u", w, qDb, "load"),
    Curve("antiresonance", "antiresonance ωa = √(k/Jl)", joint.antiresonance, at[0], "black", { marker: "v" }),
    Curve("resonance", "resonance ωn = √(k/μ)", joint.natural_frequency, at[1], "vermillion", { marker: "^" })],
  "Frequency ω (rad/s)", "Magnitude (dB)", { xscale: "log", ylim: limits });
  const phase = Plot([
    Curve("theta_phase", "motor θ/u", w, fr.phase_deg("theta"), "motor"),
    Curve("q_phase", "load q/u", w, fr.phase_deg("q"), "load")],
  "Frequency ω (rad/s)", "Phase (deg)", { xscale: "log" });
  return [magnitude, phase];
}

/**
 * The one-line description of bodePlots for `joint` (encoder.bode_description).
 * @param {import("../core/model.js").Joint} joint
 * @param {Array<object>} plots what bodePlots returned for it
 * @returns {string}
 */
export function bodeDescription(joint, plots) {
  const curves = {};
  for (const p of plots) for (const c of p.curves) curves[c.key] = c;
  const dip = curves.antiresonance.y;
  const peak = curves.resonance.y;
  const top = extremes(curves.theta_phase.y)[1];
  const low = extremes(curves.q_phase.y)[0];
  return `Bode plot of θ and q per N m of motor torque (k = ${short(joint.k)} N m/rad, c = ` +
    `${short(joint.c)} N m s/rad): θ/u dips to ${fmt(dip, 1)} dB at the antiresonance ` +
    `${fmt(joint.antiresonance, 3)} rad/s and reaches ${fmt(peak, 1)} dB at the resonance ` +
    `${fmt(joint.natural_frequency, 3)} rad/s; q/u shares the resonance but has no dip. ` +
    `θ's phase climbs to ${fmt(top, 1)}° between them and never leaves -180° to 0°, ` +
    `while q's falls past -180° to ${fmt(low, 1)}°.`;
}

/**
 * Lesson 8's panel for slider values {k, c, ratio} (encoder.panel_view).
 * @param {{k?: number, c?: number, ratio?: number, Jl?: number}} values k in N m/rad, c in
 *   N m s/rad, ratio = Jl/Jm, Jl in kg m^2
 * @returns {object} View
 */
export function panelView({ k = 8.0, c = 0.2, ratio = 4.0, Jl = 0.08 } = {}) {
  ratio = positive(ratio, "ratio", "Jl/Jm, dimensionless");
  Jl = positive(Jl, "Jl", "kg m^2");
  const joint = new Joint({ k, c, Jm: Jl / ratio, Jl });
  const plots = bodePlots(joint);
  const wa = joint.antiresonance;
  const wn = joint.natural_frequency;
  const follow = loadPerMotor(joint, wa);
  const readouts = [
    ["Resonance ωn = √(k/μ) (rad/s)", fmt(wn)],
    ["Resonance fn (Hz)", fmt(joint.natural_frequency_hz)],
    ["Antiresonance ωa = √(k/Jl) (rad/s)", fmt(wa)],
    ["Antiresonance fa (Hz)", fmt(joint.antiresonance_hz)],
    ["ωn/ωa = √(1 + Jl/Jm)", fmt(wn / wa, 4)],
    ["Motor inertia Jm (kg m²)", fmt(joint.Jm)],
    ["Damping ratio ζ", fmt(joint.damping_ratio)],
    ["Load per motor motion |q/θ| at ωa", fmt(follow, 3)],
  ];
  const note = `Near ${fmt(wa, 2)} rad/s a torque barely moves the motor but swings the load ` +
    `${fmt(follow, 2)} times as far: a loop closed on the motor encoder cannot see ` +
    "or steady the load there.";
  return View(plots, bodeDescription(joint, plots), readouts, note);
}
