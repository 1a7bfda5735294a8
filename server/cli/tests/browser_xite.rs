//! End to end in a real web browser: corpus scenes and their coded forms (`wrlc encode`, default
//! options and `--lossless`, decoders embedded) are rendered by X_ITE in headless Chromium and
//! the frames compared pixel by pixel (tests/browser/run.mjs; docs/browser.md has the method, the
//! thresholds and why).
//!
//! For every scene, at each of its scene times (three for animated scenes):
//! - the original rendered twice gives byte-identical frames (the controlled clock works);
//! - the coded scene, decoded by the JavaScript decoders in X_ITE, renders like the plain scene
//!   that `wrlc decode` makes of the same coded file: no pixel differs, but for depth ties
//!   (at most 0.01% of the scene's pixels, see EXACT_SLACK);
//! - default options: at least 99% of the scene's pixels are within a colour difference of 8 (of
//!   255, largest channel, silhouettes moved by one pixel forgiven) of the original;
//! - lossless: the pixels that differ from the original are counted and shown (faces come in
//!   another order and polygons start at another corner, so where coplanar faces overlap, or a
//!   non-planar polygon is split into triangles, another face may win a pixel);
//! - no decoder reports an error in the console (`CodedIndexedFaceSet: ...`), and the coded scene
//!   gives no Script error that the original does not give.
//!
//! - coded with `--format 3` (every mesh in version 3), the scene renders exactly like the plain
//!   scene of the default coding (version 3 decodes to the same arrays as version 2);
//! - coded with `--decoders extern:wrlc-decoders.wrl` beside the file `wrlc decoders` writes, the
//!   scene renders like the embedded one (exactly, but where coded interpolators get events while
//!   the scene loads, which an EXTERNPROTO not yet loaded drops: `events_at_load`).
//!
//! Negative controls prove that the comparisons can fail: a plain scene with one coordinate
//! changed, and a coded scene with one residual changed, must both be caught. A coded mesh with a
//! corrupt label stream must be reported in the console by its decoder, throw nothing through, and
//! render exactly as the same scene with that node empty.
//!
//! Two tests share one run: `coded_scenes_decode_in_xite_exactly_like_wrlc_decode` (decoders,
//! clock, console, negative controls) and the lossy threshold, which the default options miss on
//! some scenes (docs/browser.md has the figures).
//!
//! Frames, side-by-side images (original | other | diff) and the JSON report go to
//! target/browser-artifacts/. The browser and the npm packages come from tests/browser/setup.sh
//! (which .ci/run runs); without them the test skips, except under CI, where it fails.

use std::sync::OnceLock;

use serde_json::{json, Value};

mod browser_support;
use browser_support::{artifacts_dir, run_scenes, tools, wrlc};

/// Lossy: a pixel is within when its largest channel difference is at most this (of 255).
const LOSSY_THRESHOLD: u64 = 8;
/// Lossy: the least fraction of the scene's pixels within the threshold.
const LOSSY_FRACTION: f64 = 0.99;

/// A frame whose lossless coding changes more than this share of the scene's pixels (face order
/// and polygon start corners on non-planar polygons) is judged against the lossless render
/// rather than the original.
const REORDERED_LIMIT: f64 = 0.01;
/// Coded against `wrlc decode`'s plain form: the most pixels that may differ, as a fraction of
/// the scene's pixels. The decoded arrays are the same, but the coded scene's nodes are made in
/// another order (PROTO instances), and where two shapes tie in depth X_ITE may draw the other
/// one: one pixel of indio's 26,602 at t=0.5 (lossless), and none when only its meshes or only its
/// interpolators are coded (docs/browser.md).
const EXACT_SLACK: f64 = 0.0001;

struct Scene {
    /// Name of the artifacts folder.
    name: &'static str,
    /// Path inside ../shared/corpus.
    path: &'static str,
    /// Scene times of the frames, in seconds after the first frame's time base.
    times: &'static [f64],
    /// TimeSensors to start at the time base (what a click on the scene would start).
    start: &'static [&'static str],
    /// No Viewpoint in the file: look at the whole scene (the original's camera for all).
    fit: bool,
    /// Render the original twice (the frames must be byte-identical).
    repeat: bool,
    /// What the scene stands for.
    why: &'static str,
    /// Its coded interpolators receive events while the scene loads. With `--decoders extern:`
    /// those arrive before the decoder file and are lost (as for any EXTERNPROTO instance not yet
    /// loaded), so the interpolators' targets keep the file's values until the next event: the
    /// extern render is held to the lossy bound, not to exactness. The reason, or `None`.
    events_at_load: Option<&'static str>,
}

