// No traps, honest readouts: the shortcuts still work after clicking a checkbox or a button; a banner over
// the view holds the whole message when the lab stops, and Reset clears it; the A/B line and the status
// strip name what each arm runs; A/B is kept in the link; one torque spike does not rescale the plot; the
// goal can be typed (position and roll-pitch-yaw), beside the pose the arm has now.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { labSuite, withLab, frames, screenshot, elementShot, reveal } from './harness.mjs';

const suite = labSuite();
const paused = async (page) => (await page.getAttribute('[data-action="pause"]', 'aria-pressed')) === 'true';
const state = (page) => page.evaluate(() => window.lab.state());

test('after clicking a checkbox or a button, Space pauses and 2 loads scenario 2', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    await reveal(page, '[data-setting="torqueLimit"]');
    await page.click('[data-setting="torqueLimit"]');
    await frames(page);
    assert.equal(await page.isChecked('[data-setting="torqueLimit"]'), true, 'the click ticked it');
    await page.keyboard.press(' ');
    await frames(page);
    assert.equal(await paused(page), true, 'Space pauses after a checkbox click');
    assert.equal(await page.isChecked('[data-setting="torqueLimit"]'), true, 'Space did not untick the checkbox');
    assert.equal((await page.evaluate(() => window.lab.settings())).torqueLimit, true);
    await page.keyboard.press('2');
    await frames(page);
    const second = await page.evaluate(() => window.lab.constructor.presets()[1].name);
    assert.equal((await state(page)).preset, second, 'key 2 loads scenario 2 after a checkbox click');
    await page.keyboard.press(' ');
    await frames(page);
    assert.equal(await paused(page), false, 'Space runs again');
    // A button keeps focus after a click: Space pauses once (does not press the button as well).
    await page.click('[data-action="pause"]');
    await frames(page);
    assert.equal(await paused(page), true, 'the button paused');
    await page.keyboard.press(' ');
    await frames(page);
    assert.equal(await paused(page), false, 'Space on the focused Pause button toggled once');
    await page.click('[data-action="reset"]');
    await frames(page);
    await page.waitForFunction(() => window.lab.state().time > 0.3);
    await page.keyboard.press(' ');
    await frames(page);
    assert.equal(await paused(page), true, 'Space pauses after clicking Reset');
    assert.ok((await state(page)).time > 0.3, 'Space did not press Reset again');
    await page.keyboard.press('2');
    await frames(page);
    const loaded = await state(page);
    assert.equal(loaded.preset, second, 'key 2 loads scenario 2 after a button click');
    // The mode buttons and the A/B checkbox too.
    await page.click('[data-preset="ready-all-three"]');
    await page.click('[data-compare]');
    await page.keyboard.press(' ');
    await frames(page);
    assert.equal(await paused(page), false, 'Space after the A/B checkbox');
    assert.equal(await page.isChecked('[data-compare]'), true, 'Space did not untick A/B');
    // A text field keeps its keys.
    await reveal(page, '[data-setting="vMax"]');
    await page.click('[data-setting="vMax"]');
    await page.keyboard.press('2');
    await frames(page);
    assert.equal((await state(page)).preset, 'ready-all-three', 'typing 2 in a field loads nothing');
    assert.deepEqual(errors, [], errors.join('\n'));
  });
});

test('a divergence shows a banner over the view with the whole message; Reset clears it', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    assert.equal(await page.isHidden('[data-banner]'), true, 'no banner while the lab runs');
    // The plain law driven past the head lock diverges (rotorInertia off no longer does: the undecoupled
    // modes keep their loops stable).
    await page.evaluate(() => window.lab.setSettings({ singularityHandling: false }));
    await page.click('[data-preset="approach-past-head"]');
    await page.waitForFunction(() => window.lab.state().diverged, null, { timeout: 30_000 });
    await page.waitForSelector('[data-banner]:not([hidden])', { timeout: 5000 });
    const message = (await state(page)).message;
    assert.ok(message.length > 20, message);
    const shown = await page.textContent('[data-banner] .banner-text');
    assert.equal(shown, message, 'the banner holds the whole message');
    // Nothing of it is cut off: the text fits its box, and the box lies over the view.
    const fits = await page.evaluate(() => {
      const text = document.querySelector('[data-banner] .banner-text');
      const box = document.querySelector('[data-banner]').getBoundingClientRect();
      const view = document.querySelector('#view').getBoundingClientRect();
      return { wide: text.scrollWidth <= text.clientWidth + 1, tall: text.scrollHeight <= text.clientHeight + 1,
        inside: box.left >= view.left && box.right <= view.right && box.top >= view.top && box.bottom <= view.bottom };
    });
    assert.deepEqual(fits, { wide: true, tall: true, inside: true });
    await screenshot(page, 'honest-banner');
    await page.evaluate(() => window.lab.setSettings({ singularityHandling: true }));
    await page.click('[data-banner] button');
    await frames(page);
    await frames(page);
    assert.equal((await state(page)).diverged, false, 'Reset restarted the lab');
    assert.equal(await page.isHidden('[data-banner]'), true, 'the banner is gone after Reset');
    assert.deepEqual(errors, [], errors.join('\n'));
  });
});

