// Chooses and loads the page's wasm module before any of it is downloaded: the WebGPU module (wgpu's browser
// backend only, a quarter of the size) where the browser has `navigator.gpu` and hands out an adapter, the
// WebGL2 module otherwise. `cargo xtask build` writes both, and pkg/modules.js lists their files with
// content hashes, so the server lets the browser keep them while this table is revalidated on each load.
// Node, the grader and the page's Workers load the renderer-free module at pkg/puma_lab.js instead.
import { modules } from './pkg/modules.js';

/** The folder pkg/modules.js names its files from. */
const pkg = new URL('./pkg/', import.meta.url);

/** The module the page loaded, once it has: { name, exports }. */
let current = null;
const waiting = [];

/** 'webgpu' where the browser offers a WebGPU adapter, else 'webgl2'. Nothing is downloaded to decide. */
export async function chooseModule() {
  if (!navigator.gpu) return { name: 'webgl2', why: 'the browser has no navigator.gpu' };
  try {
    const adapter = await navigator.gpu.requestAdapter({ powerPreference: 'high-performance' });
    if (adapter) return { name: 'webgpu', why: null };
    return { name: 'webgl2', why: 'navigator.gpu offers no adapter' };
  } catch (error) {
    return { name: 'webgl2', why: `navigator.gpu.requestAdapter failed: ${error}` };
  }
}

/** Downloads and instantiates module `name` ('webgpu' or 'webgl2'); resolves to its exports. */
export async function loadModule(name) {
  const files = modules[name];
  if (!files) throw new Error(`no module named '${name}' in pkg/modules.js`);
  const exports = await import(new URL(files.js, pkg).href);
  await exports.default({ module_or_path: new URL(files.wasm, pkg) });
  return exports;
}

/** Records `exports` as the page's module, for `labModule()`. */
export function setLabModule(name, exports) {
  current = { name, exports };
  for (const resolve of waiting.splice(0)) resolve(exports);
}

/** The page's module's exports (Lab, gradeAssignment, …), once main.js has loaded one. Scripts of the page
 *  other than main.js use this rather than importing a module themselves, so that the page holds one. */
export function labModule() {
  if (current) return Promise.resolve(current.exports);
  return new Promise((resolve) => waiting.push(resolve));
}