const SCENES: &[Scene] = &[
    Scene {
        name: "nancy",
        path: "animated/nancy_h-anim.wrl",
        times: &[0.25, 0.8, 1.45],
        start: &["Walk_Time"],
        fit: false,
        repeat: true,
        why: "animated H-Anim character: 24 meshes, orientation interpolators on the joints (walking)",
        events_at_load: None,
    },
    Scene {
        name: "indio",
        path: "animated/indio_wurf.wrl",
        times: &[0.2, 0.5, 0.9],
        start: &["Time_2"],
        fit: true,
        repeat: true,
        why: "interpolators driving Transforms (12 position, 18 orientation: walks towards the camera), textured meshes",
        events_at_load: None,
    },
    Scene {
        name: "hangar",
        path: "animated/hangar.wrl",
        times: &[0.25],
        start: &[],
        fit: false,
        repeat: false,
        why: "textured meshes (texCoord, texCoordIndex), 53 meshes",
        events_at_load: Some("TimeSensor Time_1 sends its fraction to four coded interpolators at load, before the decoder file has loaded"),
    },
    Scene {
        name: "soic8",
        path: "cad/SOIC-8_3.9x4.9mm_P1.27mm.wrl",
        times: &[0.25],
        start: &[],
        fit: true,
        repeat: true,
        why: "CAD model, 156 small meshes (KiCad)",
        events_at_load: None,
    },
    Scene {
        name: "chassis",
        path: "meshes/CHASSIS.wrl",
        times: &[0.25],
        start: &[],
        fit: true,
        repeat: true,
        why: "per-face colours (colorPerVertex FALSE) and explicit normals",
        events_at_load: None,
    },
    Scene {
        name: "pipes",
        path: "meshes/pipes.wrl",
        times: &[0.25],
        start: &[],
        fit: true,
        repeat: false,
        why: "normals generated with creaseAngle (0.5 to 0.785), colours",
        events_at_load: None,
    },
];

/// The file that `wrlc decoders -o DIR` writes, named by `--decoders extern:` as a relative URL.
const DECODER_FILE: &str = "wrlc-decoders.wrl";

/// The first Face Fixer label of the corrupt coded node (the stream must start with E, 2), and
/// what its decoder must report.
const CORRUPT_LABEL: &str = "77";
const CORRUPT_REPORT: &str = "CodedIndexedFaceSet: coordIndex[0]: not E";

/// The scene whose coded and plain forms the negative controls change.
const NEGATIVE_SCENE: &str = "chassis";

/// The numbers of the longest Coordinate `point [ ... ]` list after `after` in `text`: (start,
/// end) byte ranges of each number token.
fn longest_point_list(text: &str, after: usize) -> Vec<(usize, usize)> {
    let mut best: Vec<(usize, usize)> = Vec::new();
    let mut from = after;
    while let Some(i) = text[from..].find("Coordinate {") {
        if text[..from + i].ends_with("Texture") {
            from += i + "Coordinate {".len();
            continue;
        }
        let Some(j) = text[from + i..].find("point [") else {
            break;
        };
        let open = from + i + j + "point [".len();
        let close = open + text[open..].find(']').expect("a point list ends");
        let mut tokens = Vec::new();
        let mut start = None;
        for (k, c) in text[open..close].char_indices() {
            let number = c.is_ascii_digit() || matches!(c, '-' | '+' | '.' | 'e' | 'E');
            match (number, start) {
                (true, None) => start = Some(open + k),
                (false, Some(s)) => {
                    tokens.push((s, open + k));
                    start = None;
                }
                _ => {}
            }
        }
        if let Some(s) = start {
            tokens.push((s, close));
        }
        if tokens.len() > best.len() {
            best = tokens;
        }
        from = close;
    }
    best
}

