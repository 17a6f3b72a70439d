// "Check my code" in the page: grades in a Worker while the page keeps animating, shows the report card
// (one row per scenario, each a button that loads it on the live arm), downloads the report (the card, two
// plot images per scenario, the code, the notes) and the CSV of the live plots.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import { labSuite, withLab, frames, screenshot, elementShot, showTab } from './harness.mjs';

const suite = labSuite();

// A student's code as the editor would hold it: a plain law everywhere (fails the basic test in the locks).
const PLAIN = `export function opDynamics(gv, fPrime) {
  const { la } = gv;
  return la.add(la.add(la.mul(gv.A, la.solve(gv.J, fPrime)), gv.b), gv.G);
}
`;

/**
 * Makes "Check my code" grade `text` (`null`: the lab's own solution, as on a page without an editor),
 * once the editor has mounted (it sets `window.labCode` itself, after the first frame).
 */
async function useCode(page, text) {
  await page.waitForSelector('[data-editor] .cm-content', { state: 'attached', timeout: 30_000 });
  await page.evaluate((t) => { window.labCode = t == null ? undefined : { text: () => t }; }, text);
}

async function checkAndWait(page) {
  await page.waitForSelector('[data-code-check]', { state: 'attached' });
  await showTab(page, 'code');
  await page.click('[data-code-check]');
  const during = await page.evaluate(() => new Promise((resolve) => {
    const start = performance.now();
    let frames = 0;
    const tick = () => { frames++; if (performance.now() - start < 500) requestAnimationFrame(tick); else resolve(frames); };
    requestAnimationFrame(tick);
  }));
  await page.waitForFunction(() => document.querySelectorAll('[data-report-card] [data-scenario]').length > 0 &&
    !document.querySelector('[data-code-check]').disabled, null, { timeout: 120_000 });
  return during;
}

test('Check my code grades the lab\'s own solution in a Worker: all pass, the page keeps drawing', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    await useCode(page, null);
    const framesDuring = await checkAndWait(page);
    console.log(`frames in 0.5 s while grading: ${framesDuring}`);
    assert.ok(framesDuring >= 3, `${framesDuring} frames in 0.5 s while grading (the Worker keeps the page live)`);
    const rows = await page.$$eval('[data-report-card] [data-scenario]', (els) => els.map((e) => [e.dataset.scenario, e.dataset.passed]));
    assert.equal(rows.length, 26);
    assert.deepEqual(rows.filter(([, p]) => p !== 'true'), []);
    const ms = await page.evaluate(() => window.labGrade.lastRunMs());
    console.log(`page Worker: the lab's own solution, 26 scenarios in ${(ms / 1000).toFixed(2)} s`);
    assert.ok(ms < 10_000, `${ms} ms`);
    assert.match(await page.textContent('[data-report-card]'), /Score: 26 \/ 26/);
    await elementShot(page, '[data-grade-section]', 'grading-card-own');
    // A row loads its scenario on the live arm.
    await page.click('[data-scenario="wrist-lock"]');
    await frames(page);
    const s = await page.evaluate(() => window.lab.state());
    assert.equal(s.mode, 'goto');
    const q0 = await page.evaluate(() => window.labGrade.report().scenarios.find((x) => x.name === 'wrist-lock').q0);
    assert.ok(s.time < 2, `just reset (t = ${s.time})`);
    assert.ok(Math.abs(s.q[4] - q0[4]) < 0.2, `the wrist starts near its start ${q0[4]} (${s.q[4]})`);
    assert.deepEqual(errors, []);
  });
});

test('a student\'s code is graded, its report downloads with the card, a plot image per scenario and the code', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    await useCode(page, PLAIN);
    await checkAndWait(page);
    const failed = await page.$$eval('[data-report-card] [data-passed="false"]', (els) => els.map((e) => e.dataset.scenario));
    assert.ok(failed.includes('wrist-lock') && failed.includes('head-lock'), `failed: ${failed}`);
    const msg = await page.textContent('[data-scenario="head-lock"]');
    assert.match(msg, /basic test|stopped/, msg);
    await page.fill('[data-report-notes]', 'My notes <b>not html</b>');
    const [download] = await Promise.all([page.waitForEvent('download'), page.click('[data-report-download]')]);
    const html = fs.readFileSync(await download.path(), 'utf8');
    assert.match(html, /<table data-report-card>/);
    const rows = html.match(/<tr data-scenario="/g) ?? [];
    assert.equal(rows.length, 26, 'one row per scenario');
    const images = html.match(/<img alt="[^"]*" src="data:image\/png;base64,/g) ?? [];
    assert.equal(images.length, 2 * 26, 'the torque-ratio and goal-distance plots of each scenario');
    assert.ok(html.includes('export function opDynamics(gv, fPrime)'), 'the code');
    assert.ok(html.includes('My notes &#60;b&#62;not html&#60;/b&#62;'), 'the notes, escaped');
    assert.match(html, /&#34;torqueLimit&#34;: false/, "the settings used");
    fs.writeFileSync('tests/artifacts/grading-report.html', html);
    const page2 = await suite.browser.newPage({ viewport: { width: 1000, height: 1200 } });
    await page2.setContent(html);
    await screenshot(page2, 'grading-report');
    await page2.close();
    const [csv] = await Promise.all([page.waitForEvent('download'), page.click('[data-run-csv]')]);
    const text = fs.readFileSync(await csv.path(), 'utf8');
    assert.match(text.split('\n')[0], /^time,torqueRatio1,.*,positionError,orientationError,sigmaMin,head,elbow,wrist$/);
    assert.ok(text.split('\n').length > 10, 'rows of the live plots');
    assert.deepEqual(errors, []);
  });
});

test('code that never returns is cut off per scenario and reported, code that cannot load says so', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    // The shortest limit the page takes: every scenario loops until it, and a fresh Worker follows.
    await page.evaluate(() => {
      window.labGrade.setScenarioLimit(100);
    });
    await useCode(page, 'export function getEscapeTorque() { for (;;) {} }');
    const framesDuring = await checkAndWait(page);
    assert.ok(framesDuring >= 3, `${framesDuring} frames in 0.5 s while the worker loops`);
    const timedOut = await page.$$eval('[data-report-card] [data-scenario]', (els) => els.filter((e) => /timed out: the scenario did not finish within 0.1 s/.test(e.textContent)).length);
    assert.equal(timedOut, 26, 'every scenario reaches a lock, where getEscapeTorque loops');
    // Watching a scenario where the code never returned does not install it (the page would freeze).
    await page.click('[data-scenario="head-lock"]');
    await frames(page);
    assert.match(await page.textContent('.grade-status'), /never returned there/);
    assert.equal((await page.evaluate(() => window.lab.state())).studentCode?.active ?? false, false);

    await useCode(page, 'export function getEscapeTorque() { return [0,0,0,0,0,0]; }\nthrow new Error("oops");');
    await checkAndWait(page);
    const msg = await page.textContent('[data-scenario="head-lock"]');
    assert.match(msg, /could not be loaded: Error: oops/, msg);
    assert.equal(await page.$$eval('[data-report-card] [data-passed="true"]', (els) => els.length), 0);
    assert.deepEqual(errors, []);
  });
});
