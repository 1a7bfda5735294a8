//! `wrlc stats`: the paper's Tables 1-3 for each file, and its sizes before and after coding.

use serde_json::json;
use wrl_scene::edit::apply_edits;
use wrl_scene::encode::{encode_tree, EncodeOptions};
use wrl_scene::stats::{scene_stats, SceneStats};
use wrl_syntax::LineIndex;

use crate::batch::gzip;
use crate::input::{expand_inputs, read_scene};

fn opt<T: std::fmt::Display>(v: Option<T>) -> String {
    v.map_or("-".to_string(), |x| x.to_string())
}

fn num(v: f64) -> String {
    format!("{v:.4}")
}

fn label(def: &Option<String>, index: &LineIndex, text: &[u8], offset: u32) -> String {
    def.clone()
        .unwrap_or_else(|| format!("line {}", index.line_col(text, offset).0))
}

/// Sizes of the plain and the coded scene, and the share of the data-heavy nodes.
struct Sizes {
    plain: usize,
    coded: usize,
    plain_gzip: usize,
    coded_gzip: usize,
    data: usize,
    data_gzip: usize,
}

fn sizes(
    input: &[u8],
    stats: &SceneStats,
    options: &EncodeOptions,
    input_was_coded: bool,
) -> Sizes {
    let coded = if input_was_coded {
        input.to_vec()
    } else {
        let tree = wrl_syntax::parse(input.to_vec());
        apply_edits(tree.text(), &encode_tree(&tree, options).edits)
    };
    Sizes {
        plain: stats.plain.len(),
        coded: coded.len(),
        plain_gzip: gzip(&stats.plain).len(),
        coded_gzip: gzip(&coded).len(),
        data: stats.data_bytes,
        data_gzip: if stats.data_text.is_empty() {
            0
        } else {
            gzip(&stats.data_text).len()
        },
    }
}

