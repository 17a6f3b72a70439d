// Median time per servo tick of the wasm build in Node, for `cargo xtask bench`: many repetitions of
// 1000 ticks per mode, the median per tick, printed as JSON on the last line. The `-student` cases run
// the same gotos with the JavaScript reference student (tests/api/students/reference.mjs) as the lab's
// controller through `setStudentCode`, against the Rust solution of the plain cases.
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
const pkg = process.env.PUMA_LAB_PKG || path.join(root, 'web/pkg');
const lab = await import(path.join(pkg, 'puma_lab.js'));
const reference = await import(path.join(root, 'tests/api/students/reference.mjs'));
lab.initSync({ module: fs.readFileSync(path.join(pkg, 'puma_lab_bg.wasm')) });

const START = [0.3, -0.8, 0.9, 0.5, -0.7, 0.2];
const TICKS = 1000;
const REPS = Number(process.env.BENCH_REPS || 300);

/** A lab moving toward its goal; 'goto-singular' is goto from the ready pose (all three locks). */
function start(l, mode) {
  if (mode === 'goto-singular') {
    l.loadPreset('ready-all-three');
    return;
  }
  l.reset(START);
  l.setMode(mode);
  l.setJointGoal([0.65, -0.45, 0.85, 0.15, -1.05, 0.55]);
  l.setGoal({ position: [0.45, 0.05, 0.55] });
}

function bench(mode, code = null, reps = REPS) {
  const l = new lab.Lab();
  l.setStudentCode(code);
  const samples = [];
  for (let r = 0; r < reps + 30; r++) {
    if (r % 2 === 0) start(l, mode); // keep it moving toward the goal (2000 ticks), not resting
    const t = process.hrtime.bigint();
    l.step(TICKS);
    const ns = Number(process.hrtime.bigint() - t) / TICKS;
    if (r >= 30) samples.push(ns); // the first repetitions warm up the JIT tiers
  }
  samples.sort((a, b) => a - b);
  l.free();
  return { median: samples[samples.length >> 1], p10: samples[Math.floor(samples.length * 0.1)], p90: samples[Math.floor(samples.length * 0.9)] };
}

const out = {};
const cases = [['float'], ['jgoto'], ['goto'], ['goto-singular'], ['goto', reference], ['goto-singular', reference]];
for (const [mode, code] of cases) {
  const name = code ? `${mode}-student` : mode;
  out[name] = bench(mode, code ?? null, code ? Math.min(REPS, 100) : REPS);
  console.log(`wasm (Node ${process.version}) ${name.padEnd(21)} median ${out[name].median.toFixed(0)} ns/tick (p10 ${out[name].p10.toFixed(0)}, p90 ${out[name].p90.toFixed(0)})`);
}
console.log(JSON.stringify(out));
