//! Why the encoder leaves a node as it is: a closed set of reasons, each with a stable code (for
//! JSON reports and diagnostics) and the message users read (its Display).

use std::fmt;

use wrl_codec::interpolators::Refusal as InterpolatorRefusal;
use wrl_codec::mesh::{Refusal as MeshRefusal, RefusalKind};

/// A reason to leave a codable node uncoded (coding-spec §8.6: what cannot be coded safely is
/// refused, never guessed).
#[derive(Clone, Debug, PartialEq)]
pub enum Refusal {
    /// The node's text does not parse cleanly.
    SyntaxErrors,
    /// Inside a PROTO body, these fields (or, `None`, some field) are bound with IS: the
    /// instance decides their values.
    BoundWithIs { fields: Option<String> },
    /// The array of a property node (`coord.point`, ...) is bound with IS.
    ArrayBoundWithIs { field: String, array: String },
    /// The property node is a USE of a node defined elsewhere.
    SharedByUse { field: String },
    /// The property node is DEF'd and USE'd elsewhere or routed: coding would reorder it for
    /// the others too.
    SharedOrRouted { field: String, name: String },
    /// A ROUTE sends to this event of the node: its values change at run time.
    RoutedTo { event: String },
    /// A ROUTE sends from this event of the node: it would carry coded values (or name an event
    /// that the coded node does not have).
    RoutedFrom { event: String },
    /// The field holds something other than a node.
    NotANode { field: String },
    /// The mesh has no Coordinate node.
    NoCoordinate,
    /// The Coordinate has no points (they may be filled at run time).
    NoPoints,
    /// The interpolator has no key or no keyValue.
    NoKeyOrValue,
    /// A field that the coded node has no place for.
    UnholdableField { name: String },
    /// A field's numbers do not read.
    BadNumbers { field: String, message: String },
    /// An array's length is not a multiple of its element size.
    NotAMultiple {
        what: &'static str,
        count: usize,
        per: usize,
    },
    /// The interpolator's keyValue does not have `per` numbers for each key.
    KeyCount {
        keys: usize,
        numbers: usize,
        per: usize,
    },
    /// `key` holds something other than numbers.
    KeyNotNumbers,
    /// A key's word is not a number.
    KeyNotANumber { word: String },
    /// The coded text would not be shorter.
    NotSmaller { before: usize, after: usize },
    /// The whole coded file would not be smaller after gzip (the whole-file rule).
    FileLarger,
    /// The mesh coder refused the arrays.
    Mesh(MeshRefusal),
    /// The interpolator coder refused the arrays.
    Interpolator(InterpolatorRefusal),
    /// A part of the node's text that the edit writes into is missing (should not happen once
    /// the arrays were read; the node stays as it is).
    MissingText(&'static str),
    /// The property node lacks the array field that the edit rewrites.
    MissingArray { field: String, array: String },
    /// `--lossless`: a number of an array that coding rewrites has more digits than a float
    /// holds, so no coding gives back the decimal value written (docs/coded-format.md §11.7).
    DigitsBeyondFloat {
        field: String,
        word: String,
        decoded: String,
    },
    /// The coded node exists in format version 3 only (a CodedPointSet), and version 3 may
    /// not be written: `--format 1` or `2`, or the file's declaration lacks `data`.
    NeedsVersion3,
}

impl Refusal {
    /// A stable, kebab-case name of the reason, for reports and diagnostics.
    pub fn code(&self) -> &'static str {
        match self {
            Refusal::SyntaxErrors => "syntax-errors",
            Refusal::BoundWithIs { .. } | Refusal::ArrayBoundWithIs { .. } => "bound-with-is",
            Refusal::SharedByUse { .. } | Refusal::SharedOrRouted { .. } => "shared",
            Refusal::RoutedTo { .. } | Refusal::RoutedFrom { .. } => "routed",
            Refusal::NotANode { .. }
            | Refusal::BadNumbers { .. }
            | Refusal::NotAMultiple { .. }
            | Refusal::KeyNotNumbers
            | Refusal::KeyNotANumber { .. } => "bad-value",
            Refusal::NoCoordinate | Refusal::NoPoints | Refusal::NoKeyOrValue => "no-data",
            Refusal::UnholdableField { .. } => "unholdable-field",
            Refusal::KeyCount { .. } => "key-count",
            Refusal::NotSmaller { .. } | Refusal::FileLarger => "not-smaller",
            Refusal::Mesh(r) => match r.kind {
                RefusalKind::NoValidFace => "no-valid-face",
                RefusalKind::BadIndex => "bad-index",
                RefusalKind::IndexStructure => "index-structure",
                RefusalKind::TooFewValues => "too-few-values",
                RefusalKind::NonFinite => "non-finite",
                RefusalKind::TooLarge => "too-large",
                RefusalKind::Internal => "internal",
            },
            Refusal::Interpolator(r) => match r {
                InterpolatorRefusal::NoKeys => "no-data",
                InterpolatorRefusal::LengthMismatch { .. } => "key-count",
                InterpolatorRefusal::NotFinite { .. } => "non-finite",
                InterpolatorRefusal::ToleranceUnreachable { .. } => "tolerance",
                InterpolatorRefusal::OutOfRange { .. } => "too-large",
                InterpolatorRefusal::NoLosslessGrid { .. } => "lossless-grid",
                InterpolatorRefusal::KeyTextMismatch { .. } | InterpolatorRefusal::BadOption(_) => {
                    "internal"
                }
            },
            Refusal::MissingText(_) | Refusal::MissingArray { .. } => "internal",
            Refusal::DigitsBeyondFloat { .. } => "lossless-digits",
            Refusal::NeedsVersion3 => "format",
        }
    }
}

