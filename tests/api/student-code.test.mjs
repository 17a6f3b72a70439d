// Pins the student-code API (`lab.setStudentCode`, spec "Student code"): what is refused at once, what
// `gv` holds, and that bad student code of every kind stops the lab like a divergence, with a message
// naming the function, the tick and the fault, the last good state kept and the module fully usable.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import lab, { pumaModel, assertClose } from './load.mjs';
import { runPreset } from './students/scenario.mjs';
import * as reference from './students/reference.mjs';
import * as referenceBlended from './students/reference-blended.mjs';
import * as nothing from './students/do-nothing.mjs';
import * as selectionOnly from './students/selection-only.mjs';

const { Lab } = lab;

/** n′ = 6 − the number of lock flags set in `gv`. */
const nPrime = (gv) => 6 - Object.values(gv.singularities).filter(Boolean).length;

/** A selection that is fine: the first n′ rows of the identity. */
const firstRows = (gv) => gv.la.eye(6).slice(0, nPrime(gv));

test('setStudentCode refuses what is not code, at once, and changes nothing', () => {
  const l = new Lab();
  l.setStudentCode({ getNonsingularSelection: firstRows });
  const cases = [
    [5, /setStudentCode: code must be null or an object .* got a number/],
    ['x', /got a string/],
    [[], /got an array/],
    [() => 0, /got a function/],
    [{ opDynamics: 3 }, /setStudentCode: opDynamics must be a function \(or left out\), got a number/],
    [{ getEscapeTorque: null }, /getEscapeTorque must be a function .* got null/],
    [{ getNonsingularSelection: 'return 1' }, /getNonsingularSelection must be a function .* got a string/],
    [{ get opDynamics() { throw new Error('nope'); } }, /opDynamics could not be read: .*Error: nope/],
    [new Proxy({}, { get() { throw new Error('trap'); } }), /could not be read: .*trap/],
    [{ getEscapetorque() {} }, /member 'getEscapetorque'; the lab calls 'getEscapeTorque'/],
  ];
  cases.forEach(([code, pattern], i) => assert.throws(() => l.setStudentCode(code), pattern, `case ${i}`));
  const s = l.state().studentCode;
  assert.equal(s.active, true, 'the code set before is still active');
  l.loadPreset('elbow-lock-near');
  l.step(3);
  assert.equal(l.state().studentCode.calls.getNonsingularSelection, 3, 'and still runs');
  l.setStudentCode(null);
  assert.deepEqual(l.state().studentCode, {
    active: false,
    calls: { getNonsingularSelection: 0, getEscapeTorque: 0, opDynamics: 0 },
    last: null,
  });
  l.setStudentCode({}); // an object with none of the three: the lab's own solution through the hook
  assert.equal(l.state().studentCode.active, true);
  l.free();
});

