//! One mesh, point set or interpolator node on its own, coded or plain: what it decodes to, its text
//! before and after coding, and how its values are quantized. Hovers, folds and inlay hints
//! use this so that their cost is that of the node they are about, never the whole scene.

use crate::decode::{decode_tree, DecodeProblem};
use crate::edit::{apply_edits, line_end_of};
use crate::encode::{encode_selection, Coded, EncodeOptions};
use crate::extract::{floats_of, ints_of};
use crate::syntax_view::{text_of, NodeView, Value};
use wrl_codec::mesh::decode_mesh;
use wrl_syntax::Tree;

/// The node kinds the coder knows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Mesh,
    Position,
    Orientation,
    Points,
}

impl Kind {
    /// The kind of a plain or coded type name, and whether it is the coded one.
    pub fn of_type(name: &str) -> Option<(Kind, bool)> {
        let coded = name.starts_with("Coded");
        let kind = match name.strip_prefix("Coded").unwrap_or(name) {
            "IndexedFaceSet" => Kind::Mesh,
            "PositionInterpolator" => Kind::Position,
            "OrientationInterpolator" => Kind::Orientation,
            "PointSet" => Kind::Points,
            _ => return None,
        };
        Some((kind, coded))
    }
}

/// The plain values of a node (as decoded, for a coded node).
#[derive(Clone, Debug, PartialEq)]
pub enum Values {
    /// `coord.point` and `coordIndex` (faces end with -1).
    Mesh {
        points: Vec<[f32; 3]>,
        coord_index: Vec<i32>,
    },
    /// `key` and `keyValue` with `dims` numbers per value (3 or 4).
    Interpolator {
        keys: Vec<f32>,
        values: Vec<f32>,
        dims: usize,
    },
    /// `coord.point` of a PointSet.
    Points(Vec<[f32; 3]>),
}

impl Values {
    /// Faces of a mesh: the runs of `coordIndex` between -1s.
    pub fn faces(&self) -> Vec<&[i32]> {
        match self {
            Values::Mesh { coord_index, .. } => coord_index
                .split(|&i| i == -1)
                .filter(|f| !f.is_empty())
                .collect(),
            Values::Interpolator { .. } | Values::Points(_) => Vec::new(),
        }
    }
}

/// How one coded array's values are stored (`pos`, `tex`, `axs`, `ang`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Grid {
    /// Raw floats (step 0).
    Raw,
    /// The lossless decimal grid 10^-d (step -d): the written decimals come back exactly.
    Decimal(u32),
    /// A uniform grid with this step: each coordinate is within step/2 of its original.
    Step(f32),
}

impl Grid {
    pub fn of_field(v: f32) -> Grid {
        if v == 0.0 {
            Grid::Raw
        } else if v < 0.0 {
            Grid::Decimal((-v) as u32)
        } else {
            Grid::Step(v)
        }
    }

    /// The spacing of the grid, when it has one.
    pub fn spacing(self) -> Option<f64> {
        match self {
            Grid::Raw => None,
            Grid::Decimal(d) => Some(10f64.powi(-(d as i32))),
            Grid::Step(s) => Some(s as f64),
        }
    }

    /// Bits of the values spread over `range` (decoded) on this grid; none for raw floats.
    /// The encoder picks the step as range / (2^bits - 1); rounding each end to the grid can
    /// widen the decoded range to 2^bits steps, which still counts as `bits`.
    pub fn bits_for(self, range: f64) -> Option<u32> {
        let steps = (range / self.spacing()?).round();
        Some(steps.log2().ceil().max(1.0) as u32)
    }
}

/// One quantized array of a coded node: its step field's name, grid and the bits it gives.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quantized {
    pub field: &'static str,
    pub grid: Grid,
    pub bits: Option<u32>,
}

/// The largest turn, in degrees, of a normal on the grid of scale `nrm` (format version 2).
pub use wrl_codec::mesh::normals::max_turn_degrees as normal_grid_turn_degrees;

