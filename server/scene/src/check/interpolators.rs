//! Interpolator checks: one keyValue per key (or a whole set per key for the Coordinate and
//! Normal interpolators), and keys that never decrease.

use super::geometry::count_numbers;
use crate::diagnostic::Diagnostic;
use crate::node_table::NodeDef;
use crate::syntax_view::{NodeView, Value};
use wrl_syntax::numbers;

pub fn check(def: &NodeDef, view: &NodeView<'_>, out: &mut Vec<Diagnostic>) {
    let (per, sets) = match def.name {
        "ScalarInterpolator" => (1, false),
        "PositionInterpolator" | "ColorInterpolator" => (3, false),
        "OrientationInterpolator" => (4, false),
        "CoordinateInterpolator" | "NormalInterpolator" => (3, true),
        _ => return,
    };
    let key = view.field("key").and_then(|f| f.value());
    let key_value = view.field("keyValue").and_then(|f| f.value());
    // Inside a PROTO body a field bound with IS gets its value from each instance, which the
    // body cannot know: there is nothing to count against.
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
