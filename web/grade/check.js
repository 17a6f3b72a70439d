// "Check my code": grades the student's code (from the editor, `window.labCode.text()`; the lab's own
// solution when the page has no editor) on the grading suite in a module Worker (web/grade/worker.js), with
// a progress bar, then shows the report card: one row per scenario, each a button that loads that scenario
// on the live arm. "Download report" writes one self-contained HTML file (card, plots as images, settings,
// code, notes); "CSV of this run" the live plots' series. Every text from the code or the report is set as
// text, never as HTML.
import { labModule } from '../loader.js';

// The page's own module (web/loader.js picks WebGPU or WebGL2), so that the page holds one: bound once
// main.js has loaded it, before the page is ready and this section mounts.
let Lab, gradeAssignment, gradingCriteria, gradingScenarioNames;
const loaded = labModule().then((module) => ({ Lab, gradeAssignment, gradingCriteria, gradingScenarioNames } = module));

/** A scenario that has not answered after this long is cut off (code that never returns) [ms]; tests
 *  may shorten it with `window.labGrade.setScenarioLimit(ms)`. */
let SCENARIO_LIMIT_MS = 5000;
/** Loading the code in the worker (its top level) may take this long [ms]. */
const LOAD_LIMIT_MS = 5000;
const SEED = 1;
const RANDOM = 2;

const state = { report: null, codeText: null, studentCode: null, timedOut: new Set(), ms: null, cancelled: false };
window.labGrade = {
  report: () => state.report,
  lastRunMs: () => state.ms,
  // 100 ms to 2³¹ − 1 ms (setTimeout takes a longer delay as 0).
  setScenarioLimit: (ms) => { SCENARIO_LIMIT_MS = Math.min(2 ** 31 - 1, Math.max(100, Number(ms) || 5000)); },
};

function element(tag, attributes = {}, ...children) {
  const node = document.createElement(tag);
  for (const [key, value] of Object.entries(attributes)) {
    if (key === 'text') node.textContent = value;
    else node.setAttribute(key, value);
  }
  node.append(...children);
  return node;
}

const mm = (m) => (m == null ? '–' : `${(m * 1e3).toFixed(1)} mm`);
const deg = (rad) => (rad == null ? '–' : `${(rad * 180 / Math.PI).toFixed(1)}°`);
const seconds = (s) => (s == null ? '–' : `${s.toFixed(2)} s`);
const ratio = (r) => (r == null ? '–' : r.toFixed(r >= 100 ? 0 : r >= 10 ? 1 : 2));

function failing(name, message) {
  return {
    name, description: '', passed: false, reached: false, timeToGoal: null, finalPositionError: null,
    finalAngleError: null, peakTorqueRatio: null, diverged: false, message,
  };
}

/** The next message of `worker` within `limit` [ms] (null: no limit): its data, `{ type: 'failed' }`
 *  when the worker failed, or null when it did not answer in time. */
function answer(worker, limit) {
  return new Promise((resolve) => {
    const timer = limit == null ? null : setTimeout(() => resolve(null), limit);
    worker.onmessage = ({ data }) => {
      clearTimeout(timer);
      resolve(data);
    };
    worker.onerror = (event) => {
      clearTimeout(timer);
      event.preventDefault();
      resolve({ type: 'failed', message: `the grading worker failed: ${event.message}` });
    };
  });
}

/** A grading worker told to load `text`: `{ worker, loaded }`, `loaded` its answer (no time limit yet:
 *  `ready` applies it, from when the worker is needed, so that a spare loading beside a looping scenario
 *  is not cut off for that scenario's time). */
function launch(text) {
  const worker = new Worker(new URL('./worker.js', import.meta.url), { type: 'module' });
  worker.postMessage({ type: 'load', text });
  return { worker, loaded: answer(worker, null) };
}

/** The launched worker once it has loaded the code within `LOAD_LIMIT_MS` from now: `{ worker, failure }`,
 *  the worker null and the reason in `failure` when the code did not load. */