/// A coded node decoded on its own.
#[derive(Clone, Debug, PartialEq)]
pub struct CodedNode {
    pub kind: Kind,
    pub values: Values,
    /// `pos` (and `tex` when there are texture coordinates) for meshes, `pos` for positions
    /// and point sets, `axs` and `ang` for orientations.
    pub quantized: Vec<Quantized>,
    /// Number of entries in the coded `coordIndex` (meshes).
    pub code_words: usize,
    /// `nrm`: the scale of the normals' integer grid (format version 2), 0 when they are plain.
    pub normal_grid: i32,
}

fn problem(view: &NodeView<'_>, message: impl Into<String>) -> DecodeProblem {
    DecodeProblem {
        start: view.0.start(),
        end: view.0.end(),
        message: message.into(),
    }
}

fn range_of(values: &[f32], dims: usize, axes: std::ops::Range<usize>) -> f64 {
    let mut best = 0.0f64;
    for d in axes {
        let (lo, hi) = values
            .iter()
            .skip(d)
            .step_by(dims)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| {
                (l.min(v as f64), h.max(v as f64))
            });
        if lo <= hi {
            best = best.max(hi - lo);
        }
    }
    best
}

/// Decodes a coded node's values (not its text): positions and faces, or keys and values.
/// Colors and normals are left out; they do not change positions, texture coordinates or faces.
pub fn decode_node(view: &NodeView<'_>) -> Result<CodedNode, DecodeProblem> {
    let ty = view.type_name().map(|t| text_of(&t)).unwrap_or_default();
    let Some((kind, true)) = Kind::of_type(&ty) else {
        return Err(problem(view, format!("{ty} is not a coded node")));
    };
    let from_read = |e: crate::coded::read::ReadError| DecodeProblem {
        start: e.start,
        end: e.end,
        message: e.message,
    };
    match kind {
        Kind::Mesh => {
            let f = crate::coded::read::read_coded_ifs(view).map_err(from_read)?;
            let mut coded = crate::decode::coded_mesh(view, &f, false)?;
            // Texture bits without a texCoord hold nothing to summarize (decoding refuses them).
            if coded.tex_coord.is_none() {
                coded.tex_coord_index.clear();
            }
            let mesh = decode_mesh(&coded).map_err(|e| problem(view, e.to_string()))?;
            let flat: Vec<f32> = mesh.points.iter().flatten().copied().collect();
            let grid = Grid::of_field(f.pos);
            let mut quantized = vec![Quantized {
                field: "pos",
                grid,
                bits: grid.bits_for(range_of(&flat, 3, 0..3)),
            }];
            if let Some(tex) = &mesh.tex_coords {
                let flat: Vec<f32> = tex.iter().flatten().copied().collect();
                let grid = Grid::of_field(f.tex);
                quantized.push(Quantized {
                    field: "tex",
                    grid,
                    bits: grid.bits_for(range_of(&flat, 2, 0..2)),
                });
            }
            Ok(CodedNode {
                kind,
                values: Values::Mesh {
                    points: mesh.points,
                    coord_index: mesh.coord_index,
                },
                quantized,
                code_words: f.coord_index.len(),
                normal_grid: coded.nrm,
            })
        }
        Kind::Position | Kind::Orientation => {
            let orientation = kind == Kind::Orientation;
            let f = crate::coded::read::read_coded_interpolator(view, orientation)
                .map_err(from_read)?;
            let (keys, values, dims) = crate::decode::decoded_values(view, &f, orientation)?;
            let quantized = if orientation {
                let (axs, ang) = (Grid::of_field(f.steps[0]), Grid::of_field(f.steps[1]));
                // Axis components span [-1, 1]; angles their decoded range.
                vec![
                    Quantized {
                        field: "axs",
                        grid: axs,
                        bits: axs.bits_for(2.0),
                    },
                    Quantized {
                        field: "ang",
                        grid: ang,
                        bits: ang.bits_for(range_of(&values, 4, 3..4)),
                    },
                ]
            } else {
                let pos = Grid::of_field(f.steps[0]);
                vec![Quantized {
                    field: "pos",
                    grid: pos,
                    bits: pos.bits_for(range_of(&values, 3, 0..3)),
                }]
            };
            Ok(CodedNode {
                kind,
                values: Values::Interpolator { keys, values, dims },
                quantized,
                code_words: 0,
                normal_grid: 0,
            })
        }
        Kind::Points => {
            let f = crate::coded::read::read_coded_point_set(view).map_err(from_read)?;
            let points = crate::decode::decoded_points(view, &f)?;
            let flat: Vec<f32> = points.iter().flatten().copied().collect();
            let pos = Grid::of_field(f.pos);
            Ok(CodedNode {
                kind,
                values: Values::Points(points),
                quantized: vec![Quantized {
                    field: "pos",
                    grid: pos,
                    bits: pos.bits_for(range_of(&flat, 3, 0..3)),
                }],
                code_words: 0,
                normal_grid: 0,
            })
        }
    }
}

