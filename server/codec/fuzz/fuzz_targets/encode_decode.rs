//! Builds a small random polygon mesh (points + coordIndex) and coding options from the bytes,
//! encodes and decodes it. The encoder may refuse only for a reason the input really has (no
//! face with 3 distinct corners, an index out of range, a non-finite coordinate); otherwise
//! the coded mesh must decode, and the decoded mesh (with `dup` applied) must have the same
//! polygons as the cleaned input in the same cyclic corner order, each input vertex at most
//! once, and every position within half a step (exact for raw and lossless coding). The same
//! node moved to format version 3 must unpack to the same symbols and decode to the same mesh.
#![no_main]

mod common;
#[path = "../../tests/support/mod.rs"]
mod support;

use common::Bytes;
use support::{canon, cleaned_faces};
use libfuzzer_sys::fuzz_target;
use wrl_codec::mesh::{decode_mesh, encode_mesh_report, v3, CodedPoints, Grid, RefusalKind};

fuzz_target!(|data: &[u8]| {
    let mut r = Bytes::new(data);
    let input = common::small_mesh(&mut r);
    let options = common::small_options(&mut r);
    let n = input.points.len();
    let expected = cleaned_faces(&input.coord_index);
    let bad_index = input.coord_index.iter().any(|&v| v < -1 || v >= n as i32);
    let (c, rep) = match encode_mesh_report(&input, &options) {
        Ok(x) => x,
        Err(e) => {
            let ok = match e.kind {
                RefusalKind::NoValidFace => expected.is_empty(),
                RefusalKind::BadIndex => bad_index,
                RefusalKind::NonFinite => input.points.iter().flatten().any(|x| !x.is_finite()),
                _ => false,
            };
            assert!(ok, "unexpected refusal: {e}");
            return;
        }
    };
    assert!(!bad_index, "coded a mesh with an index out of range");
    let d = decode_mesh(&c).unwrap_or_else(|e| panic!("the encoder's output does not decode: {e}"));

    // Version 3 carries the same symbols: its node unpacks to this one and decodes to the same
    // mesh (compared as text: raw coding keeps NaN, and NaN != NaN).
    let (mut node3, data) = v3::to_version_3(&c);
    v3::from_version_3(&mut node3, &data, true).unwrap_or_else(|e| panic!("the version 3 node does not unpack: {e}"));
    let d3 = decode_mesh(&node3).unwrap_or_else(|e| panic!("the version 3 node does not decode: {e}"));
    assert_eq!(format!("{d3:?}"), format!("{d:?}"), "version 3 decodes differently");
    node3.version = c.version;
    assert_eq!(format!("{node3:?}"), format!("{c:?}"), "version 3 does not give back the symbols");

    // Decoded vertex (after dup) -> input vertex.
    let is_copy: std::collections::HashSet<i32> = c.dup.chunks(2).map(|p| p[0]).collect();
    let kept_src: Vec<u32> =
        (0..rep.vertex_source.len()).filter(|v| !is_copy.contains(&(*v as i32))).map(|v| rep.vertex_source[v]).collect();
    assert_eq!(kept_src.len(), d.points.len());
    let mut unique = kept_src.clone();
    unique.sort_unstable();
    unique.dedup();
    assert_eq!(unique.len(), kept_src.len(), "an input vertex appears twice after dup");

    // Same polygons, same cyclic order.
    let mut want: Vec<Vec<u32>> = expected.iter().map(|f| canon(f)).collect();
    let mut got: Vec<Vec<u32>> =
        d.faces().iter().map(|f| canon(&f.iter().map(|&v| kept_src[v as usize]).collect::<Vec<_>>())).collect();
    want.sort();
    got.sort();
    assert_eq!(want, got, "decoded polygons differ from the cleaned input");

    // Points: all of them with keep_isolated, else exactly the used ones.
    let used: std::collections::HashSet<u32> = expected.iter().flatten().copied().collect();
    if options.keep_isolated {
        assert_eq!(d.points.len(), n);
    } else {
        assert_eq!(d.points.len(), used.len());
    }

    // Positions.
    // None: raw (bit for bit) or the lossless decimal grid (f32 ==, so -0 may become 0).
    let raw = matches!(c.coord, CodedPoints::Raw(_));
    let step = match &c.coord {
        CodedPoints::Grid { grid: Grid::Step(s), .. } => Some(*s as f64),
        _ => None,
    };
    for (v, p) in d.points.iter().enumerate() {
        let o = input.points[kept_src[v] as usize];
        for k in 0..3 {
            match step {
                None if raw => assert_eq!(p[k].to_bits(), o[k].to_bits(), "raw position changed: {} vs {}", p[k], o[k]),
                None => assert_eq!(p[k], o[k], "lossless position changed"),
                Some(s) => {
                    let tol = s / 2.0 * (1.0 + 1e-6) + (p[k].abs().max(o[k].abs()) as f64) * 1.2e-7 + 1e-30;
                    assert!(((p[k] as f64) - (o[k] as f64)).abs() <= tol, "position {v}.{k}: {} vs {} (step {s})", p[k], o[k]);
                }
            }
        }
    }
});
