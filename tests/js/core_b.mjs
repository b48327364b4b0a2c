// Test runner for the core twins of lessons 06, 08 and 10 (numeric.js, frequency.js,
// piecewise.js, shaping.js, libm.js): reads {"cases": [...]} on stdin and writes
// {"results": [{"ok": value} | {"error": {"name", "message", "pyType"}}], "elapsed_ms"}.
// The codec: codec.mjs.

import { readFileSync } from "node:fs";
import { Joint } from "../../flexjoint/core/model.js";
import { simulate } from "../../flexjoint/core/numeric.js";
import { frequencyResponse, loadPerMotor } from "../../flexjoint/core/frequency.js";
import { segmentTable, solvePiecewise } from "../../flexjoint/core/piecewise.js";
import { residualVibration, settlingTime, shapedStep, shaper, shaperSensitivity, toleranceBand } from "../../flexjoint/core/shaping.js";
import { exp, fma, pow10, pyHypot } from "../../flexjoint/core/libm.js";
import { geomspace, spacing, unique } from "../../flexjoint/core/numpy.js";
import { orderBound } from "../../flexjoint/core/readouts.js";
import { pdLoop } from "../../flexjoint/core/control.js";
import { criticalBandwidth, heldLoad } from "../../flexjoint/core/stability.js";
import { roots } from "../../flexjoint/core/polynomial.js";
import { expm } from "../../flexjoint/core/expm.js";
import { decode, encode } from "./codec.mjs";

const joint = (p) => (p && typeof p === "object" && "k" in p ? new Joint(p) : p);
const f64 = (x) => (typeof x === "number" ? x : Float64Array.from(x));

const OPS = {
  simulate: ({ joint: j, duration, options }) => {
    const tr = simulate(joint(j), duration, options);
    return { t: tr.t, state: tr.state, twist: tr.twist, final: tr.final, transmitted_torque: tr.transmitted_torque,
      stored_energy: tr.stored_energy };
  },
  frequency: ({ joint: j, omega }) => {
    const fr = frequencyResponse(joint(j), omega);
    const out = { omega: fr.omega };
    for (const o of ["theta", "q", "twist"]) {
      out[o] = fr[o];
      out[`${o}_mag`] = fr.magnitude(o);
      out[`${o}_db`] = fr.magnitude_db(o);
      out[`${o}_angle`] = fr.phase(o);
      out[`${o}_phase`] = fr.phase(o, { unwrapped: true });
      out[`${o}_deg`] = fr.phase_deg(o);
    }
    return out;
  },
  frequencyOutput: ({ joint: j, omega, output }) => frequencyResponse(joint(j), omega).magnitude(output),
  loadPerMotor: ({ joint: j, omega }) => loadPerMotor(joint(j), omega),
  segmentTable: ({ segments }) => segmentTable(segments),
  piecewise: ({ joint: j, t, segments, initial, fields }) => {
    const r = solvePiecewise(joint(j), f64(t), segments, initial);
    const out = {};
    for (const f of fields) out[f] = f === "segment" ? Float64Array.from(r.segment) : r[f];
    return out;
  },
  shaper: ({ joint: j, kind }) => {
    const s = shaper(joint(j), kind);
    return { times: s.times, amplitudes: s.amplitudes, delay: s.delay, damped_frequency: s.damped_frequency,
      damping_ratio: s.damping_ratio, step: s.shapeStep(1.0), step2: s.shapeStep(0.7) };
  },
  residual: ({ joint: j, segments, initial }) => residualVibration(joint(j), segments, initial),
  designResidual: ({ k, c, kind }) => {
    const j = new Joint({ k, c });
    return residualVibration(j, shapedStep(j, kind, 1.0));
  },
  sensitivity: ({ joint: j, kind, ratios }) => shaperSensitivity(joint(j), kind, f64(ratios)),
  shapedStep: ({ joint: j, kind, u }) => shapedStep(joint(j), kind, u),
  settling: ({ t, twist, equilibrium, band }) => settlingTime(t, twist, equilibrium, band),
  tolerance: ({ ratios, values, limit }) => toleranceBand(ratios, values, limit),
  libm: ({ fn, x, y, z }) => {
    const f = { exp, pow10 }[fn];
    if (f) return Float64Array.from(x, f);
    if (fn === "hypot") return Float64Array.from(x, (v, i) => pyHypot(v, y[i]));
    if (fn === "fma") return Float64Array.from(x, (v, i) => fma(v, y[i], z[i]));
    throw new Error(`unknown fn ${fn}`);
  },
  geomspace: ({ start, stop, num }) => geomspace(start, stop, num),
  unique: ({ values }) => unique(values),
  spacing: ({ values }) => Array.from(values, spacing),
  orderBound: ({ values }) => Array.from(values, orderBound),
  roots: ({ p }) => roots(p).map((z) => [z.re, z.im]),
  expm: ({ M, m }) => expm(Float64Array.from(M), m),
  pdLoop: ({ joint: j, bandwidth, sensor, zeta, t, r }) => {
    const L = pdLoop(joint(j), bandwidth, sensor, zeta);
    const out = { Kp: L.Kp, Kd: L.Kd, characteristic: L.characteristic, poles: L.poles.map((z) => [z.re, z.im]),
      stable: L.stable, critical_bandwidth: L.critical_bandwidth, load_pole: [L.load_pole.re, L.load_pole.im],
      load_pole_damping: L.load_pole_damping };
    if (t !== undefined) {
      const s = L.step(f64(t), r);
      Object.assign(out, { theta: s.theta, q: s.q, theta_dot: s.theta_dot, q_dot: s.q_dot });
    }
    return out;
  },
  critical: ({ joint: j, sensor, zeta }) => criticalBandwidth(joint(j), sensor, zeta),
  held: ({ joint: j }) => {
    const h = heldLoad(joint(j));
    return [h.antiresonance, h.damping_ratio, h.pole.re, h.pole.im, h.bandwidth];
  },
};

const input = JSON.parse(readFileSync(0, "utf-8"), decode);
const results = [];
const start = performance.now();
for (const c of input.cases) {
  try {
    const op = OPS[c.op];
    if (op === undefined) throw new Error(`core_b: unknown op ${c.op}`);
    results.push({ ok: op(c) });
  } catch (err) {
    results.push({ error: { name: err.name, message: String(err.message), pyType: err.pyType ?? null } });
  }
}
process.stdout.write(JSON.stringify({ results, elapsed_ms: performance.now() - start }, encode));
