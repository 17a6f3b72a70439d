// The lab panel in headless Chromium, used as a student would: mode buttons, settings that round-trip to
// lab.settings() (and refuse bad numbers visibly), the lock indicators, red torque bars when the handout's
// basic test fails, the scenario buttons, the joint-goal sliders, the live plots and the A/B arm.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { labSuite, withLab, frames, screenshot, elementShot, pixel, reveal } from './harness.mjs';

const suite = labSuite();
const active = (page, name) => page.getAttribute(`[data-singularity="${name}"]`, 'data-active');

test('each mode button switches the mode', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    const modes = await page.evaluate(() => window.lab.constructor.modes());
    assert.equal(modes.length, 10);
    for (const mode of modes) {
      await page.click(`[data-mode="${mode}"]`);
      await frames(page);
      assert.equal(await page.evaluate(() => window.lab.state().mode), mode, `the ${mode} button`);
      assert.equal(await page.getAttribute(`[data-mode="${mode}"]`, 'aria-pressed'), 'true', `${mode} shows as pressed`);
    }
    assert.deepEqual(errors, [], errors.join('\n'));
  });
});

test('settings round-trip to lab.settings(), and a bad number is refused with a reason', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    await reveal(page, '[data-setting="kpJoint"]');
    await page.fill('[data-setting="kpJoint"]', '300');
    await page.press('[data-setting="kpJoint"]', 'Enter');
    await reveal(page, '[data-setting="torqueLimit"]');
    await page.check('[data-setting="torqueLimit"]');
    await frames(page);
    let s = await page.evaluate(() => window.lab.settings());
    assert.deepEqual(s.kpJoint, [300, 300, 300, 300, 300, 300]);
    assert.equal(s.torqueLimit, true);
    await reveal(page, '[data-setting="singularityBound.elbow"]');
    await page.fill('[data-setting="singularityBound.elbow"]', '0.1');
    await page.press('[data-setting="singularityBound.elbow"]', 'Enter');
    await frames(page);
    assert.equal((await page.evaluate(() => window.lab.settings())).singularityBound.elbow, 0.1);
    // A bad value: refused, the reason shown, the old value back in the field, nothing changed.
    const before = JSON.stringify(await page.evaluate(() => window.lab.settings()));
    await reveal(page, '[data-setting="kvJoint"]');
    await page.fill('[data-setting="kvJoint"]', '-5');
    await page.press('[data-setting="kvJoint"]', 'Enter');
    await frames(page);
    const reason = await page.textContent('[data-reason="kvJoint"]');
    assert.match(reason, /kvJoint\[0\] = -5 is out of range \[0, 200\]/);
    assert.ok(await page.isVisible('[data-reason="kvJoint"]'), 'the reason is visible');
    assert.equal(await page.inputValue('[data-setting="kvJoint"]'), '40', 'the old value is back');
    assert.equal(JSON.stringify(await page.evaluate(() => window.lab.settings())), before, 'a refused value changed the settings');
    await screenshot(page, 'panel-refused-setting');
    assert.deepEqual(errors, [], errors.join('\n'));
  });
});

test('the wrist indicator is lit at the ready pose and goes dark after a goto away', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    await frames(page);
    assert.equal(await active(page, 'wrist'), 'true', 'wrist lock at the ready pose');
    await page.evaluate(() => {
      const far = window.lab.constructor.presets().find((p) => p.name === 'far-from-singular');
      window.lab.setMode('goto');
      window.lab.setGoal({ position: far.position, orientation: far.orientation });
      window.lab.step(5000);
    });
    await frames(page);
    for (const name of ['head', 'elbow', 'wrist']) assert.equal(await active(page, name), 'false', `${name} after the goto`);
    assert.deepEqual(errors, [], errors.join('\n'));
  });
});

