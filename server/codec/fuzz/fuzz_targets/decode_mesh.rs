//! Builds a `CodedMesh` from arbitrary bytes and decodes it: `decode_mesh` must return `Ok`
//! or an error, never panic, and never allocate more than the input justifies (run with
//! `-malloc_limit_mb`).
//!
//! The first byte picks how the mesh is made:
//! * even: every field straight from the bytes (small integers most of the time, so label
//!   streams, bits and ids are often valid; the point count can be made to match the
//!   connectivity so that the later stages are reached);
//! * odd: a valid coded mesh (a small random polygon mesh, encoded), then up to 8 byte-driven
//!   mutations of its fields.
#![no_main]

mod common;

use common::{attribute, grid, points, Bytes, MAX};
use libfuzzer_sys::fuzz_target;
use wrl_codec::mesh::{decode_connectivity, decode_mesh, decode_mesh_with, encode_mesh, CodedMesh, CodedPoints};

/// A point count: the one the connectivity asks for (when it decodes), or any small count.
fn count(r: &mut Bytes<'_>, wanted: Option<usize>) -> usize {
    match (r.u8() % 4, wanted) {
        (0..=2, Some(w)) if w <= MAX => w,
        (3, Some(w)) if w <= MAX => (w + r.u8() as usize % 3).saturating_sub(1),
        _ => r.len(MAX),
    }
}

fn from_bytes(r: &mut Bytes<'_>) -> CodedMesh {
    let version = match r.u8() {
        0..0x80 => 1,
        0x80..0xF8 => 2,
        _ => r.small_i32(),
    };
    let nci = r.len(MAX);
    let coord_index: Vec<i32> = (0..nci).map(|_| r.small_i32()).collect();
    let b = r.u8();
    let iso = if b < 0xF8 { (b % 4) as i32 } else { r.small_i32() };
    let pred = if r.u8() < 0xF8 { r.u8() as i32 & 1 } else { r.small_i32() };
    let vc = decode_connectivity(&coord_index).ok().map(|c| c.vertex_count as usize);
    let n_wanted = vc.map(|v| v + iso.max(0) as usize);
    let n = count(r, n_wanted);
    let coord = points::<3>(r, n);
    let tex_coord = if r.bool() {
        let nt = count(r, n_wanted);
        Some(points::<2>(r, nt))
    } else {
        None
    };
    let tex_coord_index = if r.bool() {
        let nb = r.len(MAX);
        (0..nb).map(|_| if r.u8() < 0xF0 { r.u8() as i32 & 1 } else { r.small_i32() }).collect()
    } else {
        Vec::new()
    };
    let nd = r.len(64) & !1;
    let dup = (0..nd).map(|_| if r.u8() < 0xF0 { (r.u8() as usize % (n + 1)) as i32 } else { r.small_i32() }).collect();
    let color = attribute(r, n);
    let normal = attribute(r, n);
    let nrm = match r.u8() {
        0..0x80 => 0,
        0x80..0xF8 => r.u8() as i32,
        _ => r.small_i32(),
    };
    // A vertex order: mostly none, else gaps around the identity (small values stay valid).
    let order = if r.bool() { (0..r.len(MAX)).map(|_| if r.u8() < 0xF0 { (r.u8() % 3) as i32 - 1 } else { r.small_i32() }).collect() } else { Vec::new() };
    CodedMesh { version, coord_index, coord, pred, tex_coord, tex_coord_index, iso, dup, color, normal, nrm, order, shared_coord: None }
}

fn mutate_vec(r: &mut Bytes<'_>, v: &mut Vec<i32>) {
    let at = if v.is_empty() { 0 } else { r.u16() as usize % v.len() };
    match r.u8() % 4 {
        0 if !v.is_empty() => v[at] = r.small_i32(),
        1 => v.insert(at, r.small_i32()),
        2 if !v.is_empty() => {
            v.remove(at);
        }
        _ => v.truncate(at),
    }
}

fn mutate_points<const D: usize>(r: &mut Bytes<'_>, p: &mut CodedPoints<D>) {
    match p {
        CodedPoints::Raw(v) => match r.u8() % 3 {
            0 => {
                v.pop();
            }
            1 => v.push(std::array::from_fn(|_| r.f32())),
            _ => {
                if !v.is_empty() {
                    let at = r.u16() as usize % v.len();
                    v[at][r.u8() as usize % D] = r.f32();
                }
            }
        },
        CodedPoints::Grid { grid: g, residuals, anchor } => match r.u8() % 5 {
            0 => *g = grid(r),
            1 => anchor[r.u8() as usize % D] = r.f32(),
            2 => {
                residuals.pop();
            }
            3 => residuals.push(std::array::from_fn(|_| r.small_i32())),
            _ => {
                if !residuals.is_empty() {
                    let at = r.u16() as usize % residuals.len();
                    residuals[at][r.u8() as usize % D] = r.small_i32();
                }
            }
        },
    }
}

fn mutated(r: &mut Bytes<'_>) -> Option<CodedMesh> {
    let input = common::small_mesh(r);
    let options = common::small_options(r);
    let mut c = encode_mesh(&input, &options).ok()?;
    for _ in 0..r.u8() % 9 {
        match r.u8() % 10 {
            0 => mutate_vec(r, &mut c.coord_index),
            1 => mutate_points(r, &mut c.coord),
            2 => c.pred = if r.bool() { 1 - c.pred } else { r.small_i32() },
            3 => c.iso = r.small_i32(),
            4 => mutate_vec(r, &mut c.dup),
            5 => mutate_vec(r, &mut c.tex_coord_index),
            6 => {
                if let Some(t) = &mut c.tex_coord {
                    mutate_points(r, t)
                }
            }
            7 => c.version = r.small_i32(),
            8 => c.color = attribute(r, c.coord.len()),
            _ => c.normal = attribute(r, c.coord.len()),
        }
    }
    Some(c)
}

fuzz_target!(|data: &[u8]| {
    let mut r = Bytes::new(data);
    let c = if r.u8() & 1 == 0 { from_bytes(&mut r) } else {
        match mutated(&mut r) {
            Some(c) => c,
            None => return,
        }
    };
    if let Ok(d) = decode_mesh(&c) {
        common::assert_well_formed(&d);
    }
    let _ = decode_mesh_with(&c, false);
});
