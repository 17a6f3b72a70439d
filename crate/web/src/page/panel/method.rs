//! The Method tab: the operational-space law and the singularity treatment in a few paragraphs, the
//! equations as MathML (native in current browsers), and beside them the terms of the lab's next tick
//! (`control::explain`): the singularity functions against their bounds, n′, S, J_r, Λ_r, Γ0 and τ, each
//! marked while it changes.

use super::{append, element, flag};
use puma_core::control::explain::{Explanation, explain};
use puma_core::lab::Lab;
use web_sys::{Document, Element};

/// The explanation's paragraphs and equations (static markup written here, never text from a user or a
/// link). Each equation is a `<math display="block">`.
const TEXT: &str = r#"
<h2>The operational-space law</h2>
<p>Each operational-space mode asks for an acceleration of the wrist centre, f′: a PD law on the pose
error (position in m, orientation in rad), capped in speed in <code>goto</code>.</p>
<math display="block"><mrow><msup><mi>f</mi><mo>′</mo></msup><mo>=</mo><mo>−</mo><msub><mi>k</mi><mi>p</mi></msub>
<mo>(</mo><mi>x</mi><mo>−</mo><msub><mi>x</mi><mi>d</mi></msub><mo>)</mo><mo>−</mo><msub><mi>k</mi><mi>v</mi></msub>
<mover><mi>x</mi><mo>˙</mo></mover></mrow></math>
<p>OpDynamics turns f′ into joint torques through the arm's inertia seen at the wrist, Λ, so that the wrist
moves as if it were a unit mass (decoupled):</p>
<math display="block"><mrow><mi>Λ</mi><mo>=</mo><msup><mrow><mo>(</mo><mi>J</mi><msup><mi>A</mi><mrow><mo>−</mo><mn>1</mn></mrow></msup>
<msup><mi>J</mi><mi>T</mi></msup><mo>)</mo></mrow><mrow><mo>−</mo><mn>1</mn></mrow></msup><mo>,</mo><mspace width="1em"/>
<mi>τ</mi><mo>=</mo><msup><mi>J</mi><mi>T</mi></msup><mi>Λ</mi><mo>(</mo><msup><mi>f</mi><mo>′</mo></msup><mo>−</mo>
<mover><mi>J</mi><mo>˙</mo></mover><mover><mi>q</mi><mo>˙</mo></mover><mo>)</mo><mo>+</mo><mi>b</mi><mo>+</mo><mi>G</mi></mrow></math>
<h2>Where it breaks: the three locks</h2>
<p>At a singularity J loses rank and Λ grows without bound: the law asks for more torque than the motors
have. Each lock has a function that is zero there: the wrist centre's distance from the waist axis (head),
the elbow's stretch (elbow) and sin q5 (wrist). A lock's flag is set when its function is inside its bound.</p>
<math display="block"><mrow><mtext>lock</mtext><mo>⇔</mo><mo>|</mo><msub><mi>s</mi><mi>i</mi></msub><mo>(</mo><mi>q</mi><mo>)</mo><mo>|</mo>
<mo>&lt;</mo><msub><mi>b</mi><mi>i</mi></msub><mo>,</mo><mspace width="1em"/><msup><mi>n</mi><mo>′</mo></msup><mo>=</mo><mn>6</mn><mo>−</mo>
<mtext>number of locks</mtext></mrow></math>
<h2>The treatment</h2>
<p>With locks set, the law gives up control of the singular directions. S has n′ rows spanning the directions
still controlled; the reduced Jacobian and inertia use only those. The freed directions get an escape torque
Γ0, projected so that it cannot disturb the controlled ones; it steers the arm out of the lock toward the
goal's own configuration.</p>
<math display="block"><mrow><msub><mi>J</mi><mi>r</mi></msub><mo>=</mo><mi>S</mi><mi>J</mi><mo>,</mo><mspace width="1em"/>
<msub><mi>Λ</mi><mi>r</mi></msub><mo>=</mo><msup><mrow><mo>(</mo><msub><mi>J</mi><mi>r</mi></msub><msup><mi>A</mi><mrow><mo>−</mo><mn>1</mn></mrow></msup>
<msubsup><mi>J</mi><mi>r</mi><mi>T</mi></msubsup><mo>)</mo></mrow><mrow><mo>−</mo><mn>1</mn></mrow></msup></mrow></math>
<math display="block"><mrow><mi>τ</mi><mo>=</mo><msubsup><mi>J</mi><mi>r</mi><mi>T</mi></msubsup><msub><mi>Λ</mi><mi>r</mi></msub><mi>S</mi>
<mo>(</mo><msup><mi>f</mi><mo>′</mo></msup><mo>−</mo><mover><mi>J</mi><mo>˙</mo></mover><mover><mi>q</mi><mo>˙</mo></mover><mo>)</mo>
<mo>+</mo><mo>(</mo><mi>I</mi><mo>−</mo><msubsup><mi>J</mi><mi>r</mi><mi>T</mi></msubsup><msub><mi>Λ</mi><mi>r</mi></msub><msub><mi>J</mi><mi>r</mi></msub>
<msup><mi>A</mi><mrow><mo>−</mo><mn>1</mn></mrow></msup><mo>)</mo><msub><mi>Γ</mi><mn>0</mn></msub><mo>+</mo><mi>b</mi><mo>+</mo><mi>G</mi></mrow></math>
<p>Switching between the laws when a flag changes makes τ jump (the handout's method: untick <em>Blend at
lock switches</em> to see it). The lab's default blends the laws of every subset of locks by weights w that
rise smoothly from 0 at 1.5× a bound to 1 inside it, so τ is continuous:</p>
<math display="block"><mrow><mi>τ</mi><mo>=</mo><munder><mo>∑</mo><mrow><mi>L</mi><mo>⊆</mo><mtext>locks</mtext></mrow></munder>
<munder><mo>∏</mo><mrow><mi>i</mi><mo>∈</mo><mi>L</mi></mrow></munder><msub><mi>w</mi><mi>i</mi></msub>
<munder><mo>∏</mo><mrow><mi>i</mi><mo>∉</mo><mi>L</mi></mrow></munder><mo>(</mo><mn>1</mn><mo>−</mo><msub><mi>w</mi><mi>i</mi></msub><mo>)</mo>
<msub><mi>τ</mi><mi>L</mi></msub></mrow></math>
"#;

