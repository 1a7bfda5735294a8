//! The scene's extent: the diagonal of the box around the positions of its plain nodes, of
//! which the coders' quantization steps are fractions (coded-format.md §11.5).
//!
//! A language server needs it for the first code action after every edit, and measuring it
//! means reading every Coordinate's numbers: 40-50 ms on a 3.2 MB KiCad model. What a
//! top-level statement adds to the box depends on its text alone, and so does a node's box,
//! so [`scene_diagonal_kept`] keeps the box of each statement by its green node from one
//! version to the next (an edit leaves the others' green nodes as they were), and inside a
//! statement that changed, the box of each node; it reads only the nodes an edit changed.

use std::collections::HashMap;
use std::sync::{Arc, Mutex};

use wrl_syntax::{GreenNode, SyntaxNode, Tree};

use crate::coded::kind::CodedKind;
use crate::syntax_view::NodeView;

/// The corners of a box, or `None` for nothing measured.
type Corners = Option<([f64; 3], [f64; 3])>;

/// Boxes by green node address, each green node pinned so that its address is not reused
/// while the box is kept.
type Boxes = HashMap<usize, (Arc<GreenNode>, Corners)>;

/// The boxes of the last version's statements, and of the nodes in the statements it read.
#[derive(Debug, Default)]
pub struct ExtentCache {
    kept: Mutex<(Boxes, Boxes)>,
}

/// The diagonal of the box around all Coordinate points and PositionInterpolator values of
/// plain nodes (transforms are not applied: the tolerance is a fraction of the scene's size,
/// not a promise in world units).
pub fn scene_diagonal(tree: &Tree) -> f64 {
    diagonal(tree.root().child_nodes().map(|stmt| {
        union(
            measured(stmt)
                .into_iter()
                .map(|(n, field)| corners(n, field)),
        )
    }))
}

/// [`scene_diagonal`], reading again only the statements and nodes that are not the very
/// ones `cache` kept from the last call; it keeps this call's for the next.
pub fn scene_diagonal_kept(tree: &Tree, cache: &ExtentCache) -> f64 {
    let mut kept = cache.kept.lock().unwrap_or_else(|e| e.into_inner());
    let (last_statements, last_nodes) = &mut *kept;
    let (mut statements, mut nodes) = (Boxes::new(), Boxes::new());
    let boxes: Vec<Corners> =
        tree.root()
            .child_nodes()
            .map(|stmt| {
                kept_box(stmt, &mut statements, last_statements, |stmt| {
                    union(measured(stmt).into_iter().map(|(n, field)| {
                        kept_box(n, &mut nodes, last_nodes, |n| corners(n, field))
                    }))
                })
            })
            .collect();
    *kept = (statements, nodes);
    diagonal(boxes.into_iter())
}

/// `n`'s box from `now` or `last` (moved into `now`), or measured and kept in `now`.
fn kept_box<'a>(
    n: SyntaxNode<'a>,
    now: &mut Boxes,
    last: &mut Boxes,
    measure: impl FnOnce(SyntaxNode<'a>) -> Corners,
) -> Corners {
    let green = n.green();
    let key = Arc::as_ptr(green) as usize;
    if let Some((_, b)) = now.get(&key) {
        return *b;
    }
    let b = match last.remove(&key) {
        Some((_, b)) => b,
        None => measure(n),
    };
    now.insert(key, (green.clone(), b));
    b
}

/// The nodes of the top-level statement `stmt` whose numbers make up the extent, with the
/// field that holds them: the Coordinates of plain meshes (a coded mesh's hold residuals, not
/// positions: a file coded in part, one node at a time from the editor or with `--only`, must
/// not measure them), and the PositionInterpolators.
fn measured(stmt: SyntaxNode<'_>) -> Vec<(SyntaxNode<'_>, &'static str)> {
    use crate::extract::find_nodes_of_statement;
    let mut coded_coords: Vec<u32> =
        find_nodes_of_statement(stmt, CodedKind::IndexedFaceSet.coded())
            .iter()
            .filter_map(|f| match f.node.field("coord").and_then(|c| c.value()) {
                Some(crate::syntax_view::Value::Node(n)) => Some(n.end()),
                _ => None,
            })
            .collect();
    coded_coords.sort_unstable();
    let mut out = Vec::new();
    for (ty, field) in [
        ("Coordinate", "point"),
        (CodedKind::PositionInterpolator.plain(), "keyValue"),
    ] {
        out.extend(
            find_nodes_of_statement(stmt, ty)
                .into_iter()
                .filter(|f| coded_coords.binary_search(&f.node.0.end()).is_err())
                .map(|f| (f.node.0, field)),
        );
    }
    out
}