/// Runs the command; returns the exit code.
pub fn run(files: &[String], options: &EncodeOptions, json_out: bool) -> i32 {
    let mut code = 0;
    for path in expand_inputs(files) {
        let bytes = match read_scene(&path) {
            Ok(b) => b,
            Err(e) => {
                eprintln!("{path}:1:1: error: {e} [read-error]");
                code = 1;
                continue;
            }
        };
        let tree = wrl_syntax::parse(bytes.clone());
        let was_coded = bytes.windows(5).any(|w| w == b"Coded")
            && wrl_scene::coded::protos::CODED_TYPES
                .iter()
                .any(|t| !wrl_scene::extract::find_nodes(&tree, t).is_empty());
        let stats = scene_stats(&tree, options);
        let s = sizes(&bytes, &stats, options, was_coded);
        let plain_tree = wrl_syntax::parse(stats.plain.clone());
        let index = LineIndex::new(plain_tree.text());
        let name = |def: &Option<String>, at: u32| label(def, &index, plain_tree.text(), at);
        if json_out {
            let obj = json!({
                "path": path,
                "coded_input": was_coded,
                "meshes": stats.meshes.iter().map(|m| json!({
                    "node": name(&m.def_name, m.line_offset), "positions": m.positions, "position_indices": m.position_indices,
                    "tex_coords": m.tex_coords, "tex_indices": m.tex_indices, "polygons": m.polygons, "holes": m.holes,
                    "components": m.components, "position_bits": m.position_bits, "tex_bits": m.tex_bits,
                    "code_words": m.code_words, "refused": m.refused,
                })).collect::<Vec<_>>(),
                "position_interpolators": stats.positions.iter().map(|p| json!({
                    "node": name(&p.def_name, p.line_offset), "keys": p.keys, "min_increment": p.min_increment,
                    "max_increment": p.max_increment, "ranges": p.ranges,
                })).collect::<Vec<_>>(),
                "orientation_interpolators": stats.orientations.iter().map(|o| json!({
                    "node": name(&o.def_name, o.line_offset), "keys": o.keys, "min_increment": o.min_increment,
                    "max_increment": o.max_increment, "projections": {"x": o.projections[0], "y": o.projections[1], "z": o.projections[2]},
                    "angle_range": o.angle_range.map(|(a, b)| [a, b]),
                })).collect::<Vec<_>>(),
                "point_sets": stats.point_sets.iter().map(|p| json!({
                    "node": name(&p.def_name, p.line_offset), "points": p.points, "ranges": p.ranges,
                    "refused": p.refused,
                })).collect::<Vec<_>>(),
                "summary": {
                    "bytes_plain": s.plain, "bytes_coded": s.coded, "gzip_plain": s.plain_gzip, "gzip_coded": s.coded_gzip,
                    "data_heavy_bytes": s.data, "data_heavy_gzip": s.data_gzip,
                },
            });
            println!("{obj}");
            continue;
        }
        println!(
            "{path}{}",
            if was_coded {
                " (coded; rows describe the decoded nodes)"
            } else {
                ""
            }
        );
        if !stats.meshes.is_empty() {
            println!("  Table 1: IndexedFaceSets");
            println!(
                "  {:<24} {:>9} {:>9} {:>7} {:>7} {:>8} {:>5} {:>5} {:>8} {:>8} {:>10}",
                "node",
                "positions",
                "pos.idx",
                "tex",
                "tex.idx",
                "polygons",
                "holes",
                "comps",
                "pos.bits",
                "tex.bits",
                "code words"
            );
            for m in &stats.meshes {
                println!(
                    "  {:<24} {:>9} {:>9} {:>7} {:>7} {:>8} {:>5} {:>5} {:>8} {:>8} {:>10}{}",
                    name(&m.def_name, m.line_offset),
                    m.positions,
                    m.position_indices,
                    m.tex_coords,
                    m.tex_indices,
                    m.polygons,
                    opt(m.holes),
                    opt(m.components),
                    opt(m.position_bits),
                    opt(m.tex_bits),
                    opt(m.code_words),
                    m.refused
                        .as_ref()
                        .map(|r| format!("  (not codable: {r})"))
                        .unwrap_or_default()
                );
            }
        }
        if !stats.positions.is_empty() {
            println!("  Table 2: PositionInterpolators");
            println!(
                "  {:<24} {:>5} {:>10} {:>10} {:>10} {:>10} {:>10}",
                "node", "keys", "min incr", "max incr", "x range", "y range", "z range"
            );
            for p in &stats.positions {
                println!(
                    "  {:<24} {:>5} {:>10} {:>10} {:>10} {:>10} {:>10}",
                    name(&p.def_name, p.line_offset),
                    p.keys,
                    opt(p.min_increment.map(num)),
                    opt(p.max_increment.map(num)),
                    num(p.ranges[0]),
                    num(p.ranges[1]),
                    num(p.ranges[2])
                );
            }
        }
        if !stats.orientations.is_empty() {
            println!("  Table 3: OrientationInterpolators");
            println!(
                "  {:<24} {:>5} {:>10} {:>10} {:>4} {:>4} {:>4} {:>20}",
                "node", "keys", "min incr", "max incr", "x", "y", "z", "angle range"
            );
            for o in &stats.orientations {
                let range = o
                    .angle_range
                    .map(|(a, b)| format!("{} .. {}", num(a), num(b)));
                println!(
                    "  {:<24} {:>5} {:>10} {:>10} {:>4} {:>4} {:>4} {:>20}",
                    name(&o.def_name, o.line_offset),
                    o.keys,
                    opt(o.min_increment.map(num)),
                    opt(o.max_increment.map(num)),
                    o.projections[0],
                    o.projections[1],
                    o.projections[2],
                    opt(range)
                );
            }
        }
        if !stats.point_sets.is_empty() {
            println!("  PointSets");
            println!(
                "  {:<24} {:>9} {:>10} {:>10} {:>10}",
                "node", "points", "x range", "y range", "z range"
            );
            for p in &stats.point_sets {
                println!(
                    "  {:<24} {:>9} {:>10} {:>10} {:>10}{}",
                    name(&p.def_name, p.line_offset),
                    p.points,
                    num(p.ranges[0]),
                    num(p.ranges[1]),
                    num(p.ranges[2]),
                    p.refused
                        .as_ref()
                        .map(|r| format!("  (not codable: {r})"))
                        .unwrap_or_default()
                );
            }
        }
        let pct = |a: usize, b: usize| {
            if b == 0 {
                0.0
            } else {
                100.0 * a as f64 / b as f64
            }
        };
        println!(
            "  Summary: {} bytes plain, {} coded ({:.2}); gzip -9 {} plain, {} coded ({:.2}); data-heavy nodes {:.0}% of the bytes, {:.0}% of the gzip bytes",
            s.plain,
            s.coded,
            s.coded as f64 / s.plain.max(1) as f64,
            s.plain_gzip,
            s.coded_gzip,
            s.coded_gzip as f64 / s.plain_gzip.max(1) as f64,
            pct(s.data, s.plain),
            pct(s.data_gzip, s.plain_gzip)
        );
    }
    code
}
