// The instructor's grader behind `cargo xtask grade`: grades a student's ES module (exporting any of
// getNonsingularSelection, getEscapeTorque, opDynamics) on the grading suite in Node, prints the report
// table and, with --json, writes Gradescope's results.json.
//
//   node xtask/grade.mjs (FILE.js | --own-solution) [--json OUT] [--seed N] [--random N] [--timeout S]
//
// The student's module runs only inside a worker thread: first one that imports it (a module that throws
// at import, never finishes importing, or exports none of the three functions fails every scenario with
// that reason), then one that runs the scenarios one by one. A scenario that does not finish within the
// timeout (an endless loop in the student's code) has its worker terminated and fails with that reason;
// a fresh worker runs the next (after the first timeout, a spare one loads while each scenario runs).
// Nothing the student's code does can crash the grader: it always writes a report and exits 0 once it
// has one (2 for a usage error).
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { Worker, isMainThread, parentPort, workerData } from 'node:worker_threads';

const here = path.dirname(fileURLToPath(import.meta.url));
const pkg = path.resolve(here, '../web/pkg');
const FUNCTIONS = ['getNonsingularSelection', 'getEscapeTorque', 'opDynamics'];

async function loadLab() {
  const lab = await import(pathToFileURL(path.join(pkg, 'puma_lab.js')).href);
  lab.initSync({ module: fs.readFileSync(path.join(pkg, 'puma_lab_bg.wasm')) });
  return lab;
}

/** A thrown value in one line, with the student file's line number when its stack names one. */
function describeThrown(error, file) {
  const text = error instanceof Error ? `${error.name}: ${error.message}` : String(error);
  const stack = error instanceof Error && typeof error.stack === 'string' ? error.stack : '';
  const name = file ? path.basename(file) : null;
  const at = name ? stack.split('\n').find((l) => l.includes(name)) : null;
  const line = at?.match(/:(\d+):\d+\)?\s*$/)?.[1];
  return (line ? `${text} (line ${line})` : text).slice(0, 300);
}

/** The student's functions: an object with those of the three it exports (throws when none). */
async function importStudent(file) {
  const module = await import(pathToFileURL(path.resolve(file)).href);
  const code = {};
  for (const name of FUNCTIONS) {
    if (name in module) code[name] = module[name];
  }
  if (Object.keys(code).length === 0) {
    const found = Object.keys(module);
    throw new Error(`the module exports none of ${FUNCTIONS.join(', ')}` +
      (found.length ? ` (it exports ${found.slice(0, 5).join(', ')})` : ' (it exports nothing)'));
  }
  return code;
}

// ---- the worker: import, then grade the scenarios it is sent, one message each ----
async function workerMain() {
  const { file, seed, random, task } = workerData;
  try {
    const lab = await loadLab();
    // The import probe's time limit starts here, when the grader says go: loading the lab is the
    // machine's part, not the code's.
    if (task === 'import') {
      parentPort.postMessage({ labLoaded: true });
      await new Promise((go) => parentPort.once('message', go));
    }
    const code = file ? await importStudent(file) : null;
    if (task === 'import') {
      parentPort.postMessage({ imported: code ? Object.keys(code) : [] });
      return;
    }
    parentPort.on('message', (name) => {
      try {
        const report = lab.gradeAssignment(code, { seed, random, scenarios: [name] });
        parentPort.postMessage({ name, scenario: report.scenarios[0] });
      } catch (error) {
        parentPort.postMessage({ name, error: describeThrown(error, file) });
      }
    });
    parentPort.postMessage({ ready: true });
  } catch (error) {
    parentPort.postMessage({ failed: describeThrown(error, file) });
  }
}

// ---- the main thread ----
function usage(message) {
  console.error(`grade: ${message}\nusage: cargo xtask grade (FILE.js | --own-solution) [--json OUT] [--seed N] ` +
    '[--random N] [--timeout S]');
  process.exit(2);
}

