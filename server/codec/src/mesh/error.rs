//! Error types of the mesh coder: `DecodeError` (a coded mesh is invalid) and `Refusal`
//! (the encoder cannot code a mesh and leaves it as it is, spec §8.6).

use std::fmt;

/// What is wrong with a coded mesh, and where. `field` names the coded node's field
/// (`coordIndex`, `coord.point`, `texCoordIndex`, ...); `index` is the position of the offending
/// entry in that field when one can be named (a token index for integer fields, a point index
/// for point arrays).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DecodeError {
    pub field: &'static str,
    pub index: Option<usize>,
    pub message: String,
}

impl DecodeError {
    pub fn new(field: &'static str, index: Option<usize>, message: impl Into<String>) -> Self {
        DecodeError {
            field,
            index,
            message: message.into(),
        }
    }
    pub fn at(field: &'static str, index: usize, message: impl Into<String>) -> Self {
        DecodeError::new(field, Some(index), message)
    }
    pub fn whole(field: &'static str, message: impl Into<String>) -> Self {
        DecodeError::new(field, None, message)
    }
}

impl fmt::Display for DecodeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.index {
            Some(i) => write!(f, "{}[{}]: {}", self.field, i, self.message),
            None => write!(f, "{}: {}", self.field, self.message),
        }
    }
}

impl std::error::Error for DecodeError {}

/// Why the encoder refuses a mesh (spec §8.6). The caller leaves the node uncoded.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum RefusalKind {
    /// No face with at least 3 distinct consecutive corners.
    NoValidFace,
    /// An index array refers to an entry that does not exist, or holds a negative value
    /// other than the `-1` face terminator.
    BadIndex,
    /// A per-corner index array (`texCoordIndex`, per-vertex `colorIndex`/`normalIndex`) does
    /// not have the face structure of `coordIndex`.
    IndexStructure,
    /// A value array is too short for the faces or vertices it must cover.
    TooFewValues,
    /// A coordinate is NaN or infinite, so it cannot be quantized.
    NonFinite,
    /// The mesh is too large for 32-bit vertex and corner ids.
    TooLarge,
    /// An internal consistency check failed (a bug; the mesh is left uncoded).
    Internal,
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Refusal {
    pub kind: RefusalKind,
    pub message: String,
}

impl Refusal {
    pub fn new(kind: RefusalKind, message: impl Into<String>) -> Self {
        Refusal {
            kind,
            message: message.into(),
        }
    }
}

impl fmt::Display for Refusal {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for Refusal {}
