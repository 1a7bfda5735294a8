//! The part of a hover on a mesh or interpolator type name that is about its data: its size
//! coded and decoded (bytes and gzip -9 bytes), its quantization error, a preview of the
//! decoded values and, for meshes, a thumbnail. Only the hovered node is decoded or coded.

use base64::Engine;
use wrl_scene::coded::write::plain_f32;
use wrl_scene::encode::EncodeOptions;
use wrl_scene::gzip::gzip_size;
use wrl_scene::node_summary::{self, CodedNode, Grid, Kind, Values};
use wrl_scene::syntax_view::NodeView;

use crate::display::thousands;
use crate::document::Document;

/// How many values the preview shows.
pub const PREVIEW: usize = 8;

/// Texts up to this size are measured with gzip -9. A hover must come back at once, and level
/// 9 deflates text of numbers at about 10 MB/s, so bigger nodes are measured at level 6
/// (several times faster), and the table says so.
pub const HOVER_GZIP9_LIMIT: usize = 1 << 20;

/// The gzip sizes of some texts, all at one level (9, or 6 when one is over
/// [`HOVER_GZIP9_LIMIT`]), one thread per text; and the level.
fn gzip_lens(texts: &[&[u8]]) -> (Vec<usize>, u32) {
    let level = if texts.iter().all(|t| t.len() <= HOVER_GZIP9_LIMIT) {
        9
    } else {
        6
    };
    let lens = std::thread::scope(|scope| {
        let jobs: Vec<_> = texts
            .iter()
            .map(|b| scope.spawn(move || gzip_size(b, level)))
            .collect();
        jobs.into_iter()
            .map(|j| j.join().expect("gzip in memory"))
            .collect()
    });
    (lens, level)
}

/// Rows of (label, bytes, gzip bytes at `level`).
fn size_table(rows: &[(&str, &[u8], usize)], level: u32) -> String {
    let mut s = format!("| | bytes | gzip -{level} |\n|---|---:|---:|\n");
    for (label, bytes, gz) in rows {
        s.push_str(&format!(
            "| {label} | {} | {} |\n",
            thousands(bytes.len() as u64),
            thousands(*gz as u64)
        ));
    }
    s.truncate(s.trim_end().len());
    s
}

