// Lab.presets() and lab.loadPreset(name) from Node: the scenarios of the singularity lab, each a start
// inside one or more locks and a goal along the singular directions, reached with handling on.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import lab from './load.mjs';

const { Lab } = lab;

test('Lab.presets() lists the named scenarios with their fields', () => {
  const presets = Lab.presets();
  const names = presets.map((p) => p.name);
  for (const name of ['far-from-singular', 'head-lock', 'elbow-lock-near', 'elbow-lock-beyond-reach', 'wrist-lock',
    'head-elbow', 'head-wrist', 'elbow-wrist', 'ready-all-three']) {
    assert.ok(names.includes(name), `presets include ${name}`);
  }
  for (const p of presets) {
    assert.equal(typeof p.description, 'string');
    assert.ok(p.description.length > 10, `${p.name} has a description`);
    assert.equal(p.q0.length, 6);
    assert.equal(p.position.length, 3);
    assert.equal(p.orientation.length, 4);
    const norm = Math.hypot(...p.orientation);
    assert.ok(Math.abs(norm - 1) < 1e-12, `${p.name}: unit quaternion (${norm})`);
  }
});

test('loadPreset resets to the start in goto mode and the arm reaches the goal with handling on', () => {
  const l = new Lab();
  const preset = Lab.presets().find((p) => p.name === 'ready-all-three');
  l.loadPreset('ready-all-three');
  const s0 = l.state();
  assert.equal(s0.mode, 'goto');
  assert.equal(s0.time, 0);
  assert.deepEqual(s0.q, preset.q0);
  assert.deepEqual(s0.goal.position, preset.position);
  assert.deepEqual(s0.singularities, { head: true, elbow: true, wrist: true }, 'the ready pose is in all three locks');
  assert.equal(s0.nPrime, 3);
  assert.equal(s0.preset, 'ready-all-three', 'state().preset names the preset loaded');
  assert.equal(new Lab().state().preset, null, 'no preset in a new lab');
  l.step(5000);
  const s = l.state();
  const err = Math.hypot(...s.position.map((x, i) => x - preset.position[i]));
  assert.ok(err < 0.005, `wrist ${(err * 1000).toFixed(1)} mm from the goal after 5 s`);
  assert.ok(s.torqueRatioPeak <= 1, `torque ratio peak ${s.torqueRatioPeak}`);
  assert.equal(s.diverged, false);
});

test('with handling off the same preset fails the handout basic test', () => {
  const l = new Lab({ singularityHandling: false });
  l.loadPreset('ready-all-three');
  l.step(5000);
  const s = l.state();
  assert.ok(s.torqueRatioPeak > 1 || s.diverged, `plain law peak ratio ${s.torqueRatioPeak}, diverged ${s.diverged}`);
});

test('loadPreset with an unknown name throws and changes nothing', () => {
  const l = new Lab();
  l.step(10);
  const before = JSON.stringify(l.state());
  assert.throws(() => l.loadPreset('nope'), /loadPreset: preset 'nope' is unknown; allowed: far-from-singular, head-lock/);
  assert.throws(() => l.loadPreset(7), /loadPreset: name must be a string, got a number/);
  assert.equal(JSON.stringify(l.state()), before);
});