/// The node's text alone, as it would read in the file after `wrlc decode`: the node is
/// decoded in a scene of its own (its line's indentation and the file's line end kept, so
/// the text is the one decoding the whole file writes for it).
pub fn decoded_text(tree: &Tree, view: &NodeView<'_>) -> Result<Vec<u8>, DecodeProblem> {
    let text = tree.text();
    let (start, end) = (view.0.start() as usize, view.0.end() as usize);
    let indent = crate::coded::write::indent_at(text, start);
    let mut alone = indent.clone().into_bytes();
    alone.extend_from_slice(&text[start..end]);
    alone.extend_from_slice(line_end_of(text).as_bytes());
    let mini = wrl_syntax::parse(alone);
    let decoded = decode_tree(&mini);
    match decoded
        .nodes
        .iter()
        .find(|n| n.start as usize == indent.len())
    {
        Some(n) => n.result.clone().map_err(|p| DecodeProblem {
            start: p.start - indent.len() as u32 + view.0.start(),
            end: p.end - indent.len() as u32 + view.0.start(),
            message: p.message,
        })?,
        None => return Err(problem(view, "not a coded node")),
    }
    let out = apply_edits(mini.text(), &decoded.edits);
    Ok(out[indent.len()..out.len() - line_end_of(text).len()].to_vec())
}

/// The plain values of a plain node as written (a mesh's Coordinate must be given in place,
/// not by USE, for its points to be read).
pub fn plain_values(view: &NodeView<'_>) -> Option<Values> {
    let ty = view.type_name().map(|t| text_of(&t))?;
    let (kind, false) = Kind::of_type(&ty)? else {
        return None;
    };
    let floats = |v: Option<Value<'_>>| {
        v.and_then(|v| floats_of(&v).ok())
            .map(|n| n.values.into_iter().map(|x| x as f32).collect::<Vec<f32>>())
    };
    let points_of = |coord: NodeView<'_>| -> Vec<[f32; 3]> {
        let flat = floats(coord.field("point").and_then(|f| f.value())).unwrap_or_default();
        flat.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect()
    };
    match kind {
        Kind::Points => match view.field("coord")?.value()? {
            Value::Node(n) => Some(Values::Points(points_of(NodeView(n)))),
            _ => None,
        },
        Kind::Mesh => {
            let coord = match view.field("coord")?.value()? {
                Value::Node(n) => NodeView(n),
                _ => return None,
            };
            let coord_index = view
                .field("coordIndex")
                .and_then(|f| f.value())
                .and_then(|v| ints_of(&v).ok())
                .unwrap_or_default();
            Some(Values::Mesh {
                points: points_of(coord),
                coord_index,
            })
        }
        Kind::Position | Kind::Orientation => {
            let keys = floats(view.field("key").and_then(|f| f.value())).unwrap_or_default();
            let values = floats(view.field("keyValue").and_then(|f| f.value())).unwrap_or_default();
            Some(Values::Interpolator {
                keys,
                values,
                dims: if kind == Kind::Orientation { 4 } else { 3 },
            })
        }
    }
}

