// gradeAssignment from Node: the lab's own solution passes the whole suite in under 10 s, student code is
// graded on fresh labs (the caller's lab is untouched), bad options throw errors naming the field, and a
// student that throws or is too slow gets a failing report saying so (`cargo xtask grade`: grade-cli; the
// reference students' marks: grading-marks).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import lab from './load.mjs';

const { Lab, gradeAssignment, gradingCriteria, gradingScenarioNames } = lab;

test('the lab\'s own solution passes the whole default suite in under 10 s', () => {
  const started = performance.now();
  const report = gradeAssignment(null);
  const seconds = (performance.now() - started) / 1000;
  console.log(`gradeAssignment(null): ${report.passed} of ${report.total} in ${seconds.toFixed(2)} s`);
  assert.equal(report.total, 12 + 7 * 2);
  const failed = report.scenarios.filter((s) => !s.passed).map((s) => `${s.name}: ${s.message}`);
  assert.deepEqual(failed, []);
  assert.equal(report.passed, report.total);
  assert.equal(report.score, 1);
  assert.ok(seconds < 10, `grading took ${seconds.toFixed(2)} s`);
  for (const s of report.scenarios) {
    for (const key of ['name', 'description', 'passed', 'reached', 'timeToGoal', 'finalPositionError',
      'finalAngleError', 'peakTorqueRatio', 'diverged', 'message', 'q0', 'goal']) {
      assert.ok(key in s, `${s.name} has ${key}`);
    }
    assert.equal(s.timeToGoal === null, !s.reached, `${s.name}: timeToGoal null exactly when not reached`);
    assert.equal(s.beyondReach, !s.reached, `${s.name}: only the goals beyond reach are not reached`);
  }
  const headLock = report.scenarios.find((s) => s.name === 'head-lock');
  assert.equal(headLock.timeToGoal.toFixed(2), '1.19', 'as in README\'s scenario table');
});

test('grading never touches another lab, and the same seed gives the same report', () => {
  const mine = new Lab();
  mine.loadPreset('wrist-lock');
  mine.step(10);
  const before = mine.state();
  const a = gradeAssignment(null, { seed: 5, random: 1, scenarios: ['random-wrist-1', 'head-lock'] });
  const b = gradeAssignment(null, { seed: 5, random: 1, scenarios: ['head-lock', 'random-wrist-1'] });
  assert.deepEqual(mine.state(), before);
  assert.deepEqual(a, b);
  assert.deepEqual(a.scenarios.map((s) => s.name), ['head-lock', 'random-wrist-1'], 'in the suite\'s order');
  assert.notDeepEqual(gradeAssignment(null, { seed: 6, random: 1, scenarios: ['random-wrist-1'] }).scenarios[0].q0,
    a.scenarios[1].q0);
  assert.equal(gradingScenarioNames({ random: 3 }).length, 12 + 21);
});

test('bad options and bad code throw errors naming the field and change nothing', () => {
  const cases = [
    [{ seed: -1 }, /gradeAssignment: options\.seed = -1 .*0/],
    [{ seed: 1.5 }, /options\.seed = 1\.5 is not a whole number/],
    [{ random: 21 }, /options\.random = 21 .*20/],
    [{ random: NaN }, /options\.random.*NaN/],
    [{ scenarios: 'head-lock' }, /options\.scenarios/],
    [{ scenarios: ['nope'] }, /scenario.*nope.*head-lock/],
    [{ scenarios: [3] }, /options\.scenarios has a number at \[0\], not a scenario's name/],
    [{ sed: 1 }, /option.*sed.*seed, random, scenarios, series/],
    [[1], /options must be/],
  ];
  for (const [options, message] of cases) {
    assert.throws(() => gradeAssignment(null, options), message, JSON.stringify(options));
  }
  assert.throws(() => gradeAssignment(42), /gradeAssignment: .*code/);
  assert.throws(() => gradeAssignment({ opDynamics: 1 }), /gradeAssignment: .*opDynamics/);
  const hostile = { get seed() { throw new Error('getter'); } };
  assert.throws(() => gradeAssignment(null, hostile), /options\.seed could not be read/);
  assert.equal(gradeAssignment(null, { scenarios: ['wrist-lock'] }).passed, 1, 'still usable');
});

test('the criteria are one table, the same numbers everywhere', () => {
  const c = gradingCriteria();
  assert.equal(c.seconds, 8);
  assert.equal(c.positionTolerance, 0.005);
  assert.ok(Math.abs(c.angleTolerance - 2 * Math.PI / 180) < 1e-15);
  assert.equal(c.torqueRatioMax, 1);
  assert.ok(c.rows.length >= 5 && c.rows.every((r) => r.criterion && r.value && r.meaning));
});

test('student code: a plain law fails the basic test; one that throws, or is too slow, says so', () => {
  const plain = gradeAssignment({
    opDynamics(gv, fPrime) {
      const { la } = gv;
      return la.add(la.add(la.mul(gv.A, la.solve(gv.J, fPrime)), gv.b), gv.G);
    },
  }, { random: 0 });
  const wrist = plain.scenarios.find((s) => s.name === 'wrist-lock');
  assert.equal(wrist.passed, false);
  assert.ok(wrist.diverged || wrist.peakTorqueRatio > 1, wrist.message);
  assert.ok(plain.passed < plain.total, `${plain.passed} of ${plain.total}`);
  const throwing = gradeAssignment({ getNonsingularSelection() { throw new Error('no S yet'); } },
    { scenarios: ['head-lock'] });
  const s = throwing.scenarios[0];
  assert.equal(s.passed, false);
  assert.equal(s.diverged, true);
  assert.match(s.message, /getNonsingularSelection/);
  assert.match(s.message, /no S yet/);
  // A function too slow to grade (each call over the 50 ms limit) stops its scenario, and the report says so.
  const slow = gradeAssignment({
    getEscapeTorque(gv) {
      const start = performance.now();
      while (performance.now() - start < 60) { /* spin */ }
      return gv.la.zeros(6);
    },
  }, { scenarios: ['wrist-lock'] }).scenarios[0];
  assert.equal(slow.passed, false);
  assert.match(slow.message, /the run stopped: .*getEscapeTorque at tick \d+ took [\d, ]+ ms in 3 calls in a row; the limit is 50 ms/, slow.message);
});