/// A length in scene units, in a short readable form.
fn num(v: f64) -> String {
    if v == 0.0 {
        "0".to_string()
    } else if v.abs() >= 1e-3 && v.abs() < 1e5 {
        let s = format!("{v:.6}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        format!("{v:.3e}")
    }
}

/// What the step fields say about the largest error of the decoded values.
fn quantization_markdown(node: &CodedNode) -> String {
    let mut lines = Vec::new();
    for q in &node.quantized {
        let bits = q.bits.map_or(String::new(), |b| format!(", {b} bits"));
        let line = match (q.field, q.grid) {
            (f, Grid::Raw) => format!("`{f} 0`: raw floats, no quantization error"),
            (f, Grid::Decimal(d)) => format!("`{f} -{d}`: lossless decimal grid 10^-{d}{bits}: the written decimals decode exactly"),
            ("ang", Grid::Step(s)) => {
                let h = s as f64 / 2.0;
                format!("`ang {}`{bits}: each angle within ±{} rad (±{}°) of its original (half the step)", num(s as f64), num(h), num(h.to_degrees()))
            }
            ("axs", Grid::Step(s)) => format!("`axs {}`{bits}: each coded axis component within ±{} of its original (half the step)", num(s as f64), num(s as f64 / 2.0)),
            (f, Grid::Step(s)) => {
                let h = s as f64 / 2.0;
                let what = if f == "tex" { "texture coordinate" } else { "coordinate" };
                let dist = if f == "tex" { h * 2f64.sqrt() } else { h * 3f64.sqrt() };
                let dims = if f == "tex" { "√2" } else { "√3" };
                format!("`{f} {}`{bits}: each {what} within ±{} of its original (half the step, per axis); a point within {} (half-step·{dims}) — a bound, the original is not in the file", num(s as f64), num(h), num(dist))
            }
        };
        lines.push(format!("- {line}"));
    }
    if node.normal_grid > 0 {
        let m = node.normal_grid;
        lines.push(format!("- `nrm {m}`: normals on an integer grid of scale {m}, each within {}° of its original direction (asin(√3/(2·{m})))", num(wrl_scene::node_summary::normal_grid_turn_degrees(m))));
    }
    format!("**Quantization error**\n\n{}", lines.join("\n"))
}

fn vector(v: &[f32]) -> String {
    v.iter()
        .map(|x| plain_f32(*x))
        .collect::<Vec<_>>()
        .join(" ")
}

fn more(n: usize, unit: &str) -> String {
    let unit = if n == 1 {
        unit.strip_suffix('s').unwrap_or(unit)
    } else {
        unit
    };
    format!("  # … {} more {unit}\n", thousands(n as u64))
}

/// The first values as VRML text.
pub fn preview_markdown(values: &Values) -> String {
    let mut s = String::new();
    match values {
        Values::Mesh { points, .. } => {
            let faces = values.faces();
            s.push_str(&format!(
                "**Decoded preview** (first {} of {} points, first {} of {} faces)\n\n```vrml\ncoord Coordinate {{ point [\n",
                points.len().min(PREVIEW),
                thousands(points.len() as u64),
                faces.len().min(PREVIEW),
                thousands(faces.len() as u64)
            ));
            for p in points.iter().take(PREVIEW) {
                s.push_str(&format!("  {},\n", vector(p)));
            }
            if points.len() > PREVIEW {
                s.push_str(&more(points.len() - PREVIEW, "points"));
            }
            s.push_str("] }\ncoordIndex [\n");
            for f in faces.iter().take(PREVIEW) {
                s.push_str(&format!(
                    "  {} -1,\n",
                    f.iter()
                        .map(|i| i.to_string())
                        .collect::<Vec<_>>()
                        .join(" ")
                ));
            }
            if faces.len() > PREVIEW {
                s.push_str(&more(faces.len() - PREVIEW, "faces"));
            }
            s.push_str("]\n```");
        }
        Values::Interpolator { keys, values, dims } => {
            let n = values.len() / dims;
            s.push_str(&format!(
                "**Decoded preview** (first {} of {} keys and values)\n\n```vrml\nkey [ {}{} ]\nkeyValue [\n",
                keys.len().min(PREVIEW),
                thousands(keys.len() as u64),
                keys.iter().take(PREVIEW).map(|k| plain_f32(*k)).collect::<Vec<_>>().join(", "),
                if keys.len() > PREVIEW { ", …" } else { "" }
            ));
            for v in values.chunks_exact(*dims).take(PREVIEW) {
                s.push_str(&format!("  {},\n", vector(v)));
            }
            if n > PREVIEW {
                s.push_str(&more(n - PREVIEW, "values"));
            }
            s.push_str("]\n```");
        }
        Values::Points(points) => {
            s.push_str(&format!(
                "**Decoded preview** (first {} of {} points)\n\n```vrml\ncoord Coordinate {{ point [\n",
                points.len().min(PREVIEW),
                thousands(points.len() as u64)
            ));
            for p in points.iter().take(PREVIEW) {
                s.push_str(&format!("  {},\n", vector(p)));
            }
            if points.len() > PREVIEW {
                s.push_str(&more(points.len() - PREVIEW, "points"));
            }
            s.push_str("] }\n```");
        }
    }
    s
}

/// A mesh's faces as triangles (fans), skipping indices that name no point.
pub fn triangles(values: &Values) -> (Vec<[f32; 3]>, Vec<[u32; 3]>) {
    let Values::Mesh { points, .. } = values else {
        return (Vec::new(), Vec::new());
    };
    let n = points.len() as i64;
    let mut tris = Vec::new();
    for f in values.faces() {
        if f.iter().any(|&i| i < 0 || i as i64 >= n) {
            continue;
        }
        for k in 1..f.len().saturating_sub(1) {
            tris.push([f[0] as u32, f[k] as u32, f[k + 1] as u32]);
        }
    }
    (points.clone(), tris)
}

/// A mesh's thumbnail as a Markdown image with a PNG data URI, or `None` when there is
/// nothing to draw.
pub fn thumbnail_markdown(values: &Values) -> Option<String> {
    let (points, tris) = triangles(values);
    let png = wrl_thumbnail::render_png(&points, &tris, &wrl_thumbnail::Options::default()).ok()?;
    Some(format!(
        "![thumbnail](data:image/png;base64,{})",
        base64::engine::general_purpose::STANDARD.encode(png)
    ))
}

/// Sizes, error, preview and thumbnail of a coded node.
pub fn coded_markdown(
    view: &NodeView<'_>,
    node: &CodedNode,
    decoded: &[u8],
    thumbnail: bool,
) -> String {
    let coded = view.0.text();
    let (gz, level) = gzip_lens(&[coded, decoded]);
    let mut s = format!(
        "**Size**\n\n{}",
        size_table(
            &[
                ("coded (as written)", coded, gz[0]),
                ("decoded", decoded, gz[1])
            ],
            level
        )
    );
    s.push_str("\n\n");
    s.push_str(&quantization_markdown(node));
    s.push_str("\n\n");
    s.push_str(&preview_markdown(&node.values));
    if thumbnail && node.kind == Kind::Mesh {
        if let Some(img) = thumbnail_markdown(&node.values) {
            s.push_str("\n\n");
            s.push_str(&img);
        }
    }
    s
}

/// Sizes now and coded with the default options, the error coding would make, and (meshes)
/// a thumbnail.
pub fn plain_markdown(doc: &Document, view: &NodeView<'_>, thumbnail: bool) -> String {
    let now = view.0.text();
    let mut s = String::from("**Size**\n\n");
    match node_summary::coded_text(
        doc.tree(),
        view,
        &doc.coding_options(&EncodeOptions::default()),
    ) {
        Ok((coded, summary)) => {
            let (gz, level) = gzip_lens(&[now, &coded]);
            let (a, b) = (gz[0], gz[1]);
            s.push_str(&size_table(
                &[("now", now, a), ("coded (default options)", &coded, b)],
                level,
            ));
            let saved = |x: usize, y: usize| {
                if x > 0 {
                    format!("{:.0}%", 100.0 * (x as f64 - y as f64) / x as f64)
                } else {
                    "–".to_string()
                }
            };
            s.push_str(&format!(
                "\n\nCoding would save {} of the bytes, {} after gzip.",
                saved(now.len(), coded.len()),
                saved(a, b)
            ));
            let unit = if summary.coded_type == "CodedOrientationInterpolator" {
                "°"
            } else {
                " scene units"
            };
            s.push_str(&format!("\n\n**Quantization error** (coded with the default options): at most {}{unit} (the actual largest error of the decoded values). {}", num(summary.max_error), summary.detail));
        }
        Err(why) => {
            let (gz, level) = gzip_lens(&[now]);
            s.push_str(&size_table(&[("now", now, gz[0])], level));
            s.push_str(&format!("\n\nNot coded with the default options: {why}"));
        }
    }
    if thumbnail {
        if let Some(img) = node_summary::plain_values(view)
            .as_ref()
            .filter(|v| matches!(v, Values::Mesh { .. }))
            .and_then(thumbnail_markdown)
        {
            s.push_str("\n\n");
            s.push_str(&img);
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gzip_of_nothing_is_the_header_and_trailer() {
        assert_eq!(gzip_size(b"", 9), 20);
        assert!(gzip_size(&[b'a'; 10_000], 9) < 100);
        let big = vec![b'7'; HOVER_GZIP9_LIMIT + 1];
        assert_eq!(
            gzip_lens(&[b"small", &big]).1,
            6,
            "a big text is measured at level 6"
        );
        assert_eq!(gzip_lens(&[b"small"]).1, 9);
    }

    #[test]
    fn preview_of_a_mesh_lists_the_first_points_and_faces() {
        let points: Vec<[f32; 3]> = (0..10).map(|i| [i as f32, 0.5, -1.0]).collect();
        let coord_index: Vec<i32> = (0..9).flat_map(|i| [0, i, i + 1, -1]).collect();
        let p = preview_markdown(&Values::Mesh {
            points,
            coord_index,
        });
        assert!(p.starts_with("**Decoded preview** (first 8 of 10 points, first 8 of 9 faces)\n\n```vrml\ncoord Coordinate { point [\n  0 0.5 -1,\n  1 0.5 -1,\n"), "{p}");
        assert!(
            p.contains("  7 0.5 -1,\n  # … 2 more points\n] }\ncoordIndex [\n  0 0 1 -1,\n"),
            "{p}"
        );
        assert!(p.ends_with("  0 7 8 -1,\n  # … 1 more face\n]\n```"), "{p}");
    }

    #[test]
    fn quantization_says_what_each_grid_promises() {
        use wrl_scene::node_summary::Quantized;
        let node = |field, grid, bits| CodedNode {
            kind: Kind::Mesh,
            values: Values::Mesh {
                points: Vec::new(),
                coord_index: Vec::new(),
            },
            quantized: vec![Quantized { field, grid, bits }],
            code_words: 0,
            normal_grid: 0,
        };
        let q = quantization_markdown(&node("pos", Grid::Step(0.5), Some(3)));
        assert_eq!(q, "**Quantization error**\n\n- `pos 0.5`, 3 bits: each coordinate within ±0.25 of its original (half the step, per axis); a point within 0.433013 (half-step·√3) — a bound, the original is not in the file");
        assert!(quantization_markdown(&node("pos", Grid::Raw, None))
            .contains("`pos 0`: raw floats, no quantization error"));
        assert!(quantization_markdown(&node("pos", Grid::Decimal(3), Some(11))).contains("`pos -3`: lossless decimal grid 10^-3, 11 bits: the written decimals decode exactly"));
        assert!(
            quantization_markdown(&node("ang", Grid::Step(0.02), Some(8)))
                .contains("`ang 0.02`, 8 bits: each angle within ±0.01 rad (±0.572958°)")
        );
        let normals = CodedNode {
            normal_grid: 50,
            ..node("pos", Grid::Step(0.5), Some(3))
        };
        assert!(quantization_markdown(&normals).ends_with("\n- `nrm 50`: normals on an integer grid of scale 50, each within 0.992442° of its original direction (asin(√3/(2·50)))"), "{}", quantization_markdown(&normals));
    }

    #[test]
    fn numbers_read_short() {
        assert_eq!(num(0.5), "0.5");
        assert_eq!(num(0.000122), "1.220e-4");
        assert_eq!(num(12.25), "12.25");
    }
}
