//! The adaptive binary range coder of format version 3 (docs/coded-format.md §14.2).
//!
//! Every decision is a bit coded with an adaptive probability (a [`Bit`] context) or with
//! probability one half (a direct bit). Why binary contexts and not multi-symbol frequency
//! tables: the mesh coders with the best published rates (the CABAC of MPEG's TFAN/SC3DMC,
//! Draco's and Edgebreaker's context-modelled variants, the degree coders) binarize their
//! symbols and give each bin its own context; a binary model adapts within a few dozen symbols
//! (CAD files hold thousands of tiny meshes), needs no division, and the arithmetic is exact in
//! 32 bits and in JavaScript doubles, which the browser decoder needs.

use std::hint::select_unpredictable;

/// Bits of a probability: a context's `p` is the chance of a 0 in units of 2^-12.
pub const PROB_BITS: u32 = 12;
const PROB_ONE: u32 = 1 << PROB_BITS;
/// Slowest adaptation: a settled context moves `p` 1/32 of the way towards each bit (§14.2).
const ADAPT_SHIFT: u32 = 5;
/// The range is renormalized (one byte shifted out) whenever it falls below 2^24.
const TOP: u32 = 1 << 24;

/// An adaptive binary context: the probability, in 2^-12 units, that the next bit is 0, and
/// how many bits it has seen (up to [`SETTLED`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Bit {
    p: u16,
    seen: u8,
}

/// After this many bits a context adapts at its slowest rate, 1/2^ADAPT_SHIFT.
const SETTLED: u8 = 30;
/// The shift after `n` bits: floor(log2(n + 2)), at most ADAPT_SHIFT. A fresh context moves
/// half way to its first bit, then ever less, about as a count of the bits seen would.
const SHIFTS: [u8; SETTLED as usize + 1] = {
    let mut t = [0u8; SETTLED as usize + 1];
    let mut n = 0;
    while n <= SETTLED as usize {
        let s = (usize::BITS - 1 - (n + 2).leading_zeros()) as u8;
        t[n] = if s > ADAPT_SHIFT as u8 {
            ADAPT_SHIFT as u8
        } else {
            s
        };
        n += 1;
    }
    t
};

impl Default for Bit {
    fn default() -> Self {
        Bit {
            p: (PROB_ONE / 2) as u16,
            seen: 0,
        }
    }
}

impl Bit {
    #[inline(always)]
    fn update(&mut self, bit: bool) {
        let p = self.p as u32;
        let shift = SHIFTS[self.seen as usize] as u32;
        self.seen += (self.seen < SETTLED) as u8;
        self.p = select_unpredictable(bit, p - (p >> shift), p + ((PROB_ONE - p) >> shift)) as u16;
    }

    #[inline(always)]
    fn p(&self) -> u32 {
        self.p as u32
    }
}

/// Why a range-coded stream cannot be read.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum StreamError {
    /// The decoder needed a byte after the last one.
    Truncated,
    /// The stream holds bytes after the last one the decoder needs.
    TrailingBytes(usize),
    /// A count or value that the stream cannot hold (its text says which).
    Invalid(String),
}

