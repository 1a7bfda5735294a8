//! The arrays of one IndexedFaceSet, or the reason it cannot be coded safely (§8.6).

use super::numbers::{floats, ints};
use super::{has_kind, Found, Refusal};
use crate::syntax_view::{NodeView, Value};
use crate::usage::Usage;
use wrl_syntax::{NodeKind, TokenKind};

/// What the mesh coder needs from an IndexedFaceSet. Absent fields take their defaults.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct IfsArrays {
    pub points: Vec<[f64; 3]>,
    /// Most printed decimals of any coordinate; `None` with exponents (no lossless grid).
    pub point_decimals: Option<u32>,
    pub coord_index: Vec<i32>,
    pub tex_points: Option<Vec<[f64; 2]>>,
    pub tex_decimals: Option<u32>,
    pub tex_index: Vec<i32>,
    pub colors: Option<Vec<[f64; 3]>>,
    pub color_index: Vec<i32>,
    pub color_per_vertex: bool,
    pub normals: Option<Vec<[f64; 3]>>,
    pub normal_index: Vec<i32>,
    pub normal_per_vertex: bool,
    /// The Color node is written here and nothing else uses it (no USE, no ROUTE), so its
    /// values may be rewritten even when an index refers into them.
    pub colors_owned: bool,
    /// The same for the Normal node.
    pub normals_owned: bool,
    /// The name of the Coordinate when it is USE'd elsewhere or routed: the coded node keeps
    /// its vertex order (docs/coded-format.md §7.1), so what else refers to its points still
    /// finds them.
    pub shared_coord: Option<String>,
    /// The name of the Coordinate this mesh USEs (`coord USE C`): `points` are that node's,
    /// only the faces are coded, and `plain` starts with `coord` (docs/coded-format.md §7.3).
    pub coord_use: Option<String>,
    /// The attribute fields bound with IS in a PROTO body that stay as written, per vertex in
    /// the kept vertex order (docs/coded-format.md §7.2).
    pub plain: Vec<String>,
}

fn chunks<const N: usize>(values: &[f64], what: &'static str) -> Result<Vec<[f64; N]>, Refusal> {
    if !values.len().is_multiple_of(N) {
        return Err(Refusal::NotAMultiple {
            what,
            count: values.len(),
            per: N,
        });
    }
    Ok(values
        .chunks_exact(N)
        .map(|c| std::array::from_fn(|i| c[i]))
        .collect())
}

fn index_field(view: &NodeView<'_>, name: &str) -> Result<Vec<i32>, Refusal> {
    match view.field(name).and_then(|f| f.value()) {
        None => Ok(Vec::new()),
        Some(v) => ints(&v).map_err(|e| Refusal::BadNumbers {
            field: name.to_string(),
            message: e.message,
        }),
    }
}

/// The property node held by `field` (Coordinate, TextureCoordinate, Color, Normal) and its
/// array `array`, refusing a node that is shared or routed when `must_own` (its order will
/// change), and a USE always: a coded node must hold its property nodes (coded-format.md), so
/// the decoder refuses `color USE C` even where coding would not touch its values.
fn property<'a>(
    view: &NodeView<'a>,
    field: &str,
    array: &str,
    usage: &Usage,
    must_own: bool,
) -> Result<Option<super::Numbers>, Refusal> {
    let Some(value) = view.field(field).and_then(|f| f.value()) else {
        return Ok(None);
    };
    let node = match value {
        Value::Node(n) => NodeView(n),
        Value::Use(_) => {
            return Err(Refusal::SharedByUse {
                field: field.to_string(),
            })
        }
        Value::Sf(n)
            if n.significant_tokens()
                .any(|t| t.kind() == TokenKind::KwNull) =>
        {
            return Ok(None)
        }
        _ => {
            return Err(Refusal::NotANode {
                field: field.to_string(),
            })
        }
    };
    if must_own && usage.is_shared_or_routed(node.0.start()) {
        let name = usage
            .node(node.0.start())
            .map(|u| u.name.clone())
            .unwrap_or_default();
        return Err(Refusal::SharedOrRouted {
            field: field.to_string(),
            name,
        });
    }
    match node.field(array).and_then(|f| f.value()) {
        None => Ok(Some(super::Numbers {
            values: Vec::new(),
            decimals: Some(0),
        })),
        Some(Value::Is(_)) => Err(Refusal::ArrayBoundWithIs {
            field: field.to_string(),
            array: array.to_string(),
        }),
        Some(v) => floats(&v).map(Some).map_err(|e| Refusal::BadNumbers {
            field: format!("{field}.{array}"),
            message: e.message,
        }),
    }
}

