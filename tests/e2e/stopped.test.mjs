// Pins that the page never dies silently: an exception in the frame loop, a lost WebGL2 context or a page
// not ready within 10 s shows a message over the view with a Reload button and "Stopped" in the status
// line; a hidden tab resumes without catching up on the time away; and an edit of the URL hash right after
// load is never overwritten by the page's own hash write. (The lost WebGPU device is in webgpu.test.mjs.)
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { labSuite, withLab, screenshot, frames } from './harness.mjs';

const suite = labSuite();

/** The failure overlay's text and whether it is shown, the status line, and the lab's time. */
const failure = (page) => page.evaluate(() => ({
  shown: !document.querySelector('[data-failure]').hidden,
  text: document.getElementById('failure-text').textContent,
  status: document.getElementById('status').textContent,
  reload: !!document.querySelector('[data-failure] button') && !document.querySelector('[data-failure] button').hidden,
}));

/** Whether the overlay lies over the view. */
const overView = (page) => page.evaluate(() => {
  const box = document.querySelector('[data-failure]').getBoundingClientRect();
  const view = document.querySelector('#view').getBoundingClientRect();
  return box.width > 100 && box.left >= view.left && box.right <= view.right && box.top >= view.top && box.bottom <= view.bottom;
});

test('an exception in the frame loop stops the page with a message over the view and a reload button', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    assert.equal((await failure(page)).shown, false, 'no failure message while the page runs');
    await page.evaluate(() => {
      window.labView.view.frame = () => {
        throw new Error('injected fault');
      };
    });
    await page.waitForSelector('[data-failure]:not([hidden])', { timeout: 5000 });
    const f = await failure(page);
    assert.match(f.text, /frame loop failed: injected fault/);
    assert.match(f.status, /stopped/i);
    assert.equal(f.reload, true);
    assert.equal(await overView(page), true, 'the message lies over the view');
    await screenshot(page, 'stopped-frame-loop');
    // The loop has ended: the lab's time stands still.
    const t0 = await page.evaluate(() => window.lab.state().time);
    await page.waitForTimeout(300);
    assert.equal(await page.evaluate(() => window.lab.state().time), t0, 'the lab kept stepping after the failure');
    // Reload brings the page back.
    await Promise.all([page.waitForEvent('load'), page.click('[data-failure] button')]);
    await page.waitForFunction(() => document.body.dataset.ready === '1', null, { timeout: 60_000 });
    assert.equal((await failure(page)).shown, false, 'the reloaded page runs');
    assert.deepEqual(errors.filter((e) => !/injected fault/.test(e)), [], errors.join('\n'));
  });
});

test('a lost WebGL2 context stops the page with a message', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page }) => {
    assert.equal(await page.evaluate(() => window.labView.backend), 'webgl2');
    const lost = await page.evaluate(() => {
      const gl = document.getElementById('view').getContext('webgl2');
      const ext = gl && gl.getExtension('WEBGL_lose_context');
      if (!ext) return false;
      ext.loseContext();
      return true;
    });
    assert.equal(lost, true, 'WEBGL_lose_context is available');
    await page.waitForSelector('[data-failure]:not([hidden])', { timeout: 5000 });
    const f = await failure(page);
    assert.match(f.text, /WebGL2 context was lost/);
    assert.match(f.status, /stopped/i);
    await screenshot(page, 'stopped-webgl-lost');
  });
});

