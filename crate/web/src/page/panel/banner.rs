//! The banner over the view when the lab has stopped (a divergence, or student code that threw or
//! returned something unusable): the whole message, and a Reset button.

use super::{Events, Intent, append, element};
use puma_core::lab::Lab;
use web_sys::{Document, Element};

/// The banner, its message and the message it last showed (`None` while hidden).
pub(super) struct Banner {
    banner: Element,
    text: Element,
    shown: Option<String>,
}

impl Banner {
    /// The banner (hidden) in `.stage`; `None` when the page has none.
    pub(super) fn new(d: &Document, events: &mut Events) -> Option<Self> {
        let Ok(Some(stage)) = d.query_selector(".stage") else { return None };
        let banner = element(d, "div", "banner", "");
        banner.set_attribute("data-banner", "").ok();
        banner.set_attribute("role", "alert").ok();
        banner.set_attribute("hidden", "").ok();
        append(&banner, &element(d, "strong", "", "The lab stopped"));
        let text = element(d, "p", "banner-text", "");
        append(&banner, &text);
        let reset = element(d, "button", "", "Restart");
        reset.set_attribute("type", "button").ok();
        reset.set_attribute("data-action", "banner-reset").ok();
        reset
            .set_attribute(
                "title",
                "Restart the loaded scenario, or go back to the home pose when none is loaded (R)",
            )
            .ok();
        append(&banner, &reset);
        events.listen(&reset, "click", |_| Some(Intent::Restart));
        stage.append_child(&banner).ok();
        Some(Self { banner, text, shown: None })
    }

    /// Shows the banner with the lab's whole message while it has stopped, hides it otherwise (each only
    /// when it changed).
    pub(super) fn show(&mut self, lab: &Lab) {
        let state = lab.state();
        let now = state.diverged.then_some(state.message);
        if now == self.shown {
            return;
        }
        match &now {
            Some(message) => {
                self.text.set_text_content(Some(message));
                self.banner.remove_attribute("hidden").ok();
            }
            None => {
                self.banner.set_attribute("hidden", "").ok();
            }
        }
        self.shown = now;
    }
}
