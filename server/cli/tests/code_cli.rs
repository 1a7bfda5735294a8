//! `wrlc encode` and `wrlc decode` as a user runs them: outputs, gzip, --in-place, syntax
//! errors and --force, refusals on stderr, decode errors with positions.

use std::io::Read;
use std::path::PathBuf;

mod run_wrlc;
use run_wrlc::wrlc;

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("wrlc-code-cli-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A scene with a shared Coordinate (left uncoded), a 30 x 30 grid and a 60-key interpolator,
/// big enough for coding to pay off after gzip. One node per line.
fn scene() -> String {
    let n = 30;
    let mut points = Vec::new();
    let mut index = Vec::new();
    for i in 0..n {
        for j in 0..n {
            points.push(format!(
                "{} {:.3} {}",
                i,
                ((i * 7 + j * 13) % 17) as f64 / 10.0,
                j
            ));
            if i + 1 < n && j + 1 < n {
                let v = i * n + j;
                index.push(format!("{} {} {} {} -1", v, v + 1, v + n + 1, v + n));
            }
        }
    }
    let keys: Vec<String> = (0..60).map(|k| format!("{:.4}", k as f64 / 59.0)).collect();
    let values: Vec<String> = (0..60)
        .map(|k| {
            format!(
                "{:.3} {:.3} 0",
                (k as f64 / 9.0).sin(),
                (k as f64 / 9.0).cos()
            )
        })
        .collect();
    format!(
        "#VRML V2.0 utf8\nDEF Shared Coordinate {{ point [ 0 0 0, 1 0 0, 1 1 0 ] }}\nShape {{ geometry IndexedFaceSet {{ coord USE Shared coordIndex [ 0 1 2 -1 ] }} }}\nShape {{ geometry IndexedFaceSet {{ coord Coordinate {{ point [ {} ] }} coordIndex [ {} ] }} }}\nDEF Mover PositionInterpolator {{ key [ {} ] keyValue [ {} ] }}\n",
        points.join(", "),
        index.join(" "),
        keys.join(" "),
        values.join(", ")
    )
}

#[test]
fn encode_to_stdout_reports_refusals_and_decodes_back() {
    let (code, coded, stderr) = wrlc(&["encode", "-"], scene().as_bytes());
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stderr.contains(
            // A one-triangle mesh on a shared Coordinate: its coded form is longer.
            "-:3:18: warning: IndexedFaceSet left uncoded: coding would not make it smaller"
        ),
        "{stderr}"
    );
    let coded = String::from_utf8(coded).unwrap();
    assert!(
        coded.contains("CodedIndexedFaceSet")
            && coded.contains("DEF Mover CodedPositionInterpolator")
    );
    assert!(
        coded.contains("DEF Shared Coordinate { point [ 0 0 0, 1 0 0, 1 1 0 ] }"),
        "what is not coded stays byte for byte"
    );
    let (code, decoded, stderr) = wrlc(&["decode", "-"], coded.as_bytes());
    assert_eq!(code, 0, "{stderr}");
    let decoded = String::from_utf8(decoded).unwrap();
    assert!(
        !decoded.contains("Coded") && !decoded.contains("PROTO"),
        "{decoded}"
    );
    assert_eq!(
        decoded.lines().take(3).collect::<Vec<_>>(),
        scene().lines().take(3).collect::<Vec<_>>()
    );
}

