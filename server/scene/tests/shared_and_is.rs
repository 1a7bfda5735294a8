//! Issue 13 §2.3: coded nodes that others see. A mesh or interpolator in a PROTO body, a USE'd
//! one, one whose fields or property nodes a ROUTE reaches, one with fields bound with IS: each
//! is either coded into a file that passes `wrlc check` and decodes to the same scene, or left
//! exactly as written with its reason.

mod support;

use wrl_scene::decode::decode_tree;
use wrl_scene::edit::apply_edits;
use wrl_scene::encode::encode_tree;
use wrl_scene::extract::{extract_ifs, extract_interpolator, find_nodes, Found};
use wrl_scene::usage::Usage;
use wrl_syntax::{parse, Tree};

const CUBE_POINTS: &str =
    "0 0 0, 0 0 1.5, 0 1.25 0, 0 1.25 1.5, 2 0 0, 2 0 1.5, 2 1.25 0, 2 1.25 1.5";
const CUBE_INDEX: &str = "0 1 3 2 -1 4 6 7 5 -1 0 4 5 1 -1 2 3 7 6 -1 0 2 6 4 -1 1 5 7 3 -1";
const KEYS: &str = "0 0.25 0.5 0.75 1";
const POSITIONS: &str = "0 0 0, 1 0 0, 1 1 0, 0 1 0, 0 0 0";
const ROTATIONS: &str = "0 1 0 0, 0 1 0 1.5, 0 1 0 3, 0 1 0 4.5, 0 1 0 6";

/// A plain IndexedFaceSet of the cube with `fields` after its arrays.
fn cube(def: &str, fields: &str) -> String {
    format!("{def}IndexedFaceSet {{ coord Coordinate {{ point [ {CUBE_POINTS} ] }} coordIndex [ {CUBE_INDEX} ] {fields}}}")
}

const TYPES: [&str; 3] = [
    "IndexedFaceSet",
    "PositionInterpolator",
    "OrientationInterpolator",
];

fn nodes(tree: &Tree) -> Vec<Found<'_>> {
    let mut all: Vec<Found<'_>> = TYPES.iter().flat_map(|t| find_nodes(tree, t)).collect();
    all.sort_by_key(|f| f.node.0.start());
    all
}

type F32s = Vec<u32>;

/// What a node means, independent of how the coder orders it: a mesh's faces as sorted cyclic
/// lists of f32 points (rotated to start at the smallest), an interpolator's keys and values
/// as f32; `None` when it does not read (then its text must be equal).
fn meaning(found: &Found<'_>, usage: &Usage) -> Option<(Vec<Vec<F32s>>, F32s)> {
    let bits = |x: f64| (x as f32 + 0.0).to_bits();
    match found.node.type_name()?.text() {
        b"IndexedFaceSet" => {
            let a = extract_ifs(found, usage).ok()?;
            let mut faces: Vec<Vec<F32s>> = a
                .coord_index
                .split(|&i| i < 0)
                .filter(|f| !f.is_empty())
                .map(|f| {
                    let mut face: Vec<F32s> = f
                        .iter()
                        .map(|&i| a.points[i as usize].iter().map(|&x| bits(x)).collect())
                        .collect();
                    let k = (0..face.len()).min_by_key(|&k| face[k].clone()).unwrap();
                    face.rotate_left(k);
                    face
                })
                .collect();
            faces.sort();
            Some((faces, Vec::new()))
        }
        _ => {
            let per = if found.node.type_name()?.text() == b"PositionInterpolator" {
                3
            } else {
                4
            };
            let a = extract_interpolator(found, usage, per).ok()?;
            let mut v: F32s = a.keys.iter().map(|k| bits(k.value)).collect();
            v.extend(a.values.iter().map(|&x| bits(x)));
            Some((Vec::new(), v))
        }
    }
}

/// The text between the nodes of [`TYPES`].
fn outside(tree: &Tree) -> Vec<Vec<u8>> {
    let text = tree.text();
    let mut out = Vec::new();
    let mut at = 0;
    for f in nodes(tree) {
        let (s, e) = (f.node.0.start() as usize, f.node.0.end() as usize);
        out.push(text[at..s].to_vec());
        at = e;
    }
    out.push(text[at..].to_vec());
    out
}

