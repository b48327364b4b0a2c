// Twin of flexjoint/core/readouts.py: READOUT_KEYS, readouts() (same keys, same values), the status
// sentence status() and the plain-text table format_readouts(), with identical strings; and of
// the lab's readout rows (flexjoint/lab.py's _READOUT_ROWS, _ENERGY_ROWS, LabState.report and
// LabState.regime_text). `fmt` and NO_VALUE live in pyformat.js (imported here, not exported
// again: the bundler takes each name from one module).
// Pure functions, no DOM, no dependencies besides the sibling modules.

import { CannotCompute } from "./validate.js";
import { DEFAULT_QUADRATURE_STEP } from "./exact.js";
import { fmt, formatFixed } from "./pyformat.js";

/**
 * "< 1e-13": the smallest power of ten above |value|, "= 0" for zero (readouts.order_bound).
 * @param {number} value a finite difference (any unit)
 * @returns {string}
 */
export function orderBound(value) {
  const magnitude = Math.abs(value);
  if (magnitude === 0) return "= 0";
  return `< 1e${Math.floor(Math.log10(magnitude)) + 1}`;
}

/** Keys of readouts(), in display order, each [label, unit] (readouts.READOUT_KEYS). */
export const READOUT_KEYS = Object.freeze({
  theta: ["Motor coordinate \u03b8, joint side", "rad"],
  q: ["Load angle", "rad"],
  theta_dot: ["Motor speed, joint side", "rad/s"],
  q_dot: ["Load speed", "rad/s"],
  twist: ["Twist", "rad"],
  twist_rate: ["Twist rate", "rad/s"],
  transmitted_torque: ["Transmitted torque", "N m"],
  spring_torque: ["Spring torque", "N m"],
  damper_torque: ["Damper torque", "N m"],
  relative_equilibrium_twist: ["Relative equilibrium twist", "rad"],
  common_acceleration: ["Common acceleration", "rad/s\u00b2"],
  mean_angle: ["Inertia-weighted mean angle", "rad"],
  natural_frequency_rad_s: ["Natural frequency", "rad/s"],
  natural_frequency_hz: ["Natural frequency", "Hz"],
  damped_frequency_hz: ["Damped frequency", "Hz"],
  damping_ratio: ["Damping ratio", ""],
  critical_damping: ["Critical damping", "N m s/rad"],
  regime: ["Regime", ""],
  kinetic_energy: ["Kinetic energy", "J"],
  spring_energy: ["Spring energy", "J"],
  stored_energy: ["Stored energy", "J"],
  initial_energy: ["Initial energy", "J"],
  motor_work: ["Motor input work", "J"],
  load_work: ["Signed load work", "J"],
  damper_loss: ["Damper loss, Simpson", "J"],
  damper_loss_exact: ["Damper loss, exact", "J"],
  energy_residual: ["Energy balance residual", "J"],
  status: ["Status", ""],
});

const GROUPS = [
  ["State", ["theta", "q", "theta_dot", "q_dot", "twist", "twist_rate", "mean_angle"]],
  ["Torque", ["transmitted_torque", "spring_torque", "damper_torque",
    "relative_equilibrium_twist", "common_acceleration"]],
  ["Joint", ["natural_frequency_rad_s", "natural_frequency_hz", "damped_frequency_hz",
    "damping_ratio", "critical_damping", "regime"]],
  ["Energy and work", ["kinetic_energy", "spring_energy", "stored_energy", "initial_energy",
    "motor_work", "load_work", "damper_loss", "damper_loss_exact", "energy_residual"]],
];

/** Length in code points, as Python's len(). */
function pyLen(s) {
  return [...s].length;
}

function padEnd(s, width) {
  return s + " ".repeat(Math.max(0, width - pyLen(s)));
}

function padStart(s, width) {
  return " ".repeat(Math.max(0, width - pyLen(s))) + s;
}

/**
 * The plain-language sentence on the regime and the mean angle (readouts.status).
 * @param {import("./exact.js").Response} response any response (only the experiment matters).
 * @returns {string} two sentences, identical to Python's.
 */
export function status(response) {
  const joint = response.joint;
  const zeta = joint.damping_ratio;
  const regime = {
    undamped: "Undamped twist: it oscillates forever and no energy is lost.",
    underdamped: `Underdamped twist (\u03b6 = ${formatFixed(zeta, 3)}): it ` +
      "oscillates inside a shrinking envelope.",
    critical: "Critically damped twist (\u03b6 = 1): released with " +
      "no twist rate, it settles as fast as it can without overshooting its " +
      "equilibrium; an initial twist rate can carry it across once.",
    overdamped: `Overdamped twist (\u03b6 = ${formatFixed(zeta, 3)}): two real ` +
      "modes decay without oscillation, crossing the equilibrium at most once, " +
      "and never when released with no twist rate.",
  }[joint.regime];
  const start = response.at(0.0);
  const alpha0 = start.mean_angle;
  const speed0 = start.mean_speed;
  const accel = response.common_acceleration;
  let mean;
  if (accel !== 0) {
    mean = `The net external torque u - load = ${fmt(response.u - response.load, 3)} ` +
      `N m accelerates the mean angle at ${fmt(accel, 3)} rad/s\u00b2.`;
  } else if (speed0 !== 0) {
    const why = joint.c ? "the damper acts only on the twist, so it cannot slow the shared rotation"
      : "nothing acts on the shared rotation";
    mean = `The mean angle keeps turning at ${fmt(speed0, 3)} rad/s: with no net ` +
      `external torque, ${why}.`;
  } else if (response.u !== 0) {
    mean = "Motor torque and load cancel, so the inertia-weighted mean angle never " +
      `moves from ${fmt(alpha0, 3)} rad.`;
  } else {
    mean = "No external torque acts, so the inertia-weighted mean angle never moves " +
      `from ${fmt(alpha0, 3)} rad.`;
  }
  return `${regime} ${mean}`;
}

