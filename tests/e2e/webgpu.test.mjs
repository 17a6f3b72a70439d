// The page once with WebGPU: Chromium with a window under Xvfb (headless WebGPU frames never reach the
// canvas, TOOLCHAIN.md) and --enable-unsafe-webgpu; the backend must be webgpu and the arm drawn.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import { labSuite, withLab, screenshot, litFraction, pixel } from './harness.mjs';


/** Starts Xvfb on the first free display from :91 and resolves once its socket exists. */
async function startXvfb() {
  for (let n = 91; n < 120; n++) {
    if (fs.existsSync(`/tmp/.X11-unix/X${n}`) || fs.existsSync(`/tmp/.X${n}-lock`)) continue;
    const child = spawn('Xvfb', [`:${n}`, '-screen', '0', '1280x800x24', '-nolisten', 'tcp'], { stdio: 'ignore' });
    for (let k = 0; k < 100; k++) {
      if (fs.existsSync(`/tmp/.X11-unix/X${n}`)) return { child, display: `:${n}` };
      await new Promise((r) => setTimeout(r, 50));
    }
    child.kill();
  }
  throw new Error('could not start Xvfb');
}

const suite = labSuite(
  ({ display }) => ({
    headless: false,
    extraArgs: ['--enable-unsafe-webgpu', '--ignore-gpu-blocklist', '--window-size=1280,800'],
    env: { ...process.env, DISPLAY: display },
  }),
  async () => {
    const { child, display } = await startXvfb();
    return { display, teardown: () => child.kill() };
  },
);

test('with WebGPU available the page uses it and draws the arm', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    const backend = await page.evaluate(() => window.labView.backend);
    assert.equal(backend, 'webgpu', `expected the WebGPU backend, got ${backend}`);
    await page.waitForTimeout(500);
    const png = await screenshot(page, 'page-webgpu');
    const box = await page.locator('#view').boundingBox();
    const points = await page.evaluate(() => window.labView.view.linkPoints());
    for (const i of [0, 3, 5]) {
      const fraction = litFraction(png, points[i][0] + box.x, points[i][1] + box.y, 2);
      assert.ok(fraction >= 0.6, `link ${i} under WebGPU: ${(fraction * 100).toFixed(0)} % lit`);
    }
    // Colours are encoded for display as on WebGL2: the background is the same dark slate, not near black.
    const [r, g, b] = pixel(png, box.x + 8, box.y + 8);
    assert.ok(Math.abs(r - 34) <= 8 && Math.abs(g - 37) <= 8 && Math.abs(b - 45) <= 8, `WebGPU background ${[r, g, b]}, WebGL2 draws (34, 37, 45)`);
    assert.deepEqual(errors.filter((e) => !/powerPreference/.test(e)), [], `page errors: ${errors.join('\n')}`);
  });
});

test('a lost WebGPU device stops the page with a message over the view and "Stopped" in the status line', async () => {
  const page = await suite.browser.newPage({ viewport: { width: 1280, height: 800 } });
  try {
    // Keep the page's GPUDevice where the test can destroy it (the page itself never exposes it).
    await page.addInitScript(() => {
      if (!window.GPUAdapter) return;
      const request = GPUAdapter.prototype.requestDevice;
      GPUAdapter.prototype.requestDevice = async function (...args) {
        const device = await request.apply(this, args);
        (window.gpuDevicesForTest ??= []).push(device);
        return device;
      };
    });
    await page.goto(suite.server.url);
    await page.waitForFunction(() => document.body.dataset.ready === '1', null, { timeout: 60_000 });
    assert.equal(await page.evaluate(() => window.labView.backend), 'webgpu');
    await page.evaluate(() => window.gpuDevicesForTest.forEach((device) => device.destroy()));
    await page.waitForSelector('[data-failure]:not([hidden])', { timeout: 5000 });
    const text = await page.textContent('#failure-text');
    assert.match(text, /WebGPU device was lost/);
    assert.match(await page.textContent('#status'), /stopped/i);
    await screenshot(page, 'stopped-webgpu-lost');
  } finally {
    await page.close();
  }
});
