// Pins the "Your code" section (web/code/): the editor's code runs on the page's lab after its check run,
// bad code of every kind stops the lab with the banner and the editor naming the function, an endless
// loop is caught by the watchdog while the page keeps animating, the code survives a reload and never
// reaches the page's link. Screenshots at 1280×800 and 420 px wide go to tests/artifacts/.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { labSuite, withLab, screenshot, elementShot, root, showTab } from './harness.mjs';

const suite = labSuite();

/** A reference-like solution from the API tests (not shipped to students), when that file is there. */
const referencePath = path.join(root, 'tests/api/students/reference.mjs');

/** Waits until the editor has mounted (CodeMirror from web/pkg/editor.js). */
async function editorReady(page) {
  await page.waitForSelector('[data-editor] .cm-editor .cm-content', { state: 'attached', timeout: 30_000 });
  await showTab(page, 'code');
  await page.waitForSelector('[data-editor] .cm-editor .cm-content', { timeout: 30_000 });
  await page.waitForFunction(() => typeof window.labCode?.text === 'function');
}

/** Replaces the editor's text (as a paste would). */
const setCode = (page, text) => page.evaluate((t) => window.labCode.setText(t), text);

/** Clicks Run and waits until the check run has finished (Run is enabled again). */
async function runCode(page) {
  await page.click('[data-code-run]');
  await page.waitForFunction(() => !document.querySelector('[data-code-run]').disabled
    && document.querySelector('[data-code-status]').textContent !== 'Checking your code in the background…', null, { timeout: 30_000 });
}

/** Steps the page's lab `ticks` ticks at once (between two frames) and returns its state. */
const stepLab = (page, ticks) => page.evaluate((n) => {
  window.lab.step(n);
  return window.lab.state();
}, ticks);

test('the editor highlights JavaScript and starts with the template, which runs at once and fails the basic test where the lab passes', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    await editorReady(page);
    const text = await page.evaluate(() => window.labCode.text());
    assert.match(text, /export function getNonsingularSelection\(gv\)/, 'the template is in the editor');
    assert.match(text, /export function getEscapeTorque\(gv, fPrime\)/);
    // Highlighting: a keyword, a comment and a number are drawn in colours of their own.
    await setCode(page, 'export function f(gv) {\n  return 1.5; // a comment\n}\n');
    const colours = await page.evaluate(() => {
      const spans = [...document.querySelectorAll('[data-editor] .cm-line span')];
      const colourOf = (pred) => { const s = spans.find(pred); return s ? getComputedStyle(s).color : null; };
      return {
        keyword: colourOf((s) => s.textContent === 'export'),
        number: colourOf((s) => s.textContent === '1.5'),
        comment: colourOf((s) => s.textContent.startsWith('//')),
        plain: getComputedStyle(document.querySelector('[data-editor] .cm-content')).color,
      };
    });
    const seen = JSON.stringify(colours);
    assert.ok(colours.keyword && colours.keyword !== colours.plain, `keywords are highlighted: ${seen}`);
    assert.ok(colours.comment && colours.comment !== colours.keyword, `comments have their own colour: ${seen}`);
    assert.ok(colours.number && colours.number !== colours.plain, `numbers are highlighted: ${seen}`);
    // Revert (confirmed) brings the template back.
    page.once('dialog', (dialog) => dialog.accept());
    await page.click('[data-code-revert]');
    assert.equal(await page.evaluate(() => window.labCode.text()), text, 'Revert restores the template');
    // The lab's own solution on the wrist lock: within the limits.
    await page.evaluate(() => window.lab.loadPreset('wrist-lock'));
    const own = await stepLab(page, 3000);
    assert.ok(!own.diverged && own.torqueRatioPeak <= 1, `the lab's solution passes: peak ${own.torqueRatioPeak}`);

    // The template as it stands (S = I, Γ0 = 0): Run installs it, the badges show, the peak goes over.
    // (The preset is loaded after the check run: meanwhile the lab's own solution would have escaped.)
    await runCode(page);
    await page.evaluate(() => window.lab.loadPreset('wrist-lock'));
    const status = await page.textContent('[data-code-status]');
    assert.match(status, /Running: getNonsingularSelection, getEscapeTorque; the lab's own opDynamics/, status);
    const mine = await stepLab(page, 3000);
    assert.equal(mine.studentCode.active, true, 'the code runs on window.lab');
    assert.ok(mine.studentCode.calls.getNonsingularSelection > 0, 'the selection was called');
    assert.ok(mine.torqueRatioPeak > 1, `the do-nothing template fails the basic test: peak ${mine.torqueRatioPeak}`);
    await page.waitForFunction(() => [...document.querySelectorAll('[data-code-badge]')].every((b) => !b.hidden));
    const badges = await page.$$eval('[data-code-badge]', (bs) => bs.map((b) => b.dataset.codeBadge));
    assert.deepEqual(badges.sort(), ['hud', 'locks'], 'a badge beside the lock lights and one in the status strip');

    // The live insight shows the student's S (six rows) next to the lab's (five), entries differing.
    await page.waitForFunction(() => document.querySelectorAll('[data-code-insight] table').length >= 3);
    const insight = await page.evaluate(() => ({
      captions: [...document.querySelectorAll('[data-code-insight] caption')].map((c) => c.textContent),
      differs: document.querySelectorAll('[data-code-insight] td[data-differs="true"]').length,
    }));
    assert.ok(insight.captions.includes('your S (6 rows)') && insight.captions.includes('lab\'s S (5 rows)'), insight.captions.join(' | '));
    assert.ok(insight.differs > 0, 'differing entries are highlighted');

    // Stop: the lab's own solution again, badges hidden.
    await page.click('[data-code-stop]');
    const after = await page.evaluate(() => window.lab.state().studentCode.active);
    assert.equal(after, false, 'Stop goes back to the lab\'s solution');
    await page.waitForFunction(() => [...document.querySelectorAll('[data-code-badge]')].every((b) => b.hidden));
    assert.deepEqual(errors, [], `page errors: ${errors.join('\n')}`);
  });
});

