// What a newcomer's review of the page found, kept fixed: the status strip names the law(s) the peak since
// the reset came from; in A/B each arm's line is coloured by its own verdict; a refused or empty typed goal
// puts the kept goal back in the fields; the plot's off-scale note is short; the help overlay fits the
// window and is opaque; the loaded scenario is marked and named.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { labSuite, withLab, frames, screenshot, elementShot, reveal } from './harness.mjs';

const suite = labSuite();
const state = (page) => page.evaluate(() => window.lab.state());
const strip = (page) => page.textContent('.hud-torque');
const stripMatches = (page, pattern) => page.waitForFunction(
  (source) => new RegExp(source).test(document.querySelector('.hud-torque').textContent), pattern.source, { timeout: 10_000 });

test('the status strip names the law(s) the peak since the reset came from; the plot notes it off scale, short', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    // Handling off from the preset's start, so that the plain law alone produces the peak.
    await reveal(page, '[data-setting="singularityHandling"]');
    await page.uncheck('[data-setting="singularityHandling"]');
    await page.click('[data-preset="approach-past-head"]');
    await page.waitForFunction(() => window.lab.state().diverged, null, { timeout: 30_000 });
    await stripMatches(page, /stopped/);
    assert.match(await strip(page), /^handling off: peak \|τ\|\/limit [\d.]+ · over the limit: the basic test fails · stopped$/);
    // Ticking handling back on after the divergence: the peak is still the plain law's, and the strip says so.
    await reveal(page, '[data-setting="singularityHandling"]');
    await page.check('[data-setting="singularityHandling"]');
    await stripMatches(page, /now handling on/);
    const after = await strip(page);
    assert.match(after, /^since reset, under handling off \(now handling on\): peak \|τ\|\/limit [\d.]+ · over the limit/, after);
    assert.doesNotMatch(after, /^handling on:/, after);
    // The off-scale note: a short number and the unit, not "8.713e0".
    await page.waitForFunction(() => document.querySelector('#plots').dataset.torqueOffScale === 'true', null, { timeout: 5000 });
    const note = await page.getAttribute('#plots', 'data-torque-off-scale-note');
    assert.match(note, /^off scale, max (\d{1,2}\.\d\d|\d{3,4}|\d\.\de\d+)×$/, note);
    const peak = (await state(page)).torqueRatioPeak;
    const shown = Number(note.replace(/^off scale, max /, '').replace('×', ''));
    assert.ok(Math.abs(shown - peak) / peak < 0.06, `the note ${note} says about the peak ${peak} (the plot keeps the largest sample)`);
    await screenshot(page, 'review-strip-after-divergence');
    await elementShot(page, '#plots', 'review-plot-off-scale');
    // After a reset the strip names the law it runs again.
    await page.click('[data-action="reset"]');
    await stripMatches(page, /^handling on: peak/);
    // Unticking mid-run: the peak since the reset came from both laws.
    await page.waitForFunction(() => window.lab.state().time > 0.2);
    await reveal(page, '[data-setting="singularityHandling"]');
    await page.uncheck('[data-setting="singularityHandling"]');
    await stripMatches(page, /^since reset, under handling on and off: peak/);
    assert.deepEqual(errors, [], errors.join('\n'));
  });
});

test('in A/B each arm\'s line of the status strip is coloured by its own verdict', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    await page.check('[data-compare]');
    await page.click('[data-preset="ready-all-three"]');
    await page.waitForSelector('.hud-arm[data-arm="red"][data-over="true"]', { timeout: 30_000 });
    assert.equal(await page.getAttribute('.hud-arm[data-arm="solid"]', 'data-over'), 'false', 'the solid arm (handling on) passes');
    assert.match(await strip(page), /^solid, handling on: .*\nred, handling off: .*over the limit/);
    const colours = await page.evaluate(() => ['solid', 'red'].map((arm) =>
      getComputedStyle(document.querySelector(`.hud-arm[data-arm="${arm}"]`)).color));
    assert.notEqual(colours[0], colours[1], `the passing arm is not red: ${colours}`);
    assert.equal(colours[1], 'rgb(255, 138, 128)', 'the failing arm is red');
    await elementShot(page, '#hud', 'review-hud-ab');
    assert.deepEqual(errors, [], errors.join('\n'));
  });
});

