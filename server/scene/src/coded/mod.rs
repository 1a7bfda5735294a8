//! Writing and recognising coded nodes in the text: their PROTO declarations and how their
//! fields are formatted.

pub mod format;
pub mod kind;
pub mod protos;
pub mod read;
pub mod write;
