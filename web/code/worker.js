// The check run of the "Your code" section, in a module Worker: before the page's lab runs new code,
// this worker loads it, installs it on a lab of its own in the page's state and steps it, then on the
// singular scenarios. The page terminates the worker when a heartbeat is late (an endless loop in the
// code); the page itself never runs code that has not come back from here.
//
// Messages from the page: { text, snapshot: { settings, q, mode, goal, jointGoal } }.
// Messages to the page: { type: 'ready' } once the module is up; { type: 'beat', phase } often while
// stepping; { type: 'loaded', exports } after the code was imported; then { type: 'done', ticks, faults }
// or { type: 'failed', stage, message, line }.
import init, { Lab } from '../pkg/puma_lab.js';

/** Simulated time of the check run in the page's state [s], and on each singular scenario. */
const PAGE_SECONDS = 1.5;
const PRESET_SECONDS = 0.25;
/** Ticks between heartbeats (a few ms of stepping). */
const BEAT_TICKS = 25;
const FUNCTIONS = ['getNonsingularSelection', 'getEscapeTorque', 'opDynamics'];

/** The first `blob:` line number in an error's stack: where the student's module threw. */
function lineOf(error, url) {
  const stack = String(error?.stack ?? '');
  for (const frame of stack.split('\n')) {
    const at = frame.indexOf(url);
    if (at < 0) continue;
    const match = frame.slice(at + url.length).match(/^:(\d+):(\d+)/);
    if (match) return Number(match[1]);
  }
  return null;
}

const describe = (error) => (error instanceof Error ? `${error.name}: ${error.message}` : String(error));

/** Steps `lab` for `seconds` of simulated time, beating every few ticks; returns the ticks stepped and
 *  the fault that stopped it, if any. */
function run(lab, seconds, phase) {
  const ticks = Math.round(seconds * lab.settings().servoRate);
  for (let done = 0; done < ticks; done += BEAT_TICKS) {
    const n = Math.min(BEAT_TICKS, ticks - done);
    lab.step(n);
    postMessage({ type: 'beat', phase });
    const state = lab.state();
    if (state.diverged) return { ticks: done + n, fault: { phase, message: state.message } };
  }
  return { ticks, fault: null };
}

async function check({ text, snapshot }) {
  const url = URL.createObjectURL(new Blob([text], { type: 'text/javascript' }));
  let module;
  try {
    module = await import(url);
  } catch (error) {
    // A syntax error has no line in its stack here; the page finds it (the module never ran).
    postMessage({ type: 'failed', stage: 'load', name: error?.name ?? '', message: describe(error), line: lineOf(error, url) });
    return;
  } finally {
    URL.revokeObjectURL(url);
  }
  const code = {};
  for (const name of FUNCTIONS) if (name in module) code[name] = module[name];
  postMessage({ type: 'loaded', exports: Object.keys(code) });
  const lab = new Lab(snapshot.settings);
  try {
    lab.setStudentCode(code);
  } catch (error) {
    postMessage({ type: 'failed', stage: 'install', message: describe(error), line: null });
    return;
  }
  const faults = [];
  let ticks = 0;
  const tally = ({ ticks: n, fault }) => {
    ticks += n;
    if (fault) faults.push(fault);
  };
  lab.reset(snapshot.q);
  lab.setMode(snapshot.mode);
  lab.setJointGoal(snapshot.jointGoal);
  lab.setGoal(snapshot.goal);
  tally(run(lab, PAGE_SECONDS, 'the page\'s state'));
  // Then every scenario that starts in or near a lock, where the selection and escape are called.
  for (const preset of Lab.presets()) {
    if (preset.name === 'far-from-singular') continue;
    lab.loadPreset(preset.name);
    tally(run(lab, PRESET_SECONDS, `scenario ${preset.name}`));
  }
  lab.free();
  postMessage({ type: 'done', ticks, faults });
}

await init();
self.onmessage = (event) => {
  check(event.data).catch((error) => postMessage({ type: 'failed', stage: 'check', message: describe(error), line: null }));
};
postMessage({ type: 'ready' });
