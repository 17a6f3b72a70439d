// Main-thread time per frame (simulation + scene + render submission) in headless Chromium with the arm
// moving, from window.labView.frameStats(), for `cargo xtask bench`. Prints JSON on the last line.
import { startServer, launch, openLab } from '../e2e/harness.mjs';

const server = await startServer();
const browser = await launch();
try {
  const { page } = await openLab(browser, server.url);
  // Keep the arm moving: a singular preset, reloaded every 1.5 s, for 6 s of frames.
  await page.evaluate(() => {
    window.lab.loadPreset('ready-all-three');
    setInterval(() => window.lab.loadPreset('ready-all-three'), 1500);
  });
  await page.waitForTimeout(6000);
  const stats = await page.evaluate(() => window.labView.frameStats());
  const phases = await page.evaluate(() => window.labView.view.frameBreakdown());
  const fps = await page.evaluate(() => new Promise((done) => {
    let n = 0;
    const t0 = performance.now();
    const tick = () => (++n < 30 ? requestAnimationFrame(tick) : done((n * 1000) / (performance.now() - t0)));
    requestAnimationFrame(tick);
  }));
  console.log(`frame (headless Chromium, WebGL2/SwiftShader, arm moving): median ${stats.medianMs.toFixed(2)} ms, p95 ${stats.p95Ms.toFixed(2)} ms of main-thread time over ${stats.frames} frames; ${fps.toFixed(1)} frames/s delivered`);
  console.log(`  where it goes (median / p95 ms): ${Object.entries(phases).map(([k, v]) => `${k} ${v.medianMs.toFixed(2)} / ${v.p95Ms.toFixed(2)}`).join(', ')}`);
  console.log(JSON.stringify({ ...stats, fps, phases }));
} finally {
  await browser.close();
  server.stop();
}
