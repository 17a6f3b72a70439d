// Pins that hostile arguments cannot break the module: a getter or Proxy that throws while an argument is
// read becomes that call's own Error (10,000 of them leave the lab and the module fully usable), and every
// message is short and readable whatever the argument (huge names, huge numbers, other typed arrays).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import lab, { pumaModel } from './load.mjs';

const { Lab } = lab;
const START = [0.3, -0.8, 1.2, 0.5, -0.7, 0.2];
const GOAL = [0.45, 0.05, 0.55];

// initSync on an initialised module returns its exports without instantiating again: the shared memory.
const here = path.dirname(fileURLToPath(import.meta.url));
const { memory } = lab.initSync({ module: fs.readFileSync(path.resolve(here, '../../web/pkg/puma_lab_bg.wasm')) });

const boom = () => {
  throw new Error('boom');
};

/** An object whose every property an API call reads has a getter that throws `what()`. */
const throwingGetters = (what) => ({
  get kpJoint() { throw what(); },
  get position() { throw what(); },
  get link() { throw what(); },
});

/** A revoked Proxy of `target`: every operation on it throws a TypeError. */
function revoked(target) {
  const { proxy, revoke } = Proxy.revocable(target, {});
  revoke();
  return proxy;
}

/** Objects whose reading throws, each built fresh: getters, Proxy traps, revoked Proxies, odd throwables. */
const HOSTILE_OBJECTS = [
  () => throwingGetters(() => new Error('boom')),
  () => throwingGetters(() => 42),
  () => throwingGetters(() => 'a'.repeat(10_000)),
  () => throwingGetters(() => new Proxy({}, { get: boom })),
  () => new Proxy({ kpJoint: 1, position: GOAL, link: 3 }, { get: boom }),
  () => new Proxy({}, { getPrototypeOf: boom }),
  () => new Proxy({ kpJoint: 1 }, { ownKeys: boom, get: boom }),
  () => new Proxy({ kpJoint: 1 }, { getOwnPropertyDescriptor: boom, get: boom }),
  () => revoked({}),
];

/** Arrays of `n` zeros whose reading throws. */
const HOSTILE_ARRAYS = [
  (n) => new Proxy(Array(n).fill(0), { get: boom }),
  (n) => new Proxy(Array(n).fill(0), { get: (t, k) => (k === 'length' ? boom() : t[k]) }),
  (n) => Object.defineProperty(Array(n).fill(0), 2, { get: boom }),
  (n) => Object.defineProperty(Array(n).fill(0), 0, { get() { throw 42; } }),
  () => revoked([]),
];

/** Each call of the API that reads an object argument, named as its Error names it. */
const objectCalls = (l) => [
  ['new Lab', (v) => new Lab(v)],
  ['setSettings', (v) => l.setSettings(v)],
  ['setGoal', (v) => l.setGoal(v)],
  ['setPush', (v) => l.setPush(v)],
];

/** Each call of the API that reads an array argument (or an array inside an object), with its length. */
const arrayCalls = (l) => [
  ['new Lab', 6, (v) => new Lab({ kpJoint: v })],
  ['setSettings', 6, (v) => l.setSettings({ kvJoint: v })],
  ['setGoal', 3, (v) => l.setGoal({ position: v })],
  ['setGoal', 4, (v) => l.setGoal({ position: GOAL, orientation: v })],
  ['setJointGoal', 6, (v) => l.setJointGoal(v)],
  ['reset', 6, (v) => l.reset(v)],
  ['setPush', 3, (v) => l.setPush({ link: 3, point: v, target: GOAL })],
  ['pumaModel', 6, (v) => pumaModel(v)],
  ['pumaModel', 6, (v) => pumaModel(START, v)],
];

/** Every (call, hostile value) pair, objects to object calls and arrays to array calls. */
function hostileCalls(l) {
  const pairs = [];
  for (const [name, call] of objectCalls(l)) for (const make of HOSTILE_OBJECTS) pairs.push([name, call, make]);
  for (const [name, n, call] of arrayCalls(l)) {
    for (const make of HOSTILE_ARRAYS) pairs.push([name, call, () => make(n)]);
  }
  return pairs;
}

/** Asserts that `call` throws an Error whose message matches `pattern`. */
function assertThrowsMessage(call, pattern) {
  assert.throws(call, (e) => e instanceof Error && pattern.test(e.message), `expected an Error matching ${pattern}`);
}

