//! Decimal text to `f64`, correctly rounded (to nearest, ties to even): the share links and the page's
//! typed inputs read their numbers through [`parse_f64`].
//!
//! It accepts exactly what `str::parse::<f64>` accepts and returns the same value for every input (the
//! tests compare the two on random, boundary and malformed strings). It exists for the download: core's
//! parser carries a 10 kB table of powers of five for its fast path, 10 KiB of gzip in the WebGPU page
//! module (the WebGL2 one keeps core's parser anyway, for naga's shaders), where this one works in exact
//! integer arithmetic, which for the few dozen short numbers of a link or a text field takes microseconds.

/// Significant digits kept; later ones only tell whether the number is above the kept ones. Every double
/// and every midpoint between two doubles has at most 767, so this decides the rounding exactly.
const MAX_DIGITS: usize = 800;

/// `text` as `f64`, with the grammar of `str::parse::<f64>`: an optional sign, then digits with at most one
/// `.` (at least one digit), then optionally `e` or `E`, an optional sign and at least one digit; or `inf`,
/// `infinity` or `nan` in any case. No spaces. `None` for anything else.
pub fn parse_f64(text: &str) -> Option<f64> {
    let (negative, body) = match text.as_bytes().first()? {
        b'-' => (true, &text[1..]),
        b'+' => (false, &text[1..]),
        _ => (false, text),
    };
    let magnitude = match parse_number(body.as_bytes()) {
        Some(value) => value,
        None => match body.to_ascii_lowercase().as_str() {
            "inf" | "infinity" => f64::INFINITY,
            "nan" => f64::NAN,
            _ => return None,
        },
    };
    Some(if negative { -magnitude } else { magnitude })
}

/// An unsigned decimal number, or `None` where `bytes` is not one.
#[inline(never)]
fn parse_number(bytes: &[u8]) -> Option<f64> {
    // value = digits × 10^exponent; the digits without leading zeros.
    let mut digits = Vec::new();
    let mut exponent: i64 = 0;
    let (mut any_digit, mut after_dot) = (false, false);
    let mut rest = bytes;
    while let Some((&b, next)) = rest.split_first() {
        match b {
            b'0'..=b'9' => {
                any_digit = true;
                if b != b'0' || !digits.is_empty() {
                    digits.push(b - b'0');
                }
                exponent -= i64::from(after_dot);
            }
            b'.' if !after_dot => after_dot = true,
            _ => break,
        }
        rest = next;
    }
    if !any_digit {
        return None;
    }
    if let Some((&e, after_e)) = rest.split_first() {
        if e != b'e' && e != b'E' {
            return None;
        }
        let (sign, written) = match after_e.split_first() {
            Some((b'-', written)) => (-1, written),
            Some((b'+', written)) => (1, written),
            _ => (1, after_e),
        };
        if written.is_empty() || !written.iter().all(u8::is_ascii_digit) {
            return None;
        }
        // It stops growing past 2¹⁶ (where every value is 0 or infinite), as `str::parse`'s does, so that
        // the two agree even on a number with more digits after the point than that.
        let written =
            written.iter().fold(0, |n: i64, &d| if n < 0x10000 { n * 10 + i64::from(d - b'0') } else { n });
        exponent += sign * written;
    }
    while digits.last() == Some(&0) {
        digits.pop();
        exponent += 1;
    }
    if digits.is_empty() {
        return Some(0.0);
    }
    if digits.len() > MAX_DIGITS {
        // The dropped digits end in a non-zero one: a 1 after the kept ones stands for them.
        exponent += (digits.len() - MAX_DIGITS - 1) as i64;
        digits.truncate(MAX_DIGITS);
        digits.push(1);
    }
    Some(nearest(&digits, exponent))
}

