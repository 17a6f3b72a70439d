//! The Run section: pause (pressed while paused), single step, reset and the speed field.

use super::{Events, Intent, append, element, flag, number_input, section};
use puma_core::session::SPEED_RANGE;
use wasm_bindgen::JsCast;
use web_sys::{Document, Element, HtmlInputElement};

/// The run controls and what they last showed.
pub(super) struct RunControls {
    pause_button: Element,
    /// The field that holds the last "Share this moment" link.
    share_link: Option<HtmlInputElement>,
    speed_input: Option<HtmlInputElement>,
    shown: Option<(bool, f64)>,
}

impl RunControls {
    pub(super) fn new(d: &Document, root: &Element, events: &mut Events) -> Self {
        let run = section(d, root, "Run");
        let row = element(d, "div", "row", "");
        let mut pause_button = None;
        for (label, action, title) in [
            ("Pause", "pause", "Pause or run the simulation"),
            ("Step", "step", "Advance one servo tick"),
            ("Reset", "reset", "Back to the home pose"),
        ] {
            let b = element(d, "button", "", label);
            b.set_attribute("data-action", action).ok();
            b.set_attribute("title", title).ok();
            b.set_attribute("type", "button").ok();
            append(&row, &b);
            if action == "pause" {
                b.set_attribute("aria-pressed", "false").ok();
                pause_button = Some(b.clone());
            }
            events.listen(&b, "click", move |_| match action {
                "pause" => Some(Intent::TogglePause),
                "step" => Some(Intent::Step),
                _ => Some(Intent::Reset),
            });
        }
        append(&run, &row);
        let (speed_row, speed) = number_input(d, "speed", "Speed", "×", SPEED_RANGE, 1.0);
        append(&run, &speed_row);
        // Sharing: the address bar restarts the scenario; a moment link restores what is on screen.
        let share_row = element(d, "div", "share", "");
        let share = element(d, "button", "", "Share this moment");
        share.set_attribute("type", "button").ok();
        share.set_attribute("data-action", "share-moment").ok();
        share
            .set_attribute(
                "title",
                "Pause and make a link to exactly what is on screen now: q, q̇, t, mode, goals, settings, \
                 scenario and A/B. It opens paused at this moment.",
            )
            .ok();
        events.listen(&share, "click", |_| Some(Intent::ShareMoment));
        append(&share_row, &share);
        let link: HtmlInputElement = d.create_element("input").expect("input").dyn_into().expect("input");
        link.set_type("text");
        link.set_read_only(true);
        link.set_attribute("data-share-link", "").ok();
        link.set_attribute("aria-label", "Link to this moment (select it and copy)").ok();
        link.set_placeholder("the moment's link appears here");
        append(&share_row, &link);
        append(&run, &share_row);
        append(
            &run,
            &element(
                d,
                "p",
                "measures",
                "The address bar always holds a link that restarts the loaded scenario with these settings, \
                 mode and goal. “Share this moment” gives a link to the state on screen now (it opens paused; \
                 holds and track start again from that pose, the A/B arm from that state).",
            ),
        );
        events.listen(&speed, "change", |e| {
            let input: HtmlInputElement = e.target()?.dyn_into().ok()?;
            let (min, max) = SPEED_RANGE;
            puma_core::decimal::parse_f64(&input.value())
                .filter(|x| (min..=max).contains(x))
                .map(Intent::Speed)
        });
        Self {
            pause_button: pause_button.expect("pause button"),
            share_link: Some(link),
            speed_input: speed.dyn_into().ok(),
            shown: None,
        }
    }

    /// Shows `url`, a link to the moment on screen, in the share field (selected, ready to copy).
    pub(super) fn show_share(&self, url: &str) {
        if let Some(field) = &self.share_link {
            field.set_value(url);
            field.select();
        }
    }

    /// Shows whether the simulation is paused and its speed (each only when it changed).
    pub(super) fn show(&mut self, paused: bool, speed: f64) {
        let (was_paused, was_speed) = self.shown.unzip();
        if was_paused != Some(paused) {
            self.pause_button.set_attribute("aria-pressed", flag(paused)).ok();
            self.pause_button.set_text_content(Some(if paused { "Run" } else { "Pause" }));
        }
        if was_speed != Some(speed)
            && self.shown.is_some()
            && let Some(input) = &self.speed_input
        {
            input.set_value(&speed.to_string());
        }
        self.shown = Some((paused, speed));
    }
}
