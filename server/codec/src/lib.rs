//! wrl-codec: the coders of coding-spec.md on plain data. It knows nothing of text, VRML
//! syntax or LSP: encoders take arrays and return integer streams and a few floats; decoders
//! take them back and validate everything, returning errors, never panicking.

pub mod interpolators;
pub mod mesh;