test('gv is one frozen snapshot per tick with the fields of the spec, matching pumaModel and state()', () => {
  const l = new Lab();
  l.loadPreset('ready-all-three');
  const seen = [];
  l.setStudentCode({
    getNonsingularSelection(gv) {
      seen.push(['S', gv]);
      return firstRows(gv);
    },
    getEscapeTorque(gv, fPrime) {
      seen.push(['G', gv, fPrime]);
      return [0, 0, 0, 0, 0, 0];
    },
  });
  l.step(5);
  const before = l.state();
  l.step(1);
  const [[, gv], [, gv2, fPrime]] = seen.slice(-2);
  assert.equal(gv, gv2, 'both calls of one tick see the same gv');
  assert.notEqual(seen[0][1], gv, 'each tick has its own gv');
  assert.ok(Object.isFrozen(gv) && Object.isFrozen(gv.J) && Object.isFrozen(gv.J[2]) && Object.isFrozen(gv.frames[3].R[1]));
  assert.throws(() => { 'use strict'; gv.q[0] = 1; }, TypeError);
  assert.equal(fPrime.length, 6);
  const model = pumaModel(before.q, before.dq);
  assert.equal(gv.t, before.time);
  assert.equal(gv.tick, 5);
  assert.equal(gv.dt, 0.001);
  assertClose(assert, gv.q, before.q, 0, 'q');
  assertClose(assert, gv.dq, before.dq, 0, 'dq');
  assertClose(assert, gv.x, model.wristPosition, 1e-12, 'x');
  assertClose(assert, gv.R.flat(), model.rotation, 1e-12, 'R');
  assertClose(assert, gv.J.flat(), model.jacobian, 1e-12, 'J');
  const rotors = model.rotorInertia;
  const aWithRotors = model.massMatrix.map((x, k) => x + (k % 7 === 0 ? rotors[k / 7] : 0));
  assertClose(assert, gv.A.flat(), aWithRotors, 1e-12, 'A (with rotors)');
  assertClose(assert, gv.G, model.gravity, 1e-9, 'G');
  assertClose(assert, gv.b, model.coriolis, 1e-9, 'b');
  assert.equal(gv.frames.length, 7);
  assertClose(assert, gv.frames[0].R.flat(), [1, 0, 0, 0, 1, 0, 0, 0, 1], 0, 'frames[0].R');
  assertClose(assert, gv.frames[4].p, model.wristPosition, 1e-12, 'frames[4].p (the wrist centre)');
  assertClose(assert, gv.frames[6].R.flat(), model.rotation, 1e-12, 'frames[6].R = R06');
  assert.deepEqual(gv.singularities, before.singularities);
  assertClose(assert, Object.values(gv.singularityFunctions), Object.values(model.singularityFunctions), 1e-12, 'functions');
  assertClose(assert, gv.goal.position, before.goal.position, 1e-15, 'goal.position');
  const settings = l.settings();
  assert.deepEqual(gv.kp, Array(6).fill(settings.kpOp[0] ?? settings.kpOp));
  assert.deepEqual(gv.torqueLimits, settings.torqueLimits);
  assert.equal(gv.vMax, settings.vMax);
  assert.equal(gv.wMax, settings.wMax);
  assert.equal(gv.jointLimits.lower.length, 6);
  assert.ok(gv.jointLimits.lower.every((lo, i) => lo < gv.jointLimits.upper[i]));
  assert.deepEqual(Object.keys(gv.singularityBound), ['head', 'elbow', 'wrist']);
  assert.equal(typeof gv.la.inv, 'function');
  assert.equal(gv.dJdq.length, 6);
  l.free();
});

test('gv.la: the helpers compute what they document and name themselves when sizes do not fit', () => {
  const l = new Lab();
  let la;
  l.setStudentCode({ opDynamics(gv) { la = gv.la; return gv.G; } });
  l.setMode('hold');
  l.step(1);
  const m = [[4, 1, 0], [1, 3, 1], [0, 1, 2]];
  const inv = la.inv(m);
  assertClose(assert, la.mul(m, inv).flat(), la.eye(3).flat(), 1e-14, 'm · inv(m)');
  assertClose(assert, la.mul(m, la.solve(m, [1, 2, 3])), [1, 2, 3], 1e-14, 'm · solve(m, b)');
  assert.deepEqual(la.transpose([[1, 2, 3], [4, 5, 6]]), [[1, 4], [2, 5], [3, 6]]);
  assert.deepEqual(la.mul([1, 2], [[1, 2], [3, 4]]), [7, 10]);
  assert.deepEqual(la.mul([[1, 2], [3, 4]], 2), [[2, 4], [6, 8]]);
  assert.deepEqual(la.add([1, 2], [3, 4]), [4, 6]);
  assert.deepEqual(la.sub([[1]], [[3]]), [[-2]]);
  assert.deepEqual(la.scale([1, -2], 3), [3, -6]);
  assert.equal(la.dot([1, 2, 3], [4, 5, 6]), 32);
  assert.deepEqual(la.cross([1, 0, 0], [0, 1, 0]), [0, 0, 1]);
  assert.equal(la.norm([3, 4]), 5);
  assert.deepEqual(la.zeros(2, 3), [[0, 0, 0], [0, 0, 0]]);
  assert.deepEqual(la.zeros(2), [0, 0]);
  assert.throws(() => la.mul([[1, 2]], [1, 2, 3]), /la\.mul: 1×2 times 3 \(vector\)/);
  assert.throws(() => la.inv([[1, 2], [2, 4]]), /la\.inv: the 2×2 matrix is singular/);
  assert.throws(() => la.cross([1, 2], [3, 4]), /la\.cross: expected two 3-vectors/);
  assert.throws(() => la.add([1, 2], [1]), /la\.add: sizes/);
  l.free();
});