function parseArgs(argv) {
  const out = { file: null, own: false, json: null, seed: 1, random: 2, timeout: 30 };
  const number = (flag, value, max) => {
    const x = Number(value);
    if (value === undefined || !Number.isInteger(x) || x < 0 || x > max) {
      usage(`${flag} takes a whole number from 0 to ${max}, got ${value ?? 'nothing'}`);
    }
    return x;
  };
  for (let i = 0; i < argv.length; i++) {
    const arg = argv[i];
    if (arg === '--json') out.json = argv[++i] ?? usage('--json takes a file name');
    else if (arg === '--seed') out.seed = number('--seed', argv[++i], Number.MAX_SAFE_INTEGER);
    else if (arg === '--random') out.random = number('--random', argv[++i], 20);
    else if (arg === '--timeout') {
      const value = argv[++i];
      out.timeout = Number(value);
      if (!(out.timeout > 0 && out.timeout <= 3600)) usage(`--timeout takes seconds in (0, 3600], got ${value ?? 'nothing'}`);
    }
    else if (arg === '--own-solution') out.own = true;
    else if (arg.startsWith('--')) usage(`unknown option ${arg}`);
    else if (out.file) usage(`one file only (got ${out.file} and ${arg})`);
    else out.file = arg;
  }
  if (!out.own && !out.file) usage('name the student\'s ES module, or --own-solution');
  if (out.own && out.file) usage('a file or --own-solution, not both');
  if (out.file && !fs.existsSync(out.file)) usage(`no such file: ${out.file}`);
  return out;
}

/** A grading worker that passed the import probe gets at least this long to load the lab and the code
 *  again [s]: a slower start there is the machine's, not the code's. */
const WORKER_START_SECONDS = 10;

/** Starts a worker: `{ worker, first }`, `first` its first message (no time limit: see `within`). */
function start(data) {
  const worker = new Worker(fileURLToPath(import.meta.url), { workerData: data, stdout: true, stderr: true });
  worker.stdout.resume();
  worker.stderr.resume();
  return { worker, first: next(worker, null) };
}

/** The first message of a started worker within `seconds` from now (a spare's time starts when it is
 *  needed, not when it was started), or `{ timedOut }` (it is then terminated). */
function within({ worker, first }, seconds) {
  let timer;
  const limit = new Promise((resolve) => {
    timer = setTimeout(() => {
      worker.terminate();
      resolve({ timedOut: true });
    }, seconds * 1000);
  });
  return Promise.race([first, limit]).finally(() => clearTimeout(timer));
}

/** The worker's next message, or `{ timedOut }` after `seconds` (null: no limit) / `{ failed }` (it is
 *  then terminated). */
function next(worker, seconds) {
  return new Promise((resolve) => {
    const done = (value) => {
      clearTimeout(timer);
      worker.off('message', onMessage);
      worker.off('error', onError);
      worker.off('exit', onExit);
      resolve(value);
    };
    const onMessage = (message) => done(message);
    const onError = (error) => done({ failed: describeThrown(error, workerData?.file) });
    const onExit = (code) => done({ failed: `the worker exited (code ${code})` });
    const timer = seconds == null ? null : setTimeout(() => {
      worker.terminate();
      done({ timedOut: true });
    }, seconds * 1000);
    worker.on('message', onMessage);
    worker.on('error', onError);
    worker.on('exit', onExit);
  });
}

function failing(name, description, message) {
  return {
    name, description, passed: false, reached: false, timeToGoal: null, finalPositionError: null,
    finalAngleError: null, peakTorqueRatio: null, diverged: false, message,
  };
}

async function gradeAll(options, names, descriptions) {
  const data = { file: options.own ? null : path.resolve(options.file), seed: options.seed, random: options.random };
  // First the import alone: a module that fails there fails every scenario for that reason.
  const probe = start({ ...data, task: 'import' });
  // First the lab's own module (the machine's time, with the grade workers' allowance), then the code's
  // import within the timeout.
  let imported = await within(probe, Math.max(options.timeout, WORKER_START_SECONDS));
  if (imported.labLoaded) {
    const answer = next(probe.worker, options.timeout);
    probe.worker.postMessage('go');
    imported = await answer;
  }
  probe.worker.terminate();
  let failure = null;
  if (imported.timedOut) failure = `importing the module did not finish within ${options.timeout} s`;
  else if (imported.failed) failure = `the module could not be loaded: ${imported.failed}`;
  if (failure) return { imported: [], failure, scenarios: names.map((n) => failing(n, descriptions[n], failure)) };

  const scenarios = [];
  let current = null;
  // Once a scenario has timed out, a spare worker starts (the lab's module and the code loaded) while the
  // next one runs, so that each later timeout goes on at once.
  let spare = null;
  let keepSpare = false;
  for (const name of names) {
    if (!current) {
      current = spare ?? start({ ...data, task: 'grade' });
      spare = keepSpare ? start({ ...data, task: 'grade' }) : null;
      const ready = await within(current, Math.max(options.timeout, WORKER_START_SECONDS));
      if (!ready.ready) {
        const limit = Math.max(options.timeout, WORKER_START_SECONDS);
        scenarios.push(failing(name, descriptions[name], ready.failed ?? `the grading worker did not start within ${limit} s`));
        current.worker.terminate();
        current = null;
        continue;
      }
    }
    current.worker.postMessage(name);
    const started = Date.now();
    const answer = await next(current.worker, options.timeout);
    if (answer.scenario) {
      scenarios.push({ ...answer.scenario, wallSeconds: (Date.now() - started) / 1000 });
      continue;
    }
    const why = answer.timedOut
      ? `timed out: the scenario did not finish within ${options.timeout} s (an endless loop in the code?)`
      : `the grader could not run it: ${answer.error ?? answer.failed}`;
    if (answer.timedOut) keepSpare = true;
    scenarios.push(failing(name, descriptions[name], why));
    current.worker.terminate();
    current = null;
  }
  current?.worker.terminate();
  spare?.worker.terminate();
  return { imported: imported.imported, scenarios };
}

