//! `--format auto` on a whole file keeps the smallest after gzip of the per-node choice, the
//! file with its nodes in version 2 and the file with them in version 3 (docs/coded-format.md
//! §14.8), codes the same nodes as the per-node choice, and what it keeps decodes. Two corpus CAD exports pull opposite ways: the KiCad BGA's hundreds of small ball
//! meshes are smaller in version 2 throughout, where each node alone looks smaller in version
//! 3; the toroid's few large meshes are smaller in version 3.

use wrl_scene::decode::decode_tree;
use wrl_scene::edit::apply_edits;
use wrl_scene::encode::{encode_selection, encode_tree, EncodeOptions, Encoded, MeshFormat};

const BGA: &str = "cad/BGA-256_17.0x17.0mm_Layout16x16_P1.0mm_Ball0.5mm_Pad0.4mm_NSMD.wrl";
const TOROID: &str =
    "cad/L_CommonMode_Toroid_Vertical_L38.1mm_W20.3mm_Px15.24mm_Py22.86mm_Bourns_8100.wrl";

fn gzip9(bytes: &[u8]) -> usize {
    wrl_scene::gzip::gzip_size(bytes, 9)
}

#[test]
fn auto_keeps_the_smallest_whole_file_form_and_it_decodes() {
    let Some(dir) = wrl_corpus::corpus_for_test() else {
        return;
    };
    for (name, whole_file_winner) in [(BGA, MeshFormat::Version2), (TOROID, MeshFormat::Version3)] {
        let text = wrl_corpus::read_maybe_gzip(&dir.join(name)).unwrap();
        let tree = wrl_syntax::parse(text.clone());
        let options = |format| EncodeOptions {
            pos_bits: Some(12),
            tex_bits: Some(10),
            format,
            ..EncodeOptions::default()
        };
        let size = |e: &Encoded| gzip9(&apply_edits(&text, &e.edits));
        let auto = encode_tree(&tree, &options(MeshFormat::Auto));
        // A selection over the whole text codes every node but judges each on its own.
        let per_node = encode_selection(
            &tree,
            &options(MeshFormat::Auto),
            Some((0, text.len() as u32)),
        );
        let v2 = encode_tree(&tree, &options(MeshFormat::Version2));
        let v3 = encode_tree(&tree, &options(MeshFormat::Version3));
        let sizes = [size(&per_node), size(&v2), size(&v3)];
        assert!(
            size(&auto) <= *sizes.iter().min().unwrap(),
            "{name}: {} against per node / v2 / v3 {sizes:?}",
            size(&auto)
        );
        assert!(size(&auto) < sizes[0], "{name}: {sizes:?}");
        // The same nodes are coded, in the form the whole file favours.
        let coded_at = |e: &Encoded| {
            e.nodes
                .iter()
                .filter(|n| n.result.is_ok())
                .map(|n| n.start)
                .collect::<Vec<_>>()
        };
        assert_eq!(coded_at(&auto), coded_at(&per_node), "{name}");
        let in_version_3 = |e: &Encoded| {
            e.nodes
                .iter()
                .filter(|n| n.result.as_ref().is_ok_and(|c| c.version_3))
                .count()
        };
        let (now, before) = (in_version_3(&auto), in_version_3(&per_node));
        match whole_file_winner {
            MeshFormat::Version2 => assert!(now < before, "{name}: {now} against {before}"),
            _ => assert!(now > before, "{name}: {now} against {before}"),
        }

        let coded = wrl_syntax::parse(apply_edits(&text, &auto.edits));
        assert!(coded.errors().is_empty(), "{name}");
        let decoded = decode_tree(&coded);
        assert!(
            !decoded.nodes.is_empty() && decoded.nodes.iter().all(|n| n.result.is_ok()),
            "{name}: a coded node does not decode"
        );
        let back = apply_edits(coded.text(), &decoded.edits);
        assert!(
            !String::from_utf8_lossy(&back).contains("CodedIndexedFaceSet"),
            "{name}: coded nodes left after decoding"
        );
    }
}
