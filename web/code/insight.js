// The live insight beside the editor: what the student's functions gave at the last tick where they ran
// (S with its n′ rows, Γ0, τ), next to the lab's own solution at the same state, entries that differ
// highlighted. It reads `state().studentCode.last` and rewrites itself only when that tick changed.

/** Entries closer than this (absolute, plus relative to the lab's value) count as the same. */
const TOLERANCE = { absolute: 1e-6, relative: 1e-4 };

const same = (a, b) => Math.abs(a - b) <= TOLERANCE.absolute + TOLERANCE.relative * Math.abs(b);
const fmt = (x) => (Math.abs(x) < 5e-4 ? '0' : Math.abs(x) >= 1000 ? x.toExponential(2) : x.toFixed(3));

function el(tag, className, text) {
  const e = document.createElement(tag);
  if (className) e.className = className;
  if (text !== undefined) e.textContent = text; // never HTML
  return e;
}

/** SᵀS, the projector onto S's rows when they are orthonormal (the same for any such basis). */
function projector(rows) {
  return Array.from({ length: 6 }, (_, i) => Array.from({ length: 6 }, (_, j) => rows.reduce((sum, r) => sum + r[i] * r[j], 0)));
}

/** A table of `rows` (arrays of numbers), each entry marked where `other` has a different one. */
function matrixTable(rows, other, caption) {
  const table = el('table', 'insight-matrix');
  table.append(el('caption', '', caption));
  rows.forEach((row, i) => {
    const tr = el('tr');
    row.forEach((x, j) => {
      const td = el('td', '', fmt(x));
      const theirs = other?.[i]?.[j];
      if (other && (theirs === undefined || !same(x, theirs))) td.dataset.differs = 'true';
      tr.append(td);
    });
    table.append(tr);
  });
  return table;
}

/** The insight box: `element` is where it draws; `update(last)` redraws it for a new tick. */
export class Insight {
  constructor(element) {
    this.element = element;
    this.tick = null;
    /** The functions the running code exports (to say why one of its values is missing). */
    this.exports = [];
    this.element.replaceChildren(el('p', 'insight-empty', 'Run your code in an operational-space mode (goto, track) to see what your functions return next to the lab\'s own solution.'));
  }

  /** Why the student has no value from `fn` at a tick: their opDynamics gives τ itself, the function is not
   *  written (the lab's own ran), or it was not called at that tick. */
  missing(fn) {
    if (this.exports.includes('opDynamics')) return 'not called: your opDynamics computes τ itself';
    if (!this.exports.includes(fn)) return `the lab's own (${fn} not written)`;
    return 'not called at this tick';
  }

  /** Remembers which functions the code now running exports, and draws afresh. */
  setExports(names) {
    this.exports = names;
    this.tick = null;
  }

  /** Redraws for `last` (`state().studentCode.last`, or null) unless it is the tick already shown. */
  update(last) {
    const tick = last ? `${last.tick}@${last.t}` : null;
    if (tick === this.tick) return;
    this.tick = tick;
    if (!last) return;
    const locks = Object.entries(last.locks).filter(([, on]) => on).map(([name]) => name);
    const parts = [el('p', 'insight-head', `t = ${last.t.toFixed(3)} s · tick ${last.tick} · locks: ${locks.length ? locks.join(', ') : 'none'}`)];
    const { student, lab } = last;
    if (student.S || lab.S) {
      const box = el('div', 'insight-pair');
      box.append(student.S ? matrixTable(student.S, lab.S, `your S (${student.S.length} rows)`) : el('p', 'insight-none', `your S: ${this.missing('getNonsingularSelection')}`));
      if (lab.S) box.append(matrixTable(lab.S, student.S, `lab's S (${lab.S.length} rows)`));
      parts.push(box);
      if (student.S && lab.S && student.S.length === lab.S.length) {
        const a = projector(student.S).flat();
        const b = projector(lab.S).flat();
        const spans = a.every((x, k) => Math.abs(x - b[k]) < 1e-6);
        parts.push(el('p', spans ? 'insight-note' : 'insight-note insight-warn', spans
          ? 'Your rows span the same directions as the lab\'s (SᵀS equal): a different basis is fine.'
          : 'SᵀS differs from the lab\'s: your rows keep other directions (or are not orthonormal).'));
      }
    }
    for (const [key, name] of [['gamma0', 'Γ0 [N·m]'], ['tau', 'τ [N·m]']]) {
      if (!student[key] && !lab[key]) continue;
      const table = el('table', 'insight-vector');
      table.append(el('caption', '', name));
      const head = el('tr');
      head.append(el('th', '', ''));
      for (let j = 1; j <= 6; j++) head.append(el('th', '', `${j}`));
      table.append(head);
      for (const [who, values, other] of [['yours', student[key], lab[key]], ['lab\'s', lab[key], student[key]]]) {
        const tr = el('tr');
        tr.append(el('th', '', who));
        if (!values) {
          const td = el('td', 'insight-none', who === 'yours' ? this.missing('getEscapeTorque') : '—');
          td.colSpan = 6;
          tr.append(td);
        } else {
          values.forEach((x, j) => {
            const td = el('td', '', fmt(x));
            if (other && !same(x, other[j])) td.dataset.differs = 'true';
            tr.append(td);
          });
        }
        table.append(tr);
      }
      parts.push(table);
    }
    this.element.replaceChildren(...parts);
  }
}