test('a throwing function, a wrong shape and NaN each stop the lab with the banner and the editor naming the function', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    await editorReady(page);
    const cases = [
      {
        name: 'a throw',
        code: 'export function getNonsingularSelection(gv) {\n  const rows = gv.la.eye(6);\n  throw new Error("my bug");\n}\n',
        fn: 'getNonsingularSelection', fault: /threw Error: my bug/, line: 3,
      },
      {
        name: 'a wrong shape',
        code: '// five rows of five\nexport function getNonsingularSelection(gv) {\n  return Array.from({ length: 5 }, () => [0, 0, 0, 0, 0]);\n}\n',
        fn: 'getNonsingularSelection', fault: /returned 5 rows of 5 numbers/, line: 2,
      },
      {
        name: 'NaN',
        code: '\n\nexport function getEscapeTorque(gv, fPrime) {\n  return [0, 0, 0, NaN, 0, 0];\n}\n',
        fn: 'getEscapeTorque', fault: /NaN/, line: 3,
      },
    ];
    for (const c of cases) {
      // The code of the case before still throws at once in a lock: back to the lab's own first.
      await page.evaluate(() => {
        window.lab.setStudentCode(null);
        window.lab.reset();
      });
      await page.waitForSelector('[data-banner][hidden]', { state: 'attached' });
      await setCode(page, c.code);
      await runCode(page);
      await page.evaluate(() => window.lab.loadPreset('wrist-lock'));
      // (The code may already have stopped the lab at the reset pose, itself in the wrist lock: wait for
      // the stop after the preset's reset, shown by the banner.)
      await page.waitForFunction(() => {
        const s = window.lab.state();
        const banner = document.querySelector('[data-banner]');
        return s.diverged && !banner.hidden && banner.textContent.includes(s.message);
      }, null, { timeout: 10_000 });
      const banner = await page.textContent('[data-banner]');
      assert.ok(banner.includes(`${c.fn} at tick`), `${c.name}: the banner names ${c.fn}: ${banner}`);
      assert.match(banner, c.fault, `${c.name}: the banner says what was wrong`);
      const state = await page.evaluate(() => window.lab.state());
      assert.ok(state.diverged && state.studentCode.active, `${c.name}: the lab stopped, the code kept: diverged ${state.diverged}, active ${state.studentCode.active}, t ${state.time}, ${state.message}`);
      await page.waitForSelector('[data-code-error]:not([hidden])');
      const shown = await page.textContent('[data-code-error]');
      assert.ok(shown.includes(c.fn), `${c.name}: the editor names the function: ${shown}`);
      assert.ok(shown.includes(`line ${c.line}`), `${c.name}: the editor names line ${c.line}: ${shown}`);
      const marked = await page.evaluate(() => {
        const line = document.querySelector('[data-editor] .cm-error-line');
        return line ? [...document.querySelectorAll('[data-editor] .cm-line')].indexOf(line) : -1;
      });
      assert.equal(marked, c.line - 1, `${c.name}: the editor marks line ${c.line}`);
      if (c === cases[0]) {
        await page.evaluate(() => document.querySelector('[data-code-section]').scrollIntoView());
        await screenshot(page, 'student-code-fault');
      }
    }
    // The module stays usable: a reset keeps the code (which stops the lab again in the lock); Stop
    // returns to the lab's solution, and the banner's Reset runs it.
    await page.evaluate(() => window.lab.reset());
    assert.equal(await page.evaluate(() => window.lab.state().studentCode.active), true, 'reset keeps the code');
    await page.click('[data-code-stop]');
    await page.evaluate(() => window.lab.loadPreset('wrist-lock'));
    await page.waitForSelector('[data-banner][hidden]', { state: 'attached' });
    const own = await stepLab(page, 500);
    assert.ok(!own.diverged && !own.studentCode.active, `the lab's own solution runs again: ${own.message}`);
    assert.deepEqual(errors, [], `page errors: ${errors.join('\n')}`);
  });
});

