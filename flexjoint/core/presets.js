// Twin of flexjoint/core/presets.py: the lab's named experiments with the seed lesson's values
// (PRESETS, DEFAULT_PRESET, RESET_TIME, preset()). Every preset starts the load at angle 0
// and the motor coordinate at the preset's twist, both at rest, with constant torques u and
// load, on the course's inertias Jm = 0.02 and Jl = 0.08 kg m^2.
// Pure functions, no DOM, no dependencies besides the sibling modules.

import { CannotCompute } from "./validate.js";
import { solve } from "./exact.js";
import { Joint } from "./model.js";
import { pyRepr } from "./pyformat.js";

function makePreset(name, title, values = {}) {
  return Object.freeze({ name, title, k: 8.0, c: 0.0, twist: 0.1, u: 0.0, load: 0.0, time: 0.1, ...values });
}

/**
 * The lab's presets by name, in button order (presets.PRESETS): each {name, title, k
 * (N m/rad), c (N m s/rad), twist (rad), u, load (N m), time (s, the instant the seed lesson
 * reads it at)}.
 */
export const PRESETS = Object.freeze({
  free: makePreset("free", "Free elastic oscillation"),
  damped: makePreset("damped", "Damped elastic oscillation", { c: 0.2 }),
  balanced: makePreset("balanced", "Apply balanced torques", { c: 0.2, twist: 0.0, u: 0.5, load: 0.5 }),
  held: makePreset("held", "Hold a loaded spring", { c: 0.2, twist: 0.0625, u: 0.5, load: 0.5 }),
  accelerate: makePreset("accelerate", "Accelerate both inertias", { c: 0.2, twist: 0.0, u: 0.5, time: 1.0 }),
});

/** The lab's default experiment, also what Reset restores (presets.DEFAULT_PRESET). */
export const DEFAULT_PRESET = PRESETS.free;
/** The replay time Reset restores, s (presets.RESET_TIME). */
export const RESET_TIME = 0.1;

/**
 * A preset by name (presets.preset).
 * @param {string} name free, damped, balanced, held or accelerate.
 * @returns {Readonly<Object>}
 * @throws {CannotCompute} an unknown name (Python's message lists the known ones).
 */
export function preset(name) {
  if (typeof name === "string" && Object.hasOwn(PRESETS, name)) return PRESETS[name];
  throw new CannotCompute(`preset must be one of ${Object.keys(PRESETS).join(", ")}; got ${pyRepr(name)}`);
}

/**
 * A preset's joint, with the course's default inertias (Preset.joint).
 * @param {Object} p a preset.
 * @returns {Joint}
 */
export function presetJoint(p) {
  return new Joint({ k: p.k, c: p.c });
}

/**
 * The exact response of a preset's experiment (Preset.solve).
 * @param {Object} p a preset.
 * @param {number|Float64Array|number[]} [t] times, s; defaults to the preset's time.
 * @returns {import("./exact.js").Response}
 */
export function solvePreset(p, t = undefined) {
  return solve(presetJoint(p), t === undefined ? p.time : t, { theta0: p.twist, u: p.u, load: p.load });
}
