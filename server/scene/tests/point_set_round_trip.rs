//! CodedPointSet (docs/coded-format.md §15) in whole scenes: the worked example, refusals with
//! their reasons, errors where they are, and every PointSet of the corpus coded and decoded
//! back in its order within the tolerance (or exactly, lossless), the rest of the file
//! unchanged.

mod support;

use wrl_scene::decode::decode_tree;
use wrl_scene::edit::apply_edits;
use wrl_scene::encode::{encode_tree, EncodeOptions, MeshFormat};
use wrl_scene::extract::{extract_point_set, find_nodes};
use wrl_scene::usage::Usage;
use wrl_syntax::{parse, Tree};

const STARS: &str = "#VRML V2.0 utf8
Shape {
  geometry DEF Stars PointSet {
    color Color { color [ 1 0 0, 0 1 0, 0 0 1, 1 1 1 ] }
    coord Coordinate { point [ 0 0 0, 1 0 0, 2 1 0, 3 1 0.5 ] }
  }
}
";

fn points(tree: &Tree) -> Vec<Option<Vec<[f64; 3]>>> {
    let usage = Usage::of_tree(tree);
    find_nodes(tree, "PointSet")
        .iter()
        .map(|f| extract_point_set(f, &usage).ok().map(|a| a.points))
        .collect()
}

#[test]
fn the_worked_example_of_the_spec() {
    let tree = parse(STARS.as_bytes().to_vec());
    let opts = EncodeOptions {
        pos_bits: Some(2),
        only_if_smaller: false,
        ..EncodeOptions::default()
    };
    let enc = encode_tree(&tree, &opts);
    let coded = String::from_utf8(apply_edits(tree.text(), &enc.edits)).unwrap();
    let body = &coded[coded.find("Shape").unwrap()..];
    assert_eq!(
        body,
        "Shape {
  geometry DEF Stars CodedPointSet {
    color Color { color [ 1 0 0, 0 1 0, 0 0 1, 1 1 1 ] }
    coord Coordinate { point [0.0 0.0 0.0] }
    version 3
    pos 1.0
    data \"YhMFEAAAAA\"
  }
}
"
    );
    let coded_tree = parse(coded.clone().into_bytes());
    assert_eq!(wrl_scene::check(&coded_tree), vec![]);
    let back = support::decode_text(&coded);
    assert_eq!(
        back,
        STARS.replace(
            "point [ 0 0 0, 1 0 0, 2 1 0, 3 1 0.5 ]",
            "point [0 0 0, 1 0 0, 2 1 0, 3 1 1]"
        )
    );
    // (0.5 rounds away from zero on the grid of step 1.) The declaration is gone with the
    // last coded node.
    assert!(!back.contains("PROTO"));
}

/// A file that already carries the CodedPointSet declaration, with its decoder, gets further
/// point sets coded (its Script reads the only version there is).
#[test]
fn a_coded_file_takes_more_point_sets() {
    let opts = EncodeOptions {
        only_if_smaller: false,
        ..EncodeOptions::default()
    };
    let tree = parse(STARS.as_bytes().to_vec());
    let once = apply_edits(tree.text(), &encode_tree(&tree, &opts).edits);
    let mut twice = String::from_utf8(once).unwrap();
    twice.push_str(&STARS["#VRML V2.0 utf8\n".len()..].replace("DEF Stars ", ""));
    let tree = parse(twice.into_bytes());
    let enc = encode_tree(&tree, &opts);
    // (The PointSet of the declaration's body is a candidate too, refused: it has no points.)
    let new = enc
        .nodes
        .iter()
        .rfind(|n| n.type_name == "PointSet")
        .unwrap();
    assert!(new.start as usize > tree.text().len() / 2);
    assert!(new.result.is_ok(), "{:?}", new.result);
    let text = String::from_utf8(apply_edits(tree.text(), &enc.edits)).unwrap();
    assert_eq!(text.matches("PROTO CodedPointSet").count(), 1, "{text}");
    assert_eq!(text.matches("CodedPointSet {").count(), 2, "{text}");
}

#[test]
fn refusals_say_why() {
    let reason = |src: &str, opts: &EncodeOptions| {
        let tree = parse(src.as_bytes().to_vec());
        let enc = encode_tree(tree_ref(&tree), opts);
        assert!(enc.edits.is_empty(), "{src}");
        enc.nodes
            .iter()
            .find(|n| n.type_name == "PointSet")
            .map(|n| n.result.clone().unwrap_err().to_string())
            .unwrap()
    };
    fn tree_ref(t: &Tree) -> &Tree {
        t
    }
    let all = EncodeOptions {
        only_if_smaller: false,
        ..EncodeOptions::default()
    };
    let shared = "#VRML V2.0 utf8\nShape { geometry PointSet { coord DEF C Coordinate { point [ 1 2 3, 4 5 6 ] } } }\nShape { geometry IndexedLineSet { coord USE C coordIndex [ 0 1 ] } }\n";
    assert!(reason(shared, &all).contains("'C' is USE'd elsewhere or routed"));
    let routed = "#VRML V2.0 utf8\nShape { geometry DEF P PointSet { coord Coordinate { point [ 1 2 3 ] } } }\nDEF S Script { eventOut SFNode c }\nROUTE S.c TO P.set_coord\n";
    assert!(reason(routed, &all).contains("a ROUTE sends to its set_coord"));
    let version_2 = EncodeOptions {
        format: MeshFormat::Version2,
        ..all.clone()
    };
    assert!(reason(STARS, &version_2).contains("format version 3 only"));
    let lossless = EncodeOptions {
        lossless: true,
        ..all.clone()
    };
    let digits = STARS.replace("3 1 0.5", "3 1 0.123456789");
    assert!(reason(&digits, &lossless).contains("more digits than a float holds"));
    // Small ones grow: the coded form has three more fields.
    assert!(reason(STARS, &EncodeOptions::default()).contains("would not make it smaller"));
}