function figures(s) {
  const mm = s.finalPositionError == null ? '–' : (s.finalPositionError * 1e3).toFixed(1);
  const deg = s.finalAngleError == null ? '–' : (s.finalAngleError * 180 / Math.PI).toFixed(1);
  return {
    time: s.timeToGoal == null ? (s.diverged ? 'diverged' : '–') : s.timeToGoal.toFixed(2),
    error: `${mm} mm, ${deg}°`,
    ratio: s.peakTorqueRatio == null ? '–' : s.peakTorqueRatio.toFixed(2),
  };
}

function table(scenarios) {
  const rows = scenarios.map((s) => {
    const f = figures(s);
    return [s.name, s.passed ? 'pass' : 'FAIL', f.time, f.error, f.ratio, s.message];
  });
  const head = ['scenario', 'result', 'time to goal [s]', 'final error', 'peak torque ratio', 'message'];
  const widths = head.map((h, k) => Math.max(h.length, ...rows.map((r) => (k < 5 ? r[k].length : 0))));
  const line = (r) => r.map((c, k) => (k < 5 ? c.padEnd(widths[k]) : c)).join('  ');
  return [line(head), ...rows.map(line)].join('\n');
}

function gradescope(result, options, seconds) {
  return {
    score: result.passed,
    max_score: result.total,
    execution_time: Math.round(seconds),
    output: `PUMA Lab grading suite (seed ${options.seed}, ${options.random} random scenarios per lock set): ` +
      `${result.passed} of ${result.total} passed.` +
      (result.imported.length ? ` Functions found: ${result.imported.join(', ')}.` : '') +
      (result.failure ? ` ${result.failure}.` : ''),
    tests: result.scenarios.map((s) => {
      const f = figures(s);
      return {
        name: s.name,
        score: s.passed ? 1 : 0,
        max_score: 1,
        status: s.passed ? 'passed' : 'failed',
        output: `${s.description}\n${s.passed ? 'Passed' : 'Failed'}: ${s.message}` +
          (s.peakTorqueRatio == null ? '' :
            `\ntime to goal ${f.time} s; final error ${f.error}; peak torque ratio ${f.ratio}`),
      };
    }),
  };
}

async function main() {
  const options = parseArgs(process.argv.slice(2));
  const started = Date.now();
  const lab = await loadLab();
  const names = lab.gradingScenarioNames({ seed: options.seed, random: options.random });
  const descriptions = Object.fromEntries(
    [...names.map((n) => [n, `${n} (not run)`]), ...lab.Lab.presets().map((p) => [p.name, p.description])]
      .filter(([n]) => names.includes(n)));
  const graded = await gradeAll(options, names, descriptions);
  const passed = graded.scenarios.filter((s) => s.passed).length;
  const result = { ...graded, passed, total: graded.scenarios.length };
  const seconds = (Date.now() - started) / 1000;
  console.log(table(result.scenarios));
  console.log(`\n${options.own ? 'the lab\'s own solution' : options.file}: ${passed} of ${result.total} passed ` +
    `(seed ${options.seed}, ${options.random} random per lock set) in ${seconds.toFixed(2)} s`);
  if (options.json) {
    fs.writeFileSync(options.json, `${JSON.stringify(gradescope(result, options, seconds), null, 2)}\n`);
    console.log(`wrote ${options.json} (Gradescope results.json)`);
  }
}

if (isMainThread) {
  main().catch((error) => {
    console.error(`grade: ${error?.stack ?? error}`);
    process.exit(1);
  });
} else {
  workerMain();
}
