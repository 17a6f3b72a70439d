// A seeded fuzzer over the whole JS API: random calls of every method of Lab (and pumaModel, Lab.presets,
// Lab.modes) with arguments drawn from valid values, every setting by name, and hostile ones (wrong types
// and lengths, NaN, ±Infinity, huge and tiny numbers, unknown names, typed arrays, Date, Map, getters that
// throw). Pins: a call either succeeds or throws an Error whose message is under 300 characters, a
// rejected call changes neither the state nor the settings, and no state ever holds a non-finite number.
//
// What it does not cover: student code and grading (not in this module's API yet), the page (the browser
// tests), and sequences long enough for slow drifts (the soak, `cargo xtask soak`).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import lab, { pumaModel } from './load.mjs';

const { Lab } = lab;
const SEED = Number(process.env.PUMA_LAB_FUZZ_SEED || 20261216);
const CALLS = Number(process.env.PUMA_LAB_FUZZ_CALLS || 20_000);

/** Mulberry32: a small seeded generator, the same sequence on every machine. */
function generator(seed) {
  let a = seed >>> 0;
  const next = () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
  const int = (n) => Math.floor(next() * n);
  const pick = (list) => list[int(list.length)];
  return { next, int, pick };
}

const rng = generator(SEED);
const MODES = Lab.modes();
const PRESETS = Lab.presets().map((p) => p.name);
const SETTINGS = new Lab().settings();
const FLAGS = Object.keys(SETTINGS).filter((k) => typeof SETTINGS[k] === 'boolean');
const NUMBERS = Object.keys(SETTINGS).filter((k) => typeof SETTINGS[k] === 'number');
const SIXES = Object.keys(SETTINGS).filter((k) => Array.isArray(SETTINGS[k]));
const GROUPS = Object.keys(SETTINGS).filter((k) => SETTINGS[k] && typeof SETTINGS[k] === 'object' && !Array.isArray(SETTINGS[k]));

const boom = () => {
  throw new Error('boom');
};

/** Numbers of every kind: ordinary, at the edges of f64, and not finite. */
function number() {
  return rng.pick([
    () => rng.next() * 2 - 1,
    () => (rng.next() * 2 - 1) * 10 ** rng.int(6),
    () => rng.next() * 10 ** (rng.int(9) - 4),
    () => rng.pick([0, -0, 1, -1, 5e-324, -5e-324, 1e-300, 1e-200, 1e200, 1e308, -1e308, Number.MAX_VALUE]),
    () => rng.pick([NaN, Infinity, -Infinity]),
    () => rng.int(1000),
  ])();
}

/** A value of no particular shape: everything a script might pass by mistake. */
function junk(depth = 0) {
  return rng.pick([
    () => number(),
    () => undefined,
    () => null,
    () => rng.next() < 0.5,
    () => rng.pick(['', 'goto', 'x'.repeat(rng.int(5000)), 'NaN', '1e3', '__proto__', 'constructor']),
    () => BigInt(rng.int(100)),
    () => Symbol('s'),
    () => () => 1,
    () => new Date(),
    () => new Map([['kpJoint', 1]]),
    () => /re/,
    () => new Float32Array(rng.int(8)),
    () => new Float64Array(6).fill(number()),
    () => new Int32Array(6),
    () => Array.from({ length: rng.int(9) }, () => (depth < 2 ? junk(depth + 1) : number())),
    () => ({ get kpJoint() { return boom(); }, get position() { return boom(); }, get link() { return boom(); } }),
    () => new Proxy({}, { get: boom, ownKeys: boom }),
    () => new Proxy(Array(6).fill(0), { get: boom }),
    () => ({ [rng.pick(['nope', 'kpjoint', 'kpJoint.7', ''])]: number() }),
  ])();
}

/** Six numbers, mostly ordinary, sometimes one bad entry or a wrong length. */
function six(scale = 1) {
  const r = rng.next();
  if (r < 0.1) return Array.from({ length: rng.pick([0, 1, 5, 7, 36]) }, () => number());
  const v = Array.from({ length: 6 }, () => (rng.next() * 2 - 1) * scale);
  if (r < 0.3) v[rng.int(6)] = number();
  if (r > 0.95) return junk();
  return v;
}

/** A value for setting `name`: in range mostly, sometimes anything. */
function settingValue(name) {
  const base = SETTINGS[name];
  const r = rng.next();
  if (r < 0.15) return junk();
  if (typeof base === 'boolean') return rng.next() < 0.9 ? rng.next() < 0.5 : number();
  const scaled = (x) => rng.pick([x, x * rng.next() * 2, x * 10 ** (rng.int(5) - 2), 0, 5e-324, number()]);
  if (Array.isArray(base)) return rng.next() < 0.5 ? scaled(base[0]) : base.map(scaled);
  if (typeof base === 'object') {
    const out = {};
    for (const k of Object.keys(base)) if (rng.next() < 0.6) out[k] = scaled(base[k]);
    if (rng.next() < 0.1) out.nope = 1;
    return out;
  }
  return scaled(base);
}

/** A partial settings object of 1–3 settings, sometimes with an unknown name. */
function partialSettings() {
  if (rng.next() < 0.08) return junk();
  const out = {};
  for (let i = 0, n = 1 + rng.int(3); i < n; i++) {
    const name = rng.pick([...FLAGS, ...NUMBERS, ...SIXES, ...GROUPS]);
    out[name] = settingValue(name);
  }
  if (rng.next() < 0.05) out[rng.pick(['kpjoint', 'rotor', 'x'.repeat(100)])] = 1;
  return out;
}

