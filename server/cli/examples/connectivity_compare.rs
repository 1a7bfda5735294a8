//! Degree-duality connectivity (wrl_codec::mesh::degree_duality, an experiment) against the
//! Face Fixer labels of format version 3, on the meshes `wrlc encode` codes in the corpus's
//! animated/, meshes/ and cad/ (the meshes draco_compare gives Draco: coded by wrlc and
//! extracted). For each mesh the Face Fixer figure is the range-coded label section alone (its
//! count and labels, `v3::label_section`), the degree-duality figure its whole range-coded
//! stream, both in bytes before base64. The degree-duality coder is given exactly the
//! connectivity that the labels code (the Face Fixer decoder's faces), so both code the same
//! faces. docs/codec-benchmarks.md has the figures.
//!
//! `cargo run --release -p wrlc --example connectivity_compare`

use std::collections::BTreeMap;
use std::time::Instant;

use wrl_codec::mesh::{decode_connectivity, degree_duality};
use wrl_scene::coded::protos::Decoders;
use wrl_scene::encode::{encode_tree, EncodeOptions};
use wrl_scene::extract::extract_ifs;
use wrl_scene::syntax_view::NodeView;

mod coded_meshes;
mod node_text;
use coded_meshes::coded_meshes;
use node_text::field_text;
use wrl_scene::usage::Usage;

#[allow(dead_code)] // only category_files
mod gzip_sizes;

const CATEGORIES: [&str; 3] = ["animated", "meshes", "cad"];

/// The stored label stream of a coded node: in `data` (version 3, `true`) or `coordIndex`.
fn labels(view: &NodeView<'_>) -> Option<(Vec<i32>, bool)> {
    let data = field_text(view, "data");
    if let Some(inner) = data.strip_prefix(b"\"").and_then(|d| d.strip_suffix(b"\"")) {
        return wrl_codec::mesh::v3::unpack(std::str::from_utf8(inner).ok()?)
            .ok()
            .map(|s| (s.labels, true));
    }
    let text = std::str::from_utf8(field_text(view, "coordIndex")).ok()?;
    text.trim_matches(|c| c == '[' || c == ']')
        .split(|c: char| c.is_whitespace() || c == ',')
        .filter(|t| !t.is_empty())
        .map(|t| t.parse().ok())
        .collect::<Option<Vec<i32>>>()
        .map(|l| (l, false))
}

#[derive(Default)]
struct Totals {
    meshes: usize,
    refused: usize,
    raw_refused: usize,
    vertices: usize,
    faces: usize,
    ff_bytes: usize,
    dd_bytes: usize,
    /// The same over the meshes that `wrlc encode` writes in version 3 (the others are
    /// version 2, their labels text that gzip compresses with the rest of the file).
    v3_meshes: usize,
    v3_ff_bytes: usize,
    v3_dd_bytes: usize,
    splits: u64,
    merges: u64,
    /// Position residual bytes (12 bits over the largest extent, v3 position coding) with
    /// delta and parallelogram, in Face Fixer's vertex order and in degree duality's, over the
    /// meshes whose Face Fixer connectivity re-encodes to the coded node's labels.
    geometry_meshes: usize,
    /// Delta, parallelogram, the smaller of the two per mesh.
    ff_positions: [usize; 3],
    dd_positions: [usize; 3],
    dd_encode_s: f64,
    dd_decode_s: f64,
}

struct PerMesh {
    name: String,
    vertices: usize,
    faces: usize,
    ff: usize,
    dd: usize,
    splits: u32,
    merges: u32,
    /// Degree-duality decode time, best of 5.
    decode_ms: f64,
}

