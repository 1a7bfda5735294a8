//! In X_ITE (headless Chromium, tests/browser/run.mjs): the coded meshes that others see render
//! like their decoded twin. A small scene holds (a) a mesh whose Coordinate is DEF'd and USE'd by
//! a second IndexedFaceSet with other faces (the first coded with `order`, docs/coded-format.md
//! §7.1: the browser decoder writes the decoded points into that Coordinate, in their own order;
//! the second coded on those points, §7.3), and (b) a
//! PROTO whose IndexedFaceSet has `texCoord IS texCoord` (coded with `plain`, §7.2), instanced
//! with a TextureCoordinate and a PixelTexture, so the texture coordinates show. The coded scene
//! (decoders embedded) and the scene `wrlc decode` makes of it must give the same pixels, and
//! X_ITE must load the coded declarations without a console error (an IS mapping it finds
//! incompatible, a Script error, a decoder report). Skips without the browser tools, except
//! under CI.

use std::fmt::Write as _;

use serde_json::{json, Value};

mod browser_support;
use browser_support::{artifacts_dir, run_scenes, tools, wrlc};

/// Quads a side of the grids: enough points that coding pays for the embedded decoders (the
/// whole-file rule of docs/coded-format.md §11.11 keeps a small file as it is).
const N: usize = 48;

/// A grid of n × n quads in the plane z = `z`, its points with uneven decimals (so that coding
/// shrinks the text), and the quads of its lower (or upper) half.
fn grid(n: usize, z: f64) -> (String, String, String) {
    let mut points = String::new();
    for j in 0..=n {
        for i in 0..=n {
            let (x, y) = (
                i as f64 / n as f64 * 4.0 - 2.0,
                j as f64 / n as f64 * 4.0 - 2.0,
            );
            let bump = 0.15 * ((i * 7 + j * 3) % 5) as f64 / 5.0;
            write!(points, "{:.4} {:.4} {:.4}, ", x, y, z + bump).unwrap();
        }
    }
    let quad = |i: usize, j: usize| {
        let v = |a: usize, b: usize| b * (n + 1) + a;
        format!(
            "{} {} {} {} -1 ",
            v(i, j),
            v(i + 1, j),
            v(i + 1, j + 1),
            v(i, j + 1)
        )
    };
    let (mut lower, mut upper) = (String::new(), String::new());
    for j in 0..n {
        for i in 0..n {
            if j < n / 2 { &mut lower } else { &mut upper }.push_str(&quad(i, j));
        }
    }
    (points, lower, upper)
}

fn scene() -> String {
    let (points, lower, upper) = grid(N, 0.0);
    let (tpoints, all, _) = {
        let (p, l, u) = grid(N, -1.0);
        (p, format!("{l}{u}"), ())
    };
    let mut tex = String::new();
    for j in 0..=N {
        for i in 0..=N {
            write!(
                tex,
                "{:.3} {:.3}, ",
                i as f64 / N as f64,
                j as f64 / N as f64
            )
            .unwrap();
        }
    }
    format!(
        "#VRML V2.0 utf8
Viewpoint {{ position 0 0 12 }}
PROTO TexturedSheet [ exposedField SFNode texCoord NULL ] {{
  Transform {{ translation -2.5 0 1 children Shape {{
    appearance Appearance {{ texture PixelTexture {{ image 2 2 3 0xFF2020 0x20FF20 0x2020FF 0xFFFF20 }} }}
    geometry IndexedFaceSet {{ coord Coordinate {{ point [ {tpoints} ] }} coordIndex [ {all} ] texCoord IS texCoord }}
  }} }}
}}
TexturedSheet {{ texCoord TextureCoordinate {{ point [ {tex} ] }} }}
Transform {{ translation 2.5 0 0 children Shape {{
  appearance Appearance {{ material Material {{ diffuseColor 0.9 0.6 0.2 }} }}
  geometry IndexedFaceSet {{ solid FALSE coord DEF SHARED Coordinate {{ point [ {points} ] }} coordIndex [ {lower} ] }}
}} }}
Transform {{ translation 2.5 0 0.5 children Shape {{
  appearance Appearance {{ material Material {{ diffuseColor 0.2 0.6 0.9 }} }}
  geometry IndexedFaceSet {{ solid FALSE coord USE SHARED coordIndex [ {upper} ] }}
}} }}
"
    )
}