#[test]
fn format_3_with_any_decoders_decodes_back_like_format_2() {
    let decoded = |format: &str, decoders: &str| {
        let args = ["encode", "--format", format, "--decoders", decoders, "-"];
        let (code, coded, stderr) = wrlc(&args, scene().as_bytes());
        assert_eq!(code, 0, "{stderr}");
        let coded = String::from_utf8(coded).unwrap();
        let (code, back, stderr) = wrlc(&["decode", "-"], coded.as_bytes());
        assert_eq!(code, 0, "{stderr}");
        (coded, String::from_utf8(back).unwrap())
    };
    let (coded2, back2) = decoded("2", "none");
    assert!(!coded2.contains("version 3"), "{coded2}");
    // The same values; version 3 gives coordIndex back on a line of its own.
    let words = |t: &str| t.split_whitespace().map(str::to_string).collect::<Vec<_>>();
    for decoders in [
        "none",
        "embed",
        "extern:https://example.org/wrlc-decoders.wrl",
    ] {
        let (coded3, back3) = decoded("3", decoders);
        assert!(
            coded3.contains("version 3") && coded3.contains("data \""),
            "{coded3}"
        );
        // With decoders, the mesh decoder's Script reads data.
        assert_eq!(
            coded3.contains("field SFString data IS data"),
            decoders == "embed",
            "{coded3}"
        );
        assert_eq!(words(&back3), words(&back2), "--decoders {decoders}");
    }
}

#[test]
fn a_file_with_syntax_errors_is_not_coded_unless_forced() {
    let broken = format!("{}Transform {{ children [ \n", scene());
    let (code, out, stderr) = wrlc(&["encode", "-"], broken.as_bytes());
    assert_eq!(code, 1);
    assert!(out.is_empty());
    assert!(
        stderr.contains("-:6:23: error: expected ']' to close the value list")
            && stderr.contains("[syntax]")
            && stderr.contains("--force"),
        "{stderr}"
    );
    let (code, out, _) = wrlc(&["encode", "--force", "-"], broken.as_bytes());
    assert_eq!(code, 0);
    assert!(String::from_utf8(out)
        .unwrap()
        .contains("CodedPositionInterpolator"));
}

#[test]
fn gzip_by_name_in_place_and_directories() {
    let dir = temp("files");
    let a = dir.join("a.wrl");
    std::fs::write(&a, scene()).unwrap();
    let gz = dir.join("a.wrz");
    let (code, _, stderr) = wrlc(
        &["encode", a.to_str().unwrap(), "-o", gz.to_str().unwrap()],
        b"",
    );
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stderr.contains("gzip -9") && stderr.contains("2 of 3 nodes coded"),
        "{stderr}"
    );
    let raw = std::fs::read(&gz).unwrap();
    assert_eq!(&raw[..2], &[0x1f, 0x8b], "a .wrz output is gzip");
    let mut text = String::new();
    flate2_read(&raw).read_to_string(&mut text).unwrap();
    assert!(text.contains("CodedIndexedFaceSet"));
    // --in-place decodes the gzip file back into plain text at the same path.
    let (code, _, stderr) = wrlc(&["decode", "--in-place", gz.to_str().unwrap()], b"");
    assert_eq!(code, 0, "{stderr}");
    let raw = std::fs::read(&gz).unwrap();
    assert_eq!(&raw[..2], &[0x1f, 0x8b], "--in-place keeps gzip");
    let mut text = String::new();
    flate2_read(&raw).read_to_string(&mut text).unwrap();
    assert!(text.contains("PositionInterpolator") && !text.contains("Coded"));
    // A directory needs -o DIR and keeps its layout.
    std::fs::create_dir_all(dir.join("sub")).unwrap();
    std::fs::write(dir.join("sub/b.wrl"), scene()).unwrap();
    let out = temp("out");
    let (code, _, stderr) = wrlc(
        &["encode", dir.to_str().unwrap(), "-o", out.to_str().unwrap()],
        b"",
    );
    assert_eq!(code, 0, "{stderr}");
    assert!(out.join("a.wrl").is_file() && out.join("sub/b.wrl").is_file());
    let (code, _, stderr) = wrlc(&["encode", dir.to_str().unwrap()], b"");
    assert_eq!(code, 2);
    assert!(stderr.contains("-o DIR or --in-place"), "{stderr}");
    std::fs::remove_dir_all(dir).unwrap();
    std::fs::remove_dir_all(out).unwrap();
}

fn flate2_read(bytes: &[u8]) -> impl Read + '_ {
    flate2::read::GzDecoder::new(bytes)
}

