// The same calls give the same trajectory natively and in wasm (to 1e-9 over 5 s): the native side is the
// example `trajectory`, which makes exactly these calls. It is built in the test profile with the whole
// workspace selected, the build `cargo test --workspace` has already made (`cargo run -p puma-core` would
// resolve features differently and compile nalgebra and the core again; the dev profile runs it unoptimised:
// 18 s here against 1 s); floating point gives the same numbers in every profile.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import lab from './load.mjs';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');

function wasmRun(mode) {
  const l = new lab.Lab();
  l.reset([0.3, -0.8, 1.2, 0.5, -0.7, 0.2]);
  l.setMode(mode);
  if (mode === 'jgoto') l.setJointGoal([0.65, -0.45, 0.85, 0.15, -1.05, 0.55]);
  else l.setGoal({ position: [0.45, 0.05, 0.55], orientation: [0.9, 0.1, 0.3, -0.2] });
  const rows = [];
  for (let k = 0; k < 20; k++) {
    l.step(250);
    rows.push(l.state().q);
  }
  return rows;
}

test('native and wasm trajectories agree to 1e-9 over 5 s', { timeout: 600_000 }, () => {
  const built = execFileSync('cargo', ['build', '--quiet', '--profile', 'test', '--workspace', '--example', 'trajectory',
    '--message-format=json'], { cwd: root, encoding: 'utf8', maxBuffer: 1 << 24 });
  const artifact = built.split('\n').filter((l) => l.startsWith('{')).map((l) => JSON.parse(l))
    .find((m) => m.reason === 'compiler-artifact' && m.target?.name === 'trajectory' && m.executable);
  assert.ok(artifact, 'cargo named the trajectory example\'s executable');
  const out = execFileSync(artifact.executable, [], { cwd: root, encoding: 'utf8', maxBuffer: 1 << 24 });
  const native = JSON.parse(out);
  for (const mode of ['goto', 'track', 'jgoto']) {
    const wasm = wasmRun(mode);
    let worst = 0;
    wasm.forEach((q, k) => q.forEach((x, i) => { worst = Math.max(worst, Math.abs(x - native[mode][k][i])); }));
    assert.ok(worst <= 1e-9, `${mode}: native and wasm differ by ${worst} rad over 5 s`);
    console.log(`${mode}: largest native/wasm difference over 5 s ${worst.toExponential(2)} rad`);
  }
});
