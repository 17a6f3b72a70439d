// Which wasm module the page downloads (web/loader.js) and how the lab's server sends it. Headless
// Chromium offers no WebGPU adapter, so the page must load the WebGL2 module, and only that one, say so,
// and draw the arm with it; the renderer-free module stays at pkg/puma_lab.js for Node and the Workers.
// The server sends the modules brotli- or gzip-encoded, lets a versioned module URL be kept for good and
// has everything else revalidated. The WebGPU path and the fallback from it run under Xvfb in
// webgpu.test.mjs.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { labSuite, moduleRequests, assertArmDrawn } from './harness.mjs';

const suite = labSuite();

test('without a WebGPU adapter the page downloads only the WebGL2 module, says so and draws the arm', async () => {
  const page = await suite.browser.newPage({ viewport: { width: 1280, height: 800 } });
  try {
    const requested = moduleRequests(page);
    await page.goto(suite.server.url);
    await page.waitForFunction(() => document.body.dataset.ready === '1', null, { timeout: 60_000 });
    const view = await page.evaluate(() => ({ module: window.labView.module, backend: window.labView.backend, fallback: window.labView.fallback }));
    assert.deepEqual(view, { module: 'webgl2', backend: 'webgl2', fallback: null });
    assert.equal(await page.textContent('#status'), 'Rendering with WebGL2');
    assert.deepEqual(requested.sort(), ['webgl2/puma_lab.js', 'webgl2/puma_lab_bg.wasm'],
      `the page downloads the WebGL2 module alone, got ${requested.join(', ')}`);
    await page.waitForTimeout(300);
    await assertArmDrawn(page, 'module-webgl2');
  } finally {
    await page.close();
  }
});

test('a browser without navigator.gpu gets the WebGL2 module too', async () => {
  const page = await suite.browser.newPage({ viewport: { width: 1280, height: 800 } });
  try {
    await page.addInitScript(() => { Object.defineProperty(Navigator.prototype, 'gpu', { get: () => undefined }); });
    const requested = moduleRequests(page);
    await page.goto(suite.server.url);
    await page.waitForFunction(() => document.body.dataset.ready === '1', null, { timeout: 60_000 });
    assert.equal(await page.evaluate(() => window.labView.module), 'webgl2');
    assert.ok(requested.every((file) => file.startsWith('webgl2/')), requested.join(', '));
    // The report card's section mounts with the page's own module (it imports none itself).
    await page.waitForSelector('[data-code-check]', { state: 'attached', timeout: 10_000 });
  } finally {
    await page.close();
  }
});

test('the server sends the modules compressed with cache headers that fit', async () => {
  const base = suite.server.url;
  // The loader's table, read as text (Node imports no module over http).
  const table = await (await fetch(`${base}pkg/modules.js`)).text();
  const modules = Object.fromEntries([...table.matchAll(/(\w+): \{ js: '([^']+)', wasm: '([^']+)' \}/g)]
    .map(([, name, js, wasm]) => [name, { js, wasm }]));
  assert.deepEqual(Object.keys(modules).sort(), ['api', 'webgl2', 'webgpu']);
  for (const [name, files] of Object.entries(modules)) {
    for (const file of [files.js, files.wasm]) {
      const url = new URL(file, `${base}pkg/`);
      const br = await fetch(url, { headers: { 'accept-encoding': 'gzip, br' } });
      const bytes = new Uint8Array(await br.arrayBuffer()); // fetch decodes it
      assert.equal(br.status, 200, `${name} ${file}`);
      assert.equal(br.headers.get('content-encoding'), 'br', `${name} ${file} is sent as brotli`);
      assert.match(br.headers.get('vary') ?? '', /accept-encoding/i);
      assert.equal(br.headers.get('cache-control'), 'public, max-age=31536000, immutable', `${name} ${file} is versioned`);
      if (file.endsWith('.wasm')) assert.ok(WebAssembly.validate(bytes), `${name}: the decoded module is valid wasm`);
      const gz = await fetch(url, { headers: { 'accept-encoding': 'gzip' } });
      assert.equal(gz.headers.get('content-encoding'), 'gzip');
      assert.deepEqual(new Uint8Array(await gz.arrayBuffer()), bytes, 'gzip and brotli decode to the same bytes');
      // Without the version (or with a stale one) the same file must be revalidated.
      const plain = new URL(url.pathname, base);
      const stale = new URL(`${url.pathname}?v=0000000000000000`, base);
      for (const other of [plain, stale]) {
        const response = await fetch(other);
        await response.arrayBuffer();
        assert.equal(response.headers.get('cache-control'), 'no-cache', `${other.pathname}${other.search}`);
      }
    }
  }
  // The page and its loader are revalidated: no-cache with an ETag, and a 304 when unchanged.
  for (const file of ['', 'loader.js', 'main.js', 'pkg/modules.js', 'pkg/puma_lab.js']) {
    const first = await fetch(`${base}${file}`);
    await first.arrayBuffer();
    assert.equal(first.headers.get('cache-control'), 'no-cache', `/${file}`);
    const etag = first.headers.get('etag');
    assert.match(etag ?? '', /^"[0-9a-f]{16}(-\w+)?"$/, `/${file} has an ETag`);
    const again = await fetch(`${base}${file}`, { headers: { 'if-none-match': etag } });
    assert.equal(again.status, 304, `/${file} revalidates to 304`);
    assert.equal((await again.arrayBuffer()).byteLength, 0);
  }
  // Without Accept-Encoding the bytes go as they are.
  const identity = await fetch(new URL(modules.api.wasm, `${base}pkg/`), { headers: { 'accept-encoding': 'identity' } });
  assert.equal(identity.headers.get('content-encoding'), null);
  assert.ok(WebAssembly.validate(new Uint8Array(await identity.arrayBuffer())));
});