/// The plain scene with the first coordinate of its longest point list moved by `delta`.
fn moved_coordinate(text: &str, delta: f64) -> String {
    let list = longest_point_list(text, 0);
    let (s, e) = list[0];
    let v: f64 = text[s..e].parse().expect("a coordinate");
    format!("{}{}{}", &text[..s], v + delta, &text[e..])
}

/// Where the coded scene's own nodes start: after its CodedIndexedFaceSet declaration (whose
/// body holds a plain IndexedFaceSet and a Coordinate), or 0 when it has none.
fn after_coded_declarations(text: &str) -> usize {
    text.rfind("PROTO CodedIndexedFaceSet")
        .map(|i| i + text[i..].find("\n}\n").unwrap_or(0))
        .unwrap_or(0)
}

/// The coded scene with one residual of its largest coded mesh changed by `delta` grid steps
/// (the second number of the point list: a residual, not the anchor, which comes last).
fn changed_residual(text: &str, delta: i64) -> String {
    let after = after_coded_declarations(text);
    let list = longest_point_list(text, after);
    assert!(list.len() > 3, "no coded mesh with points");
    let (s, e) = list[1];
    let v: i64 = text[s..e].parse().expect("an integer residual");
    format!("{}{}{}", &text[..s], v + delta, &text[e..])
}

/// In a coded scene: the byte range of its largest CodedIndexedFaceSet instance with a
/// `coordIndex` (from the type name to its closing brace; version 3 nodes, whose labels are in
/// `data`, are passed over) and of the first label of its `coordIndex`.
fn largest_coded_mesh(text: &str) -> (std::ops::Range<usize>, std::ops::Range<usize>) {
    let after = after_coded_declarations(text);
    let mut best: Option<std::ops::Range<usize>> = None;
    let mut from = after;
    while let Some(i) = text[from..].find("CodedIndexedFaceSet {") {
        let start = from + i;
        let mut depth = 0;
        let mut end = start;
        for (k, c) in text[start..].char_indices() {
            match c {
                '{' => depth += 1,
                '}' => {
                    depth -= 1;
                    if depth == 0 {
                        end = start + k + 1;
                        break;
                    }
                }
                _ => {}
            }
        }
        assert!(end > start, "a coded node ends");
        let has_labels = text[start..end].contains("coordIndex [");
        if has_labels && best.as_ref().is_none_or(|b| end - start > b.len()) {
            best = Some(start..end);
        }
        from = end;
    }
    let node = best.expect("a coded mesh in the scene");
    let list = node.start
        + text[node.clone()]
            .find("coordIndex [")
            .expect("a coded mesh has labels")
        + "coordIndex [".len();
    let first = list + text[list..].find(|c: char| !c.is_whitespace()).unwrap();
    let len = text[first..]
        .find(|c: char| !c.is_ascii_digit())
        .expect("labels are integers");
    (node, first..first + len)
}

fn console_lines(render: &Value, pred: impl Fn(&str) -> bool) -> Vec<String> {
    render["console"]
        .as_array()
        .map(|a| {
            a.iter()
                .filter_map(|m| m["text"].as_str())
                .filter(|t| pred(t))
                .map(str::to_owned)
                .collect()
        })
        .unwrap_or_default()
}

fn decoder_error(text: &str) -> bool {
    [
        "CodedIndexedFaceSet:",
        "CodedPositionInterpolator:",
        "CodedOrientationInterpolator:",
    ]
    .iter()
    .any(|p| text.contains(p))
}

/// Encodes the scenes, renders everything once (both tests share the run) and returns the
/// report of run.mjs, or `None` when the test skips.
fn report() -> Option<&'static Value> {
    static REPORT: OnceLock<Option<Value>> = OnceLock::new();
    REPORT.get_or_init(run).as_ref()
}

