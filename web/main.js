// Boots PUMA Lab in the page: loads the wasm module, creates the Lab and the 3D view, runs the frame
// loop. The lab logic lives in Rust; this file only wires the module to the document. The page never dies
// silently: an exception in the frame loop, a lost GPU device or a page not ready within 10 s shows a
// message over the view with a Reload button, and the status line says "Stopped".

const status = document.getElementById('status');
/** The view's canvas; replaced by a fresh one when the WebGPU module falls back to the WebGL2 one. */
let canvas = document.getElementById('view');
/** How long the page may take to draw its first frame before it says so [ms]. */
const READY_TIMEOUT_MS = 10_000;

/** What boot is doing, for the not-ready message. */
let stage = 'loading the program';
/** Set once the page has stopped for good (the frame loop ends). */
let stopped = false;

/** Shows `text` over the view with a Reload button and "Stopped" in the status line. */
function showFailure(text) {
  document.getElementById('failure-text').textContent = text; // never injected as HTML
  document.getElementById('failure').hidden = false;
  status.textContent = 'Stopped';
  document.body.dataset.stopped = '1';
}

/** Stops the frame loop for good and says why. */
function stop(text, error) {
  if (stopped) return;
  stopped = true;
  showFailure(error === undefined ? text : `${text}: ${error instanceof Error ? error.message : String(error)}`);
  if (error !== undefined) console.error(error);
}

document.getElementById('failure-reload').addEventListener('click', () => window.location.reload());
const readyTimer = setTimeout(() => {
  if (document.body.dataset.ready !== '1' && !stopped) {
    showFailure(`The page is not ready after ${READY_TIMEOUT_MS / 1000} s (still ${stage}). A slow connection or a busy ` +
      'machine may only need more time; if nothing changes, reload the page.');
  }
}, READY_TIMEOUT_MS);

/** The page became ready after all: a not-ready message goes away. */
function ready() {
  clearTimeout(readyTimer);
  document.body.dataset.ready = '1';
  if (!stopped && document.body.dataset.stopped === '1') {
    document.getElementById('failure').hidden = true;
    delete document.body.dataset.stopped;
    status.textContent = renderingText();
  }
}

function showError(text) {
  const box = document.getElementById('message');
  box.textContent = text; // never injected as HTML
  box.hidden = false;
  status.textContent = 'Not running';
}

/** Main-thread time per frame over the last frames (simulation + scene + render submission), and the same
 *  over the frames among them that drew (on a software rasteriser the view draws at most 30 a second,
 *  `view.maxDrawRate`, and an undrawn frame costs less). */
const frameTimes = [];
function frameStats() {
  const stats = (times) => {
    const sorted = [...times].sort((a, b) => a - b);
    const at = (p) => (sorted.length ? sorted[Math.min(sorted.length - 1, Math.floor(p * sorted.length))] : 0);
    return { frames: sorted.length, medianMs: at(0.5), p95Ms: at(0.95) };
  };
  return { ...stats(frameTimes.map((f) => f.ms)), drawn: stats(frameTimes.filter((f) => f.drew).map((f) => f.ms)) };
}

/** What the status line says while the page draws: the renderer, and why it is not WebGPU after a fallback. */
function renderingText() {
  const view = window.labView;
  const name = view?.backend === 'webgpu' ? 'WebGPU' : 'WebGL2';
  return view?.fallback ? `Rendering with ${name} (the WebGPU module found no GPU device)` : `Rendering with ${name}`;
}

/** Starts the view of module `exports` on the canvas; on failure returns the error instead. */
async function startView(exports) {
  try {
    return { view: await exports.start(canvas) };
  } catch (error) {
    return { error };
  }
}