/// Inside a PROTO body, the fields bound with IS: the rendering flags pass through as they
/// are; a texCoord, color or normal that is per vertex without an index can stay as written
/// (returned: the coded node keeps the vertex order); anything else bound with IS, at the node
/// or inside its property nodes, is the refusal.
fn plain_attributes(view: &NodeView<'_>) -> Result<Vec<String>, Refusal> {
    use crate::coded::read::{PASSED_FLAGS, PLAIN_ATTRIBUTES};
    let mut plain = Vec::new();
    let mut refused = Vec::new();
    for f in view.fields() {
        let Some(name) = f.name().map(|n| n.text_lossy().into_owned()) else {
            continue;
        };
        match f.value() {
            Some(Value::Is(_)) if PASSED_FLAGS.contains(&name.as_str()) => {}
            Some(Value::Is(_)) => {
                let Some(&(_, index, flag)) = PLAIN_ATTRIBUTES.iter().find(|(a, _, _)| *a == name)
                else {
                    refused.push(name);
                    continue;
                };
                let unindexed = view.field(index).is_none_or(|f| {
                    !matches!(f.value(), Some(Value::Is(_)))
                        && index_field(view, index).is_ok_and(|i| i.is_empty())
                });
                let per_vertex = flag.is_none_or(|flag| {
                    view.field(flag)
                        .is_none_or(|f| !matches!(f.value(), Some(Value::Is(_))))
                        && view.flag_true_unless_false(flag)
                });
                if unindexed && per_vertex {
                    plain.push(name);
                } else {
                    refused.push(name);
                }
            }
            _ if has_kind(f.0, NodeKind::Is) => {
                return Err(Refusal::BoundWithIs { fields: None });
            }
            _ => {}
        }
    }
    if refused.is_empty() {
        Ok(plain)
    } else {
        Err(Refusal::BoundWithIs {
            fields: Some(refused.join(", ")),
        })
    }
}

/// Reads an IndexedFaceSet for coding.
pub fn extract_ifs(found: &Found<'_>, usage: &Usage) -> Result<IfsArrays, Refusal> {
    extract(found, usage, None)
}

/// Reads an IndexedFaceSet whose `coord` is `USE C`, `coordinate` the node C (named `name`),
/// for coding its faces only (docs/coded-format.md §7.3). Its per-vertex values without an
/// index are in C's index space, so they stay as written (`plain`).
pub fn extract_shared_coord_user(
    found: &Found<'_>,
    usage: &Usage,
    coordinate: NodeView<'_>,
    name: &str,
) -> Result<IfsArrays, Refusal> {
    extract(found, usage, Some((coordinate, name)))
}

/// The per-vertex attribute fields without an index that hold a node (or a USE of one).
fn unindexed_per_vertex(view: &NodeView<'_>) -> Result<Vec<String>, Refusal> {
    use crate::coded::read::PLAIN_ATTRIBUTES;
    let mut out = Vec::new();
    for (name, index, flag) in PLAIN_ATTRIBUTES {
        let holds_node = matches!(
            view.field(name).and_then(|f| f.value()),
            Some(Value::Node(_) | Value::Use(_))
        );
        let per_vertex = flag.is_none_or(|f| view.flag_true_unless_false(f));
        if holds_node && per_vertex && index_field(view, index)?.is_empty() {
            out.push(name.to_string());
        }
    }
    Ok(out)
}

