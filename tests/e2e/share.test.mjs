// "Share this moment": the link holds the state on screen (q, q̇, t, mode, goals, settings, scenario, A/B)
// and a fresh page opened on it shows that same state, paused; the address bar's own link says it restarts
// the scenario.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { labSuite, withLab, frames, screenshot } from './harness.mjs';

const suite = labSuite();
const state = (page) => page.evaluate(() => window.lab.state());

test('a moment link opened in a fresh page shows the sender\'s state at the moment of sharing', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    await page.uncheck('[data-setting="singularityBlend"]');
    await page.click('[data-preset="head-lock"]');
    await page.check('[data-compare]');
    await page.waitForFunction(() => window.lab.state().time > 0.6);
    await page.evaluate(() => window.lab.setGoal({ position: [0.31, 0.27, 0.52] }));
    await page.waitForFunction(() => window.lab.state().time > 0.9);
    assert.match(await page.textContent('[data-tabpanel="run"]'), /restarts the loaded scenario/, 'the page says what the address bar does');
    await page.click('[data-action="share-moment"]');
    await page.waitForFunction(() => document.querySelector('[data-share-link]').value.includes('&q='));
    assert.equal(await page.getAttribute('[data-action="pause"]', 'aria-pressed'), 'true', 'sharing pauses');
    const url = await page.inputValue('[data-share-link]');
    const sent = await state(page);
    const settings = await page.evaluate(() => window.lab.settings());
    assert.ok(sent.time > 0.9, `shared mid-run (t = ${sent.time})`);
    await withLab(suite.browser, url, {}, async ({ page: other, errors: otherErrors }) => {
      await frames(other);
      const got = await state(other);
      for (let i = 0; i < 6; i++) {
        assert.ok(Math.abs(got.q[i] - sent.q[i]) < 1e-9, `q${i + 1}: ${got.q[i]} vs ${sent.q[i]}`);
        assert.ok(Math.abs(got.dq[i] - sent.dq[i]) < 1e-9, `q̇${i + 1}`);
      }
      assert.equal(got.time, sent.time, 't');
      assert.equal(got.mode, sent.mode);
      assert.equal(got.preset, 'head-lock', 'the scenario is named');
      for (let i = 0; i < 3; i++) assert.ok(Math.abs(got.goal.position[i] - sent.goal.position[i]) < 1e-12, 'the goal');
      assert.deepEqual(await other.evaluate(() => window.lab.settings()), settings, 'the settings');
      assert.equal(await other.isChecked('[data-compare]'), true, 'A/B');
      assert.equal(await other.getAttribute('[data-action="pause"]', 'aria-pressed'), 'true', 'it opens paused');
      await screenshot(other, 'share-moment-opened');
      assert.deepEqual(otherErrors, [], otherErrors.join('\n'));
    });
    assert.deepEqual(errors, [], errors.join('\n'));
  });
});