async function boot() {
  // The loader is imported here rather than at the top, so that a module that fails to load is reported
  // like any other failure instead of leaving this script unrun. It picks the module before downloading it.
  stage = 'choosing the renderer';
  const { chooseModule, loadModule, setLabModule } = await import('./loader.js');
  let { name } = await chooseModule();
  stage = 'loading the simulation module';
  let exports = await loadModule(name);
  performance.mark('puma:module');
  let lab = new exports.Lab();
  window.lab = lab;
  stage = 'opening the GPU';
  let { view, error } = await startView(exports);
  let fallback = null;
  if (!view && name === 'webgpu') {
    // An adapter but no device: the WebGL2 module, on a fresh canvas (this one holds a WebGPU context,
    // and a canvas never changes its context type).
    const why = String(error instanceof Error ? error.message : error).split('\n')[0]; // not the stack
    fallback = `the WebGPU module could not open the GPU (${why}); the WebGL2 module was loaded instead`;
    console.warn(`PUMA Lab: ${fallback}`);
    lab.free();
    const fresh = canvas.cloneNode(false);
    canvas.replaceWith(fresh);
    canvas = fresh;
    name = 'webgl2';
    stage = 'loading the simulation module';
    exports = await loadModule(name);
    lab = new exports.Lab();
    window.lab = lab;
    stage = 'opening the GPU';
    ({ view, error } = await startView(exports));
  }
  setLabModule(name, exports);
  if (!view) {
    window.labView = { backend: 'none', module: name, fallback, frameStats };
    clearTimeout(readyTimer);
    showError(`PUMA Lab needs WebGPU or WebGL2 to draw the arm, and neither is available here: ${error}`);
    document.body.dataset.ready = '1';
    return;
  }
  performance.mark('puma:gpu');
  stage = 'drawing the first frame';
  /** Canvas-relative CSS pixels → client pixels. */
  const toClient = ([x, y]) => {
    const rect = canvas.getBoundingClientRect();
    return [x + rect.left, y + rect.top];
  };
  const gizmoHandles = () => {
    const local = view.gizmoHandles();
    return Object.fromEntries(Object.entries(local).map(([name, xy]) => [name, toClient(xy)]));
  };
  // `module` is the wasm module the page loaded ('webgpu' or 'webgl2'); `fallback` says why it is not the
  // WebGPU one although the browser offered an adapter (null otherwise).
  window.labView = { backend: view.backend, module: name, fallback, view, frameStats, gizmoHandles };

  // DOM events become commands for the next frame (the frame loop is one-way).
  canvas.addEventListener('pointerdown', (e) => {
    canvas.setPointerCapture(e.pointerId);
    view.pointerDown(e.pointerId, e.offsetX, e.offsetY, e.button, e.shiftKey);
  });
  canvas.addEventListener('pointermove', (e) => view.pointerMove(e.pointerId, e.offsetX, e.offsetY));
  for (const type of ['pointerup', 'pointercancel']) canvas.addEventListener(type, (e) => view.pointerUp(e.pointerId));
  canvas.addEventListener('wheel', (e) => { e.preventDefault(); view.wheelAt(e.deltaY, e.offsetX, e.offsetY); }, { passive: false });
  canvas.addEventListener('contextmenu', (e) => e.preventDefault());
  document.getElementById('reset-view').addEventListener('click', () => view.resetView());
  document.getElementById('notice-close').addEventListener('click', () => { document.getElementById('notice').hidden = true; });
  status.textContent = renderingText();
  // A lost GPU: the WebGL2 context (the canvas says so) or the WebGPU device (the view records it).
  canvas.addEventListener('webglcontextlost', (e) => {
    e.preventDefault();
    stop('The WebGL2 context was lost (the GPU was reset or the browser reclaimed it); the view cannot draw any more');
  });
  let last = performance.now();
  let first = true;
  // A hidden tab draws nothing and steps nothing; on its return the clock starts from then, so the lab
  // does not try to catch up on the time away (the session also caps one frame at 0.1 s).
  document.addEventListener('visibilitychange', () => { last = performance.now(); });
  const frame = (now) => {
    if (stopped) return;
    if (document.visibilityState === 'hidden') {
      last = now;
      requestAnimationFrame(frame);
      return;
    }
    const begin = performance.now();
    let drew;
    try {
      drew = view.frame(lab, Math.max(0, now - last) / 1000);
    } catch (error) {
      stop('The frame loop failed', error);
      return;
    }
    const lost = view.lost;
    if (lost) {
      stop(`The WebGPU device was lost (${lost}); the view cannot draw any more`);
      return;
    }
    last = now;
    frameTimes.push({ ms: performance.now() - begin, drew });
    if (frameTimes.length > 240) frameTimes.shift();
    if (first && drew) {
      first = false;
      // Navigation start (performance.timeOrigin) to the end of the first frame whose render was submitted.
      performance.mark('puma:first-frame');
      ready();
    }
    requestAnimationFrame(frame);
  };
  requestAnimationFrame(frame);
  // The "Your code" section (web/code/): its editor bundle loads after the lab is up and drawing.
  import('./code/panel.js')
    .then(({ mountCode }) => mountCode())
    .catch((error) => console.error('the "Your code" section did not load', error));
}

boot().catch((error) => stop('PUMA Lab failed to start', error));
