// The first page in headless Chromium (WebGL2 through SwiftShader): it becomes ready, reports its
// backend, and the screenshot shows the arm where the camera projects its links.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { labSuite, withLab, screenshot, litFraction, isLit, pixel } from './harness.mjs';

const suite = labSuite();

test('the page becomes ready on WebGL2 and draws the arm', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    const backend = await page.evaluate(() => window.labView.backend);
    assert.equal(backend, 'webgl2', `headless Chromium should fall back to WebGL2, got ${backend}`);
    // Let a few frames through, then look at what a person sees.
    await page.waitForTimeout(300);
    const png = await screenshot(page, 'page-webgl2');
    const points = await page.evaluate(() => window.labView.view.linkPoints());
    assert.equal(points.length, 8, 'eight link solids are projected');
    const names = ['pedestal', 'waist', 'shoulder', 'upper arm', 'elbow', 'forearm', 'wrist', 'flange'];
    const canvasBox = await page.locator('#view').boundingBox();
    for (let i = 0; i < points.length; i++) {
      const [x, y] = [points[i][0] + canvasBox.x, points[i][1] + canvasBox.y];
      const fraction = litFraction(png, x, y, 2);
      assert.ok(fraction >= 0.6, `${names[i]} at (${x.toFixed(0)}, ${y.toFixed(0)}): ${(fraction * 100).toFixed(0)} % lit pixels, pixel ${pixel(png, x, y)}`);
    }
    // Not just "not blank": the arm covers a plausible share of the canvas, the corners are background.
    let lit = 0;
    for (let y = Math.ceil(canvasBox.y); y < canvasBox.y + canvasBox.height; y += 2) {
      for (let x = 0; x < png.width; x += 2) if (isLit(pixel(png, x, y))) lit++;
    }
    const share = lit / ((canvasBox.height / 2) * (png.width / 2));
    assert.ok(share > 0.01 && share < 0.5, `lit share of the canvas ${(share * 100).toFixed(1)} %`);
    const corner = pixel(png, canvasBox.x + 8, canvasBox.y + 8);
    assert.ok(!isLit(corner) && Math.abs(corner[0] - 34) <= 8 && Math.abs(corner[2] - 45) <= 8, `top-left corner ${corner} is the background (34, 37, 45)`);
    assert.deepEqual(errors, [], `page errors: ${errors.join('\n')}`);
  });
});

test('the drawing buffer follows the canvas size and devicePixelRatio 2', async () => {
  await withLab(suite.browser, suite.server.url, { width: 900, height: 700, scale: 2 }, async ({ page, errors }) => {
    await page.waitForTimeout(200);
    const size = await page.evaluate(() => {
      const c = document.getElementById('view');
      return { width: c.width, height: c.height, cssWidth: c.clientWidth, cssHeight: c.clientHeight,
        scale: window.labView.view.renderScale };
  });
  // A software rasteriser draws at renderScale (0.75) device pixels per pixel; a GPU at 1.
  const k = 2 * size.scale;
  assert.equal(size.width, Math.round(size.cssWidth * k), `buffer width ${size.width} for CSS ${size.cssWidth} at dpr 2 × ${size.scale}`);
  assert.equal(size.height, Math.round(size.cssHeight * k), `buffer height ${size.height} for CSS ${size.cssHeight} at dpr 2 × ${size.scale}`);
  const png = await screenshot(page, 'page-webgl2-dpr2');
  const box = await page.locator('#view').boundingBox();
  const points = await page.evaluate(() => window.labView.view.linkPoints());
  const [x, y] = points[5]; // the forearm
  const fraction = litFraction(png, (x + box.x) * 2, (y + box.y) * 2, 3);
  assert.ok(fraction >= 0.6, `forearm at dpr 2: ${(fraction * 100).toFixed(0)} % lit`);
  await page.setViewportSize({ width: 700, height: 600 });
  await page.waitForTimeout(300);
  const resized = await page.evaluate(() => document.getElementById('view').width);
  const cssWidth = await page.evaluate(() => document.getElementById('view').clientWidth);
  assert.equal(resized, Math.round(cssWidth * k), `after resize: buffer ${resized} for CSS ${cssWidth}`);
  // At render scale 1 the buffer is the full device-pixel size.
  await page.evaluate(() => window.labView.view.setRenderScale(1));
  await page.waitForTimeout(300);
  const full = await page.evaluate(() => document.getElementById('view').width);
  assert.equal(full, cssWidth * 2, `at render scale 1: buffer ${full} for CSS ${cssWidth}`);
  const refused = await page.evaluate(() => { try { window.labView.view.setRenderScale(3); return ''; } catch (e) { return e.message; } });
  assert.match(refused, /scale.*0\.25.*1/, `setRenderScale(3) must be refused naming the range: '${refused}'`);
  assert.deepEqual(errors, [], `page errors: ${errors.join('\n')}`);
  });
});

test('window.lab is the Lab the page drives: a goto through it moves the drawn arm', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    const before = await page.evaluate(() => window.labView.view.linkPoints());
    // The page itself advances the lab in real time (SwiftShader draws few frames a second headless).
    const t0 = await page.evaluate(() => window.lab.state().time);
    await page.waitForTimeout(500);
    const t1 = await page.evaluate(() => window.lab.state().time);
    assert.ok(t1 > t0, `the page did not advance simulated time (${t0} → ${t1} s)`);
    // Drive a goto through window.lab (stepping it directly, 5 simulated seconds) and watch the page.
    const error = await page.evaluate(() => {
      window.lab.reset([0.3, -0.8, 1.2, 0.5, -0.7, 0.2]);
      window.lab.setMode('goto');
      window.lab.setGoal({ position: [0.5, -0.25, 0.3] });
      window.lab.step(5000);
      const s = window.lab.state();
      return Math.hypot(s.position[0] - 0.5, s.position[1] + 0.25, s.position[2] - 0.3);
  });
  assert.ok(error < 0.005, `the wrist is ${error} m from the goal after a 5 s goto`);
  await page.evaluate(() => new Promise((done) => requestAnimationFrame(() => requestAnimationFrame(done))));
  const after = await page.evaluate(() => window.labView.view.linkPoints());
  const png = await screenshot(page, 'page-after-goto');
  const box = await page.locator('#view').boundingBox();
  const moved = Math.hypot(after[5][0] - before[5][0], after[5][1] - before[5][1]);
  assert.ok(moved > 30, `the forearm moved ${moved.toFixed(0)} px on screen`);
  for (const i of [3, 5]) {
    const fraction = litFraction(png, after[i][0] + box.x, after[i][1] + box.y, 2);
    assert.ok(fraction >= 0.6, `link ${i} at its new place: ${(fraction * 100).toFixed(0)} % lit`);
  }
  const stats = await page.evaluate(() => window.labView.frameStats());
  assert.ok(stats.frames > 10 && stats.medianMs > 0, `frameStats ${JSON.stringify(stats)}`);
  assert.deepEqual(errors, [], `page errors: ${errors.join('\n')}`);
  });
});