/// Encodes `src` losslessly (every node, however small), checks the coded file and decodes it;
/// asserts that the decoded scene is the original one; returns each candidate node's outcome
/// (`Ok(())` coded, `Err(code)` left as written). The same holds with every mesh in format
/// version 3 (its streams in `data`), with the same outcomes.
fn round_trip(src: &str) -> Vec<Result<(), &'static str>> {
    let version_3 = wrl_scene::encode::EncodeOptions {
        format: wrl_scene::encode::MeshFormat::Version3,
        ..support::lossless_everything()
    };
    let outcomes = round_trip_with(src, &support::lossless_everything());
    assert_eq!(round_trip_with(src, &version_3), outcomes, "version 3");
    outcomes
}

fn round_trip_with(
    src: &str,
    options: &wrl_scene::encode::EncodeOptions,
) -> Vec<Result<(), &'static str>> {
    let tree = parse(src.as_bytes().to_vec());
    let codes =
        |t: &Tree| -> Vec<&'static str> { wrl_scene::check(t).iter().map(|d| d.code).collect() };
    // Every case is a correct scene (an interpolator whose keyValue is bound with IS has
    // nothing to count in the PROTO body), and stays one after coding.
    let before = codes(&tree);
    assert!(before.is_empty(), "{before:?}");
    let enc = encode_tree(&tree, options);
    let coded = parse(apply_edits(tree.text(), &enc.edits));
    assert_eq!(codes(&coded), before, "{:?}", wrl_scene::check(&coded));
    if options.format == wrl_scene::encode::MeshFormat::Version3
        && enc
            .nodes
            .iter()
            .any(|n| n.result.is_ok() && n.type_name == "IndexedFaceSet")
    {
        let text = String::from_utf8_lossy(coded.text()).into_owned();
        // (A mesh that keeps its vertex order for a shared Coordinate stays in version 2.)
        assert!(
            text.contains("version 3") && text.contains(" data \"") || text.contains("order ["),
            "{text}"
        );
    }
    let dec = decode_tree(&coded);
    assert!(
        dec.nodes.iter().all(|n| n.result.is_ok()),
        "{:?}",
        dec.nodes
    );
    let back = parse(apply_edits(coded.text(), &dec.edits));
    assert_eq!(outside(&back), outside(&tree), "the text around the nodes");
    let (usage, back_usage) = (Usage::of_tree(&tree), Usage::of_tree(&back));
    let (a, b) = (nodes(&tree), nodes(&back));
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(&b) {
        match (meaning(x, &usage), meaning(y, &back_usage)) {
            (Some(m), Some(n)) => assert_eq!(m, n, "{}", String::from_utf8_lossy(x.node.0.text())),
            _ => assert_eq!(x.node.0.text(), y.node.0.text()),
        }
    }
    enc.nodes
        .iter()
        .map(|n| n.result.as_ref().map(|_| ()).map_err(|r| r.code()))
        .collect()
}

#[test]
fn a_coded_node_in_a_proto_body_or_a_field_default() {
    let src = format!(
        "#VRML V2.0 utf8
PROTO Thing [ eventIn SFFloat set_fraction field SFNode shape Shape {{ geometry {} }} ] {{
  Group {{ children [
    Shape {{ geometry {} }}
    DEF P PositionInterpolator {{ set_fraction IS set_fraction key [ {KEYS} ] keyValue [ {POSITIONS} ] }}
    OrientationInterpolator {{ key [ {KEYS} ] keyValue [ {ROTATIONS} ] }}
  ] }}
}}
Thing {{ }}
",
        cube("", ""),
        cube("", "solid FALSE ")
    );
    assert_eq!(round_trip(&src), [Ok(()), Ok(()), Ok(()), Ok(())]);
}

