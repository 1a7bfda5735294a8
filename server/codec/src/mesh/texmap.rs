//! Texture-coordinate mapping with vertex bits and corner bits (spec §5.2, §5.3).
//!
//! For each connected vertex in new order: a vertex bit (0 smooth, 1 not); for a non-smooth
//! vertex one corner bit per ring corner (1 crease, 0 same index as the ring's previous
//! corner). The decoder hands out texture indices in bit order, and the encoder writes the
//! texture array in exactly that order.

use super::error::DecodeError;
use super::rings::Rings;

const FIELD: &str = "texCoordIndex";

/// Encodes the bits. `corner_tex[c]` is the texture index (any numbering) of decoded corner c.
/// Returns the bit stream and, for each new texture index, the `corner_tex` value it stands for.
pub fn encode_bits(rings: &Rings, corner_tex: &[u32]) -> (Vec<i32>, Vec<u32>) {
    let nv = rings.boundary.len();
    let mut bits = Vec::with_capacity(nv + nv / 4);
    let mut order = Vec::with_capacity(nv);
    let mut cb: Vec<bool> = Vec::new();
    for v in 0..nv as u32 {
        let ring = rings.ring(v);
        let t0 = corner_tex[ring[0] as usize];
        if ring.iter().all(|&c| corner_tex[c as usize] == t0) {
            bits.push(0);
            order.push(t0);
            continue;
        }
        bits.push(1);
        let m = ring.len();
        cb.clear();
        for j in 0..m {
            let crease = if j == 0 && rings.boundary[v as usize] {
                true
            } else {
                let prev = ring[(j + m - 1) % m];
                corner_tex[ring[j] as usize] != corner_tex[prev as usize]
            };
            cb.push(crease);
            bits.push(crease as i32);
        }
        let first = cb.iter().position(|&b| b).unwrap_or(0);
        for j in 0..m {
            let k = (first + j) % m;
            if cb[k] {
                order.push(corner_tex[ring[k] as usize]);
            }
        }
    }
    (bits, order)
}

/// Decodes the bits into a texture index per decoded corner. Returns (corner_t, T).
pub fn decode_bits(
    rings: &Rings,
    bits: &[i32],
    num_corners: usize,
) -> Result<(Vec<u32>, u32), DecodeError> {
    let nv = rings.boundary.len();
    let mut corner_t = vec![u32::MAX; num_corners];
    let mut t: u32 = 0;
    let mut pos = 0usize;
    let read = |pos: &mut usize| -> Result<bool, DecodeError> {
        let at = *pos;
        let b = *bits.get(at).ok_or_else(|| {
            DecodeError::whole(
                FIELD,
                format!("the bit stream ends early ({} bits)", bits.len()),
            )
        })?;
        *pos += 1;
        match b {
            0 => Ok(false),
            1 => Ok(true),
            _ => Err(DecodeError::at(
                FIELD,
                at,
                format!("{b} is not a bit (0 or 1)"),
            )),
        }
    };
    let mut cb: Vec<bool> = Vec::new();
    for v in 0..nv as u32 {
        let ring = rings.ring(v);
        let vbit_at = pos;
        if !read(&mut pos)? {
            for &c in ring {
                corner_t[c as usize] = t;
            }
            t += 1;
            continue;
        }
        cb.clear();
        for _ in 0..ring.len() {
            cb.push(read(&mut pos)?);
        }
        let first = cb.iter().position(|&b| b).ok_or_else(|| {
            DecodeError::at(
                FIELD,
                vbit_at,
                format!("vertex {v} is marked non-smooth but all its corner bits are 0"),
            )
        })?;
        let m = ring.len();
        for j in 0..m {
            let k = (first + j) % m;
            if cb[k] {
                corner_t[ring[k] as usize] = t;
                t += 1;
            } else {
                let prev = ring[(k + m - 1) % m];
                corner_t[ring[k] as usize] = corner_t[prev as usize];
            }
        }
    }
    if pos != bits.len() {
        return Err(DecodeError::at(
            FIELD,
            pos,
            format!("{} bits left over after the last vertex", bits.len() - pos),
        ));
    }
    Ok((corner_t, t))
}
