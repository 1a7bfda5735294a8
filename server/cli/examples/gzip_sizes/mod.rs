//! gzip sizes as the corpus examples (corpus_sizes.rs, draco_compare.rs) compare them.

use std::io::Write;

/// The gzip size of `bytes` at `level` (flate2, zlib-rs).
pub fn gzip_at(bytes: &[u8], level: u32) -> usize {
    let mut enc = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::new(level));
    enc.write_all(bytes).unwrap();
    enc.finish().unwrap().len()
}

/// The gzip -9 size of `bytes`.
pub fn gzip(bytes: &[u8]) -> usize {
    gzip_at(bytes, 9)
}
