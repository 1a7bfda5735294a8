//! Bytes to text, first step: real scenes are often gzip under any name (`.wrl`, `.wrz`,
//! `.wrl.gz`), so gzip is told by its magic bytes, never by the file name.

use std::io::Read;

/// The first two bytes of every gzip member.
pub const MAGIC: [u8; 2] = [0x1f, 0x8b];

pub fn is_gzip(bytes: &[u8]) -> bool {
    bytes.starts_with(&MAGIC)
}

/// The bytes themselves, or their decompression when they are gzip (every member of a
/// multi-member file).
pub fn decompress_if_gzip(raw: Vec<u8>) -> std::io::Result<Vec<u8>> {
    if !is_gzip(&raw) {
        return Ok(raw);
    }
    let mut out = Vec::new();
    flate2::read::MultiGzDecoder::new(&raw[..]).read_to_end(&mut out)?;
    Ok(out)
}

/// The size of `bytes` gzipped at `level` (0–9).
pub fn gzip_size(bytes: &[u8], level: u32) -> usize {
    use std::io::Write;
    let mut z = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::new(level));
    z.write_all(bytes).expect("writing to memory");
    z.finish().expect("writing to memory").len()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Write;

    #[test]
    fn gzip_is_told_by_its_magic_and_other_bytes_pass() {
        let plain = b"#VRML V2.0 utf8\nShape { }\n".to_vec();
        let mut z = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::default());
        z.write_all(&plain).unwrap();
        let packed = z.finish().unwrap();
        assert!(is_gzip(&packed) && !is_gzip(&plain));
        assert_eq!(decompress_if_gzip(packed).unwrap(), plain);
        assert_eq!(decompress_if_gzip(plain.clone()).unwrap(), plain);
        assert!(decompress_if_gzip(vec![0x1f, 0x8b, 1, 2, 3]).is_err());
    }
}
