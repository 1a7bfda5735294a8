//! Signed vectors of D integers with the neighbour-magnitude contexts of docs/coded-format.md
//! §14.4: coordinate c of a vector has its own signed models, chosen by the bit length of
//! |coordinate c of the previous vector| + |the number coded just before|. The mesh residuals
//! and normals (`mesh::v3`) and the interpolator residuals (`interpolators::packed`) use them.

use super::integers::SignedModel;
use super::{RangeDecoder, RangeEncoder, StreamError};

/// Magnitude contexts of a number: the bit length of the neighbours' magnitudes, capped.
pub const MAGNITUDE_CONTEXTS: usize = 13;
/// Magnitudes are capped here before they are summed (every coded number is within it).
const MAGNITUDE_CAP: u32 = 1 << 24;

/// The models of one section of D-number vectors, fresh at its start.
pub struct VectorModels<const D: usize> {
    models: Vec<[SignedModel; MAGNITUDE_CONTEXTS]>,
    previous: [u32; D],
}

impl<const D: usize> Default for VectorModels<D> {
    fn default() -> Self {
        Self::new()
    }
}

impl<const D: usize> VectorModels<D> {
    pub fn new() -> Self {
        VectorModels {
            models: (0..D).map(|_| Default::default()).collect(),
            previous: [0; D],
        }
    }
    /// The context of coordinate c: the bit length of |same coordinate of the previous
    /// vector| + |the coordinate coded just before|, capped.
    fn context(&self, c: usize, current: &[u32; D]) -> usize {
        let before = if c > 0 {
            current[c - 1]
        } else {
            self.previous[D - 1]
        };
        let s = self.previous[c] + before;
        ((32 - s.leading_zeros()) as usize).min(MAGNITUDE_CONTEXTS - 1)
    }
    #[inline(always)]
    pub fn encode(&mut self, e: &mut RangeEncoder, v: [i32; D]) {
        let mut current = [0u32; D];
        for c in 0..D {
            let k = self.context(c, &current);
            self.models[c][k].encode(e, v[c]);
            current[c] = v[c].unsigned_abs().min(MAGNITUDE_CAP);
        }
        self.previous = current;
    }
    /// Decodes a vector whose numbers have magnitudes of at most `max`.
    #[inline(always)]
    pub fn decode(&mut self, d: &mut RangeDecoder<'_>, max: u32) -> Result<[i32; D], StreamError> {
        let mut current = [0u32; D];
        let mut v = [0i32; D];
        for c in 0..D {
            let k = self.context(c, &current);
            v[c] = self.models[c][k].decode(d, max)?;
            current[c] = v[c].unsigned_abs().min(MAGNITUDE_CAP);
        }
        self.previous = current;
        Ok(v)
    }
}
