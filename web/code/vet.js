// Loading a student's code safely: the check run in a Worker under a watchdog (worker.js), the module
// itself for the page's lab, and the line of a syntax error. The code only ever comes from the editor
// (or localStorage, which the editor filled); it is loaded as an ES module from a Blob URL, never with
// eval, and never from the page's link.

/** How long the check run may go without a heartbeat before its worker is ended [ms]. */
export const WATCHDOG_MS = 2000;
/** How long the worker may take to start the wasm module [ms] (a slow machine; not the student's code). */
const START_MS = 30_000;
/** The longest whole check run [ms], beats or not. */
const CHECK_MS = 30_000;

/** A Blob URL holding `text` as a JavaScript module (revoke it when done). */
export function moduleUrl(text) {
  return URL.createObjectURL(new Blob([text], { type: 'text/javascript' }));
}

/** What the page's lab is doing, for the worker to start its own lab there. */
export function snapshotOf(lab) {
  const s = lab.state();
  const { position, orientation } = s.goal;
  return { settings: lab.settings(), q: s.q, mode: s.mode, goal: { position, orientation }, jointGoal: s.goal.jointGoal ?? s.jointGoal ?? s.q };
}

/**
 * Checks `text` in a fresh Worker on a lab in `snapshot`'s state. Resolves to
 * `{ ok: true, exports, ticks, faults }` or `{ ok: false, stage, message, line }`, where stage is
 * 'timeout' (the watchdog ended it), 'load' (it did not import), 'install' or 'check'. Never rejects.
 */
export function vet(text, snapshot) {
  return new Promise((resolve) => {
    let worker;
    try {
      worker = new Worker(new URL('./worker.js', import.meta.url), { type: 'module' });
    } catch (error) {
      resolve({ ok: false, stage: 'check', message: `the check run could not start: ${error}`, line: null });
      return;
    }
    let timer = null;
    let phase = 'loading your module';
    let exports = [];
    const started = performance.now();
    const finish = (result) => {
      clearTimeout(timer);
      worker.terminate();
      resolve(result);
    };
    const arm = (ms, onTimeout) => {
      clearTimeout(timer);
      timer = setTimeout(onTimeout, ms);
    };
    const hung = () => finish({
      ok: false,
      stage: 'timeout',
      message: `your code did not return within ${WATCHDOG_MS / 1000} s (while ${phase}); an infinite loop?`,
      line: null,
      exports,
    });
    arm(START_MS, () => finish({ ok: false, stage: 'check', message: 'the check run did not start (the wasm module did not load in the worker)', line: null }));
    worker.onerror = (event) => {
      event.preventDefault?.();
      finish({ ok: false, stage: 'check', message: `the check run failed: ${event.message || 'the worker did not load'}`, line: null });
    };
    worker.onmessage = ({ data }) => {
      if (data.type === 'ready') {
        arm(WATCHDOG_MS, hung);
        worker.postMessage({ text, snapshot });
      } else if (data.type === 'beat' || data.type === 'loaded') {
        if (data.type === 'loaded') exports = data.exports;
        phase = data.type === 'beat' ? `stepping ${data.phase}` : 'stepping the page\'s state';
        if (performance.now() - started > CHECK_MS) {
          finish({ ok: false, stage: 'timeout', message: `the check run took over ${CHECK_MS / 1000} s; is your code very slow?`, line: null });
        } else {
          arm(WATCHDOG_MS, hung);
        }
      } else if (data.type === 'done') {
        finish({ ok: true, exports, ticks: data.ticks, faults: data.faults });
      } else if (data.type === 'failed') {
        finish({ ok: false, stage: data.stage, name: data.name, message: data.message, line: data.line });
      }
    };
  });
}

/**
 * The line and column of the syntax error in `text`, found by letting the browser parse it as a module
 * script (a module with a syntax error never runs, so nothing of it executes); null when it parses.
 */
export function syntaxErrorAt(text) {
  return new Promise((resolve) => {
    const url = moduleUrl(text);
    const script = document.createElement('script');
    const done = (where) => {
      window.removeEventListener('error', onError, true);
      script.remove();
      URL.revokeObjectURL(url);
      resolve(where);
    };
    const onError = (event) => {
      if (event.filename !== url) return;
      event.preventDefault();
      event.stopImmediatePropagation();
      done({ line: event.lineno, column: event.colno, message: event.message });
    };
    window.addEventListener('error', onError, true);
    // Called only for text whose import in the worker failed with a SyntaxError and no line in the stack
    // (a parse error, not one thrown while running), so this parse fails the same way and nothing runs.
    script.type = 'module';
    script.src = url;
    script.onload = () => done(null);
    setTimeout(() => done(null), 2000);
    document.head.append(script);
  });
}

/** Imports `text` as a module in the page and returns the handout's functions it exports. */
export async function loadModule(text) {
  const url = moduleUrl(text);
  try {
    const module = await import(url);
    const code = {};
    for (const name of ['getNonsingularSelection', 'getEscapeTorque', 'opDynamics']) {
      if (name in module) code[name] = module[name];
    }
    return code;
  } finally {
    URL.revokeObjectURL(url);
  }
}