async function ready({ worker, loaded }) {
  let timer;
  const limit = new Promise((resolve) => { timer = setTimeout(() => resolve(null), LOAD_LIMIT_MS); });
  const answered = await Promise.race([loaded, limit]);
  clearTimeout(timer);
  if (answered?.type === 'loaded') return { worker, failure: null };
  worker.terminate();
  return {
    worker: null,
    failure: answered ? answered.message : `your code did not finish loading within ${LOAD_LIMIT_MS / 1000} s (an endless loop at its top level?)`,
  };
}

/** One graded scenario per message from a worker; a fresh worker after a timeout. Once a scenario has
 *  timed out, a spare worker loads the code while the next scenario runs, so that each later timeout
 *  goes on at once instead of waiting for a new worker to load the lab's module and the code. */
class Grader {
  constructor(text) {
    this.text = text;
    this.worker = null;
    this.spare = null;
    this.keepSpare = false;
  }

  /** Takes the spare worker (or loads one) and starts the next spare when one is kept; returns why the
   *  code did not load, or null. */
  async start() {
    const next = this.spare ?? launch(this.text);
    this.spare = this.keepSpare ? launch(this.text) : null;
    const { worker, failure } = await ready(next);
    this.worker = worker;
    return failure;
  }

  async grade(name) {
    if (!this.worker) {
      const failure = await this.start();
      if (failure) return failing(name, failure);
    }
    this.worker.postMessage({ type: 'grade', name, seed: SEED, random: RANDOM });
    const graded = await answer(this.worker, SCENARIO_LIMIT_MS);
    if (graded?.type === 'graded') return graded.scenario;
    this.worker.terminate();
    this.worker = null;
    if (!graded) {
      state.timedOut.add(name);
      this.keepSpare = true;
      return failing(name, `timed out: the scenario did not finish within ${SCENARIO_LIMIT_MS / 1000} s (an endless loop in your code?)`);
    }
    return failing(name, graded.message);
  }

  /** Ends the workers, the spare included. */
  stop() {
    this.worker?.terminate();
    this.worker = null;
    this.spare?.worker.terminate();
    this.spare = null;
  }
}

async function check(ui) {
  const text = window.labCode?.text?.() ?? null;
  state.codeText = text;
  state.studentCode = null;
  state.timedOut.clear();
  const names = gradingScenarioNames({ seed: SEED, random: RANDOM });
  ui.button.disabled = true;
  ui.progress.hidden = false;
  ui.progress.max = names.length;
  ui.progress.value = 0;
  ui.status.textContent = text == null ? 'No editor on this page: checking the lab\'s own solution…' : 'Checking your code…';
  const started = performance.now();
  const grader = new Grader(text);
  const scenarios = [];
  state.cancelled = false;
  ui.cancel.hidden = false;
  const loadFailure = await grader.start();
  for (const name of names) {
    if (state.cancelled) {
      scenarios.push(failing(name, 'not checked: the check was cancelled'));
      continue;
    }
    scenarios.push(loadFailure ? failing(name, loadFailure) : await grader.grade(name));
    ui.progress.value = scenarios.length;
    const loops = state.timedOut.size;
    ui.status.textContent = `Checked ${scenarios.length} of ${names.length} scenarios…` +
      (loops ? ` ${loops} timed out after ${SCENARIO_LIMIT_MS / 1000} s each (an endless loop in your code?); Cancel stops the check.` : '');
  }
  ui.cancel.hidden = true;
  grader.stop();
  state.ms = performance.now() - started;
  const passed = scenarios.filter((s) => s.passed).length;
  state.report = { passed, total: scenarios.length, score: passed / scenarios.length, seed: SEED, random: RANDOM, scenarios };
  ui.status.textContent = `${passed} of ${scenarios.length} passed, checked in ${(state.ms / 1000).toFixed(1)} s` +
    (text == null ? ' (the lab\'s own solution)' : '');
  ui.progress.hidden = true;
  ui.button.disabled = false;
  ui.download.disabled = false;
  renderCard(ui);
}

