//! Reading a .vsix, which is a zip file: its entries, their bytes and their Unix modes (the
//! executable bit of the bundled server is what matters here). Stored and deflated entries
//! only, no zip64: what vsce writes.

use std::io::Read;

pub struct Entry {
    pub name: String,
    /// The Unix mode bits, when the archive was written on a Unix-like system.
    pub unix_mode: Option<u32>,
    pub data: Vec<u8>,
}

const END_OF_DIRECTORY: u32 = 0x0605_4b50;
const DIRECTORY_ENTRY: u32 = 0x0201_4b50;
const LOCAL_HEADER: u32 = 0x0403_4b50;
/// The "version made by" host of Unix, whose external attributes hold the mode.
const HOST_UNIX: u8 = 3;

fn u16_at(b: &[u8], at: usize) -> usize {
    u16::from_le_bytes([b[at], b[at + 1]]) as usize
}

fn u32_at(b: &[u8], at: usize) -> u32 {
    u32::from_le_bytes([b[at], b[at + 1], b[at + 2], b[at + 3]])
}

/// Every entry of the archive, in the order of its central directory.
pub fn entries(zip: &[u8]) -> Result<Vec<Entry>, String> {
    // The end record is the last 22 bytes, or earlier when the archive has a comment.
    let end = (0..zip.len().saturating_sub(21))
        .rev()
        .find(|&i| u32_at(zip, i) == END_OF_DIRECTORY)
        .ok_or("no end of central directory record")?;
    let count = u16_at(zip, end + 10);
    let mut at = u32_at(zip, end + 16) as usize;
    let mut out = Vec::with_capacity(count);
    for _ in 0..count {
        if at + 46 > zip.len() || u32_at(zip, at) != DIRECTORY_ENTRY {
            return Err(format!("no central directory entry at {at}"));
        }
        let host = zip[at + 5];
        let method = u16_at(zip, at + 10);
        let (packed, size) = (u32_at(zip, at + 20) as usize, u32_at(zip, at + 24) as usize);
        let (name_len, extra_len, comment_len) = (
            u16_at(zip, at + 28),
            u16_at(zip, at + 30),
            u16_at(zip, at + 32),
        );
        let external = u32_at(zip, at + 38);
        let local = u32_at(zip, at + 42) as usize;
        let name = String::from_utf8_lossy(&zip[at + 46..at + 46 + name_len]).into_owned();
        at += 46 + name_len + extra_len + comment_len;

        if u32_at(zip, local) != LOCAL_HEADER {
            return Err(format!("{name}: no local header at {local}"));
        }
        let start = local + 30 + u16_at(zip, local + 26) + u16_at(zip, local + 28);
        let raw = zip
            .get(start..start + packed)
            .ok_or_else(|| format!("{name}: its data runs past the end"))?;
        let data = match method {
            0 => raw.to_vec(),
            8 => {
                let mut d = Vec::with_capacity(size);
                flate2::read::DeflateDecoder::new(raw)
                    .read_to_end(&mut d)
                    .map_err(|e| format!("{name}: {e}"))?;
                d
            }
            m => return Err(format!("{name}: compression method {m}")),
        };
        if data.len() != size {
            return Err(format!(
                "{name}: {} bytes, the directory says {size}",
                data.len()
            ));
        }
        out.push(Entry {
            name,
            unix_mode: (host == HOST_UNIX).then_some(external >> 16),
            data,
        });
    }
    Ok(out)
}
