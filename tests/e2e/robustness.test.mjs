// Pins that a script cannot stop the page through window.lab: arguments whose reading throws (getters,
// Proxy traps, revoked Proxies) each throw their call's Error, and the frame loop keeps running the lab.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { labSuite, withLab } from './harness.mjs';

const suite = labSuite();

test('throwing arguments through window.lab leave the page\'s frame loop running', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    const report = await page.evaluate(() => {
      const boom = () => {
        throw new Error('boom');
      };
      const { proxy, revoke } = Proxy.revocable({}, {});
      revoke();
      const hostile = [
        () => window.lab.setSettings({ get kpJoint() { return boom(); } }),
        () => window.lab.setSettings(new Proxy({}, { ownKeys: boom })),
        () => window.lab.setGoal({ position: new Proxy([0, 0, 0], { get: boom }) }),
        () => window.lab.reset(Object.defineProperty([0, 0, 0, 0, 0, 0], 1, { get: boom })),
        () => window.lab.setPush(proxy),
      ];
      const messages = [];
      for (let n = 0; n < 1000; n++) {
        try {
          hostile[n % hostile.length]();
          messages.push('did not throw');
        } catch (e) {
          messages.push(e instanceof Error ? e.message : `threw ${typeof e}`);
        }
      }
      return { bad: messages.filter((m) => !m.includes('could not be read')).slice(0, 3), t0: window.lab.state().time };
    });
    assert.deepEqual(report.bad, [], 'every hostile call threw an Error saying what could not be read');
    await page.waitForTimeout(500);
    const t1 = await page.evaluate(() => window.lab.state().time);
    assert.ok(t1 > report.t0, `the frame loop stopped after the hostile calls (${report.t0} → ${t1} s)`);
    assert.deepEqual(errors, [], `page errors: ${errors.join('\n')}`);
  });
});
