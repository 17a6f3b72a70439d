//! The live plots: one 2D canvas in the panel with three panes over the last 10 s: each joint's torque
//! demand against its limit, the distance to the goal, and the smallest singular value of J with the
//! periods in which each lock was on shaded in the lock's colour. The data is the session's
//! `plots::History`.

use puma_core::plots::{History, PlotSample, WINDOW};
use wasm_bindgen::JsCast;
use web_sys::{CanvasRenderingContext2d, Document, Element, HtmlCanvasElement};

/// The joints' line colours (τ1 … τ6).
const JOINT_COLOURS: [&str; 6] = ["#ff6b6b", "#ffa94d", "#ffd43b", "#69db7c", "#4dabf7", "#da77f2"];
/// The locks' shading colours (head, elbow, wrist), as the panel's lights.
const LOCK_COLOURS: [&str; 3] = ["rgba(240,64,216,0.28)", "rgba(255,140,26,0.28)", "rgba(26,216,255,0.22)"];
const POSITION_COLOUR: &str = "#e0a84f";
const ORIENTATION_COLOUR: &str = "#8ecbff";
const SIGMA_COLOUR: &str = "#dfe3ea";
const GRID_COLOUR: &str = "#232b38";
const TEXT_COLOUR: &str = "#8a93a3";
const LIMIT_COLOUR: &str = "#e0443a";
/// The canvas's CSS height [px] (three panes).
const CSS_HEIGHT: f64 = 216.0;
const PANES: usize = 3;
/// Space for a pane's title above its plot area, and on the left for the axis labels [CSS px].
const TITLE: f64 = 14.0;
const LEFT: f64 = 34.0;
/// The largest axis maxima: the torque pane's (|τ|/limit) and the distance pane's (\[m\] and \[rad\]). One
/// spike (a divergence demands 10⁸ times the limit) would otherwise rescale the pane and flatten the rest;
/// above the cap a value is drawn at the top edge with an off-scale mark.
const TORQUE_TOP_MAX: f64 = 5.0;
const DISTANCE_TOP_MAX: f64 = 2.0;

/// The plots' canvas.
pub struct Plots {
    canvas: HtmlCanvasElement,
    ctx: CanvasRenderingContext2d,
    /// The canvas's CSS width, measured at the start of a frame (before the panel writes to the DOM).
    css_width: f64,
    dash: wasm_bindgen::JsValue,
    solid: wasm_bindgen::JsValue,
}

impl core::fmt::Debug for Plots {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Plots").field("css_width", &self.css_width).finish_non_exhaustive()
    }
}

/// One pane's plot area in canvas pixels.
#[derive(Clone, Copy)]
struct Area {
    x: f64,
    y: f64,
    w: f64,
    h: f64,
}

impl Plots {
    /// Creates the canvas (appended to `parent`); `None` when 2D canvases are unavailable.
    pub fn new(document: &Document, parent: &Element) -> Option<Self> {
        let canvas: HtmlCanvasElement = document.create_element("canvas").ok()?.dyn_into().ok()?;
        canvas.set_id("plots");
        canvas.set_attribute("data-plot", "torque").ok();
        canvas.set_attribute("role", "img").ok();
        canvas.set_attribute(
            "aria-label",
            "Live plots over the last 10 seconds: torque demand over limit per joint, distance to the goal, \
             and the smallest singular value of the Jacobian with the singularity locks shaded",
        )
        .ok();
        parent.append_child(&canvas).ok()?;
        // A CPU-backed canvas: the plots are a few hundred line segments a few times a second, which Skia
        // draws on the main thread in microseconds, while a GPU-backed one was seen to cost every frame
        // a fifth more main-thread time on a software rasteriser (its GPU work competes for the cores).
        let options = js_sys::Object::new();
        crate::api::convert::set(&options, "willReadFrequently", &true.into());
        let ctx: CanvasRenderingContext2d =
            canvas.get_context_with_context_options("2d", &options).ok()??.dyn_into().ok()?;
        let dash = js_sys::Array::of2(&4.0.into(), &3.0.into()).into();
        let solid = js_sys::Array::new().into();
        Some(Self { canvas, ctx, css_width: 0.0, dash, solid })
    }

    /// Reads the canvas's CSS width (call before any DOM write in the frame).
    pub fn measure(&mut self) {
        self.css_width = f64::from(self.canvas.client_width());
    }

