// The Run tab keeps the experiment in view: the scenarios, the handling switch, the lock lights, the torque
// plot and the status strip inside the viewport without scrolling at 1280×800 and at 420 px wide; the tabs
// (Run, Settings, Your code, Method) are a keyboard-accessible tab list whose choice is kept in localStorage.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { labSuite, withLab, frames, screenshot, showTab } from './harness.mjs';

const suite = labSuite();
const EXPERIMENT = ['[data-preset]', '[data-setting="singularityHandling"]', '[data-singularity]', '[data-plot="torque"]', '#hud'];

/** Each selector's elements' boxes that are not wholly inside the viewport (and whether any is missing). */
const outside = (page) => page.evaluate((selectors) => {
  const [w, h] = [window.innerWidth, window.innerHeight];
  const bad = [];
  for (const s of selectors) {
    const all = [...document.querySelectorAll(s)];
    if (all.length === 0) bad.push(`${s}: none`);
    for (const e of all) {
      const r = e.getBoundingClientRect();
      if (r.width === 0 || r.height === 0 || r.top < 0 || r.left < 0 || r.bottom > h + 0.5 || r.right > w + 0.5) {
        bad.push(`${s} at (${r.left.toFixed(0)}, ${r.top.toFixed(0)})–(${r.right.toFixed(0)}, ${r.bottom.toFixed(0)}) in ${w}×${h}`);
      }
    }
  }
  return { bad, scrolled: window.scrollY, presets: document.querySelectorAll('[data-preset]').length };
}, EXPERIMENT);

for (const [width, height] of [[1280, 800], [420, 800]]) {
  test(`at ${width}×${height} the experiment is in view together, on arrival and with a scenario running`, async () => {
    await withLab(suite.browser, suite.server.url, { width, height }, async ({ page, errors }) => {
      let seen = await outside(page);
      assert.equal(seen.presets, 13, 'all 13 scenarios have buttons');
      assert.deepEqual(seen.bad, [], `on arrival (first-visit hint shown): ${seen.bad.join('; ')}`);
      assert.equal(seen.scrolled, 0);
      await screenshot(page, `layout-run-${width}`);
      await page.click('[data-action="dismiss-hint"]');
      await page.waitForSelector('[data-hint]', { state: 'hidden' });
      await page.click('[data-preset="head-lock"]');
      await page.uncheck('[data-setting="singularityBlend"]');
      await page.waitForFunction(() => window.lab.state().time > 1);
      seen = await outside(page);
      assert.deepEqual(seen.bad, [], `running head-lock, blend off, notes shown: ${seen.bad.join('; ')}`);
      await screenshot(page, `layout-run-${width}-head-lock`);
      assert.deepEqual(errors, [], errors.join('\n'));
    });
  });
}

test('the tabs are a tab list: roles, arrow keys, Home and End, one panel shown, kept after a reload', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    const tabs = await page.$$eval('[role="tablist"] [role="tab"]', (all) => all.map((t) => [t.textContent, t.getAttribute('aria-selected'), t.getAttribute('aria-controls')]));
    assert.deepEqual(tabs.map((t) => t[0]), ['Run', 'Settings', 'Your code', 'Method']);
    assert.deepEqual(tabs.map((t) => t[1]), ['true', 'false', 'false', 'false'], 'Run is chosen on a first visit');
    for (const [, , id] of tabs) assert.equal(await page.getAttribute(`#${id}`, 'role'), 'tabpanel');
    const shown = () => page.$$eval('[role="tabpanel"]', (all) => all.filter((p) => !p.hidden).map((p) => p.dataset.tabpanel));
    assert.deepEqual(await shown(), ['run']);
    await page.bringToFront();
    await page.click('[data-tab="settings"]');
    // A click sent in the frame right after the switch to Settings (faster than any person) landed on the
    // body instead of the Run tab in 3 of 10 tries (the cause not found; a layout shift is suspected), so
    // the panel is let settle for two frames first.
    await page.waitForSelector('[data-tabpanel="settings"]:not([hidden])');
    await page.evaluate(() => new Promise((done) => requestAnimationFrame(() => requestAnimationFrame(done))));
    await page.click('[data-tab="run"]');
    await page.waitForSelector('[data-tabpanel="run"]:not([hidden])');
    await page.waitForFunction(() => document.activeElement?.id === 'tab-run');
    await page.keyboard.press('ArrowRight');
    await page.waitForSelector('[data-tabpanel="settings"]:not([hidden])');
    assert.deepEqual(await shown(), ['settings']);
    assert.equal(await page.evaluate(() => document.activeElement.id), 'tab-settings', 'the focus follows');
    assert.ok(await page.isVisible('[data-setting-section]'), 'Settings holds the settings');
    assert.ok(await page.isVisible('[data-setting="kpOp"]'));
    assert.equal(await page.$$eval('[data-setting="singularityHandling"]', (a) => a.length), 1, 'one handling switch');
    await page.keyboard.press('End');
    await page.waitForSelector('[data-tabpanel="method"]:not([hidden])');
    await page.keyboard.press('ArrowRight');
    await page.waitForSelector('[data-tabpanel="run"]:not([hidden])');
    await page.keyboard.press('ArrowLeft');
    await page.waitForSelector('[data-tabpanel="method"]:not([hidden])');
    await page.keyboard.press('ArrowLeft');
    await page.waitForSelector('[data-tabpanel="code"]:not([hidden])');
    assert.ok(await page.isVisible('#code-tab'), 'Your code holds #code-tab');
    assert.match(await page.textContent('#code-tab'), /three functions/);
    // The shortcuts still work with the focus on a tab.
    await page.keyboard.press('2');
    await page.waitForFunction(() => window.lab.state().preset !== null);
    await page.reload();
    await page.waitForFunction(() => document.body.dataset.ready === '1');
    assert.deepEqual(await shown(), ['code'], 'the chosen tab is kept');
    await showTab(page, 'run');
    assert.deepEqual(errors, [], errors.join('\n'));
  });
});
