//! The State section: a line of time, real-time factor and pose, then one row per joint with q, q̇ and the
//! torque bar (each joint's peak demand against its limit, red when over it with the limit switch off).

use super::written::{Attribute, Style, Text};
use super::{append, element, flag, section};
use puma_core::lab::Lab;
use puma_core::math::Joints;
use wasm_bindgen::JsCast;
use web_sys::{Document, Element, HtmlElement};

/// How many readout refreshes a bar stays red after an exceedance (about a second).
const RED_HOLD_REFRESHES: u32 = 8;

/// The state line, each joint's q and q̇ cells and its torque bar with its value.
pub(super) struct Readouts {
    line: Text,
    joints: Vec<(Text, Text)>,
    /// Each bar's length (a transform), its `data-over` flag and its value.
    bars: Vec<(Style, Attribute, Text)>,
    /// Readout refreshes each bar stays red after its joint's demand exceeded the limit (a peak hold, so
    /// that a one-tick spike is seen).
    red_hold: [u32; 6],
    /// The line under the bars naming each joint over its limit and by how much, and what each red bar's
    /// joint last asked for (|τ|/limit and |τ| [N·m]).
    over: Text,
    over_peak: [(f64, f64); 6],
}

impl Readouts {
    pub(super) fn new(d: &Document, root: &Element) -> Self {
        let state = section(d, root, "State");
        let line = element(d, "div", "readout", "");
        append(&state, &line);
        let header = element(d, "div", "bar-row header", "");
        for text in ["", "q [°]", "q̇ [°/s]", "|τ| / limit", "τ [N·m]"] {
            append(&header, &element(d, "span", "", text));
        }
        append(&state, &header);
        let (mut joints, mut bars) = (Vec::new(), Vec::new());
        for i in 0..6 {
            let row = element(d, "div", "bar-row", "");
            append(&row, &element(d, "span", "bar-label", &format!("{}", i + 1)));
            let q = element(d, "span", "num", "");
            let dq = element(d, "span", "num", "");
            append(&row, &q);
            append(&row, &dq);
            let track = element(d, "div", "bar-track", "");
            let bar: HtmlElement = element(d, "div", "bar", "").dyn_into().expect("div");
            bar.set_attribute("data-torque-bar", &(i + 1).to_string()).ok();
            bar.set_attribute("role", "meter").ok();
            bar.set_attribute("aria-label", &format!("joint {} torque demand over its limit", i + 1)).ok();
            append(&track, &bar);
            append(&row, &track);
            let value = element(d, "span", "bar-value num", "");
            append(&row, &value);
            append(&state, &row);
            bars.push((
                Style::new(bar.clone(), "transform"),
                Attribute::new(bar.into(), "data-over"),
                Text::new(value),
            ));
            joints.push((Text::new(q), Text::new(dq)));
        }
        let over = element(d, "div", "over", "");
        over.set_attribute("data-torque-over", "").ok();
        over.set_attribute("role", "status").ok();
        append(&state, &over);
        let (line, over) = (Text::new(line), Text::new(over));
        Self { line, joints, bars, red_hold: [0; 6], over, over_peak: [(0.0, 0.0); 6] }
    }

    /// Writes the state line and each joint's q and q̇.
    pub(super) fn show(&mut self, lab: &Lab, real_time_factor: f64, paused: bool) {
        let s = lab.state();
        let p = s.pose.position;
        let o = s.pose.orientation;
        self.line.set(&format!(
            "t {:.3} s   ×{:.2} real time{}\nwrist [m]  ({:+.4}, {:+.4}, {:+.4})\nR06 [w x y z] ({:+.3}, {:+.3}, {:+.3}, {:+.3})\npeak torque ratio since reset {:.2}{}",
            s.time,
            real_time_factor,
            if paused { "   (paused)" } else { "" },
            p.x,
            p.y,
            p.z,
            o.w,
            o.i,
            o.j,
            o.k,
            s.torque_ratio_peak,
            if s.diverged { format!("\n{}", s.message) } else { String::new() }
        ));
        for (i, (q, dq)) in self.joints.iter_mut().enumerate() {
            q.set(&format!("{:.1}", s.q[i].to_degrees()));
            dq.set(&format!("{:.1}", s.dq[i].to_degrees()));
        }
    }

    /// Writes the torque bars: each joint's peak demand since they were last written, red (held for about a
    /// second) when it exceeded the limit with the limit switch off.
    pub(super) fn show_bars(&mut self, lab: &Lab, peak: &Joints) {
        let settings = lab.settings();
        let hold_was_zero: [bool; 6] = std::array::from_fn(|i| self.red_hold[i] == 0);
        for (i, (length, over, value)) in self.bars.iter_mut().enumerate() {
            let ratio = peak[i].abs() / settings.torque_limits[i];
            // A transform, not a width: it changes no layout.
            length.set(&format!("scaleX({:.3})", ratio.min(1.0)));
            let hold = &mut self.red_hold[i];
            *hold = if ratio > 1.0 && !settings.torque_limit {
                RED_HOLD_REFRESHES
            } else {
                hold.saturating_sub(1)
            };
            over.set(flag(*hold > 0));
            if *hold == RED_HOLD_REFRESHES {
                let (kept, _) = self.over_peak[i];
                if ratio > kept || hold_was_zero[i] {
                    self.over_peak[i] = (ratio, peak[i].abs());
                }
            }
            // A diverging law asks for 10⁵ N·m and more: in powers of ten then, so the column stays narrow.
            let text =
                if peak[i].abs() < 1e4 { format!("{:+.1}", peak[i]) } else { format!("{:+.1e}", peak[i]) };
            value.set(&text);
        }
        let over: Vec<String> = (0..6)
            .filter(|&i| self.red_hold[i] > 0)
            .map(|i| {
                let (ratio, tau) = self.over_peak[i];
                format!(
                    "joint {} over its limit: {ratio:.2}× ({tau:.3e} N·m asked, limit {} N·m)",
                    i + 1,
                    settings.torque_limits[i]
                )
            })
            .collect();
        self.over.set(&over.join("\n"));
    }
}