impl std::fmt::Display for StreamError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            StreamError::Truncated => write!(f, "the stream ends too early (truncated?)"),
            StreamError::TrailingBytes(n) => {
                write!(f, "{n} bytes are left over after the end of the stream")
            }
            StreamError::Invalid(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for StreamError {}

pub struct RangeEncoder {
    /// 33 bits: the carry lives in bit 32.
    low: u64,
    range: u32,
    /// The byte held back in case a carry reaches it, and how many bytes (it and a run of
    /// 0xFF after it) are pending.
    cache: u8,
    pending: u64,
    out: Vec<u8>,
}

impl Default for RangeEncoder {
    fn default() -> Self {
        Self::new()
    }
}

impl RangeEncoder {
    pub fn new() -> Self {
        RangeEncoder {
            low: 0,
            range: u32::MAX,
            cache: 0,
            pending: 1,
            out: Vec::new(),
        }
    }

    fn shift_low(&mut self) {
        if self.low < 0xFF00_0000 || self.low > u32::MAX as u64 {
            let carry = (self.low >> 32) as u8;
            let mut byte = self.cache;
            loop {
                self.out.push(byte.wrapping_add(carry));
                byte = 0xFF;
                self.pending -= 1;
                if self.pending == 0 {
                    break;
                }
            }
            self.cache = (self.low >> 24) as u8;
        }
        self.pending += 1;
        self.low = (self.low & 0x00FF_FFFF) << 8;
    }

    #[inline(always)]
    fn normalize(&mut self) {
        while self.range < TOP {
            self.range <<= 8;
            self.shift_low();
        }
    }

    /// Codes `bit` with the context `ctx` and adapts it. Inlined and without branches on the
    /// bit, as the decoder's.
    #[inline(always)]
    pub fn bit(&mut self, ctx: &mut Bit, bit: bool) {
        let bound = (self.range >> PROB_BITS) * ctx.p();
        self.low += select_unpredictable(bit, bound as u64, 0);
        self.range = select_unpredictable(bit, self.range - bound, bound);
        ctx.update(bit);
        self.normalize();
    }

    /// Codes the low `count` bits of `value`, most significant first, each with probability
    /// one half.
    #[inline(always)]
    pub fn direct(&mut self, value: u32, count: u32) {
        for i in (0..count).rev() {
            self.range >>= 1;
            self.low += ((value >> i) & 1) as u64 * self.range as u64;
            self.normalize();
        }
    }

    /// The coded bytes. The first byte the carry scheme produces is always 0 and is left out.
    pub fn finish(mut self) -> Vec<u8> {
        for _ in 0..5 {
            self.shift_low();
        }
        debug_assert_eq!(self.out.first(), Some(&0));
        self.out.remove(0);
        self.out
    }
}

pub struct RangeDecoder<'a> {
    input: &'a [u8],
    pos: usize,
    code: u32,
    range: u32,
    /// Set when a byte past the end was asked for; the decoder then reads zeros, so that the
    /// caller's bounded loops finish, and [`RangeDecoder::finish`] reports it.
    truncated: bool,
}

impl<'a> RangeDecoder<'a> {
    pub fn new(input: &'a [u8]) -> Self {
        let mut d = RangeDecoder {
            input,
            pos: 0,
            code: 0,
            range: u32::MAX,
            truncated: false,
        };
        for _ in 0..4 {
            d.code = (d.code << 8) | d.next_byte() as u32;
        }
        d
    }

    #[inline(always)]
    fn next_byte(&mut self) -> u8 {
        match self.input.get(self.pos) {
            Some(&b) => {
                self.pos += 1;
                b
            }
            None => {
                self.truncated = true;
                0
            }
        }
    }

    #[inline(always)]
    fn normalize(&mut self) {
        while self.range < TOP {
            self.range <<= 8;
            self.code = (self.code << 8) | self.next_byte() as u32;
        }
    }

    // The decoder's steps are written without branches on the decoded bit (selects instead),
    // and inlined into the callers' loops so that `code` and `range` stay in registers: a
    // mispredicted branch per unlikely bit was most of the decoding time.
    #[inline(always)]
    pub fn bit(&mut self, ctx: &mut Bit) -> bool {
        let bound = (self.range >> PROB_BITS) * ctx.p();
        let bit = self.code >= bound;
        self.code -= select_unpredictable(bit, bound, 0);
        self.range = select_unpredictable(bit, self.range - bound, bound);
        ctx.update(bit);
        self.normalize();
        bit
    }

    #[inline(always)]
    pub fn direct(&mut self, count: u32) -> u32 {
        let mut v = 0;
        for _ in 0..count {
            self.range >>= 1;
            let bit = self.code >= self.range;
            self.code -= select_unpredictable(bit, self.range, 0);
            v = (v << 1) | bit as u32;
            self.normalize();
        }
        v
    }

