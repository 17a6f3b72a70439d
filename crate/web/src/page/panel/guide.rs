//! The lab's steps on the Run tab: the handout's exercise as a short checklist that ticks itself as the
//! student does each step (kept in localStorage), with a hint on the first visit.

use super::tabs::storage;
use super::{Events, Intent, append, element, flag};
use puma_core::session::Session;
use web_sys::{Document, Element};

/// Where the ticks and the dismissed hint are kept.
const STEPS_KEY: &str = "puma-lab.steps";
const HINT_KEY: &str = "puma-lab.hint-dismissed";

/// The steps, in order. Step 6 ends with a button that opens the Your code tab.
const STEPS: [&str; 6] = [
    "Load a lock scenario (a button below, or keys 1 – 9).",
    "Watch a lock light come on and n′ drop below 6.",
    "Untick Singularity handling, reload: the basic test fails.",
    "Tick it on again and reload: peak |τ|/limit stays ≤ 1.",
    "Untick Blend at lock switches: τ jumps at the switch.",
    "Write your own three functions in",
];

/// What each step is for, for its tooltip.
const WHY: [&str; 6] = [
    "A scenario starts the arm inside (or, for the approach ones, outside) a lock, in goto mode toward a goal.",
    "A light comes on while its singularity function is inside its bound; n′ = 6 − lit locks is how many \
     directions the law still controls.",
    "With the torque limit off, the plain law asks near a singularity for more torque than the motors have: \
     the bars and the status strip turn red.",
    "With handling on the law gives up the singular directions and escapes them: the bars stay green.",
    "The handout's hard switching: τ steps when a flag changes (head-lock peaks at 1.84× in the README's \
     table).",
    "The handout's GetNonsingularSelection, GetEscapeTorque and OpDynamics, run on this arm and graded.",
];

/// The checklist's items, which steps are done, and what the current run has shown so far.
pub(super) struct Guide {
    items: Vec<Element>,
    hint: Element,
    done: [bool; 6],
    /// Whether a lock was set since the lab was last reset or loaded, and the time last seen [s] (a
    /// smaller time means a reset).
    lock_seen: bool,
    last_time: f64,
    /// After "Start over": tick nothing until the lab restarts (so that the run on screen does not tick
    /// the steps again at once).
    waiting: bool,
}

impl Guide {
    pub(super) fn new(d: &Document, root: &Element, events: &mut Events) -> Self {
        let section = element(d, "section", "guide", "");
        section.set_attribute("data-guide", "").ok();
        section.set_attribute("aria-label", "Lab steps").ok();
        let head = element(d, "div", "guide-head", "");
        append(&head, &element(d, "h2", "", "Lab steps"));
        let again = element(d, "button", "small", "Start over");
        again.set_attribute("type", "button").ok();
        again.set_attribute("data-action", "steps-start-over").ok();
        again.set_attribute("title", "Clear the ticks of the lab steps").ok();
        events.listen(&again, "click", |_| Some(Intent::GuideStartOver));
        append(&head, &again);
        append(&section, &head);
        let hint = element(
            d,
            "p",
            "hint",
            "New here? Do the steps in order; each ticks itself. Try head-lock first.",
        );
        hint.set_attribute("data-hint", "").ok();
        let close = element(d, "button", "small", "Got it");
        close.set_attribute("type", "button").ok();
        close.set_attribute("data-action", "dismiss-hint").ok();
        events.listen(&close, "click", |_| Some(Intent::DismissHint));
        append(&hint, &close);
        append(&section, &hint);
        let list = element(d, "ol", "steps", "");
        let mut items = Vec::new();
        for (i, text) in STEPS.iter().enumerate() {
            let item = element(d, "li", "", "");
            item.set_attribute("data-step", &(i + 1).to_string()).ok();
            item.set_attribute("data-done", "false").ok();
            let mark = element(d, "span", "mark", "");
            mark.set_attribute("role", "img").ok();
            append(&item, &mark);
            append(&item, &element(d, "span", "step-text", text));
            item.set_attribute("title", WHY[i]).ok();
            if i == 5 {
                let open = element(d, "button", "link", "Your code");
                open.set_attribute("type", "button").ok();
                open.set_attribute("data-action", "open-code-tab").ok();
                events.listen(&open, "click", |_| Some(Intent::Tab(2, false)));
                append(&item, &open);
            }
            append(&list, &item);
            items.push(item);
        }
        append(&section, &list);
        append(root, &section);
        let kept = storage().and_then(|s| s.get_item(STEPS_KEY).ok().flatten()).unwrap_or_default();
        let mut done = [false; 6];
        for (k, c) in kept.chars().take(6).enumerate() {
            done[k] = c == '1';
        }
        let dismissed = storage().and_then(|s| s.get_item(HINT_KEY).ok().flatten()).is_some();
        if dismissed || done[0] {
            hint.set_attribute("hidden", "").ok();
        }
        let guide = Self { items, hint, done, lock_seen: false, last_time: 0.0, waiting: false };
        guide.show();
        guide
    }

    /// Ticks the steps the session shows done (call every frame or so).
    pub(super) fn follow(&mut self, session: &Session) {
        let lab = session.lab();
        let s = lab.state();
        let settings = lab.settings();
        if s.time < self.last_time {
            self.lock_seen = false;
            self.waiting = false;
        }
        self.last_time = s.time;
        self.lock_seen |= lab.locks().count() > 0;
        if self.waiting {
            return;
        }
        let scenario = lab.preset().is_some_and(|p| p != "far-from-singular");
        let handling = settings.singularity_handling;
        let now = [
            scenario,
            scenario && handling && self.lock_seen && s.time >= 1.0,
            scenario && !handling && s.torque_ratio_peak > 1.0,
            self.done[2] && scenario && handling && s.time >= 2.0 && s.torque_ratio_peak <= 1.0,
            scenario && handling && !settings.singularity_blend && s.time >= 1.0,
            lab.handler().is_some(),
        ];
        let mut changed = false;
        for (done, now) in self.done.iter_mut().zip(now) {
            if now && !*done {
                *done = true;
                changed = true;
            }
        }
        if changed {
            if self.done[0] {
                self.hint.set_attribute("hidden", "").ok();
            }
            self.keep();
            self.show();
        }
    }

    /// Clears every tick.
    pub(super) fn start_over(&mut self) {
        self.done = [false; 6];
        self.waiting = true;
        self.keep();
        self.show();
    }

    /// Hides the first-visit hint for good.
    pub(super) fn dismiss_hint(&self) {
        self.hint.set_attribute("hidden", "").ok();
        if let Some(s) = storage() {
            s.set_item(HINT_KEY, "1").ok();
        }
    }

    fn keep(&self) {
        if let Some(s) = storage() {
            let text: String = self.done.iter().map(|d| if *d { '1' } else { '0' }).collect();
            s.set_item(STEPS_KEY, &text).ok();
        }
    }

    /// Marks each step done or not, and the first one not done as the current one.
    fn show(&self) {
        let current = self.done.iter().position(|d| !d);
        for (i, item) in self.items.iter().enumerate() {
            item.set_attribute("data-done", flag(self.done[i])).ok();
            item.set_attribute("data-current", flag(current == Some(i))).ok();
            if let Ok(Some(mark)) = item.query_selector(".mark") {
                mark.set_text_content(Some(if self.done[i] { "✓" } else { "○" }));
                mark.set_attribute("aria-label", if self.done[i] { "done:" } else { "to do:" }).ok();
            }
        }
    }
}