#[test]
fn a_corrupt_coded_node_fails_with_a_position_and_is_left_as_it_is() {
    let coded = "#VRML V2.0 utf8\nShape { geometry CodedIndexedFaceSet {\n  coord Coordinate { point [ 0 1 0 1.0 0.0 1.0 ] }\n  coordIndex [ 2 1 7 ]\n  pos 1.0 } }\n";
    let (code, out, stderr) = wrlc(&["decode", "-"], coded.as_bytes());
    assert_eq!(code, 1);
    assert!(
        out.is_empty(),
        "nothing is written when a node does not decode"
    );
    assert!(
        stderr.starts_with("-:4:")
            && stderr.contains("error: CodedIndexedFaceSet does not decode: coordIndex"),
        "{stderr}"
    );
}

#[test]
fn json_report() {
    let dir = temp("json");
    let a = dir.join("a.wrl");
    std::fs::write(&a, scene()).unwrap();
    let (code, _, stderr) = wrlc(
        &[
            "encode",
            "--json",
            a.to_str().unwrap(),
            "-o",
            dir.join("c.wrl").to_str().unwrap(),
        ],
        b"",
    );
    assert_eq!(code, 0);
    let report: serde_json::Value = serde_json::from_str(stderr.lines().next().unwrap()).unwrap();
    assert_eq!(report["nodes"].as_array().unwrap().len(), 3);
    assert_eq!(report["nodes"][0]["coded"], false);
    assert!(report["sizes"]["gzip_after"].as_u64().unwrap() > 0);
    // A small file is measured with the paper's gzip -9, and the report says so.
    assert_eq!(report["sizes"]["gzip_level"], 9);
    let gz_before = report["sizes"]["gzip_before"].as_u64().unwrap() as usize;
    let original = std::fs::read(&a).unwrap();
    let mut enc = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::best());
    std::io::Write::write_all(&mut enc, &original).unwrap();
    assert_eq!(gz_before, enc.finish().unwrap().len());
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn stats_gives_the_tables_and_the_sizes() {
    let (code, out, stderr) = wrlc(&["stats", "--json", "-"], scene().as_bytes());
    assert_eq!(code, 0, "{stderr}");
    let s: serde_json::Value = serde_json::from_slice(&out).unwrap();
    let meshes = s["meshes"].as_array().unwrap();
    assert_eq!(meshes.len(), 2);
    assert_eq!(meshes[0]["refused"], "its coord node is shared (USE)");
    assert_eq!(
        (
            meshes[1]["positions"].as_u64(),
            meshes[1]["polygons"].as_u64(),
            meshes[1]["holes"].as_u64(),
            meshes[1]["components"].as_u64()
        ),
        (Some(900), Some(841), Some(1), Some(1))
    );
    assert_eq!(s["position_interpolators"][0]["keys"], 60);
    assert_eq!(s["position_interpolators"][0]["node"], "Mover");
    assert!(s["summary"]["gzip_coded"].as_u64() < s["summary"]["gzip_plain"].as_u64());
    let (code, out, _) = wrlc(&["stats", "-"], scene().as_bytes());
    assert_eq!(code, 0);
    let text = String::from_utf8(out).unwrap();
    assert!(
        text.contains("Table 1: IndexedFaceSets")
            && text.contains("Table 2: PositionInterpolators")
            && text.contains("Summary:"),
        "{text}"
    );
}

