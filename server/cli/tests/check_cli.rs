//! `wrlc check` as a user runs it: text and JSON output, stdin, exit codes.

mod run_wrlc;

fn run(args: &[&str], stdin: &str) -> (i32, String) {
    let (code, out, _) = run_wrlc::wrlc(args, stdin.as_bytes());
    (code, String::from_utf8(out).unwrap())
}

#[test]
fn text_output_names_path_line_column_severity_and_code() {
    let scene = "#VRML V2.0 utf8\nShape {\n  appearance Appearance { material Material { diffuseColour 1 0 0 } }\n}\n";
    let (code, out) = run(&["check", "-"], scene);
    assert_eq!(code, 1);
    assert_eq!(
        out,
        "-:3:47: error: Material has no field 'diffuseColour'; did you mean 'diffuseColor'? [unknown-field]\n"
    );
}

#[test]
fn json_output_has_ranges() {
    let scene = "#VRML V2.0 utf8\nTransform { translation 1 2 }\n";
    let (code, out) = run(&["check", "--format", "json", "-"], scene);
    assert_eq!(code, 1);
    let d: serde_json::Value = serde_json::from_str(out.lines().next().unwrap()).unwrap();
    assert_eq!(d["code"], "value-count");
    assert_eq!(
        (d["line"].as_u64(), d["column"].as_u64()),
        (Some(2), Some(25))
    );
    assert_eq!(
        (d["end_line"].as_u64(), d["end_column"].as_u64()),
        (Some(2), Some(28))
    );
    assert_eq!(d["severity"], "error");
}

#[test]
fn clean_file_exits_zero_and_warnings_do_not_fail() {
    let (code, out) = run(
        &["check", "-"],
        "#VRML V2.0 utf8\nShape { geometry Box {} }\n",
    );
    assert_eq!((code, out.as_str()), (0, ""));
    let (code, out) = run(&["check", "-"], "#VRML V2.0\nShape { geometry Box {} }\n");
    assert_eq!(code, 0);
    assert!(
        out.contains("warning:") && out.contains("[header-bad]"),
        "{out}"
    );
}

#[test]
fn missing_file_is_an_error_not_a_panic() {
    let (code, out) = run(&["check", "/nonexistent/scene.wrl"], "");
    assert_eq!(code, 1);
    assert!(
        out.starts_with("/nonexistent/scene.wrl:1:1: error: cannot read the file")
            && out.ends_with("[read-error]\n"),
        "{out}"
    );
}
