// Test runner for model.js's functions besides Joint (the gear reflection and the static hold):
// reads {"cases": [...]} on stdin, where a case is {"op": name, "args": [...]} (a `joint`
// argument given as Joint parameters, or as {"raw": value} for a value that is not a Joint);
// writes {"results": [{"ok": value} | {"error": {...}}], "elapsed_ms"} on stdout.
// The codec: codec.mjs.

import { readFileSync } from "node:fs";
import { Joint, motorTorque, reflectRotorInertia, rotorAngle, staticHold } from "../../flexjoint/core/model.js";
import { decode, encode } from "./codec.mjs";

const joint = (p) => (p !== null && typeof p === "object" && "raw" in p ? p.raw : new Joint(p));

const OPS = {
  reflect_rotor_inertia: ([J_rotor, N]) => reflectRotorInertia(J_rotor, N),
  rotor_angle: ([theta, N]) => rotorAngle(theta, N),
  motor_torque: ([u, N]) => motorTorque(u, N),
  static_hold: ([p, load]) => ({ ...staticHold(joint(p), load) }),
};

const input = JSON.parse(readFileSync(0, "utf-8"), decode);
const results = [];
const start = performance.now();
for (const c of input.cases) {
  try {
    results.push({ ok: OPS[c.op](c.args) });
  } catch (err) {
    results.push({ error: { name: err.name, message: String(err.message), pyType: err.pyType ?? null } });
  }
}
const elapsed_ms = performance.now() - start;
process.stdout.write(JSON.stringify({ results, elapsed_ms }, encode));
