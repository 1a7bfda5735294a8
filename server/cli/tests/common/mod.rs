//! What the end-to-end tests compare: the IndexedFaceSets of a scene as points and faces.

use wrl_corpus::geometry::{faces, same_polygons};
use wrl_scene::extract::{extract_ifs, find_nodes};
use wrl_scene::usage::Usage;

/// One mesh as points and coordIndex.
pub type Mesh = (Vec<[f64; 3]>, Vec<i32>);

/// Every IndexedFaceSet of a text, or `None` for one that cannot be read as plain arrays.
pub fn meshes(text: &[u8]) -> Vec<Option<Mesh>> {
    let tree = wrl_syntax::parse(text.to_vec());
    let usage = Usage::of_tree(&tree);
    find_nodes(&tree, "IndexedFaceSet")
        .iter()
        .map(|f| {
            // (A mesh without points, filled at run time, has nothing to compare.)
            extract_ifs(f, &usage)
                .ok()
                .filter(|a| !a.points.is_empty())
                .map(|a| (a.points, a.coord_index))
        })
        .collect()
}

/// The differences between the meshes of an original scene and of its decoded form: same
/// number of IndexedFaceSets, and the same polygons within the default coding tolerance.
pub fn geometry_differences(original: &[u8], decoded: &[u8]) -> Vec<String> {
    let (m0, m1) = (meshes(original), meshes(decoded));
    let mut out = Vec::new();
    if m0.len() != m1.len() {
        out.push(format!("{} IndexedFaceSets became {}", m0.len(), m1.len()));
    }
    let diag = wrl_scene::encode::scene_diagonal(&wrl_syntax::parse(original.to_vec()));
    let tol = wrl_scene::encode::DEFAULT_TOLERANCE * diag * 1.0001 + 1e-6;
    for (i, (a, b)) in m0.iter().zip(&m1).enumerate() {
        if let (Some(a), Some(b)) = (a, b) {
            if let Err(e) = same_polygons(&faces(&a.0, &a.1), &faces(&b.0, &b.1), tol) {
                out.push(format!("IndexedFaceSet {i}: {e}"));
            }
        }
    }
    out
}
