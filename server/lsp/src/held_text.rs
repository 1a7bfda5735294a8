//! Big strings of a reply, held beside it until the transport writes them.
//!
//! tower-lsp-server turns every result into a `serde_json::Value`, copying each string on the
//! way, and keeps the result alive while it does. A formatting reply for a 50 MB document would
//! so exist twice at once, and a third time as the written body. A text given to [`hold`]
//! instead stands in the reply as a short placeholder; the transport's writer takes the texts of
//! a reply out of here ([`take`]) and writes each in its placeholder's place ([`Resolved`]),
//! so the text is never copied. The placeholder starts with a NUL character, which no text of
//! a VRML document holds, and names a number given out once.

use std::collections::HashMap;
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
use std::sync::Mutex;

use serde::ser::{SerializeMap, SerializeSeq};
use serde::{Serialize, Serializer};
use serde_json::Value;

/// Texts up to this size go into the reply as they are.
pub const HOLD_ABOVE: usize = 64 << 10;
const MARK: &str = "\u{0}wrlc-held-text:";

static HELD: Mutex<Option<HashMap<u64, String>>> = Mutex::new(None);
static NEXT: AtomicU64 = AtomicU64::new(0);
/// How many texts are held: while none is, the writer need not look into a reply at all.
static HELD_COUNT: AtomicUsize = AtomicUsize::new(0);

/// The text itself when it is small; else a placeholder, with the text held for the writer.
pub fn hold(text: String) -> String {
    if text.len() <= HOLD_ABOVE {
        return text;
    }
    let id = NEXT.fetch_add(1, Ordering::Relaxed);
    let mut held = HELD.lock().unwrap_or_else(|e| e.into_inner());
    held.get_or_insert_with(HashMap::new).insert(id, text);
    HELD_COUNT.fetch_add(1, Ordering::SeqCst);
    format!("{MARK}{id}")
}

fn placeholder_id(s: &str) -> Option<u64> {
    s.strip_prefix(MARK)?.parse().ok()
}

/// The held texts whose placeholders `value` holds, taken out of the store (empty when it holds
/// none). While nothing is held, as for almost every reply, `value` is not looked into.
pub fn take(value: &Value) -> HashMap<u64, String> {
    if HELD_COUNT.load(Ordering::SeqCst) == 0 {
        return HashMap::new();
    }
    let mut ids = Vec::new();
    placeholders(value, &mut ids);
    if ids.is_empty() {
        return HashMap::new();
    }
    let mut held = HELD.lock().unwrap_or_else(|e| e.into_inner());
    let Some(store) = held.as_mut() else {
        return HashMap::new();
    };
    let taken: HashMap<u64, String> = ids
        .into_iter()
        .filter_map(|id| Some((id, store.remove(&id)?)))
        .collect();
    HELD_COUNT.fetch_sub(taken.len(), Ordering::SeqCst);
    taken
}

fn placeholders(value: &Value, ids: &mut Vec<u64>) {
    match value {
        Value::String(s) => ids.extend(placeholder_id(s)),
        Value::Array(items) => items.iter().for_each(|v| placeholders(v, ids)),
        Value::Object(map) => map.values().for_each(|v| placeholders(v, ids)),
        _ => {}
    }
}

/// `value` serialized with each placeholder replaced by its text.
pub struct Resolved<'a> {
    pub value: &'a Value,
    pub texts: &'a HashMap<u64, String>,
}

impl Serialize for Resolved<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let inner = |value| Resolved {
            value,
            texts: self.texts,
        };
        match self.value {
            Value::String(text) => {
                let held = placeholder_id(text).and_then(|id| self.texts.get(&id));
                s.serialize_str(held.unwrap_or(text))
            }
            Value::Array(items) => {
                let mut seq = s.serialize_seq(Some(items.len()))?;
                for v in items {
                    seq.serialize_element(&inner(v))?;
                }
                seq.end()
            }
            Value::Object(fields) => {
                let mut map = s.serialize_map(Some(fields.len()))?;
                for (k, v) in fields {
                    map.serialize_entry(k, &inner(v))?;
                }
                map.end()
            }
            other => other.serialize(s),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn a_big_text_travels_beside_the_reply_and_comes_back_in_its_place() {
        let big = "x\n".repeat(HOLD_ABOVE);
        let small = "  ".to_string();
        let reply = json!([{"newText": hold(big.clone())}, {"newText": hold(small.clone())}]);
        assert!(
            reply.to_string().len() < 100,
            "the reply holds a placeholder"
        );
        let texts = take(&reply);
        assert_eq!(texts.len(), 1);
        let written = serde_json::to_value(Resolved {
            value: &reply,
            texts: &texts,
        })
        .unwrap();
        assert_eq!(written, json!([{"newText": big}, {"newText": small}]));
        // Taken once: the store keeps nothing.
        assert!(take(&reply).is_empty());
    }

    #[test]
    fn strings_that_only_look_like_placeholders_stay_as_they_are() {
        let value = json!([
            "\u{0}wrlc-held-text:999999999",
            "\u{0}wrlc-held-text:x",
            "plain"
        ]);
        let texts = take(&value);
        let written = serde_json::to_value(Resolved {
            value: &value,
            texts: &texts,
        })
        .unwrap();
        assert_eq!(written, value);
    }
}
