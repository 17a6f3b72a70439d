// The page once with WebGPU: Chromium with a window under Xvfb (headless WebGPU frames never reach the
// canvas, TOOLCHAIN.md) and --enable-unsafe-webgpu; the page must download the WebGPU module alone, say so,
// and draw the arm; with an adapter that gives no device it falls back to the WebGL2 module and says why.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import { labSuite, screenshot, pixel, moduleRequests, assertArmDrawn } from './harness.mjs';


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

test('with WebGPU available the page downloads the WebGPU module alone, says so and draws the arm', async () => {
  const page = await suite.browser.newPage({ viewport: { width: 1280, height: 800 } });
  const errors = [];
  page.on('pageerror', (error) => errors.push(String(error)));
  page.on('console', (msg) => { if (msg.type() === 'error') errors.push(msg.text()); });
  const requested = moduleRequests(page);
  try {
    await page.goto(suite.server.url);
    await page.waitForFunction(() => document.body.dataset.ready === '1', null, { timeout: 60_000 });
    const backend = await page.evaluate(() => window.labView.backend);
    assert.equal(backend, 'webgpu', `expected the WebGPU backend, got ${backend}`);
    assert.equal(await page.evaluate(() => window.labView.module), 'webgpu');
    assert.equal(await page.evaluate(() => window.labView.fallback), null);
    assert.equal(await page.textContent('#status'), 'Rendering with WebGPU');
    assert.deepEqual(requested.sort(), ['webgpu/puma_lab.js', 'webgpu/puma_lab_bg.wasm'], requested.join(', '));
    await page.waitForTimeout(500);
    const { png, box } = await assertArmDrawn(page, 'page-webgpu');
    // Colours are encoded for display as on WebGL2: the background is the same dark slate, not near black.
    const [r, g, b] = pixel(png, box.x + 8, box.y + 8);
    assert.ok(Math.abs(r - 34) <= 8 && Math.abs(g - 37) <= 8 && Math.abs(b - 45) <= 8, `WebGPU background ${[r, g, b]}, WebGL2 draws (34, 37, 45)`);
    assert.deepEqual(errors.filter((e) => !/powerPreference/.test(e)), [], `page errors: ${errors.join('\n')}`);
  } finally {
    await page.close();
  }
});

test('an adapter that gives no device: the page falls back to the WebGL2 module, says so and draws', async () => {
  const page = await suite.browser.newPage({ viewport: { width: 1280, height: 800 } });
  try {
    await page.addInitScript(() => {
      if (window.GPUAdapter) GPUAdapter.prototype.requestDevice = async () => { throw new Error('no device for this test'); };
    });
    const requested = moduleRequests(page);
    await page.goto(suite.server.url);
    await page.waitForFunction(() => document.body.dataset.ready === '1', null, { timeout: 60_000 });
    const view = await page.evaluate(() => ({ module: window.labView.module, backend: window.labView.backend, fallback: window.labView.fallback }));
    assert.equal(view.module, 'webgl2');
    assert.equal(view.backend, 'webgl2');
    assert.match(view.fallback ?? '', /^the WebGPU module could not open the GPU \([^\n]*no device for this test[^\n]*\); the WebGL2 module was loaded instead$/);
    assert.equal(await page.textContent('#status'), 'Rendering with WebGL2 (the WebGPU module found no GPU device)');
    assert.deepEqual(requested, ['webgpu/puma_lab.js', 'webgpu/puma_lab_bg.wasm', 'webgl2/puma_lab.js', 'webgl2/puma_lab_bg.wasm']);
    await page.waitForTimeout(500);
    const { box, points } = await assertArmDrawn(page, 'page-webgpu-fallback');
    // The view on the fresh canvas takes input: a wheel zooms (the camera moves, the links' projections change).
    await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
    await page.mouse.wheel(0, -400);
    await page.waitForTimeout(200);
    const after = await page.evaluate(() => window.labView.view.linkPoints());
    assert.notDeepEqual(after, points, 'the fallback canvas reacts to the wheel');
  } finally {
    await page.close();
  }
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