    /// Redraws the three panes from `history`.
    pub fn draw(&mut self, history: &History) {
        if self.css_width < 1.0 {
            return; // hidden (collapsed panel)
        }
        let dpr = web_sys::window().map_or(1.0, |w| w.device_pixel_ratio());
        let (width, height) = ((self.css_width * dpr).round() as u32, (CSS_HEIGHT * dpr).round() as u32);
        if self.canvas.width() != width || self.canvas.height() != height {
            self.canvas.set_width(width);
            self.canvas.set_height(height);
        }
        let ctx = &self.ctx;
        ctx.set_transform(dpr, 0.0, 0.0, dpr, 0.0, 0.0).ok();
        ctx.clear_rect(0.0, 0.0, self.css_width, CSS_HEIGHT);
        ctx.set_font("10px system-ui, sans-serif");
        ctx.set_text_baseline("top");
        let pane_h = CSS_HEIGHT / PANES as f64;
        let area = |k: usize| Area {
            x: LEFT,
            y: k as f64 * pane_h + TITLE,
            w: self.css_width - LEFT - 4.0,
            h: pane_h - TITLE - 8.0,
        };
        let t_end = history.last().map_or(WINDOW, |s| s.time.max(WINDOW));
        let span = (t_end - WINDOW, t_end);
        self.torque_pane(history, area(0), span);
        self.distance_pane(history, area(1), span);
        self.sigma_pane(history, area(2), span);
    }

    fn frame(&self, a: Area, title: &[(&str, &str)], top: f64) {
        let ctx = &self.ctx;
        ctx.set_stroke_style_str(GRID_COLOUR);
        ctx.set_line_width(1.0);
        ctx.stroke_rect(a.x, a.y, a.w, a.h);
        let mut x = a.x;
        for (text, colour) in title {
            ctx.set_fill_style_str(colour);
            ctx.fill_text(text, x, a.y - TITLE + 1.0).ok();
            x += ctx.measure_text(text).map_or(40.0, |m| m.width()) + 6.0;
        }
        ctx.set_fill_style_str(TEXT_COLOUR);
        ctx.fill_text(&format_axis(top), 2.0, a.y).ok();
        ctx.fill_text("0", 2.0, a.y + a.h - 10.0).ok();
    }

    /// Marks where `value` goes above `top`: a small triangle on the top edge at each off-scale stretch's
    /// start, and the largest value written at the pane's top right (followed by `unit`). Returns the note
    /// written, if any went above.
    fn off_scale(
        &self,
        history: &History,
        a: Area,
        span: (f64, f64),
        top: f64,
        unit: &str,
        value: impl Fn(&PlotSample) -> f64,
    ) -> Option<String> {
        let ctx = &self.ctx;
        let mut above = false;
        let mut largest: f64 = 0.0;
        ctx.set_fill_style_str(LIMIT_COLOUR);
        for s in history.samples() {
            let v = value(s);
            let over = v > top;
            if over {
                largest = largest.max(v);
                if !above {
                    let x = a.x + (s.time - span.0) / WINDOW * a.w;
                    ctx.begin_path();
                    ctx.move_to(x - 4.0, a.y + 6.0);
                    ctx.line_to(x + 4.0, a.y + 6.0);
                    ctx.line_to(x, a.y);
                    ctx.close_path();
                    ctx.fill();
                }
            }
            above = over;
        }
        if largest <= 0.0 {
            return None;
        }
        let text = format!("off scale, max {}{unit}", format_off_scale(largest));
        let width = ctx.measure_text(&text).map_or(90.0, |m| m.width());
        ctx.fill_text(&text, a.x + a.w - width - 2.0, a.y + 2.0).ok();
        Some(text)
    }

    /// Strokes one series (decimated to about one point per pixel column).
    fn series(
        &self,
        history: &History,
        a: Area,
        span: (f64, f64),
        top: f64,
        colour: &str,
        value: impl Fn(&PlotSample) -> f64,
    ) {
        let ctx = &self.ctx;
        let n = history.len();
        if n < 2 {
            return;
        }
        let every = (n as f64 / a.w).ceil().max(1.0) as usize;
        ctx.set_stroke_style_str(colour);
        ctx.set_line_width(1.25);
        ctx.begin_path();
        let mut first = true;
        for (i, s) in history.samples().enumerate() {
            if i % every != 0 && i != n - 1 {
                continue;
            }
            let x = a.x + (s.time - span.0) / WINDOW * a.w;
            let y = a.y + a.h * (1.0 - (value(s) / top).clamp(0.0, 1.0));
            if first {
                ctx.move_to(x, y);
                first = false;
            } else {
                ctx.line_to(x, y);
            }
        }
        ctx.stroke();
    }

    fn largest(history: &History, value: impl Fn(&PlotSample) -> f64) -> f64 {
        history.samples().map(value).fold(0.0, f64::max)
    }

