// Boots PUMA Lab in the page: loads the wasm module, starts the 3D view, runs the frame loop.
// The page logic lives in Rust; this file only wires the module to the document.
import init, { start } from './pkg/puma_lab.js';

const status = document.getElementById('status');
const canvas = document.getElementById('view');

function showError(text) {
  const box = document.getElementById('message');
  box.textContent = text; // never injected as HTML
  box.hidden = false;
  status.textContent = 'Not running';
}

async function boot() {
  await init();
  let view;
  try {
    view = await start(canvas);
  } catch (error) {
    window.labView = { backend: 'none' };
    showError(`PUMA Lab needs WebGPU or WebGL2 to draw the arm, and neither is available here: ${error}`);
    document.body.dataset.ready = '1';
    return;
  }
  window.labView = { backend: view.backend, view };
  status.textContent = `Rendering with ${view.backend === 'webgpu' ? 'WebGPU' : 'WebGL2'}`;
  let first = true;
  const frame = () => {
    const drew = view.frame();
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
