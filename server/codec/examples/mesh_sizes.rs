//! Compressed size of coded meshes: the coded `coordIndex` and `coord.point` written as the
//! scene writer writes them (tokens one space apart, 24 a line; the anchor as the shortest f32
//! text), compressed with `gzip -9`, in bits per vertex, for delta and parallelogram prediction
//! at 10, 12 and 14 position bits, on the generated 1M-triangle sphere and on
//! `meshes/WAIST.wrl`.
//!
//! Run: `cargo run --release -p wrl-codec --example mesh_sizes`
//!
//! Sizes come from the system `gzip -9` (flate2 at level 9 if there is no `gzip`). "bits per
//! vertex" divides by the number of coded vertices N (the length of `coord.point`). The
//! `plain` rows are the same two arrays of the uncoded IndexedFaceSet: WAIST's own text, and
//! the sphere as the scene generator writes it (4 decimals). Results: docs/codec-benchmarks.md.

use std::io::Write as _;
use std::process::{Command, Stdio};

use wrl_codec::mesh::{
    encode_mesh_report, GeometryCoding, MeshInput, MeshOptions, PredictorChoice,
};

#[path = "../benches/support/inputs.rs"]
mod inputs;

use inputs::{sphere_1m, triangles, waist};

// ---- text and gzip ----------------------------------------------------------------------------

/// `[a b c …]` with a line break every 24 tokens, as `wrl_scene`'s writer does.
fn token_list(tokens: impl IntoIterator<Item = String>) -> String {
    let mut out = String::from("[");
    for (i, t) in tokens.into_iter().enumerate() {
        if i > 0 {
            out.push(if i % 24 == 0 { '\n' } else { ' ' });
        }
        out.push_str(&t);
    }
    out.push(']');
    out
}

/// The plain IFS text of the sphere: `coordIndex [a b c -1, …]` and `point [x y z, …]` with
/// 4 decimals and no trailing zeros, as wrl-scenegen writes numbers.
fn plain_text(input: &MeshInput) -> Vec<u8> {
    let num = |x: f32| {
        let s = format!("{:.4}", x);
        let s = s.trim_end_matches('0').trim_end_matches('.').to_string();
        if s == "-0" {
            "0".to_string()
        } else {
            s
        }
    };
    let mut out = String::from("coordIndex [");
    for f in input
        .coord_index
        .split(|&v| v == -1)
        .filter(|f| !f.is_empty())
    {
        for v in f {
            out.push_str(&format!("{v} "));
        }
        out.push_str("-1,\n");
    }
    out.push_str("]\npoint [");
    for p in &input.points {
        out.push_str(&format!("{} {} {},\n", num(p[0]), num(p[1]), num(p[2])));
    }
    out.push(']');
    out.into_bytes()
}

fn gzip9(bytes: &[u8]) -> usize {
    if let Ok(mut child) = Command::new("gzip")
        .arg("-9")
        .arg("-c")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
    {
        let mut stdin = child.stdin.take().unwrap();
        let data = bytes.to_vec();
        let writer = std::thread::spawn(move || stdin.write_all(&data));
        let out = child.wait_with_output().expect("gzip runs");
        writer.join().unwrap().expect("write to gzip");
        assert!(out.status.success());
        return out.stdout.len();
    }
    let mut e = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::best());
    e.write_all(bytes).unwrap();
    e.finish().unwrap().len()
}

fn report(name: &str, input: &MeshInput, plain: &[u8]) {
    let tris = triangles(&input.coord_index);
    println!(
        "\n## {name}: {} points, {tris} triangles",
        input.points.len()
    );
    println!();
    println!("| predictor | bits | N | text bytes | gzip -9 bytes | bits/vertex | coordIndex alone | coord.point alone | max error |");
    println!("|---|---|---|---|---|---|---|---|---|");
    let mut n_ref = 0;
    for (pname, pred) in [
        ("delta", PredictorChoice::Delta),
        ("parallelogram", PredictorChoice::Parallelogram),
        ("auto", PredictorChoice::Auto),
    ] {
        for bits in [10, 12, 14] {
            let o = MeshOptions {
                positions: GeometryCoding::Bits(bits),
                predictor: pred,
                ..MeshOptions::default()
            };
            let (c, rep) = encode_mesh_report(input, &o).expect("codes");
            let n = c.coord.len();
            n_ref = n;
            let ci = token_list(c.coord_index.iter().map(|v| v.to_string()));
            let pt = token_list(c.coord.point_tokens());
            let both = format!("{ci}\n{pt}");
            let (gz, gci, gpt) = (
                gzip9(both.as_bytes()),
                gzip9(ci.as_bytes()),
                gzip9(pt.as_bytes()),
            );
            let bpv = |b: usize| b as f64 * 8.0 / n as f64;
            let shown = if pred == PredictorChoice::Auto {
                format!(
                    "auto (chose {})",
                    if c.pred == 1 {
                        "parallelogram"
                    } else {
                        "delta"
                    }
                )
            } else {
                pname.into()
            };
            println!(
                "| {shown} | {bits} | {n} | {} | {gz} | **{:.2}** | {:.2} | {:.2} | {:.2e} |",
                both.len(),
                bpv(gz),
                bpv(gci),
                bpv(gpt),
                rep.position_error
            );
        }
    }
    let gz = gzip9(plain);
    println!(
        "| plain IFS text | - | {} | {} | {gz} | {:.2} (per input point: {:.2}) | | | |",
        n_ref,
        plain.len(),
        gz as f64 * 8.0 / n_ref as f64,
        gz as f64 * 8.0 / input.points.len() as f64
    );
}

fn main() {
    let sphere = sphere_1m();
    let plain = plain_text(&sphere);
    report(
        "sphere_1M (bumpy_sphere 501x1000, all triangles)",
        &sphere,
        &plain,
    );
    match waist() {
        Some((input, plain)) => report("meshes/WAIST.wrl", &input, &plain),
        None => eprintln!("no corpus: WAIST skipped"),
    }
}
