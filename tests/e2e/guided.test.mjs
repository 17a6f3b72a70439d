// The lab steps on the Run tab tick themselves as the student does the exercise (kept across a reload),
// with a first-visit hint; every mode button and switch has a tooltip; the legend names the view's glyphs;
// the newcomer review's leftovers: the lights keep a "was lit" latch, a red bar names its joint and by how
// much, blend off says it is the handout's hard switching, R restarts the scenario, all 13 scenarios have
// keys, and the joint-goal sliders speak degrees.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { labSuite, withLab, frames, screenshot } from './harness.mjs';

const suite = labSuite();
const state = (page) => page.evaluate(() => window.lab.state());
const done = (page) => page.$$eval('[data-step]', (all) => all.map((s) => s.dataset.done === 'true'));
const waitStep = (page, n) => page.waitForSelector(`[data-step="${n}"][data-done="true"]`, { timeout: 30_000 });
const current = (page) => page.$eval('[data-step][data-current="true"]', (s) => Number(s.dataset.step)).catch(() => null);

test('the checklist ticks itself step by step, keeps its ticks, and hints on the first visit', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    assert.ok(await page.isVisible('[data-hint]'), 'a first-visit hint');
    assert.deepEqual(await done(page), [false, false, false, false, false, false]);
    assert.equal(await current(page), 1);
    await screenshot(page, 'guided-0-arrival');
    // 1 and 2: a lock scenario, its light and n′.
    await page.click('[data-preset="head-lock"]');
    await waitStep(page, 1);
    assert.ok(await page.isHidden('[data-hint]'), 'the hint goes once step 1 is done');
    await waitStep(page, 2);
    assert.equal(await page.getAttribute('[data-singularity="head"]', 'data-was-lit'), 'true', 'the head light was lit');
    await screenshot(page, 'guided-2-lock-watched');
    assert.deepEqual(await done(page), [true, true, false, false, false, false]);
    // 3: handling off, the basic test fails.
    await page.uncheck('[data-setting="singularityHandling"]');
    await page.click('[data-preset="head-lock"]');
    await waitStep(page, 3);
    assert.ok((await state(page)).torqueRatioPeak > 1, 'it failed');
    // The text as the bar first shows it, read in the page in the same frame (the bar is cleared again
    // once the torque is back within the limit, which a second round trip can see on a loaded machine).
    const over = await page.waitForFunction(() => document.querySelector('[data-torque-over]').textContent || false);
    assert.match(await over.jsonValue(), /^joint \d over its limit: \d+\.\d\d× \(/m, 'the red bar names its joint');
    await screenshot(page, 'guided-3-handling-off');
    // 4: on again, it passes.
    await page.check('[data-setting="singularityHandling"]');
    await page.click('[data-preset="head-lock"]');
    await waitStep(page, 4);
    assert.ok((await state(page)).torqueRatioPeak <= 1);
    await screenshot(page, 'guided-4-handling-on');
    // 5: blend off, with the line that says what it is.
    await page.uncheck('[data-setting="singularityBlend"]');
    await page.waitForSelector('[data-blend-note]:not([hidden])');
    assert.match(await page.textContent('[data-blend-note]'), /hard switching/);
    await page.click('[data-preset="head-lock"]');
    await waitStep(page, 5);
    await screenshot(page, 'guided-5-blend-off');
    assert.equal(await current(page), 6);
    // 6 cannot tick without code; its link opens the Your code tab.
    await page.click('[data-action="open-code-tab"]');
    await page.waitForSelector('[data-tabpanel="code"]:not([hidden])');
    // The ticks survive a reload; "Start over" clears them.
    await page.reload();
    await page.waitForFunction(() => document.body.dataset.ready === '1');
    await page.click('[data-tab="run"]');
    assert.deepEqual(await done(page), [true, true, true, true, true, false], 'kept in localStorage');
    assert.ok(await page.isHidden('[data-hint]'));
    await page.click('[data-action="steps-start-over"]');
    await page.waitForFunction(() => document.querySelector('[data-step="1"]').dataset.done === 'false');
    await page.waitForTimeout(500);
    assert.deepEqual(await done(page), [false, false, false, false, false, false], 'the run on screen ticks nothing again');
    await page.click('[data-preset="elbow-lock-near"]');
    await waitStep(page, 1);
    assert.deepEqual(errors, [], errors.join('\n'));
  });
});