/// What coding a plain node with `options` makes of it: the coded node's text and the
/// coder's summary, or why it is left as it is. The whole scene is looked at (the tolerance
/// is a fraction of the scene's size, and a shared Coordinate cannot be coded).
pub fn coded_text(
    tree: &Tree,
    view: &NodeView<'_>,
    options: &EncodeOptions,
) -> Result<(Vec<u8>, Coded), String> {
    let (start, end) = (view.0.start(), view.0.end());
    // Inside the node, so a node that ends where this one starts is not selected too.
    let encoded = encode_selection(tree, options, Some((start + 1, start + 1)));
    let outcome = encoded
        .nodes
        .iter()
        .find(|n| n.start == start)
        .ok_or("not a node the coder knows")?;
    let coded = outcome.result.clone().map_err(|r| r.to_string())?;
    let inside: Vec<_> = encoded
        .edits
        .iter()
        .filter(|e| e.start >= start as usize && e.end <= end as usize)
        .map(|e| crate::edit::TextEdit {
            start: e.start - start as usize,
            end: e.end - start as usize,
            insert: e.insert.clone(),
        })
        .collect();
    Ok((
        apply_edits(&tree.text()[start as usize..end as usize], &inside),
        coded,
    ))
}

/// Tables 1-3 of a node's plain text as a scene of its own, coded with `options` (the row
/// describes the node; nothing else of the scene is looked at).
pub fn row_stats_alone(plain_node: &[u8], options: &EncodeOptions) -> crate::stats::SceneStats {
    let mut text = b"#VRML V2.0 utf8\n".to_vec();
    text.extend_from_slice(plain_node);
    text.push(b'\n');
    // The node is a scene of its own here: a diagonal known for the whole file does not apply.
    crate::stats::scene_stats(
        &wrl_syntax::parse(text),
        &EncodeOptions {
            scene_diagonal: None,
            ..options.clone()
        },
    )
}

/// The row of a coded node: its decoded text, coded with the bits it has now (so the row's
/// bits are the node's own).
pub fn coded_row_stats(decoded: &[u8], node: &CodedNode) -> crate::stats::SceneStats {
    let bits = |f: &str| {
        node.quantized
            .iter()
            .find(|q| q.field == f)
            .and_then(|q| q.bits)
    };
    row_stats_alone(
        decoded,
        &EncodeOptions {
            pos_bits: bits("pos"),
            tex_bits: bits("tex"),
            ..EncodeOptions::default()
        },
    )
}

/// The row of a plain node, coded as coding the whole scene with `options` would: the
/// tolerance, a fraction of the scene's diagonal, is rescaled to the node's own diagonal.
/// (Whether the node may be coded at all, e.g. with a shared Coordinate, is [`coded_text`]'s
/// business: alone, the node cannot tell.)
pub fn plain_row_stats(
    tree: &Tree,
    view: &NodeView<'_>,
    options: &EncodeOptions,
) -> crate::stats::SceneStats {
    let node = view.0.text();
    // Orientations have an absolute tolerance (degrees): no diagonal to rescale.
    if view
        .type_name()
        .is_some_and(|t| t.text() == b"OrientationInterpolator")
    {
        return row_stats_alone(node, options);
    }
    let mut text = b"#VRML V2.0 utf8\n".to_vec();
    text.extend_from_slice(node);
    let alone = crate::encode::scene_diagonal(&wrl_syntax::parse(text));
    let scene = options
        .scene_diagonal
        .unwrap_or_else(|| crate::encode::scene_diagonal(tree));
    let tolerance = if alone > 0.0 && scene > 0.0 {
        options.tolerance * scene / alone
    } else {
        options.tolerance
    };
    // The node alone is its own scene: its diagonal is measured there.
    row_stats_alone(
        node,
        &EncodeOptions {
            tolerance,
            scene_diagonal: None,
            ..options.clone()
        },
    )
}