/** Every method, each with a random argument; `l` is the lab under test. */
const CALLS_BY_NAME = {
  setSettings: (l) => l.setSettings(partialSettings()),
  setMode: (l) => l.setMode(rng.next() < 0.85 ? rng.pick(MODES) : junk()),
  setJointGoal: (l) => l.setJointGoal(rng.next() < 0.9 ? six(3) : junk()),
  setGoal: (l) => {
    const r = rng.next();
    const position = r < 0.8 ? [0.2 + rng.next() * 0.5, rng.next() - 0.5, rng.next()] : six(2).slice(0, rng.pick([3, 2, 4]));
    const goal = { position };
    if (rng.next() < 0.5) goal.orientation = rng.next() < 0.7 ? [1, 0, 0, 0].map((x) => x + rng.next() - 0.5) : six(1e200).slice(0, 4);
    return l.setGoal(rng.next() < 0.9 ? goal : junk());
  },
  reset: (l) => l.reset(rng.next() < 0.3 ? undefined : rng.next() < 0.8 ? six(1.5) : junk()),
  step: (l) => l.step(rng.next() < 0.9 ? rng.int(60) : junk()),
  setPush: (l) => l.setPush(rng.next() < 0.3 ? null : rng.next() < 0.8
    ? { link: 1 + rng.int(6), point: six(0.1).slice(0, 3), target: [0.4, 0.2 * rng.next(), 0.5] } : junk()),
  loadPreset: (l) => l.loadPreset(rng.next() < 0.7 ? rng.pick(PRESETS) : junk()),
  state: (l) => l.state(),
  settings: (l) => l.settings(),
};

/** Every number in `value` (deeply), with its path, for the no-NaN check. */
function nonFinite(value, path = 'state') {
  if (typeof value === 'number') return Number.isFinite(value) ? [] : [`${path} = ${value}`];
  if (value && typeof value === 'object') return Object.entries(value).flatMap(([k, v]) => nonFinite(v, `${path}.${k}`));
  return [];
}

test(`seeded fuzz of every method and setting (seed ${SEED}, ${CALLS} calls)`, () => {
  const counts = { calls: 0, accepted: 0, rejected: 0 };
  const byName = {};
  const count = (name, ok) => {
    counts.calls++;
    counts[ok ? 'accepted' : 'rejected']++;
    const c = (byName[name] ??= { accepted: 0, rejected: 0 });
    c[ok ? 'accepted' : 'rejected']++;
  };
  const check = (name, call, snapshot) => {
    const before = snapshot?.();
    let ok = true;
    try {
      call();
    } catch (e) {
      ok = false;
      assert.ok(e instanceof Error, `${name} threw a ${typeof e}, not an Error: ${String(e).slice(0, 200)}`);
      assert.ok(e.message.length < 300, `${name}: a ${e.message.length}-character message: ${e.message.slice(0, 200)}…`);
      assert.ok(!/recursive use|memory access|unreachable/.test(e.message), `${name}: ${e.message}`);
      if (snapshot) assert.equal(snapshot(), before, `${name} threw '${e.message}' and changed the lab`);
    }
    count(name, ok);
  };

  let l = new Lab();
  const snapshot = () => JSON.stringify([l.state(), l.settings()]);
  for (let i = 0; i < CALLS; i++) {
    const r = rng.next();
    if (r < 0.02) {
      let made = null;
      check('new Lab', () => { made = new Lab(rng.next() < 0.5 ? partialSettings() : junk()); });
      if (made) { l.free(); l = made; }
    } else if (r < 0.06) {
      let out = null;
      const q = rng.next() < 0.8 ? six(3) : junk();
      const qd = rng.next() < 0.5 ? undefined : six(rng.pick([1, 1e3, 1e200]));
      check('pumaModel', () => { out = pumaModel(q, qd); });
      if (out) assert.deepEqual(nonFinite(out, 'pumaModel'), [], `pumaModel(${q}, ${qd})`);
    } else if (r < 0.07) {
      check('Lab.presets', () => assert.ok(Lab.presets().length > 0));
      check('Lab.modes', () => assert.equal(Lab.modes().length, MODES.length));
    } else {
      const name = rng.pick(Object.keys(CALLS_BY_NAME));
      check(name, () => CALLS_BY_NAME[name](l), snapshot);
      const s = l.state();
      assert.deepEqual(nonFinite(s), [], `after ${name} (call ${i}): ${s.message}`);
    }
  }
  // Afterwards the module still works as new.
  l.free();
  const fresh = new Lab();
  fresh.setMode('goto');
  fresh.setGoal({ position: [0.45, 0.05, 0.55] });
  assert.equal(fresh.step(2000), 2000);
  assert.equal(fresh.state().diverged, false);
  console.log(`fuzz: seed ${SEED}: ${counts.calls} calls, ${counts.accepted} accepted, ${counts.rejected} rejected`);
  console.log(`fuzz: by method ${JSON.stringify(byName)}`);
  for (const name of [...Object.keys(CALLS_BY_NAME), 'new Lab', 'pumaModel']) {
    assert.ok(byName[name]?.accepted > 0, `${name} was never accepted: ${JSON.stringify(byName[name])}`);
  }
  for (const name of ['setSettings', 'setMode', 'setJointGoal', 'setGoal', 'reset', 'step', 'setPush', 'loadPreset', 'new Lab', 'pumaModel']) {
    assert.ok(byName[name]?.rejected > 0, `${name} was never rejected: ${JSON.stringify(byName[name])}`);
  }
});
