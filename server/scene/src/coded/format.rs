//! How coded fields are laid out (coding-spec §4.3): integers in decimal, one space apart.
//! Raw floats use `wrl_codec::interpolators::format_f32` (§6.7), lists
//! `coded::write::token_list`.

/// Values per line in the plain arrays the decoder writes back (spec §4.3's default, so a
/// decoded file looks like an ordinary one).
pub const INTS_PER_LINE: usize = 24;

/// Tokens per line in the coded lists the encoder writes (labels, residuals and anchors, bits,
/// `dup`, permuted indices and colors/normals, interpolator keys and values). Spec §4.3's 24 is
/// a SHOULD: long lines give gzip's LZ77 stage longer repeats (−0.011 animated, −0.017 meshes,
/// −0.012 cad at 12/10 bits against 24, docs/coded-format.md §11.11). 768 keeps almost all of
/// the one-line gain while a line stays a few KB, and is a multiple of 2, 3 and 4 so a line
/// never splits a point, a texture coordinate or a rotation.
pub const CODED_TOKENS_PER_LINE: usize = 768;
