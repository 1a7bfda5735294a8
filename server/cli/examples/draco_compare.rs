//! Coded meshes against Draco on the corpus (docs/draco-comparison.md): per category of
//! animated/, meshes/ and cad/, gzip -9 of the files as `wrlc encode --pos-bits 12 --tex-bits 10
//! --decoders none` writes them (1° rotations), and of the same files with each mesh that
//! encode codes replaced by a DracoMesh node holding DracoPy's buffer in base64 (same bits,
//! compression level 10), against gzip -9 of the originals; and bits per vertex of
//! connectivity and of positions for both coders over the same meshes.
//!
//! `cargo run --release -p wrlc --example draco_compare` (needs `python3` with DracoPy; see
//! tools/draco/compare.py). `--keep DIR` keeps the meshes and Draco buffers in DIR, and the
//! files with Draco meshes in DIR/wrl/; by default a temporary directory is removed
//! afterwards.

mod draco;

use std::collections::BTreeMap;
use std::io::Write;

use wrl_scene::coded::protos::{insert_missing, Decoders};
use wrl_scene::edit::{apply_edits, TextEdit};
use wrl_scene::encode::{encode_tree, whole_file_gzip_level, EncodeOptions};
use wrl_scene::extract::extract_ifs;
use wrl_scene::syntax_view::{NodeView, Value};

mod coded_meshes;
mod node_text;
use coded_meshes::coded_meshes;
use node_text::field_text;
use wrl_scene::usage::Usage;

const CATEGORIES: [&str; 3] = ["animated", "meshes", "cad"];

mod gzip_sizes;
use gzip_sizes::{gzip, gzip_at};

/// Deflate -9 without gzip's 18 bytes of framing: the cost of one part of a file.
fn deflate(bytes: &[u8]) -> usize {
    let mut enc = flate2::write::DeflateEncoder::new(Vec::new(), flate2::Compression::new(9));
    enc.write_all(bytes).unwrap();
    enc.finish().unwrap().len()
}

/// `wrlc encode`'s whole-file rule: the coded text when its gzip is smaller, else the original.
fn keep_if_smaller(original: &[u8], coded: Vec<u8>) -> Vec<u8> {
    let level = whole_file_gzip_level(original.len());
    if gzip_at(&coded, level) < gzip_at(original, level) {
        coded
    } else {
        original.to_vec()
    }
}

/// A mesh of one file handed to Draco: the span it replaces, the text around its base64, and
/// what our coding of it measures.
struct Replacement {
    start: usize,
    end: usize,
    head: String,
    tail: String,
    id: usize,
    name: String,
    vertices: usize,
    triangles: usize,
    /// Our coded node's `coordIndex` and `coord.point` values, as written.
    ours_connectivity: Vec<u8>,
    ours_positions: Vec<u8>,
}

/// One corpus file between the two passes (before and after DracoPy ran).
struct FilePlan {
    name: String,
    category: String,
    text: Vec<u8>,
    /// Our interpolator coding alone, with its declarations.
    interpolator_edits: Vec<TextEdit>,
    replacements: Vec<Replacement>,
    /// Where the DracoMesh declaration goes (where `wrlc encode` puts its own).
    declaration_at: usize,
}

#[derive(Default)]
struct Totals {
    files: usize,
    original: usize,
    ours: usize,
    draco: usize,
    draco_our_interpolators: usize,
    meshes: usize,
    vertices: usize,
    triangles: usize,
    /// Deflate bytes of our `coordIndex` label streams and `coord.point` arrays.
    ours_connectivity: usize,
    ours_positions: usize,
    /// Deflate bytes of Draco's buffers in base64: collapsed positions, positions only.
    draco_connectivity: usize,
    draco_positions_only: usize,
    /// Meshes coded by ours that Draco was not given (why in the output).
    not_given: usize,
}

/// The position array of a coded node's Coordinate.
fn coord_point_text<'a>(view: &NodeView<'a>) -> &'a [u8] {
    match view.field("coord").and_then(|f| f.value()) {
        Some(Value::Node(n)) => field_text(&NodeView(n), "point"),
        _ => &[],
    }
}

/// The stored text of a version 3 node's `data`, if it has one.
fn data_symbols(view: &NodeView<'_>) -> Option<wrl_codec::mesh::v3::Symbols> {
    let text = field_text(view, "data");
    let inner = text.strip_prefix(b"\"")?.strip_suffix(b"\"")?;
    wrl_codec::mesh::v3::unpack(std::str::from_utf8(inner).ok()?).ok()
}

/// What a coded node spends on connectivity: its `coordIndex` values, or in version 3 the
/// base64 of the label section alone (packed with the other sections empty).
fn connectivity_text(view: &NodeView<'_>) -> Vec<u8> {
    match data_symbols(view) {
        Some(s) => wrl_codec::mesh::v3::pack(&wrl_codec::mesh::v3::Symbols {
            labels: s.labels,
            ..Default::default()
        })
        .into_bytes(),
        None => field_text(view, "coordIndex").to_vec(),
    }
}