/// The live terms, in the order shown: `data-live` name and caption.
const TERMS: [(&str, &str); 10] = [
    ("functions", "singularity functions s (bound b; lit when |s| < b)"),
    ("locks", "locks, n′ and blend weights w"),
    ("f-prime", "f′ [m/s²; rad/s²]"),
    ("S", "S (n′ × 6)"),
    ("J_r", "J_r = S J (n′ × 6)"),
    ("Lambda_r", "Λ_r (n′ × n′)"),
    ("Gamma_0", "Γ0 [N·m]"),
    ("tau-switching", "τ of the switching law [N·m]"),
    ("tau", "τ the lab commands [N·m]"),
    ("note", ""),
];

/// The Method tab's live values and what each last showed.
pub(super) struct Method {
    values: Vec<(Element, String)>,
    time: Element,
}

/// Rows of numbers, each entry with a sign and `decimals` decimals, in columns.
fn rows(entries: impl Iterator<Item = Vec<f64>>, decimals: usize) -> String {
    entries
        .map(|row| row.iter().map(|x| format!("{x:+8.decimals$}")).collect::<Vec<_>>().join(" "))
        .collect::<Vec<_>>()
        .join("\n")
}

impl Method {
    pub(super) fn new(d: &Document, root: &Element) -> Self {
        let layout = element(d, "div", "method", "");
        let text = element(d, "div", "method-text", "");
        // Static markup of this module (the equations), never text from a user or a link.
        text.set_inner_html(TEXT);
        append(&layout, &text);
        let live = element(d, "div", "method-live", "");
        live.set_attribute("data-method-live", "").ok();
        append(&live, &element(d, "h2", "", "At the next tick"));
        let time = element(d, "div", "measures", "");
        append(&live, &time);
        let mut values = Vec::new();
        for (name, caption) in TERMS {
            if !caption.is_empty() {
                append(&live, &element(d, "div", "term", caption));
            }
            let value = element(d, "pre", "live", "");
            value.set_attribute("data-live", name).ok();
            value.set_attribute("data-changed", "false").ok();
            append(&live, &value);
            values.push((value, String::new()));
        }
        append(&layout, &live);
        append(root, &layout);
        Self { values, time }
    }

