//! Numbers as printed: the caller's text of each key, and the exact decimal it spells.
//!
//! Key-scale recovery works on the printed digits, not on the parsed float: the number of
//! decimals tells how precise a key is, and exact integer arithmetic on the digits avoids
//! the float margins of spec §7.1.

use std::borrow::Cow;

/// A number as it appears in the source text, together with the value the caller parsed.
#[derive(Clone, Debug, PartialEq)]
pub struct PrintedNumber<'a> {
    /// The token exactly as printed, for example `"0.333334"` or `"1e-05"`.
    pub text: Cow<'a, str>,
    /// The caller's parse of `text` (f64 or a widened f32).
    pub value: f64,
}

impl<'a> PrintedNumber<'a> {
    /// A printed number from its text and the caller's value.
    pub fn new(text: &'a str, value: f64) -> Self {
        PrintedNumber {
            text: Cow::Borrowed(text),
            value,
        }
    }

    /// Parses `text` as a float; `None` if it is not a number.
    pub fn parse(text: &'a str) -> Option<Self> {
        let value: f64 = text.trim().parse().ok()?;
        Some(PrintedNumber {
            text: Cow::Borrowed(text),
            value,
        })
    }

    /// A number that has no source text: printed as the shortest decimal of its f32.
    pub fn from_f32(value: f32) -> PrintedNumber<'static> {
        PrintedNumber {
            text: Cow::Owned(format!("{}", value)),
            value: value as f64,
        }
    }
}

/// An exact decimal `mantissa · 10^(-decimals)` read from printed text.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Decimal {
    pub mantissa: i128,
    /// Digits after the decimal point once any exponent is applied (never negative).
    pub decimals: u32,
    /// Printed digits from the first non-zero digit to the last digit (0 for zero).
    pub sig_digits: u32,
    /// Power of ten of the first non-zero digit (`None` for zero).
    pub lead_exp: Option<i32>,
}

/// Largest number of significant digits or decimals handled exactly.
const MAX_DIGITS: u32 = 30;

/// Reads a VRML float token (`-1.5`, `.5`, `2.`, `+3`, `1e-5`, `1.50E+2`) as an exact decimal.
/// Returns `None` for anything else or for numbers too long to handle exactly.
pub(crate) fn parse_decimal(text: &str) -> Option<Decimal> {
    let t = text.trim().as_bytes();
    let mut i = 0;
    let mut neg = false;
    if i < t.len() && (t[i] == b'+' || t[i] == b'-') {
        neg = t[i] == b'-';
        i += 1;
    }
    let mut digits: Vec<u8> = Vec::new();
    let mut int_digits = 0usize;
    while i < t.len() && t[i].is_ascii_digit() {
        digits.push(t[i] - b'0');
        int_digits += 1;
        i += 1;
    }
    let mut frac_digits = 0usize;
    if i < t.len() && t[i] == b'.' {
        i += 1;
        while i < t.len() && t[i].is_ascii_digit() {
            digits.push(t[i] - b'0');
            frac_digits += 1;
            i += 1;
        }
    }
    if digits.is_empty() {
        return None;
    }
    let mut exp: i64 = 0;
    if i < t.len() && (t[i] == b'e' || t[i] == b'E') {
        i += 1;
        let mut eneg = false;
        if i < t.len() && (t[i] == b'+' || t[i] == b'-') {
            eneg = t[i] == b'-';
            i += 1;
        }
        let start = i;
        while i < t.len() && t[i].is_ascii_digit() {
            exp = exp.saturating_mul(10).saturating_add((t[i] - b'0') as i64);
            i += 1;
        }
        if i == start {
            return None;
        }
        if eneg {
            exp = -exp;
        }
    }
    if i != t.len() {
        return None;
    }
    let first_nz = digits.iter().position(|&d| d != 0);
    let (sig_digits, lead_exp) = match first_nz {
        None => (0u32, None),
        Some(p) => {
            let sig = (digits.len() - p) as i64;
            let lead = int_digits as i64 - 1 - p as i64 + exp;
            if sig > MAX_DIGITS as i64 || lead.abs() > 300 {
                return None;
            }
            (sig as u32, Some(lead as i32))
        }
    };
    let mut mantissa: i128 = 0;
    for &d in &digits[first_nz.unwrap_or(digits.len())..] {
        mantissa = mantissa * 10 + d as i128;
    }
    let mut decimals = frac_digits as i64 - exp;
    if decimals < 0 {
        if mantissa != 0 {
            mantissa = mantissa.checked_mul(pow10(u32::try_from(-decimals).ok()?)?)?;
        }
        decimals = 0;
    }
    if mantissa == 0 {
        decimals = decimals.min(MAX_DIGITS as i64);
    }
    if decimals > MAX_DIGITS as i64 {
        return None;
    }
    if neg {
        mantissa = -mantissa;
    }
    Some(Decimal {
        mantissa,
        decimals: decimals as u32,
        sig_digits,
        lead_exp,
    })
}

/// 10^n as i128, `None` when it does not fit.
pub(crate) fn pow10(n: u32) -> Option<i128> {
    10i128.checked_pow(n)
}

/// Number of digits after the point in the shortest decimal that reads back as `v`.
pub(crate) fn shortest_decimals(v: f32) -> u32 {
    let s = format!("{}", v);
    match s.find('.') {
        Some(p) => (s.len() - p - 1) as u32,
        None => 0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_plain_and_exponent_forms() {
        let d = parse_decimal("0.00102353").unwrap();
        assert_eq!(
            (d.mantissa, d.decimals, d.sig_digits, d.lead_exp),
            (102353, 8, 6, Some(-3))
        );
        let d = parse_decimal("-1.50e-3").unwrap();
        assert_eq!(
            (d.mantissa, d.decimals, d.sig_digits, d.lead_exp),
            (-150, 5, 3, Some(-3))
        );
        let d = parse_decimal("2E2").unwrap();
        assert_eq!((d.mantissa, d.decimals, d.lead_exp), (200, 0, Some(2)));
        let d = parse_decimal(".5").unwrap();
        assert_eq!((d.mantissa, d.decimals), (5, 1));
        let d = parse_decimal("1.").unwrap();
        assert_eq!((d.mantissa, d.decimals), (1, 0));
        let d = parse_decimal("0").unwrap();
        assert_eq!(
            (d.mantissa, d.decimals, d.sig_digits, d.lead_exp),
            (0, 0, 0, None)
        );
        for bad in ["", "-", ".", "1e", "abc", "1.2.3", "0x10", "1e-5x"] {
            assert!(parse_decimal(bad).is_none(), "{bad}");
        }
        assert!(parse_decimal("1e-40").is_none());
    }

    #[test]
    fn shortest_decimals_of_f32() {
        assert_eq!(shortest_decimals(0.1), 1);
        assert_eq!(shortest_decimals(2.0), 0);
        assert_eq!(shortest_decimals(0.022784313), 9);
    }
}
