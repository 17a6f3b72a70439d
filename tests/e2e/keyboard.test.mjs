// Keyboard and reach: the shortcuts for pause, step, reset and the common modes, the help overlay that
// lists them, an accessible name on every control, and a usable page at 1280×800 and on a narrow window.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { labSuite, withLab, frames, screenshot, reveal } from './harness.mjs';

const suite = labSuite();
const time = (page) => page.evaluate(() => window.lab.state().time);

test('shortcuts pause, step, reset, switch modes and load scenarios; not while typing in a field', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    await page.locator('#view').focus().catch(() => {});
    await page.keyboard.press(' ');
    await frames(page);
    assert.equal(await page.getAttribute('[data-action="pause"]', 'aria-pressed'), 'true', 'paused by Space');
    const t0 = await time(page);
    await page.waitForTimeout(300);
    assert.equal(await time(page), t0, 'time stands still while paused');
    await page.keyboard.press('.');
    await frames(page);
    const dt = (await time(page)) - t0;
    assert.ok(Math.abs(dt - 0.001) < 1e-9, `one tick stepped: ${dt}`);
    await page.keyboard.press(' ');
    await frames(page);
    assert.equal(await page.getAttribute('[data-action="pause"]', 'aria-pressed'), 'false', 'running again');
    for (const [key, mode] of [['g', 'goto'], ['t', 'track'], ['j', 'jgoto'], ['h', 'hold'], ['f', 'float']]) {
      await page.keyboard.press(key);
      await frames(page);
      assert.equal(await page.evaluate(() => window.lab.state().mode), mode, `key ${key}`);
    }
    await page.keyboard.press('2');
    await frames(page);
    const second = await page.evaluate(() => window.lab.constructor.presets()[1]);
    const loaded = await page.evaluate(() => window.lab.state());
    assert.equal(loaded.preset, second.name, `key 2 loads ${second.name}`);
    assert.ok(loaded.time < 1, `from its start (t = ${loaded.time} s)`);
    await page.waitForFunction(() => window.lab.state().time > 0.3);
    // Back under 0.3 s: the first frame after the key resets to 0 and steps at most 0.1 s. The time is
    // watched in the page, every frame from before the key on: the lab runs on in real time, so a check
    // sent after the key could come too late on a loaded machine (the time would be past 0.3 s again).
    await page.evaluate(() => {
      window.resetSeen = false;
      const watch = () => {
        if (window.lab.state().time < 0.3) window.resetSeen = true;
        else requestAnimationFrame(watch);
      };
      requestAnimationFrame(watch);
    });
    await page.keyboard.press('r');
    await page.waitForFunction(() => window.resetSeen, null, { timeout: 5000 })
      .catch(() => assert.fail('R resets'));
    // Typing in a field does not trigger shortcuts.
    await page.keyboard.press('f');
    await frames(page);
    await reveal(page, '[data-setting="vMax"]');
    await page.click('[data-setting="vMax"]');
    await page.keyboard.press('g');
    await frames(page);
    assert.equal(await page.evaluate(() => window.lab.state().mode), 'float', 'typing g in a field is not a shortcut');
    assert.deepEqual(errors, [], errors.join('\n'));
  });
});

test('? shows the help overlay listing the shortcuts; Esc and its button close it', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    assert.equal(await page.isHidden('#help'), true);
    await page.keyboard.press('?');
    await frames(page);
    assert.equal(await page.isVisible('#help'), true, '? opens the help');
    const text = await page.textContent('#help');
    for (const part of ['Space', 'pause', 'step', 'reset', 'goto', 'Esc', 'Doing the lab', 'A/B']) assert.ok(text.includes(part), `help lists ${part}`);
    await screenshot(page, 'keyboard-help');
    await page.keyboard.press('Escape');
    await frames(page);
    assert.equal(await page.isHidden('#help'), true, 'Esc closes it');
    await page.click('#help-button');
    await frames(page);
    assert.equal(await page.isVisible('#help'), true, 'the ? button opens it');
    await page.click('[data-action="close-help"]');
    await frames(page);
    assert.equal(await page.isHidden('#help'), true, 'its Close button closes it');
    assert.deepEqual(errors, [], errors.join('\n'));
  });
});

