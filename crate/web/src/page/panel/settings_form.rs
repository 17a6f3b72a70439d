//! The Settings section, built from the settings table (`settings::FIELDS`): a checkbox per switch, a
//! number field per number, and for a six-vector one field for all six plus one per joint (or axis);
//! applying what is typed, refusing bad values visibly, and showing settings changed from anywhere.

use super::{Command, Panel, append, element};
use puma_core::lab::Lab;
use puma_core::settings::{Access, FIELDS, Field, Settings};
use wasm_bindgen::JsCast;
use web_sys::{Element, HtmlInputElement};

/// How the per-entry fields of a six-vector setting are named: per joint, or per operational-space axis.
const JOINTS: (&str, [&str; 6]) = ("joint", ["1", "2", "3", "4", "5", "6"]);
const OP_AXES: (&str, [&str; 6]) = ("axis", ["x", "y", "z", "rx", "ry", "rz"]);

impl Panel {
    /// Builds the Settings section in `root`.
    pub(super) fn build_settings(&mut self, root: &Element) {
        let d = self.document.clone();
        // Settings, from the settings table: a checkbox per switch, a number field per number, and for a
        // six-vector one field that sets all six plus, folded away, one per joint (or axis).
        let settings = self.section(root, "Settings");
        let defaults = Settings::default();
        for f in &FIELDS {
            match f.access {
                Access::Flag(get, _) => {
                    let wrapper = element(&d, "label", "flag", "");
                    let input: HtmlInputElement =
                        d.create_element("input").expect("input").dyn_into().expect("input");
                    input.set_type("checkbox");
                    input.set_checked(get(&defaults));
                    input.set_attribute("data-setting", f.name).ok();
                    append(&wrapper, &input);
                    append(&wrapper, &element(&d, "span", "", f.label));
                    append(&settings, &wrapper);
                    self.listen(&input, "change", move |e| {
                        let input: HtmlInputElement = e.target()?.dyn_into().ok()?;
                        Some(Command::Flag(f, input.checked()))
                    });
                }
                Access::Number(get, _) => {
                    let (row, input) = self.number_input(f.name, f.label, f.unit, f.range, get(&defaults));
                    input.set_attribute("data-setting", f.name).ok();
                    append(&settings, &row);
                    self.listen_number(&input, f, None);
                }
                Access::Six(get, _) => {
                    let (row, input) = self.number_input(f.name, f.label, f.unit, f.range, get(&defaults)[0]);
                    input.set_attribute("title", "Sets all six; open “per joint” to set one").ok();
                    input.set_attribute("data-setting", f.name).ok();
                    append(&settings, &row);
                    self.listen_number(&input, f, None);
                    let details = element(&d, "details", "per-joint", "");
                    let axes = if f.name.ends_with("Op") { OP_AXES } else { JOINTS };
                    append(&details, &element(&d, "summary", "", &format!("{} per {}", f.label, axes.0)));
                    let grid = element(&d, "div", "six", "");
                    for (i, axis) in axes.1.iter().enumerate() {
                        let cell = element(&d, "label", "", "");
                        append(&cell, &element(&d, "span", "unit", axis));
                        let input = d.create_element("input").expect("input");
                        input.set_attribute("type", "number").ok();
                        input.set_attribute("step", "any").ok();
                        input.set_attribute("min", &f.range.0.to_string()).ok();
                        input.set_attribute("max", &f.range.1.to_string()).ok();
                        input.set_attribute("value", &get(&defaults)[i].to_string()).ok();
                        let name = format!("{}.{}", f.name, i + 1);
                        input.set_attribute("data-setting", &name).ok();
                        input
                            .set_attribute(
                                "aria-label",
                                &format!(
                                    "{}, {} {axis} [{}], {} to {}",
                                    f.label, axes.0, f.unit, f.range.0, f.range.1
                                ),
                            )
                            .ok();
                        append(&cell, &input);
                        append(&grid, &cell);
                        self.listen_number(&input, f, Some(i));
                    }
                    append(&details, &grid);
                    append(&settings, &details);
                }
            }
        }
    }

    fn listen_number(&mut self, input: &Element, f: &'static Field, index: Option<usize>) {
        self.listen(input, "change", move |e| {
            let input: HtmlInputElement = e.target()?.dyn_into().ok()?;
            Some(Command::Number(f, index, input.value()))
        });
    }

    fn reason(&self, name: &str, text: &str) {
        if let Ok(Some(e)) = self.document.query_selector(&format!("[data-reason=\"{name}\"]")) {
            e.set_text_content(Some(text));
        }
    }

    /// Applies a numeric setting typed into the panel (joint `index` of a six-vector, or all of it): refused
    /// with a visible reason (and the old value put back) when it is not a number or out of range.
    pub fn apply_number(&mut self, lab: &mut Lab, f: &'static Field, index: Option<usize>, text: &str) {
        let mut next = *lab.settings();
        let result = match text.trim().parse::<f64>() {
            Ok(x) if x.is_finite() => {
                if !f.set_number(&mut next, index, x) {
                    return;
                }
                lab.set_settings(next).map_err(|e| e.to_string())
            }
            _ => Err(format!("'{text}' is not a number")),
        };
        self.reason(f.name, result.as_ref().err().map_or("", String::as_str));
        // Show what the lab now has (the old value after a refusal; all six after a per-joint change).
        self.show_settings(lab.settings());
    }

    /// Applies a boolean setting.
    pub fn apply_flag(&mut self, lab: &mut Lab, f: &'static Field, value: bool) {
        if let Access::Flag(_, set) = f.access {
            let mut next = *lab.settings();
            *set(&mut next) = value;
            let _ = lab.set_settings(next);
        }
        self.show_settings(lab.settings());
    }

    /// Puts `settings` into every settings control (after a change from the panel, a script or a link).
    pub(super) fn show_settings(&mut self, settings: &Settings) {
        self.shown_settings = Some(*settings);
        let input = |name: &str| -> Option<HtmlInputElement> {
            self.document.query_selector(&format!("[data-setting=\"{name}\"]")).ok()??.dyn_into().ok()
        };
        for f in &FIELDS {
            match f.access {
                Access::Flag(get, _) => {
                    if let Some(i) = input(f.name) {
                        i.set_checked(get(settings));
                    }
                }
                Access::Number(get, _) => {
                    if let Some(i) = input(f.name) {
                        i.set_value(&get(settings).to_string());
                    }
                }
                Access::Six(get, _) => {
                    let v = get(settings);
                    if let Some(i) = input(f.name) {
                        // One value when all six agree; empty (with a hint) when they differ.
                        let same = v.iter().all(|x| *x == v[0]);
                        i.set_value(&if same { v[0].to_string() } else { String::new() });
                        i.set_placeholder(if same { "" } else { "per joint" });
                    }
                    for (k, x) in v.iter().enumerate() {
                        if let Some(i) = input(&format!("{}.{}", f.name, k + 1)) {
                            i.set_value(&x.to_string());
                        }
                    }
                }
            }
        }
    }
}