fn run() -> Option<Value> {
    let dir = tools()?;
    let corpus = wrl_corpus::corpus_for_test()?;
    let work = std::env::temp_dir().join(format!("wrlc-browser-{}", std::process::id()));
    std::fs::create_dir_all(&work).unwrap();
    let artifacts = artifacts_dir();
    let _ = std::fs::remove_dir_all(&artifacts);
    std::fs::create_dir_all(&artifacts).unwrap();

    let mut scenes = Vec::new();
    for s in SCENES {
        let original = corpus.join(s.path);
        let path = |v: &str| work.join(format!("{}.{v}.wrl", s.name));
        let original_str = original.to_str().unwrap();
        wrlc(&[
            "encode",
            original_str,
            "-o",
            path("default").to_str().unwrap(),
        ]);
        wrlc(&[
            "encode",
            "--lossless",
            original_str,
            "-o",
            path("lossless").to_str().unwrap(),
        ]);
        // Every mesh in version 3 (its streams range coded in `data`); it decodes to the same
        // plain scene as the default coding, which picks version 2 or 3 per node.
        wrlc(&[
            "encode",
            "--format",
            "3",
            original_str,
            "-o",
            path("format-3").to_str().unwrap(),
        ]);
        // The decoders hosted once beside the scene (EXTERNPROTO), written below.
        wrlc(&[
            "encode",
            &format!("--decoders=extern:{DECODER_FILE}"),
            original_str,
            "-o",
            path("extern").to_str().unwrap(),
        ]);
        for v in ["default", "lossless"] {
            wrlc(&[
                "decode",
                path(v).to_str().unwrap(),
                "-o",
                path(&format!("{v}-decoded")).to_str().unwrap(),
            ]);
        }
        let mut renders = vec![json!({"label": "original", "file": original})];
        if s.repeat {
            renders.push(json!({"label": "original-again", "file": original}));
        }
        for v in ["default", "lossless"] {
            renders.push(json!({"label": format!("coded-{v}"), "file": path(v)}));
            renders.push(
                json!({"label": format!("decoded-{v}"), "file": path(&format!("{v}-decoded"))}),
            );
        }
        renders.push(json!({"label": "coded-extern", "file": path("extern")}));
        renders.push(json!({"label": "coded-format-3", "file": path("format-3")}));
        let mut comparisons = vec![
            json!({"a": "decoded-default", "b": "coded-default", "threshold": 0}),
            json!({"a": "decoded-default", "b": "coded-extern",
                   "threshold": if s.events_at_load.is_some() { LOSSY_THRESHOLD } else { 0 }}),
            json!({"a": "decoded-default", "b": "coded-format-3", "threshold": 0}),
            json!({"a": "decoded-lossless", "b": "coded-lossless", "threshold": 0}),
            json!({"a": "original", "b": "coded-default", "threshold": LOSSY_THRESHOLD}),
            json!({"a": "original", "b": "coded-lossless", "threshold": 0}),
            // The quantization alone: the same faces, in the same order, from the same corners.
            json!({"a": "coded-lossless", "b": "coded-default", "threshold": LOSSY_THRESHOLD}),
        ];
        if s.repeat {
            comparisons.insert(
                0,
                json!({"a": "original", "b": "original-again", "threshold": 0}),
            );
        }
        if s.name == NEGATIVE_SCENE {
            let plain = std::fs::read_to_string(&original).unwrap();
            std::fs::write(path("moved"), moved_coordinate(&plain, 0.2)).unwrap();
            let coded = std::fs::read_to_string(path("default")).unwrap();
            std::fs::write(path("wrong-residual"), changed_residual(&coded, 4000)).unwrap();
            // A corrupt coded node: the decoder reports it and leaves it empty, and the rest of
            // the scene renders as the coded scene with that node replaced by an empty one.
            let (node, labels) = largest_coded_mesh(&coded);
            let mut corrupt = coded.clone();
            corrupt.replace_range(labels.clone(), CORRUPT_LABEL);
            std::fs::write(path("corrupt"), corrupt).unwrap();
            let mut emptied = coded.clone();
            emptied.replace_range(node, "IndexedFaceSet { }");
            std::fs::write(path("emptied"), emptied).unwrap();
            renders.push(json!({"label": "corrupt-coded", "file": path("corrupt")}));
            renders.push(json!({"label": "emptied", "file": path("emptied")}));
            comparisons.push(json!({"a": "emptied", "b": "corrupt-coded", "threshold": 0}));
            comparisons.push(json!({"a": "decoded-default", "b": "emptied", "threshold": 0}));
            renders.push(json!({"label": "negative-plain", "file": path("moved")}));
            renders.push(json!({"label": "negative-coded", "file": path("wrong-residual")}));
            comparisons.push(json!({"a": "original", "b": "negative-plain", "threshold": 0}));
            comparisons
                .push(json!({"a": "decoded-default", "b": "negative-coded", "threshold": 0}));
            comparisons.push(
                json!({"a": "original", "b": "negative-coded", "threshold": LOSSY_THRESHOLD}),
            );
        }
        scenes.push(json!({
            "name": s.name, "times": s.times, "start": s.start, "fit": s.fit,
            "renders": renders, "comparisons": comparisons,
        }));
    }
    wrlc(&["decoders", "-o", work.to_str().unwrap()]);
    assert!(
        work.join(DECODER_FILE).is_file(),
        "wrlc decoders wrote {DECODER_FILE}"
    );
    let spec = work.join("spec.json");
    std::fs::write(
        &spec,
        serde_json::to_vec_pretty(&json!({"out": artifacts, "scenes": scenes})).unwrap(),
    )
    .unwrap();
    let report_json = run_scenes(&dir, &spec);
    std::fs::write(artifacts.join("report.json"), &report_json).unwrap();
    let report: Value = serde_json::from_slice(&report_json).expect("run.mjs prints a JSON report");
    let _ = std::fs::remove_dir_all(&work);
    eprintln!("artifacts: {}", artifacts.display());
    Some(report)
}