#[test]
fn shared_coordinates_and_is_bound_texture_coordinates_render_like_the_decoded_scene() {
    let Some(dir) = tools() else { return };
    let work = std::env::temp_dir().join(format!("wrlc-browser-shared-{}", std::process::id()));
    std::fs::create_dir_all(&work).unwrap();
    let path = |v: &str| work.join(format!("shared.{v}.wrl"));
    std::fs::write(path("original"), scene()).unwrap();
    wrlc(&[
        "encode",
        "--force",
        path("original").to_str().unwrap(),
        "-o",
        path("coded").to_str().unwrap(),
    ]);
    let coded = std::fs::read_to_string(path("coded")).unwrap();
    // Every mesh is coded, with the new fields, and the decoders embedded: the two that others
    // see, and the one on the shared Coordinate (§7.3: its faces and its map into SHARED).
    assert_eq!(
        coded.matches("CodedIndexedFaceSet {").count(),
        3,
        "three coded meshes:\n{coded}"
    );
    assert!(coded.contains("plain [\"texCoord\"]"), "{coded}");
    assert!(
        coded.contains("coord USE SHARED") && coded.contains("plain [\"coord\"]"),
        "{coded}"
    );
    assert_eq!(coded.matches("order [").count(), 3, "{coded}");
    assert!(coded.contains("url \"javascript:"), "decoders embedded");
    wrlc(&[
        "decode",
        path("coded").to_str().unwrap(),
        "-o",
        path("decoded").to_str().unwrap(),
    ]);
    let artifacts = artifacts_dir().join("shared-and-is");
    let _ = std::fs::remove_dir_all(&artifacts);
    std::fs::create_dir_all(&artifacts).unwrap();
    let spec = work.join("spec.json");
    let renders = [
        ("original", "original"),
        ("coded", "coded"),
        ("decoded", "decoded"),
    ];
    std::fs::write(
        &spec,
        serde_json::to_vec_pretty(&json!({
            "out": artifacts,
            "scenes": [{
                "name": "shared", "times": [0.25], "start": [], "fit": false,
                "renders": renders.iter().map(|(l, v)| json!({"label": l, "file": path(v)})).collect::<Vec<_>>(),
                "comparisons": [
                    {"a": "decoded", "b": "coded", "threshold": 0},
                    {"a": "original", "b": "coded", "threshold": 8},
                ],
            }],
        }))
        .unwrap(),
    )
    .unwrap();
    let report_json = run_scenes(&dir, &spec);
    let report: Value = serde_json::from_slice(&report_json).expect("a JSON report");
    let scene = &report["scenes"][0];
    let mut failures = Vec::new();
    for (label, _) in renders {
        let render = &scene["renders"][label];
        for m in render["console"].as_array().into_iter().flatten() {
            let text = m["text"].as_str().unwrap_or("");
            eprintln!("{label} console ({}): {text}", m["type"]);
            // (A resource the static server does not have, as the page's favicon, is no
            // message of X_ITE's.)
            let network = text.starts_with("Failed to load resource");
            let is_error = !network && m["type"] == "error"
                || m["type"] == "pageerror"
                || text.contains("incompatible")
                || text.contains("JavaScript Error")
                || text.contains("CodedIndexedFaceSet:");
            if is_error {
                failures.push(format!("{label}: {text}"));
            }
        }
        if let Some(e) = render["error"].as_str() {
            failures.push(format!("{label}: {e}"));
        }
    }
    for c in scene["comparisons"].as_array().unwrap() {
        for f in c["frames"].as_array().unwrap() {
            let (changed, beyond) = (
                f["changed"].as_u64().unwrap_or(u64::MAX),
                f["beyond"].as_u64(),
            );
            eprintln!("{}~{}: {f}", c["a"], c["b"]);
            if c["a"] == "decoded" && changed != 0 {
                failures.push(format!("coded and decoded differ in {changed} pixels: {f}"));
            }
            if c["a"] == "original"
                && beyond.is_some_and(|b| b > f["scenePixels"].as_u64().unwrap_or(0) / 100)
            {
                failures.push(format!(
                    "coded and original differ beyond the threshold: {f}"
                ));
            }
        }
    }
    let _ = std::fs::remove_dir_all(&work);
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