/** A goto from START to GOAL on `l`: the arm arrives within 0.1 mm in 5 s. */
function assertGotoArrives(l, what) {
  l.reset(START);
  l.setMode('goto');
  l.setGoal({ position: GOAL });
  l.step(5000);
  const s = l.state();
  const err = Math.hypot(...s.position.map((x, i) => x - GOAL[i]));
  assert.ok(err < 1e-4, `${what}: wrist ${err} m from the goal after 5 s`);
  assert.equal(s.diverged, false, `${what}: diverged`);
}

test('10,000 throwing getters and Proxies each throw their call\'s Error; the lab and the module stay usable', () => {
  const l = new Lab();
  l.reset(START);
  const pairs = hostileCalls(l);
  const before = JSON.stringify([l.state(), l.settings()]);
  for (let n = 0; n < 10_000; n++) {
    const [name, call, make] = pairs[n % pairs.length];
    let thrown;
    try {
      call(make());
    } catch (e) {
      thrown = e;
    }
    assert.ok(thrown instanceof Error, `call ${n} (${name}) threw ${typeof thrown} ${String(thrown).slice(0, 80)}`);
    assert.match(thrown.message, new RegExp(`^${name}: \\S+ could not be read: reading it threw `), `call ${n}`);
    assert.ok(thrown.message.length < 300, `call ${n}: message of ${thrown.message.length} characters`);
  }
  assert.equal(JSON.stringify([l.state(), l.settings()]), before, 'a throwing argument changed the lab');
  assertGotoArrives(l, 'the same lab');
  assertGotoArrives(new Lab(), 'a new lab');
});

test('what a read threw is named in the message', () => {
  const l = new Lab();
  const cases = [
    [() => new Lab({ get kpJoint() { return boom(); } }), /^new Lab: kpJoint could not be read: reading it threw Error: boom$/],
    [() => l.setJointGoal(Object.defineProperty([0, 0, 0, 0, 0, 0], 2, { get: boom })), /^setJointGoal: q\[2\] could not be read: .*Error: boom$/],
    [() => l.reset(new Proxy([0, 0, 0, 0, 0, 0], { get: boom })), /^reset: q could not be read: .*Error: boom$/],
    [() => l.setSettings(new Proxy({}, { ownKeys: boom })), /^setSettings: settings could not be read: .*Error: boom$/],
    [() => l.setGoal(new Proxy({}, { getPrototypeOf: boom })), /^setGoal: goal could not be read: .*Error: boom$/],
    [() => pumaModel(START, { get length() { return 6; } }), /^pumaModel: qd must be an array of numbers, got an object$/],
    [() => l.setSettings({ get kpJoint() { throw 42; } }), /^setSettings: kpJoint could not be read: reading it threw a number$/],
    [() => l.setSettings({ get kpJoint() { throw new TypeError('bad'); } }), /threw TypeError: bad$/],
  ];
  for (const [call, pattern] of cases) {
    assertThrowsMessage(call, pattern);
  }
});

test('a getter that calls back into the same lab is refused and leaves the lab usable', () => {
  const l = new Lab();
  assert.throws(() => l.setSettings({ get kpJoint() { l.step(1); return 300; } }),
    (e) => e instanceof Error && /^setSettings: kpJoint could not be read/.test(e.message));
  assertGotoArrives(l, 'the lab after a re-entrant getter');
});

test('messages stay under 300 characters and huge names do not grow wasm memory', () => {
  const l = new Lab();
  const huge = 'x'.repeat(32 * 1024 * 1024);
  const manyKeys = Object.fromEntries(Array.from({ length: 1_000_000 }, (_, i) => [`k${i}`, 0]));
  const bytes = memory.buffer.byteLength;
  const cases = [
    () => l.setMode(huge),
    () => l.loadPreset(huge),
    () => l.setSettings({ [huge]: 1 }),
    () => l.setSettings(manyKeys),
    () => l.setSettings({ singularityBound: { [huge]: 1 } }),
    () => l.step(huge),
    () => l.setSettings({ get kpJoint() { throw new Error(huge); } }),
    () => l.setSettings({ get kpJoint() { throw huge; } }),
    () => l.setGoal({ position: [-Number.MAX_VALUE, 0, 0] }),
    () => pumaModel(START, [0, 0, 0, 0, 0, 1e200]),
  ];
  for (const call of cases) {
    assert.throws(call, (e) => e instanceof Error && e.message.length < 300,
      `${call}: an Error under 300 characters`);
  }
  const grown = memory.buffer.byteLength - bytes;
  assert.ok(grown < 1024 * 1024, `wasm memory grew ${grown} bytes reading a 32 M-character name or a million keys`);
  assertThrowsMessage(() => l.setMode(huge), /^setMode: mode 'x{40}…' is unknown; allowed: /);
});

