//! Integers as sequences of range-coded bits (docs/coded-format.md §14.3): an unsigned value
//! as an adaptive Elias-gamma code (its bit length in unary, each unary bin with its own
//! context, then the bits below the leading one: the first with a context per length, the
//! rest direct), a signed value as a zero flag, a sign and the magnitude less one.

use super::range_coder::{Bit, RangeDecoder, RangeEncoder, StreamError};

/// Largest number of bits below the leading one: values up to 2^32 − 1 (plus one) fit.
const MAX_EXTRA: usize = 32;

/// Contexts of an unsigned value (one model per kind of value and context).
#[derive(Clone, Debug)]
pub struct UnsignedModel {
    /// `more[j]`: whether the value has more than j bits below its leading one.
    more: [Bit; MAX_EXTRA],
    /// The highest bit below the leading one, per bit length.
    first: [Bit; MAX_EXTRA + 1],
}

impl Default for UnsignedModel {
    fn default() -> Self {
        UnsignedModel {
            more: [Bit::default(); MAX_EXTRA],
            first: [Bit::default(); MAX_EXTRA + 1],
        }
    }
}

impl UnsignedModel {
    #[inline(always)]
    pub fn encode(&mut self, e: &mut RangeEncoder, value: u32) {
        let v = value as u64 + 1;
        let extra = 63 - v.leading_zeros() as usize;
        for j in 0..MAX_EXTRA {
            let more = j < extra;
            e.bit(&mut self.more[j], more);
            if !more {
                break;
            }
        }
        if extra > 0 {
            e.bit(&mut self.first[extra], (v >> (extra - 1)) & 1 == 1);
            if extra > 1 {
                e.direct((v & ((1 << (extra - 1)) - 1)) as u32, extra as u32 - 1);
            }
        }
    }

    /// Decodes a value of at most `max`. Inlined into the callers' loops (see
    /// `RangeDecoder::bit`).
    #[inline(always)]
    pub fn decode(&mut self, d: &mut RangeDecoder<'_>, max: u32) -> Result<u32, StreamError> {
        let mut extra = 0;
        while extra < MAX_EXTRA && d.bit(&mut self.more[extra]) {
            extra += 1;
        }
        let mut v: u64 = 1;
        if extra > 0 {
            v = (v << 1) | d.bit(&mut self.first[extra]) as u64;
            if extra > 1 {
                v = (v << (extra - 1)) | d.direct(extra as u32 - 1) as u64;
            }
        }
        let value = v - 1;
        if value > max as u64 {
            return Err(too_large(value, max));
        }
        Ok(value as u32)
    }
}

#[cold]
fn too_large(value: u64, max: u32) -> StreamError {
    StreamError::Invalid(format!(
        "a value of {value} where at most {max} is possible"
    ))
}

/// Contexts of a signed value.
#[derive(Clone, Debug, Default)]
pub struct SignedModel {
    zero: Bit,
    negative: Bit,
    magnitude: UnsignedModel,
}

impl SignedModel {
    #[inline(always)]
    pub fn encode(&mut self, e: &mut RangeEncoder, value: i32) {
        e.bit(&mut self.zero, value != 0);
        if value != 0 {
            e.bit(&mut self.negative, value < 0);
            self.magnitude.encode(e, value.unsigned_abs() - 1);
        }
    }

    /// Decodes a value of magnitude at most `max`.
    #[inline(always)]
    pub fn decode(&mut self, d: &mut RangeDecoder<'_>, max: u32) -> Result<i32, StreamError> {
        if !d.bit(&mut self.zero) {
            return Ok(0);
        }
        let negative = d.bit(&mut self.negative);
        let m = self.magnitude.decode(d, max.saturating_sub(1))? + 1;
        let m = m as i64;
        Ok(if negative { -m } else { m } as i32)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn round_trip(values: &[i32]) -> Vec<u8> {
        let mut e = RangeEncoder::new();
        let mut m = SignedModel::default();
        let mut u = UnsignedModel::default();
        for &v in values {
            m.encode(&mut e, v);
            u.encode(&mut e, v.unsigned_abs());
        }
        let bytes = e.finish();
        let mut d = RangeDecoder::new(&bytes);
        let mut m = SignedModel::default();
        let mut u = UnsignedModel::default();
        for &v in values {
            assert_eq!(m.decode(&mut d, u32::MAX).unwrap(), v);
            assert_eq!(u.decode(&mut d, u32::MAX).unwrap(), v.unsigned_abs());
        }
        d.finish().unwrap();
        bytes
    }

    #[test]
    fn extremes_round_trip() {
        round_trip(&[0, 1, -1, 2, -2, i32::MAX, i32::MIN + 1, 1 << 24, -(1 << 24)]);
        // |i32::MIN| as an unsigned value is 2^31.
        let mut e = RangeEncoder::new();
        let mut u = UnsignedModel::default();
        u.encode(&mut e, u32::MAX);
        let bytes = e.finish();
        let mut d = RangeDecoder::new(&bytes);
        assert_eq!(
            UnsignedModel::default().decode(&mut d, u32::MAX),
            Ok(u32::MAX)
        );
    }

    #[test]
    fn a_value_beyond_the_limit_is_an_error() {
        let mut e = RangeEncoder::new();
        SignedModel::default().encode(&mut e, 1000);
        let bytes = e.finish();
        let mut d = RangeDecoder::new(&bytes);
        assert!(SignedModel::default().decode(&mut d, 999).is_err());
    }

    proptest! {
        #[test]
        fn random_signed_streams_round_trip(values in prop::collection::vec(
            prop_oneof![-3i32..=3, -5000i32..=5000, any::<i32>().prop_filter("not MIN", |v| *v != i32::MIN)],
            0..400,
        )) {
            round_trip(&values);
        }

        /// Corrupted bytes: some values or errors, never a panic or a hang (every loop is
        /// bounded by the number of values asked for).
        #[test]
        fn corrupted_streams_never_panic(
            values in prop::collection::vec(-100i32..=100, 1..200),
            flips in prop::collection::vec(any::<(usize, u8)>(), 1..4),
        ) {
            let mut bytes = round_trip(&values);
            for (at, x) in flips {
                let n = bytes.len();
                bytes[at % n] ^= x | 1;
            }
            let mut d = RangeDecoder::new(&bytes);
            let mut m = SignedModel::default();
            let mut u = UnsignedModel::default();
            for _ in &values {
                let _ = m.decode(&mut d, 100);
                let _ = u.decode(&mut d, 100);
            }
            let _ = d.finish();
        }

        /// A truncated stream is always noticed: decoding follows the encoder's steps and
        /// asks for exactly as many bytes as it wrote.
        #[test]
        fn truncated_streams_are_errors(
            values in prop::collection::vec(-100i32..=100, 1..200),
            cut in 1usize..64,
        ) {
            let mut bytes = round_trip(&values);
            bytes.truncate(bytes.len().saturating_sub(cut));
            let mut d = RangeDecoder::new(&bytes);
            let mut m = SignedModel::default();
            let mut u = UnsignedModel::default();
            for _ in &values {
                let _ = m.decode(&mut d, 100);
                let _ = u.decode(&mut d, 100);
            }
            prop_assert_eq!(d.finish(), Err(StreamError::Truncated));
        }
    }
}
