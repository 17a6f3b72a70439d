// The Lab class from Node: the contract of spec/js-api.md, a goto that arrives, and bad input that throws
// a clear Error and changes nothing.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import lab from './load.mjs';

const { Lab } = lab;
const START = [0.3, -0.8, 1.2, 0.5, -0.7, 0.2];
const READY = [0, -Math.PI / 2, Math.PI / 2, 0, 0, 0];

test('a new Lab is at rest at the ready pose, in a mode that stands still', () => {
  const l = new Lab();
  const s0 = l.state();
  assert.deepEqual(s0.q.map((x) => +x.toFixed(12)), READY.map((x) => +x.toFixed(12)));
  assert.equal(s0.mode, 'jhold');
  assert.equal(s0.time, 0);
  l.step(1000);
  const s1 = l.state();
  assert.ok(Math.abs(s1.time - 1) < 1e-9, `time ${s1.time}`);
  const moved = Math.max(...s1.q.map((x, i) => Math.abs(x - s0.q[i])));
  assert.ok(moved < 1e-9, `the default lab moved ${moved} rad in 1 s`);
  for (const field of ['time', 'mode', 'q', 'dq', 'tau', 'tauCommanded', 'position', 'orientation', 'goal',
    'jointGoal', 'singularities', 'torqueRatioPeak', 'diverged', 'message']) {
    assert.ok(field in s1, `state() has ${field}`);
  }
  assert.deepEqual(Object.keys(s1.singularities).sort(), ['elbow', 'head', 'wrist']);
  assert.equal(s1.singularities.wrist, true, 'the ready pose is a wrist lock');
  assert.equal(s1.orientation.length, 4);
  assert.equal(s1.diverged, false);
});

test('new Lab(partial) overrides defaults; settings() is complete and round-trips', () => {
  const l = new Lab({ kpJoint: 300, torqueLimit: true });
  const s = l.settings();
  assert.deepEqual(s.kpJoint, [300, 300, 300, 300, 300, 300]);
  assert.equal(s.torqueLimit, true);
  assert.equal(s.servoRate, 1000);
  for (const field of ['servoRate', 'kpJoint', 'kvJoint', 'kpOp', 'kvOp', 'dqMax', 'vMax', 'wMax', 'torqueLimit',
    'torqueLimits', 'singularityHandling', 'singularityBound', 'rotorInertia']) {
    assert.ok(field in s, `settings() has ${field}`);
  }
  l.setSettings(s);
  assert.deepEqual(l.settings(), s, 'setSettings(settings()) changes nothing');
  l.setSettings({ singularityBound: { wrist: 0.2 } });
  assert.equal(l.settings().singularityBound.wrist, 0.2);
  assert.equal(l.settings().singularityBound.head, s.singularityBound.head, 'a partial bound keeps the others');
});

test('a Node script can drive a goto and see the arm arrive', () => {
  const l = new Lab();
  l.reset(START);
  l.setMode('goto');
  const goal = [0.45, 0.05, 0.55];
  l.setGoal({ position: goal });
  l.step(5000);
  const s = l.state();
  const err = Math.hypot(...s.position.map((x, i) => x - goal[i]));
  assert.ok(err < 1e-4, `wrist ${err} m from the goal after 5 s`);
  assert.ok(s.torqueRatioPeak <= 1, `torque ratio peak ${s.torqueRatioPeak}`);
  assert.deepEqual(s.goal.position, goal);
  assert.equal(s.mode, 'goto');
});

test('reset keeps the mode and sets both goals to the new pose', () => {
  const l = new Lab();
  l.setMode('goto');
  l.setGoal({ position: [0.4, 0.1, 0.5] });
  l.step(100);
  l.reset(START);
  const s = l.state();
  assert.equal(s.mode, 'goto');
  assert.equal(s.time, 0);
  assert.equal(s.torqueRatioPeak, 0);
  assert.deepEqual(s.goal.position, s.position);
  assert.deepEqual(s.jointGoal, START);
  l.step(500);
  const moved = Math.max(...l.state().q.map((x, i) => Math.abs(x - START[i])));
  assert.ok(moved < 1e-9, `goto after reset moved ${moved} rad`);
});