/// Which comparisons a test checks.
#[derive(PartialEq, Clone, Copy)]
enum Check {
    /// The decoders, the clock, the console and the negative controls.
    Exact,
    /// The default coding's visual error.
    Lossy,
}

/// Prints the figures of the comparisons that `check` asserts and returns the failures.
fn failures(report: &Value, check: Check) -> Vec<String> {
    let mut failures = Vec::new();
    for (s, r) in SCENES.iter().zip(report["scenes"].as_array().unwrap()) {
        eprintln!("{} ({}): {}", s.name, s.path, s.why);
        let renders = &r["renders"];
        for (label, render) in renders
            .as_object()
            .unwrap()
            .iter()
            .filter(|_| check == Check::Exact)
        {
            if let Some(e) = render["error"].as_str() {
                failures.push(format!("{} {label}: {e}", s.name));
            }
            if label.starts_with("coded") {
                for line in console_lines(render, decoder_error) {
                    failures.push(format!(
                        "{} {label}: decoder error in the console: {line}",
                        s.name
                    ));
                }
                let script = |t: &str| t.contains("JavaScript Error");
                let (coded, original) = (
                    console_lines(render, script).len(),
                    console_lines(&renders["original"], script).len(),
                );
                if coded > original {
                    failures.push(format!("{} {label}: {coded} Script errors in the console, the original gives {original}: {:?}", s.name, console_lines(render, |_| true)));
                }
            }
        }
        if check == Check::Exact && s.name == NEGATIVE_SCENE {
            let corrupt = &renders["corrupt-coded"];
            let reports = console_lines(corrupt, |t| t.contains(CORRUPT_REPORT));
            if reports.is_empty() {
                failures.push(format!(
                    "{} corrupt-coded: no \"{CORRUPT_REPORT}\" in the console: {:?}",
                    s.name,
                    console_lines(corrupt, |_| true)
                ));
            }
            for line in console_lines(corrupt, |t| {
                decoder_error(t) && !t.contains(CORRUPT_REPORT) || t.contains("JavaScript Error")
            }) {
                failures.push(format!("{} corrupt-coded: {line}", s.name));
            }
            for m in corrupt["console"].as_array().into_iter().flatten() {
                if m["type"] == "pageerror" {
                    failures.push(format!(
                        "{} corrupt-coded: thrown through: {}",
                        s.name, m["text"]
                    ));
                }
            }
            if let Some(e) = corrupt["error"].as_str() {
                failures.push(format!("{} corrupt-coded: {e}", s.name));
            }
        }
        // Per frame, the share of the scene's pixels that the lossless coding already changes
        // (face order, and the corner each polygon starts at: a non-planar polygon, whose
        // rendering VRML97 leaves undefined, is split into other triangles).
        let reordered: Vec<f64> = r["comparisons"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|c| c["a"] == "original" && c["b"] == "coded-lossless")
            .flat_map(|c| c["frames"].as_array().unwrap().iter())
            .map(|f| {
                f["changed"].as_f64().unwrap_or(0.0)
                    / f["scenePixels"].as_f64().unwrap_or(1.0).max(1.0)
            })
            .collect();
        for c in r["comparisons"].as_array().unwrap() {
            let (a, b) = (c["a"].as_str().unwrap(), c["b"].as_str().unwrap());
            let lossy = b == "coded-default" && (a == "original" || a == "coded-lossless");
            if lossy != (check == Check::Lossy) {
                continue;
            }
            for (k, f) in c["frames"].as_array().unwrap().iter().enumerate() {
                let t = f["t"].as_f64().unwrap();
                if let Some(e) = f["error"].as_str() {
                    failures.push(format!("{} {a}~{b} t={t}: {e}", s.name));
                    continue;
                }
                let n = |k: &str| f[k].as_u64().unwrap();
                let within = f["withinShiftedFraction"].as_f64().unwrap();
                eprintln!(
                    "  {a:>16} ~ {b:<16} t={t:<5} scene pixels {:>6}  differing {:>6} (max {:>3})  beyond {}: {:>6}, {:>6} with 1 px shift, within {:.4}",
                    n("scenePixels"),
                    n("changed"),
                    n("maxDiff"),
                    n("threshold"),
                    n("beyond"),
                    n("beyondShifted"),
                    within
                );
                let image = f["image"].as_str().unwrap_or("");
                let changed = n("changed");
                let slack = (EXACT_SLACK * n("scenePixels") as f64).floor() as u64;
                let failure = match (a, b) {
                    ("original", "original-again") if changed != 0 => {
                        Some(format!("{changed} pixels differ, none may"))
                    }
                    ("decoded-default", "coded-extern") if s.events_at_load.is_some() => {
                        (within < LOSSY_FRACTION).then(|| {
                            format!(
                                "{:.2}% of the scene's pixels within {LOSSY_THRESHOLD}, fewer than {}% ({})",
                                100.0 * within,
                                100.0 * LOSSY_FRACTION,
                                s.events_at_load.unwrap_or_default()
                            )
                        })
                    }
                    ("decoded-default", "coded-default")
                    | ("decoded-default", "coded-extern")
                    | ("decoded-default", "coded-format-3")
                    | ("decoded-lossless", "coded-lossless")
                    | ("emptied", "corrupt-coded")
                        if changed > slack =>
                    {
                        Some(format!("{changed} pixels differ, at most {slack} may"))
                    }
                    // Against the original wherever the lossless coding renders like it; where
                    // it does not (more than REORDERED_LIMIT of the pixels), the figure is
                    // reported and the quantization is judged against the lossless render.
                    ("original", "coded-default")
                        if within < LOSSY_FRACTION
                            && reordered.get(k).is_some_and(|&x| x <= REORDERED_LIMIT) =>
                    {
                        Some(format!(
                            "{:.2}% of the scene's pixels within {LOSSY_THRESHOLD}, fewer than {}%",
                            100.0 * within,
                            100.0 * LOSSY_FRACTION
                        ))
                    }
                    ("coded-lossless", "coded-default") if within < LOSSY_FRACTION => Some(format!(
                        "{:.2}% of the scene's pixels within {LOSSY_THRESHOLD} of the lossless render, fewer than {}%",
                        100.0 * within,
                        100.0 * LOSSY_FRACTION
                    )),
                    ("original", "negative-plain")
                    | ("decoded-default", "negative-coded")
                    | ("decoded-default", "emptied")
                        if changed <= slack =>
                    {
                        Some("the negative control was not caught".to_owned())
                    }
                    _ => None,
                };
                if let Some(why) = failure {
                    failures.push(format!("{} {a}~{b} t={t}: {why} ({image})", s.name));
                }
            }
        }
    }
    failures
}

#[test]
fn coded_scenes_decode_in_xite_exactly_like_wrlc_decode() {
    let Some(report) = report() else { return };
    let f = failures(report, Check::Exact);
    assert!(f.is_empty(), "{} failures:\n{}", f.len(), f.join("\n"));
}

#[test]
fn default_coding_renders_within_8_on_99_percent_of_the_pixels() {
    let Some(report) = report() else { return };
    let f = failures(report, Check::Lossy);
    assert!(f.is_empty(), "{} failures:\n{}", f.len(), f.join("\n"));
}