    fn torque_pane(&self, history: &History, a: Area, span: (f64, f64)) {
        let peak = Self::largest(history, |s| s.torque_ratio.iter().copied().fold(0.0, f64::max));
        let top = nice_top(peak.clamp(1.2, TORQUE_TOP_MAX));
        let labels: Vec<(String, &str)> = (0..6).map(|i| (format!("τ{}", i + 1), JOINT_COLOURS[i])).collect();
        let mut title: Vec<(&str, &str)> = vec![("|τ| / limit", TEXT_COLOUR)];
        title.extend(labels.iter().map(|(t, c)| (t.as_str(), *c)));
        self.frame(a, &title, top);
        // The limit.
        let ctx = &self.ctx;
        let y = a.y + a.h * (1.0 - 1.0 / top);
        ctx.set_stroke_style_str(LIMIT_COLOUR);
        ctx.set_line_dash(&self.dash).ok();
        ctx.begin_path();
        ctx.move_to(a.x, y);
        ctx.line_to(a.x + a.w, y);
        ctx.stroke();
        ctx.set_line_dash(&self.solid).ok();
        for (i, colour) in JOINT_COLOURS.iter().enumerate() {
            self.series(history, a, span, top, colour, |s| s.torque_ratio[i]);
        }
        let note = self
            .off_scale(history, a, span, top, "×", |s| s.torque_ratio.iter().copied().fold(0.0, f64::max));
        self.canvas.set_attribute("data-torque-top", &format_axis(top)).ok();
        self.canvas
            .set_attribute("data-torque-off-scale", if note.is_some() { "true" } else { "false" })
            .ok();
        self.canvas.set_attribute("data-torque-off-scale-note", note.as_deref().unwrap_or("")).ok();
    }

    fn distance_pane(&self, history: &History, a: Area, span: (f64, f64)) {
        let error = |s: &PlotSample| s.position_error.max(s.orientation_error);
        let top = nice_top(Self::largest(history, error).clamp(0.01, DISTANCE_TOP_MAX));
        self.frame(
            a,
            &[
                ("distance to goal", TEXT_COLOUR),
                ("position [m]", POSITION_COLOUR),
                ("angle [rad]", ORIENTATION_COLOUR),
            ],
            top,
        );
        self.series(history, a, span, top, POSITION_COLOUR, |s| s.position_error);
        self.series(history, a, span, top, ORIENTATION_COLOUR, |s| s.orientation_error);
        self.off_scale(history, a, span, top, "", error);
    }

    fn sigma_pane(&self, history: &History, a: Area, span: (f64, f64)) {
        let top = nice_top(Self::largest(history, |s| s.sigma_min).max(0.05));
        let ctx = &self.ctx;
        // The lock periods, shaded: each lock in its own third of the height so overlaps stay visible.
        for (k, colour) in LOCK_COLOURS.iter().enumerate() {
            ctx.set_fill_style_str(colour);
            for (t0, t1) in history.lock_spans(k) {
                let x0 = a.x + ((t0 - span.0) / WINDOW).max(0.0) * a.w;
                let x1 = a.x + ((t1 - span.0) / WINDOW).max(0.0) * a.w;
                ctx.fill_rect(x0, a.y + a.h * k as f64 / 3.0, (x1 - x0).max(1.0), a.h / 3.0);
            }
        }
        self.frame(
            a,
            &[
                ("σmin(J)", SIGMA_COLOUR),
                ("head", "#f040d8"),
                ("elbow", "#ff8c1a"),
                ("wrist", "#1ad8ff"),
                ("lock on", TEXT_COLOUR),
            ],
            top,
        );
        self.series(history, a, span, top, SIGMA_COLOUR, |s| s.sigma_min);
    }
}

/// A round axis maximum at or above `x` (1, 2 or 5 times a power of ten).
fn nice_top(x: f64) -> f64 {
    let p = 10f64.powf(x.log10().floor());
    [1.0, 2.0, 5.0, 10.0].into_iter().map(|m| m * p).find(|t| *t >= x * 0.999_999).unwrap_or(10.0 * p)
}

/// An off-scale maximum as short text: plain below 10⁴ (two decimals below 100, whole above: "8.71",
/// "1531"), a short exponent above ("2.9e4").
fn format_off_scale(x: f64) -> String {
    if x < 100.0 {
        format!("{x:.2}")
    } else if x < 1e4 {
        format!("{x:.0}")
    } else {
        format!("{x:.1e}")
    }
}

/// An axis maximum as short text (`nice_top`'s values, without binary noise).
fn format_axis(x: f64) -> String {
    format!("{}", (x * 1e6).round() / 1e6)
}