/** Student code whose function `name` behaves from tick `from` on as `bad` does (fine before). */
function badFrom(name, from, bad) {
  const good = {
    getNonsingularSelection: firstRows,
    getEscapeTorque: () => [0, 0, 0, 0, 0, 0],
    opDynamics: (gv) => gv.G,
  };
  return { [name]: (gv, fPrime) => (gv.tick >= from ? bad(gv, fPrime) : good[name](gv, fPrime)) };
}

const returning = (value) => () => value;
const slow = (gv) => {
  const end = performance.now() + 80;
  while (performance.now() < end);
  return firstRows(gv);
};

// [function, what it does, the fault's words in the message]
const BAD = [
  ['getNonsingularSelection', () => { throw new Error('my bug'); }, /threw Error: my bug \(line \d+\)/],
  ['getNonsingularSelection', returning(Array.from({ length: 5 }, () => [1, 0, 0, 0, 0])), /returned 5 rows of 5 numbers; expected 5 rows of 6 numbers/],
  ['getNonsingularSelection', (gv) => [...gv.la.eye(6), [0, 0, 0, 0, 0, 1]], /returned 7 rows; expected at most 6 rows of 6 numbers \(n′ = 5 now\)/],
  ['getNonsingularSelection', (gv) => firstRows(gv).flat(), /returned an array of 30 that is not an array of rows; expected an array of rows of 6 numbers \(the handout's S has n′ = 5 rows now\)/],
  ['getNonsingularSelection', returning(new Array(1e6).fill(0)), /returned an array of 1000000 that is not an array of rows/],
  ['getNonsingularSelection', returning([[1, 0, 0, 0, 0, 0], [0, 1, 0, 0, 0]]), /returned 2 rows of 6, 5 numbers; expected 2 rows of 6 numbers/],
  ['getNonsingularSelection', (gv) => { const s = firstRows(gv); s[2][3] = NaN; return s; }, /returned NaN at row 2, column 3; expected finite numbers/],
  ['getEscapeTorque', returning([0, 0, 0, 0, Infinity, 0]), /returned Infinity at \[4\]; expected finite numbers/],
  ['getEscapeTorque', returning(7), /returned a number; expected an array of 6 numbers/],
  ['getEscapeTorque', returning(undefined), /returned undefined; expected an array of 6 numbers/],
  ['getEscapeTorque', returning([1, 2, 3]), /returned an array of 3 values; expected 6 numbers/],
  ['getEscapeTorque', returning([0, 0, '1', 0, 0, 0]), /returned a string at \[2\]; expected 6 numbers/],
  ['getEscapeTorque', async () => [0, 0, 0, 0, 0, 0], /returned a Promise \(the functions must not be async\)/],
  ['getEscapeTorque', () => { throw 'plain string'; }, /threw 'plain string'/],
  ['opDynamics', returning(new Proxy([0, 0, 0, 0, 0, 0], { get(t, k) { if (k === '3') throw new Error('getter'); return t[k]; } })), /returned a value whose reading threw Error: getter/],
  ['opDynamics', returning(Object.defineProperty([0, 0, 0, 0, 0, 0], 1, { get() { throw new RangeError('lazy'); } })), /reading threw RangeError: lazy/],
  ['opDynamics', returning({ length: 6 }), /returned an object; expected an array of 6 numbers/],
  ['opDynamics', (gv) => gv.la.mul(gv.J, [1, 2]), /threw Error: la\.mul: 6×6 times 2 \(vector\): sizes do not fit \(line \d+\)/],
];

test('bad student code of every kind stops the lab with the function, tick and fault, keeping the last good state', () => {
  const l = new Lab();
  for (const [name, bad, fault] of BAD) {
    l.setStudentCode(null);
    l.loadPreset('head-lock'); // one lock set (n′ = 5): every function is called
    l.setStudentCode(badFrom(name, 20, bad));
    assert.equal(l.step(20), 20);
    const good = l.state();
    assert.equal(l.step(100), 0, `${name}: the failing tick does not count`);
    const s = l.state();
    const what = `${name} ${bad}: ${s.message}`;
    assert.equal(s.diverged, true, what);
    assert.ok(s.message.startsWith(`stopped at t = 0.020 s: ${name} at tick 20 `), what);
    assert.match(s.message, fault, what);
    assert.ok(s.message.length < 300, what);
    assert.deepEqual([s.q, s.dq, s.time], [good.q, good.dq, good.time], `${what}: the last good state is kept`);
    assert.ok(s.q.every(Number.isFinite));
    // reset keeps the code (it fails again at tick 20); null goes back to the lab's own solution.
    l.loadPreset('head-lock');
    assert.equal(l.state().diverged, false);
    assert.equal(l.step(100), 20, `${what}: reset keeps the code`);
    l.setStudentCode(null);
    l.loadPreset('head-lock');
    assert.equal(l.step(200), 200, `${what}: the lab's own solution runs again`);
    assert.equal(l.state().diverged, false);
  }
  l.free();
});

test('calls over 50 ms stop the lab when three in a row are slow; one slow call (a GC pause) does not', () => {
  const l = new Lab();
  l.loadPreset('head-lock');
  l.setStudentCode(badFrom('getNonsingularSelection', 20, (gv) => (gv.tick === 20 ? slow(gv) : firstRows(gv))));
  assert.equal(l.step(40), 40, 'one slow call is tolerated');
  l.loadPreset('head-lock');
  l.setStudentCode(badFrom('getNonsingularSelection', 20, slow));
  assert.equal(l.step(20), 20);
  assert.equal(l.step(100), 2, 'ticks 20 and 21 ran (slow), tick 22 stopped');
  const s = l.state();
  assert.equal(s.diverged, true);
  assert.match(s.message, /^stopped at t = 0\.022 s: getNonsingularSelection at tick 22 took \d+, \d+, \d+ ms in 3 calls in a row; the limit is 50 ms per call$/);
  l.setStudentCode(null);
  l.loadPreset('head-lock');
  assert.equal(l.step(100), 100);
  l.free();
});

test('code with none of the three functions runs the lab\'s own solution under the handout\'s switching law, bit for bit', () => {
  for (const preset of ['approach-across-wrist', 'head-elbow', 'approach-past-head']) {
    const student = new Lab();
    student.setStudentCode({});
    student.loadPreset(preset);
    const switching = new Lab({ singularityBlend: false });
    switching.loadPreset(preset);
    for (let k = 0; k < 300; k++) {
      student.step(10);
      switching.step(10);
      const [a, b] = [student.state(), switching.state()];
      assert.deepEqual([a.q, a.dq, a.tauCommanded], [b.q, b.dq, b.tauCommanded], `${preset} at ${a.time} s`);
      // The weights say what the law applies: with student code, 1 while a flag is set, else 0.
      for (const lock of ['head', 'elbow', 'wrist']) {
        assert.equal(a.singularityWeights[lock], a.singularities[lock] ? 1 : 0, `${preset} ${lock} at ${a.time} s`);
      }
    }
    student.free();
    switching.free();
  }
});

test('a student function that calls back into its own lab gets an error, and the lab stays usable', () => {
  const l = new Lab();
  l.loadPreset('wrist-lock');
  l.setStudentCode({ getEscapeTorque() { l.step(1); return [0, 0, 0, 0, 0, 0]; } });
  assert.equal(l.step(5), 0);
  assert.match(l.state().message, /getEscapeTorque at tick 0 threw Error: .*recursive use of an object/);
  l.setStudentCode(null);
  l.loadPreset('wrist-lock');
  assert.equal(l.step(1000), 1000);
  l.free();
});

test('state().studentCode counts the calls since reset and shows the last values next to the lab\'s', () => {
  const l = new Lab();
  l.loadPreset('elbow-lock-near');
  l.setStudentCode({ getNonsingularSelection: firstRows });
  l.step(10);
  const { active, calls, last } = l.state().studentCode;
  assert.equal(active, true);
  assert.deepEqual(calls, { getNonsingularSelection: 10, getEscapeTorque: 0, opDynamics: 0 });
  assert.equal(last.tick, 9);
  assert.equal(last.t, l.state().time - 0.001);
  assert.deepEqual(last.locks, { head: false, elbow: true, wrist: false });
  assert.deepEqual(last.student.S, firstRows({ la: { eye: (n) => Array.from({ length: n }, (_, i) => Array.from({ length: n }, (_, j) => +(i === j))) }, singularities: last.locks }));
  assert.equal(last.student.gamma0, null, 'left out: the lab\'s own escape ran');
  assert.equal(last.student.tau.length, 6);
  assert.equal(last.lab.S.length, 5);
  assert.equal(last.lab.gamma0.length, 6);
  assert.notDeepEqual(last.lab.S, last.student.S);
  assert.deepEqual(l.state().tauCommanded, last.student.tau, 'the student\'s τ is what the lab commanded');
  l.loadPreset('elbow-lock-near');
  assert.deepEqual(l.state().studentCode.calls, { getNonsingularSelection: 0, getEscapeTorque: 0, opDynamics: 0 });
  assert.equal(l.state().studentCode.last, null);
  l.free();
});

// The three reference students (tests/api/students/) on every preset, against the lab's own solution.
// Each run is 8 s of simulation, looked at every LOOK ticks (time to goal to LOOK ms).
const LOOK = 5;
const PRESETS = Lab.presets().map((p) => p.name);
/** The presets that start inside a lock (the rest start far from one, or approach one). */
const SINGULAR = ['head-lock', 'elbow-lock-near', 'elbow-lock-beyond-reach', 'head-lock-inward', 'wrist-lock', 'head-elbow', 'head-wrist', 'elbow-wrist', 'ready-all-three'];
/** Their goals lie beyond reach: no solution reaches them (the README's table: "not reached"). */
const OUT_OF_REACH = ['elbow-lock-beyond-reach', 'head-lock-inward'];
const run = (preset, options) => runPreset(Lab, preset, { every: LOOK, ...options });
const show = (o) => `time ${o.timeToGoal}, error ${(o.positionError * 1000).toFixed(1)} mm ${(o.angleError * 180 / Math.PI).toFixed(1)}°, peak ${o.peak.toFixed(2)}${o.diverged ? `, diverged: ${o.message}` : ''}`;
const rustSwitching = new Map(PRESETS.map((p) => [p, run(p, { settings: { singularityBlend: false } })]));

test('a student S equal to the lab\'s, with the lab\'s escape, reproduces the Rust switching law to the table\'s digits', () => {
  for (const preset of PRESETS) {
    const rust = rustSwitching.get(preset);
    const js = run(preset, { code: { getNonsingularSelection: reference.getNonsingularSelection } });
    const what = `${preset}: JS ${show(js)}; Rust ${show(rust)}`;
    assert.equal(js.diverged, false, what);
    assert.equal(js.timeToGoal === null, rust.timeToGoal === null, what);
    if (rust.timeToGoal !== null) assert.ok(Math.abs(js.timeToGoal - rust.timeToGoal) <= 0.01, what);
    assert.ok(Math.abs(js.positionError - rust.positionError) <= 1e-4, what);
    assert.ok(Math.abs(js.angleError - rust.angleError) <= 0.1 * Math.PI / 180, what);
    assert.ok(Math.abs(js.peak - rust.peak) <= 0.01, what);
  }
});

test('the reference student reaches every goal the Rust solution reaches; the switching law fails the basic test where Rust\'s does', () => {
  for (const preset of PRESETS) {
    const rust = rustSwitching.get(preset);
    const js = run(preset, { code: reference });
    const what = `${preset}: JS reference ${show(js)}; Rust switching ${show(rust)}`;
    assert.equal(js.diverged, false, what);
    if (OUT_OF_REACH.includes(preset)) {
      assert.equal(js.timeToGoal, null, what);
      assert.ok(Math.abs(js.positionError - rust.positionError) < 0.01, `${what}: ends within 1 cm of where Rust ends`);
    } else {
      assert.notEqual(js.timeToGoal, null, what);
      assert.ok(js.timeToGoal < rust.timeToGoal + 3, `${what}: at most 3 s later`);
      assert.ok(js.positionError < 0.005 && js.angleError < 2 * Math.PI / 180, what);
    }
    // The handout's law switches at the flags: where the Rust switching law exceeds the limits, so does this.
    if (rust.peak > 1) assert.ok(js.peak > 1, what);
    if (preset === 'far-from-singular') assert.ok(js.peak <= 1, what);
  }
});

test('the reference student with a blend in its own opDynamics passes the basic test in every preset and reaches every goal Rust reaches', () => {
  for (const preset of PRESETS) {
    const rust = run(preset, {});
    const js = run(preset, { code: referenceBlended });
    const what = `${preset}: JS blended reference ${show(js)}; Rust (blended) ${show(rust)}`;
    assert.equal(js.diverged, false, what);
    assert.ok(js.peak <= 1, `${what}: the basic test`);
    if (OUT_OF_REACH.includes(preset)) {
      assert.equal(js.timeToGoal, null, what);
      assert.ok(Math.abs(js.positionError - rust.positionError) < 0.01, `${what}: ends within 1 cm of where Rust ends`);
    } else {
      assert.notEqual(js.timeToGoal, null, what);
      assert.ok(js.timeToGoal < rust.timeToGoal + 3, `${what}: at most 3 s later`);
      assert.ok(js.positionError < 0.005 && js.angleError < 2 * Math.PI / 180, what);
    }
  }
});

test('the do-nothing student (S = I, Γ0 = 0) fails the basic test in every singular preset', () => {
  for (const preset of SINGULAR) {
    const off = run(preset, { settings: { singularityHandling: false } });
    const js = run(preset, { code: nothing });
    const what = `${preset}: do-nothing ${show(js)}; handling off ${show(off)}`;
    assert.ok(js.diverged || js.peak > 1, what);
    assert.ok(Math.abs(js.peak - off.peak) <= 0.01 * off.peak, `${what}: the plain law's peak`);
  }
});

test('the selection-only student (Γ0 = 0) keeps within the limits but stays in the lock, type I and type II alike', () => {
  const stuck = ['head-lock', 'elbow-lock-near', 'wrist-lock', 'head-elbow', 'head-wrist', 'elbow-wrist', 'ready-all-three'];
  for (const preset of SINGULAR) {
    const js = run(preset, { code: selectionOnly });
    const what = `${preset}: selection-only ${show(js)}`;
    assert.equal(js.diverged, false, what);
    assert.ok(js.peak <= 1, `${what}: passes the basic test`);
    if (stuck.includes(preset)) {
      assert.equal(js.timeToGoal, null, what);
      assert.ok(js.positionError > 0.05 || js.angleError > 10 * Math.PI / 180, `${what}: far from the goal`);
    }
  }
  // Driving through a lock (not starting in one) it gets there: the n′ directions carry it across.
  for (const preset of ['approach-across-wrist', 'approach-past-head']) {
    const js = run(preset, { code: selectionOnly });
    assert.notEqual(js.timeToGoal, null, `${preset}: selection-only ${show(js)}`);
  }
});