#[test]
fn a_damaged_node_reports_where() {
    let tree = parse(STARS.as_bytes().to_vec());
    let opts = EncodeOptions {
        only_if_smaller: false,
        ..EncodeOptions::default()
    };
    let coded =
        String::from_utf8(apply_edits(tree.text(), &encode_tree(&tree, &opts).edits)).unwrap();
    // (The declaration before the node has fields of these names too.)
    let node = coded.find("DEF Stars").unwrap();
    let (head, body) = coded.split_at(node);
    let at = |s: &str| node + body.find(s).unwrap();
    let broken = |from: &str, to: &str| format!("{head}{}", body.replacen(from, to, 1));
    for (broken, at) in [
        (broken("data \"", "data \"="), at("data \"") + 6),
        (broken("\n    pos ", "\n    pos 0 #"), at("\n    pos ") + 5),
        (
            broken("point [0.0 0.0 0.0]", "point [0.0 0.0]"),
            at("coord Coordinate"),
        ),
    ] {
        let t = parse(broken.clone().into_bytes());
        let dec = decode_tree(&t);
        let p = dec.nodes[0].result.clone().unwrap_err();
        assert_eq!(p.start as usize, at, "{}: {broken}", p.message);
        assert!(dec.edits.is_empty(), "a node that does not decode stays");
        assert!(
            wrl_scene::check(&t)
                .iter()
                .any(|d| d.code == "coded-decode" && d.start == p.start),
            "{broken}"
        );
    }
}

/// Every PointSet of the coded categories: coded (or refused with a reason), the coded file
/// checks as cleanly as the original, and decoding gives back the points in their order within
/// the tolerance, or exactly under `--lossless`; the text around the point sets is unchanged.
#[test]
fn every_corpus_point_set_round_trips() {
    let Some(_) = wrl_corpus::corpus_for_test() else {
        return;
    };
    let mut coded = 0;
    let mut lossless_coded = 0;
    for (name, bytes) in support::coded_category_files() {
        let tree = parse(bytes);
        let before = points(&tree);
        if before.is_empty() || !wrl_scene::check(&tree).iter().all(|d| d.code != "syntax") {
            continue;
        }
        for lossless in [false, true] {
            let opts = EncodeOptions {
                interpolators: false,
                lossless,
                ..EncodeOptions::default()
            };
            let enc = encode_tree(&tree, &opts);
            let n = enc
                .nodes
                .iter()
                .filter(|n| n.type_name == "PointSet" && n.result.is_ok())
                .count();
            if lossless {
                lossless_coded += n;
            } else {
                coded += n;
            }
            for node in enc.nodes.iter().filter(|n| n.type_name == "PointSet") {
                if let Err(r) = &node.result {
                    assert!(
                        !r.to_string().is_empty(),
                        "{name}: a refusal without reason"
                    );
                }
            }
            let coded_tree = parse(apply_edits(tree.text(), &enc.edits));
            let errors = |t: &Tree| {
                wrl_scene::check(t)
                    .into_iter()
                    .filter(|d| d.severity == wrl_scene::Severity::Error)
                    .count()
            };
            assert!(
                errors(&coded_tree) <= errors(&tree),
                "{name}: coding added errors"
            );
            let dec = decode_tree(&coded_tree);
            assert!(
                dec.nodes.iter().all(|n| n.result.is_ok()),
                "{name}: {:?}",
                dec.nodes
            );
            let decoded = parse(apply_edits(coded_tree.text(), &dec.edits));
            let after = points(&decoded);
            assert_eq!(before.len(), after.len(), "{name}");
            let diagonal = wrl_scene::encode::scene_diagonal(&tree);
            for (b, a) in before.iter().zip(&after) {
                let (Some(b), Some(a)) = (b, a) else { continue };
                assert_eq!(b.len(), a.len(), "{name}: point count");
                for (p, q) in b.iter().zip(a) {
                    if lossless {
                        assert_eq!(p.map(|x| x as f32), q.map(|x| x as f32), "{name}");
                    } else {
                        let d = (0..3).map(|c| (p[c] - q[c]).powi(2)).sum::<f64>().sqrt();
                        let scale = p.iter().fold(1f64, |m, x| m.max(x.abs()));
                        assert!(
                            d <= opts.tolerance * diagonal * 1.001 + 1e-5 * scale,
                            "{name}: {p:?} came back as {q:?}"
                        );
                    }
                }
            }
            // Meshes are coded too (`--only meshes` codes both), so compare only the text
            // outside every node either kind of coding touched.
            let kept = |t: &Tree| {
                let mut spans: Vec<(usize, usize)> = ["PointSet", "IndexedFaceSet"]
                    .iter()
                    .flat_map(|ty| find_nodes(t, ty))
                    .map(|f| (f.node.0.start() as usize, f.node.0.end() as usize))
                    .collect();
                spans.sort();
                let mut out = Vec::new();
                let mut at = 0;
                for (s, e) in spans {
                    if s >= at {
                        out.push(t.text()[at..s].to_vec());
                        at = e;
                    }
                }
                out.push(t.text()[at..].to_vec());
                out
            };
            assert!(
                kept(&tree) == kept(&decoded),
                "{name}: text outside the coded nodes changed"
            );
        }
    }
    eprintln!("coded {coded} point sets, {lossless_coded} lossless");
    // animated/astrnmy.wrl alone holds six star fields of up to 1,666 points.
    assert!(coded >= 6, "{coded} point sets coded");
}
