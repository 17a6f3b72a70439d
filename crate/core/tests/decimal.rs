//! Pins `decimal::parse_f64` to `str::parse::<f64>`: the same value, bit for bit, or the same refusal, on
//! random doubles written shortest, long and in exponent form, on the midpoints between neighbouring
//! doubles (where the rounding is a tie) and just off them, on the subnormal and overflow boundaries, on
//! long digit strings, and on random short strings of the grammar's characters, most of them malformed.

mod common;

use common::{Rng, dual_test};
use puma_core::decimal::parse_f64;

/// The two parsers agree on `text` (NaN with NaN, else bit for bit, so −0 is told from 0).
fn agree(text: &str) {
    let expected = text.parse::<f64>().ok();
    let got = parse_f64(text);
    let same = match (expected, got) {
        (Some(a), Some(b)) => a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()),
        (None, None) => true,
        _ => false,
    };
    let shown: String = text.chars().take(60).collect();
    let more =
        if shown.len() < text.len() { format!("… ({} characters)", text.len()) } else { String::new() };
    assert!(same, "'{shown}{more}': str::parse gives {expected:?}, parse_f64 {got:?}");
}

/// A double of random bits (every exponent equally likely), NaN excluded.
fn random_double(rng: &mut Rng) -> f64 {
    loop {
        let x = f64::from_bits(rng.next_u64());
        if !x.is_nan() {
            return x;
        }
    }
}

/// The exact decimal digits of the midpoint between `x` and the next double up (x ≥ 0, finite): x = m·2^e,
/// so the midpoint is (2m + 1)·2^(e − 1), that is (2m + 1)·5^k·10^−k for k = 1 − e > 0, else (2m + 1)·2^−k.
fn midpoint_text(x: f64) -> String {
    let bits = x.to_bits();
    let (exp, frac) = ((bits >> 52) as i64, bits & ((1 << 52) - 1));
    let (m, e) = if exp == 0 { (frac, -1074) } else { (frac | (1 << 52), exp - 1075) };
    let k = 1 - e;
    // Base-10⁹ digits, least significant first.
    let odd = 2 * m + 1;
    let mut big =
        vec![odd % 1_000_000_000, odd / 1_000_000_000 % 1_000_000_000, odd / 1_000_000_000_000_000_000];
    let (factor, times) = if k > 0 { (5, k) } else { (2, -k) };
    for _ in 0..times {
        let mut carry = 0;
        for d in &mut big {
            let wide = *d * factor + carry;
            *d = wide % 1_000_000_000;
            carry = wide / 1_000_000_000;
        }
        if carry > 0 {
            big.push(carry);
        }
    }
    let digits: String = big.iter().rev().map(|d| format!("{d:09}")).collect();
    let digits = digits.trim_start_matches('0');
    if k > 0 { format!("{digits}e-{k}") } else { digits.to_string() }
}

#[dual_test]
fn agrees_with_str_parse_on_edge_strings() {
    let texts = [
        "",
        "+",
        "-",
        ".",
        "e",
        "e1",
        ".e1",
        "1e",
        "1e+",
        "1e-",
        "1.",
        ".5",
        "+.5",
        "-.5",
        "1.e5",
        "1.5E+3",
        "1.5e-3",
        "0",
        "-0",
        "+0",
        "0.0",
        "-0.0",
        "00000",
        "000.000e99999",
        "1e99999999999999999999",
        "1e-99999999999999999999",
        "-1e-400",
        "1e400",
        "1.7976931348623157e308",
        "1.7976931348623158e308",
        "1.7976931348623159e308",
        "179769313486231580793728971405303415079934132710037826936173778980444968292764750946649017977587207096330286416692887910946555547851940402630657488671505820681908902000708383676273854845817711531764475730270069855571366959622842914819860834936475292719074168444365510704342711559699508093042880177904174771e0",
        "2.2250738585072014e-308",
        "2.2250738585072011e-308",
        "2.225073858507201e-308",
        "4.9406564584124654e-324",
        "2.4703282292062327e-324",
        "2.4703282292062328e-324",
        "2.470328229206232720882e-324",
        "5e-324",
        "3e-324",
        "1e-323",
        "7e-324",
        "inf",
        "-inf",
        "+inf",
        "INF",
        "Infinity",
        "-INFINITY",
        "infinit",
        "infinityy",
        "nan",
        "NaN",
        "-nan",
        "+NAN",
        "nana",
        "in",
        " 1",
        "1 ",
        "1_000",
        "0x10",
        "1,5",
        "1.2.3",
        "1e5e3",
        "--1",
        "+-1",
        "-+1",
        "１",
        "1é",
        "9007199254740993",
        "9007199254740992.5",
        "0.30000000000000004",
        "0.1",
        "0.2",
        "0.3",
        "123456789012345678901234567890",
        "1e22",
        "1e23",
        "8.98846567431158e307",
        "0.000000000000000000000000000000000000000000001e-280",
        "4.94065645841246544176568792868e-324",
    ];
    for text in texts {
        agree(text);
    }
    // 10 000 digits, with and without a non-zero tail past the kept ones.
    let long = format!("1.{}", "0".repeat(9_998));
    agree(&long);
    agree(&format!("{long}1"));
    agree(&format!("{}e-9000", "3".repeat(9_000)));
    agree(&format!("0.{}1", "0".repeat(5_000)));
    // More digits after the point than a written exponent counts to (it stops growing past 2¹⁶).
    agree(&format!("0.{}1e1000000", "0".repeat(150_000)));
    agree(&format!("{}e-1000000", "1".repeat(100_000)));
    for exponent in ["65535", "65536", "655359", "655360", "6553600", "99999999999"] {
        agree(&format!("1e{exponent}"));
        agree(&format!("1e-{exponent}"));
        agree(&format!("0.{}1e{exponent}", "0".repeat(70_000)));
    }
}

