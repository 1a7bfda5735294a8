//! Entropy coding for format version 3 (docs/coded-format.md §14): an adaptive binary range
//! coder, the binarizations of integers on top of it, and the base64 text its bytes are
//! written as.

pub mod base64;
pub mod counts;
pub mod integers;
pub mod range_coder;
pub mod vectors;

pub use range_coder::{Bit, RangeDecoder, RangeEncoder, StreamError};
