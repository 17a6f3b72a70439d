//! Pins that input errors read well and stay short: numbers in short form with JavaScript's names for the
//! non-finite ones, names cut to `Cut::MAX` characters, and quaternions of any finite size normalised
//! without overflow or underflow.

mod common;

use common::{assert_close, dual_test};
use puma_core::error::{Cut, InputError, JsNumber, unit_quaternion};

#[dual_test]
fn numbers_print_short_with_javascript_names() {
    let cases = [
        (0.0, "0"),
        (1.5, "1.5"),
        (-2.79, "-2.79"),
        (600000.0, "600000"),
        (1e-6, "0.000001"),
        (1e14, "100000000000000"),
        (1e15, "1e15"),
        (1e308, "1e308"),
        (-f64::MAX, "-1.7976931348623157e308"),
        (1e-7, "1e-7"),
        (2.5e-200, "2.5e-200"),
        (f64::MIN_POSITIVE / 4.0, "5.562684646268003e-309"),
        (f64::NAN, "NaN"),
        (f64::INFINITY, "Infinity"),
        (f64::NEG_INFINITY, "-Infinity"),
    ];
    for (x, shown) in cases {
        assert_eq!(JsNumber(x).to_string(), shown, "JsNumber({x:e})");
    }
    for i in -330..=330 {
        let x = -1.2345678901234567 * 10f64.powi(i);
        let shown = JsNumber(x).to_string();
        assert!(shown.len() <= 26, "10^{i}: '{shown}' has {} characters", shown.len());
    }
}

#[dual_test]
fn an_out_of_range_message_shows_short_numbers() {
    let e = InputError::OutOfRange { arg: "position", index: Some(2), value: 1e300, min: -3.0, max: 3.0 };
    assert_eq!(e.to_string(), "position[2] = 1e300 is out of range [-3, 3]");
    let e = InputError::NotFinite { arg: "q", index: None, value: f64::NEG_INFINITY };
    assert_eq!(e.to_string(), "q = -Infinity is not a finite number");
}

#[dual_test]
fn names_are_cut_to_a_few_dozen_characters() {
    assert_eq!(Cut("goto").to_string(), "goto");
    let exact = "n".repeat(Cut::MAX);
    assert_eq!(Cut(&exact).to_string(), exact, "a name of exactly Cut::MAX characters is whole");
    let long = "é".repeat(10_000);
    assert_eq!(Cut(&long).to_string(), format!("{}…", "é".repeat(Cut::MAX)));
    let e =
        InputError::UnknownName { arg: "mode", name: "m".repeat(1_000_000), allowed: "float, goto".into() };
    let message = e.to_string();
    assert!(message.len() < 100, "a million-character name gave {} bytes: {message:.120}", message.len());
    assert!(message.starts_with("mode 'mmm") && message.ends_with("…' is unknown; allowed: float, goto"));
}

#[dual_test]
fn an_unreadable_argument_names_the_place_and_what_it_threw() {
    let e = InputError::Unreadable { arg: "q", index: Some(2), thrown: "Error: boom".into() };
    assert_eq!(e.to_string(), "q[2] could not be read: reading it threw Error: boom");
    let e = InputError::Unreadable { arg: "settings", index: None, thrown: "x".repeat(5000) };
    assert!(e.to_string().chars().count() < 100, "{} characters", e.to_string().chars().count());
}

#[dual_test]
fn quaternions_of_any_finite_size_are_rotations() {
    for scale in [1e-300, 1e-200, 1e-100, 1e-9, 1.0, 1e100, 1e200, 1e300, f64::MAX] {
        let q = unit_quaternion([0.0, scale, -scale, 0.0])
            .unwrap_or_else(|e| panic!("[0, {scale:e}, -{scale:e}, 0] refused: {e}"));
        assert_close(q.i, core::f64::consts::FRAC_1_SQRT_2, 1e-15, &format!("x at scale {scale:e}"));
        assert_close(q.j, -core::f64::consts::FRAC_1_SQRT_2, 1e-15, &format!("y at scale {scale:e}"));
        assert_close(q.w.abs() + q.k.abs(), 0.0, 1e-15, &format!("w, z at scale {scale:e}"));
    }
    let q = unit_quaternion([5e-324, 0.0, 0.0, 0.0]).expect("the smallest subnormal is a direction");
    assert_eq!((q.w, q.i, q.j, q.k), (1.0, 0.0, 0.0, 0.0));
}

#[dual_test]
fn zero_and_non_finite_quaternions_are_refused_in_short_form() {
    let cases = [
        ([0.0; 4], "orientation [0, 0, 0, 0] is not a rotation: it needs a finite, non-zero quaternion"),
        (
            [1e300, f64::INFINITY, 0.0, f64::NAN],
            "orientation [1e300, Infinity, 0, NaN] is not a rotation: it needs a finite, non-zero quaternion",
        ),
    ];
    for (q, message) in cases {
        assert_eq!(unit_quaternion(q).expect_err("refused").to_string(), message);
    }
}