#[test]
fn a_used_coded_mesh_is_the_same_for_every_user() {
    let src = format!(
        "#VRML V2.0 utf8
Shape {{ geometry {} }}
Transform {{ translation 3 0 0 children Shape {{ geometry USE M }} }}
DEF P PositionInterpolator {{ key [ {KEYS} ] keyValue [ {POSITIONS} ] }}
Group {{ children [ USE P ] }}
",
        cube("DEF M ", "")
    );
    assert_eq!(round_trip(&src), [Ok(()), Ok(())]);
}

/// A ROUTE to an event of the mesh, or from it (the event would carry coded values), leaves the
/// mesh as it is; so does one to or from an interpolator's key or keyValue. A ROUTE to or from
/// the mesh's Coordinate is fine: the mesh keeps its vertex order (`order`, §7.1), and the
/// decoders, wrlc's and the browsers', write the points back into that Coordinate in that order.
/// Pass-through events are fine.
#[test]
fn routes_into_or_out_of_coded_arrays_leave_the_node_as_written() {
    let script = "DEF S Script { eventOut MFInt32 ci eventOut MFVec3f pts eventIn MFVec3f seen eventIn MFFloat keys url \"javascript:function initialize() {}\" }";
    let cases = [
        (
            format!("Shape {{ geometry {} }}\nROUTE S.ci TO M.set_coordIndex", cube("DEF M ", "")),
            Err("routed"),
        ),
        (
            format!(
                "Shape {{ geometry IndexedFaceSet {{ coord DEF C Coordinate {{ point [ {CUBE_POINTS} ] }} coordIndex [ {CUBE_INDEX} ] }} }}\nROUTE S.pts TO C.set_point"
            ),
            Ok(()),
        ),
        (
            format!(
                "Shape {{ geometry IndexedFaceSet {{ coord DEF C Coordinate {{ point [ {CUBE_POINTS} ] }} coordIndex [ {CUBE_INDEX} ] }} }}\nROUTE C.point_changed TO S.seen"
            ),
            Ok(()),
        ),
        (
            format!(
                "Shape {{ geometry {} }}\nShape {{ geometry DEF N IndexedFaceSet {{ }} }}\nROUTE M.coord_changed TO N.set_coord",
                cube("DEF M ", "")
            ),
            Err("routed"),
        ),
        (
            format!("DEF P PositionInterpolator {{ key [ {KEYS} ] keyValue [ {POSITIONS} ] }}\nROUTE P.keyValue_changed TO S.seen"),
            Err("routed"),
        ),
        (
            format!("DEF P PositionInterpolator {{ key [ {KEYS} ] keyValue [ {POSITIONS} ] }}\nROUTE P.key_changed TO S.keys"),
            Err("routed"),
        ),
        (
            format!("DEF P PositionInterpolator {{ key [ {KEYS} ] keyValue [ {POSITIONS} ] }}\nROUTE S.pts TO P.set_keyValue"),
            Err("routed"),
        ),
    ];
    for (body, code) in cases {
        let src = format!("#VRML V2.0 utf8\n{script}\n{body}\n");
        let outcomes = round_trip(&src);
        assert_eq!(outcomes[0], code, "{body}");
    }
    // Pass-through events: coded.
    let src = format!("#VRML V2.0 utf8\nDEF T Transform {{ }}\nDEF Z TimeSensor {{ }}\nDEF P PositionInterpolator {{ key [ {KEYS} ] keyValue [ {POSITIONS} ] }}\nROUTE Z.fraction_changed TO P.set_fraction\nROUTE P.value_changed TO T.set_translation\n");
    assert_eq!(round_trip(&src), [Ok(())]);
}