test('every bad input throws a clear Error and leaves the state unchanged', () => {
  const l = new Lab();
  l.reset(START);
  l.setMode('goto');
  l.setGoal({ position: [0.45, 0.05, 0.55] });
  l.step(300);
  const before = JSON.stringify([l.state(), l.settings()]);
  const cases = [
    [() => l.setGoal({ position: [0.4, 0.1] }), /^setGoal: position has length 2, expected 3$/],
    [() => l.setGoal({ position: [0.4, 0.1, NaN] }), /^setGoal: position\[2\] = NaN is not a finite number$/],
    [() => l.setGoal({ position: [0.4, Infinity, 0.5] }), /^setGoal: position\[1\] = Infinity is not a finite number$/],
    [() => l.setGoal({ position: [0.4, 0.1, 9] }), /^setGoal: position\[2\] = 9 is out of range \[-3, 3\]$/],
    [() => l.setGoal({ position: [0.4, 0.1, 0.5], orientation: [0, 0, 0, 0] }), /setGoal: orientation .* non-zero quaternion/],
    [() => l.setGoal({ position: [0.4, 0.1, 0.5], orientation: [1, 0, 0] }), /setGoal: orientation has length 3, expected 4/],
    [() => l.setGoal([0.4, 0.1, 0.5]), /setGoal: goal must be an object/],
    [() => l.setJointGoal([0, 0, 0, 0, 0]), /setJointGoal: q has length 5, expected 6/],
    [() => l.setJointGoal([0, 0, 0, 0, 0, 7]), /setJointGoal: q\[5\] = 7 is out of range/],
    [() => l.reset([0, 0, 0, 0, 0, NaN]), /reset: q\[5\] = NaN is not a finite number/],
    [() => l.reset([3, 0, 0, 0, 0, 0]), /reset: q\[0\] = 3 is out of range \[-2.79/],
    [() => l.setMode('fly'), /setMode: mode 'fly' is unknown; allowed: float, njhold, jhold/],
    [() => l.setMode(3), /setMode: mode must be a string, got a number/],
    [() => l.step(-1), /step: ticks = -1 must be a whole number in \[0, 600000\]/],
    [() => l.step(1.5), /step: ticks = 1.5 must be a whole number/],
    [() => l.step('10'), /step: ticks is a string/],
    [() => l.setSettings({ kpJoint: -1 }), /setSettings: kpJoint\[0\] = -1 is out of range \[0, 10000\]/],
    [() => l.setSettings({ kvOp: [40, 40, 40, 40, 40, -2] }), /setSettings: kvOp\[5\] = -2 is out of range/],
    [() => l.setSettings({ kpJoint: [1, 2, 3] }), /setSettings: kpJoint has length 3, expected 6/],
    [() => l.setSettings({ servoRate: NaN }), /setSettings: servoRate = NaN is not a finite number/],
    [() => l.setSettings({ vMax: 0 }), /setSettings: vMax = 0 is out of range \[0.001, 5\]/],
    [() => l.setSettings({ torqueLimit: 'yes' }), /setSettings: torqueLimit must be true or false/],
    [() => l.setSettings({ gains: 1 }), /setSettings: setting 'gains' is unknown; allowed: servoRate, kpJoint/],
    [() => l.setSettings({ singularityBound: { neck: 1 } }), /setSettings: singularityBound field 'neck' is unknown/],
    [() => l.setSettings({ kpJoint: 500, kvJoint: -3 }), /setSettings: kvJoint\[0\] = -3 is out of range/],
    [() => new Lab({ servoRate: 5 }), /new Lab: servoRate = 5 is out of range \[250, 10000\]/],
    [() => l.setSettings({ pushStiffness: 9000 }), /setSettings: pushStiffness = 9000 is out of range \[0, 5000\]/],
    [() => l.setPush({ link: 0, point: [0, 0, 0], target: [0.3, 0, 0.5] }), /setPush: link = 0 is out of range \[1, 6\]/],
    [() => l.setPush({ link: 2.5, point: [0, 0, 0], target: [0.3, 0, 0.5] }), /setPush: link .*2.5 is not a whole number 1 to 6/],
    [() => l.setPush({ link: 3, point: [0, 0], target: [0.3, 0, 0.5] }), /setPush: point has length 2, expected 3/],
    [() => l.setPush({ link: 3, point: [0, 0, 0], target: [0.3, NaN, 0.5] }), /setPush: target\[1\] = NaN is not a finite number/],
    [() => l.setPush({ link: 3, point: [0, 0, 0], target: [0.3, 0, 9] }), /setPush: target\[2\] = 9 is out of range \[-3, 3\]/],
    [() => l.setPush([3, 0, 0]), /setPush: push must be \{ link, point, target \} or null/],
  ];
  for (const [call, pattern] of cases) {
    assert.throws(call, (e) => e instanceof Error && pattern.test(e.message), `expected an Error matching ${pattern}`);
    assert.equal(JSON.stringify([l.state(), l.settings()]), before, `${pattern} changed the state`);
  }
  assert.equal(l.settings().kpJoint[0], 400, 'an invalid partial (kpJoint: 500 with kvJoint: -3) changed nothing');
});

test('setPush pulls a floating arm towards the target; null lets go', () => {
  const l = new Lab();
  l.setMode('float');
  const grab = l.state().position;
  const target = [grab[0] + 0.1, grab[1], grab[2]];
  // Link 6 at its own origin: the wrist centre.
  l.setPush({ link: 6, point: [0, 0, 0], target });
  const s0 = l.state();
  assert.equal(s0.push.link, 6);
  assert.ok(Math.abs(s0.push.force[0] - 0.1 * l.settings().pushStiffness) < 1e-6, `force ${s0.push.force}`);
  l.step(400);
  const moved = l.state().position[0] - grab[0];
  assert.ok(moved > 0.03, `the wrist moved ${moved.toFixed(3)} m towards the target`);
  l.setPush(null);
  assert.equal(l.state().push, null);
});

test('state().singularityWeights reports how much of each lock the law applies (0..1)', () => {
  const l = new Lab();
  assert.deepEqual(l.state().singularityWeights, { head: 0, elbow: 0, wrist: 0 }, 'jhold does not use OpDynamics');
  l.setMode('goto');
  const w = l.state().singularityWeights;
  assert.deepEqual(Object.keys(w).sort(), ['elbow', 'head', 'wrist']);
  assert.equal(w.wrist, 1, 'the ready pose is inside the wrist bound');
  for (const k of ['head', 'elbow', 'wrist']) assert.ok(w[k] >= 0 && w[k] <= 1, `${k} weight ${w[k]}`);
  l.setSettings({ singularityHandling: false });
  assert.deepEqual(l.state().singularityWeights, { head: 0, elbow: 0, wrist: 0 }, 'handling off applies none');
});
