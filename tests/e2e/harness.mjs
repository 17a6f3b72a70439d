// Shared browser-test harness: the lab's own server (`cargo xtask serve --no-build --port 0`) and
// Debian's Chromium through playwright-core. Both stop when the test file ends.
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import assert from 'node:assert/strict';
import { before, after } from 'node:test';
import { chromium } from 'playwright-core';
import { PNG } from 'pngjs';

const here = path.dirname(fileURLToPath(import.meta.url));
export const root = path.resolve(here, '../..');
export const artifacts = path.join(root, 'tests/artifacts');
fs.mkdirSync(artifacts, { recursive: true });

/** Starts the lab's server on a free loopback port; resolves to { url, stop }. */
export function startServer() {
  const xtask = process.env.PUMA_LAB_XTASK;
  const [cmd, args] = xtask
    ? [xtask, ['serve', '--no-build', '--port', '0']]
    : ['cargo', ['run', '--quiet', '--package', 'xtask', '--', 'serve', '--no-build', '--port', '0']];
  const child = spawn(cmd, args, { cwd: root, stdio: ['ignore', 'pipe', 'inherit'] });
  return new Promise((resolve, reject) => {
    const timer = setTimeout(() => { child.kill(); reject(new Error('server did not start in 60 s')); }, 60_000);
    let seen = '';
    child.stdout.on('data', (chunk) => {
      seen += chunk;
      const match = seen.match(/http:\/\/127\.0\.0\.1:\d+\//);
      if (match) {
        clearTimeout(timer);
        resolve({ url: match[0], stop: () => child.kill() });
      }
    });
    child.on('exit', (code) => { clearTimeout(timer); reject(new Error(`server exited with ${code}: ${seen}`)); });
  });
}

/** Chromium flags that work as root on these machines without reaching the internet (TOOLCHAIN.md). */
const FLAGS = ['--no-sandbox', '--no-first-run', '--disable-background-networking', '--disable-component-update',
  '--disable-sync', '--disable-quic'];

/** The browser binary: `PUMA_LAB_CHROMIUM` if set (`cargo xtask test` passes its own choice on), else Debian's. */
export const browserPath = process.env.PUMA_LAB_CHROMIUM || '/usr/bin/chromium';

/** Launches the browser of `browserPath` (headless unless told otherwise). */
export function launch({ headless = true, extraArgs = [], env } = {}) {
  if (!fs.existsSync(browserPath)) {
    throw new Error(`no browser at ${browserPath}: install Chromium (Debian: apt-get install -y chromium) or set PUMA_LAB_CHROMIUM to one`);
  }
  return chromium.launch({
    executablePath: browserPath,
    headless,
    args: [...FLAGS, ...extraArgs],
    ...(env ? { env } : {}),
  });
}

/** Opens the lab page, collects page errors, and waits until the first frame is drawn. */
export async function openLab(browser, url, { width = 1280, height = 800, scale = 1, hasTouch = false } = {}) {
  const page = await browser.newPage({ viewport: { width, height }, deviceScaleFactor: scale, hasTouch });
  const errors = [];
  page.on('pageerror', (error) => errors.push(String(error)));
  page.on('console', (msg) => { if (msg.type() === 'error') errors.push(msg.text()); });
  await page.goto(url);
  await page.waitForFunction(() => document.body.dataset.ready === '1', null, { timeout: 60_000 });
  return { page, errors };
}

/** Waits for two animation frames and a draw after them, so that queued input and state changes are
 *  applied and drawn: on a software rasteriser the view draws at most 30 frames a second
 *  (`view.maxDrawRate`), so two animation frames may pass undrawn (at most eight are waited for). */
export const frames = (page) => page.evaluate(() => new Promise((resolve) => {
  const draws = () => {
    const counts = window.labView?.view?.renderCounts?.();
    return counts ? counts.presented + counts.unchanged : null;
  };
  const start = draws();
  let n = 0;
  const step = () => {
    n++;
    const now = draws();
    if (n >= 2 && (start === null || now === null || now > start || n >= 8)) resolve();
    else requestAnimationFrame(step);
  };
  requestAnimationFrame(step);
}));

/** Runs `body({ page, errors })` on a freshly opened lab page and always closes the page afterwards, so
 *  that no page keeps rendering (SwiftShader shares the machine's two cores) into the next test. */
export async function withLab(browser, url, options, body) {
  const lab = await openLab(browser, url, options);
  try {
    return await body(lab);
  } finally {
    await lab.page.close();
  }
}

/** Takes a screenshot, saves it under tests/artifacts/NAME.png, and decodes it. */
export async function screenshot(page, name) {
  const bytes = await page.screenshot();
  fs.writeFileSync(path.join(artifacts, `${name}.png`), bytes);
  return PNG.sync.read(bytes);
}

/** Takes a screenshot of the element `selector`, saves it under tests/artifacts/NAME.png, and decodes it. */
export async function elementShot(page, selector, name) {
  const bytes = await page.locator(selector).screenshot();
  fs.writeFileSync(path.join(artifacts, `${name}.png`), bytes);
  return PNG.sync.read(bytes);
}

/** The pixel [r, g, b] at (x, y) of a decoded PNG. */
export function pixel(png, x, y) {
  const i = (png.width * Math.round(y) + Math.round(x)) * 4;
  return [png.data[i], png.data[i + 1], png.data[i + 2]];
}

/** Whether a pixel is clearly not the dark background (the arm is cream and grey, the background near black). */
export const isLit = ([r, g, b]) => Math.max(r, g, b) > 90;

/** The fraction of lit pixels in a square of half-size `half` around (x, y). */
export function litFraction(png, x, y, half = 3) {
  let lit = 0;
  let all = 0;
  for (let dy = -half; dy <= half; dy++) {
    for (let dx = -half; dx <= half; dx++) {
      const px = x + dx;
      const py = y + dy;
      if (px < 0 || py < 0 || px >= png.width || py >= png.height) continue;
      all++;
      if (isLit(pixel(png, px, py))) lit++;
    }
  }
  return all ? lit / all : 0;
}

/** The module files a page requests from now on (wasm and JS under pkg/, as paths under pkg/ without the
 *  query), in the order requested. */
export function moduleRequests(page) {
  const seen = [];
  page.on('request', (request) => {
    const { pathname } = new URL(request.url());
    if (/\/pkg\/.*puma_lab(_bg\.wasm|\.js)$/.test(pathname)) seen.push(pathname.replace(/^.*\/pkg\//, ''));
  });
  return seen;
}

/** Takes screenshot `name` and asserts that links 0, 3 and 5 of the arm are drawn (≥ 60 % lit) where the
 *  camera projects them; returns the screenshot, the view's box and the projected link points. */
export async function assertArmDrawn(page, name) {
  const png = await screenshot(page, name);
  const box = await page.locator('#view').boundingBox();
  const points = await page.evaluate(() => window.labView.view.linkPoints());
  for (const i of [0, 3, 5]) {
    const fraction = litFraction(png, points[i][0] + box.x, points[i][1] + box.y, 2);
    assert.ok(fraction >= 0.6, `${name}: link ${i} ${(fraction * 100).toFixed(0)} % lit`);
  }
  return { png, box, points };
}

/** Registers before/after hooks that start the lab's server and a Chromium (launch `options`) for the
 *  test file, and stop both at its end; returns an object whose `server` and `browser` are set by then. */
export function labSuite(options = {}, setup = async () => ({})) {
  const suite = {};
  before(async () => {
    suite.server = await startServer();
    Object.assign(suite, await setup());
    suite.browser = await launch(typeof options === 'function' ? options(suite) : options);
  });
  after(async () => {
    await suite.browser?.close();
    await suite.teardown?.();
    suite.server?.stop();
  });
  return suite;
}

/** Shows the panel's tab `name` ("run", "settings", "code", "method") and waits until its panel shows. */
export async function showTab(page, name) {
  await page.click(`[data-tab="${name}"]`);
  await page.waitForSelector(`[data-tabpanel="${name}"]:not([hidden])`);
}

/** Shows the tab that holds the element `selector` (when that tab is hidden), so that it can be clicked. */
export async function reveal(page, selector) {
  const tab = await page.$eval(selector, (e) => e.closest('[data-tabpanel]')?.dataset.tabpanel);
  if (tab && await page.isHidden(`[data-tabpanel="${tab}"]`)) await showTab(page, tab);
}
