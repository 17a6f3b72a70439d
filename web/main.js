// Boots PUMA Lab in the page: loads the wasm module, creates the Lab and the 3D view, runs the frame
// loop. The lab logic lives in Rust; this file only wires the module to the document.
import init, { Lab, start } from './pkg/puma_lab.js';

const status = document.getElementById('status');
const canvas = document.getElementById('view');

function showError(text) {
  const box = document.getElementById('message');
  box.textContent = text; // never injected as HTML
  box.hidden = false;
  status.textContent = 'Not running';
}

/** Main-thread time per frame over the last frames (simulation + scene + render submission). */
const frameTimes = [];
function frameStats() {
  const sorted = [...frameTimes].sort((a, b) => a - b);
  const at = (p) => (sorted.length ? sorted[Math.min(sorted.length - 1, Math.floor(p * sorted.length))] : 0);
  return { frames: sorted.length, medianMs: at(0.5), p95Ms: at(0.95) };
}

async function boot() {
  await init();
  const lab = new Lab();
  window.lab = lab;
  let view;
  try {
    view = await start(canvas);
  } catch (error) {
    window.labView = { backend: 'none', frameStats };
    showError(`PUMA Lab needs WebGPU or WebGL2 to draw the arm, and neither is available here: ${error}`);
    document.body.dataset.ready = '1';
    return;
  }
  /** Canvas-relative CSS pixels → client pixels. */
  const toClient = ([x, y]) => {
    const rect = canvas.getBoundingClientRect();
    return [x + rect.left, y + rect.top];
  };
  const gizmoHandles = () => {
    const local = view.gizmoHandles();
    return Object.fromEntries(Object.entries(local).map(([name, xy]) => [name, toClient(xy)]));
  };
  window.labView = { backend: view.backend, view, frameStats, gizmoHandles };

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
  status.textContent = `Rendering with ${view.backend === 'webgpu' ? 'WebGPU' : 'WebGL2'}`;
  let last = performance.now();
  let first = true;
  const frame = (now) => {
    const begin = performance.now();
    const drew = view.frame(lab, (now - last) / 1000);
    last = now;
    frameTimes.push(performance.now() - begin);
    if (frameTimes.length > 240) frameTimes.shift();
    if (first && drew) {
      first = false;
      document.body.dataset.ready = '1';
    }
    requestAnimationFrame(frame);
  };
  requestAnimationFrame(frame);
}

boot().catch((error) => {
  showError(`PUMA Lab failed to start: ${error}`);
  console.error(error);
});
