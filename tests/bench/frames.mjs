// The frame budget in headless Chromium, for `cargo xtask bench`: each figure beside its target.
//
// - Frame time: main-thread time of the page's frame callback (`view.frame`: input, ticks, panel, plots,
//   scene, render submission), from window.labView.frameStats(), with the arm moving and the panel and
//   plots on; where it goes from window.labView.view.frameBreakdown().
// - First frame: from navigation start (performance.timeOrigin) to the end of the first frame callback
//   whose render was submitted (the page's 'puma:first-frame' mark), with the marks on the way: the
//   document, the wasm module (fetched, compiled, instantiated), the GPU adapter and device, the render
//   pipelines, the panel's DOM.
// - The browser's own main-thread work per frame, outside the callback (style, layout, paint, and the
//   compositor's commit, which on a software compositor reads the WebGL canvas back and waits for the GPU
//   process to finish drawing it), from a short Chromium trace: shown for what it is, without a target.
//
// Each of `RUNS` runs opens the page in a fresh tab (the first in a fresh browser: a cold cache); the
// figures are the runs' medians, with the range. Prints JSON on the last line.
import fs from 'node:fs';
import path from 'node:path';
import { startServer, launch, openLab, root } from '../e2e/harness.mjs';

const RUNS = Number(process.env.PUMA_LAB_FRAME_RUNS || 3);
/** Seconds of frames per run, the arm kept moving. */
const SECONDS = 6;
const TARGET = { medianMs: 2, p95Ms: 4, firstFrameMs: 1000 };

const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
const range = (xs) => `${Math.min(...xs).toFixed(2)} – ${Math.max(...xs).toFixed(2)}`;
const verdict = (x, target) => (x <= target ? 'within' : 'OVER');

/** The page's boot marks [ms since navigation start]. */
async function bootMarks(page) {
  return page.evaluate(() => {
    const nav = performance.getEntriesByType('navigation')[0];
    const mark = (name) => performance.getEntriesByName(name)[0]?.startTime ?? NaN;
    return {
      documentMs: nav ? nav.responseEnd : NaN,
      domContentLoadedMs: nav ? nav.domContentLoadedEventEnd : NaN,
      moduleMs: mark('puma:module'),
      deviceMs: mark('puma:device'),
      pipelinesMs: mark('puma:pipelines'),
      panelMs: mark('puma:panel'),
      gpuMs: mark('puma:gpu'),
      firstFrameMs: mark('puma:first-frame'),
    };
  });
}

/** Frame time over `ms` of steady running (frameStats() then, over every frame and over the drawn ones)
 *  and simulated seconds per wall-clock second. */
async function steady(page, ms) {
  return page.evaluate(async (wait) => {
    const t0 = window.lab.state().time;
    const w0 = performance.now();
    await new Promise((r) => setTimeout(r, wait));
    const stats = window.labView.frameStats();
    return { ...stats, realTime: (window.lab.state().time - t0) / ((performance.now() - w0) / 1000) };
  }, ms);
}

/** The frame time with student code running every tick (the reference student of the API tests, set
 *  with `lab.setStudentCode`) against the lab's own solution on the same page, and the tick of each in
 *  this browser (2000 ticks of the approach across the wrist lock, best of three). */
async function studentCode(page) {
  const source = fs.readFileSync(path.join(root, 'tests/api/students/reference.mjs'), 'utf8');
  await page.evaluate(() => window.lab.loadPreset('approach-across-wrist'));
  const own = await steady(page, 4500);
  // The module imported once, kept on the page for the tick's timing below.
  await page.evaluate(async (src) => {
    const url = URL.createObjectURL(new Blob([src], { type: 'text/javascript' }));
    window.benchStudentCode = { ...(await import(url)) };
    window.lab.setStudentCode(window.benchStudentCode);
    window.lab.loadPreset('approach-across-wrist');
  }, source);
  const student = await steady(page, 4500);
  const tick = await page.evaluate(() => {
    const code = window.benchStudentCode;
    const Lab = window.lab.constructor;
    const time = (c) => {
      let best = Infinity;
      for (let k = 0; k < 3; k++) {
        const lab = new Lab();
        lab.setStudentCode(c);
        lab.loadPreset('approach-across-wrist');
        const t0 = performance.now();
        lab.step(2000);
        best = Math.min(best, (performance.now() - t0) / 2000);
        lab.free();
      }
      return best * 1000;
    };
    return { ownUs: time(null), studentUs: time(code) };
  });
  return { own, student, tick };
}

