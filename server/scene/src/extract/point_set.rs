//! The points of one PointSet, or the reason it cannot be coded safely
//! (docs/coded-format.md §15.4).

use super::numbers::floats;
use super::{has_kind, Found, Refusal};
use crate::syntax_view::{NodeView, Value};
use crate::usage::Usage;
use wrl_syntax::{NodeKind, TokenKind};

/// What the point coder needs from a PointSet.
#[derive(Clone, Debug)]
pub struct PointSetArrays<'a> {
    pub points: Vec<[f64; 3]>,
    /// Most printed decimals of any coordinate; `None` with exponents.
    pub decimals: Option<u32>,
    /// The Coordinate node, whose `point` the coded node rewrites.
    pub coordinate: NodeView<'a>,
}

/// Reads a PointSet for coding. Only `coord` is coded; `color` passes through as written
/// (a Color node, a USE, NULL, or IS in a PROTO body), since the points keep their order.
pub fn extract_point_set<'a>(
    found: &Found<'a>,
    usage: &Usage,
) -> Result<PointSetArrays<'a>, Refusal> {
    let view = found.node;
    if has_kind(view.0, NodeKind::Error) {
        return Err(Refusal::SyntaxErrors);
    }
    for f in view.fields() {
        match f.name().map(|n| n.text()) {
            Some(b"color") => {}
            Some(b"coord") if found.in_proto && has_kind(f.0, NodeKind::Is) => {
                return Err(Refusal::BoundWithIs {
                    fields: Some("coord".into()),
                })
            }
            Some(b"coord") => {}
            other => {
                return Err(Refusal::UnholdableField {
                    name: other.map_or_else(String::new, |n| String::from_utf8_lossy(n).into()),
                })
            }
        }
    }
    if let Some(u) = usage.node(view.0.start()) {
        // `coord` is an exposedField of PointSet and a field of the coded node: events into
        // it would replace the points, events out of it would send the anchor alone.
        if let Some(e) = u
            .routed_in
            .iter()
            .find(|e| matches!(e.as_str(), "coord" | "set_coord"))
        {
            return Err(Refusal::RoutedTo { event: e.clone() });
        }
        if let Some(e) = u
            .routed_out
            .iter()
            .find(|e| matches!(e.as_str(), "coord" | "coord_changed"))
        {
            return Err(Refusal::RoutedFrom { event: e.clone() });
        }
    }
    let coordinate = match view.field("coord").and_then(|f| f.value()) {
        None => return Err(Refusal::NoCoordinate),
        Some(Value::Node(n)) => NodeView(n),
        Some(Value::Use(_)) => {
            return Err(Refusal::SharedByUse {
                field: "coord".into(),
            })
        }
        Some(Value::Sf(n))
            if n.significant_tokens()
                .any(|t| t.kind() == TokenKind::KwNull) =>
        {
            return Err(Refusal::NoCoordinate)
        }
        Some(_) => {
            return Err(Refusal::NotANode {
                field: "coord".into(),
            })
        }
    };
    if coordinate
        .type_name()
        .is_none_or(|t| t.text() != b"Coordinate")
    {
        return Err(Refusal::NotANode {
            field: "coord".into(),
        });
    }
    // Whatever else names the Coordinate would see the anchor alone.
    if usage.is_shared_or_routed(coordinate.0.start()) {
        return Err(Refusal::SharedOrRouted {
            field: "coord".into(),
            name: usage
                .node(coordinate.0.start())
                .map(|u| u.name.clone())
                .unwrap_or_default(),
        });
    }
    if let Some(other) = coordinate
        .fields()
        .find(|f| f.name().is_none_or(|n| n.text() != b"point"))
    {
        return Err(Refusal::UnholdableField {
            name: format!(
                "coord.{}",
                other
                    .name()
                    .map_or_else(String::new, |n| n.text_lossy().into())
            ),
        });
    }
    let numbers = match coordinate.field("point").and_then(|f| f.value()) {
        None => return Err(Refusal::NoPoints),
        Some(Value::Is(_)) => {
            return Err(Refusal::ArrayBoundWithIs {
                field: "coord".into(),
                array: "point".into(),
            })
        }
        Some(v) => floats(&v).map_err(|e| Refusal::BadNumbers {
            field: "coord.point".into(),
            message: e.message,
        })?,
    };
    if numbers.values.is_empty() {
        return Err(Refusal::NoPoints);
    }
    if !numbers.values.len().is_multiple_of(3) {
        return Err(Refusal::NotAMultiple {
            what: "coord.point",
            count: numbers.values.len(),
            per: 3,
        });
    }
    Ok(PointSetArrays {
        points: numbers
            .values
            .chunks_exact(3)
            .map(|c| [c[0], c[1], c[2]])
            .collect(),
        decimals: numbers.decimals,
        coordinate,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::extract::find_nodes;

    fn extract(src: &str) -> Result<Vec<[f64; 3]>, String> {
        let tree = wrl_syntax::parse(format!("#VRML V2.0 utf8\n{src}").into_bytes());
        let usage = Usage::of_tree(&tree);
        let found = find_nodes(&tree, "PointSet");
        extract_point_set(&found[0], &usage)
            .map(|a| a.points)
            .map_err(|e| e.to_string())
    }

    #[test]
    fn reads_the_points_and_lets_colour_pass() {
        assert_eq!(
            extract("Shape { geometry PointSet { color Color { color [ 1 0 0, 0 1 0 ] } coord Coordinate { point [ 1 2 3, 4 5 6 ] } } }"),
            Ok(vec![[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]])
        );
    }

    #[test]
    fn refuses_what_it_cannot_code_safely() {
        let cases = [
            ("Shape { geometry PointSet { } }", "it has no Coordinate node"),
            ("Shape { geometry PointSet { coord Coordinate { } } }", "no points"),
            ("Shape { geometry PointSet { coord Coordinate { point [ 1 2 ] } } }", "not a multiple of 3"),
            ("Shape { geometry PointSet { coord DEF C Coordinate { point [ 1 2 3 ] } } }\nShape { geometry PointSet { coord USE C } }", "'C' is USE'd elsewhere"),
            ("Shape { geometry DEF P PointSet { coord Coordinate { point [ 1 2 3 ] } } }\nDEF Q PointSet { }\nROUTE Q.coord_changed TO P.set_coord", "a ROUTE sends to its set_coord"),
            ("PROTO X [ field SFNode c NULL ] { Shape { geometry PointSet { coord IS c } } }", "coord is bound with IS"),
        ];
        for (src, want) in cases {
            let got = extract(src).unwrap_err();
            assert!(got.contains(want), "{src}: {got}");
        }
    }
}
