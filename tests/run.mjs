// Runs the test files of one folder with node:test and its spec reporter, as `cargo xtask test` does:
//
//   node tests/run.mjs tests/e2e/ [FILE.test.mjs ...]
//
// Two files at a time (`PUMA_LAB_TEST_FILES_AT_ONCE=1` runs them one by one, to tell a flaky test from a
// busy machine): the machine this is sized for has two cores, a browser test spends most of its time
// waiting for the page's real-time simulation and timers, and each JS API file is one core's work. The
// slowest files start first (`node --test` sorts its files by name, which could leave the longest for
// last with one core idle); each file still runs in its own process, its tests one after another.
// Named files run alone, in the order given. Exits non-zero when a test fails or a file cannot run.
import fs from 'node:fs';
import path from 'node:path';
import { run } from 'node:test';
import { spec } from 'node:test/reporters';

/** The files of each folder that take longest, slowest first (measured 2026-12-17, the last line of a run); the rest take less. */
const SLOWEST = {
  'tests/api': ['grading-marks', 'student-code', 'grade-cli', 'grading'],
  'tests/e2e': ['panel', 'view', 'student-code', 'honest', 'grading', 'guided', 'stopped', 'review', 'keyboard', 'gizmo', 'layout'],
};

const [folderArg, ...named] = process.argv.slice(2);
if (!folderArg) {
  console.error('usage: node tests/run.mjs FOLDER [FILE.test.mjs ...]');
  process.exit(2);
}
const root = path.resolve(path.dirname(new URL(import.meta.url).pathname), '..');
const folder = path.resolve(folderArg);
const key = path.relative(root, folder).split(path.sep).join('/');
const slowest = SLOWEST[key] ?? [];
const rank = (name) => {
  const at = slowest.indexOf(name.replace(/\.test\.mjs$/, ''));
  return at < 0 ? slowest.length : at;
};
const files = named.length
  ? named.map((f) => path.resolve(folder, path.basename(f)))
  : fs.readdirSync(folder).filter((f) => f.endsWith('.test.mjs')).sort()
    .sort((a, b) => rank(a) - rank(b)).map((f) => path.join(folder, f));
const atOnce = Number(process.env.PUMA_LAB_TEST_FILES_AT_ONCE) || 2;

const stream = run({ files, concurrency: atOnce });
stream.on('test:fail', () => { process.exitCode = 1; });
// Each file's time (its top-level tests' durations, summed), printed last: what SLOWEST is kept by.
const fileMs = new Map();
for (const event of ['test:pass', 'test:fail']) {
  stream.on(event, (data) => {
    if (data.nesting !== 0 || !data.file) return;
    fileMs.set(data.file, (fileMs.get(data.file) ?? 0) + (data.details?.duration_ms ?? 0));
  });
}
process.on('exit', () => {
  const slowest = [...fileMs].sort((a, b) => b[1] - a[1]).slice(0, 12);
  if (slowest.length > 1) {
    console.log(`files by time: ${slowest.map(([f, ms]) => `${path.basename(f).replace(/\.test\.mjs$/, '')} ${(ms / 1000).toFixed(1)} s`).join(', ')}`);
  }
});
stream.compose(spec).pipe(process.stdout);
