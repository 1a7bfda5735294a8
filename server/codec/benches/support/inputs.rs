//! Inputs shared by the mesh benchmark and the `mesh_sizes` example: the generated 1M-triangle
//! sphere and `meshes/WAIST.wrl` read with a tiny ad-hoc reader (the codec does not depend on
//! the scene layer, not even in tests).

use wrl_codec::mesh::MeshInput;

/// The generated sphere: 501 rings by 1000 segments, all triangles: 2·1000·500 = 1,000,000
/// triangles on 502,502 points (the seam and the poles repeat their points, as the scene
/// generator writes them). Radius and bumps as the Ball of `ifs_scene`; coordinates rounded to
/// the 4 decimals the scene writer prints.
pub fn sphere_1m() -> MeshInput {
    let mut rng = wrl_scenegen::Rng::new(1);
    let m = wrl_scenegen::bumpy_sphere(&mut rng, 501, 1000, 4.0, 0.3, 1.0);
    let points = m
        .points
        .iter()
        .map(|p| p.map(|x| ((x * 1e4).round() / 1e4) as f32))
        .collect();
    let mut coord_index = Vec::with_capacity(m.faces.len() * 4);
    for f in &m.faces {
        coord_index.extend(f.iter().map(|&v| v as i32));
        coord_index.push(-1);
    }
    MeshInput {
        points,
        coord_index,
        ..Default::default()
    }
}

/// The numbers of the bracketed array after the first `keyword` (followed by whitespace and
/// `[`) at or after `from`, commas counting as white space, with the offsets of the keyword and
/// of the end of the array.
pub fn number_array(text: &[u8], keyword: &[u8], from: usize) -> Option<(Vec<f64>, usize, usize)> {
    let mut at = from;
    let (kw, open) = loop {
        let k = at
            + text[at..]
                .windows(keyword.len())
                .position(|w| w == keyword)?;
        let mut j = k + keyword.len();
        while j < text.len() && text[j].is_ascii_whitespace() {
            j += 1;
        }
        if j > k + keyword.len() && text.get(j) == Some(&b'[') {
            break (k, j + 1);
        }
        at = k + 1;
    };
    let close = open + text[open..].iter().position(|&b| b == b']')?;
    let body = std::str::from_utf8(&text[open..close]).ok()?;
    let nums = body
        .split(|c: char| c.is_ascii_whitespace() || c == ',')
        .filter(|s| !s.is_empty())
        .map(|s| s.parse().ok())
        .collect::<Option<Vec<f64>>>()?;
    Some((nums, kw, close + 1))
}

/// WAIST's arrays and the original text of its `point [...]` and `coordIndex [...]` fields.
pub fn waist() -> Option<(MeshInput, Vec<u8>)> {
    let path = wrl_corpus::corpus_dir()?.join("meshes/WAIST.wrl");
    let text = wrl_corpus::read_maybe_gzip(&path).ok()?;
    let (p, p_start, p_end) = number_array(&text, b"point", 0)?;
    let (ci, c_start, c_end) = number_array(&text, b"coordIndex", p_end)?;
    let points = p
        .chunks_exact(3)
        .map(|c| [c[0] as f32, c[1] as f32, c[2] as f32])
        .collect();
    let coord_index = ci.iter().map(|&v| v as i32).collect();
    let mut plain = text[c_start..c_end].to_vec();
    plain.push(b'\n');
    plain.extend_from_slice(&text[p_start..p_end]);
    Some((
        MeshInput {
            points,
            coord_index,
            ..Default::default()
        },
        plain,
    ))
}

/// Σ (degree − 2) over the faces: the triangle count of a triangulation.
pub fn triangles(coord_index: &[i32]) -> u64 {
    coord_index
        .split(|&v| v == -1)
        .filter(|f| f.len() >= 3)
        .map(|f| f.len() as u64 - 2)
        .sum()
}
