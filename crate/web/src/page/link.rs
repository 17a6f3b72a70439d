//! The shareable link: the page's URL hash and the lab kept in step (`share` encodes and decodes).

use super::View;
use puma_core::session::{Command, Session};
use wasm_bindgen::JsValue;

impl View {
    /// Keeps the page's link and the lab in step: on the first frame (and after the user edits the link)
    /// the hash is applied to the lab, with a notice naming whatever in it was not used; every few frames
    /// the lab's state is written back to the hash (replacing the history entry, so Back still leaves).
    ///
    /// An edit is told by comparing `location.hash` with what it read just after the page's own last write
    /// or restore, not by the `hashchange` event: that event comes as a task of its own, and a frame that ran
    /// between the edit and it wrote the lab's hash over the edit (2 tries in 10).
    pub(super) fn sync_link(&mut self) {
        let Some(window) = web_sys::window() else { return };
        let location_hash = window.location().hash().unwrap_or_default();
        let edited = self.hash_seen.as_deref().is_some_and(|seen| location_hash != seen);
        if self.hash.is_none() || edited {
            let text = location_hash.trim_start_matches('#');
            if !text.is_empty() {
                let (shared, problems) = puma_core::share::decode(text);
                let moment = shared.moment.is_some();
                // A restore counts as a reset (the trail, history and comparison restart); it cannot fail.
                let _ = self.session.apply(Command::Restore(Box::new(shared)));
                // A moment opens paused on what the sender saw.
                if moment {
                    let _ = self.session.apply(Command::Pause(Some(true)));
                }
                if let Some(panel) = self.panel.as_mut() {
                    panel.notice(&problems);
                }
            }
            self.hash = Some(text.to_owned());
            self.hash_seen = Some(location_hash);
        }
        self.frames += 1;
        if self.frames.is_multiple_of(4) {
            let hash = puma_core::share::encode_with_comparison(
                self.session.lab(),
                self.session.comparison().is_some(),
            );
            if self.hash.as_deref() != Some(hash.as_str()) {
                if let Ok(history) = window.history() {
                    history.replace_state_with_url(&JsValue::NULL, "", Some(&format!("#{hash}"))).ok();
                }
                self.hash = Some(hash);
                // Read back rather than assumed: the browser may encode the hash differently.
                self.hash_seen = Some(window.location().hash().unwrap_or_default());
            }
        }
    }
}

/// The page's address with the hash of `session`'s moment (`share::encode_moment`).
pub(super) fn moment_url(session: &Session) -> String {
    let hash = puma_core::share::encode_moment(session.lab(), session.comparison().is_some());
    let base = web_sys::window()
        .and_then(|w| w.location().href().ok())
        .map(|href| href.split('#').next().unwrap_or_default().to_owned())
        .unwrap_or_default();
    format!("{base}#{hash}")
}
