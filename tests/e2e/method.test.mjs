// The Method tab: the law and the treatment in words with MathML equations, and beside them the terms of
// the lab's next tick (core `control::explain`): the singularity functions against their bounds, n′, S,
// J_r, Λ_r, Γ0 and τ, marked while they change; τ is the one the lab then commands.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { labSuite, withLab, frames, screenshot, showTab } from './harness.mjs';

const suite = labSuite();
const live = (page, name) => page.textContent(`[data-live="${name}"]`);
const numbers = (text) => text.trim().split(/\s+/).map(Number);

test('the Method tab explains with MathML and shows the next tick\'s terms; τ is what the lab commands', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    await showTab(page, 'method');
    const maths = await page.$$eval('[data-tabpanel="method"] math', (all) => all.map((m) => [m.namespaceURI, m.getAttribute('display')]));
    assert.ok(maths.length >= 6, `${maths.length} equations`);
    for (const [ns, display] of maths) {
      assert.equal(ns, 'http://www.w3.org/1998/Math/MathML', 'native MathML');
      assert.equal(display, 'block');
    }
    const rendered = await page.$eval('[data-tabpanel="method"] math', (m) => m.getBoundingClientRect().height);
    assert.ok(rendered > 10, `MathML is laid out (${rendered} px tall)`);
    // The lab starts in jhold, which does not go through OpDynamics.
    await page.waitForFunction(() => /does not go through OpDynamics/.test(document.querySelector('[data-live="note"]').textContent));
    // head-lock runs goto in the head lock: S has n′ rows, J_r too, Λ_r is n′ × n′.
    await page.keyboard.press('2');
    await page.waitForFunction(() => window.lab.state().preset === 'head-lock' && window.lab.state().time > 0.05);
    await page.keyboard.press(' ');
    await page.waitForSelector('[data-action="pause"][aria-pressed="true"]', { state: 'attached' });
    await page.waitForTimeout(700);
    const locks = await live(page, 'locks');
    const nPrime = Number(locks.match(/n′ = (\d)/)[1]);
    const s = await live(page, 'S');
    const functions = await live(page, 'functions');
    const state = await page.evaluate(() => window.lab.state());
    const lit = ['head', 'elbow', 'wrist'].filter((k) => state.singularities[k]).length;
    assert.equal(nPrime, 6 - lit, `n′ ${nPrime} with ${lit} locks (${functions})`);
    assert.equal(s.trim().split('\n').length, nPrime, `S has n′ rows:\n${s}`);
    assert.equal((await live(page, 'J_r')).trim().split('\n').length, nPrime);
    const lambda = (await live(page, 'Lambda_r')).trim().split('\n');
    assert.equal(lambda.length, nPrime);
    assert.equal(numbers(lambda[0]).length, nPrime, 'Λ_r is n′ × n′');
    assert.match(functions, /^head {2}s = [+-]\d\.\d{4} m {2}\(b 0\.08 m\)/);
    const gamma = numbers(await live(page, 'Gamma_0'));
    assert.equal(gamma.length, 6);
    const shown = numbers(await live(page, 'tau'));
    assert.equal(shown.length, 6);
    // One tick: the lab commands the τ that was shown (to the shown precision).
    await page.keyboard.press('.');
    await page.waitForFunction((t) => window.lab.state().time > t, state.time);
    const commanded = (await page.evaluate(() => window.lab.state())).tauCommanded;
    for (let i = 0; i < 6; i++) {
      assert.ok(Math.abs(commanded[i] - shown[i]) <= 5e-4 + 1e-6 * Math.abs(commanded[i]), `τ${i + 1}: shown ${shown[i]}, commanded ${commanded[i]}`);
    }
    await screenshot(page, 'method-head-lock-paused');
    // Running, the values change and are marked while they do.
    await page.keyboard.press(' ');
    await page.waitForSelector('[data-live="tau"][data-changed="true"]', { timeout: 5000 });
    await page.waitForSelector('[data-live="functions"][data-changed="true"]', { timeout: 5000 });
    assert.deepEqual(errors, [], errors.join('\n'));
  });
});
