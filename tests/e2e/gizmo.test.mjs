// Goals by hand: dragging the gizmo's centre moves the goal in the view plane, under the pointer (it does
// not orbit); the wheel zooms toward the pointer; the gizmo is hidden (and cannot be dragged) in the modes
// that ignore the goal: the holds, the joint modes and float.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { labSuite, withLab, frames, screenshot } from './harness.mjs';

const suite = labSuite();
const handles = (page) => page.evaluate(() => window.labView.gizmoHandles());
const goal = (page) => page.evaluate(() => window.lab.state().goal.position);

async function drag(page, [x, y], [dx, dy]) {
  await page.mouse.move(x, y);
  await page.mouse.down();
  for (let k = 1; k <= 8; k++) {
    await page.mouse.move(x + (dx * k) / 8, y + (dy * k) / 8);
    await frames(page);
  }
  await page.mouse.up();
  await frames(page);
}

test('the centre ball drags the goal in the view plane, under the pointer', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    await page.keyboard.press('g');
    await frames(page);
    await frames(page);
    const before = await handles(page);
    const start = await goal(page);
    const others = { x: before.x, rz: before.rz };
    await drag(page, before.center, [60, -45]);
    const after = await handles(page);
    const moved = await goal(page);
    const shift = Math.hypot(...moved.map((v, i) => v - start[i]));
    assert.ok(shift > 0.02, `the goal moved ${shift} m`);
    const off = Math.hypot(after.center[0] - before.center[0] - 60, after.center[1] - before.center[1] + 45);
    assert.ok(off < 3, `the centre followed the pointer (off by ${off.toFixed(2)} px): it did not orbit`);
    // The camera did not move: a handle's offset from the centre on screen is unchanged.
    for (const [name, [x, y]] of Object.entries(others)) {
      const d = Math.hypot(after[name][0] - after.center[0] - (x - before.center[0]), after[name][1] - after.center[1] - (y - before.center[1]));
      assert.ok(d < 10, `${name} keeps its place around the centre (perspective aside) (${d.toFixed(2)} px)`);
    }
    await screenshot(page, 'gizmo-centre-dragged');
    assert.deepEqual(errors, [], errors.join('\n'));
  });
});

test('the wheel zooms toward the pointer', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    await page.keyboard.press('g');
    await frames(page);
    const box = await page.locator('#view').boundingBox();
    // A point well off the view's middle: the goal's centre after moving the pointer there.
    const before = (await handles(page)).center;
    assert.ok(Math.abs(before[0] - (box.x + box.width / 2)) > 40 || Math.abs(before[1] - (box.y + box.height / 2)) > 40, `off-centre ${before}`);
    const far = await page.evaluate(() => window.labView.view.cameraDistance);
    await page.mouse.move(before[0], before[1]);
    for (let k = 0; k < 4; k++) {
      await page.mouse.wheel(0, -200);
      await frames(page);
    }
    const after = (await handles(page)).center;
    const near = await page.evaluate(() => window.labView.view.cameraDistance);
    assert.ok(near < 0.8 * far, `zoomed in: ${far} → ${near} m`);
    assert.ok(Math.hypot(after[0] - before[0], after[1] - before[1]) < 4, `the point under the pointer stays (${before} → ${after})`);
    assert.deepEqual(errors, [], errors.join('\n'));
  });
});

test('in the holds, the joint modes and float the gizmo is hidden and a drag there leaves the goal', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    await page.keyboard.press('g');
    await frames(page);
    const shown = await handles(page);
    assert.ok(Number.isFinite(shown.center[0]), 'shown in goto');
    for (const mode of ['hold', 'nhold', 'jhold', 'njhold', 'jgoto', 'njgoto', 'float']) {
      await page.evaluate((m) => window.lab.setMode(m), mode);
      await frames(page);
      const h = await handles(page);
      assert.ok(Number.isNaN(h.center[0]), `${mode}: hidden (${h.center})`);
    }
    await page.evaluate(() => window.lab.setMode('hold'));
    await frames(page);
    const start = await goal(page);
    await drag(page, shown.x, [50, 20]);
    assert.deepEqual(await goal(page), start, 'dragging where the gizmo was does not move the goal');
    for (const mode of ['ngoto', 'track']) {
      await page.evaluate((m) => window.lab.setMode(m), mode);
      await frames(page);
      assert.ok(Number.isFinite((await handles(page)).center[0]), `${mode}: shown`);
    }
    assert.deepEqual(errors, [], errors.join('\n'));
  });
});
