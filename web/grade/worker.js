// The page's grading worker ("Check my code"): loads the lab's module, imports the student's code (text
// from the editor, as an ES module from a Blob URL; never evaluated in the page itself) and grades the
// scenarios it is sent, one message each, so the page stays responsive and can show progress. The page
// terminates this worker when a scenario takes too long (code that never returns).
import init, { gradeAssignment } from '../pkg/puma_lab.js';

const FUNCTIONS = ['getNonsingularSelection', 'getEscapeTorque', 'opDynamics'];
let code = null;

/** What went wrong, in one line, with the line number in the student's code when the stack has it. */
function describe(error) {
  const text = error instanceof Error ? `${error.name}: ${error.message}` : String(error);
  const line = error instanceof Error ? String(error.stack ?? '').match(/blob:[^\s)]*:(\d+):\d+/)?.[1] : null;
  return (line ? `${text} (line ${line})` : text).slice(0, 300);
}

async function load(text) {
  await init();
  if (text == null) return [];
  const url = URL.createObjectURL(new Blob([text], { type: 'text/javascript' }));
  try {
    const module = await import(url);
    code = Object.fromEntries(FUNCTIONS.filter((name) => name in module).map((name) => [name, module[name]]));
  } finally {
    URL.revokeObjectURL(url);
  }
  const found = Object.keys(code);
  if (found.length === 0) throw new Error(`the code exports none of ${FUNCTIONS.join(', ')}`);
  return found;
}

self.onmessage = async ({ data }) => {
  if (data.type === 'load') {
    try {
      self.postMessage({ type: 'loaded', functions: await load(data.text) });
    } catch (error) {
      self.postMessage({ type: 'failed', message: `your code could not be loaded: ${describe(error)}` });
    }
    return;
  }
  if (data.type === 'grade') {
    const started = performance.now();
    try {
      const report = gradeAssignment(code, { seed: data.seed, random: data.random, scenarios: [data.name], series: true });
      self.postMessage({ type: 'graded', scenario: report.scenarios[0], ms: performance.now() - started });
    } catch (error) {
      self.postMessage({ type: 'error', name: data.name, message: describe(error) });
    }
  }
};
