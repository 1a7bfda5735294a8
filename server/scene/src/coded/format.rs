//! How coded fields are laid out (coding-spec §4.3): integers in decimal, one space apart, a
//! line break every 24. Raw floats use `wrl_codec::interpolators::format_f32` (§6.7), lists
//! `coded::write::token_list`.

/// Integers per line in written arrays.
pub const INTS_PER_LINE: usize = 24;