    /// Whether a byte past the end has been asked for.
    pub fn truncated(&self) -> bool {
        self.truncated
    }

    /// The number of input bytes.
    pub fn input_len(&self) -> usize {
        self.input.len()
    }

    /// Checks that the stream was read exactly to its end.
    pub fn finish(self) -> Result<(), StreamError> {
        if self.truncated {
            Err(StreamError::Truncated)
        } else if self.pos < self.input.len() {
            Err(StreamError::TrailingBytes(self.input.len() - self.pos))
        } else {
            Ok(())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_skewed_bit_stream_costs_less_than_a_bit_per_bit_and_decodes() {
        let bits: Vec<bool> = (0..10_000).map(|i| i % 17 == 0).collect();
        let mut e = RangeEncoder::new();
        let mut ctx = Bit::default();
        for &b in &bits {
            e.bit(&mut ctx, b);
        }
        let bytes = e.finish();
        // Entropy of p = 1/17 is 0.32 bits; adaptation costs a little more.
        assert!(bytes.len() < 10_000 * 40 / 100 / 8, "{} bytes", bytes.len());
        let mut d = RangeDecoder::new(&bytes);
        let mut ctx = Bit::default();
        let back: Vec<bool> = (0..bits.len()).map(|_| d.bit(&mut ctx)).collect();
        assert_eq!(back, bits);
        d.finish().unwrap();
    }

    #[test]
    fn carries_through_runs_of_ff_reach_the_held_byte() {
        // Long runs of the likely symbol then an unlikely one force low upwards across byte
        // boundaries: the classic carry case.
        let mut e = RangeEncoder::new();
        let mut ctx = Bit::default();
        let pattern: Vec<bool> = (0..50_000).map(|i| i % 997 == 996).collect();
        for &b in &pattern {
            e.bit(&mut ctx, !b);
            e.direct(i32::from(b) as u32 * 0x2AA, 10);
        }
        let bytes = e.finish();
        let mut d = RangeDecoder::new(&bytes);
        let mut ctx = Bit::default();
        for &b in &pattern {
            assert_eq!(d.bit(&mut ctx), !b);
            assert_eq!(d.direct(10), i32::from(b) as u32 * 0x2AA);
        }
        d.finish().unwrap();
    }

    /// §14.2 and §14.5: the shifts run 1 1 2 2 2 2 3 … then 5, and no context's p leaves
    /// 26 … 4070, whatever bits it sees (the limits of §14.5 rest on it).
    #[test]
    fn a_context_learns_fast_then_settles_within_its_bounds() {
        assert_eq!(&SHIFTS[..8], &[1, 1, 2, 2, 2, 2, 3, 3]);
        assert_eq!(
            (SHIFTS[13], SHIFTS[14], SHIFTS[29], SHIFTS[30]),
            (3, 4, 4, 5)
        );
        let mut after_one = Bit::default();
        after_one.update(false);
        assert_eq!(after_one.p(), 3072);
        for bits in [[false; 200], [true; 200]] {
            let mut ctx = Bit::default();
            for b in bits {
                ctx.update(b);
                assert!((26..=4070).contains(&ctx.p()), "{}", ctx.p());
            }
        }
        let (mut ups, mut downs) = (Bit::default(), Bit::default());
        for _ in 0..200 {
            ups.update(false);
            downs.update(true);
        }
        assert_eq!((ups.p(), downs.p()), (4070, 26));
    }

    #[test]
    fn an_empty_stream_is_four_bytes() {
        assert_eq!(RangeEncoder::new().finish(), vec![0, 0, 0, 0]);
        RangeDecoder::new(&[0, 0, 0, 0]).finish().unwrap();
        assert_eq!(
            RangeDecoder::new(&[0, 0, 0]).finish(),
            Err(StreamError::Truncated)
        );
    }
}
