//! The client's `wrlc.*` settings, read in one place: [`Settings::from_json`] takes the
//! `wrlc` section of `workspace/configuration` or of `didChangeConfiguration`.

use serde_json::Value;
use wrl_scene::coded::protos;
use wrl_scene::encode::{EncodeOptions, Predictor};

/// The names of the `wrlc` settings that [`Settings::from_json`] reads (the editor packages'
/// configuration lists exactly these; tests/editor_packages.rs compares them).
pub const SETTINGS: [&str; 10] = [
    "tolerance",
    "posBits",
    "texBits",
    "angleTolerance",
    "rawNormals",
    "lossless",
    "predictor",
    "decoders",
    "wrapArrays",
    "strict",
];

/// What the server does differently by the client's settings; the default is what it does
/// before any are read.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Settings {
    /// The coding options of the code actions and commands (the CLI's defaults until read).
    pub coding: EncodeOptions,
    /// `wrapArrays`: formatting re-wraps long number lists (off unless set).
    pub wrap_arrays: bool,
    /// `strict`: the warnings of `check::STRICT_CODES` are errors, as with
    /// `wrlc check --strict` (off unless set).
    pub strict: bool,
}

impl Settings {
    /// The settings from the client's `wrlc` section; anything missing or malformed keeps its
    /// default.
    pub fn from_json(v: &Value) -> Settings {
        Settings {
            coding: coding_options(v),
            wrap_arrays: v
                .get("wrapArrays")
                .and_then(Value::as_bool)
                .unwrap_or(false),
            strict: v.get("strict").and_then(Value::as_bool).unwrap_or(false),
        }
    }
}

/// The coding options of `tolerance`, `posBits`, `texBits`, `angleTolerance`, `rawNormals`,
/// `lossless`, `predictor` and `decoders`; the defaults are the CLI's.
fn coding_options(v: &Value) -> EncodeOptions {
    let mut o = EncodeOptions::default();
    let Some(m) = v.as_object() else { return o };
    let float = |k: &str| {
        m.get(k)
            .and_then(Value::as_f64)
            .filter(|x| x.is_finite() && *x > 0.0)
    };
    let bits = |k: &str| {
        m.get(k)
            .and_then(Value::as_u64)
            .filter(|b| (1..=24).contains(b))
            .map(|b| b as u32)
    };
    if let Some(t) = float("tolerance") {
        o.tolerance = t;
    }
    if let Some(t) = float("angleTolerance") {
        o.angle_tolerance = t;
    }
    if let Some(b) = bits("posBits") {
        o.pos_bits = Some(b);
    }
    if let Some(b) = bits("texBits") {
        o.tex_bits = Some(b);
    }
    if let Some(l) = m.get("lossless").and_then(Value::as_bool) {
        o.lossless = l;
    }
    if let Some(r) = m.get("rawNormals").and_then(Value::as_bool) {
        o.raw_normals = r;
    }
    o.predictor = match m.get("predictor").and_then(Value::as_str) {
        Some("delta") => Some(Predictor::Delta),
        Some("parallelogram") => Some(Predictor::Parallelogram),
        _ => None,
    };
    if let Some(d) = m
        .get("decoders")
        .and_then(Value::as_str)
        .and_then(|d| protos::Decoders::parse(d).ok())
    {
        o.decoders = d;
    }
    o
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn settings_read_from_json_with_the_cli_defaults() {
        assert_eq!(
            Settings::from_json(&Value::Null).coding,
            EncodeOptions::default()
        );
        let o = Settings::from_json(&json!({"tolerance": 0.001, "posBits": 8, "texBits": 12, "angleTolerance": 0.5, "lossless": true, "predictor": "delta", "rawNormals": true}),
        )
        .coding;
        assert_eq!(
            (
                o.tolerance,
                o.pos_bits,
                o.tex_bits,
                o.angle_tolerance,
                o.lossless,
                o.raw_normals
            ),
            (0.001, Some(8), Some(12), 0.5, true, true)
        );
        assert_eq!(o.predictor, Some(Predictor::Delta));
        assert_eq!(
            Settings::from_json(&json!({"posBits": 99, "tolerance": -1, "decoders": "inline"}))
                .coding,
            EncodeOptions::default()
        );
        assert_eq!(
            Settings::from_json(&json!({"decoders": "extern:../wrlc-decoders.wrl"}))
                .coding
                .decoders,
            protos::Decoders::Extern("../wrlc-decoders.wrl".into())
        );
        assert_eq!(
            Settings::from_json(&json!({"decoders": "none"}))
                .coding
                .decoders,
            protos::Decoders::None
        );
    }

    #[test]
    fn wrap_arrays_only_when_set() {
        assert!(Settings::from_json(&json!({"wrapArrays": true})).wrap_arrays);
        assert!(!Settings::from_json(&json!({})).wrap_arrays);
    }
}
