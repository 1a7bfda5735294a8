//! The paper's Tables 1-3 for one scene: per IndexedFaceSet, position interpolator and
//! orientation interpolator, the counts that say what its data is and what coding makes of it.
//! A coded scene is decoded first: its rows describe the plain nodes it stands for, coded
//! with the given options (which `wrlc stats` takes like `wrlc encode`).

use crate::coded::kind::CodedKind;
use crate::decode::decode_tree;
use crate::edit::apply_edits;
use crate::encode::{meshes, Context, EncodeOptions};
use crate::extract::{extract_ifs, extract_interpolator, extract_point_set, find_nodes};
use crate::usage::Usage;
use wrl_codec::mesh::encode_mesh_report;
use wrl_syntax::Tree;

/// Table 1: one IndexedFaceSet.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshRow {
    pub line_offset: u32,
    pub def_name: Option<String>,
    pub positions: usize,
    pub position_indices: usize,
    pub tex_coords: usize,
    pub tex_indices: usize,
    pub polygons: usize,
    /// From the coder's analysis (`None` when the node cannot be coded: then `refused` says why).
    pub holes: Option<u32>,
    pub components: Option<u32>,
    pub position_bits: Option<u32>,
    pub tex_bits: Option<u32>,
    /// Connectivity code words (the length of the coded `coordIndex`).
    pub code_words: Option<usize>,
    pub refused: Option<String>,
}

/// Table 2: one PositionInterpolator.
#[derive(Clone, Debug, PartialEq)]
pub struct PositionRow {
    pub line_offset: u32,
    pub def_name: Option<String>,
    pub keys: usize,
    pub min_increment: Option<f64>,
    pub max_increment: Option<f64>,
    pub ranges: [f64; 3],
}

/// Table 3: one OrientationInterpolator.
#[derive(Clone, Debug, PartialEq)]
pub struct OrientationRow {
    pub line_offset: u32,
    pub def_name: Option<String>,
    pub keys: usize,
    pub min_increment: Option<f64>,
    pub max_increment: Option<f64>,
    /// How many keys project their axis onto x, y and z (coding-spec §7.3).
    pub projections: [usize; 3],
    /// Smallest and largest angle.
    pub angle_range: Option<(f64, f64)>,
}

/// One PointSet (docs/coded-format.md §15; the paper has no table for it).
#[derive(Clone, Debug, PartialEq)]
pub struct PointSetRow {
    pub line_offset: u32,
    pub def_name: Option<String>,
    pub points: usize,
    /// The extent of the points along x, y and z.
    pub ranges: [f64; 3],
    /// Why the node cannot be coded, when it cannot.
    pub refused: Option<String>,
}

#[derive(Clone, Debug, Default, PartialEq)]
pub struct SceneStats {
    pub meshes: Vec<MeshRow>,
    pub positions: Vec<PositionRow>,
    pub orientations: Vec<OrientationRow>,
    pub point_sets: Vec<PointSetRow>,
    /// Bytes of the data-heavy nodes' text in the plain scene.
    pub data_bytes: usize,
    /// The data-heavy nodes' text, concatenated (for the caller to gzip).
    pub data_text: Vec<u8>,
    /// The plain scene (decoded when the input was coded).
    pub plain: Vec<u8>,
}

fn increments(keys: &[f64]) -> (Option<f64>, Option<f64>) {
    let d: Vec<f64> = keys.windows(2).map(|w| w[1] - w[0]).collect();
    (
        d.iter().copied().reduce(f64::min),
        d.iter().copied().reduce(f64::max),
    )
}