impl fmt::Display for Refusal {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Refusal::SyntaxErrors => write!(f, "the node has syntax errors"),
            Refusal::BoundWithIs { fields: None } => {
                write!(f, "a field is bound with IS inside a PROTO body")
            }
            Refusal::BoundWithIs {
                fields: Some(fields),
            } => write!(f, "{fields} is bound with IS inside a PROTO body"),
            Refusal::ArrayBoundWithIs { field, array } => {
                write!(f, "{field}.{array} is bound with IS")
            }
            Refusal::SharedByUse { field } => write!(f, "its {field} node is shared (USE)"),
            Refusal::SharedOrRouted { field, name } => {
                write!(f, "its {field} node '{name}' is USE'd elsewhere or routed")
            }
            Refusal::RoutedTo { event } => write!(f, "a ROUTE sends to its {event}"),
            Refusal::RoutedFrom { event } => write!(f, "a ROUTE sends from its {event}"),
            Refusal::NotANode { field } => write!(f, "{field} does not hold a node"),
            Refusal::NoCoordinate => write!(f, "it has no Coordinate node"),
            Refusal::NoPoints => write!(f, "its Coordinate has no points (filled at run time?)"),
            Refusal::NoKeyOrValue => write!(f, "it has no key or no keyValue"),
            Refusal::UnholdableField { name } => {
                write!(f, "it has a field the coded node cannot hold: {name}")
            }
            Refusal::BadNumbers { field, message } => write!(f, "{field}: {message}"),
            Refusal::NotAMultiple { what, count, per } => {
                write!(f, "{what} holds {count} numbers, not a multiple of {per}")
            }
            Refusal::KeyCount { keys, numbers, per } => write!(
                f,
                "{keys} keys but {numbers} numbers of keyValue (expected {per} per key)"
            ),
            Refusal::KeyNotNumbers => write!(f, "key does not hold numbers"),
            Refusal::KeyNotANumber { word } => write!(f, "key '{word}' is not a number"),
            Refusal::NotSmaller { before, after } => write!(
                f,
                "coding would not make it smaller ({before} bytes would become {after})"
            ),
            Refusal::Mesh(r) => write!(f, "{}", r.message),
            Refusal::Interpolator(r) => write!(f, "{r}"),
            Refusal::FileLarger => write!(f, "coding would make the file larger after gzip (the coded PROTO declarations and their decoders cost more than the nodes save)"),
            Refusal::MissingText(what) => write!(f, "{what}"),
            Refusal::MissingArray { field, array } => {
                write!(f, "its {field} node has no {array} field")
            }
            Refusal::DigitsBeyondFloat {
                field,
                word,
                decoded,
            } => write!(
                f,
                "lossless: {field} holds {word}, which has more digits than a float holds and would decode as {decoded}"
            ),
            Refusal::NeedsVersion3 => write!(
                f,
                "its coded form exists in format version 3 only, which --format or the file's declaration (without data) rules out"
            ),
        }
    }
}

impl From<MeshRefusal> for Refusal {
    fn from(r: MeshRefusal) -> Refusal {
        Refusal::Mesh(r)
    }
}

impl From<InterpolatorRefusal> for Refusal {
    fn from(r: InterpolatorRefusal) -> Refusal {
        Refusal::Interpolator(r)
    }
}

#[cfg(test)]
mod tests {
    use super::Refusal;
    use crate::encode::{encode_tree, EncodeOptions};

    /// The reasons users read are the messages of before; each has its code.
    #[test]
    fn each_reason_reads_as_before_and_has_a_code() {
        let src = "#VRML V2.0 utf8\nDEF T TextureCoordinate { point [ 0 0 ] }\nShape { geometry IndexedFaceSet { coord Coordinate { point [ 0 0 0, 1 0 0, 0 1 0 ] } coordIndex [ 0 1 2 -1 ] texCoord USE T texCoordIndex [ 0 0 0 -1 ] } }\nShape { geometry IndexedFaceSet { coordIndex [ 0 1 2 -1 ] } }\nDEF P PositionInterpolator { key [ 0 1 ] keyValue [ 0 0 0 ] }\n";
        let tree = wrl_syntax::parse(src.as_bytes().to_vec());
        let enc = encode_tree(&tree, &EncodeOptions::default());
        let reasons: Vec<(String, &str)> = enc
            .nodes
            .iter()
            .map(|n| {
                let r = n.result.as_ref().expect_err("left alone");
                (r.to_string(), r.code())
            })
            .collect();
        assert_eq!(
            reasons,
            [
                ("its texCoord node is shared (USE)".to_string(), "shared"),
                ("it has no Coordinate node".to_string(), "no-data"),
                (
                    "2 keys but 3 numbers of keyValue (expected 3 per key)".to_string(),
                    "key-count"
                ),
            ]
        );
        assert_eq!(
            Refusal::NotSmaller {
                before: 10,
                after: 12
            }
            .to_string(),
            "coding would not make it smaller (10 bytes would become 12)"
        );
        assert_eq!(Refusal::FileLarger.code(), "not-smaller");
    }
}