#[test]
fn decoders_travel_embedded_extern_or_not_at_all() {
    let text = scene();
    let mut decoded = Vec::new();
    let mut sizes = Vec::new();
    for (mode, must_have) in [
        ("embed", "url \"javascript:"),
        (
            "extern:https://example.org/w/wrlc-decoders.wrl",
            "[ \"https://example.org/w/wrlc-decoders.wrl#CodedIndexedFaceSet\" ]",
        ),
        ("none", "] { IndexedFaceSet { ccw IS ccw"),
    ] {
        let (code, coded, stderr) = wrlc(&["encode", "--decoders", mode, "-"], text.as_bytes());
        assert_eq!(code, 0, "{mode}: {stderr}");
        let coded = String::from_utf8(coded).unwrap();
        assert!(coded.contains(must_have), "{mode}:\n{coded}");
        assert_eq!(
            coded.contains("EXTERNPROTO"),
            mode.starts_with("extern:"),
            "{mode}"
        );
        // The declarations add no diagnostic (the scene's own top-level Coordinate is one).
        let messages = |t: &str| {
            let out = wrlc(&["check", "-"], t.as_bytes()).1;
            String::from_utf8_lossy(&out)
                .lines()
                .map(|l| l.split_once(": ").map_or(l, |(_, m)| m).to_string())
                .collect::<Vec<_>>()
        };
        assert_eq!(messages(&coded), messages(&text), "{mode}");
        sizes.push(coded.len());
        let (code, back, stderr) = wrlc(&["decode", "-"], coded.as_bytes());
        assert_eq!(code, 0, "{mode}: {stderr}");
        decoded.push(back);
    }
    assert!(
        decoded.iter().all(|d| *d == decoded[0]),
        "the decoders' travel changes nothing about the nodes"
    );
    assert!(
        !String::from_utf8_lossy(&decoded[0]).contains("PROTO"),
        "decoding removes every kind of declaration"
    );
    assert!(
        sizes[0] > sizes[2] + 4000,
        "embedded decoders are in the file: {sizes:?}"
    );

    let (code, _, stderr) = wrlc(&["encode", "--decoders", "extern:", "-"], text.as_bytes());
    assert_eq!(code, 2, "an empty URL is a bad argument: {stderr}");
    assert!(stderr.contains("--decoders"), "{stderr}");
}

#[test]
fn the_decoder_file_declares_what_extern_names() {
    let dir = temp("decoders");
    let (code, _, stderr) = wrlc(&["decoders", "-o", dir.to_str().unwrap()], b"");
    assert_eq!(code, 0, "{stderr}");
    let file = dir.join("wrlc-decoders.wrl");
    let text = std::fs::read_to_string(&file).unwrap();
    for t in [
        "CodedIndexedFaceSet",
        "CodedPositionInterpolator",
        "CodedOrientationInterpolator",
        "CodedPointSet",
    ] {
        assert!(text.contains(&format!("PROTO {t} [")), "{t}");
    }
    assert_eq!(text.matches("url \"javascript:").count(), 4);
    let (code, out, stderr) = wrlc(&["check", file.to_str().unwrap()], b"");
    assert_eq!(code, 0, "{}{stderr}", String::from_utf8_lossy(&out));
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn the_whole_file_rule_counts_the_embedded_decoders() {
    // A 12 x 12 grid: the coded node saves less than the embedded decoders cost after gzip,
    // but more than the bare declarations do.
    let n = 12;
    let mut points = Vec::new();
    let mut index = Vec::new();
    for i in 0..n {
        for j in 0..n {
            points.push(format!(
                "{i} {:.3} {j}",
                ((i * 7 + j * 13) % 17) as f64 / 10.0
            ));
            if i + 1 < n && j + 1 < n {
                let v = i * n + j;
                index.push(format!("{} {} {} {} -1", v, v + 1, v + n + 1, v + n));
            }
        }
    }
    let text = format!("#VRML V2.0 utf8\nShape {{ geometry IndexedFaceSet {{ coord Coordinate {{ point [ {} ] }} coordIndex [ {} ] }} }}\n", points.join(", "), index.join(" "));
    let (code, out, stderr) = wrlc(&["encode", "-"], text.as_bytes());
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(out, text.as_bytes(), "left as it is");
    assert!(stderr.contains("coding would make the file larger after gzip (the coded PROTO declarations and their decoders cost more than the nodes save)"), "{stderr}");
    let (code, out, stderr) = wrlc(&["encode", "--decoders", "none", "-"], text.as_bytes());
    assert_eq!(code, 0, "{stderr}");
    assert!(
        String::from_utf8(out)
            .unwrap()
            .contains("CodedIndexedFaceSet {"),
        "without decoders the same node pays: {stderr}"
    );
}
