//! The section counts of a version 3 stream and their limit (docs/coded-format.md §14.5):
//! every count has its own unsigned model, and no count, nor the elements counted so far, may
//! exceed [`ELEMENTS_PER_BYTE`] per byte of the stream, so no allocation outgrows the input.
//! Meshes (`mesh::v3`) and interpolators (`interpolators::packed`) read their counts here.

use super::integers::UnsignedModel;
use super::{RangeDecoder, StreamError};

/// A decoded count may not exceed this many per byte of the stream: every counted element
/// takes at least one adaptive decision, which costs at least −log2(4070/4096) ≈ 0.0092 bits,
/// so a valid stream never gets near it (§14.5).
pub const ELEMENTS_PER_BYTE: usize = 1024;

/// The counts of `N` sections, read in order.
pub struct SectionCounts<const N: usize> {
    models: [UnsignedModel; N],
    limit: u32,
    total: usize,
}

impl<const N: usize> SectionCounts<N> {
    /// For a stream of `bytes` bytes.
    pub fn new(bytes: usize) -> Self {
        SectionCounts {
            models: std::array::from_fn(|_| UnsignedModel::default()),
            limit: (bytes * ELEMENTS_PER_BYTE).min(u32::MAX as usize) as u32,
            total: 0,
        }
    }

    /// The count of section `i`, whose elements are `per` numbers each.
    pub fn next(
        &mut self,
        d: &mut RangeDecoder<'_>,
        i: usize,
        per: usize,
    ) -> Result<usize, StreamError> {
        let n = self.models[i].decode(d, self.limit)? as usize;
        self.total += n * per;
        if self.total > self.limit as usize {
            return Err(StreamError::Invalid(
                "its counts exceed what a stream of its length can hold".into(),
            ));
        }
        Ok(n)
    }
}
