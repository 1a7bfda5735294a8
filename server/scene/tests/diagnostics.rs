//! Each diagnostic code on the smallest scene that shows it, with its position; and the
//! same scenes corrected report nothing.

use wrl_scene::{check, Severity};
use wrl_syntax::{parse, LineIndex};

/// (code, line, column) of every error and warning of `body` under a VRML97 header.
fn diags(body: &str) -> Vec<(&'static str, u32, u32)> {
    let text = format!("#VRML V2.0 utf8\n{body}");
    let tree = parse(text.into_bytes());
    let index = LineIndex::new(tree.text());
    check(&tree)
        .into_iter()
        .filter(|d| d.severity != Severity::Info)
        .map(|d| {
            let (l, c) = index.line_col(tree.text(), d.start);
            (d.code, l, c)
        })
        .collect()
}

#[track_caller]
fn expect(body: &str, want: &[(&'static str, u32, u32)]) {
    assert_eq!(diags(body), want, "for {body:?}");
}

#[test]
fn node_and_field_names() {
    expect("Tranform { }\n", &[("unknown-node", 2, 1)]);
    expect(
        "Transform { trnaslation 1 2 3 }\n",
        &[("unknown-field", 2, 13)],
    );
    expect("Transform { translation 1 2 3 }\n", &[]);
    let d = check(&parse(
        b"#VRML V2.0 utf8\nShape { apperance Appearance {} }\n".to_vec(),
    ));
    assert_eq!(d[0].suggestion.as_deref(), Some("appearance"));
    assert!(
        d[0].message.contains("did you mean 'appearance'?"),
        "{}",
        d[0].message
    );
}

#[test]
fn value_types_and_counts() {
    expect("Transform { translation 1 2 }\n", &[("value-count", 2, 25)]);
    expect("Switch { whichChoice 1 2 3 }\n", &[("value-count", 2, 22)]);
    expect("Switch { whichChoice 1.5 }\n", &[("field-type", 2, 22)]);
    expect(
        "Shape { geometry Box { size \"big\" } }\n",
        &[("field-type", 2, 29)],
    );
    expect(
        "Coordinate { point [ 1 2 3 4 ] }\n",
        &[("node-context", 2, 1), ("value-count", 2, 20)],
    );
    expect(
        "Shape { geometry IndexedFaceSet { coordIndex [ 0 1 2.5 ] } }\n",
        &[("field-type", 2, 52)],
    );
    expect(
        "Coordinate { point [ 1 2 3.0f ] }\n",
        &[("node-context", 2, 1), ("syntax", 2, 26)],
    );
    // X3D gives Box a `solid` field: a warning in a VRML97 file; a name that exists nowhere is
    // an error.
    expect(
        "Shape { geometry Box { solid TRUE } }\n",
        &[("x3d-in-vrml97", 2, 24)],
    );
    expect(
        "Shape { geometry Box { sizes 1 1 1 } }\n",
        &[("unknown-field", 2, 24)],
    );
    expect(
        "Shape { appearance Appearance { texture PixelTexture { image 2 1 1 0 0 0 } } }\n",
        &[("value-count", 2, 62)],
    );
    expect(
        "Shape { appearance Appearance { texture PixelTexture { image 2 1 1 0 255 } } }\n",
        &[],
    );
}

#[test]
fn events_given_values() {
    expect(
        "Group { addChildren [ Group {} ] }\n",
        &[("event-value", 2, 9)],
    );
    expect("TimeSensor { isActive TRUE }\n", &[("event-value", 2, 14)]);
}

#[test]
fn def_use_and_scopes() {
    expect("Group { children USE A }\n", &[("use-undefined", 2, 22)]);
    expect("DEF A Group { }\nGroup { children USE A }\n", &[]);
    expect(
        "DEF A Group { }\nPROTO P [ ] { Group { children USE A } }\n",
        &[("use-undefined", 3, 36)],
    );
    expect(
        "DEF A Group { }\nDEF A Group { }\n",
        &[("def-duplicate", 3, 5)],
    );
}

#[test]
fn routes() {
    let scene = "DEF T TimeSensor { }\nDEF P PositionInterpolator { }\nDEF X Transform { }\n";
    expect(&format!("{scene}ROUTE T.fraction_changed TO P.set_fraction\nROUTE P.value_changed TO X.set_translation\n"), &[]);
    expect(
        &format!("{scene}ROUTE Q.fraction_changed TO P.set_fraction\n"),
        &[("route-unknown-node", 5, 7)],
    );
    expect(
        &format!("{scene}ROUTE T.fractoin_changed TO P.set_fraction\n"),
        &[("route-unknown-event", 5, 9)],
    );
    expect(
        &format!("{scene}ROUTE T.fraction_changed TO X.set_translation\n"),
        &[("route-type", 5, 1)],
    );
    expect(
        &format!("{scene}ROUTE P.set_fraction TO X.set_translation\n"),
        &[("route-direction", 5, 9)],
    );
}

#[test]
fn node_context() {
    expect("Appearance { }\n", &[("node-context", 2, 1)]);
    expect(
        "Shape { geometry Material { } }\n",
        &[("node-context", 2, 18)],
    );
    expect(
        "DEF M Material { }\nShape { appearance Appearance { material USE M } }\n",
        &[("node-context", 2, 7)],
    );
    expect("PROTO G [ ] { Box { } }\nShape { geometry G { } }\n", &[]);
    expect(
        "PROTO G [ ] { Box { } }\nG { }\n",
        &[("node-context", 3, 1)],
    );
}

#[test]
fn indexed_face_sets() {
    let coord = "coord Coordinate { point [ 0 0 0, 1 0 0, 1 1 0, 0 1 0 ] }";
    expect(
        &format!("Shape {{ geometry IndexedFaceSet {{ {coord} coordIndex [ 0 1 2 3 -1 ] }} }}\n"),
        &[],
    );
    expect(
        &format!("Shape {{ geometry IndexedFaceSet {{ {coord} coordIndex [ 0 1 4 -1 ] }} }}\n"),
        &[("index-range", 2, 110)],
    );
    expect(
        &format!(
            "Shape {{ geometry IndexedFaceSet {{ {coord} coordIndex [ 0 1 1 -1 0 1 2 ] }} }}\n"
        ),
        &[("face-degenerate", 2, 106)],
    );
    expect(
        &format!("Shape {{ geometry IndexedFaceSet {{ {coord} coordIndex [ 0 1 2 -1 ] texCoord TextureCoordinate {{ point [ 0 0 1 0 1 1 ] }} texCoordIndex [ 0 1 -1 ] }} }}\n"),
        &[("index-structure", 2, 170)],
    );
    expect(
        &format!("Shape {{ geometry IndexedFaceSet {{ {coord} coordIndex [ 0 1 2 -1 ] color Color {{ color [ 1 0 0 ] }} colorPerVertex FALSE colorIndex [ 1 ] }} }}\n"),
        &[("index-range", 2, 183)],
    );
    expect(
        &format!("Shape {{ geometry IndexedFaceSet {{ {coord} coordIndex [ 0 1 2 -1 ] normal Normal {{ vector [ 0 0 1 ] }} }} }}\n"),
        &[("index-range", 2, 117)],
    );
}

#[test]
fn indexed_line_sets_and_point_sets() {
    let coord = "coord Coordinate { point [ 0 0 0, 1 0 0, 1 1 0 ] }";
    let lines =
        |fields: &str| format!("Shape {{ geometry IndexedLineSet {{ {coord} {fields} }} }}\n");
    expect(&lines("coordIndex [ 0 1 2 -1 2 0 ]"), &[]);
    // Column 103 is the 3; -2 is out of range too, and counted in the same message.
    expect(
        &lines("coordIndex [ 0 1 3 -1 -2 0 ]"),
        &[("index-range", 2, 103)],
    );
    expect(
        &lines("coordIndex [ 0 1 2 ] color Color { color [ 1 0 0, 0 1 0 ] } colorIndex [ 0 1 2 ]"),
        &[("index-range", 2, 163)],
    );
    // One colour per vertex without colorIndex: vertex 2 has none.
    expect(
        &lines("coordIndex [ 0 1 2 ] color Color { color [ 1 0 0, 0 1 0 ] }"),
        &[("index-range", 2, 107)],
    );
    // One colour per polyline.
    expect(
        &lines(
            "coordIndex [ 0 1 -1 1 2 ] colorPerVertex FALSE color Color { color [ 1 0 0, 0 1 0 ] }",
        ),
        &[],
    );
    let points = |colors: &str| {
        format!(
            "Shape {{ geometry PointSet {{ {coord} color Color {{ color [ {colors} ] }} }} }}\n"
        )
    };
    expect(&points("1 0 0, 0 1 0, 0 0 1"), &[]);
    expect(&points("1 0 0, 0 1 0"), &[("index-range", 2, 80)]);
}

#[test]
fn grids_and_extrusions() {
    expect(
        "Shape { geometry ElevationGrid { xDimension 2 zDimension 2 height [ 0 0 0 0 ] } }\n",
        &[],
    );
    expect(
        "Shape { geometry ElevationGrid { xDimension 2 zDimension 2 height [ 0 0 0 ] } }\n",
        &[("grid-height-count", 2, 67)],
    );
    expect(
        "Shape { geometry ElevationGrid { xDimension 2 zDimension -1 } }\n",
        &[("grid-size", 2, 58)],
    );
    expect(
        "Shape { geometry ElevationGrid { xDimension 2 zDimension 2 height [ 0 0 0 0 ] colorPerVertex FALSE color Color { color [ ] } } }\n",
        &[],
    );
    expect(
        "Shape { geometry ElevationGrid { xDimension 2 zDimension 2 height [ 0 0 0 0 ] color Color { color [ 1 0 0 ] } } }\n",
        &[("grid-property-count", 2, 79)],
    );
    expect(
        "Shape { geometry Extrusion { spine [ 0 0 0, 0 1 0, 0 2 0 ] scale [ 1 1, 2 2, 1 1 ] } }\n",
        &[],
    );
    expect(
        "Shape { geometry Extrusion { spine [ 0 0 0, 0 1 0, 0 2 0 ] orientation [ 0 1 0 0, 0 1 0 1 ] } }\n",
        &[("extrusion-count", 2, 72)],
    );
    expect(
        "Shape { geometry Extrusion { crossSection [ 0 0 ] } }\n",
        &[("extrusion-points", 2, 43)],
    );
}

#[test]
fn use_cycles() {
    expect("DEF A Group { }\nGroup { children USE A }\n", &[]);
    expect(
        "DEF A Group { children Transform { children USE A } }\n",
        &[("use-cycle", 2, 45)],
    );
}

#[test]
fn proto_names() {
    expect(
        "PROTO P [ ] { Group { } }\nEXTERNPROTO Q [ ] \"q.wrl\"\n",
        &[],
    );
    expect(
        "PROTO P [ ] { Group { } }\nEXTERNPROTO P [ ] \"p.wrl\"\n",
        &[("proto-duplicate", 3, 13)],
    );
}

#[test]
fn interpolators() {
    expect(
        "PositionInterpolator { key [ 0 1 ] keyValue [ 0 0 0 ] }\n",
        &[("key-count", 2, 45)],
    );
    // Bound with IS, the values come from each instance: nothing to count in the body; the
    // keys written there are still checked for their order.
    expect(
        "PROTO Mover [ field MFVec3f path [ ] ] { PositionInterpolator { key [ 0 0.5 1 ] keyValue IS path } }\n",
        &[],
    );
    expect(
        "PROTO Mover [ field MFVec3f path [ ] ] { PositionInterpolator { key [ 0 1 0.5 ] keyValue IS path } }\n",
        &[("key-order", 2, 75)],
    );
    // ... and counted at each instance: its own value, or the interface field's default.
    let mover = "PROTO Mover [ field MFVec3f path [ 0 0 0, 1 1 1, 2 2 2 ] field MFFloat k [ 0 1 ] ] { PositionInterpolator { key [ 0 0.5 1 ] keyValue IS path } ScalarInterpolator { key IS k keyValue [ 1 2 ] } }\n";
    expect(
        &format!("{mover}Mover {{ }}\nMover {{ path [ 0 0 0, 1 1 1, 2 2 2 ] }}\n"),
        &[],
    );
    expect(
        &format!("{mover}Mover {{ path [ 0 0 0, 1 1 1 ] }}\n"),
        &[("key-count", 3, 14)],
    );
    expect(
        &format!("{mover}Mover {{ k [ 0 0.5 1 ] }}\n"),
        &[("key-count", 3, 11)],
    );
    let d = check(&parse(
        format!("#VRML V2.0 utf8\n{mover}Mover {{ path [ 0 0 0 ] }}\n").into_bytes(),
    ));
    assert_eq!(
        d[0].message,
        "PositionInterpolator has 3 keys and 1 keyValues; there must be one per key (from this instance of Mover)"
    );
    // An instance inside another PROTO passes its own interface on: counted where that one is
    // used, not here.
    expect(
        &format!("{mover}PROTO Outer [ field MFVec3f p [ ] ] {{ Mover {{ path IS p }} }}\n"),
        &[],
    );
    expect(
        "OrientationInterpolator { key [ 0 0.5 1 ] keyValue [ 0 1 0 0, 0 1 0 1, 0 1 0 2 ] }\n",
        &[],
    );
    expect(
        "ScalarInterpolator { key [ 0 0.6 0.5 ] keyValue [ 1 2 3 ] }\n",
        &[("key-order", 2, 34)],
    );
    // Equal keys make a step; only the first key that decreases is reported.
    expect(
        "ScalarInterpolator { key [ 0 0.5 0.5 1 ] keyValue [ 1 2 3 4 ] }\n",
        &[],
    );
    expect(
        "ScalarInterpolator { key [ 0 1 0.5 0.2 ] keyValue [ 1 2 3 4 ] }\n",
        &[("key-order", 2, 32)],
    );
    expect(
        "CoordinateInterpolator { key [ 0 1 ] keyValue [ 0 0 0 1 1 1 2 2 2 3 3 3 ] }\n",
        &[],
    );
}

#[test]
fn protos_and_is() {
    expect("Group { children IS x }\n", &[("is-outside-proto", 2, 18)]);
    expect(
        "PROTO P [ field SFBool b TRUE ] { Group { children IS b } }\n",
        &[("is-mismatch", 2, 55)],
    );
    expect(
        "PROTO P [ field MFNode c [] ] { Group { children IS c } }\nP { c [ Group {} ] }\n",
        &[],
    );
    expect(
        "PROTO P [ field MFNode c [] ] { Group { children IS c } }\nP { c [ Material {} ] }\n",
        &[("node-context", 3, 9)],
    );
    expect(
        "PROTO P [ field SFBool b TRUE field SFBool b FALSE ] { Group { } }\n",
        &[("interface-conflict", 2, 44)],
    );
    expect("PROTO P [ ] { P { } }\n", &[("proto-recursive", 2, 15)]);
    expect(
        "DEF S Script { exposedField SFBool x TRUE }\n",
        &[("exposedfield-in-script", 2, 16)],
    );
    expect("DEF S Script { field SFNode me USE S eventIn SFBool go eventOut SFBool done }\nROUTE S.done TO S.go\n", &[]);
    // A Script restating its url's own events (animated/ICTS_index__2.wrl does) is a warning;
    // the same names with another type or direction clash.
    expect(
        "DEF S Script { eventOut MFString url_changed eventIn MFString set_url }\nDEF I Inline { }\nROUTE S.url_changed TO I.set_url\n",
        &[("script-builtin-event", 2, 34), ("script-builtin-event", 2, 63)],
    );
    expect(
        "DEF S Script { eventOut SFString url_changed eventOut MFString set_url }\n",
        &[("interface-conflict", 2, 34), ("interface-conflict", 2, 64)],
    );
}

#[test]
fn headers() {
    let header = |text: &str| {
        let tree = parse(text.as_bytes().to_vec());
        check(&tree)
            .into_iter()
            .map(|d| (d.code, d.severity))
            .collect::<Vec<_>>()
    };
    assert_eq!(header("#VRML V2.0 utf8 made by hand\n"), vec![]);
    assert_eq!(header("\u{feff}#VRML V2.0 utf8\n"), vec![]);
    assert_eq!(header("#X3D V3.2 utf8\nPROFILE Immersive\n"), vec![]);
    assert_eq!(
        header("#VRML V2.0 utf8\nPROFILE Immersive\n"),
        vec![("x3d-in-vrml97", Severity::Warning)]
    );
    assert_eq!(
        header("# VRML V2.0 utf8\n"),
        vec![("header-bad", Severity::Error)]
    );
    assert_eq!(
        header("#VRML V2.0 latin1\n"),
        vec![("header-bad", Severity::Error)]
    );
    assert_eq!(
        header("#VRML V2.0\n"),
        vec![("header-bad", Severity::Warning)]
    );
    assert_eq!(
        header("#VRML V1.0 ascii\nSeparator { }\n"),
        vec![("unsupported-version", Severity::Error)]
    );
    assert_eq!(
        header("Shape { }\n"),
        vec![("header-missing", Severity::Error)]
    );
}

#[test]
fn deep_nesting_is_checked_without_overflowing_the_stack() {
    let depth = 5_000;
    let mut body = String::new();
    for _ in 0..depth {
        body.push_str("Transform { children [ ");
    }
    for _ in 0..depth {
        body.push_str("] } ");
    }
    let found = diags(&body);
    assert_eq!(
        found.iter().filter(|d| d.0 == "syntax").count(),
        1,
        "one error at the nesting limit"
    );
}

#[test]
fn coded_nodes_are_known_without_their_declarations() {
    expect("Shape { geometry CodedIndexedFaceSet { coord Coordinate { point [ 0 1 0 -1 0 0 0 -1 0 0 0 -1 1 0 0 0 1 0 -1 0 0 1.0 0.0 1.0 ] } coordIndex [ 2 1 1 4 1 1 4 1 4 1 4 4 4 ] pos 1.0 } }\n", &[]);
    // What `decode` refuses, `check` reports too.
    expect("Shape { geometry CodedIndexedFaceSet { coord Coordinate { point [ 0 0 0 1.0 0.0 1.0 ] } coordIndex [ 3 1 ] pos 1.0 } }\n", &[("coded-decode", 2, 102)]);
    expect("DEF P CodedPositionInterpolator { key [ 0.0 1.0 ] ks 1 keyValue [ 0 0 0 1 1 1 ] pos 0.5 }\nDEF T Transform { }\nROUTE P.value_changed TO T.set_translation\n", &[]);
    expect(
        "Shape { geometry CodedIndexedFaceSet { coordIndx [ 3 1 ] } }\n",
        &[("unknown-field", 2, 40)],
    );
    expect(
        "CodedIndexedFaceSet { }\n",
        &[("node-context", 2, 1), ("coded-decode", 2, 1)],
    );
}