test('a syntax error and an import-time throw are shown with their line and nothing is installed', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    await editorReady(page);
    await setCode(page, 'export function getEscapeTorque(gv) {\n  return [0, 0, 0, 0, 0, 0];\n}\n\nexport function opDynamics(gv, fPrime {\n  return gv.G;\n}\n');
    await runCode(page);
    let shown = await page.textContent('[data-code-error]');
    assert.match(shown, /did not load: SyntaxError.*\(line 5\)/, shown);
    await setCode(page, '\nconst table = undefined;\nconst first = table[0];\nexport function getEscapeTorque() { return [0, 0, 0, 0, 0, 0]; }\n');
    await runCode(page);
    shown = await page.textContent('[data-code-error]');
    assert.match(shown, /did not load: TypeError.*\(line 3\)/, shown);
    assert.equal(await page.evaluate(() => window.lab.state().studentCode.active), false, 'nothing was installed');
    assert.deepEqual(errors, [], `page errors: ${errors.join('\n')}`);
  });
});

test('while (true) {} in a function is caught by the watchdog, never installed, and the page keeps animating', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    await editorReady(page);
    await page.evaluate(() => window.lab.loadPreset('head-lock'));
    // Typed into the editor as a student would (CodeMirror closes the brackets as they are typed).
    await setCode(page, '');
    await page.click('[data-editor] .cm-content');
    await page.keyboard.type('export function getEscapeTorque(gv, fPrime) {\nwhile (true) {}\n');
    const typed = await page.evaluate(() => window.labCode.text());
    assert.match(typed, /while \(true\) \{\}/, typed);
    const before = await page.evaluate(() => {
      window.__frames = 0;
      const count = () => { window.__frames++; requestAnimationFrame(count); };
      requestAnimationFrame(count);
      return window.lab.state().time;
    });
    await runCode(page);
    const shown = await page.textContent('[data-code-error]');
    assert.match(shown, /did not return within 2 s.*an infinite loop\?/, shown);
    const after = await page.evaluate(() => ({ frames: window.__frames, time: window.lab.state().time, active: window.lab.state().studentCode.active }));
    assert.ok(after.frames > 30, `frames kept coming during the check run: ${after.frames}`);
    assert.ok(after.time > before + 1, `the lab kept running: ${before} → ${after.time} s`);
    assert.equal(after.active, false, 'the looping code was not installed');
    assert.deepEqual(errors, [], `page errors: ${errors.join('\n')}`);
  });
});