#[dual_test]
fn agrees_with_str_parse_on_random_doubles() {
    let mut rng = Rng::new(16);
    for i in 0..20_000 {
        let x = if i % 2 == 0 { random_double(&mut rng) } else { rng.range(-1e3, 1e3) };
        agree(&format!("{x}"));
        agree(&format!("{x:e}"));
        agree(&format!("{x:.25e}"));
        agree(&format!("{x:.12}"));
        agree(&format!("{:.3}", x.abs()));
    }
}

#[dual_test]
fn agrees_with_str_parse_on_midpoints() {
    let mut rng = Rng::new(17);
    let mut xs: Vec<f64> = (0..600).map(|_| random_double(&mut rng).abs()).collect();
    xs.extend([
        0.0,
        f64::from_bits(1),
        f64::MIN_POSITIVE,
        f64::MAX.next_down(),
        f64::MAX,
        1.0,
        0.1,
        1e22,
        1e23,
    ]);
    xs.extend((0..200).map(|i| f64::from_bits(1 + i * 0x0003_0000_0000_0000 / 200))); // subnormals
    for x in xs {
        let mid = midpoint_text(x);
        agree(&mid);
        // Just off the tie, above and below: a digit 1 at the end, or the last digit one less.
        let (digits, tail) = mid.split_once('e').map_or((mid.as_str(), ""), |(d, t)| (d, t));
        let tail = if tail.is_empty() { String::new() } else { format!("e{tail}") };
        agree(&format!("{digits}0000001{tail}"));
        let mut lower = digits.as_bytes().to_vec();
        if let Some(last) = lower.iter_mut().rev().find(|d| **d != b'0') {
            *last -= 1;
        }
        agree(&format!("{}{tail}", String::from_utf8(lower).expect("digits")));
        agree(&format!("{}9999999{tail}", &digits));
    }
}

#[dual_test]
fn agrees_with_str_parse_on_random_strings() {
    let mut rng = Rng::new(18);
    let alphabet = b"0123456789.eE+-infatyINFTY 5";
    for _ in 0..50_000 {
        let len = (rng.next_u64() % 9) as usize;
        let text: String =
            (0..len).map(|_| alphabet[(rng.next_u64() % alphabet.len() as u64) as usize] as char).collect();
        agree(&text);
    }
    // Random digit strings of every length to 40 and random exponents, dot anywhere.
    for _ in 0..20_000 {
        let len = 1 + (rng.next_u64() % 40) as usize;
        let mut text: String = (0..len).map(|_| char::from(b'0' + (rng.next_u64() % 10) as u8)).collect();
        let dot = (rng.next_u64() % (len as u64 + 1)) as usize;
        text.insert(dot, '.');
        if text == "." {
            continue;
        }
        let exponent = (rng.next_u64() % 700) as i64 - 350;
        agree(&text);
        agree(&format!("{text}e{exponent}"));
    }
}