test('a refused or emptied goal field shows the kept goal again, with the reason', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    await page.keyboard.press('g');
    await frames(page);
    await frames(page);
    const kept = (await state(page)).goal.position[0];
    const field = '[data-goal-input="x"]';
    await page.fill(field, '5');
    await page.press(field, 'Enter');
    await frames(page);
    assert.match(await page.textContent('[data-reason="goal"]'), /out of range/, 'the reason is shown');
    assert.ok(Math.abs(Number(await page.inputValue(field)) - kept) < 1e-3, `the field shows the kept x ${kept}`);
    assert.equal((await state(page)).goal.position[0], kept, 'the goal was kept');
    await page.fill(field, '');
    await page.press(field, 'Enter');
    await frames(page);
    assert.match(await page.textContent('[data-reason="goal"]'), /x is empty/, 'an empty field is refused with a message');
    assert.ok(Math.abs(Number(await page.inputValue(field)) - kept) < 1e-3, 'and shows the kept x again');
    assert.notEqual(await page.inputValue(field), '');
    await elementShot(page, '[data-reason="goal"]', 'review-goal-refused');
    // An accepted value clears the reason.
    await page.fill(field, String(kept + 0.01));
    await page.press(field, 'Enter');
    await frames(page);
    assert.equal(await page.textContent('[data-reason="goal"]'), '');
    assert.deepEqual(errors, [], errors.join('\n'));
  });
});

for (const [width, height] of [[1280, 800], [420, 800]]) {
  test(`the help overlay fits the window at ${width}×${height} (its Close button in sight) and is opaque`, async () => {
    await withLab(suite.browser, suite.server.url, { width, height }, async ({ page, errors }) => {
      await page.keyboard.press('?');
      await frames(page);
      const box = await page.evaluate(() => {
        const help = document.querySelector('#help').getBoundingClientRect();
        const close = document.querySelector('[data-action="close-help"]').getBoundingClientRect();
        return { help: [help.left, help.top, help.right, help.bottom], close: [close.left, close.top, close.right, close.bottom],
          background: getComputedStyle(document.querySelector('#help')).backgroundColor };
      });
      const [l, t, r, b] = box.help;
      assert.ok(l >= 0 && t >= 0 && r <= width && b <= height, `the overlay lies in the window: ${box.help}`);
      const [cl, ct, cr, cb] = box.close;
      assert.ok(cl >= l && ct >= t && cr <= r && cb <= b, `the Close button is in sight unscrolled: ${box.close} in ${box.help}`);
      assert.match(box.background, /^rgb\(/, `an opaque background: ${box.background}`);
      await screenshot(page, `review-help-${width}`);
      await page.click('[data-action="close-help"]');
      await frames(page);
      assert.equal(await page.isHidden('#help'), true);
      assert.deepEqual(errors, [], errors.join('\n'));
    });
  });
}

test('the loaded scenario\'s button is pressed and the status strip names it, until a reset', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    const pressed = () => page.evaluate(() =>
      [...document.querySelectorAll('[data-preset]')].filter((b) => b.getAttribute('aria-pressed') === 'true').map((b) => b.dataset.preset));
    await frames(page);
    assert.deepEqual(await pressed(), []);
    await page.click('[data-preset="elbow-lock-near"]');
    await frames(page);
    await frames(page);
    assert.deepEqual(await pressed(), ['elbow-lock-near']);
    assert.equal((await state(page)).preset, 'elbow-lock-near');
    await page.waitForFunction(() => /scenario elbow-lock-near/.test(document.querySelector('.hud-line').textContent));
    const style = await page.evaluate(() => {
      const on = getComputedStyle(document.querySelector('[data-preset="elbow-lock-near"]'));
      const off = getComputedStyle(document.querySelector('[data-preset="ready-all-three"]'));
      return [on.backgroundColor, off.backgroundColor];
    });
    assert.notEqual(style[0], style[1], 'the pressed button looks pressed');
    await screenshot(page, 'review-scenario-1280');
    await page.setViewportSize({ width: 420, height: 800 });
    await frames(page);
    await page.locator('[data-preset="elbow-lock-near"]').scrollIntoViewIfNeeded();
    await elementShot(page, '[data-preset="elbow-lock-near"] >> xpath=..', 'review-scenario-buttons-420');
    await page.evaluate(() => window.scrollTo(0, 0));
    await screenshot(page, 'review-scenario-420');
    await page.click('[data-action="reset"]');
    await frames(page);
    await frames(page);
    assert.deepEqual(await pressed(), [], 'a reset clears it');
    await page.waitForFunction(() => !/scenario/.test(document.querySelector('.hud-line').textContent));
    assert.deepEqual(errors, [], errors.join('\n'));
  });
});