test('with handling off a singular preset shows red torque bars; with handling on it does not', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    const redBars = async () => page.locator('[data-torque-bar][data-over="true"]').count();
    // The page runs the lab in real time; watch the bars as a person would, frame by frame.
    const watch = async (seconds, stop) => {
      let most = 0;
      const end = Date.now() + seconds * 1000;
      while (Date.now() < end) {
        await frames(page);
        most = Math.max(most, await redBars());
        if (stop(most)) break;
      }
      return most;
    };
    await reveal(page, '[data-setting="singularityHandling"]');
    await page.uncheck('[data-setting="singularityHandling"]');
    await page.click('[data-preset="ready-all-three"]');
    const off = await watch(8, (n) => n > 0);
    assert.ok(off > 0, 'no torque bar turned red with handling off');
    // The status strip over the view says so too, whatever part of the panel is scrolled into view.
    await page.waitForFunction(() => document.querySelector('.hud-torque').dataset.over === 'true', null, { timeout: 5000 });
    assert.match(await page.textContent('.hud-torque'), /over the limit/);
    await screenshot(page, 'panel-handling-off-red-bars');
    await reveal(page, '[data-setting="singularityHandling"]');
    await page.check('[data-setting="singularityHandling"]');
    await page.click('[data-preset="ready-all-three"]');
    const on = await watch(4, () => false);
    const t = await page.evaluate(() => window.lab.state().time);
    assert.equal(on, 0, `red torque bars with handling on (watched until t = ${t.toFixed(2)} s)`);
    assert.equal(await page.getAttribute('.hud-torque', 'data-over'), 'false', 'the status strip is not red with handling on');
    assert.ok(t > 1, `the page simulated only ${t} s while watched`);
    await screenshot(page, 'panel-handling-on');
    assert.deepEqual(errors, [], errors.join('\n'));
  });
});

test('a preset button loads its start', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    const preset = await page.evaluate(() => window.lab.constructor.presets().find((p) => p.name === 'elbow-lock-near'));
    await page.click('[data-pause], [data-action="pause"]');
    await page.click('[data-preset="elbow-lock-near"]');
    await frames(page);
    const s = await page.evaluate(() => window.lab.state());
    assert.deepEqual(s.q, preset.q0, 'the preset start');
    assert.equal(s.mode, 'goto');
    assert.deepEqual(s.goal.position, preset.position);
    assert.equal(await active(page, 'elbow'), 'true', 'the elbow light is on at the elbow-lock start');
    assert.deepEqual(errors, [], errors.join('\n'));
  });
});

test('the joint-goal sliders set the joint goal, and jgoto follows it', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    await page.click('[data-mode="jgoto"]');
    await page.evaluate(() => {
      const slider = document.querySelector('[data-joint-goal="0"]');
      slider.value = '0.5';
      slider.dispatchEvent(new Event('input', { bubbles: true }));
    });
    await frames(page);
    const goal = await page.evaluate(() => window.lab.state().jointGoal);
    assert.ok(Math.abs(goal[0] - 0.5) < 1e-9, `joint 1 goal ${goal[0]} after the slider`);
    assert.ok(Math.abs(goal[1] + Math.PI / 2) < 1e-9, 'the other joints keep their goal');
    const q1 = await page.evaluate(() => { window.lab.step(4000); return window.lab.state().q[0]; });
    assert.ok(Math.abs(q1 - 0.5) < 1e-3, `jgoto took joint 1 to ${q1}`);
    // The sliders show a goal set from script too.
    await page.evaluate(() => window.lab.setJointGoal([0.2, -1.2, 1.1, 0.3, 0.4, 0.5]));
    // (The readouts refresh every few frames.)
    await page.waitForFunction(() => document.querySelector('[data-joint-goal="5"]').value === '0.5', null, { timeout: 5000 });
    assert.deepEqual(errors, [], errors.join('\n'));
  });
});