/**
 * Every readout of the lab at one instant (readouts.readouts): the keys of READOUT_KEYS,
 * numbers in SI units (-0 shown as 0, as Python's "+ 0.0"), `regime` and `status` strings,
 * and null for damped_frequency_hz when the twist does not oscillate.
 * @param {import("./exact.js").Response} response at a number t.
 * @returns {Object<string, (number|string|null)>}
 * @throws {CannotCompute} the response holds an array of times (Python's message).
 */
export function readouts(response) {
  if (typeof response.t !== "number") {
    throw new CannotCompute(`readouts need a single time t (s), got shape (${response.t.length},)`);
  }
  const j = response.joint;
  const out = {};
  for (const key of Object.keys(READOUT_KEYS)) {
    if (key === "natural_frequency_rad_s") out[key] = j.natural_frequency;
    else if (key === "natural_frequency_hz") out[key] = j.natural_frequency_hz;
    else if (key === "damped_frequency_hz") {
      const f = j.damped_frequency_hz;
      out[key] = Number.isNaN(f) ? null : f;
    } else if (key === "damping_ratio" || key === "critical_damping" || key === "regime") out[key] = j[key];
    else if (key === "status") out[key] = status(response);
    else out[key] = response[key] + 0.0;
  }
  return out;
}

/**
 * readouts() laid out as the aligned plain-text table of readouts.format_readouts.
 * @param {Object} values from readouts().
 * @param {number|null} [time=null] the instant, s, for the heading.
 * @returns {string}
 */
export function formatReadouts(values, time = null) {
  let width = 0;
  for (const [label, unit] of Object.values(READOUT_KEYS)) width = Math.max(width, pyLen(`${label} (${unit})`));
  const lines = time === null || time === undefined ? [] : [`Readouts at t = ${fmt(time, 3)} s`, ""];
  for (const [title, keys] of GROUPS) {
    lines.push(title);
    for (const key of keys) {
      const [label, unit] = READOUT_KEYS[key];
      const text = unit ? `${label} (${unit})` : label;
      const v = values[key];
      lines.push(`  ${padEnd(text, width)}  ${padStart(typeof v === "string" ? v : fmt(v), 12)}`);
    }
    lines.push("");
  }
  lines.push(values.status);
  return lines.join("\n");
}

/**
 * The lab's readout rows, [key, label, unit] (lab._READOUT_ROWS): the damper-loss label names
 * the lab's fixed Simpson step.
 */
export const LAB_READOUT_ROWS = Object.freeze(["theta", "q", "theta_dot", "q_dot", "twist",
  "transmitted_torque", "spring_torque", "damper_torque", "relative_equilibrium_twist",
  "common_acceleration", "natural_frequency_hz", "damped_frequency_hz", "damping_ratio",
  "stored_energy", "damper_loss", "energy_residual"].map((key) => Object.freeze([key,
  READOUT_KEYS[key][0] + (key === "damper_loss" ? ` ${fmt(DEFAULT_QUADRATURE_STEP, 3)} s` : ""),
  READOUT_KEYS[key][1]])));

/** The lab's energy table, [key, label] (lab._ENERGY_ROWS), values in J. */
export const LAB_ENERGY_ROWS = Object.freeze(["kinetic_energy", "spring_energy", "initial_energy",
  "motor_work", "load_work"].map((key) => Object.freeze([key, READOUT_KEYS[key][0]])));

/**
 * The lab's formatted readouts: each row's key, label with unit, and value text (fmt).
 * @param {Object} values from readouts().
 * @returns {{readouts: Array<[string, string, string]>, energy: Array<[string, string, string]>}}
 *   [key, label (unit), text] for the readout grid and the energy table (J).
 */
export function labReadoutRows(values) {
  return {
    readouts: LAB_READOUT_ROWS.map(([key, label, unit]) => [key, unit ? `${label} (${unit})` : label, fmt(values[key])]),
    energy: LAB_ENERGY_ROWS.map(([key, label]) => [key, label, fmt(values[key])]),
  };
}

/**
 * The lab's regime line (LabState.regime_text).
 * @param {import("./model.js").Joint} joint
 * @returns {string} e.g. "Regime: underdamped (damping ratio 0.280; critical damping at this
 *   stiffness 0.7155 N m s/rad)".
 */
export function regimeText(joint) {
  return `Regime: ${joint.regime} (damping ratio ${fmt(joint.damping_ratio, 3)}; critical ` +
    `damping at this stiffness ${fmt(joint.critical_damping, 4)} N m s/rad)`;
}

/**
 * Every readout at the replay time as the lab's plain text (LabState.report).
 * @param {Object} values from readouts() at the replay time.
 * @param {number} time the replay time, s.
 * @param {import("./model.js").Joint} joint
 * @returns {string}
 */
export function labReport(values, time, joint) {
  const lines = [`Readouts at ${fmt(time, 2)} s`];
  for (const [key, label, unit] of LAB_READOUT_ROWS) {
    lines.push(`  ${padEnd(label + (unit ? ` (${unit})` : ""), 40)} ${padStart(fmt(values[key]), 12)}`);
  }
  lines.push(`Energy and work at ${fmt(time, 2)} s (J)`);
  for (const [key, label] of LAB_ENERGY_ROWS) {
    lines.push(`  ${padEnd(label, 40)} ${padStart(fmt(values[key]), 12)}`);
  }
  lines.push(regimeText(joint));
  lines.push(values.status);
  return lines.join("\n");
}
