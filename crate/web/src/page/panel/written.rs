//! DOM writes made only when the value changes. Writing an element's text, even the same text, replaces its
//! text node and makes the browser restyle, re-lay-out and repaint that part of the page after the frame;
//! the readouts and the status strip keep what they last wrote and skip writing it again.

use web_sys::{Element, HtmlElement};

/// The value last written to one place in the DOM (`None` before the first write).
#[derive(Debug, Default)]
pub(super) struct Last(Option<String>);

impl Last {
    /// Whether `value` differs from the value last written, recording it as written when it does.
    pub(super) fn changed(&mut self, value: &str) -> bool {
        if self.0.as_deref() == Some(value) {
            return false;
        }
        let shown = self.0.get_or_insert_with(String::new);
        shown.clear();
        shown.push_str(value);
        true
    }
}

/// An element whose text is written only when it changes.
#[derive(Debug)]
pub(super) struct Text {
    element: Element,
    last: Last,
}

impl Text {
    pub(super) fn new(element: Element) -> Self {
        Self { element, last: Last::default() }
    }

    /// Shows `text` (as text, never as HTML).
    pub(super) fn set(&mut self, text: &str) {
        if self.last.changed(text) {
            self.element.set_text_content(Some(text));
        }
    }
}

/// One attribute of an element, written only when it changes.
#[derive(Debug)]
pub(super) struct Attribute {
    element: Element,
    name: &'static str,
    last: Last,
}

impl Attribute {
    pub(super) fn new(element: Element, name: &'static str) -> Self {
        Self { element, name, last: Last::default() }
    }

    pub(super) fn set(&mut self, value: &str) {
        if self.last.changed(value) {
            self.element.set_attribute(self.name, value).ok();
        }
    }
}

/// One style property of an element, written only when it changes.
#[derive(Debug)]
pub(super) struct Style {
    element: HtmlElement,
    name: &'static str,
    last: Last,
}

impl Style {
    pub(super) fn new(element: HtmlElement, name: &'static str) -> Self {
        Self { element, name, last: Last::default() }
    }

    pub(super) fn set(&mut self, value: &str) {
        if self.last.changed(value) {
            self.element.style().set_property(self.name, value).ok();
        }
    }
}
