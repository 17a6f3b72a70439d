// Student code through window.lab in the page (the API side of issue 12; the editor has its own tests):
// the page's own frame loop runs the student's functions, a function that throws stops the lab and the
// banner shows the function, the tick and the line, and after setStudentCode(null) and a reset the page
// runs the lab's own solution again.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { labSuite, withLab, screenshot, frames } from './harness.mjs';

const suite = labSuite();

test('student code runs in the page; a throwing function shows in the banner; null and reset recover', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    // A working student: the first n′ rows of the identity, run by the page's frame loop.
    await page.evaluate(() => {
      window.lab.loadPreset('ready-all-three');
      window.lab.setStudentCode({
        getNonsingularSelection(gv) {
          const n = 6 - Object.values(gv.singularities).filter(Boolean).length;
          return gv.la.eye(6).slice(0, n);
        },
      });
    });
    await page.waitForFunction(() => window.lab.state().studentCode.calls.getNonsingularSelection > 20);
    const running = await page.evaluate(() => window.lab.state());
    assert.equal(running.diverged, false, running.message);
    assert.equal(running.studentCode.active, true);
    // A bug: the page keeps drawing, the lab stops, the banner names the function, tick and line.
    await page.evaluate(() => {
      window.lab.setStudentCode({
        getEscapeTorque(gv) {
          if (gv.tick > 0) throw new Error('my bug');
          return gv.la.zeros(6);
        },
      });
    });
    await page.waitForFunction(() => window.lab.state().diverged);
    const { message } = await page.evaluate(() => window.lab.state());
    assert.match(message, /^stopped at t = [\d.]+ s: getEscapeTorque at tick \d+ threw Error: my bug \(line \d+\)$/);
    const banner = page.locator('[data-banner]');
    await banner.waitFor({ state: 'visible' });
    assert.ok((await banner.textContent()).includes(message), `banner: ${await banner.textContent()}`);
    await frames(page);
    await screenshot(page, 'student-code-error-banner');
    // Back to the lab's own solution.
    await page.evaluate(() => {
      window.lab.setStudentCode(null);
      window.lab.loadPreset('ready-all-three');
    });
    await banner.waitFor({ state: 'hidden' });
    const t0 = await page.evaluate(() => window.lab.state().time);
    await page.waitForFunction((t) => window.lab.state().time > t + 0.05, t0);
    const after = await page.evaluate(() => window.lab.state());
    assert.equal(after.diverged, false);
    assert.equal(after.studentCode.active, false);
    assert.deepEqual(errors, [], `page errors: ${errors.join('\n')}`);
  });
});