/// A field bound with IS in a PROTO body: the instance decides its value, which the coder
/// never sees; the node stays as written.
#[test]
fn fields_bound_with_is_leave_the_node_as_written() {
    let cases = [
        format!(
            "PROTO P [ field MFInt32 ci [ {CUBE_INDEX} ] ] {{ Shape {{ geometry IndexedFaceSet {{ coord Coordinate {{ point [ {CUBE_POINTS} ] }} coordIndex IS ci }} }} }}"
        ),
        format!(
            "PROTO P [ field MFVec3f pts [ {CUBE_POINTS} ] ] {{ Shape {{ geometry IndexedFaceSet {{ coord Coordinate {{ point IS pts }} coordIndex [ {CUBE_INDEX} ] }} }} }}"
        ),
        format!(
            "PROTO P [ field SFNode c NULL ] {{ Shape {{ geometry {} }} }}",
            cube("", "color IS c colorIndex [ 0 0 0 0 -1 0 0 0 0 -1 0 0 0 0 -1 0 0 0 0 -1 0 0 0 0 -1 0 0 0 0 -1 ] ")
        ),
        format!(
            "PROTO P [ field SFBool v TRUE field SFNode c NULL ] {{ Shape {{ geometry {} }} }}",
            cube("", "colorPerVertex IS v color IS c ")
        ),
        format!(
            "PROTO P [ field MFVec3f kv [ {POSITIONS} ] ] {{ PositionInterpolator {{ key [ {KEYS} ] keyValue IS kv }} }}"
        ),
        format!(
            "PROTO P [ exposedField MFFloat k [ {KEYS} ] ] {{ OrientationInterpolator {{ key IS k keyValue [ {ROTATIONS} ] }} }}"
        ),
    ];
    for body in cases {
        let src = format!("#VRML V2.0 utf8\n{body}\nP {{ }}\n");
        assert_eq!(round_trip(&src), [Err("bound-with-is")], "{body}");
    }
    // The rendering flags pass through the coded node as they are.
    let src = format!(
        "#VRML V2.0 utf8\nPROTO P [ field SFBool solid TRUE field SFFloat a 0.5 ] {{ Shape {{ geometry {} }} }}\nP {{ }}\n",
        cube("", "solid IS solid creaseAngle IS a ")
    );
    assert_eq!(round_trip(&src), [Ok(())]);
}

/// A per-vertex texCoord, color or normal bound with IS is left as written (`plain`,
/// docs/coded-format.md §7.2) and the mesh keeps its vertex order, so the values each instance
/// gives still belong to the same vertices; with any decoders (the browser decoders read
/// `order` and `plain` too).
#[test]
fn attributes_bound_with_is_stay_plain_in_the_kept_vertex_order() {
    let body = format!(
        "PROTO P [ exposedField SFNode t NULL field SFNode c NULL ] {{ Shape {{ geometry {} }} }}",
        cube("", "texCoord IS t color IS c ")
    );
    let instance = "P { t TextureCoordinate { point [ 0 0, 0 1, 1 0, 1 1, 0.5 0, 0.5 1, 0.25 0, 0.25 1 ] } c Color { color [ 1 0 0, 0 1 0, 0 0 1, 1 1 0, 1 0 1, 0 1 1, 1 1 1, 0 0 0 ] } }";
    let src = format!("#VRML V2.0 utf8\n{body}\n{instance}\n");
    // With the browser decoders embedded (the default).
    assert_eq!(round_trip(&src), [Ok(())]);
    for decoders in [
        wrl_scene::coded::protos::Decoders::Embed,
        wrl_scene::coded::protos::Decoders::None,
    ] {
        attributes_stay_plain_with(&src, decoders);
    }
}

