//! The Draco comparison's pipeline (server/cli/examples/draco_compare.rs, tools/draco/compare.py)
//! on one small corpus file: every mesh goes through DracoPy, whose buffers compare.py decodes
//! and checks, and the file with DracoMesh nodes in place of the meshes still reads cleanly.
//! Without Python's DracoPy the test is skipped, except under CI (`.ci/run` installs it).

#[path = "../examples/draco/mod.rs"]
mod draco;

use std::process::Command;

use wrl_scene::edit::apply_edits;
use wrl_scene::extract::{extract_ifs, find_nodes};
use wrl_scene::usage::Usage;

fn has_dracopy() -> bool {
    // The interpreter that draco::Batch runs.
    let python = std::env::var("PYTHON").unwrap_or_else(|_| "python3".into());
    let ok = Command::new(python)
        .args(["-c", "import DracoPy"])
        .output()
        .is_ok_and(|o| o.status.success());
    if !ok {
        assert!(
            std::env::var_os("CI").is_none(),
            "CI is set but Python's DracoPy is missing (pip install -r tools/draco/requirements.txt)"
        );
        eprintln!("skipped: Python's DracoPy is not installed");
    }
    ok
}

fn errors(text: &[u8]) -> Vec<String> {
    let tree = wrl_syntax::parse(text.to_vec());
    wrl_scene::check(&tree)
        .into_iter()
        .filter(|d| d.severity == wrl_scene::Severity::Error)
        .map(|d| format!("{}: {}", d.code, d.message))
        .collect()
}

#[test]
fn a_corpus_file_goes_through_draco_and_still_checks() {
    let Some(corpus) = wrl_corpus::corpus_for_test() else {
        return;
    };
    if !has_dracopy() {
        return;
    }
    // 30 meshes, 6 of them textured with their own texCoordIndex.
    let text = wrl_corpus::read_maybe_gzip(&corpus.join("meshes/room_for_parallax.wrl")).unwrap();
    let tree = wrl_syntax::parse(text.clone());
    let usage = Usage::of_tree(&tree);
    let dir = std::env::temp_dir().join(format!("wrlc-draco-test-{}", std::process::id()));
    let settings = draco::Settings {
        pos_bits: 12,
        tex_bits: 10,
        normal_bits: 8,
    };
    let mut batch = draco::Batch::new(&dir, settings).unwrap();
    let mut meshes = Vec::new();
    let mut textured = 0;
    for found in find_nodes(&tree, "IndexedFaceSet") {
        let Ok(ifs) = extract_ifs(&found, &usage) else {
            continue;
        };
        let input = draco::mesh::draco_input(&ifs).unwrap();
        textured += usize::from(input.tex.is_some());
        // A point per distinct combination of indices: one per VRML vertex at most when
        // positions are the only attribute.
        if input.tex.is_none() && input.normals.is_none() && input.colors.is_none() {
            assert!(input.positions.len() <= input.vrml_vertices);
        }
        meshes.push((found, batch.add(&input).unwrap(), input.triangles.len()));
    }
    assert!(
        meshes.len() >= 5 && textured >= 1,
        "{} meshes",
        meshes.len()
    );

    let summary = batch.run().unwrap();
    let triangles: usize = meshes.iter().map(|m| m.2).sum();
    assert!(
        summary.contains(&format!(
            "encoded {} meshes, {triangles} triangles",
            meshes.len()
        )),
        "{summary}"
    );
    let nodes: Vec<_> = meshes
        .iter()
        .map(|(found, id, _)| {
            let buffers = batch.buffers(*id).unwrap();
            assert!(buffers.connectivity.len() < buffers.positions.len());
            assert!(buffers.positions.len() <= buffers.full.len());
            let (head, tail) = draco::text::draco_node_parts(&found.node);
            let data = draco::text::base64(&buffers.full);
            let span = (found.node.0.start() as usize, found.node.0.end() as usize);
            (span.0, span.1, format!("{head}{data}{tail}"))
        })
        .collect();
    let declaration_at = text.iter().position(|&b| b == b'\n').unwrap() + 1;
    let with_draco = apply_edits(&text, &draco::text::edits(declaration_at, nodes));
    std::fs::remove_dir_all(&dir).unwrap();

    assert_eq!(errors(&with_draco), errors(&text));
    let coded = wrl_syntax::parse(with_draco.clone());
    assert_eq!(find_nodes(&coded, "DracoMesh").len(), meshes.len());
    // The fields Draco does not hold stay as written.
    let count = |t: &[u8], word: &[u8]| t.windows(word.len()).filter(|w| *w == word).count();
    for word in [&b"solid FALSE"[..], b"creaseAngle 0.523599"] {
        assert!(count(&text, word) > 0);
        assert_eq!(count(&with_draco, word), count(&text, word));
    }
}

#[test]
fn base64_matches_rfc_4648_vectors() {
    for (plain, coded) in [
        ("", ""),
        ("f", "Zg=="),
        ("fo", "Zm8="),
        ("foob", "Zm9vYg=="),
        ("foobar", "Zm9vYmFy"),
    ] {
        assert_eq!(draco::text::base64(plain.as_bytes()), coded);
    }
}
