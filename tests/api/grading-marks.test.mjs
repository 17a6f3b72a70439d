// The reference students' marks from gradeAssignment (apart from grading.test.mjs, which they would
// double: the two files run side by side).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import lab from './load.mjs';

const { Lab, gradeAssignment } = lab;
const here = path.dirname(fileURLToPath(import.meta.url));
const reference = (name) => path.join(here, 'students', name);

// The reference students of tests/api/students/ (branch student-api), graded on the default suite: the
// total, and exactly which of the 12 presets pass. A correct student switches at the flags as the handout
// does, and that exceeds the torque limits at the switches (README's "handout switching" column), so the
// reference passes only where it stays within them; blended, it passes everything but head-lock-inward,
// where its heuristic escape keeps the arm moving against the unreachable goal.
const MARKS = [
  ['reference.mjs', 12, ['elbow-lock-beyond-reach']],
  ['do-nothing.mjs', 1, []],
  ['selection-only.mjs', 8, ['elbow-lock-beyond-reach', 'head-lock-inward']],
  ['reference-blended.mjs', 25, Lab.presets().map((p) => p.name)
    .filter((n) => n !== 'far-from-singular' && n !== 'head-lock-inward')],
];
for (const [file, total, presetsPassed] of MARKS) {
  const exists = fs.existsSync(reference(file));
  test(`the reference student ${file} gets ${total} of 26`, {
    skip: !exists && `tests/api/students/${file} is not here (branch student-api)`,
  }, async () => {
    const module = await import(pathToFileURL(reference(file)).href);
    const code = Object.fromEntries(['getNonsingularSelection', 'getEscapeTorque', 'opDynamics']
      .filter((k) => k in module).map((k) => [k, module[k]]));
    const report = gradeAssignment(code);
    const detail = report.scenarios.map((s) => `${s.name}: ${s.passed ? 'pass' : 'FAIL'} ${s.message}`).join('\n');
    console.log(`${file}: ${report.passed} of ${report.total}`);
    assert.equal(report.passed, total, detail);
    const passedPresets = report.scenarios.filter((s) => s.passed && !s.name.startsWith('random-')).map((s) => s.name);
    assert.deepEqual(passedPresets, presetsPassed, detail);
    for (const s of report.scenarios.filter((x) => !x.passed)) {
      assert.match(s.message, /basic test|goal not held|still moving|rests|stopped/, `${s.name}: ${s.message}`);
    }
  });
}