test('the live plots record a singular preset: σmin rises from near 0 as the wrist lock goes off, the goal is reached', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    await page.evaluate(() => window.lab.loadPreset('ready-all-three'));
    await page.waitForFunction(() => window.lab.state().time > 3.5, null, { timeout: 60_000 });
    const h = await page.evaluate(() => window.labView.view.plotHistory());
    const n = h.time.length;
    assert.ok(n > 20, `only ${n} samples`);
    assert.ok(h.time[0] < 0.5 && h.time[n - 1] - h.time[0] <= 10, `times ${h.time[0]} … ${h.time[n - 1]}`);
    assert.ok(h.time.every((t, i) => i === 0 || t > h.time[i - 1]), 'sample times increase');
    assert.equal(h.torqueRatio.length, 6 * n);
    // At the start the arm is at the ready pose, the wrist 3° from straight: in all three locks, J nearly
    // singular (not exactly: the scenarios start a little inside their bands).
    assert.equal(h.locks.wrist[0], true);
    // (The first sample may come a few frames in on a loaded machine, when the escape has begun.)
    assert.ok(h.sigmaMin[0] < 0.03, `σmin at the start ${h.sigmaMin[0]}`);
    assert.ok(h.positionError[0] > 0.1, `distance at the start ${h.positionError[0]} m`);
    // By the end it has escaped and arrived.
    assert.equal(h.locks.wrist[n - 1], false);
    assert.ok(h.sigmaMin[n - 1] > 0.02 && h.sigmaMin[n - 1] > 3 * h.sigmaMin[0],
      `σmin from ${h.sigmaMin[0]} at the start to ${h.sigmaMin[n - 1]} at the end`);
    assert.ok(h.positionError[n - 1] < 0.01 && h.orientationError[n - 1] < 0.02,
      `distance at the end ${h.positionError[n - 1]} m, ${h.orientationError[n - 1]} rad`);
    // What a person sees: the σ line (light grey) and the wrist lock's cyan shading in the bottom pane.
    await frames(page);
    const png = await elementShot(page, '#plots', 'plots-ready-all-three');
    let line = 0;
    let shade = 0;
    for (let y = Math.floor((png.height * 2) / 3); y < png.height; y++) {
      for (let x = 0; x < png.width; x++) {
        const [r, g, b] = pixel(png, x, y);
        if (r > 170 && g > 170 && b > 170) line++;
        if (b > r + 30 && g > r + 25 && b < 140) shade++;
      }
    }
    assert.ok(line > 40, `σ line pixels: ${line}`);
    assert.ok(shade > 40, `wrist-lock shading pixels: ${shade}`);
    assert.deepEqual(errors, [], errors.join('\n'));
  });
});

test('every setting control round-trips to lab.settings(), the per-joint entries included', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    // Open the per-joint entries so that every control can be used as a person would.
    await page.evaluate(() => document.querySelectorAll('details.per-joint').forEach((d) => { d.open = true; }));
    const controls = await page.evaluate(() => [...document.querySelectorAll('#panel [data-setting]')].map((e) => ({
      name: e.dataset.setting, type: e.type, min: Number(e.min), max: Number(e.max) })));
    const read = (settings, name) => {
      const [head, tail] = name.split('.');
      const v = settings[head];
      if (tail === undefined) return v;
      return /^\d$/.test(tail) ? v[Number(tail) - 1] : v[tail];
    };
    const names = controls.map((c) => c.name);
    for (const field of ['servoRate', 'kpJoint', 'kvJoint', 'kpOp', 'kvOp', 'dqMax', 'vMax', 'wMax', 'torqueLimit',
      'torqueLimits', 'singularityHandling', 'singularityBlend', 'singularityBound.head', 'singularityBound.elbow',
      'singularityBound.wrist', 'rotorInertia', 'kpJoint.1', 'torqueLimits.6', 'kpOp.6']) {
      assert.ok(names.includes(field), `no control for ${field}`);
    }
    for (const [k, c] of controls.entries()) {
      const selector = `[data-setting="${c.name}"]`;
      const before = await page.evaluate(() => window.lab.settings());
      if (c.type === 'checkbox') {
        await reveal(page, selector);
        await page.click(selector);
        await frames(page);
        const after = await page.evaluate(() => window.lab.settings());
        assert.equal(read(after, c.name), !read(before, c.name), `${c.name} toggled`);
        continue;
      }
      const value = Number((c.min + (0.2 + 0.05 * (k % 7)) * (c.max - c.min)).toPrecision(3));
      await reveal(page, selector);
      await page.fill(selector, String(value));
      await page.press(selector, 'Enter');
      await frames(page);
      const after = await page.evaluate(() => window.lab.settings());
      const got = read(after, c.name);
      if (Array.isArray(got)) assert.deepEqual(got, Array(6).fill(value), `${c.name} sets all six`);
      else assert.equal(got, value, `${c.name} = ${value}`);
      // A per-joint entry changes that entry only; the all-six field then shows it differs.
      const joint = c.name.match(/^(\w+)\.(\d)$/);
      if (joint && Array.isArray(before[joint[1]])) {
        const expected = [...before[joint[1]]];
        expected[Number(joint[2]) - 1] = value;
        assert.deepEqual(after[joint[1]], expected, `${c.name} changes only its entry`);
      }
    }
    assert.deepEqual(errors, [], errors.join('\n'));
  });
});