test('the code survives a reload, never runs by itself, and never reaches the page\'s link', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    await editorReady(page);
    const mine = '// my-own-marker-7319\nexport function getEscapeTorque(gv) {\n  return gv.la.zeros(6);\n}\n';
    await setCode(page, mine);
    await page.evaluate(() => window.lab.loadPreset('head-lock'));
    // Run from the editor's keyboard shortcut (Ctrl+Enter), which the page's own shortcuts leave alone.
    await page.click('[data-editor] .cm-content');
    await page.keyboard.press('Control+Enter');
    await page.waitForFunction(() => document.querySelector('[data-code-status]').textContent.startsWith('Running'), null, { timeout: 30_000 });
    assert.equal(await page.evaluate(() => window.labCode.text()), mine, 'Ctrl+Enter ran the code without editing it');
    assert.equal(await page.evaluate(() => window.lab.state().studentCode.active), true);
    await page.waitForTimeout(500); // the link is rewritten every few frames
    const hash = await page.evaluate(() => decodeURIComponent(window.location.hash));
    for (const piece of ['my-own-marker', 'getEscapeTorque', 'zeros']) {
      assert.ok(!hash.includes(piece), `the link holds no code (${piece}): ${hash}`);
    }
    assert.equal(await page.evaluate(() => window.localStorage.getItem('puma-lab.student-code')), mine);
    await page.reload();
    await page.waitForFunction(() => document.body.dataset.ready === '1', null, { timeout: 60_000 });
    await editorReady(page);
    assert.equal(await page.evaluate(() => window.labCode.text()), mine, 'the code is back after the reload');
    assert.equal(await page.evaluate(() => window.lab.state().studentCode.active), false, 'and does not run until Run');
    // Revert asks first; accepted, the template is back.
    page.once('dialog', (dialog) => dialog.accept());
    await page.click('[data-code-revert]');
    assert.match(await page.evaluate(() => window.labCode.text()), /starter|lab 5/i);
    assert.deepEqual(errors, [], `page errors: ${errors.join('\n')}`);
  });
});

test('screenshots at 1280×800 and 420 px with code running', async () => {
  // (The frame time with this code against the lab's own is a figure of `cargo xtask bench`: tests/bench/frames.mjs.)
  const reference = fs.existsSync(referencePath) ? fs.readFileSync(referencePath, 'utf8') : null;
  for (const [name, options] of [['student-code-1280', { width: 1280, height: 800 }], ['student-code-420', { width: 420, height: 900 }]]) {
    await withLab(suite.browser, suite.server.url, options, async ({ page, errors }) => {
      await editorReady(page);
      const wide = options.width > 900;
      if (reference) await setCode(page, reference);
      await runCode(page);
      await page.evaluate(() => window.lab.loadPreset('wrist-lock'));
      await page.waitForFunction(() => document.querySelectorAll('[data-code-insight] table').length >= 2);
      await page.evaluate(() => document.querySelector('[data-code-section]').scrollIntoView());
      await page.waitForTimeout(300);
      const state = await page.evaluate(() => window.lab.state());
      assert.equal(state.studentCode.active, true);
      assert.ok(!state.diverged, state.message);
      await screenshot(page, name);
      if (wide) {
        await showTab(page, 'run');
        await page.evaluate(() => document.querySelector('[data-singularity]').scrollIntoView());
        await elementShot(page, 'section:has([data-singularity])', `${name}-locks`);
        assert.equal(await page.isVisible('[data-code-badge="locks"]'), true, 'the badge shows beside the lights');
      }
      assert.deepEqual(errors, [], `page errors: ${errors.join('\n')}`);
    });
  }
});

test('Run with fixed code after a stop restarts the scenario and clears the old error, banner and line mark', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    await editorReady(page);
    await setCode(page, 'export function getEscapeTorque(gv) {\n  throw new Error("not done yet");\n}\n');
    await runCode(page);
    // The check run reaches a lock and says so in red, with the line, although the code runs.
    assert.equal(await page.isVisible('[data-code-error]'), true, 'a fault of the check run is shown as an error');
    assert.match(await page.textContent('[data-code-error]'), /getEscapeTorque.*not done yet/);
    await page.evaluate(() => window.lab.loadPreset('wrist-lock'));
    await page.waitForFunction(() => window.lab.state().diverged);
    await page.waitForSelector('[data-banner]:not([hidden])');
    await setCode(page, 'export function getEscapeTorque(gv) {\n  return gv.la.zeros(6);\n}\n');
    await runCode(page);
    const s = await page.evaluate(() => window.lab.state());
    assert.equal(s.diverged, false, s.message);
    assert.equal(s.preset, 'wrist-lock', 'the stopped scenario restarted');
    assert.equal(s.studentCode.active, true);
    await page.waitForSelector('[data-banner][hidden]', { state: 'attached' });
    assert.equal(await page.isVisible('[data-code-error]'), false, `the old error is gone: ${await page.textContent('[data-code-error]')}`);
    assert.equal(await page.$$eval('[data-editor] .cm-error-line', (els) => els.length), 0, 'no line is marked');
    assert.deepEqual(errors, []);
  });
});
