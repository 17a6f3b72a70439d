// The "Your code" section: the editor (CodeMirror, bundled into pkg/editor.js), Run / Stop / Revert, the
// "your code" badges beside the lock lights and in the status strip, the errors with their function and
// line, and the live insight. The code is kept in localStorage, never in the page's link, and never runs
// by itself: only Run runs it, and only after its check run in a Worker came back (vet.js).
import { Insight } from './insight.js';
import { loadModule, snapshotOf, syntaxErrorAt, vet } from './vet.js';

/** Where the code is kept between visits. */
export const STORAGE_KEY = 'puma-lab.student-code';
/** How often the badges, the error and the insight follow the lab [ms] (not every frame). */
const POLL_MS = 250;
const FUNCTIONS = ['getNonsingularSelection', 'getEscapeTorque', 'opDynamics'];

function el(tag, className, text) {
  const e = document.createElement(tag);
  if (className) e.className = className;
  if (text !== undefined) e.textContent = text; // never HTML: student text and messages stay text
  return e;
}

function button(text, attribute, title) {
  const b = el('button', '', text);
  b.type = 'button';
  b.setAttribute(attribute, '');
  b.title = title;
  return b;
}

const storage = {
  read() {
    try {
      return window.localStorage.getItem(STORAGE_KEY);
    } catch {
      return null;
    }
  },
  write(text) {
    try {
      window.localStorage.setItem(STORAGE_KEY, text);
      return true;
    } catch {
      return false;
    }
  },
};

/** The editor: CodeMirror from the bundle, or a plain textarea when the bundle did not load. */
async function createEditor(parent, text, onChange, onRun) {
  try {
    const { createEditor: codeMirror } = await import('../pkg/editor.js');
    return codeMirror(parent, text, onChange, onRun);
  } catch (error) {
    console.error('the code editor did not load; using a plain text area', error);
    const area = el('textarea', 'code-fallback');
    area.value = text;
    area.spellcheck = false;
    area.setAttribute('aria-label', 'Your code (JavaScript)');
    area.addEventListener('input', () => onChange(area.value));
    area.addEventListener('keydown', (e) => {
      if (e.key === 'Enter' && (e.ctrlKey || e.metaKey)) {
        e.preventDefault();
        onRun();
      }
    });
    parent.append(area);
    return { text: () => area.value, setText(t) { area.value = t; }, markLine() {}, focus: () => area.focus() };
  }
}