test('the A/B switch runs a translucent red arm with handling off from the same start', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    const redPixels = async (name) => {
      const png = await screenshot(page, name);
      const box = await page.locator('#view').boundingBox();
      let n = 0;
      for (let y = box.y; y < box.y + box.height; y += 2) {
        for (let x = box.x; x < box.x + box.width; x += 2) {
          const [r, g, b] = pixel(png, x, y);
          if (r > 110 && r > g + 45 && r > b + 45) n++;
        }
      }
      return n;
    };
    const before = await redPixels('ab-off');
    assert.equal(await page.evaluate(() => window.labView.view.comparisonState()), null);
    await page.check('[data-compare]');
    assert.notEqual(await page.evaluate(() => window.lab.state().preset), 'elbow-wrist');
    await page.click('[data-preset="elbow-wrist"]');
    // On the way the two laws take different paths (both end at the goal: the plain law gets there too,
    // but only by demanding many times the torque limits). The click is applied in the next frame: until
    // then the clock is the one since the page loaded, and both arms are still on the same path.
    await page.waitForFunction(() => {
      const s = window.lab.state();
      return s.preset === 'elbow-wrist' && s.time > 0.5;
    }, null, { timeout: 60_000 });
    const [a0, b0] = await page.evaluate(() => [window.lab.state(), window.labView.view.comparisonState()]);
    assert.ok(b0, 'the comparison runs');
    assert.ok(!a0.q.every((x, i) => Math.abs(x - b0.q[i]) < 1e-3), 'the two arms moved differently');
    // The red arm shows most where the two paths are farthest apart: look a few times on the way.
    let during = 0;
    for (const t of [0.6, 0.9, 1.2]) {
      await page.waitForFunction((t) => window.lab.state().time > t, t, { timeout: 60_000 });
      during = Math.max(during, await redPixels(`ab-on-elbow-wrist-${t}`));
    }
    assert.ok(during > before + 200, `the red comparison arm is drawn: ${before} → ${during} red pixels`);
    await page.waitForFunction(() => window.lab.state().time > 3.5, null, { timeout: 60_000 });
    const [a, b] = await page.evaluate(() => [window.lab.state(), window.labView.view.comparisonState()]);
    assert.ok(b, 'the comparison runs');
    assert.ok(Math.abs(b.time - a.time) < 1e-9, `in step: ${a.time} vs ${b.time}`);
    assert.equal(b.preset, 'elbow-wrist');
    assert.ok(a.torqueRatioPeak < 1, `A (handling on) peak ratio ${a.torqueRatioPeak}`);
    assert.ok(b.torqueRatioPeak > 1, `B (handling off) peak ratio ${b.torqueRatioPeak}`);
    await frames(page);
    const text = await page.textContent('#comparison-readout');
    assert.match(text, /handling off/);
    // B turns it off again; the comparison stops.
    await page.keyboard.press('b');
    await frames(page);
    assert.equal(await page.evaluate(() => window.labView.view.comparisonState()), null);
    assert.equal(await page.isChecked('[data-compare]'), false);
    assert.deepEqual(errors, [], errors.join('\n'));
  });
});
