// Test runner for the lessons' browser views: reads {"cases": [...]} on stdin, where a case
// is {"op": "view", "lesson": name, "values": {...}} (a lesson's panelView, plus the
// readouts HTML and the chart specs the browser would build from it) or
// {"op": "spec", "plot": Plot} (live.js's plotSpec of one Plot); writes
// {"results": [{"ok": value} | {"error": {...}}], "elapsed_ms"} on stdout.
// The codec: codec.mjs.

import { readFileSync } from "node:fs";
import { readoutHtml } from "../../flexjoint/view/panel.js";
import { plotSpec } from "../../flexjoint/view/live.js";
import { decode, encode } from "./codec.mjs";

const lessons = {};
async function lesson(name) {
  if (!lessons[name]) lessons[name] = await import(`../../flexjoint/lessons/${name}.js`);
  return lessons[name];
}

async function run(c) {
  if (c.op === "view") {
    const module = await lesson(c.lesson);
    const view = module.panelView(c.values, c.table);
    return { view, readouts_html: readoutHtml(view),
             specs: view.plots.map((p, i) => plotSpec(p, `plot${i}`)) };
  }
  if (c.op === "spec") return plotSpec(c.plot, c.key ?? "plot0");
  throw new Error(`unknown op ${c.op}`);
}

const input = JSON.parse(readFileSync(0, "utf-8"), decode);
const results = [];
const start = performance.now();
for (const c of input.cases) {
  try {
    results.push({ ok: await run(c) });
  } catch (err) {
    results.push({ error: { name: err.name, message: String(err.message), pyType: err.pyType ?? null } });
  }
}
const elapsed_ms = performance.now() - start;
process.stdout.write(JSON.stringify({ results, elapsed_ms }, encode));
