//! Where the bytes of a coded corpus category go (issue 15 §4; docs/corpus-sizes.md): each
//! file of animated/, meshes/ and cad/ coded as `wrlc encode --pos-bits 12 --tex-bits 10
//! --decoders none` writes it, cut into the coded nodes, the meshes, point sets and interpolators left as
//! text, and everything else (the scene's structure: transforms, materials, line sets, ...).
//! Each part is deflated -9 on its own, per category, next to gzip -9 of the originals; the
//! parts do not add up exactly to the file's gzip, since deflate shares matches across them.
//! It also counts the coded meshes by size, since per-node overhead dominates small ones.
//!
//! `cargo run --release -p wrlc --example where_bytes_go`

mod gzip_sizes;

use std::collections::BTreeMap;
use std::io::Write;

use gzip_sizes::gzip;
use wrl_scene::coded::protos::Decoders;
use wrl_scene::edit::apply_edits;
use wrl_scene::encode::{encode_tree, EncodeOptions};
use wrl_scene::extract::find_nodes;

const CATEGORIES: [&str; 3] = ["animated", "meshes", "cad"];
const CODED: [&str; 4] = [
    "CodedIndexedFaceSet",
    "CodedPositionInterpolator",
    "CodedOrientationInterpolator",
    "CodedPointSet",
];
const PLAIN: [&str; 4] = [
    "IndexedFaceSet",
    "PositionInterpolator",
    "OrientationInterpolator",
    "PointSet",
];

fn deflate(bytes: &[u8]) -> usize {
    let mut enc = flate2::write::DeflateEncoder::new(Vec::new(), flate2::Compression::new(9));
    enc.write_all(bytes).unwrap();
    enc.finish().unwrap().len()
}

#[derive(Default)]
struct Parts {
    files: usize,
    original: usize,
    coded_nodes: Vec<u8>,
    left_as_text: Vec<u8>,
    rest: Vec<u8>,
    /// Coded meshes by vertex count: up to 32, up to 256, more; count and their text bytes.
    mesh_sizes: [(usize, usize); 3],
}

fn main() {
    let Some(corpus) = wrl_corpus::corpus_dir() else {
        eprintln!("no corpus at ../shared/corpus");
        std::process::exit(1);
    };
    let options = EncodeOptions {
        pos_bits: Some(12),
        tex_bits: Some(10),
        angle_tolerance: 1.0,
        decoders: Decoders::None,
        ..EncodeOptions::default()
    };
    let mut parts: BTreeMap<String, Parts> = BTreeMap::new();
    for (category, _, text) in gzip_sizes::category_files(&corpus, &CATEGORIES) {
        let p = parts.entry(category).or_default();
        p.files += 1;
        p.original += gzip(&text);
        let tree = wrl_syntax::parse(text.clone());
        // The vertex count of each coded mesh, in file order (from its report line).
        let mut coded_vertices = Vec::new();
        let coded = if wrl_scene::check(&tree).iter().any(|d| d.code == "syntax") {
            text
        } else {
            let enc = encode_tree(&tree, &options);
            for n in &enc.nodes {
                if let Ok(c) = &n.result {
                    if c.coded_type == "CodedIndexedFaceSet" {
                        let points = c.detail.split_whitespace().next().unwrap_or("0");
                        coded_vertices.push(points.parse::<usize>().unwrap_or(0));
                    }
                }
            }
            apply_edits(&text, &enc.edits)
        };
        let mut vertices_of_next = coded_vertices.into_iter();
        let coded_tree = wrl_syntax::parse(coded);
        let mut spans: Vec<(usize, usize, bool)> = Vec::new();
        for (types, is_coded) in [(&CODED, true), (&PLAIN, false)] {
            for t in types.iter() {
                for f in find_nodes(&coded_tree, t) {
                    let (s, e) = (f.node.0.start() as usize, f.node.0.end() as usize);
                    spans.push((s, e, is_coded));
                    if *t == "CodedIndexedFaceSet" {
                        let vertices = vertices_of_next.next().unwrap_or(0);
                        let class = match vertices {
                            0..=32 => 0,
                            33..=256 => 1,
                            _ => 2,
                        };
                        p.mesh_sizes[class].0 += 1;
                        p.mesh_sizes[class].1 += e - s;
                    }
                }
            }
        }
        spans.sort();
        let text = coded_tree.text();
        let mut at = 0;
        for (s, e, is_coded) in spans {
            if s < at {
                continue; // a node inside another one (a PROTO default, say) counts once
            }
            p.rest.extend_from_slice(&text[at..s]);
            let into = if is_coded {
                &mut p.coded_nodes
            } else {
                &mut p.left_as_text
            };
            into.extend_from_slice(&text[s..e]);
            into.push(b'\n');
            at = e;
        }
        p.rest.extend_from_slice(&text[at..]);
    }
    println!("| category | files | gzip -9 original | coded nodes | meshes and interpolators left as text | the rest of the scene |");
    println!("|---|---:|---:|---:|---:|---:|");
    for (c, p) in &parts {
        let share = |b: &[u8]| {
            let d = deflate(b);
            format!("{d} ({:.3})", d as f64 / p.original as f64)
        };
        println!(
            "| {c} | {} | {} | {} | {} | {} |",
            p.files,
            p.original,
            share(&p.coded_nodes),
            share(&p.left_as_text),
            share(&p.rest)
        );
    }
    println!();
    println!("| category | coded meshes ≤ 32 vertices (text bytes) | 33–256 | more |");
    println!("|---|---:|---:|---:|");
    for (c, p) in &parts {
        let [a, b, m] = p.mesh_sizes;
        println!(
            "| {c} | {} ({}) | {} ({}) | {} ({}) |",
            a.0, a.1, b.0, b.1, m.0, m.1
        );
    }
}