/// Uniform quantization with `bits` bits over the largest extent (as `pos` bits do, §6.3).
fn quantize(points: &[[f64; 3]], bits: u32) -> Vec<[i32; 3]> {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in points {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let extent = (0..3).map(|k| hi[k] - lo[k]).fold(0.0, f64::max);
    let step = if extent > 0.0 {
        extent / ((1u64 << bits) - 1) as f64
    } else {
        1.0
    };
    points
        .iter()
        .map(|p| std::array::from_fn(|k| ((p[k] - lo[k]) / step).round() as i32))
        .collect()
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
    let mut totals: BTreeMap<String, Totals> = BTreeMap::new();
    let mut reasons: BTreeMap<String, usize> = BTreeMap::new();
    let mut raw_reasons: BTreeMap<String, usize> = BTreeMap::new();
    let mut largest: Vec<PerMesh> = Vec::new();
    for (category, name, text) in gzip_sizes::category_files(&corpus, &CATEGORIES) {
        let tree = wrl_syntax::parse(text.clone());
        if wrl_scene::check(&tree).iter().any(|d| d.code == "syntax") {
            continue;
        }
        let encoded = encode_tree(&tree, &options);
        let coded = wrl_scene::edit::apply_edits(&text, &encoded.edits);
        let usage = Usage::of_tree(&tree);
        let coded_tree = wrl_syntax::parse(coded);
        let t = totals.entry(category.clone()).or_default();
        for (_, found, coded_node) in coded_meshes(&name, &tree, &encoded, &coded_tree) {
            // The meshes draco_compare hands to Draco: those it can extract.
            let Ok(ifs) = extract_ifs(&found, &usage) else {
                continue;
            };
            let Some((labels, v3)) = labels(&coded_node.node) else {
                eprintln!("{name}: no label stream read from a coded node");
                continue;
            };
            let conn = decode_connectivity(&labels).expect("wrlc's own labels decode");
            let mut ci = Vec::new();
            for f in conn.faces() {
                ci.extend(f.iter().map(|&v| v as i32));
                ci.push(-1);
            }
            t.meshes += 1;
            if let Err(e) = degree_duality::encode(&ifs.coord_index) {
                t.raw_refused += 1;
                *raw_reasons.entry(e.0).or_default() += 1;
            }
            let start = Instant::now();
            let dd = match degree_duality::encode(&ci) {
                Ok(dd) => dd,
                Err(e) => {
                    t.refused += 1;
                    *reasons.entry(e.0).or_default() += 1;
                    continue;
                }
            };
            t.dd_encode_s += start.elapsed().as_secs_f64();
            let start = Instant::now();
            let back = degree_duality::decode(&dd.bytes).expect("its own stream decodes");
            t.dd_decode_s += start.elapsed().as_secs_f64();
            assert_eq!(back.len(), ci.len(), "{name}");
            let ff = wrl_codec::mesh::v3::label_section(&labels).len();
            let vertices = dd.new_to_old.len();
            let faces = conn.num_faces();
            t.vertices += vertices;
            t.faces += faces;
            t.ff_bytes += ff;
            t.dd_bytes += dd.bytes.len();
            if v3 {
                t.v3_meshes += 1;
                t.v3_ff_bytes += ff;
                t.v3_dd_bytes += dd.bytes.len();
            }
            t.splits += dd.splits as u64;
            t.merges += dd.merges as u64;
            // Positions in both vertex orders.
            if let Ok(cc) =
                wrl_codec::mesh::encode_connectivity(ifs.points.len(), &ifs.coord_index, false)
            {
                if cc.stream == labels && cc.conn.vertex_count as usize == vertices {
                    let q = quantize(&ifs.points, 12);
                    let src = cc.vertex_source();
                    let ff_q: Vec<[i32; 3]> = (0..vertices).map(|v| q[src[v] as usize]).collect();
                    // Degree duality: conquest order reversed (the points decode from the last
                    // id down), so a vertex is predicted from those conquered before it.
                    let n = vertices as u32;
                    let dd_q: Vec<[i32; 3]> = (0..n)
                        .map(|v| ff_q[dd.new_to_old[(n - 1 - v) as usize] as usize])
                        .collect();
                    let mut conn = wrl_codec::mesh::Connectivity {
                        vertex_count: n,
                        face_start: vec![0],
                        hole_start: vec![0],
                        components: 1,
                        ..Default::default()
                    };
                    for &x in &back {
                        if x < 0 {
                            conn.face_start.push(conn.face_verts.len() as u32);
                        } else {
                            conn.face_verts.push(n - 1 - x as u32);
                        }
                    }
                    let a = wrl_codec::mesh::experimental_position_bytes(&cc.conn, &ff_q);
                    let b = wrl_codec::mesh::experimental_position_bytes(&conn, &dd_q);
                    t.geometry_meshes += 1;
                    for k in 0..2 {
                        t.ff_positions[k] += a[k];
                        t.dd_positions[k] += b[k];
                    }
                    t.ff_positions[2] += a[0].min(a[1]);
                    t.dd_positions[2] += b[0].min(b[1]);
                }
            }
            if category == "meshes" {
                let decode_ms = (0..5)
                    .map(|_| {
                        let start = Instant::now();
                        std::hint::black_box(degree_duality::decode(&dd.bytes).unwrap());
                        start.elapsed().as_secs_f64() * 1e3
                    })
                    .fold(f64::INFINITY, f64::min);
                largest.push(PerMesh {
                    decode_ms,
                    name: name.clone(),
                    vertices,
                    faces,
                    ff,
                    dd: dd.bytes.len(),
                    splits: dd.splits,
                    merges: dd.merges,
                });
            }
        }
    }
    println!("Bytes are range-coded bytes before base64 (base64 adds a third to both).");
    println!();
    println!("| category | meshes | refused | vertices | faces | Face Fixer v3 labels: bytes (bits/vertex) | degree duality: bytes (bits/vertex) | dd ÷ ff | splits / merges | dd encode, decode (s) |");
    println!("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    let mut all = Totals::default();
    let row = |cat: &str, t: &Totals| {
        let bpv = |b: usize| 8.0 * b as f64 / t.vertices.max(1) as f64;
        println!(
            "| {cat} | {} | {} | {} | {} | {} ({:.3}) | {} ({:.3}) | {:.3} | {} / {} | {:.2}, {:.2} |",
            t.meshes,
            t.refused,
            t.vertices,
            t.faces,
            t.ff_bytes,
            bpv(t.ff_bytes),
            t.dd_bytes,
            bpv(t.dd_bytes),
            t.dd_bytes as f64 / t.ff_bytes.max(1) as f64,
            t.splits,
            t.merges,
            t.dd_encode_s,
            t.dd_decode_s
        );
    };
    for (cat, t) in &totals {
        row(cat, t);
        all.meshes += t.meshes;
        all.refused += t.refused;
        all.raw_refused += t.raw_refused;
        all.vertices += t.vertices;
        all.faces += t.faces;
        all.ff_bytes += t.ff_bytes;
        all.dd_bytes += t.dd_bytes;
        all.v3_meshes += t.v3_meshes;
        all.v3_ff_bytes += t.v3_ff_bytes;
        all.v3_dd_bytes += t.v3_dd_bytes;
        all.splits += t.splits;
        all.merges += t.merges;
        all.dd_encode_s += t.dd_encode_s;
        all.geometry_meshes += t.geometry_meshes;
        for k in 0..3 {
            all.ff_positions[k] += t.ff_positions[k];
            all.dd_positions[k] += t.dd_positions[k];
        }
        all.dd_decode_s += t.dd_decode_s;
    }
    row("all", &all);
    println!();
    println!("Of these, the meshes `wrlc encode` writes in version 3 (a `data` field):");
    println!();
    println!("| category | meshes | Face Fixer bytes | degree duality bytes | difference |");
    println!("|---|---:|---:|---:|---:|");
    for (cat, t) in totals
        .iter()
        .chain(std::iter::once((&"all".to_string(), &all)))
    {
        println!(
            "| {cat} | {} | {} | {} | {} |",
            t.v3_meshes,
            t.v3_ff_bytes,
            t.v3_dd_bytes,
            t.v3_dd_bytes as i64 - t.v3_ff_bytes as i64
        );
    }
    println!();
    println!("Positions in the two vertex orders (12 bits over the largest extent, the version 3 position coding, bytes before base64):");
    println!();
    println!("| category | meshes | Face Fixer order: delta, parallelogram, smaller per mesh | degree-duality order: delta, parallelogram, smaller per mesh | smaller per mesh, dd ÷ ff |");
    println!("|---|---:|---:|---:|---:|");
    for (cat, t) in totals
        .iter()
        .chain(std::iter::once((&"all".to_string(), &all)))
    {
        let [a, b, c] = t.ff_positions;
        let [x, y, z] = t.dd_positions;
        println!(
            "| {cat} | {} | {a}, {b}, {c} | {x}, {y}, {z} | {:.3} |",
            t.geometry_meshes,
            z as f64 / c.max(1) as f64
        );
    }
    println!();
    println!("The 5 largest meshes of meshes/ (by vertices):");
    println!();
    println!("| file | vertices | faces | Face Fixer bytes (bits/vertex) | degree duality bytes (bits/vertex) | splits / merges | dd decode ms (M faces/s) |");
    println!("|---|---:|---:|---:|---:|---:|---:|");
    largest.sort_by_key(|m| std::cmp::Reverse(m.vertices));
    for m in largest.iter().take(5) {
        let bpv = |b: usize| 8.0 * b as f64 / m.vertices.max(1) as f64;
        println!(
            "| {} | {} | {} | {} ({:.3}) | {} ({:.3}) | {} / {} | {:.2} ({:.2}) |",
            m.name,
            m.vertices,
            m.faces,
            m.ff,
            bpv(m.ff),
            m.dd,
            bpv(m.dd),
            m.splits,
            m.merges,
            m.decode_ms,
            m.faces as f64 / m.decode_ms / 1e3
        );
    }
    println!();
    println!("Refused (the connectivity the labels code):");
    for (why, n) in &reasons {
        println!("  {n} × {why}");
    }
    println!(
        "Refused if given the IndexedFaceSet's own coordIndex instead ({} meshes):",
        all.raw_refused
    );
    let mut raw: Vec<_> = raw_reasons.into_iter().collect();
    raw.sort_by_key(|r| std::cmp::Reverse(r.1));
    for (why, n) in raw {
        println!("  {n} × {why}");
    }
}