test('every control has an accessible name', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    const unnamed = await page.evaluate(() => {
      const name = (e) => {
        if (e.getAttribute('aria-label')) return e.getAttribute('aria-label');
        const by = e.getAttribute('aria-labelledby');
        if (by) return by.split(' ').map((id) => document.getElementById(id)?.textContent ?? '').join(' ');
        if (e.labels && e.labels.length) return [...e.labels].map((l) => l.textContent).join(' ');
        return e.textContent;
      };
      return [...document.querySelectorAll('button, input, select, textarea, canvas, [role="meter"], [role="dialog"]')]
        .filter((e) => !(name(e) || '').trim())
        .map((e) => e.outerHTML.slice(0, 120));
    });
    assert.deepEqual(unnamed, [], `controls without an accessible name:\n${unnamed.join('\n')}`);
    assert.deepEqual(errors, [], errors.join('\n'));
  });
});

test('usable at 1280×800 and on a narrow window, where the panel goes below the view', async () => {
  await withLab(suite.browser, suite.server.url, { width: 1280, height: 800 }, async ({ page, errors }) => {
    const view = await page.locator('#view').boundingBox();
    const panel = await page.locator('#panel').boundingBox();
    assert.ok(view.width > 700 && view.height > 600, `view ${view.width}×${view.height}`);
    assert.ok(panel.x >= view.x + view.width - 1 && panel.width >= 300, 'panel beside the view');
    await screenshot(page, 'layout-1280x800');
    await page.setViewportSize({ width: 420, height: 860 });
    await page.waitForTimeout(400);
    const narrowView = await page.locator('#view').boundingBox();
    const narrowPanel = await page.locator('#panel').boundingBox();
    assert.ok(narrowView.width >= 400 && narrowView.height >= 250, `narrow view ${narrowView.width}×${narrowView.height}`);
    assert.ok(narrowPanel.y >= narrowView.y + narrowView.height - 1, 'the panel goes below the view');
    assert.ok(narrowPanel.width >= 400, `narrow panel ${narrowPanel.width} wide`);
    // Nothing overflows sideways, and the mode buttons are still reachable and work.
    const overflow = await page.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
    assert.ok(overflow <= 0, `page overflows sideways by ${overflow} px`);
    await page.click('[data-mode="goto"]');
    await frames(page);
    assert.equal(await page.evaluate(() => window.lab.state().mode), 'goto');
    await screenshot(page, 'layout-narrow-420');
    assert.deepEqual(errors, [], errors.join('\n'));
  });
});

test('the panel collapses to give the view the whole width, and expands again', async () => {
  await withLab(suite.browser, suite.server.url, { width: 1280, height: 800 }, async ({ page, errors }) => {
    const width = () => page.evaluate(() => document.getElementById('view').clientWidth);
    const open = await width();
    await page.click('#panel-toggle');
    await frames(page);
    assert.equal(await page.isHidden('#panel'), true, 'the panel is collapsed');
    assert.equal(await page.getAttribute('#panel-toggle', 'aria-expanded'), 'false');
    const wide = await width();
    assert.ok(wide > open + 300, `the view widened from ${open} to ${wide} px`);
    await frames(page);
    const buffer = await page.evaluate(() => document.getElementById('view').width);
    const scale = await page.evaluate(() => window.labView.view.renderScale);
    assert.equal(buffer, Math.round(wide * scale), 'the drawing buffer follows');
    await screenshot(page, 'layout-panel-collapsed');
    await page.keyboard.press('p');
    await frames(page);
    assert.equal(await page.isVisible('#panel'), true, 'P expands it again');
    assert.equal(await width(), open);
    assert.deepEqual(errors, [], errors.join('\n'));
  });
});