function renderCard(ui) {
  const { report } = state;
  ui.card.replaceChildren();
  ui.card.hidden = false;
  ui.card.append(element('p', { class: 'grade-score', text: `Score: ${report.passed} / ${report.total} (${Math.round(report.score * 100)} %)` }));
  const head = element('div', { class: 'grade-row grade-head', 'aria-hidden': 'true' },
    ...['', 'scenario', 'to goal', 'final error', 'τ peak'].map((t) => element('span', { text: t })));
  ui.card.append(head);
  for (const s of report.scenarios) {
    const row = element('button', {
      type: 'button', class: 'grade-row', 'data-scenario': s.name, 'data-passed': String(s.passed),
      title: `${s.description}\n${s.message}\nClick to watch it on the arm`,
    },
    element('span', { class: 'grade-mark', text: s.passed ? '✓' : '✗', 'aria-label': s.passed ? 'passed' : 'failed' }),
    element('span', { class: 'grade-name', text: s.name }),
    element('span', { text: seconds(s.timeToGoal) }),
    element('span', { text: `${mm(s.finalPositionError)}, ${deg(s.finalAngleError)}` }),
    element('span', { text: ratio(s.peakTorqueRatio) }),
    element('span', { class: 'grade-message', text: s.message }));
    row.addEventListener('click', () => watch(s, ui));
    ui.card.append(row);
  }
}

/** Loads `scenario` on the live arm, with the student's code when it has some and it returned there. */
async function watch(scenario, ui) {
  const lab = window.lab;
  if (!lab) return;
  try {
    if (!scenario.q0) {
      // A scenario cut off in the check has no start in its report: draw it again (the lab's own run).
      const own = gradeAssignment(null, { seed: SEED, random: RANDOM, scenarios: [scenario.name] }).scenarios[0];
      Object.assign(scenario, { q0: own.q0, goal: own.goal, description: own.description });
    }
    if (state.codeText != null && typeof lab.setStudentCode === 'function') {
      if (state.timedOut.has(scenario.name)) {
        ui.status.textContent = `${scenario.name}: your code never returned there in the check, so it runs with the lab's own solution (watching it would freeze the page)`;
        lab.setStudentCode(null);
      } else {
        if (!state.studentCode) {
          const url = URL.createObjectURL(new Blob([state.codeText], { type: 'text/javascript' }));
          const module = await import(url);
          URL.revokeObjectURL(url);
          state.studentCode = Object.fromEntries(['getNonsingularSelection', 'getEscapeTorque', 'opDynamics']
            .filter((k) => k in module).map((k) => [k, module[k]]));
        }
        lab.setStudentCode(state.studentCode);
        ui.status.textContent = `Watching ${scenario.name} with your code`;
      }
    } else {
      ui.status.textContent = `Watching ${scenario.name}`;
    }
    lab.setSettings({ torqueLimit: false, singularityHandling: true });
    lab.reset(scenario.q0);
    lab.setMode('goto');
    lab.setGoal({ position: scenario.goal.position, orientation: scenario.goal.orientation });
    // On a narrow screen the view is above the panel: bring it back into sight to watch the run.
    const view = document.getElementById('view');
    const box = view?.getBoundingClientRect();
    if (box && (box.bottom < 0 || box.top > window.innerHeight)) view.scrollIntoView({ block: 'start' });
  } catch (error) {
    ui.status.textContent = `Could not load ${scenario.name}: ${error?.message ?? error}`;
  }
}

/** A small line plot of `values` against `time` as a PNG data URL, with a dashed line at `limit`. */
function plotImage(time, values, { title, unit, limit }) {
  const canvas = document.createElement('canvas');
  canvas.width = 360;
  canvas.height = 130;
  const g = canvas.getContext('2d');
  g.fillStyle = '#fff';
  g.fillRect(0, 0, canvas.width, canvas.height);
  const [left, top, width, height] = [44, 18, 300, 90];
  const tMax = Math.max(8, ...time);
  const finite = values.filter(Number.isFinite);
  const yMax = Math.max(limit ?? 0, ...finite, 1e-9) * 1.1;
  const x = (t) => left + (t / tMax) * width;
  const y = (v) => top + height - (Math.min(v, yMax) / yMax) * height;
  g.strokeStyle = '#999';
  g.strokeRect(left, top, width, height);
  g.fillStyle = '#222';
  g.font = '11px sans-serif';
  g.fillText(`${title} [${unit}]`, left, 12);
  g.fillText(yMax.toPrecision(2), 2, top + 8);
  g.fillText('0', 30, top + height);
  g.fillText(`${tMax.toFixed(0)} s`, left + width - 20, top + height + 14);
  if (limit != null) {
    g.setLineDash([4, 3]);
    g.strokeStyle = '#c00';
    g.beginPath();
    g.moveTo(left, y(limit));
    g.lineTo(left + width, y(limit));
    g.stroke();
    g.setLineDash([]);
  }
  g.strokeStyle = '#1565c0';
  g.beginPath();
  values.forEach((v, i) => (i === 0 ? g.moveTo(x(time[i]), y(v)) : g.lineTo(x(time[i]), y(v))));
  g.stroke();
  return canvas.toDataURL('image/png');
}