test('with handling unticked the A/B line and the status strip say both arms run without it; A/B is in the link', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    await reveal(page, '[data-setting="singularityHandling"]');
    await page.uncheck('[data-setting="singularityHandling"]');
    await page.check('[data-compare]');
    await page.click('[data-preset="ready-all-three"]');
    await page.waitForFunction(() => window.lab.state().time > 0.5, null, { timeout: 60_000 });
    await page.waitForFunction(() => /red arm/.test(document.querySelector('#comparison-readout').textContent)
      && /red/.test(document.querySelector('.hud-torque').textContent));
    const line = await page.textContent('#comparison-readout');
    assert.match(line, /solid arm, handling off: .* · red arm, handling off: /, line);
    assert.doesNotMatch(line, /handling on/, line);
    assert.match(line, /both arms run without handling/, line);
    const strip = await page.textContent('.hud-torque');
    assert.match(strip, /solid, handling off: \|τ\|\/limit [\d.]+.*\nred, handling off: \|τ\|\/limit [\d.]+/, strip);
    await screenshot(page, 'honest-ab-handling-off');
    // With handling ticked the solid arm is named for it (in the status strip, once a reset cleared the
    // peak the plain law produced: until then the strip says the peak came from both laws).
    await reveal(page, '[data-setting="singularityHandling"]');
    await page.check('[data-setting="singularityHandling"]');
    await page.waitForFunction(() => /solid arm, handling on: .* · red arm, handling off: /.test(document.querySelector('#comparison-readout').textContent));
    await page.waitForFunction(() => /solid, since reset, under handling (on and off|off \(now handling on\)): .*\nred, handling off: /.test(document.querySelector('.hud-torque').textContent));
    await page.click('[data-action="reset"]');
    await page.waitForFunction(() => /solid, handling on: .*\nred, handling off: /.test(document.querySelector('.hud-torque').textContent));
    // The link keeps A/B, and a reload restores it.
    await page.waitForFunction(() => location.hash.includes('ab=1'));
    await page.reload();
    await page.waitForFunction(() => document.body.dataset.ready === '1', null, { timeout: 60_000 });
    await frames(page);
    assert.ok(await page.evaluate(() => window.labView.view.comparisonState()), 'the comparison runs after the reload');
    assert.equal(await page.isChecked('[data-compare]'), true);
    await page.keyboard.press('b');
    await frames(page);
    await page.waitForFunction(() => !location.hash.includes('ab=1'));
    assert.deepEqual(errors, [], errors.join('\n'));
  });
});

test('one torque spike does not rescale the torque plot: the scale is capped and the spike marked off scale', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    await frames(page);
    await frames(page);
    assert.equal(await page.getAttribute('#plots', 'data-torque-off-scale'), 'false');
    assert.equal(await page.getAttribute('#plots', 'data-torque-top'), '2', 'the scale before the spike');
    // The plain law on the approach past the head diverges, demanding thousands of times the limits.
    await page.click('[data-preset="approach-past-head"]');
    await page.evaluate(() => window.lab.setSettings({ singularityHandling: false }));
    await page.waitForFunction(() => window.lab.state().diverged, null, { timeout: 30_000 });
    await page.waitForFunction(() => document.querySelector('#plots').dataset.torqueOffScale === 'true', null, { timeout: 5000 });
    const peak = (await state(page)).torqueRatioPeak;
    const top = Number(await page.getAttribute('#plots', 'data-torque-top'));
    assert.ok(peak > 5, `a spike far over the cap: ${peak}`);
    assert.ok(top <= 5, `the torque pane's scale is capped: ${top} (peak ${peak})`);
    await elementShot(page, '#plots', 'honest-plot-off-scale');
    assert.deepEqual(errors, [], errors.join('\n'));
  });
});

test('a typed goal (position, roll-pitch-yaw) sets the goal, beside the current pose', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    await page.keyboard.press('g');
    await frames(page);
    await frames(page);
    const now = await state(page);
    // The fields show the goal, and the current pose stands beside them.
    const shownX = Number(await page.textContent('[data-goal-now="x"]'));
    assert.ok(Math.abs(shownX - now.position[0]) < 2e-3, `current x ${shownX} vs ${now.position[0]}`);
    const fieldZ = Number(await page.inputValue('[data-goal-input="z"]'));
    assert.ok(Math.abs(fieldZ - now.goal.position[2]) < 1e-3, `goal z ${fieldZ} vs ${now.goal.position[2]}`);
    const type = async (name, value) => {
      await page.fill(`[data-goal-input="${name}"]`, String(value));
      await page.press(`[data-goal-input="${name}"]`, 'Tab');
      await frames(page);
    };
    await type('x', 0.4);
    await type('y', 0.1);
    await type('z', 0.5);
    await type('roll', 0);
    await type('pitch', 0);
    await type('yaw', 30);
    const goal = (await state(page)).goal;
    for (const [i, v] of [0.4, 0.1, 0.5].entries()) assert.ok(Math.abs(goal.position[i] - v) < 1e-9, `position ${goal.position}`);
    const half = (15 * Math.PI) / 180;
    const [w, x, y, z] = goal.orientation;
    const sign = Math.sign(w) || 1;
    assert.ok([w * sign - Math.cos(half), x * sign, y * sign, z * sign - Math.sin(half)].every((d) => Math.abs(d) < 1e-6),
      `orientation ${goal.orientation} is Rz(30°)`);
    // Typing does not fire shortcuts (g, t, digits stay in the field).
    assert.equal((await state(page)).mode, 'goto');
    // A goal out of reach is refused with a reason, and the goal kept.
    await type('x', 5);
    assert.ok((await page.textContent('[data-reason="goal"]')).length > 0, 'a reason is shown');
    assert.ok(Math.abs((await state(page)).goal.position[0] - 0.4) < 1e-9, 'the goal was kept');
    await page.waitForFunction(() => window.lab.state().time > 2);
    await frames(page);
    await frames(page);
    await screenshot(page, 'honest-typed-goal');
    await elementShot(page, '#panel', 'honest-panel');
    assert.deepEqual(errors, [], errors.join('\n'));
  });
});