fn attributes_stay_plain_with(src: &str, decoders: wrl_scene::coded::protos::Decoders) {
    let tree = parse(src.as_bytes().to_vec());
    let options = wrl_scene::encode::EncodeOptions {
        decoders,
        ..support::lossless_everything()
    };
    let enc = encode_tree(&tree, &options);
    assert!(enc.nodes[0].result.is_ok(), "{:?}", enc.nodes[0]);
    let coded_text = String::from_utf8(apply_edits(tree.text(), &enc.edits)).unwrap();
    assert!(
        coded_text.contains("plain [\"texCoord\" \"color\"]"),
        "{coded_text}"
    );
    assert!(coded_text.contains("texCoord IS t") && coded_text.contains("color IS c"));
    assert!(coded_text.contains("exposedField SFNode texCoord"));
    let coded = parse(coded_text.into_bytes());
    assert!(
        wrl_scene::check(&coded).is_empty(),
        "{:?}",
        wrl_scene::check(&coded)
    );
    let dec = decode_tree(&coded);
    assert!(
        dec.nodes.iter().all(|n| n.result.is_ok()),
        "{:?}",
        dec.nodes
    );
    let back = String::from_utf8(apply_edits(coded.text(), &dec.edits)).unwrap();
    // The decoded body is the original one: the points and indices in their own order (the
    // instance's per-vertex values index them), the IS bindings as written.
    let original = parse(src.as_bytes().to_vec());
    let decoded = parse(back.clone().into_bytes());
    assert_eq!(
        polygons_of_every_mesh(&decoded),
        polygons_of_every_mesh(&original)
    );
    let points_and_plain = |t: &Tree| {
        let f = &find_nodes(t, "IndexedFaceSet")[0];
        let text = |name: &str| f.node.field(name).map(|v| v.0.text().to_vec());
        (
            String::from_utf8_lossy(find_nodes(t, "Coordinate")[0].node.0.text()).replace(',', ""),
            text("texCoord"),
            text("color"),
            text("texCoordIndex"),
        )
    };
    let (p0, t0, c0, i0) = points_and_plain(&original);
    let (p1, t1, c1, i1) = points_and_plain(&decoded);
    let normal = |s: String| {
        s.split(|c: char| c.is_whitespace() || c == '[' || c == ']')
            .filter(|w| !w.is_empty())
            .collect::<Vec<_>>()
            .join(" ")
    };
    assert_eq!(normal(p1), normal(p0));
    assert_eq!((t1, c1, i1), (t0, c0, i0));
    assert!(!back.contains("plain") && !back.contains("order"), "{back}");
}

/// A DEF name in a PROTO body is its own: a ROUTE in the body reaches the body's node, not a
/// node of the same name outside, and the other way round.
#[test]
fn routes_reach_the_node_of_their_own_scope() {
    let script = "DEF S Script { eventOut MFInt32 ci url \"javascript:function initialize() {}\" }";
    let src = format!(
        "#VRML V2.0 utf8
PROTO P [ ] {{
  Group {{ children [
    {script}
    Shape {{ geometry {} }}
  ] }}
  ROUTE S.ci TO M.set_coordIndex
}}
Shape {{ geometry {} }}
P {{ }}
",
        cube("DEF M ", ""),
        cube("DEF M ", "")
    );
    assert_eq!(round_trip(&src), [Err("routed"), Ok(())]);
    let src = format!(
        "#VRML V2.0 utf8
PROTO P [ ] {{ Shape {{ geometry {} }} }}
{script}
Shape {{ geometry {} }}
ROUTE S.ci TO M.set_coordIndex
P {{ }}
",
        cube("DEF M ", ""),
        cube("DEF M ", "")
    );
    assert_eq!(round_trip(&src), [Ok(()), Err("routed")]);
}

/// The faces of every IndexedFaceSet of `tree` as point lists, reading a `coord USE` from the
/// Coordinate it names (which `extract_ifs` refuses to code).
fn polygons_of_every_mesh(tree: &Tree) -> Vec<Vec<Vec<[f32; 3]>>> {
    use wrl_scene::syntax_view::{NodeView, Value};
    let numbers = |n: &NodeView<'_>, field: &str| -> Vec<f64> {
        n.field(field)
            .and_then(|f| f.value())
            .map(|v| {
                let text = match v {
                    Value::NumArray(t) => t.text().to_vec(),
                    Value::Mf(t) | Value::Sf(t) => t.text().to_vec(),
                    _ => Vec::new(),
                };
                String::from_utf8_lossy(&text)
                    .split(|c: char| c.is_whitespace() || c == ',' || c == '[' || c == ']')
                    .filter(|w| !w.is_empty())
                    .map(|w| w.parse().unwrap())
                    .collect()
            })
            .unwrap_or_default()
    };
    let mut defined = std::collections::HashMap::new();
    for c in find_nodes(tree, "Coordinate") {
        if let Some(name) = c.node.def_name() {
            defined.insert(name.text().to_vec(), numbers(&c.node, "point"));
        }
    }
    find_nodes(tree, "IndexedFaceSet")
        .iter()
        .map(|f| {
            let points = match f.node.field("coord").and_then(|c| c.value()) {
                Some(Value::Node(n)) => numbers(&NodeView(n), "point"),
                Some(Value::Use(u)) => {
                    let name = u
                        .text()
                        .split(|b| b.is_ascii_whitespace())
                        .next_back()
                        .unwrap();
                    defined[name].clone()
                }
                _ => Vec::new(),
            };
            numbers(&f.node, "coordIndex")
                .split(|&i| i < 0.0)
                .filter(|face| !face.is_empty())
                .map(|face| {
                    let mut face: Vec<[f32; 3]> = face
                        .iter()
                        .map(|&i| std::array::from_fn(|k| points[3 * i as usize + k] as f32))
                        .collect();
                    let first = (0..face.len())
                        .min_by(|&a, &b| face[a].partial_cmp(&face[b]).unwrap())
                        .unwrap();
                    face.rotate_left(first);
                    face
                })
                .collect::<Vec<_>>()
        })
        .map(|mut faces| {
            faces.sort_by(|a, b| a.partial_cmp(b).unwrap());
            faces
        })
        .collect()
}