test('a page not ready within 10 s says so over the view, and the message goes once it is ready', async () => {
  const page = await suite.browser.newPage({ viewport: { width: 1280, height: 800 } });
  try {
    // The page's clock is Playwright's, moved on by hand instead of waiting 10 s out (it also runs on by
    // itself), from a known start: the page's 10 s begin at or after it.
    const start = Date.parse('2026-12-16T00:00:00Z');
    await page.clock.install({ time: start });
    // Hold the wasm module back until released: the page cannot be ready before.
    let release;
    const held = new Promise((r) => { release = r; });
    let requested;
    const asked = new Promise((r) => { requested = r; });
    await page.route(/\/puma_lab_bg\.wasm(\?|$)/, async (route) => {
      requested();
      await held;
      await route.continue();
    });
    await page.goto(suite.server.url);
    await asked;
    const elapsed = await page.evaluate((t) => Date.now() - t, start);
    await page.clock.fastForward(Math.max(0, 9000 - elapsed));
    assert.equal((await failure(page)).shown, false, `a message after ${Math.max(9000, elapsed)} ms, before 10 s`);
    await page.clock.fastForward(1000 + elapsed);
    await page.waitForSelector('[data-failure]:not([hidden])', { timeout: 5000 });
    const f = await failure(page);
    assert.match(f.text, /not ready after 10 s \(still loading the simulation module\)/);
    assert.match(f.status, /stopped/i);
    assert.equal(await overView(page), true);
    await screenshot(page, 'stopped-not-ready');
    release();
    await page.waitForFunction(() => document.body.dataset.ready === '1', null, { timeout: 60_000 });
    await page.waitForSelector('[data-failure]', { state: 'hidden', timeout: 5000 });
    assert.match((await failure(page)).status, /Rendering with/);
  } finally {
    await page.close();
  }
});

test('a hidden tab steps nothing and resumes without catching up on the time away', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page }) => {
    await page.evaluate(() => { window.lab.setMode('float'); });
    const setHidden = (hidden) => page.evaluate((h) => {
      Object.defineProperty(document, 'visibilityState', { configurable: true, get: () => (h ? 'hidden' : 'visible') });
      Object.defineProperty(document, 'hidden', { configurable: true, get: () => h });
      document.dispatchEvent(new Event('visibilitychange'));
    }, hidden);
    await setHidden(true);
    await frames(page);
    const t0 = await page.evaluate(() => window.lab.state().time);
    await page.waitForTimeout(1500);
    const t1 = await page.evaluate(() => window.lab.state().time);
    assert.ok(t1 - t0 < 1e-9, `a hidden tab stepped ${t1 - t0} s`);
    // Back: the first frames step a frame's worth, not the 1.5 s away.
    const times = await page.evaluate(async () => {
      Object.defineProperty(document, 'visibilityState', { configurable: true, get: () => 'visible' });
      Object.defineProperty(document, 'hidden', { configurable: true, get: () => false });
      const before = window.lab.state().time;
      document.dispatchEvent(new Event('visibilitychange'));
      await new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
      return { before, after: window.lab.state().time };
    });
    const stepped = times.after - times.before;
    assert.ok(stepped > 0, 'the lab runs again');
    assert.ok(stepped <= 0.2, `the first frames back stepped ${stepped.toFixed(3)} s (at most two frames of 0.1 s)`);
  });
});

test('an edit of the URL hash right after load is applied, never overwritten by the page\'s own write', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page }) => {
    let applied = 0;
    for (let n = 0; n < 10; n++) {
      const vMax = (0.21 + n / 100).toFixed(2);
      await page.evaluate((v) => { location.hash = `#mode=goto&vMax=${v}`; }, vMax);
      await page.waitForFunction((v) => window.lab.settings().vMax === Number(v), vMax, { timeout: 5000 })
        .then(() => { applied++; }, () => {});
      await page.reload();
      await page.waitForFunction(() => document.body.dataset.ready === '1', null, { timeout: 60_000 });
    }
    assert.equal(applied, 10, `${applied} of 10 hash edits right after load were applied`);
    // Without its hashchange event at all (a frame may come before it), an edit is still seen.
    await page.evaluate(() => {
      window.addEventListener('hashchange', (e) => e.stopImmediatePropagation(), { capture: true });
      location.hash = '#mode=njgoto&vMax=0.5';
    });
    await page.waitForFunction(() => window.lab.settings().vMax === 0.5 && window.lab.state().mode === 'njgoto', null, { timeout: 5000 });
    await frames(page);
    await frames(page);
    assert.match(await page.evaluate(() => location.hash), /vMax=0\.5/, 'the page kept the edit in its link');
  });
});
