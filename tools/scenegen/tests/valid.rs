//! Every generated scene parses with no syntax errors and prints back byte for byte.

use wrl_syntax::{numbers, parse, NodeKind, SyntaxNode, TokenKind};

fn assert_clean(name: &str, bytes: &[u8]) {
    assert!(
        bytes.starts_with(b"#VRML V2.0 utf8\n"),
        "{name}: missing VRML97 header"
    );
    let tree = parse(bytes.to_vec());
    let errors = tree.errors();
    assert!(
        errors.is_empty(),
        "{name}: {} syntax errors, first: {:?}",
        errors.len(),
        errors.first()
    );
    assert!(tree.print() == bytes, "{name}: does not print back");
    let before = IFS_SEEN.load(std::sync::atomic::Ordering::Relaxed);
    check_ifs(tree.root());
    assert!(
        IFS_SEEN.load(std::sync::atomic::Ordering::Relaxed) > before,
        "{name}: no IndexedFaceSet checked"
    );
}

/// The name token of a field node.
fn field_name<'a>(field: SyntaxNode<'a>) -> Option<&'a [u8]> {
    field.first_token_of(TokenKind::Ident).map(|t| t.text())
}

/// The NumArray value of the field `name` in a node body, parsed as floats.
fn array_of(body: SyntaxNode<'_>, name: &[u8]) -> Option<Vec<f64>> {
    let field = body
        .child_nodes()
        .find(|f| f.kind() == NodeKind::Field && field_name(*f) == Some(name))?;
    let tok = field.first_token_of(TokenKind::NumArray)?;
    let values = numbers::floats(tok.text()).expect("numbers");
    assert_eq!(
        values.len() as u32,
        tok.array_info().count,
        "scan count agrees with the numbers"
    );
    Some(values)
}

/// The body of the node value of field `name`.
fn node_body<'a>(body: SyntaxNode<'a>, name: &[u8]) -> Option<SyntaxNode<'a>> {
    let field = body
        .child_nodes()
        .find(|f| f.kind() == NodeKind::Field && field_name(*f) == Some(name))?;
    field
        .first_child_of(NodeKind::Node)?
        .first_child_of(NodeKind::Body)
}

/// The type name of a node (the last name before the body, after any `DEF name`).
fn node_type<'a>(node: SyntaxNode<'a>) -> Option<&'a [u8]> {
    node.significant_tokens()
        .filter(|t| t.kind() == TokenKind::Ident)
        .last()
        .map(|t| t.text())
}

static IFS_SEEN: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

/// Every IndexedFaceSet's indices are in range of its coordinates and texture coordinates.
fn check_ifs(node: SyntaxNode<'_>) {
    if node.kind() == NodeKind::Node && node_type(node) == Some(b"IndexedFaceSet") {
        let body = node.first_child_of(NodeKind::Body).unwrap();
        IFS_SEEN.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let points = array_of(node_body(body, b"coord").unwrap(), b"point").unwrap();
        assert_eq!(points.len() % 3, 0);
        let index = array_of(body, b"coordIndex").unwrap();
        assert_eq!(index.last(), Some(&-1.0));
        assert!(index
            .iter()
            .all(|&i| i == -1.0 || (i >= 0.0 && (i as usize) < points.len() / 3)));
        if let Some(tc) = node_body(body, b"texCoord") {
            let uv = array_of(tc, b"point").unwrap();
            let ti = array_of(body, b"texCoordIndex").unwrap();
            assert_eq!(ti.len(), index.len());
            assert!(ti.iter().all(|&i| i == -1.0 || (i as usize) < uv.len() / 2));
        }
    }
    for child in node.child_nodes() {
        check_ifs(child);
    }
}

#[test]
fn sample_scene_is_valid_and_small() {
    let bytes = wrl_scenegen::sample_scene();
    assert!(
        (30_000..=80_000).contains(&bytes.len()),
        "sample is {} bytes",
        bytes.len()
    );
    assert_clean("sample", &bytes);
    let text = String::from_utf8(bytes).unwrap();
    for needed in [
        "PROTO Marker",
        "ROUTE",
        "PositionInterpolator",
        "OrientationInterpolator",
        "TimeSensor",
        "Viewpoint",
        "USE ",
        "PixelTexture",
        "texCoordIndex",
    ] {
        assert!(text.contains(needed), "sample lacks {needed}");
    }
}

#[test]
fn shipped_sample_is_up_to_date() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../samples/sample.wrl");
    let shipped = std::fs::read(path).expect("samples/sample.wrl exists");
    assert!(shipped == wrl_scenegen::sample_scene(), "samples/sample.wrl is stale: run `cargo run -p wrl-scenegen -- --sample samples/sample.wrl`");
}

#[test]
fn ifs_scenes_are_valid_at_many_sizes_and_seeds() {
    for (size, seed) in [
        (0, 0),
        (1_000, 1),
        (50_000, 2),
        (300_000, 3),
        (2_000_000, 4),
    ] {
        let bytes = wrl_scenegen::ifs_scene(size, seed);
        assert_clean(&format!("ifs_scene({size}, {seed})"), &bytes);
        let text = String::from_utf8(bytes.clone()).unwrap();
        for needed in [
            "DEF SharedMaterial Material",
            "USE SharedMaterial",
            "TextureCoordinate",
            "texCoordIndex",
            "Normal {",
            "Color {",
            "# ",
        ] {
            assert!(text.contains(needed), "ifs_scene lacks {needed}");
        }
        // The resolution is a whole number of grid cells, so small scenes come in coarser steps.
        let tolerance = if size >= 2_000_000 { 0.03 } else { 0.1 };
        if size >= 300_000 {
            let ratio = bytes.len() as f64 / size as f64;
            assert!(
                (ratio - 1.0).abs() < tolerance,
                "ifs_scene({size}) gave {} bytes",
                bytes.len()
            );
        }
    }
}

#[test]
fn ifs_scene_is_deterministic() {
    assert_eq!(
        wrl_scenegen::ifs_scene(100_000, 7),
        wrl_scenegen::ifs_scene(100_000, 7)
    );
    assert_ne!(
        wrl_scenegen::ifs_scene(100_000, 7),
        wrl_scenegen::ifs_scene(100_000, 8)
    );
}
