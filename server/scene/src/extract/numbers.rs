//! Numbers of a value as the coders want them: parsed floats or integers, plus what the
//! printed text says about precision (for lossless coding).

use crate::syntax_view::Value;
use wrl_syntax::numbers;

/// The numbers of one value, with the largest count of printed decimals.
#[derive(Clone, Debug, PartialEq)]
pub struct Numbers {
    pub values: Vec<f64>,
    /// Most digits after the decimal point in any number; `None` when some number is written
    /// with an exponent or in hex (no decimal grid describes it).
    pub decimals: Option<u32>,
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct NumbersError {
    pub offset: u32,
    pub message: String,
}

fn text_of<'a>(value: &Value<'a>) -> Option<(u32, &'a [u8])> {
    match value {
        Value::NumArray(t) => Some((t.start(), t.text())),
        Value::Sf(n) | Value::Mf(n) => Some((n.start(), n.text())),
        _ => None,
    }
}

/// Floats of a number value (bracketed or not).
pub fn floats(value: &Value<'_>) -> Result<Numbers, NumbersError> {
    let Some((start, text)) = text_of(value) else {
        return Err(NumbersError {
            offset: value.start(),
            message: "expected numbers".into(),
        });
    };
    let mut values = Vec::new();
    let mut decimals = Some(0u32);
    for (at, word) in numbers::words(text) {
        let v = numbers::parse_float(word).ok_or_else(|| NumbersError {
            offset: start + at as u32,
            message: format!("'{}' is not a number", String::from_utf8_lossy(word)),
        })?;
        values.push(v);
        if word.iter().any(|b| matches!(b, b'e' | b'E' | b'x' | b'X')) {
            decimals = None;
        } else if let Some(d) = decimals.as_mut() {
            let frac = word
                .iter()
                .position(|&b| b == b'.')
                .map_or(0, |p| word.len() - p - 1);
            *d = (*d).max(frac as u32);
        }
    }
    Ok(Numbers { values, decimals })
}

/// Integers of an index value.
pub fn ints(value: &Value<'_>) -> Result<Vec<i32>, NumbersError> {
    let Some((start, text)) = text_of(value) else {
        return Err(NumbersError {
            offset: value.start(),
            message: "expected integers".into(),
        });
    };
    numbers::words(text)
        .map(|(at, word)| {
            numbers::parse_int(word)
                .and_then(|v| i32::try_from(v).ok())
                .ok_or_else(|| NumbersError {
                    offset: start + at as u32,
                    message: format!("'{}' is not an index", String::from_utf8_lossy(word)),
                })
        })
        .collect()
}
