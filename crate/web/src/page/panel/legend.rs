//! The legend of the 3D view: every glyph and colour drawn over the arm, in the colours the scene uses.

use super::{append, element, section};
use puma_core::scene::{COMPARISON_COLOR, ELBOW_COLOR, HEAD_COLOR, UNREACHABLE_COLOR, WRIST_COLOR};
use web_sys::{Document, Element};

/// A scene colour (linear components in 0..1) as CSS.
fn css([r, g, b]: [f32; 3]) -> String {
    let byte = |x: f32| (x.clamp(0.0, 1.0) * 255.0).round() as u8;
    format!("rgb({}, {}, {})", byte(r), byte(g), byte(b))
}

/// The view's glyphs: colour and what it means.
fn entries() -> [(String, &'static str); 9] {
    [
        (css(HEAD_COLOR), "magenta bar at the wrist: head lock, the direction the wrist cannot move in"),
        (css(ELBOW_COLOR), "orange bar: elbow lock (the stretched arm cannot reach further)"),
        (css(WRIST_COLOR), "cyan bar: wrist lock (q5 = 0; two wrist axes line up)"),
        (
            String::from("rgb(242, 242, 242)"),
            "goal gizmo, white ball: the goal (drag it to move the goal in the view plane)",
        ),
        (
            String::from("linear-gradient(90deg, #e5484d 33%, #46a758 33% 66%, #3e63dd 66%)"),
            "gizmo arrows and rings x red, y green, z blue: drag to move along or turn about an axis",
        ),
        (css(UNREACHABLE_COLOR), "grey gizmo: the goal is out of reach (or the mode ignores it)"),
        (String::from("rgb(242, 179, 64)"), "amber line: the wrist centre's trail over the last seconds"),
        (css(COMPARISON_COLOR), "translucent red arm: A/B, the same run with singularity handling off"),
        (String::from("rgba(235, 225, 200, 0.5)"), "translucent cream arm: the joint goal (jgoto, njgoto)"),
    ]
}

/// Appends the legend section to `root`.
pub(super) fn legend(d: &Document, root: &Element) {
    let s = section(d, root, "What the view shows");
    s.set_attribute("data-legend", "").ok();
    let list = element(d, "ul", "legend", "");
    for (colour, text) in entries() {
        let item = element(d, "li", "", "");
        let swatch = element(d, "span", "swatch", "");
        swatch.set_attribute("style", &format!("background: {colour}")).ok();
        swatch.set_attribute("aria-hidden", "true").ok();
        append(&item, &swatch);
        append(&item, &element(d, "span", "", text));
        append(&list, &item);
    }
    append(&s, &list);
}
