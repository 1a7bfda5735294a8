//! Format version 3 (docs/coded-format.md §14): arbitrary `data` texts and node fields through
//! `v3::unpack`, `v3::from_version_3` and the decoder after it. Every step returns `Ok` or an
//! error, never panics, never allocates more than the input justifies (run with
//! `-malloc_limit_mb`) and always ends (`-timeout`).
//!
//! The node starts as a valid one: a small random polygon mesh, sometimes with texture
//! coordinates (per vertex or per corner) and grid normals, encoded and moved to version 3.
//! The first byte then picks what happens to it:
//! * even: its `data` is replaced by a text from the bytes (mostly base64 characters, so that
//!   the range decoder runs, sometimes any character), and some fields by arbitrary values;
//! * odd: its `data` gets up to 8 edits (a character's bits flipped, a character replaced,
//!   inserted or removed, the text cut), and now and then a field is changed.
//!
//! Checks: a text that unpacks gives symbols that pack and unpack to themselves; a node that
//! decodes is a well-formed IndexedFaceSet; an untouched node gives back the version 2 node's
//! symbols and its decoded mesh.
#![no_main]

mod common;

use common::{attribute, points, Bytes, MAX};
use libfuzzer_sys::fuzz_target;
use wrl_codec::mesh::{decode_mesh, decode_mesh_with, encode_mesh, v3, CodedMesh, MeshInput, MeshOptions};

const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

/// A character of a `data` text: mostly base64, sometimes any ASCII character or a non-ASCII one.
fn character(r: &mut Bytes<'_>) -> char {
    match r.u8() {
        b @ 0..0xF8 => ALPHABET[b as usize % 64] as char,
        0xF8..0xFE => (r.u8() & 0x7F) as char,
        _ => 'é',
    }
}

/// The small mesh of the other targets, sometimes with texture coordinates and normals.
fn input(r: &mut Bytes<'_>) -> (MeshInput, MeshOptions) {
    let mut input = common::small_mesh(r);
    let mut options = common::small_options(r);
    let n = input.points.len();
    if r.bool() {
        let uv = (0..n).map(|_| [r.f32(), r.f32()]).collect();
        input.tex_coords = Some(uv);
        if r.bool() {
            input.tex_coord_index = input.coord_index.clone();
        }
    }
    if r.bool() {
        let values = (0..n).map(|_| [r.f32(), r.f32(), r.f32()]).collect();
        input.normal = Some(wrl_codec::mesh::Attribute { values, index: Vec::new(), per_vertex: true });
        options.normal_scale = [0, 1, 7, 64, 1000][r.u8() as usize % 5];
    }
    (input, options)
}

fn edit_data(r: &mut Bytes<'_>, data: &mut String) {
    let mut chars: Vec<char> = data.chars().collect();
    for _ in 0..r.u8() % 9 {
        let at = if chars.is_empty() { 0 } else { r.u16() as usize % chars.len() };
        match r.u8() % 6 {
            0 | 1 if !chars.is_empty() => {
                // One to six bits of the character's base64 value flipped: a damaged stream
                // that is still base64.
                if let Some(v) = ALPHABET.iter().position(|&c| c as char == chars[at]) {
                    chars[at] = ALPHABET[(v ^ (1 + r.u8() as usize % 63)) % 64] as char;
                }
            }
            2 if !chars.is_empty() => chars[at] = character(r),
            3 => chars.insert(at, character(r)),
            4 if !chars.is_empty() => {
                chars.remove(at);
            }
            _ => chars.truncate(at),
        }
    }
    *data = chars.into_iter().collect();
}

/// A point count for a replaced array: 1 (just the anchor, as version 3 writes it) or any.
fn point_count(r: &mut Bytes<'_>) -> usize {
    if r.bool() {
        1
    } else {
        r.len(MAX)
    }
}

fn edit_field(r: &mut Bytes<'_>, c: &mut CodedMesh) {
    let n = c.coord.len();
    match r.u8() % 10 {
        0 => c.version = if r.bool() { 3 } else { r.small_i32() },
        1 => c.coord_index.push(r.small_i32()),
        2 => c.tex_coord_index.push(r.u8() as i32 & 1),
        3 => {
            let k = point_count(r);
            c.coord = points(r, k);
        }
        4 => {
            let k = point_count(r);
            c.tex_coord = if r.bool() { None } else { Some(points(r, k)) };
        }
        5 => c.nrm = if r.bool() { 0 } else { r.small_i32() },
        6 => c.normal = attribute(r, n),
        7 => c.pred = r.small_i32(),
        8 => c.iso = r.small_i32(),
        _ => c.dup = (0..r.len(8) * 2).map(|_| r.small_i32()).collect(),
    }
}

fuzz_target!(|bytes: &[u8]| {
    let mut r = Bytes::new(bytes);
    let mode = r.u8();
    let (input, options) = input(&mut r);
    let Ok(coded) = encode_mesh(&input, &options) else { return };
    let (mut node, mut data) = v3::to_version_3(&coded);
    let untouched = if mode & 1 == 0 {
        data = (0..r.len(MAX)).map(|_| character(&mut r)).collect();
        for _ in 0..r.u8() % 4 {
            edit_field(&mut r, &mut node);
        }
        false
    } else {
        let before = data.clone();
        edit_data(&mut r, &mut data);
        let fields = r.u8() % 8 == 0;
        if fields {
            edit_field(&mut r, &mut node);
        }
        data == before && !fields
    };

    if let Ok(s) = v3::unpack(&data) {
        assert_eq!(v3::unpack(&v3::pack(&s)).as_ref(), Ok(&s), "unpacked symbols do not pack back to themselves");
    }
    let normals = untouched || r.bool();
    let mut filled = node.clone();
    let result = v3::from_version_3(&mut filled, &data, normals);
    if untouched {
        if let Err(e) = &result {
            panic!("the encoder's version 3 node does not unpack: {e}");
        }
        let mut back = filled.clone();
        back.version = coded.version;
        // Compared as text: raw coding keeps NaN coordinates, and NaN != NaN.
        assert_eq!(format!("{back:?}"), format!("{coded:?}"), "version 3 does not give back the version 2 symbols");
        let (a, b) = (decode_mesh(&filled), decode_mesh(&coded));
        assert_eq!(format!("{a:?}"), format!("{b:?}"), "version 3 decodes differently");
    }
    if result.is_ok() {
        if let Ok(d) = decode_mesh(&filled) {
            common::assert_well_formed(&d);
        }
        let _ = decode_mesh_with(&filled, false);
    }
});