/// The double nearest to digits × 10^exponent (digits without leading zeros, not all zero).
#[inline(never)]
fn nearest(digits: &[u8], exponent: i64) -> f64 {
    let count = digits.len() as i64;
    if count - 1 + exponent >= 309 {
        return f64::INFINITY; // ≥ 10³⁰⁹, past the largest double
    }
    if count + exponent <= -324 {
        return 0.0; // < 10⁻³²⁴, under half the smallest double
    }
    // value = numerator / denominator exactly.
    let mut numerator = Big::default();
    for &d in digits {
        numerator.mul_add(10, u32::from(d));
    }
    let mut denominator = Big(vec![1]);
    let scale = if exponent >= 0 { &mut numerator } else { &mut denominator };
    for _ in 0..exponent.unsigned_abs() {
        scale.mul_add(10, 0);
    }
    // q = ⌊value · 2^shift⌋ with 2⁶⁴ ≤ q < 2⁶⁶, by long division; `inexact` when a remainder is left.
    let shift = 65 - (numerator.bits() as i64 - denominator.bits() as i64);
    if shift >= 0 {
        numerator.shl(shift as usize);
    } else {
        denominator.shl(shift.unsigned_abs() as usize);
    }
    denominator.shl(65);
    let mut q: u128 = 0;
    for bit in (0..66).rev() {
        if numerator.at_least(&denominator) {
            numerator.sub(&denominator);
            q |= 1 << bit;
        }
        denominator.shr1();
    }
    let inexact = !numerator.0.is_empty();
    // value ∈ [2^e, 2^(e+1)); a normal double keeps 53 bits, a subnormal those down to 2⁻¹⁰⁷⁴.
    let top = 127 - i64::from(q.leading_zeros());
    let e = top - shift;
    let precision = if e >= -1022 { 53 } else { e + 1075 };
    let dropped = (top + 1 - precision) as u32;
    let mut mantissa = (q >> dropped) as u64;
    let rest = q & ((1u128 << dropped) - 1);
    let half = 1u128 << (dropped - 1);
    if rest > half || (rest == half && (inexact || mantissa & 1 == 1)) {
        mantissa += 1;
    }
    // A subnormal's bits are its mantissa in units of 2⁻¹⁰⁷⁴; a normal's add the biased exponent. A
    // mantissa rounded up to the next power of two carries into the exponent either way.
    let bits = if e >= -1022 { (((e + 1023) as u64) << 52) + mantissa - (1 << 52) } else { mantissa };
    if bits >= f64::INFINITY.to_bits() { f64::INFINITY } else { f64::from_bits(bits) }
}

/// A natural number: base-2³² digits, least significant first, without leading zero digits.
#[derive(Default)]
struct Big(Vec<u32>);

impl Big {
    /// self = self · factor + add.
    #[inline(never)]
    fn mul_add(&mut self, factor: u32, add: u32) {
        let mut carry = u64::from(add);
        for limb in &mut self.0 {
            let wide = u64::from(*limb) * u64::from(factor) + carry;
            *limb = wide as u32;
            carry = wide >> 32;
        }
        if carry != 0 {
            self.0.push(carry as u32);
        }
    }

    fn bits(&self) -> usize {
        self.0.last().map_or(0, |top| 32 * self.0.len() - top.leading_zeros() as usize)
    }

    /// self = self · 2^n.
    #[inline(never)]
    fn shl(&mut self, n: usize) {
        let (limbs, bits) = (n / 32, n % 32);
        if bits != 0 {
            let mut carry = 0;
            for limb in &mut self.0 {
                let next = *limb >> (32 - bits);
                *limb = (*limb << bits) | carry;
                carry = next;
            }
            if carry != 0 {
                self.0.push(carry);
            }
        }
        if limbs != 0 {
            let mut shifted = vec![0; limbs];
            shifted.extend_from_slice(&self.0);
            self.0 = shifted;
        }
    }

    /// self = ⌊self / 2⌋.
    #[inline(never)]
    fn shr1(&mut self) {
        let mut carry = 0;
        for limb in self.0.iter_mut().rev() {
            let next = *limb << 31;
            *limb = (*limb >> 1) | carry;
            carry = next;
        }
        self.trim();
    }

    #[inline(never)]
    fn at_least(&self, other: &Big) -> bool {
        let by_length = self.0.len().cmp(&other.0.len());
        by_length.then_with(|| self.0.iter().rev().cmp(other.0.iter().rev())).is_ge()
    }

    /// self = self − other, for other ≤ self.
    #[inline(never)]
    fn sub(&mut self, other: &Big) {
        let mut borrow = false;
        for (i, limb) in self.0.iter_mut().enumerate() {
            let (d, b1) = limb.overflowing_sub(other.0.get(i).copied().unwrap_or(0));
            let (d, b2) = d.overflowing_sub(u32::from(borrow));
            *limb = d;
            borrow = b1 || b2;
        }
        self.trim();
    }

    fn trim(&mut self) {
        while self.0.last() == Some(&0) {
            self.0.pop();
        }
    }
}