/** The line where `name` is defined in `text` (1-based), or null. */
function definitionLine(text, name) {
  const lines = text.split('\n');
  const pattern = new RegExp(`\\b(function\\s*\\*?\\s*${name}\\b|${name}\\s*=|${name}\\s*\\()`);
  const index = lines.findIndex((line) => pattern.test(line) && !/^\s*\/\//.test(line));
  return index < 0 ? null : index + 1;
}

/** The student function a lab message names, and the line it gives (or where that function is defined). */
function faultOf(message, text) {
  const fn = FUNCTIONS.find((name) => message.includes(`${name} at tick`)) ?? FUNCTIONS.find((name) => message.includes(name));
  if (!fn) return null;
  const given = message.match(/\(line (\d+)\)/);
  return { fn, line: given ? Number(given[1]) : definitionLine(text, fn), given: Boolean(given) };
}

/** A small "your code" badge (hidden until student code runs). */
function badge(where) {
  const b = el('span', 'code-badge', 'your code');
  b.dataset.codeBadge = where;
  b.hidden = true;
  b.title = 'The lab runs your functions (Your code section); Stop goes back to the lab\'s own solution';
  return b;
}

/**
 * Builds the section into `#code-tab` when the page has one, else as a new section of `#panel`, and
 * starts following `window.lab`. Exposes `window.labCode`. Returns the section's controller.
 */
export async function mountCode() {
  const host = document.getElementById('code-tab') ?? document.getElementById('panel');
  if (!host) return null;
  const style = el('link');
  style.rel = 'stylesheet';
  style.href = new URL('./code.css', import.meta.url).href;
  document.head.append(style);
  const section = el('section', 'code-section');
  section.dataset.codeSection = '';
  section.append(el('h2', '', 'Your code'));
  section.append(el('p', 'code-intro', 'Write the handout\'s three functions here (an ES module). Run checks your code in the background first, then the lab uses it in the operational-space modes; a function you leave out is the lab\'s own. Your code is kept in this browser only, never in the page\'s link.'));
  const bar = el('div', 'code-bar');
  const run = button('Run', 'data-code-run', 'Check your code, then let the lab run it (Ctrl+Enter in the editor)');
  const stop = button('Stop', 'data-code-stop', 'Back to the lab\'s own solution');
  const revert = button('Revert', 'data-code-revert', 'Replace your code with the starter template');
  stop.disabled = true;
  const state = el('span', 'code-state', 'the lab\'s own solution');
  state.dataset.codeState = 'off';
  bar.append(run, stop, revert, state);
  const editorBox = el('div', 'code-editor');
  editorBox.dataset.editor = '';
  const error = el('div', 'code-error');
  error.dataset.codeError = '';
  error.setAttribute('role', 'alert');
  error.hidden = true;
  const status = el('p', 'code-status');
  status.dataset.codeStatus = '';
  status.setAttribute('role', 'status');
  const insightBox = el('div', 'code-insight');
  insightBox.dataset.codeInsight = '';
  const insightTitle = el('h3', '', 'Yours and the lab\'s, at the last tick');
  section.append(bar, editorBox, error, status, insightTitle, insightBox);
  // The editor comes first in the tab (the grader's "Check my code" may have mounted before it), and
  // replaces the tab's placeholder line.
  host.querySelector(':scope > p.measures')?.remove();
  host.prepend(section);

  const templateUrl = new URL('./template.js', import.meta.url);
  let template = '';
  try {
    template = await (await fetch(templateUrl)).text();
  } catch (e) {
    template = '// The starter template did not load; write your functions here.\n';
  }
  const kept = storage.read();
  let saveTimer = null;
  const editor = await createEditor(editorBox, kept ?? template, (text) => {
    clearTimeout(saveTimer);
    saveTimer = setTimeout(() => storage.write(text), 200);
  }, () => runCode());
  if (kept === null) storage.write(template);
  // For scripts and the grader: read the code, or replace it (as a paste would; it does not run it).
  window.labCode = {
    text: () => editor.text(),
    setText(text) {
      if (typeof text !== 'string') throw new Error(`labCode.setText: text must be a string, got ${typeof text}`);
      editor.setText(text);
      storage.write(text);
    },
  };

  // Beside the lock lights, and in the status strip over the view.
  const badges = [];
  const lights = document.querySelector('[data-singularity="wrist"]');
  if (lights) {
    const b = badge('locks');
    lights.after(b);
    badges.push(b);
  }
  const hud = document.getElementById('hud');
  if (hud) {
    const b = badge('hud');
    hud.append(b);
    badges.push(b);
  }

  const insight = new Insight(insightBox);
  /** The text last installed on the lab, and the fault message last shown. */
  let installed = null;
  let shownFault = null;
  let busy = false;

  const showError = (text, line) => {
    error.textContent = text;
    error.hidden = false;
    editor.markLine(line ?? null);
  };
  const clearError = () => {
    error.hidden = true;
    error.textContent = '';
    editor.markLine(null);
  };

  async function runCode() {
    if (busy) return;
    busy = true;
    run.disabled = true;
    clearError();
    shownFault = null;
    const text = editor.text();
    storage.write(text);
    status.textContent = 'Checking your code in the background…';
    const started = performance.now();
    try {
      const snapshot = snapshotOf(window.lab);
      const result = await vet(text, snapshot);
      const took = `${((performance.now() - started) / 1000).toFixed(1)} s`;
      if (!result.ok) {
        let { line, message } = result;
        if (result.stage === 'load' && line === null && result.name === 'SyntaxError') {
          const at = await syntaxErrorAt(text);
          if (at) line = at.line;
        }
        const where = line ? ` (line ${line})` : '';
        const what = result.stage === 'load' ? 'Your module did not load: ' : 'Not run: ';
        showError(`${what}${message}${where}`, line);
        status.textContent = installed === null ? 'The lab runs its own solution.' : 'The lab still runs the code you ran before.';
        return;
      }
      const code = await loadModule(text);
      const lab = window.lab;
      const before = lab.state();
      lab.setStudentCode(code);
      installed = text;
      // A lab that the previous code stopped starts again with the new code (its scenario, else the
      // home pose), so that the old fault does not stay on screen for the new code.
      const restarted = before.diverged;
      if (restarted) {
        if (before.preset) lab.loadPreset(before.preset);
        else lab.reset();
      }
      // The old code's fault may have been shown again while the check ran.
      clearError();
      shownFault = null;
      insight.setExports(Object.keys(code));
      const own = FUNCTIONS.filter((name) => !(name in code));
      const yours = FUNCTIONS.filter((name) => name in code);
      const notes = [`Running: ${yours.length ? yours.join(', ') : 'none of the three (all the lab\'s own)'}${own.length && yours.length ? `; the lab's own ${own.join(', ')}` : ''}.`,
        `(Checked on ${(result.ticks / snapshot.settings.servoRate).toFixed(1)} s of simulated time in ${took}.)`];
      if (restarted) notes.push(before.preset ? `The stopped lab restarted ${before.preset}.` : 'The stopped lab went back to the home pose.');
      status.textContent = notes.join(' ');
      if (result.faults.length) {
        // A fault found by the check is shown as a load error is (red, with the line), although the code
        // runs: the live lab will stop on it too once the arm gets there.
        const first = result.faults[0];
        const fault = faultOf(first.message, text);
        const where = fault?.line && !fault.given ? ` (${fault.fn} is at line ${fault.line})` : '';
        showError(`Your code runs, but the check run stopped in ${first.phase}: ${first.message}${where}`, fault?.line ?? null);
      }
    } catch (e) {
      showError(`Not run: ${e instanceof Error ? e.message : String(e)}`, null);
    } finally {
      busy = false;
      run.disabled = false;
      follow();
    }
  }

  function stopCode() {
    window.lab.setStudentCode(null);
    installed = null;
    status.textContent = 'Stopped: the lab runs its own solution.';
    follow();
  }

  function revertCode() {
    if (editor.text() === template) return;
    if (!window.confirm('Replace your code with the starter template? Your code will be lost.')) return;
    editor.setText(template);
    storage.write(template);
    clearError();
  }

  run.addEventListener('click', runCode);
  stop.addEventListener('click', stopCode);
  revert.addEventListener('click', revertCode);

  /** Follows the lab: the badges and buttons, a student-code fault, the insight. */
  function follow() {
    const lab = window.lab;
    if (!lab) return;
    const s = lab.state();
    const code = s.studentCode;
    const active = Boolean(code?.active);
    for (const b of badges) b.hidden = !active;
    stop.disabled = !active;
    state.dataset.codeState = active ? 'on' : 'off';
    state.textContent = active ? (s.diverged ? 'your code (stopped)' : 'your code runs') : 'the lab\'s own solution';
    if (!active && installed !== null) installed = null; // a script set other code, or none
    if (active && s.diverged && s.message !== shownFault) {
      shownFault = s.message;
      const fault = faultOf(s.message, installed ?? editor.text());
      if (fault) {
        const where = fault.line ? (fault.given ? '' : ` (${fault.fn} is at line ${fault.line})`) : '';
        showError(`${s.message}${where}`, fault.line);
      }
    }
    insight.update(active ? code.last : null);
  }
  follow();
  const timer = setInterval(follow, POLL_MS);
  return { editor, follow, stop: () => clearInterval(timer) };
}
