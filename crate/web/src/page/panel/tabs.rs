//! The panel's tabs, as the course GUI had them: Run (the experiment), Settings, Your code and Method. A
//! WAI-ARIA tab list (role tablist/tab/tabpanel; the arrow keys, Home and End move between tabs), the chosen
//! tab kept in localStorage.

use super::{Events, Intent, append, element};
use wasm_bindgen::JsCast;
use web_sys::{Document, Element};

/// The tabs: the name each has in `data-tab` and localStorage, and its label.
pub(super) const TABS: [(&str, &str); 4] =
    [("run", "Run"), ("settings", "Settings"), ("code", "Your code"), ("method", "Method")];

/// Where the chosen tab is kept.
const STORAGE_KEY: &str = "puma-lab.tab";

/// The tab buttons, their panels and which is chosen.
pub(super) struct Tabs {
    buttons: Vec<Element>,
    panels: Vec<Element>,
    chosen: usize,
}

/// The page's localStorage, when it has one (a sandboxed page may not).
pub(super) fn storage() -> Option<web_sys::Storage> {
    web_sys::window()?.local_storage().ok()?
}

impl Tabs {
    /// Builds the tab list and the four (empty) panels in `root`, showing the tab kept from the last visit.
    pub(super) fn new(d: &Document, root: &Element, events: &mut Events) -> Self {
        let list = element(d, "div", "tabs", "");
        list.set_attribute("role", "tablist").ok();
        list.set_attribute("aria-label", "Lab panel").ok();
        append(root, &list);
        let (mut buttons, mut panels) = (Vec::new(), Vec::new());
        for (i, (name, label)) in TABS.iter().enumerate() {
            let tab = element(d, "button", "tab", label);
            tab.set_id(&format!("tab-{name}"));
            tab.set_attribute("type", "button").ok();
            tab.set_attribute("role", "tab").ok();
            tab.set_attribute("data-tab", name).ok();
            tab.set_attribute("aria-controls", &format!("tabpanel-{name}")).ok();
            append(&list, &tab);
            events.listen(&tab, "click", move |_| Some(Intent::Tab(i, true)));
            events.listen(&tab, "keydown", move |e| {
                let e: &web_sys::KeyboardEvent = e.dyn_ref()?;
                let next = match e.key().as_str() {
                    "ArrowRight" | "ArrowDown" => (i + 1) % TABS.len(),
                    "ArrowLeft" | "ArrowUp" => (i + TABS.len() - 1) % TABS.len(),
                    "Home" => 0,
                    "End" => TABS.len() - 1,
                    _ => return None,
                };
                e.prevent_default();
                Some(Intent::Tab(next, true))
            });
            let panel = element(d, "div", "tabpanel", "");
            panel.set_id(&format!("tabpanel-{name}"));
            panel.set_attribute("role", "tabpanel").ok();
            panel.set_attribute("data-tabpanel", name).ok();
            panel.set_attribute("aria-labelledby", &format!("tab-{name}")).ok();
            append(root, &panel);
            buttons.push(tab);
            panels.push(panel);
        }
        let kept = storage()
            .and_then(|s| s.get_item(STORAGE_KEY).ok().flatten())
            .and_then(|name| TABS.iter().position(|(n, _)| *n == name))
            .unwrap_or(0);
        let mut tabs = Self { buttons, panels, chosen: usize::MAX };
        tabs.select(kept, false);
        tabs
    }

    /// The panel of tab `name` (one of `TABS`).
    pub(super) fn panel(&self, name: &str) -> &Element {
        &self.panels[TABS.iter().position(|(n, _)| *n == name).expect("a tab of TABS")]
    }

    /// Whether tab `name` is the one shown.
    pub(super) fn showing(&self, name: &str) -> bool {
        TABS.get(self.chosen).is_some_and(|(n, _)| *n == name)
    }

    /// Shows tab `i` (and keeps the choice); `focus` moves the keyboard focus to its button.
    pub(super) fn select(&mut self, i: usize, focus: bool) {
        let Some((name, _)) = TABS.get(i) else { return };
        if i != self.chosen {
            for (k, (button, panel)) in self.buttons.iter().zip(&self.panels).enumerate() {
                let on = k == i;
                button.set_attribute("aria-selected", super::flag(on)).ok();
                button.set_attribute("tabindex", if on { "0" } else { "-1" }).ok();
                if on {
                    panel.remove_attribute("hidden").ok();
                } else {
                    panel.set_attribute("hidden", "").ok();
                }
            }
            self.chosen = i;
            // The page's layout may follow the tab (the Method tab widens the panel).
            if let Some(body) = web_sys::window().and_then(|w| w.document()).and_then(|d| d.body()) {
                body.set_attribute("data-tab", name).ok();
            }
            if let Some(s) = storage() {
                s.set_item(STORAGE_KEY, name).ok();
            }
        }
        if focus && let Some(button) = self.buttons[i].dyn_ref::<web_sys::HtmlElement>() {
            button.focus().ok();
        }
    }
}