    /// Writes the terms of `lab`'s next tick, marking those that changed since the last call.
    pub(super) fn show(&mut self, lab: &Lab) {
        let e = explain(lab);
        let settings = lab.settings();
        self.time.set_text_content(Some(&format!("t = {:.3} s · mode {}", e.time, e.mode.name())));
        for ((value, shown), text) in
            self.values.iter_mut().zip(texts(&e, settings.singularity_handling, settings.singularity_blend))
        {
            let changed = *shown != text;
            value.set_attribute("data-changed", flag(changed)).ok();
            if changed {
                value.set_text_content(Some(&text));
                *shown = text;
            }
        }
    }
}

/// The text of each of `TERMS` for explanation `e`.
fn texts(e: &Explanation, handling: bool, blend: bool) -> [String; 10] {
    let (f, b, w) = (e.functions, e.bound, e.weights);
    let lit = |on: bool| if on { "lit" } else { "off" };
    let functions = format!(
        "head  s = {:+.4} m  (b {} m)  {}\nelbow s = {:+.4} m  (b {} m)  {}\nwrist s = {:+.4}    (b {})    {}",
        f.head,
        b.head,
        lit(e.locks.head),
        f.elbow,
        b.elbow,
        lit(e.locks.elbow),
        f.wrist,
        b.wrist,
        lit(e.locks.wrist)
    );
    let locks =
        format!("n′ = {}   w: head {:.2}, elbow {:.2}, wrist {:.2}", e.n_prime, w.head, w.elbow, w.wrist);
    let none = || String::from("—");
    let vector = |v: &[f64]| rows(std::iter::once(v.to_vec()), 3);
    let (f_prime, s, j_r, lambda_r, gamma_0, tau_switching) = match &e.op {
        Some(op) => {
            let n = op.selection.rows;
            let matrix = |m: &nalgebra::Matrix6<f64>, cols: usize, decimals: usize| {
                if n == 0 {
                    String::from("(no rows: n′ = 0)")
                } else {
                    rows((0..n).map(|i| (0..cols).map(|j| m[(i, j)]).collect()), decimals)
                }
            };
            (
                vector(op.f_prime.as_slice()),
                matrix(&op.selection.s, 6, 3),
                matrix(&op.reduced.j_r, 6, 3),
                matrix(&op.reduced.lambda_r, n, 3),
                vector(op.gamma_0.as_slice()),
                vector(op.tau_switching.as_slice()),
            )
        }
        None => (none(), none(), none(), none(), none(), none()),
    };
    let tau = e.tau.map_or_else(|| String::from("(the lab has stopped)"), |t| vector(t.as_slice()));
    let note = if e.op.is_none() {
        format!("{} does not go through OpDynamics: no S, J_r, Λ_r or Γ0.", e.mode.name())
    } else if !handling {
        String::from(
            "Singularity handling is off: the lab runs the plain law; S, J_r, Λ_r and Γ0 are what it would use.",
        )
    } else if blend && [w.head, w.elbow, w.wrist].iter().any(|x| *x > 0.0 && *x < 1.0) {
        String::from(
            "Inside a blend band: τ mixes the laws of the lock subsets, so it differs from the switching law's.",
        )
    } else if e.student_code {
        String::from("Your code runs the lab: these are the lab's own solution's values at the same state.")
    } else {
        String::new()
    };
    [functions, locks, f_prime, s, j_r, lambda_r, gamma_0, tau_switching, tau, note]
}
