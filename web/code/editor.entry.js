// The editor of the "Your code" section: CodeMirror 6 with JavaScript highlighting, in One Dark to sit
// in the page's dark panel. This file is the entry that `cargo xtask build` bundles with esbuild into
// web/pkg/editor.js (the page loads that bundle, never this file, which imports npm packages by name).
import { EditorView, basicSetup } from 'codemirror';
import { javascript } from '@codemirror/lang-javascript';
import { oneDark } from '@codemirror/theme-one-dark';
import { EditorState, StateEffect, StateField } from '@codemirror/state';
import { Decoration, keymap } from '@codemirror/view';

/** Sets (a 1-based line number) or clears (null) the line marked as the error's. */
const markLine = StateEffect.define();

const errorLine = StateField.define({
  create: () => Decoration.none,
  update(marks, tr) {
    let next = marks.map(tr.changes);
    for (const effect of tr.effects) {
      if (!effect.is(markLine)) continue;
      const line = effect.value;
      next = Decoration.none;
      if (line !== null && line >= 1 && line <= tr.state.doc.lines) {
        const from = tr.state.doc.line(line).from;
        next = Decoration.set([Decoration.line({ class: 'cm-error-line' }).range(from)]);
      }
    }
    // Editing the text clears the mark: it belonged to the code as it was run.
    return tr.docChanged ? Decoration.none : next;
  },
  provide: (field) => EditorView.decorations.from(field),
});

/**
 * Creates an editor in `parent` holding `text`; `onChange(text)` is called after each edit, `onRun()` on
 * Ctrl+Enter (Cmd+Enter on a Mac). Returns `{ view, text(), setText(text), markLine(line | null), focus() }`.
 */
export function createEditor(parent, text, onChange, onRun = () => {}) {
  const view = new EditorView({
    parent,
    state: EditorState.create({
      doc: text,
      extensions: [
        keymap.of([{ key: 'Mod-Enter', run: () => { onRun(); return true; } }]),
        basicSetup,
        javascript(),
        oneDark,
        errorLine,
        EditorView.lineWrapping,
        EditorView.contentAttributes.of({ 'aria-label': 'Your code (JavaScript)' }),
        EditorView.updateListener.of((update) => {
          if (update.docChanged) onChange(update.state.doc.toString());
        }),
      ],
    }),
  });
  return {
    view,
    text: () => view.state.doc.toString(),
    setText(next) {
      view.dispatch({ changes: { from: 0, to: view.state.doc.length, insert: next } });
    },
    markLine(line) {
      const effects = [markLine.of(line)];
      if (line !== null && line >= 1 && line <= view.state.doc.lines) {
        effects.push(EditorView.scrollIntoView(view.state.doc.line(line).from, { y: 'center' }));
      }
      view.dispatch({ effects });
    },
    focus: () => view.focus(),
  };
}