/// Tables 1-3 for `tree` (coded or plain), coding plain meshes with `options` to find their
/// holes, components, bits and code words.
pub fn scene_stats(tree: &Tree, options: &EncodeOptions) -> SceneStats {
    let decoded = decode_tree(tree);
    // A plain scene is its own decoded form: no second parse of it.
    let reparsed;
    let plain = if decoded.edits.is_empty() {
        tree
    } else {
        reparsed = wrl_syntax::parse(apply_edits(tree.text(), &decoded.edits));
        &reparsed
    };
    let mut out = SceneStats {
        plain: plain.text().to_vec(),
        ..SceneStats::default()
    };
    let ctx = Context::new(plain, options);
    let usage = Usage::of_tree(plain);
    for found in find_nodes(plain, CodedKind::IndexedFaceSet.plain()) {
        out.data_bytes += found.node.0.text().len();
        out.data_text.extend_from_slice(found.node.0.text());
        let mut row = MeshRow {
            line_offset: found.node.0.start(),
            def_name: found.node.def_name().map(|t| t.text_lossy().into_owned()),
            positions: 0,
            position_indices: 0,
            tex_coords: 0,
            tex_indices: 0,
            polygons: 0,
            holes: None,
            components: None,
            position_bits: None,
            tex_bits: None,
            code_words: None,
            refused: None,
        };
        match extract_ifs(&found, &usage) {
            Ok(a) => {
                row.positions = a.points.len();
                row.position_indices = a.coord_index.iter().filter(|&&i| i >= 0).count();
                row.tex_coords = a.tex_points.as_ref().map_or(0, |t| t.len());
                row.tex_indices = a.tex_index.iter().filter(|&&i| i >= 0).count();
                row.polygons = a
                    .coord_index
                    .split(|&i| i == -1)
                    .filter(|f| !f.is_empty())
                    .count();
                match encode_mesh_report(&meshes::mesh_input(&a), &meshes::options(&ctx, &a)) {
                    Ok((coded, report)) => {
                        row.holes = Some(report.stats.holes);
                        row.components = Some(report.components);
                        row.position_bits = report.position_bits;
                        row.tex_bits = report.tex_bits;
                        row.code_words = Some(coded.coord_index.len());
                    }
                    Err(r) => row.refused = Some(r.message),
                }
            }
            Err(r) => row.refused = Some(r.to_string()),
        }
        out.meshes.push(row);
    }
    for kind in CodedKind::INTERPOLATORS {
        let per = kind.values_per_key().expect("an interpolator");
        for found in find_nodes(plain, kind.plain()) {
            out.data_bytes += found.node.0.text().len();
            out.data_text.extend_from_slice(found.node.0.text());
            let Ok(a) = extract_interpolator(&found, &usage, per) else {
                continue;
            };
            let keys: Vec<f64> = a.keys.iter().map(|k| k.value).collect();
            let (min_increment, max_increment) = increments(&keys);
            let line_offset = found.node.0.start();
            let def_name = found.node.def_name().map(|t| t.text_lossy().into_owned());
            if per == 3 {
                let mut ranges = [0.0; 3];
                for (c, r) in ranges.iter_mut().enumerate() {
                    let vals = a.values.iter().skip(c).step_by(3).copied();
                    let (lo, hi) = vals.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
                        (l.min(v), h.max(v))
                    });
                    *r = if lo <= hi { hi - lo } else { 0.0 };
                }
                out.positions.push(PositionRow {
                    line_offset,
                    def_name,
                    keys: keys.len(),
                    min_increment,
                    max_increment,
                    ranges,
                });
            } else {
                let mut projections = [0; 3];
                let mut angles: Option<(f64, f64)> = None;
                for r in a.values.chunks_exact(4) {
                    let axis = [r[0].abs(), r[1].abs(), r[2].abs()];
                    // The largest component; on a tie the lowest index (coding-spec §7.3).
                    let a_max = if axis[0] >= axis[1] && axis[0] >= axis[2] {
                        0
                    } else if axis[1] >= axis[2] {
                        1
                    } else {
                        2
                    };
                    projections[a_max] += 1;
                    angles =
                        Some(angles.map_or((r[3], r[3]), |(lo, hi)| (lo.min(r[3]), hi.max(r[3]))));
                }
                out.orientations.push(OrientationRow {
                    line_offset,
                    def_name,
                    keys: keys.len(),
                    min_increment,
                    max_increment,
                    projections,
                    angle_range: angles,
                });
            }
        }
    }
    for found in find_nodes(plain, CodedKind::PointSet.plain()) {
        out.data_bytes += found.node.0.text().len();
        out.data_text.extend_from_slice(found.node.0.text());
        let mut row = PointSetRow {
            line_offset: found.node.0.start(),
            def_name: found.node.def_name().map(|t| t.text_lossy().into_owned()),
            points: 0,
            ranges: [0.0; 3],
            refused: None,
        };
        match extract_point_set(&found, &usage) {
            Ok(a) => {
                row.points = a.points.len();
                for (c, r) in row.ranges.iter_mut().enumerate() {
                    let (lo, hi) = a
                        .points
                        .iter()
                        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), p| {
                            (l.min(p[c]), h.max(p[c]))
                        });
                    *r = hi - lo;
                }
            }
            Err(r) => row.refused = Some(r.to_string()),
        }
        out.point_sets.push(row);
    }
    out
}