fn extract(
    found: &Found<'_>,
    usage: &Usage,
    shared: Option<(NodeView<'_>, &str)>,
) -> Result<IfsArrays, Refusal> {
    let view = found.node;
    if view.0.text().is_empty() || has_kind(view.0, NodeKind::Error) {
        return Err(Refusal::SyntaxErrors);
    }
    let mut plain = if found.in_proto {
        plain_attributes(&view)?
    } else {
        Vec::new()
    };
    if shared.is_some() {
        for name in unindexed_per_vertex(&view)? {
            if !plain.contains(&name) {
                plain.push(name);
            }
        }
        plain.insert(0, "coord".to_string());
    }
    if let Some(u) = usage.node(view.0.start()) {
        if !u.routed_in.is_empty() {
            return Err(Refusal::RoutedTo {
                event: u.routed_in[0].clone(),
            });
        }
        // Its eventOuts are those of its SFNode exposedFields (`coord_changed`, ...): they would
        // send the coded property nodes, and the coded node declares them as fields.
        if let Some(event) = u.routed_out.first() {
            return Err(Refusal::RoutedFrom {
                event: event.clone(),
            });
        }
    }
    // A Coordinate that is USE'd elsewhere or routed is coded in its own vertex order.
    let coord = match shared {
        Some((coordinate, _)) => coordinate_points(&coordinate)?,
        None => property(&view, "coord", "point", usage, false)?.ok_or(Refusal::NoCoordinate)?,
    };
    let shared_coord = match view.field("coord").and_then(|f| f.value()) {
        Some(Value::Node(n)) if usage.is_shared_or_routed(n.start()) => Some(
            usage
                .node(n.start())
                .map(|u| u.name.clone())
                .unwrap_or_default(),
        ),
        _ => None,
    };
    let coord_index = index_field(&view, "coordIndex")?;
    let is_plain = |name: &str| plain.iter().any(|p| p == name);
    let tex = if is_plain("texCoord") {
        None
    } else {
        property(&view, "texCoord", "point", usage, true)?
    };
    let tex_index = index_field(&view, "texCoordIndex")?;
    let color_index = index_field(&view, "colorIndex")?;
    let normal_index = index_field(&view, "normalIndex")?;
    // Color and Normal arrays are permuted only when no index refers into them.
    let colors = if is_plain("color") {
        None
    } else {
        property(&view, "color", "color", usage, color_index.is_empty())?
    };
    let normals = if is_plain("normal") {
        None
    } else {
        property(&view, "normal", "vector", usage, normal_index.is_empty())?
    };
    let owned = |field: &str| match view.field(field).and_then(|f| f.value()) {
        Some(Value::Node(n)) => !usage.is_shared_or_routed(n.start()),
        _ => false,
    };
    let (colors_owned, normals_owned) = (owned("color"), owned("normal"));
    Ok(IfsArrays {
        points: chunks::<3>(&coord.values, "Coordinate.point")?,
        point_decimals: coord.decimals,
        coord_index,
        tex_decimals: tex.as_ref().and_then(|t| t.decimals),
        tex_points: tex
            .map(|t| chunks::<2>(&t.values, "TextureCoordinate.point"))
            .transpose()?,
        tex_index,
        colors: colors
            .map(|c| chunks::<3>(&c.values, "Color.color"))
            .transpose()?,
        color_index,
        color_per_vertex: view.flag_true_unless_false("colorPerVertex"),
        normals: normals
            .map(|n| chunks::<3>(&n.values, "Normal.vector"))
            .transpose()?,
        normal_index,
        normal_per_vertex: view.flag_true_unless_false("normalPerVertex"),
        colors_owned,
        normals_owned,
        shared_coord,
        coord_use: shared.map(|(_, name)| name.to_string()),
        plain,
    })
}

/// The points of the Coordinate a mesh USEs, as [`property`] reads an own one.
fn coordinate_points(coordinate: &NodeView<'_>) -> Result<super::Numbers, Refusal> {
    match coordinate.field("point").and_then(|f| f.value()) {
        None => Ok(super::Numbers {
            values: Vec::new(),
            decimals: Some(0),
        }),
        Some(Value::Is(_)) => Err(Refusal::ArrayBoundWithIs {
            field: "coord".to_string(),
            array: "point".to_string(),
        }),
        Some(v) => floats(&v).map_err(|e| Refusal::BadNumbers {
            field: "coord.point".to_string(),
            message: e.message,
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::extract::find_nodes;

    fn extract(src: &str) -> Vec<Result<IfsArrays, Refusal>> {
        let tree = wrl_syntax::parse(format!("#VRML V2.0 utf8\n{src}").into_bytes());
        let usage = Usage::of_tree(&tree);
        find_nodes(&tree, "IndexedFaceSet")
            .iter()
            .map(|f| extract_ifs(f, &usage))
            .collect()
    }

    #[test]
    fn reads_the_arrays_and_printed_precision() {
        let got = extract("Shape { geometry IndexedFaceSet { coord Coordinate { point [ 0 0 0, 1.25 0 0, 0 1 0 ] } coordIndex [ 0 1 2 -1 ] solid FALSE } }");
        let ifs = got[0].as_ref().unwrap();
        assert_eq!(
            ifs.points,
            vec![[0.0, 0.0, 0.0], [1.25, 0.0, 0.0], [0.0, 1.0, 0.0]]
        );
        assert_eq!(ifs.point_decimals, Some(2));
        assert_eq!(ifs.coord_index, vec![0, 1, 2, -1]);
        assert!(ifs.tex_points.is_none() && ifs.color_per_vertex);
    }

    #[test]
    fn refuses_what_cannot_be_coded_safely() {
        let reason = |src: &str| extract(src).pop().unwrap().unwrap_err().to_string();
        assert_eq!(
            reason("DEF C Coordinate { point [ 0 0 0 ] }\nShape { geometry IndexedFaceSet { coord USE C coordIndex [ 0 0 0 ] } }"),
            "its coord node is shared (USE)"
        );
        // The owner of a shared Coordinate reads, marked: the encoder keeps its vertex order
        // or refuses it (encode::meshes).
        let both = extract("Shape { geometry IndexedFaceSet { coord DEF C Coordinate { point [ 0 0 0 ] } } }\nShape { geometry IndexedFaceSet { coord USE C } }\n");
        assert_eq!(both[0].as_ref().unwrap().shared_coord.as_deref(), Some("C"));
        assert_eq!(
            both[1].as_ref().unwrap_err().to_string(),
            "its coord node is shared (USE)"
        );
        let routed = extract("DEF I CoordinateInterpolator { }\nShape { geometry IndexedFaceSet { coord DEF C Coordinate { point [ 0 0 0 ] } } }\nROUTE I.value_changed TO C.set_point");
        assert_eq!(
            routed[0].as_ref().unwrap().shared_coord.as_deref(),
            Some("C")
        );
        assert_eq!(
            reason("PROTO P [ field MFInt32 i [] ] { Shape { geometry IndexedFaceSet { coord Coordinate { } coordIndex IS i } } }"),
            "coordIndex is bound with IS inside a PROTO body"
        );
        assert_eq!(
            reason("Shape { geometry IndexedFaceSet { coordIndex [ 0 1 2 ] } }"),
            "it has no Coordinate node"
        );
        assert_eq!(
            reason("DEF F IndexedFaceSet { coord Coordinate { } }\nDEF S Script { eventOut MFInt32 o }\nROUTE S.o TO F.set_coordIndex"),
            "a ROUTE sends to its set_coordIndex"
        );
    }

    #[test]
    fn a_used_property_node_is_refused_even_when_an_index_refers_into_it() {
        // Coding would not reorder these values, but a coded node must hold its own nodes:
        // `decode` refuses a USE there.
        let mesh = |fields: &str| {
            format!("DEF K Color {{ color [ 1 0 0 ] }}\nDEF N Normal {{ vector [ 0 0 1 ] }}\nDEF T TextureCoordinate {{ point [ 0 0 ] }}\nShape {{ geometry IndexedFaceSet {{ coord Coordinate {{ point [ 0 0 0 1 0 0 0 1 0 ] }} coordIndex [ 0 1 2 ] {fields} }} }}")
        };
        for (fields, reason) in [
            (
                "color USE K colorIndex [ 0 0 0 ]",
                "its color node is shared (USE)",
            ),
            ("color USE K", "its color node is shared (USE)"),
            (
                "normal USE N normalIndex [ 0 0 0 ]",
                "its normal node is shared (USE)",
            ),
            (
                "texCoord USE T texCoordIndex [ 0 0 0 ]",
                "its texCoord node is shared (USE)",
            ),
        ] {
            let got = extract(&mesh(fields)).pop().unwrap();
            let err = got.expect_err(fields);
            assert_eq!((err.to_string().as_str(), err.code()), (reason, "shared"));
        }
    }

    #[test]
    fn the_owner_of_a_shared_color_is_coded_when_an_index_refers_into_it() {
        let src = "Shape { geometry IndexedFaceSet { coord Coordinate { point [ 0 0 0 1 0 0 0 1 0 ] } coordIndex [ 0 1 2 ] color DEF K Color { color [ 1 0 0 ] } colorIndex [ 0 0 0 ] } }\nShape { geometry IndexedFaceSet { coord Coordinate { point [ 0 0 0 1 0 0 0 1 0 ] } coordIndex [ 0 1 2 ] color USE K colorIndex [ 0 0 0 ] } }";
        let got = extract(src);
        assert_eq!(got[0].as_ref().unwrap().colors, Some(vec![[1.0, 0.0, 0.0]]));
        assert!(got[1].is_err());
        // Without an index the owner's colors would be permuted for the other user too.
        let src = src.replace(" colorIndex [ 0 0 0 ]", "");
        assert_eq!(
            extract(&src)[0].as_ref().unwrap_err().to_string(),
            "its color node 'K' is USE'd elsewhere or routed"
        );
    }
}