/// What a coded node spends on positions: its `coord.point` values (residuals and anchor),
/// and in version 3 the base64 of the position section alone too.
fn positions_text(view: &NodeView<'_>) -> Vec<u8> {
    let mut out = coord_point_text(view).to_vec();
    if let Some(s) = data_symbols(view) {
        out.push(b' ');
        out.extend(
            wrl_codec::mesh::v3::pack(&wrl_codec::mesh::v3::Symbols {
                positions: s.positions,
                ..Default::default()
            })
            .into_bytes(),
        );
    }
    out
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let keep = match args.as_slice() {
        [] => None,
        [flag, dir] if flag == "--keep" => Some(std::path::PathBuf::from(dir)),
        _ => {
            eprintln!("usage: draco_compare [--keep DIR]");
            std::process::exit(2);
        }
    };
    let Some(corpus) = wrl_corpus::corpus_dir() else {
        eprintln!("no corpus at ../shared/corpus");
        std::process::exit(1);
    };
    let work = keep.clone().unwrap_or_else(|| {
        std::env::temp_dir().join(format!("wrlc-draco-compare-{}", std::process::id()))
    });
    let settings = draco::Settings {
        pos_bits: 12,
        tex_bits: 10,
        normal_bits: 8,
    };
    let mut batch = draco::Batch::new(&work, settings).expect("a directory for the meshes");
    let ours_options = EncodeOptions {
        pos_bits: Some(settings.pos_bits),
        tex_bits: Some(settings.tex_bits),
        angle_tolerance: 1.0,
        decoders: Decoders::None,
        ..EncodeOptions::default()
    };
    let interpolators_only = EncodeOptions {
        meshes: false,
        ..ours_options.clone()
    };
    let mut totals: BTreeMap<String, Totals> = BTreeMap::new();
    let mut plans = Vec::new();
    let mut refused: BTreeMap<String, usize> = BTreeMap::new();
    for (category, name, text) in gzip_sizes::category_files(&corpus, &CATEGORIES) {
        let t = totals.entry(category.clone()).or_default();
        t.files += 1;
        t.original += gzip(&text);
        let tree = wrl_syntax::parse(text.clone());
        // As `wrlc encode` without --force: a file with syntax errors stays as it is, for both.
        if wrl_scene::check(&tree).iter().any(|d| d.code == "syntax") {
            t.ours += gzip(&text);
            t.draco += gzip(&text);
            t.draco_our_interpolators += gzip(&text);
            continue;
        }
        let encoded = encode_tree(&tree, &ours_options);
        let coded = apply_edits(&text, &encoded.edits);
        t.ours += gzip(&keep_if_smaller(&text, coded.clone()));

        // The meshes ours coded, in text order, and their coded nodes in the same order.
        let usage = Usage::of_tree(&tree);
        let coded_tree = wrl_syntax::parse(coded);
        let mut replacements = Vec::new();
        for (outcome, found, coded_node) in coded_meshes(&name, &tree, &encoded, &coded_tree) {
            let input = extract_ifs(&found, &usage)
                .map_err(|e| e.to_string())
                .and_then(|ifs| draco::mesh::draco_input(&ifs));
            let input = match input {
                Ok(input) => input,
                Err(why) => {
                    t.not_given += 1;
                    *refused.entry(format!("{name}: {why}")).or_default() += 1;
                    continue;
                }
            };
            let id = batch.add(&input).expect("mesh written");
            let (head, tail) = draco::text::draco_node_parts(&found.node);
            replacements.push(Replacement {
                start: outcome.start as usize,
                end: outcome.end as usize,
                head,
                tail,
                id,
                name: name.clone(),
                vertices: input.vrml_vertices,
                triangles: input.triangles.len(),
                ours_connectivity: connectivity_text(&coded_node.node),
                ours_positions: positions_text(&coded_node.node),
            });
        }
        let declaration_at = insert_missing(&tree, &["CodedIndexedFaceSet"], &[], &Decoders::None)
            .map(|e| e.start)
            .unwrap_or(0);
        plans.push(FilePlan {
            name,
            category,
            interpolator_edits: encode_tree(&tree, &interpolators_only).edits,
            text,
            replacements,
            declaration_at,
        });
    }
    let last_line = batch.run().unwrap_or_else(|e| {
        eprintln!("{e}");
        std::process::exit(1);
    });

    for plan in &plans {
        let t = totals.get_mut(&plan.category).unwrap();
        let mut nodes = Vec::new();
        let mut connectivity = String::new();
        let mut positions_only = String::new();
        let mut ours_connectivity = Vec::new();
        let mut ours_positions = Vec::new();
        for r in &plan.replacements {
            let buffers = match batch.buffers(r.id) {
                Ok(b) => b,
                Err(why) => {
                    t.not_given += 1;
                    *refused.entry(format!("{}: {why}", r.name)).or_default() += 1;
                    continue;
                }
            };
            t.meshes += 1;
            t.vertices += r.vertices;
            t.triangles += r.triangles;
            ours_connectivity.extend_from_slice(&r.ours_connectivity);
            ours_connectivity.push(b'\n');
            ours_positions.extend_from_slice(&r.ours_positions);
            ours_positions.push(b'\n');
            let data = draco::text::base64(&buffers.full);
            nodes.push((r.start, r.end, format!("{}{data}{}", r.head, r.tail)));
            connectivity.push_str(&draco::text::base64(&buffers.connectivity));
            connectivity.push('\n');
            positions_only.push_str(&draco::text::base64(&buffers.positions));
            positions_only.push('\n');
        }
        let mut edits = draco::text::edits(plan.declaration_at, nodes);
        if !edits.is_empty() {
            t.ours_connectivity += deflate(&ours_connectivity);
            t.ours_positions += deflate(&ours_positions);
            t.draco_connectivity += deflate(connectivity.as_bytes());
            t.draco_positions_only += deflate(positions_only.as_bytes());
        }
        let draco_file = apply_edits(&plan.text, &edits);
        if keep.is_some() && !edits.is_empty() {
            let path = work.join("wrl").join(&plan.name);
            std::fs::create_dir_all(path.parent().unwrap()).expect("a directory for the files");
            std::fs::write(&path, &draco_file).expect("Draco file written");
        }
        t.draco += gzip(&keep_if_smaller(&plan.text, draco_file));
        edits.extend(plan.interpolator_edits.iter().cloned());
        let with_ours = apply_edits(&plan.text, &edits);
        t.draco_our_interpolators += gzip(&keep_if_smaller(&plan.text, with_ours));
    }
    if keep.is_none() {
        let _ = std::fs::remove_dir_all(&work);
    }

    print_tables(&totals);
    println!();
    println!("{last_line}");
    if !refused.is_empty() {
        println!("Coded by wrlc but not given to Draco:");
        for (why, n) in &refused {
            println!("  {n} × {why}");
        }
    }
}