test('numbers are printed short: 1e300, -1.7976931348623157e308, Infinity', () => {
  const l = new Lab();
  const cases = [
    [() => l.setGoal({ position: [0.4, 0.1, 1e300] }), /^setGoal: position\[2\] = 1e300 is out of range \[-3, 3\]$/],
    [() => l.setGoal({ position: [-Number.MAX_VALUE, 0, 0] }), /^setGoal: position\[0\] = -1.7976931348623157e308 is out/],
    [() => l.step(1e300), /^step: ticks = 1e300 must be a whole number in \[0, 600000\]$/],
    [() => l.step(1e-300), /^step: ticks = 1e-300 must be a whole number/],
    [() => l.setSettings({ servoRate: 1e20 }), /^setSettings: servoRate = 1e20 is out of range \[250, 10000\]$/],
    [() => l.setJointGoal([0, 0, 0, 0, 0, -Infinity]), /^setJointGoal: q\[5\] = -Infinity is not a finite number$/],
    [() => pumaModel(START, [0, 0, 0, 0, 0, 1e200]), /^pumaModel: qd\[5\] = 1e200 is out of range \[-100, 100\]$/],
  ];
  for (const [call, pattern] of cases) {
    assertThrowsMessage(call, pattern);
  }
  assert.doesNotThrow(() => pumaModel(START, [100, -100, 0, 0, 0, 0]), 'qd at ±100 rad/s is accepted');
});

test('settings must be plain objects; other typed arrays are named by their type', () => {
  const l = new Lab();
  const cases = [
    [() => l.setSettings(new Date()), /^setSettings: settings must be a plain object, got a Date$/],
    [() => new Lab(new Map()), /^new Lab: settings must be a plain object, got a Map$/],
    [() => l.setSettings(/kp/), /^setSettings: settings must be a plain object, got a RegExp$/],
    [() => l.setSettings({ singularityBound: new Set() }), /^setSettings: singularityBound must be an object .*got a Set$/],
    [() => l.setGoal(new (class Target {})()), /^setGoal: goal must be an object .*got a Target$/],
    [() => l.reset(new Float32Array(6)), /^reset: q must be an array of numbers, got a Float32Array$/],
    [() => l.setJointGoal(new Int8Array(6)), /^setJointGoal: q must be an array of numbers, got an Int8Array$/],
    [() => pumaModel(new DataView(new ArrayBuffer(48))), /^pumaModel: q must be an array of numbers, got a DataView$/],
  ];
  for (const [call, pattern] of cases) {
    assertThrowsMessage(call, pattern);
  }
  // Plain objects of any origin are still settings; Float64Arrays still vectors.
  assert.equal(new Lab(Object.assign(Object.create(null), { kpJoint: 300 })).settings().kpJoint[0], 300);
  assert.equal(new Lab(new Proxy({ kpJoint: 200 }, {})).settings().kpJoint[0], 200);
  l.reset(new Float64Array(START));
  assert.deepEqual(l.state().q, START);
  assertThrowsMessage(() => l.reset(new Float64Array(5)), /^reset: q has length 5, expected 6$/);
});

test('finite quaternions of any size are rotations; zero is refused', () => {
  const l = new Lab();
  l.setGoal({ position: GOAL, orientation: [1e200, 0, 0, 0] });
  assert.deepEqual(l.state().goal.orientation, [1, 0, 0, 0]);
  l.setGoal({ position: GOAL, orientation: [0, 1e-200, 1e-200, 0] });
  const [w, x, y, z] = l.state().goal.orientation;
  assert.ok(Math.abs(Math.abs(x) - Math.SQRT1_2) < 1e-12 && Math.abs(Math.abs(y) - Math.SQRT1_2) < 1e-12
    && Math.abs(w) < 1e-12 && Math.abs(z) < 1e-12, `goal orientation ${[w, x, y, z]}`);
  assertThrowsMessage(() => l.setGoal({ position: GOAL, orientation: [0, 0, 0, 0] }),
    /^setGoal: orientation \[0, 0, 0, 0\] is not a rotation: it needs a finite, non-zero quaternion$/);
});
