//! The `data` of a code action sent without its edit, which the client hands back on
//! `codeAction/resolve`.

use crate::code_actions::{ActionKind, CODABLE_TYPES};

/// What a code action sent without its edit needs to make it on resolve (its `data`): the
/// document and version it was offered for, what it does, and the byte range it was asked for.
#[derive(Clone, Debug)]
pub struct Deferred {
    pub uri: String,
    pub version: i32,
    pub kind: ActionKind,
    pub range: (u32, u32),
}

impl Deferred {
    pub fn to_json(&self) -> serde_json::Value {
        use ActionKind as K;
        let (kind, ty) = match self.kind {
            K::Encode(ty) => ("encode", ty),
            K::Decode => ("decode", ""),
            K::EncodeAll => ("encodeAll", ""),
            K::DecodeAll => ("decodeAll", ""),
            K::QuickFix => ("quickFix", ""),
        };
        serde_json::json!({"wrlc": {"uri": self.uri, "version": self.version, "kind": kind, "type": ty, "range": [self.range.0, self.range.1]}})
    }

    pub fn from_json(v: &serde_json::Value) -> Option<Deferred> {
        use ActionKind as K;
        let d = v.get("wrlc")?;
        let kind = match d.get("kind")?.as_str()? {
            "encode" => K::Encode(
                CODABLE_TYPES
                    .into_iter()
                    .find(|t| Some(*t) == d.get("type").and_then(|t| t.as_str()))?,
            ),
            "decode" => K::Decode,
            "encodeAll" => K::EncodeAll,
            "decodeAll" => K::DecodeAll,
            _ => return None,
        };
        let range = d.get("range")?.as_array()?;
        let offset = |i: usize| range.get(i)?.as_u64().and_then(|x| u32::try_from(x).ok());
        Some(Deferred {
            uri: d.get("uri")?.as_str()?.to_string(),
            version: i32::try_from(d.get("version")?.as_i64()?).ok()?,
            kind,
            range: (offset(0)?, offset(1)?),
        })
    }
}