/** Keeps the arm moving: a singular preset, reloaded every 1.5 s. */
const keepMoving = (page) => page.evaluate(() => {
  window.lab.loadPreset('ready-all-three');
  setInterval(() => window.lab.loadPreset('ready-all-three'), 1500);
});

/** The browser's main-thread work per frame over `ms` of a trace, outside the page's frame callback. */
async function browserWork(page, ms) {
  const cdp = await page.context().newCDPSession(page);
  const events = [];
  cdp.on('Tracing.dataCollected', (e) => events.push(...e.value));
  const complete = new Promise((resolve) => cdp.once('Tracing.tracingComplete', resolve));
  await cdp.send('Tracing.start', { categories: 'devtools.timeline,disabled-by-default-devtools.timeline,blink,cc,gpu', transferMode: 'ReportEvents' });
  await page.waitForTimeout(ms);
  await cdp.send('Tracing.end');
  await complete;
  await cdp.detach();
  const thread = events.find((e) => e.name === 'thread_name' && e.args?.name === 'CrRendererMain');
  const main = events.filter((e) => thread && e.pid === thread.pid && e.tid === thread.tid && e.ph === 'X' && e.dur);
  const frames = main.filter((e) => e.name === 'FireAnimationFrame').length || 1;
  const per = (name) => main.filter((e) => e.name === name).reduce((sum, e) => sum + e.dur / 1000, 0) / frames;
  return {
    frames,
    callbackMs: per('FireAnimationFrame'),
    styleLayoutMs: per('LocalFrameView::RunStyleAndLayoutLifecyclePhases'),
    paintMs: per('LocalFrameView::RunPaintLifecyclePhase') + per('LocalFrameView::RunPrePaintLifecyclePhase'),
    commitMs: per('Commit'),
    canvasReadbackMs: per('GLES2::ReadPixels'),
  };
}

