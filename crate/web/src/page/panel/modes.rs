//! The Controller mode section: one button per mode, pressed for the lab's mode.

use super::{Events, Intent, append, element, flag, section};
use puma_core::control::modes::Mode;
use web_sys::{Document, Element};

/// The mode buttons and the mode they last showed.
pub(super) struct ModeButtons {
    buttons: Vec<(Mode, Element)>,
    shown: Option<Mode>,
}

impl ModeButtons {
    pub(super) fn new(d: &Document, root: &Element, events: &mut Events) -> Self {
        let modes = section(d, root, "Controller mode");
        let grid = element(d, "div", "grid", "");
        let mut buttons = Vec::new();
        for mode in Mode::ALL {
            let b = element(d, "button", "mode", mode.name());
            b.set_attribute("data-mode", mode.name()).ok();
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
