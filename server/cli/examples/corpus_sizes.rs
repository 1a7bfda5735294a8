//! The size report of the coded corpus: per category, gzip -9 bytes of the original files and
//! of the coded files at 12 position / 10 texture bits (1° rotations), at the default
//! tolerance and in lossless mode; and the gzip -9 bytes of all interpolator text of
//! animated/ before and after coding at 1° and 0.1°. The coded files are what `wrlc encode`
//! writes: files with syntax errors and files that coding would not shrink after gzip stay as
//! they are.
//!
//! `cargo run --release -p wrlc --example corpus_sizes`

use std::collections::BTreeMap;

use wrl_scene::coded::protos::Decoders;
use wrl_scene::edit::apply_edits;
use wrl_scene::encode::{
    encode_tree, keep_if_smaller_after_gzip, whole_file_gzip_level, EncodeOptions, MeshFormat,
};
use wrl_scene::extract::find_nodes;

mod gzip_sizes;
use gzip_sizes::{gzip, gzip_at};

/// What `wrlc encode` writes for a file with `options`: the coded text, or the original when the
/// file has syntax errors (no --force) or when coding would not shrink it after gzip (the CLI's
/// whole-file rule, [`keep_if_smaller_after_gzip`], compared at the CLI's level).
fn wrlc_encode(
    text: &[u8],
    tree: &wrl_syntax::Tree,
    has_syntax_errors: bool,
    options: &EncodeOptions,
) -> Vec<u8> {
    if has_syntax_errors {
        return text.to_vec();
    }
    let mut encoded = encode_tree(tree, options);
    let coded = apply_edits(text, &encoded.edits);
    let level = whole_file_gzip_level(text.len());
    let (before, after) = (gzip_at(text, level), gzip_at(&coded, level));
    if keep_if_smaller_after_gzip(&mut encoded, before, after) {
        coded
    } else {
        text.to_vec()
    }
}

/// The text of every plain or coded interpolator of a file, concatenated.
fn interpolator_text(text: &[u8]) -> Vec<u8> {
    let tree = wrl_syntax::parse(text.to_vec());
    let mut out = Vec::new();
    for ty in [
        "PositionInterpolator",
        "OrientationInterpolator",
        "CodedPositionInterpolator",
        "CodedOrientationInterpolator",
    ] {
        for f in find_nodes(&tree, ty) {
            out.extend_from_slice(f.node.0.text());
            out.push(b'\n');
        }
    }
    out
}

/// The number of columns.
const SETTINGS: usize = 7;

fn main() {
    let Some(dir) = wrl_corpus::corpus_dir() else {
        eprintln!("no corpus at ../shared/corpus");
        std::process::exit(1);
    };
    let at_12_10 = EncodeOptions {
        pos_bits: Some(12),
        tex_bits: Some(10),
        ..EncodeOptions::default()
    };
    // (label, options, --force): the last column codes files with syntax errors too, as
    // `wrlc encode --force` does (only the nodes whose own text parses cleanly).
    // The first two columns are `wrlc encode`'s default (decoders embedded in each file) and the
    // same without decoders (`--decoders none`, or a hosted decoder file: what the format alone
    // gives).
    let without_decoders = EncodeOptions {
        decoders: Decoders::None,
        ..at_12_10.clone()
    };
    // `--format auto` picks version 2 or 3 per node (with or without decoders); the next two force
    // version 2 and version 3.
    let format = |format| EncodeOptions {
        format,
        ..without_decoders.clone()
    };
    let settings: [(&str, EncodeOptions, bool); SETTINGS] = [
        ("12/10 bits, 1°", at_12_10.clone(), false),
        (
            "12/10 bits, 1°, `--decoders none`",
            without_decoders.clone(),
            false,
        ),
        ("… `--format 2`", format(MeshFormat::Version2), false),
        ("… `--format 3`", format(MeshFormat::Version3), false),
        ("default tolerance", EncodeOptions::default(), false),
        (
            "lossless",
            EncodeOptions {
                lossless: true,
                ..EncodeOptions::default()
            },
            false,
        ),
        ("12/10 bits, 1°, --force", at_12_10, true),
    ];
    // category → (original gzip, [coded gzip per setting], files)
    let mut totals: BTreeMap<String, (usize, [usize; SETTINGS], usize)> = BTreeMap::new();
    // original; 1° and 0.1° (`--format auto`); 1° with interpolators in version 1 only
    // (`--format 1`, their text as before version 3) and in version 3 (`--format 3`).
    let mut interp = [0usize; 5];
    for (category, _, text) in
        gzip_sizes::category_files(&dir, &["animated", "meshes", "cad", "features"])
    {
        let tree = wrl_syntax::parse(text.clone());
        let has_syntax_errors = wrl_scene::check(&tree).iter().any(|d| d.code == "syntax");
        let original = gzip(&text);
        let entry = totals
            .entry(category.clone())
            .or_insert((0, [0; SETTINGS], 0));
        entry.0 += original;
        entry.2 += 1;
        for (i, (_, opts, force)) in settings.iter().enumerate() {
            entry.1[i] += gzip(&wrlc_encode(
                &text,
                &tree,
                has_syntax_errors && !force,
                opts,
            ));
        }
        if category == "animated" && !has_syntax_errors {
            interp[0] += gzip(&interpolator_text(&text));
            for (k, degrees, format) in [
                (1, 1.0, MeshFormat::Auto),
                (2, 0.1, MeshFormat::Auto),
                (3, 1.0, MeshFormat::Version1),
                (4, 1.0, MeshFormat::Version3),
            ] {
                let opts = EncodeOptions {
                    meshes: false,
                    angle_tolerance: degrees,
                    format,
                    ..EncodeOptions::default()
                };
                let coded = apply_edits(&text, &encode_tree(&tree, &opts).edits);
                interp[k] += gzip(&interpolator_text(&coded));
            }
        }
    }
    println!(
        "| category | files | gzip -9 original | {} |",
        settings
            .iter()
            .map(|s| format!("coded, {} (ratio)", s.0))
            .collect::<Vec<_>>()
            .join(" | ")
    );
    println!("|---|---:|---:|{}", "---:|".repeat(settings.len()));
    let mut all = (0usize, [0usize; SETTINGS], 0usize);
    for (cat, (orig, coded, files)) in &totals {
        all.0 += orig;
        all.2 += files;
        for (sum, c) in all.1.iter_mut().zip(coded) {
            *sum += c;
        }
        let cells: Vec<String> = coded
            .iter()
            .map(|c| format!("{c} ({:.3})", *c as f64 / *orig as f64))
            .collect();
        println!("| {cat} | {files} | {orig} | {} |", cells.join(" | "));
    }
    let cells: Vec<String> = all
        .1
        .iter()
        .map(|c| format!("{c} ({:.3})", *c as f64 / all.0 as f64))
        .collect();
    println!("| all | {} | {} | {} |", all.2, all.0, cells.join(" | "));
    println!();
    println!(
        "Interpolator text of animated/ (gzip -9): {} bytes plain; {} coded at --angle-tolerance 1 ({:.3}); {} coded at 0.1 ({:.3}); keyframes get a quarter of it. At 1°, `--format 1`: {} ({:.3}), `--format 3`: {} ({:.3})",
        interp[0],
        interp[1],
        interp[1] as f64 / interp[0] as f64,
        interp[2],
        interp[2] as f64 / interp[0] as f64,
        interp[3],
        interp[3] as f64 / interp[0] as f64,
        interp[4],
        interp[4] as f64 / interp[0] as f64
    );
}
