// Median time per servo tick of the wasm build in Node, for `cargo xtask bench`: many repetitions of
// 1000 ticks per mode, the median per tick, printed as JSON on the last line. Each plain case is also run
// as `NAME-reference`, on the general algorithms the closed forms replaced (RNEA, CRBA, nalgebra's 6×6
// factorisations), through the benchmark-only `__benchReferenceAlgorithms` (not part of spec/js-api.md),
// alternating repetition by repetition with the closed forms so that both see the same machine load.
// The `-student` cases run the same gotos with the JavaScript reference student
// (tests/api/students/reference.mjs) as the lab's controller through `setStudentCode`, against the Rust
// solution of the plain cases.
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
const WARM_UP = 30; // the first repetitions warm up the JIT tiers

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

function summary(samples) {
  samples.sort((a, b) => a - b);
  return { median: samples[samples.length >> 1], p10: samples[Math.floor(samples.length * 0.1)], p90: samples[Math.floor(samples.length * 0.9)] };
}

/** Times `mode` on each lab of `labs` in turn, repetition by repetition; one summary per lab. */
function bench(mode, labs, reps = REPS) {
  const samples = labs.map(() => []);
  for (let r = 0; r < reps + WARM_UP; r++) {
    labs.forEach((l, k) => {
      if (r % 2 === 0) start(l, mode); // keep it moving toward the goal (2000 ticks), not resting
      const t = process.hrtime.bigint();
      l.step(TICKS);
      const ns = Number(process.hrtime.bigint() - t) / TICKS;
      if (r >= WARM_UP) samples[k].push(ns);
    });
  }
  labs.forEach((l) => l.free());
  return samples.map(summary);
}

function print(name, s) {
  console.log(`wasm (Node ${process.version}) ${name.padEnd(23)} median ${s.median.toFixed(0)} ns/tick (p10 ${s.p10.toFixed(0)}, p90 ${s.p90.toFixed(0)})`);
}

// Only the benchmark's own module (`cargo xtask bench` builds it with the `reference` feature) has the
// reference algorithms; on a shipped module (PUMA_LAB_PKG=web/pkg) the closed forms are timed alone.
const hasReference = typeof lab.Lab.prototype.__benchReferenceAlgorithms === 'function';
if (!hasReference) console.log(`${pkg} has no reference algorithms: timing the closed forms alone`);
const out = {};
for (const mode of ['float', 'jgoto', 'goto', 'goto-singular']) {
  const closed = new lab.Lab();
  if (!hasReference) {
    [out[mode]] = bench(mode, [closed]);
    print(mode, out[mode]);
    continue;
  }
  const old = new lab.Lab();
  old.__benchReferenceAlgorithms(true);
  [out[mode], out[`${mode}-reference`]] = bench(mode, [closed, old]);
  print(mode, out[mode]);
  print(`${mode}-reference`, out[`${mode}-reference`]);
}
for (const mode of ['goto', 'goto-singular']) {
  const l = new lab.Lab();
  l.setStudentCode(reference);
  const name = `${mode}-student`;
  [out[name]] = bench(mode, [l], Math.min(REPS, 100));
  print(name, out[name]);
}
console.log(JSON.stringify(out));
