//! Interpolator checks: one keyValue per key (or a whole set per key for the Coordinate and
//! Normal interpolators), and keys that never decrease.

use super::geometry::count_numbers;
use crate::diagnostic::Diagnostic;
use crate::node_table::NodeDef;
use crate::syntax_view::{NodeView, Value};
use wrl_syntax::numbers;

/// Where an interpolator of a PROTO body gets a count from: its own value, or the interface
/// field it is bound to with IS (the instance's value, or the field's default).
#[derive(Clone, Debug)]
pub enum CountSource {
    Written(usize),
    Bound(String),
}

/// An interpolator of a PROTO body whose key or keyValue is bound with IS: the counts are
/// only known at each instance.
#[derive(Clone, Debug)]
pub struct BoundCounts {
    pub type_name: &'static str,
    pub key: CountSource,
    pub key_value: CountSource,
}

/// Numbers per keyValue, and whether each key has a whole set of them.
fn shape(type_name: &str) -> Option<(usize, bool)> {
    Some(match type_name {
        "ScalarInterpolator" => (1, false),
        "PositionInterpolator" | "ColorInterpolator" => (3, false),
        "OrientationInterpolator" => (4, false),
        "CoordinateInterpolator" | "NormalInterpolator" => (3, true),
        _ => return None,
    })
}

/// Whether `keys` keys and `numbers` keyValue numbers fit; the message when they do not.
pub fn count_problem(type_name: &str, keys: usize, numbers: usize) -> Option<String> {
    let (per, sets) = shape(type_name)?;
    let values = numbers / per;
    let counts_match = if sets {
        keys == 0 && values == 0 || keys > 0 && values.is_multiple_of(keys)
    } else {
        keys == values
    };
    let want = if sets {
        "a multiple of the key count"
    } else {
        "one per key"
    };
    (!counts_match).then(|| {
        format!("{type_name} has {keys} keys and {values} keyValues; there must be {want}")
    })
}

/// Checks the interpolator `view`; with a key or keyValue bound with IS (inside a PROTO body,
/// where each instance gives the value) it returns what to count at the instances instead.
pub fn check(def: &NodeDef, view: &NodeView<'_>, out: &mut Vec<Diagnostic>) -> Option<BoundCounts> {
    let (per, sets) = shape(def.name)?;
    let key = view.field("key").and_then(|f| f.value());
    let key_value = view.field("keyValue").and_then(|f| f.value());
    let source = |v: &Option<Value<'_>>| match v {
        Some(Value::Is(is)) => CountSource::Bound(
            is.significant_tokens()
                .last()
                .map(|t| t.text_lossy().into_owned())
                .unwrap_or_default(),
        ),
        Some(v) => CountSource::Written(count_numbers(v)),
        None => CountSource::Written(0),
    };
    let bound = [&key, &key_value]
        .iter()
        .any(|v| matches!(v, Some(Value::Is(_))));
    let keys = key.as_ref().map(count_numbers).unwrap_or(0);
    let values = key_value.as_ref().map(count_numbers).unwrap_or(0) / per;
    let counts_match = if sets {
        keys == 0 && values == 0 || keys > 0 && values.is_multiple_of(keys)
    } else {
        keys == values
    };
    let deferred = bound.then(|| BoundCounts {
        type_name: def.name,
        key: source(&key),
        key_value: source(&key_value),
    });
    if !counts_match && !bound {
        let at = key_value
            .as_ref()
            .or(key.as_ref())
            .map(|v| (v.start(), v.end()))
            .unwrap_or((view.0.start(), view.0.end()));
        let want = if sets {
            "a multiple of the key count"
        } else {
            "one per key"
        };
        out.push(Diagnostic::error(
            "key-count",
            at.0,
            at.1,
            format!(
                "{} has {keys} keys and {values} keyValues; there must be {want}",
                def.name
            ),
        ));
    }
    if let Some(k) = key {
        key_order(&k, out);
    }
    deferred
}

fn key_order(key: &Value<'_>, out: &mut Vec<Diagnostic>) {
    let (start, text) = match key {
        Value::NumArray(t) => (t.start(), t.text()),
        Value::Sf(n) | Value::Mf(n) => (n.start(), n.text()),
        _ => return,
    };
    let mut previous: Option<f64> = None;
    for (at, word) in numbers::words(text) {
        let Some(k) = numbers::parse_float(word) else {
            return;
        };
        if previous.is_some_and(|p| k < p) {
            let at = start + at as u32;
            out.push(Diagnostic::error(
                "key-order",
                at,
                at + word.len() as u32,
                format!(
                    "key {} is smaller than the key before it ({}); keys must not decrease",
                    String::from_utf8_lossy(word),
                    previous.unwrap()
                ),
            ));
            return;
        }
        previous = Some(k);
    }
}
