//! gzip sizes as the corpus examples (corpus_sizes.rs, draco_compare.rs, where_bytes_go.rs)
//! compare them, and the corpus files they read.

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

/// The readable files of the corpus `categories` (its top-level folders), in the corpus's
/// order: (category, name below the corpus, text, gunzipped where it was gzipped).
pub fn category_files<'a>(
    corpus: &std::path::Path,
    categories: &'a [&str],
) -> impl Iterator<Item = (String, String, Vec<u8>)> + 'a {
    wrl_corpus::scene_paths(corpus)
        .into_iter()
        .filter_map(move |(name, path)| {
            let category = name.split('/').next()?.to_string();
            if !categories.contains(&category.as_str()) {
                return None;
            }
            let text = wrl_corpus::read_maybe_gzip(&path).ok()?;
            Some((category, name, text))
        })
}
