//! The Controller mode section: one button per mode, pressed for the lab's mode.

use super::{Events, Intent, append, element, flag, section};
use puma_core::control::modes::Mode;
use web_sys::{Document, Element};

/// What each mode does, for its button's tooltip: "j" means joint space, "n" no dynamic decoupling (the
/// law's output is used as a torque, without the mass matrix A or Λ).
fn help(mode: Mode) -> &'static str {
    match mode {
        Mode::Float => "float: τ = G, gravity compensated only; the arm floats (key F)",
        Mode::NjHold => {
            "njhold: hold the joint angles of the switch with joint PD, no decoupling (n: no A; j: joint space)"
        }
        Mode::JHold => "jhold: hold the joint angles of the switch, decoupled through A (j: joint space)",
        Mode::NHold => "nhold: hold the wrist pose of the switch, τ = Jᵀ f′ + G, no decoupling (n: no Λ)",
        Mode::Hold => "hold: hold the wrist pose of the switch through OpDynamics (key H)",
        Mode::NjGoto => "njgoto: go to the joint goal, speed-limited, no decoupling",
        Mode::JGoto => "jgoto: go to the joint goal (the sliders), speed-limited, decoupled (key J)",
        Mode::NGoto => "ngoto: go to the wrist goal, speed-limited, τ = Jᵀ f′ + G, no decoupling",
        Mode::Goto => "goto: go to the wrist goal (the gizmo) through OpDynamics, speed-limited (key G)",
        Mode::Track => "track: follow a smooth trajectory to the wrist goal through OpDynamics (key T)",
    }
}

/// The mode buttons and the mode they last showed.
pub(super) struct ModeButtons {
    buttons: Vec<(Mode, Element)>,
    shown: Option<Mode>,
}

impl ModeButtons {
    pub(super) fn new(d: &Document, root: &Element, events: &mut Events) -> Self {
        let modes = section(d, root, "Controller mode");
        append(
            &modes,
            &element(
                d,
                "p",
                "measures",
                "j: joint space · n: no dynamic decoupling (no A or Λ) · hover for more",
            ),
        );
        let grid = element(d, "div", "grid", "");
        let mut buttons = Vec::new();
        for mode in Mode::ALL {
            let b = element(d, "button", "mode", mode.name());
            b.set_attribute("data-mode", mode.name()).ok();
            b.set_attribute("title", help(mode)).ok();
            b.set_attribute("type", "button").ok();
            b.set_attribute("aria-pressed", "false").ok();
            append(&grid, &b);
            events.listen(&b, "click", move |_| Some(Intent::Mode(mode)));
            buttons.push((mode, b));
        }
        append(&modes, &grid);
        Self { buttons, shown: None }
    }

    /// Presses the button of `mode` (when it changed).
    pub(super) fn show(&mut self, mode: Mode) {
        if self.shown != Some(mode) {
            for (m, button) in &self.buttons {
                button.set_attribute("aria-pressed", flag(*m == mode)).ok();
            }
            self.shown = Some(mode);
        }
    }
}
