// `cargo xtask grade` (xtask/grade.mjs), the instructor's grader, from Node: the lab's own solution passes
// everything with Gradescope's fields; a student that throws, loops for ever or cannot be imported gets a
// failing report saying so, and grading goes on.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const grader = path.resolve(here, '../../xtask/grade.mjs');
const fixture = (name) => path.join(here, 'grading-students', name);

/** Runs the instructor's grader; returns its stdout and the parsed results.json. */
function runGrader(args) {
  const json = path.join(fs.mkdtempSync(path.join(os.tmpdir(), 'puma-grade-')), 'results.json');
  const stdout = execFileSync('node', [grader, ...args, '--json', json], { encoding: 'utf8', timeout: 120_000 });
  return { stdout, results: JSON.parse(fs.readFileSync(json, 'utf8')) };
}

test('cargo xtask grade: the lab\'s own solution passes everything, with Gradescope\'s fields', () => {
  const started = performance.now();
  const { stdout, results } = runGrader(['--own-solution']);
  console.log(`xtask grade --own-solution: ${((performance.now() - started) / 1000).toFixed(2)} s`);
  assert.match(stdout, /26 of 26 passed/);
  assert.equal(results.score, 26);
  assert.equal(results.max_score, 26);
  assert.equal(typeof results.output, 'string');
  assert.equal(results.tests.length, 26);
  for (const t of results.tests) {
    assert.deepEqual(Object.keys(t).sort(), ['max_score', 'name', 'output', 'score', 'status']);
    assert.equal(t.score, 1);
    assert.equal(t.max_score, 1);
    assert.equal(t.status, 'passed');
    assert.match(t.output, /Passed: /);
  }
});

test('cargo xtask grade: modules that throw or hang at import, or export nothing, fail every test', () => {
  const cases = [
    ['throws-at-import.mjs', /could not be loaded: Error: broken at import \(line 5\)/],
    ['hangs-at-import.mjs', /importing the module did not finish within 2 s/],
    ['exports-nothing.mjs', /exports none of getNonsingularSelection, getEscapeTorque, opDynamics/],
  ];
  for (const [file, why] of cases) {
    const { results } = runGrader([fixture(file), '--random', '0', '--timeout', '2']);
    assert.equal(results.score, 0, file);
    assert.equal(results.tests.length, 12, file);
    for (const t of results.tests) {
      assert.equal(t.status, 'failed');
      assert.match(t.output, why, `${file}: ${t.output}`);
    }
  }
});

test('cargo xtask grade: an endless loop times out per scenario, a throw is reported, grading goes on', () => {
  const loop = runGrader([fixture('endless-loop.mjs'), '--random', '0', '--timeout', '0.5']);
  const timedOut = loop.results.tests.filter((t) => /timed out: the scenario did not finish within 0.5 s/.test(t.output));
  // getEscapeTorque runs once a lock is set, which every scenario of the suite reaches; each one is cut
  // off after 0.5 s and the next still runs (in a fresh worker, loaded while the last one looped).
  assert.equal(timedOut.length, 12, loop.stdout);
  assert.equal(loop.results.score, 0);
  const throwing = runGrader([fixture('throws.mjs'), '--random', '0']);
  assert.equal(throwing.results.score, 0);
  for (const t of throwing.results.tests) {
    assert.match(t.output, /the run stopped: .*getNonsingularSelection at tick \d+ threw Error: no S yet/, t.output);
  }
  const plain = runGrader([fixture('plain-law.mjs'), '--random', '0']);
  assert.ok(plain.results.score < 12, `the plain law scored ${plain.results.score}`);
});