const server = await startServer();
const browser = await launch();
const runs = [];
let work;
let maxDrawRate;
try {
  for (let run = 0; run < RUNS; run++) {
    const { page } = await openLab(browser, server.url);
    const boot = await bootMarks(page);
    await keepMoving(page);
    const [counts0, t0] = await page.evaluate(() => [window.labView.view.renderCounts?.() ?? null, performance.now()]);
    await page.waitForTimeout(SECONDS * 1000);
    const [countsEnd, t1] = await page.evaluate(() => [window.labView.view.renderCounts?.() ?? null, performance.now()]);
    // The targets are judged on the frames that drew (on a software rasteriser at most 30 a second,
    // `view.maxDrawRate`); an undrawn frame costs less, and every frame's figures are printed beside.
    const { drawn, ...every } = await page.evaluate(() => window.labView.frameStats());
    const stats = { ...drawn, every };
    const phases = await page.evaluate(() => window.labView.view.frameBreakdown());
    const fps = await page.evaluate(() => new Promise((done) => {
      let n = 0;
      const t0 = performance.now();
      const tick = () => (++n < 30 ? requestAnimationFrame(tick) : done((n * 1000) / (performance.now() - t0)));
      requestAnimationFrame(tick);
    }));
    const backend = await page.evaluate(() => `${window.labView.backend} (${window.labView.view.adapter})`);
    maxDrawRate = await page.evaluate(() => window.labView.view.maxDrawRate);
    if (run === RUNS - 1) work = await browserWork(page, 3000);
    const counts1 = await page.evaluate(() => window.labView.view.renderCounts?.() ?? null);
    const drawsPerSecond = counts0 && countsEnd ? (countsEnd.presented - counts0.presented) / ((t1 - t0) / 1000) : NaN;
    runs.push({ ...stats, fps, drawsPerSecond, phases, boot, backend, renders: counts1 });
    await page.close();
  }
  const pick = (f) => runs.map(f);
  const med = { medianMs: median(pick((r) => r.medianMs)), p95Ms: median(pick((r) => r.p95Ms)) };
  const first = pick((r) => r.boot.firstFrameMs);
  console.log(`frame budget, headless Chromium, ${runs[0].backend}, arm moving, panel and plots on; ${RUNS} runs of ${SECONDS} s, medians (range):`);
  console.log(`  main-thread time per frame: median ${med.medianMs.toFixed(2)} ms (${range(pick((r) => r.medianMs))}; target ≤ ${TARGET.medianMs} ms: ${verdict(med.medianMs, TARGET.medianMs)}), p95 ${med.p95Ms.toFixed(2)} ms (${range(pick((r) => r.p95Ms))}; target ≤ ${TARGET.p95Ms} ms: ${verdict(med.p95Ms, TARGET.p95Ms)}) over the frames that drew; over every frame ${median(pick((r) => r.every.medianMs)).toFixed(2)} / ${median(pick((r) => r.every.p95Ms)).toFixed(2)} ms; ${median(pick((r) => r.fps)).toFixed(1)} animation frames/s, ${median(pick((r) => r.drawsPerSecond)).toFixed(1)} drawn/s (cap ${maxDrawRate} on this rasteriser)`);
  const names = Object.keys(runs[0].phases);
  if (runs[0].renders) {
    const unchanged = median(pick((r) => r.renders.unchanged / (r.renders.unchanged + r.renders.presented)));
    console.log(`  frames not redrawn because nothing in view changed: ${(100 * unchanged).toFixed(1)} % (the arm is kept moving)`);
  }
  console.log(`  where it goes (median / p95 ms): ${names.map((k) => `${k} ${median(pick((r) => r.phases[k].medianMs)).toFixed(2)} / ${median(pick((r) => r.phases[k].p95Ms)).toFixed(2)}`).join(', ')}`);
  console.log(`  first frame after navigation: ${median(first).toFixed(0)} ms (${range(first).replace(/\.\d\d/g, '')}; the first run's cache cold; target ≤ ${TARGET.firstFrameMs} ms: ${verdict(median(first), TARGET.firstFrameMs)}); on the way (median ms): document ${median(pick((r) => r.boot.documentMs)).toFixed(0)}, wasm module fetched, compiled and instantiated ${median(pick((r) => r.boot.moduleMs)).toFixed(0)}, GPU adapter and device ${median(pick((r) => r.boot.deviceMs)).toFixed(0)}, pipelines (shaders) ${median(pick((r) => r.boot.pipelinesMs)).toFixed(0)}, panel built ${median(pick((r) => r.boot.panelMs)).toFixed(0)}, view started ${median(pick((r) => r.boot.gpuMs)).toFixed(0)}, first frame ${median(first).toFixed(0)}`);
  if (work) {
    console.log(`  the browser's main-thread work per frame outside the callback (trace of the last run, no target): style and layout ${work.styleLayoutMs.toFixed(2)} ms, paint ${work.paintMs.toFixed(2)} ms, compositor commit ${work.commitMs.toFixed(2)} ms (of it reading the WebGL canvas back: ${work.canvasReadbackMs.toFixed(2)} ms); the callback itself ${work.callbackMs.toFixed(2)} ms under tracing`);
  }
  const { page } = await openLab(browser, server.url);
  const code = await studentCode(page);
  await page.close();
  const line = (x) => `median ${x.drawn.medianMs.toFixed(2)} ms, p95 ${x.drawn.p95Ms.toFixed(2)} ms over the frames that drew (every frame ${x.medianMs.toFixed(2)} / ${x.p95Ms.toFixed(2)}), ${x.realTime.toFixed(2)}× real time`;
  console.log(`  with student code every tick (tests/api/students/reference.mjs set through lab.setStudentCode, not the editor's Run, so without the code-insight panel's updates; the approach across the wrist lock, no target): ${line(code.student)}; the lab's own on the same page ${line(code.own)}; the tick in Chromium ${code.tick.studentUs.toFixed(1)} µs against ${code.tick.ownUs.toFixed(1)} µs (${(code.tick.studentUs * 16.7 / 1000).toFixed(2)} ms per 60 Hz frame of 1 kHz ticks)`);
  console.log(JSON.stringify({ ...med, target: TARGET, firstFrameMs: median(first), runs, browserWork: work, studentCode: code }));
} finally {
  await browser.close();
  server.stop();
}