const escapeHtml = (text) => String(text).replace(/[&<>"']/g, (c) => `&#${c.charCodeAt(0)};`);

/** The whole report as one self-contained HTML document. */
function reportHtml(notes) {
  const { report } = state;
  const criteria = gradingCriteria();
  const scratch = new Lab({ torqueLimit: false, singularityHandling: true });
  const settings = scratch.settings();
  scratch.free();
  const rows = report.scenarios.map((s) => `<tr data-scenario="${escapeHtml(s.name)}" data-passed="${s.passed}">` +
    `<td>${s.passed ? '✓' : '✗'}</td><td>${escapeHtml(s.name)}</td><td>${seconds(s.timeToGoal)}</td>` +
    `<td>${mm(s.finalPositionError)}, ${deg(s.finalAngleError)}</td><td>${ratio(s.peakTorqueRatio)}</td>` +
    `<td>${escapeHtml(s.message)}</td></tr>`).join('\n');
  const plots = report.scenarios.map((s) => {
    const images = s.series ? [
      plotImage(s.series.time, s.series.torqueRatio, { title: 'peak torque ratio', unit: '1', limit: criteria.torqueRatioMax }),
      plotImage(s.series.time, s.series.positionError.map((m) => m * 1e3), { title: 'distance to the goal', unit: 'mm', limit: criteria.positionTolerance * 1e3 }),
    ] : [];
    return `<section class="plot"><h3>${escapeHtml(s.name)}: ${s.passed ? 'passed' : 'failed'}</h3>` +
      `<p>${escapeHtml(s.description)}</p>` +
      (images.length ? images.map((src, k) => `<img alt="${k ? 'distance to the goal' : 'torque ratio'} of ${escapeHtml(s.name)}" src="${src}">`).join('') : '<p>(no plot: the scenario did not run)</p>') +
      '</section>';
  }).join('\n');
  const criteriaRows = criteria.rows.map((r) => `<tr><td>${escapeHtml(r.criterion)}</td><td>${escapeHtml(r.value)}</td><td>${escapeHtml(r.meaning)}</td></tr>`).join('');
  return `<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>PUMA Lab report</title>
<style>body{font:14px/1.4 system-ui,sans-serif;max-width:60rem;margin:2rem auto;color:#111}table{border-collapse:collapse;width:100%}
td,th{border:1px solid #ccc;padding:2px 6px;text-align:left;vertical-align:top}tr[data-passed="false"] td:first-child{color:#b00}
tr[data-passed="true"] td:first-child{color:#070}pre{background:#f6f6f6;padding:8px;white-space:pre-wrap}.plot{break-inside:avoid}
img{margin-right:8px}</style></head><body>
<h1>PUMA Lab: singularity lab report</h1>
<p>Graded ${escapeHtml(new Date().toISOString())}, suite seed ${report.seed}, ${report.random} random scenarios per lock set.</p>
<h2>Report card: ${report.passed} / ${report.total} (${Math.round(report.score * 100)} %)</h2>
<table data-report-card><thead><tr><th></th><th>scenario</th><th>time to goal</th><th>final error</th><th>peak torque ratio</th><th>message</th></tr></thead>
<tbody>
${rows}
</tbody></table>
<h2>Pass criteria</h2><table><thead><tr><th>criterion</th><th>value</th><th>meaning</th></tr></thead><tbody>${criteriaRows}</tbody></table>
<h2>Notes</h2><pre data-notes>${escapeHtml(notes || '(none)')}</pre>
<h2>Plots</h2>
${plots}
<h2>Settings</h2><p>Each scenario ran on a fresh lab, in goto mode, with these settings (the defaults, the torque limit switch off, singularity handling on):</p>
<pre data-settings>${escapeHtml(JSON.stringify(settings, null, 1))}</pre>
<h2>Code</h2><pre data-code>${escapeHtml(state.codeText ?? '(none: the lab\'s own solution)')}</pre>
</body></html>
`;
}

function download(name, type, text) {
  const url = URL.createObjectURL(new Blob([text], { type }));
  const a = element('a', { href: url, download: name });
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
}

/** The live plots' series (window.labView.view.plotHistory()) as CSV. */
function runCsv() {
  const h = window.labView?.view?.plotHistory?.();
  if (!h) return 'time\n';
  const header = ['time', ...[1, 2, 3, 4, 5, 6].map((i) => `torqueRatio${i}`), 'positionError', 'orientationError',
    'sigmaMin', 'head', 'elbow', 'wrist'];
  const lines = h.time.map((t, i) => [t, ...h.torqueRatio.slice(6 * i, 6 * i + 6), h.positionError[i],
    h.orientationError[i], h.sigmaMin[i], h.locks.head[i] ? 1 : 0, h.locks.elbow[i] ? 1 : 0, h.locks.wrist[i] ? 1 : 0].join(','));
  return `${[header.join(','), ...lines].join('\n')}\n`;
}

function mount() {
  const criteria = gradingCriteria();
  const button = element('button', { type: 'button', 'data-code-check': '', text: 'Check my code' });
  const progress = element('progress', { 'data-grade-progress': '', hidden: '' });
  const status = element('p', { class: 'grade-status', role: 'status', 'aria-live': 'polite' });
  const card = element('div', { class: 'grade-card', 'data-report-card': '', hidden: '' });
  const notes = element('textarea', { 'data-report-notes': '', rows: '3', 'aria-label': 'Notes for the report', placeholder: 'Notes for your report (what you tried, what you saw)' });
  const downloadButton = element('button', { type: 'button', 'data-report-download': '', text: 'Download report', disabled: '' });
  const csvButton = element('button', { type: 'button', 'data-run-csv': '', text: 'CSV of this run' });
  const cancelButton = element('button', { type: 'button', 'data-code-check-cancel': '', text: 'Cancel', hidden: '' });
  const criteriaList = element('details', {}, element('summary', { text: 'Pass criteria' }),
    element('table', { class: 'grade-criteria' }, ...criteria.rows.map((r) =>
      element('tr', {}, element('td', { text: r.criterion }), element('td', { text: r.value }), element('td', { text: r.meaning })))));
  const section = element('section', { class: 'panel-section grade-section', 'data-grade-section': '', 'aria-label': 'Check my code' },
    element('h2', { text: 'Check my code' }),
    element('p', { class: 'grade-hint', text: `Runs your functions on ${gradingScenarioNames({ seed: SEED, random: RANDOM }).length} scenarios (the singular and approach presets and random starts in every lock set) in the background.` }),
    element('div', { class: 'grade-buttons' }, button, cancelButton, downloadButton, csvButton), progress, status, card, criteriaList, notes);
  const ui = { button, progress, status, card, download: downloadButton, cancel: cancelButton };
  cancelButton.addEventListener('click', () => { state.cancelled = true; });
  button.addEventListener('click', () => check(ui));
  downloadButton.addEventListener('click', () => download('puma-lab-report.html', 'text/html', reportHtml(notes.value)));
  csvButton.addEventListener('click', () => download('puma-lab-run.csv', 'text/csv', runCsv()));
  (document.getElementById('code-tab') ?? document.getElementById('panel')).append(section);
}

async function whenReady() {
  await loaded;
  if (document.body.dataset.ready === '1') {
    mount();
    return;
  }
  const observer = new MutationObserver(() => {
    if (document.body.dataset.ready === '1') {
      observer.disconnect();
      mount();
    }
  });
  observer.observe(document.body, { attributes: true, attributeFilter: ['data-ready'] });
}

whenReady();