/// A Coordinate that another mesh USEs, or that a ROUTE fills, is coded in its own vertex order
/// (`order`, docs/coded-format.md §7.1) where no browser decoder travels with the file: every
/// mesh that reads its points, coded or not, has the same polygons after decoding.
#[test]
fn a_shared_or_routed_coordinate_keeps_its_vertex_order() {
    let other_faces = "0 2 6 4 -1 1 5 7 3 -1";
    let cases = [
        format!(
            "Shape {{ geometry IndexedFaceSet {{ coord DEF C Coordinate {{ point [ {CUBE_POINTS} ] }} coordIndex [ {CUBE_INDEX} ] }} }}\nShape {{ geometry IndexedFaceSet {{ coord USE C coordIndex [ {other_faces} ] }} }}"
        ),
        format!(
            "DEF I CoordinateInterpolator {{ key [ 0 1 ] keyValue [ {CUBE_POINTS}, {CUBE_POINTS} ] }}\nShape {{ geometry IndexedFaceSet {{ coord DEF C Coordinate {{ point [ {CUBE_POINTS} ] }} coordIndex [ {CUBE_INDEX} ] }} }}\nROUTE I.value_changed TO C.set_point"
        ),
    ];
    for body in cases {
        let src = format!("#VRML V2.0 utf8\n{body}\n");
        let tree = parse(src.as_bytes().to_vec());
        let options = wrl_scene::encode::EncodeOptions {
            decoders: wrl_scene::coded::protos::Decoders::None,
            ..support::lossless_everything()
        };
        let enc = encode_tree(&tree, &options);
        assert!(enc.nodes[0].result.is_ok(), "{body}: {:?}", enc.nodes[0]);
        let coded = parse(apply_edits(tree.text(), &enc.edits));
        assert!(
            String::from_utf8_lossy(coded.text()).contains("order"),
            "{body}"
        );
        assert!(wrl_scene::check(&coded).is_empty(), "{body}");
        let dec = decode_tree(&coded);
        assert!(dec.nodes.iter().all(|n| n.result.is_ok()), "{body}");
        let back = parse(apply_edits(coded.text(), &dec.edits));
        assert_eq!(
            polygons_of_every_mesh(&back),
            polygons_of_every_mesh(&tree),
            "{body}"
        );
        // The Coordinate's points come back in their own order: the interpolator's
        // keyValue and the other mesh's indices still fit them.
        let points = |t: &Tree| {
            let c = &find_nodes(t, "Coordinate")[0];
            String::from_utf8_lossy(c.node.field("point").unwrap().0.text())
                .split(|ch: char| !(ch.is_ascii_digit() || ch == '.' || ch == '-'))
                .filter(|w| !w.is_empty())
                .map(|w| w.parse::<f64>().unwrap())
                .collect::<Vec<_>>()
        };
        assert_eq!(points(&back), points(&tree), "{body}");
    }
}