/// The box around the triples of `n`'s `field`.
fn corners(n: SyntaxNode<'_>, field: &str) -> Corners {
    let v = NodeView(n).field(field)?.value()?;
    let numbers = crate::extract::floats_of(&v).ok()?;
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in numbers.values.chunks_exact(3) {
        for i in 0..3 {
            lo[i] = lo[i].min(p[i]);
            hi[i] = hi[i].max(p[i]);
        }
    }
    (lo[0] <= hi[0]).then_some((lo, hi))
}

/// The box around `boxes`.
fn union(boxes: impl Iterator<Item = Corners>) -> Corners {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for (l, h) in boxes.flatten() {
        for i in 0..3 {
            lo[i] = lo[i].min(l[i]);
            hi[i] = hi[i].max(h[i]);
        }
    }
    (lo[0] <= hi[0]).then_some((lo, hi))
}

fn diagonal(boxes: impl Iterator<Item = Corners>) -> f64 {
    match union(boxes) {
        Some((lo, hi)) => {
            ((hi[0] - lo[0]).powi(2) + (hi[1] - lo[1]).powi(2) + (hi[2] - lo[2]).powi(2)).sqrt()
        }
        None => 0.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_kept_extent_follows_edits_and_reads_only_what_changed() {
        let shape = |x: u32| {
            format!("Shape {{ geometry IndexedFaceSet {{ coord Coordinate {{ point [ 0 0 0, {x} 0 0, 0 1 0 ] }} coordIndex [ 0 1 2 -1 ] }} }}\n")
        };
        let mut text = String::from("#VRML V2.0 utf8\n");
        for _ in 0..50 {
            text.push_str(&shape(1));
        }
        let cache = ExtentCache::default();
        let mut tree = wrl_syntax::parse(text.into_bytes());
        assert_eq!(scene_diagonal_kept(&tree, &cache), scene_diagonal(&tree));
        // The last shape ten times taller, a space between two shapes, the shape back.
        for (from, to) in [
            (
                "0 1 0 ] } coordIndex [ 0 1 2 -1 ] } }\n",
                "0 10 0 ] } coordIndex [ 0 1 2 -1 ] } }\n",
            ),
            ("}\nShape", "}\n Shape"),
            ("0 10 0", "0 1 0"),
        ] {
            let text = tree.text();
            let at = text
                .windows(from.len())
                .rposition(|w| w == from.as_bytes())
                .expect("the text");
            let (e, t) = wrl_syntax::Edit::apply(text, at, at + from.len(), to.as_bytes());
            tree = wrl_syntax::reparse(&tree, &e, t).0;
            let fresh = scene_diagonal(&tree);
            assert_eq!(scene_diagonal_kept(&tree, &cache), fresh, "after {e:?}");
        }
        assert!((scene_diagonal(&tree) - 2f64.sqrt()).abs() < 1e-12);
        {
            let kept = cache.kept.lock().unwrap();
            assert_eq!(kept.0.len(), 51, "one box a statement, the header's empty");
            assert_eq!(
                kept.1.len(),
                1,
                "and of the Coordinate in the one read again"
            );
        }
        // Kept boxes are used, not read again: made up ones show through.
        for (_, b) in cache.kept.lock().unwrap().0.values_mut() {
            *b = Some(([0.0; 3], [100.0, 0.0, 0.0]));
        }
        assert_eq!(scene_diagonal_kept(&tree, &cache), 100.0);
    }
}