/// A coded node's counts for a one-line summary, read from its fields and decoded values.
#[derive(Clone, Debug, PartialEq)]
pub struct Header {
    pub kind: Kind,
    /// Faces (meshes), keys (interpolators) or points (point sets).
    pub items: usize,
    /// Points of a mesh or point set.
    pub points: usize,
    pub quantized: Vec<Quantized>,
    /// `nrm` of a mesh (0: plain normals or none).
    pub normal_grid: i32,
}

/// The counts of a coded node, or `None` when it does not decode.
pub fn header(view: &NodeView<'_>) -> Option<Header> {
    let node = decode_node(view).ok()?;
    let (items, points) = match &node.values {
        Values::Mesh { points, .. } => (node.values.faces().len(), points.len()),
        Values::Interpolator { keys, .. } => (keys.len(), 0),
        Values::Points(points) => (points.len(), points.len()),
    };
    Some(Header {
        kind: node.kind,
        items,
        points,
        quantized: node.quantized,
        normal_grid: node.normal_grid,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::extract::find_nodes;

    const CUBE: &str = "#VRML V2.0 utf8\nShape { geometry DEF Box-FACES CodedIndexedFaceSet {
  coord DEF Box-COORD Coordinate {
    point [0 1 0 -1 0 0 0 -1 0 0 0 -1 1 0 0 0 1 0 -1 0 0 1.0 0.0 1.0]
  }
  coordIndex [2 1 1 4 1 1 4 1 4 1 4 4 4]
  pos 1.0
} }
";

    #[test]
    fn a_coded_cube_decodes_alone_as_it_does_in_the_file() {
        let tree = wrl_syntax::parse(CUBE.as_bytes().to_vec());
        let found = find_nodes(&tree, "CodedIndexedFaceSet");
        let view = found[0].node;
        let node = decode_node(&view).unwrap();
        assert_eq!(node.kind, Kind::Mesh);
        let Values::Mesh { points, .. } = &node.values else {
            panic!()
        };
        assert_eq!(points.len(), 8);
        assert_eq!(node.values.faces().len(), 6);
        assert_eq!(node.code_words, 13);
        assert_eq!(
            node.quantized,
            vec![Quantized {
                field: "pos",
                grid: Grid::Step(1.0),
                bits: Some(1)
            }]
        );
        // The same text as decoding the whole file.
        let whole = decode_tree(&tree);
        let file = String::from_utf8(apply_edits(tree.text(), &whole.edits)).unwrap();
        let alone = String::from_utf8(decoded_text(&tree, &view).unwrap()).unwrap();
        assert!(
            alone.starts_with("DEF Box-FACES IndexedFaceSet {") && file.contains(&alone),
            "{alone}\n---\n{file}"
        );
        let h = header(&view).unwrap();
        assert_eq!((h.items, h.points), (6, 8));
    }

    #[test]
    fn bits_of_grids() {
        assert_eq!(Grid::Step(1.0 / 4095.0).bits_for(1.0), Some(12));
        assert_eq!(
            Grid::Step(1.0 / 4095.0).bits_for(4096.0 / 4095.0),
            Some(12),
            "one step wider after rounding"
        );
        assert_eq!(Grid::Step(1.0 / 4095.0).bits_for(4097.0 / 4095.0), Some(13));
        assert_eq!(Grid::Step(1.0).bits_for(1.0), Some(1));
        assert_eq!(Grid::Decimal(2).bits_for(1.0), Some(7));
        assert_eq!(Grid::Raw.bits_for(1.0), None);
    }
}