test('every mode button and switch explains itself; the legend names every glyph of the view', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    const modes = await page.$$eval('[data-mode]', (all) => all.map((b) => [b.dataset.mode, b.title]));
    assert.equal(modes.length, 10);
    for (const [mode, title] of modes) assert.ok(title.startsWith(`${mode}:`) && title.length > 30, `${mode}: ${title}`);
    assert.match(modes.find(([m]) => m === 'njgoto')[1], /no decoupling/);
    const flags = await page.$$eval('input[type="checkbox"][data-setting], [data-setting]:not([data-setting*="."])', (all) => all.map((i) => [i.dataset.setting, i.title]));
    for (const [name, title] of flags) assert.ok(title.length > 20, `${name} has a tooltip: ${title}`);
    // The accessible description is the tooltip.
    const client = await page.context().newCDPSession(page);
    const { nodes } = await client.send('Accessibility.getFullAXTree');
    const handling = nodes.find((n) => n.name?.value === 'Singularity handling' && n.role?.value === 'checkbox');
    assert.match(handling?.description?.value ?? '', /OpDynamics/, 'described');
    const legend = await page.$$eval('[data-legend] li', (all) => all.map((li) => li.textContent));
    for (const word of ['magenta', 'orange', 'cyan', 'gizmo', 'trail', 'A/B', 'joint goal']) {
      assert.ok(legend.some((t) => t.includes(word)), `the legend names ${word}: ${legend.join(' | ')}`);
    }
    const sliders = await page.$$eval('[data-joint-goal]', (all) => all.map((s) => [s.getAttribute('aria-label'), s.getAttribute('aria-valuetext')]));
    for (const [label, text] of sliders) {
      assert.match(label, /\[°\]/);
      assert.match(text, /^-?\d+\.\d°$/);
    }
    assert.deepEqual(errors, [], errors.join('\n'));
  });
});

test('R restarts the loaded scenario; 1 – 9, 0 and Shift + 1 – 3 reach all 13; the help lists them', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    const names = await page.evaluate(() => window.lab.constructor.presets().map((p) => p.name));
    assert.equal(names.length, 13);
    const keys = ['1', '2', '3', '4', '5', '6', '7', '8', '9', '0', 'Shift+1', 'Shift+2', 'Shift+3'];
    for (const [i, key] of keys.entries()) {
      await page.keyboard.press(key);
      await frames(page);
      assert.equal((await state(page)).preset, names[i], `${key} loads ${names[i]}`);
    }
    await page.waitForFunction(() => window.lab.state().time > 0.5);
    await page.keyboard.press(' ');
    await page.waitForSelector('[data-action="pause"][aria-pressed="true"]');
    await page.keyboard.press('r');
    await page.waitForFunction(() => window.lab.state().time < 0.5);
    const s = await state(page);
    assert.equal(s.preset, names[12], 'R keeps the scenario');
    assert.equal(s.time, 0, 'and restarts it (paused at its start)');
    await page.keyboard.press('?');
    const help = await page.textContent('#help');
    assert.match(help, /Shift \+ 1 – 3/);
    assert.match(help, /restart the loaded scenario/);
    assert.deepEqual(errors, [], errors.join('\n'));
  });
});

test('a lock light lit for a moment keeps a dim latch until the lab restarts', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    await page.click('[data-preset="wrist-lock"]');
    await page.waitForSelector('[data-singularity="wrist"][data-active="false"][data-was-lit="true"]', { timeout: 20_000 });
    const colour = await page.$eval('[data-singularity="wrist"]', (e) => getComputedStyle(e).borderColor);
    assert.notEqual(colour, 'rgb(44, 54, 68)', 'the latch shows in the lock colour');
    await page.click('[data-preset="far-from-singular"]');
    await page.waitForSelector('[data-singularity="wrist"][data-was-lit="false"]');
    assert.deepEqual(errors, [], errors.join('\n'));
  });
});
