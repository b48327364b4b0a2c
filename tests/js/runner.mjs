// Test runner for the browser twin (flexjoint/browser/): reads one JSON batch of cases on
// stdin, runs each through the JavaScript modules and writes the results as JSON on stdout.
//
// Codec: codec.mjs (the same as jsrun.py's).
// Input:  {"cases": [{"op": ..., ...}, ...]}
// Output: {"results": [{"ok": value} | {"error": {"name", "message", "pyType"}}, ...]}

import { Joint } from "../../flexjoint/core/model.js";
import { solve } from "../../flexjoint/core/exact.js";
import { floatRepr, fmt, formatFloat, formatThousands, pyRepr, pyTypeName } from "../../flexjoint/core/pyformat.js";
import { formatReadouts, labReadoutRows, labReport, readouts, regimeText, status } from "../../flexjoint/core/readouts.js";
import { labFrame, labSettings } from "../../flexjoint/lessons/lab.js";
import { GL_NODES, GL_WEIGHTS } from "../../flexjoint/core/quadrature.js";
import { PRESETS, preset, solvePreset } from "../../flexjoint/core/presets.js";
import { decode, encode } from "./codec.mjs";

const JOINT_FIELDS = ["k", "c", "Jm", "Jl", "total_inertia", "reduced_inertia", "motor_share",
  "load_share", "natural_frequency", "natural_frequency_hz", "period", "critical_damping",
  "damping_ratio", "damped_frequency", "damped_frequency_hz", "antiresonance",
  "antiresonance_hz", "regime"];

/** Readouts as text, each number by fmt (six decimals), strings as they are. */
function shown(values) {
  return Object.fromEntries(Object.entries(values).map(([k, v]) => [k, typeof v === "string" ? v : fmt(v)]));
}

function pick(object, names) {
  const out = {};
  for (const name of names) out[name] = object[name];
  return out;
}

const OPS = {
  format: ({ x, spec }) => formatFloat(x, spec),
  fmt: ({ x, digits }) => (digits === undefined ? fmt(x) : fmt(x, digits)),
  repr: ({ value }) => [pyRepr(value), pyTypeName(value)],
  floatRepr: ({ x }) => floatRepr(x),
  thousands: ({ n }) => formatThousands(n),
  joint: ({ params }) => {
    const j = new Joint(params);
    return { ...pick(j, JOINT_FIELDS), repr: String(j) };
  },
  solve: ({ joint, t, inputs, fields }) => {
    const r = solve(new Joint(joint), t, inputs);
    return pick(r, fields);
  },
  // Response.replace
  replace: ({ joint, t, inputs, changes, fields }) => {
    const c = { ...changes };
    if (c.joint !== undefined) c.joint = new Joint(c.joint);
    return pick(solve(new Joint(joint), t, inputs).replace(c), fields);
  },
  // a `joint` that is not a Joint (the refusal)
  solveRaw: ({ joint, t }) => pick(solve(joint, t), ["twist"]),
  // the fields on linspace(0, stop, n) by the evenly spaced basis (the lab's grids)
  solveOnLinspace: ({ joint, inputs, stop, n, fields }) => {
    const r = solve(new Joint(joint), 0.0, inputs);
    const scratch = { t: new Float64Array(n), rate: new Float64Array(n),
      rows: [new Float64Array(n), new Float64Array(n), new Float64Array(n)] };
    // the allocation-free twin of the twist rate must give the same numbers
    return { ...pick(r.onLinspace(stop, n), fields),
      twist_rate_into: Float64Array.from(r.twistRateOnLinspace(stop, scratch)) };
  },
  // the same experiment at several scalar times (Response.at)
  solveAt: ({ joint, t, times, inputs, fields }) => {
    const r = solve(new Joint(joint), t, inputs);
    return times.map((ti) => pick(r.at(ti), fields));
  },
  readouts: ({ joint, t, inputs }) => {
    const j = new Joint(joint);
    const r = solve(j, t, inputs);
    const values = readouts(r);
    return { values, status: status(r), table: formatReadouts(values, t), rows: labReadoutRows(values),
      report: labReport(values, t, j), regime_text: regimeText(j) };
  },
  lab: ({ values, series }) => {
    const f = labFrame(values);
    const out = { values: f.values, shown: shown(f.values), report: f.report, regime_text: f.regimeText, status: f.status,
      description: f.description, readout_html: f.readoutHtml, status_html: f.statusHtml };
    if (series) out.series = f.series;
    return out;
  },
  // the readouts of one experiment as the lab shows them (fmt, six decimals)
  fmtReadouts: ({ joint, t, inputs }) => {
    return shown(readouts(solve(new Joint(joint), t, inputs)));
  },
  labSettings: ({ values }) => labSettings(values),
  preset: ({ name }) => preset(name),
  presets: () => Object.values(PRESETS),
  presetReadouts: ({ name }) => shown(readouts(solvePreset(preset(name)))),
  glRule: () => ({ nodes: Float64Array.from(GL_NODES), weights: Float64Array.from(GL_WEIGHTS) }),
};

function run(item) {
  try {
    const op = OPS[item.op];
    if (op === undefined) throw new Error(`runner: unknown op ${item.op}`);
    return { ok: op(item) };
  } catch (err) {
    return { error: { name: err.name, message: err.message, pyType: err.pyType ?? null } };
  }
}

const chunks = [];
for await (const chunk of process.stdin) chunks.push(chunk);
const batch = JSON.parse(Buffer.concat(chunks).toString("utf8"), decode);
const started = performance.now();
const results = batch.cases.map(run);
const elapsed = performance.now() - started;
process.stdout.write(JSON.stringify({ results, elapsed_ms: elapsed }, encode));
