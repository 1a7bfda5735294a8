//! wrl-codec: the coders of coding-spec.md on plain data. It knows nothing of text, VRML
//! syntax or LSP: encoders take arrays and return integer streams and a few floats; decoders
//! take them back and validate everything, returning errors, never panicking.

pub mod entropy;
pub mod interpolators;
pub mod mesh;
pub mod points;

/// The largest |n| of an integer written into a float-typed field (SFFloat, MFFloat, MFVec2f,
/// MFVec3f, MFColor, MFRotation): browsers hold those fields as f32, which holds every integer
/// up to 2^24 exactly, and a decoder sees nothing but the f32 of each number. Encoders write
/// residuals and grid values within ±2^24 (an array that would need more is stored raw);
/// decoders reject larger values as "not exactly representable as f32".
pub const F32_EXACT_INT: i64 = 1 << 24;

/// Whether `n` may be written into a float-typed field ([`F32_EXACT_INT`]).
pub fn fits_f32_exactly(n: i64) -> bool {
    n.unsigned_abs() <= F32_EXACT_INT as u64
}

/// The integer a float-typed field's number stands for, from its f32 value (what a browser
/// holds): `Err(NotInteger)` for a fraction, NaN or infinity, `Err(NotExact)` beyond ±2^24.
pub fn f32_to_exact_int(v: f32) -> Result<i64, FloatIntError> {
    if !v.is_finite() || v.fract() != 0.0 {
        Err(FloatIntError::NotInteger)
    } else if v.abs() > F32_EXACT_INT as f32 {
        Err(FloatIntError::NotExact)
    } else {
        Ok(v as i64)
    }
}

/// Why a float-field number is not a usable integer ([`f32_to_exact_int`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FloatIntError {
    NotInteger,
    NotExact,
}

impl FloatIntError {
    /// The reason, as decoders word it.
    pub fn reason(self) -> &'static str {
        match self {
            FloatIntError::NotInteger => "expected an integer",
            FloatIntError::NotExact => "not exactly representable as f32 (an integer in a float field must be within ±2^24)",
        }
    }
}
