// Every setting that settings() writes round-trips through setSettings() alone and changes nothing else;
// each array of six also takes one number; a bad value throws an Error naming that setting (and index).
// settings() writes its names by hand (crate/web/src/api/settings.rs) and setSettings() reads them through
// the settings table (settings::FIELDS): the round trip below is what keeps the two lists the same.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import lab from './load.mjs';

const { Lab } = lab;

/** [dotted name, value] for every leaf of `settings` (`singularityBound.head`). */
function leaves(settings, prefix = '') {
  return Object.entries(settings).flatMap(([key, value]) => {
    const name = prefix ? `${prefix}.${key}` : key;
    return value !== null && typeof value === 'object' && !Array.isArray(value)
      ? leaves(value, name)
      : [[name, value]];
  });
}

/** The partial settings object that sets the dotted `name` to `value`. */
function partial(name, value) {
  return name.split('.').reduceRight((inner, key) => ({ [key]: inner }), value);
}

/** A valid value different from `value`: a flipped switch, a number at 90 %, six different entries. */
function other(value) {
  if (typeof value === 'boolean') return !value;
  if (Array.isArray(value)) return value.map((x, i) => +(x * (0.9 - 0.01 * i)).toFixed(6));
  return +(value * 0.9).toFixed(6);
}

function escape(name) {
  return name.replace(/[.[\]]/g, '\\$&');
}

test('settings() names every setting once, each a boolean, a number or an array of six', () => {
  const all = leaves(new Lab().settings());
  assert.ok(all.length >= 17, `${all.length} settings`);
  for (const [name, value] of all) {
    const ok = typeof value === 'boolean' || Number.isFinite(value)
      || (Array.isArray(value) && value.length === 6 && value.every(Number.isFinite));
    assert.ok(ok, `${name} = ${JSON.stringify(value)}`);
  }
});

test('every setting round-trips through setSettings alone and changes nothing else', () => {
  const defaults = new Lab().settings();
  for (const [name, value] of leaves(defaults)) {
    const l = new Lab();
    const next = other(value);
    l.setSettings(partial(name, next));
    const expected = new Map(leaves(defaults));
    expected.set(name, next);
    assert.deepEqual(new Map(leaves(l.settings())), expected, `setSettings(${name}) changed other settings`);
    const again = new Lab(l.settings());
    assert.deepEqual(again.settings(), l.settings(), `new Lab(settings()) with ${name} changed`);
  }
});

test('every array of six takes one number for all six', () => {
  for (const [name, value] of leaves(new Lab().settings())) {
    if (!Array.isArray(value)) continue;
    const l = new Lab();
    const x = other(value[0]);
    l.setSettings(partial(name, x));
    const got = new Map(leaves(l.settings())).get(name);
    assert.deepEqual(got, [x, x, x, x, x, x], `setSettings({ ${name}: ${x} })`);
  }
});

test('a bad value of every setting throws an Error naming it, and changes nothing', () => {
  const l = new Lab();
  const before = JSON.stringify(l.settings());
  for (const [name, value] of leaves(l.settings())) {
    const cases = typeof value === 'boolean'
      ? [[1, new RegExp(`^setSettings: ${escape(name)} must be true or false, got a number$`)]]
      : [
        [NaN, new RegExp(`^setSettings: ${escape(name)} = NaN is not a finite number$`)],
        ['1', Array.isArray(value)
          ? new RegExp(`^setSettings: ${escape(name)} must be an array of numbers, got a string \\('1'\\)$`)
          : new RegExp(`^setSettings: ${escape(name)} is a string \\('1'\\), not a finite number$`)],
        [-1e9, new RegExp(`^setSettings: ${escape(name)}(\\[0\\])? = -1000000000 is out of range \\[`)],
      ];
    if (Array.isArray(value)) {
      cases.push([[...value.slice(0, 5), -1e9], new RegExp(`^setSettings: ${escape(name)}\\[5\\] = -1000000000 is out of range \\[`)]);
      cases.push([value.slice(0, 3), new RegExp(`^setSettings: ${escape(name)} has length 3, expected 6$`)]);
    }
    for (const [bad, pattern] of cases) {
      assert.throws(() => l.setSettings(partial(name, bad)), (e) => e instanceof Error && pattern.test(e.message),
        `setSettings(${JSON.stringify(partial(name, bad))}): expected an Error matching ${pattern}`);
      assert.equal(JSON.stringify(l.settings()), before, `${pattern} changed the settings`);
    }
  }
});
