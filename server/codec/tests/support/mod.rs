//! Test oracles and inputs shared by the codec's integration tests (`mod support;`) and its fuzz
//! targets (`#[path = "../../tests/support/mod.rs"] mod support;`). It uses nothing but the
//! codec's public API and std, so that the fuzz crate can include it too.

// Each test binary uses only some of these.
#![allow(dead_code)]

use wrl_codec::mesh::MeshInput;

/// Two quads side by side with a texture seam on their shared edge (coding-spec §5.5).
pub fn two_quads_seam() -> MeshInput {
    MeshInput {
        points: vec![
            [0., 0., 0.],
            [1., 0., 0.],
            [2., 0., 0.],
            [0., 3., 0.],
            [1., 3., 0.],
            [2., 3., 0.],
        ],
        coord_index: vec![0, 1, 4, 3, -1, 1, 2, 5, 4, -1],
        tex_coords: Some(vec![
            [0., 0.],
            [1., 0.],
            [1., 1.],
            [0., 1.],
            [2., 0.],
            [3., 0.],
            [3., 1.],
            [2., 1.],
        ]),
        tex_coord_index: vec![0, 1, 2, 3, -1, 4, 5, 6, 7, -1],
        ..Default::default()
    }
}

/// The faces of an index array: its non-empty runs between `-1` terminators.
pub fn index_faces(index: &[i32]) -> Vec<&[i32]> {
    index
        .split(|&v| v == -1)
        .filter(|f| !f.is_empty())
        .collect()
}

/// The polygons the coder must keep (docs/coded-format.md §11.1): faces split at `-1`,
/// consecutive repeated corners dropped cyclically (the first of a run stays), faces with
/// fewer than 3 corners dropped.
pub fn cleaned_faces(ci: &[i32]) -> Vec<Vec<u32>> {
    let mut out = Vec::new();
    for f in ci.split(|&v| v == -1) {
        let mut k: Vec<u32> = Vec::new();
        for &v in f {
            if k.last() != Some(&(v as u32)) {
                k.push(v as u32);
            }
        }
        while k.len() >= 2 && k[0] == k[k.len() - 1] {
            k.pop();
        }
        if k.len() >= 3 {
            out.push(k);
        }
    }
    out
}

/// The smallest rotation of a face (faces compare up to a cyclic shift).
pub fn canon(f: &[u32]) -> Vec<u32> {
    (0..f.len())
        .map(|r| {
            let mut g = f.to_vec();
            g.rotate_left(r);
            g
        })
        .min()
        .unwrap_or_default()
}
