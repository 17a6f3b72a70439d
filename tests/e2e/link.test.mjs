// Shareable links: the page writes its settings, mode, goal and preset into the URL hash; a reload (or a
// shared link) restores them; a malformed link restores what it can and says, as text, what it dropped.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { labSuite, withLab, frames, screenshot, reveal } from './harness.mjs';

const suite = labSuite();
const ready = (page) => page.waitForFunction(() => document.body.dataset.ready === '1', null, { timeout: 60_000 });

test('the URL hash restores settings, mode, preset and goal after a reload', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    await reveal(page, '[data-setting="kpOp"]');
    await page.fill('[data-setting="kpOp"]', '300');
    await page.press('[data-setting="kpOp"]', 'Enter');
    await reveal(page, '[data-setting="torqueLimit"]');
    await page.check('[data-setting="torqueLimit"]');
    await page.click('[data-preset="ready-all-three"]');
    await page.waitForFunction(() => location.hash.includes('preset=ready-all-three') && location.hash.includes('kpOp=300'));
    const goal = await page.evaluate(() => window.lab.state().goal);
    const hash = await page.evaluate(() => location.hash);
    assert.ok(hash.includes('torqueLimit=1') && hash.includes('mode=goto'), hash);
    await page.reload();
    await ready(page);
    const s = await page.evaluate(() => window.lab.settings());
    assert.deepEqual(s.kpOp, Array(6).fill(300));
    assert.equal(s.torqueLimit, true);
    const state = await page.evaluate(() => window.lab.state());
    assert.equal(state.mode, 'goto');
    assert.deepEqual(state.goal.position, goal.position, 'the preset goal, exactly');
    assert.ok(state.time < 2, `restarted from the preset's start (t = ${state.time} s)`);
    // The panel shows the restored values, and no notice.
    assert.equal(await page.inputValue('[data-setting="kpOp"]'), '300');
    assert.equal(await page.isChecked('[data-setting="torqueLimit"]'), true);
    assert.equal(await page.isHidden('#notice'), true);
    // A goal dragged or set by a script is in the link too, and comes back.
    await page.evaluate(() => window.lab.setGoal({ position: [0.3, 0.25, 0.5] }));
    await page.waitForFunction(() => location.hash.includes('goal=0.3,0.25,0.5'));
    await page.reload();
    await ready(page);
    assert.deepEqual((await page.evaluate(() => window.lab.state().goal)).position, [0.3, 0.25, 0.5]);
    assert.deepEqual(errors, [], errors.join('\n'));
  });
});

test('a malformed hash falls back to the defaults with a visible notice, never injected as HTML', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    const bad = '#kpOp=abc&mode=fly&vMax=0.3&servoRate=99999&' + encodeURIComponent('<img src=x onerror=window.pwned=1>') + '=1';
    // Opened as a shared link is: a fresh load (not a hash change on the open page).
    await page.goto('about:blank');
    await page.goto(suite.server.url + bad);
    await ready(page);
    await frames(page);
    const s = await page.evaluate(() => window.lab.settings());
    assert.deepEqual(s.kpOp, Array(6).fill(400), 'kpOp stays at its default');
    assert.equal(s.servoRate, 1000, 'servoRate stays at its default');
    assert.equal(s.vMax, 0.3, 'the valid entry is used');
    assert.equal(await page.evaluate(() => window.lab.state().mode), 'jhold');
    assert.equal(await page.isVisible('#notice'), true, 'the notice shows');
    const text = await page.textContent('#notice-text');
    for (const part of ['kpOp=abc', 'mode=fly', 'servoRate=99999', '<img']) assert.ok(text.includes(part), `notice names ${part}: ${text}`);
    assert.equal(await page.evaluate(() => document.querySelectorAll('#notice img').length), 0, 'no element injected');
    assert.equal(await page.evaluate(() => window.pwned), undefined);
    await screenshot(page, 'link-malformed-notice');
    await page.click('#notice-close');
    assert.equal(await page.isHidden('#notice'), true, 'the notice can be dismissed');
    // The link now holds what the lab runs with, and the bad parts are gone.
    await page.waitForFunction(() => !location.hash.includes('abc'));
    assert.ok((await page.evaluate(() => location.hash)).includes('vMax=0.3'));
    // Editing the hash of the open page applies it too.
    await page.evaluate(() => { location.hash = '#mode=goto&vMax=0.4'; });
    await page.waitForFunction(() => window.lab.settings().vMax === 0.4 && window.lab.state().mode === 'goto', null, { timeout: 5000 });
    assert.equal(await page.isHidden('#notice'), true, 'a clean hash shows no notice');
    assert.deepEqual(errors, [], errors.join('\n'));
  });
});