fn print_tables(totals: &BTreeMap<String, Totals>) {
    let mut all = Totals::default();
    println!("| category | files | gzip -9 original | wrlc (ratio) | Draco (ratio) | Draco meshes + wrlc interpolators (ratio) |");
    println!("|---|---:|---:|---:|---:|---:|");
    let ratio = |x: usize, of: usize| x as f64 / of as f64;
    for (cat, t) in totals {
        println!(
            "| {cat} | {} | {} | {} ({:.3}) | {} ({:.3}) | {} ({:.3}) |",
            t.files,
            t.original,
            t.ours,
            ratio(t.ours, t.original),
            t.draco,
            ratio(t.draco, t.original),
            t.draco_our_interpolators,
            ratio(t.draco_our_interpolators, t.original)
        );
        all.files += t.files;
        all.original += t.original;
        all.ours += t.ours;
        all.draco += t.draco;
        all.draco_our_interpolators += t.draco_our_interpolators;
        all.meshes += t.meshes;
        all.vertices += t.vertices;
        all.triangles += t.triangles;
        all.ours_connectivity += t.ours_connectivity;
        all.ours_positions += t.ours_positions;
        all.draco_connectivity += t.draco_connectivity;
        all.draco_positions_only += t.draco_positions_only;
        all.not_given += t.not_given;
    }
    println!(
        "| all | {} | {} | {} ({:.3}) | {} ({:.3}) | {} ({:.3}) |",
        all.files,
        all.original,
        all.ours,
        ratio(all.ours, all.original),
        all.draco,
        ratio(all.draco, all.original),
        all.draco_our_interpolators,
        ratio(all.draco_our_interpolators, all.original)
    );
    println!();
    println!("| category | meshes | vertices | triangles | wrlc connectivity (bits/vertex) | Draco connectivity | wrlc positions | Draco positions |");
    println!("|---|---:|---:|---:|---:|---:|---:|---:|");
    for (cat, t) in totals
        .iter()
        .chain(std::iter::once((&"all".to_string(), &all)))
    {
        let bpv = |bytes: usize| 8.0 * bytes as f64 / t.vertices.max(1) as f64;
        let draco_positions = t.draco_positions_only.saturating_sub(t.draco_connectivity);
        println!(
            "| {cat} | {} | {} | {} | {:.2} | {:.2} | {:.2} | {:.2} |",
            t.meshes,
            t.vertices,
            t.triangles,
            bpv(t.ours_connectivity),
            bpv(t.draco_connectivity),
            bpv(t.ours_positions),
            bpv(draco_positions)
        );
    }
}
