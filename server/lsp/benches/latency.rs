//! Language-server latency through the protocol, as an editor sees it: the server in a
//! process of its own (this binary with `--serve`, which runs `wrlc lsp`'s loop,
//! `wrl_lsp::run_stdio`) on pipes, driven by the protocol tests' client: open to first
//! diagnostics, one-character edits to diagnostics at each kind of place (inside number lists,
//! between top-level statements, in a PROTO interface, the header, the last line, the end of
//! the file), the same after a pause (and, as its floor, a request answered without work after
//! the same pause), a burst of 100 keystrokes then diagnostics or a hover,
//! hover on a coded node, code actions at random places (and at each of 20 edits, the first
//! request of the new version), semantic tokens of the whole document
//! and of a screenful, and the server's resident memory with the scene open.
//!
//! cargo bench -p wrl-lsp --bench latency            # every scene
//! cargo bench -p wrl-lsp --bench latency -- 5M      # one scene only (50K, 5M, 50M, 50M-coded,
//!                                                   # cad-largest, animated-largest)
//! LATENCY_TRANSPORT=in-process cargo bench ...      # the server in the client's process, over
//!                                                   # an in-process pipe (no stdin/stdout)
//! LATENCY_PAUSED_EDITS=40 cargo bench ...           # more edits after a pause (10)
//!
//! Scenes: `wrl_scenegen::ifs_scene` of that size (a few huge meshes), or the largest corpus
//! file of a category (a real file's statements), with the sample scene's nodes in front of it,
//! coded (`wrl_scene::encode::encode_selection` over the sample's span), so that there are
//! coded nodes to hover in a document of that size. Edits use pull diagnostics (an edit, then
//! `textDocument/diagnostic`), which a client gets without the push path's 200 ms debounce.
//!
//! Each scene is written to a temporary file and measured in a child process of this binary
//! (the client), so that what making the scene left behind is in neither the client nor the
//! server. Memory is read after the edits have paused for a second, with the spare text buffer
//! the server keeps at rest.

#[path = "../tests/support/mod.rs"]
mod support;

use std::time::{Duration, Instant};

use serde_json::{json, Value};
use support::{frame, pos_at, TestClient};

/// Where a scene's bulk comes from.
enum Bulk {
    /// `wrl_scenegen::ifs_scene` of about this many bytes: a few huge meshes.
    Generated(usize),
    /// The largest corpus file of a category: a real file's many statements.
    LargestOf(&'static str),
}

/// The largest corpus file of `category`.
fn largest_corpus_file(category: &str) -> Vec<u8> {
    let dir = wrl_corpus::corpus_dir().expect("the corpus at ../shared/corpus");
    let (_, path) = wrl_corpus::scene_paths(&dir)
        .into_iter()
        .filter(|(name, _)| name.starts_with(&format!("{category}/")))
        .max_by_key(|(_, path)| std::fs::metadata(path).map_or(0, |m| m.len()))
        .expect("a corpus file of the category");
    eprintln!("{category}: {}", path.display());
    wrl_corpus::read_maybe_gzip(&path).expect("a readable corpus file")
}

/// The scene with the sample's nodes coded in front of `bulk`, or with every node coded
/// (`all_coded`: the big meshes too, so that the last coded mesh is one of them).
fn scene(bulk: &Bulk, all_coded: bool) -> String {
    let sample = wrl_scenegen::sample_scene();
    let big = match bulk {
        Bulk::Generated(size) => wrl_scenegen::ifs_scene(size.saturating_sub(sample.len()), 1),
        Bulk::LargestOf(category) => largest_corpus_file(category),
    };
    // The big scene's header becomes a comment line after the sample.
    let mut text = sample.clone();
    text.extend_from_slice(&big);
    let tree = wrl_syntax::parse(text);
    let options = wrl_scene::encode::EncodeOptions::default();
    let selection = (!all_coded).then_some((0, sample.len() as u32));
    let encoded = wrl_scene::encode::encode_selection(&tree, &options, selection);
    let coded = wrl_scene::edit::apply_edits(tree.text(), &encoded.edits);
    String::from_utf8(coded).expect("generated scenes are ASCII")
}

/// Resident memory of the server: its process, or this one when it runs in here.
fn rss_bytes(c: &TestClient) -> usize {
    let pid = c.child.as_ref().and_then(tokio::process::Child::id);
    let path = pid.map_or("/proc/self/status".to_string(), |p| {
        format!("/proc/{p}/status")
    });
    let status = std::fs::read_to_string(path).unwrap_or_default();
    status
        .lines()
        .find_map(|l| l.strip_prefix("VmRSS:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<usize>().ok())
        .unwrap_or(0)
        * 1024
}

/// The server a run measures: `wrlc lsp`'s own loop in a process of its own on pipes, as an
/// editor starts it (the default), or with `LATENCY_TRANSPORT=in-process` in this process
/// over an in-process pipe (without the costs of standard input and output).
fn server() -> TestClient {
    if std::env::var("LATENCY_TRANSPORT").is_ok_and(|t| t == "in-process") {
        return TestClient::start();
    }
    let mut command = tokio::process::Command::new(std::env::current_exe().expect("this binary"));
    command.arg("--serve");
    TestClient::spawn(command)
}

/// The start of a line picked by a xorshift step of `seed`.
fn random_line_start(seed: &mut u64, lines: u64) -> Value {
    *seed ^= *seed << 13;
    *seed ^= *seed >> 7;
    *seed ^= *seed << 17;
    json!({"line": *seed % lines, "character": 0})
}

/// Edits per kind of place, and keystrokes in a burst.
const EDITS_PER_PLACE: usize = 50;
const BURST: usize = 100;
/// Edits after a pause longer than the server's debounce, and the pause.
const PAUSED_EDITS: usize = 10;
const PAUSE: Duration = Duration::from_millis(400);

/// A kind of place to type at: a line and a starting column; `typing` moves the column on
/// with each character typed (typing along), else every edit goes to the same place.
struct Place {
    name: &'static str,
    line: usize,
    col: usize,
    typing: bool,
    random_lines: Option<u64>,
}

impl Place {
    fn at(&self, i: usize) -> Value {
        if let Some(lines) = self.random_lines {
            let mut seed = 0x9e3779b97f4a7c15u64 ^ (i as u64 + 1).wrapping_mul(0x2545f4914f6cdd1d);
            return random_line_start(&mut seed, lines);
        }
        let col = if self.typing { self.col + i } else { self.col };
        json!({"line": self.line, "character": col})
    }

    fn typed(&self, i: usize) -> &'static str {
        // Typing along writes a word; typing in place inserts spaces.
        if self.typing {
            ["R", "O", "U", "T", "E", " "][i % 6]
        } else {
            " "
        }
    }
}

/// The places: inside number lists (random line starts, most of which are), between two
/// top-level statements, in a PROTO interface, the header line, the last line (typing at its
/// end, and at its column 0), and a new line at the end of the file.
fn places(text: &str) -> Vec<Place> {
    let lines: Vec<&str> = text.lines().collect();
    let last = lines
        .iter()
        .rposition(|l| !l.trim().is_empty())
        .unwrap_or(0);
    let statement = (1..lines.len())
        .find(|&i| lines[i].starts_with(|c: char| c.is_ascii_uppercase()))
        .unwrap_or(1);
    let interface = lines
        .iter()
        .position(|l| l.starts_with("PROTO "))
        .map_or(1, |i| i + 1);
    let place = |name, line, col, typing| Place {
        name,
        line,
        col,
        typing,
        random_lines: None,
    };
    vec![
        Place {
            name: "at random line starts (most inside number lists)",
            line: 0,
            col: 0,
            typing: false,
            random_lines: Some(lines.len() as u64),
        },
        place("between two top-level statements", statement, 0, false),
        place("in a PROTO interface", interface, 0, false),
        place("on the header line", 0, 5, true),
        place(
            "typing at the end of the last line",
            last,
            lines[last].len(),
            true,
        ),
        place("at column 0 of the last line", last, 0, false),
        place(
            "typing on a new line at the end of the file",
            lines.len(),
            0,
            true,
        ),
    ]
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

fn quantile(sorted: &[f64], q: f64) -> f64 {
    sorted[((sorted.len() - 1) as f64 * q).round() as usize]
}

/// "p50 …, p95 …, max …" of some times in milliseconds.
fn spread(mut times: Vec<f64>) -> String {
    times.sort_by(f64::total_cmp);
    format!(
        "p50 {:.2} ms, p95 {:.2} ms, max {:.2} ms",
        quantile(&times, 0.5),
        quantile(&times, 0.95),
        times[times.len() - 1]
    )
}

/// Inserts `typed` at `p` as version `version`, then pulls the diagnostics; the time between.
async fn edit_to_diagnostics(
    c: &mut TestClient,
    uri: &str,
    version: i32,
    p: Value,
    typed: &str,
) -> f64 {
    let change = frame(
        &json!({"jsonrpc": "2.0", "method": "textDocument/didChange", "params": {
        "textDocument": {"uri": uri, "version": version},
        "contentChanges": [{"range": {"start": p, "end": p}, "text": typed}]}}),
    );
    let t = Instant::now();
    c.send_framed(&change).await;
    let r = c
        .request(
            "textDocument/diagnostic",
            json!({"textDocument": {"uri": uri}}),
        )
        .await;
    let elapsed = ms(t.elapsed());
    assert!(r["result"]["items"].is_array(), "{r}");
    elapsed
}

async fn run(label: &str, path: &std::path::Path) {
    let text = std::fs::read_to_string(path).expect("the scene file");
    let bytes = text.len();
    let lines = text.lines().count() as u64;
    let places = places(&text);
    // Two characters into the type name of the last coded, and of the last plain, mesh.
    let hover_at = pos_at(
        &text,
        text.rfind("CodedIndexedFaceSet {").expect("a coded mesh") + 2,
    );
    let plain_at = text
        .rfind(" IndexedFaceSet {")
        .map(|at| pos_at(&text, at + 1 + 2));
    let uri = format!("file:///bench-{label}.wrl");
    let mut c = server();
    c.initialize(json!({"textDocument": {
        "diagnostic": {},
        "hover": {"contentFormat": ["markdown", "plaintext"]},
        "codeAction": {"dataSupport": true, "resolveSupport": {"properties": ["edit"]}}
    }}))
    .await;
    let rss_before = rss_bytes(&c);

    // Open to first diagnostics (pulled: the first request waits for the parse).
    let open = frame(
        &json!({"jsonrpc": "2.0", "method": "textDocument/didOpen", "params": {"textDocument": {"uri": uri, "languageId": "vrml", "version": 1, "text": text}}}),
    );
    drop(text);
    let t = Instant::now();
    c.send_framed(&open).await;
    let r = c
        .request(
            "textDocument/diagnostic",
            json!({"textDocument": {"uri": uri}}),
        )
        .await;
    let open_ms = ms(t.elapsed());
    drop(open);
    let n = r["result"]["items"].as_array().map_or(0, Vec::len);
    println!("{label}: {bytes} bytes, open to first diagnostics {open_ms:.1} ms ({n} diagnostics)");

    // One-character edits, each followed by a diagnostics request, at each kind of place a
    // user types: reported one by one, since an edit between statements and one inside a list
    // take different paths.
    let mut version = 1;
    for place in &places {
        let mut times = Vec::new();
        for i in 0..EDITS_PER_PLACE {
            version += 1;
            times.push(
                edit_to_diagnostics(&mut c, &uri, version, place.at(i), place.typed(i)).await,
            );
        }
        println!(
            "{label}: {EDITS_PER_PLACE} one-character edits {}, to diagnostics: {}",
            place.name,
            spread(times)
        );
    }

    // The first keystroke after a pause: the server has brought its spare text buffer up to
    // the current text meanwhile, and the caches are cold.
    let mut times = Vec::new();
    let paused_edits = std::env::var("LATENCY_PAUSED_EDITS")
        .ok()
        .and_then(|n| n.parse().ok())
        .unwrap_or(PAUSED_EDITS);
    for i in 0..paused_edits {
        tokio::time::sleep(PAUSE).await;
        version += 1;
        let p = places[0].at(EDITS_PER_PLACE + i);
        times.push(edit_to_diagnostics(&mut c, &uri, version, p, " ").await);
    }
    println!(
        "{label}: {paused_edits} one-character edits at random line starts, each after a {} ms pause, to diagnostics: {}",
        PAUSE.as_millis(),
        spread(times)
    );

    // The floor under that: after the same pause, a request the server answers without any
    // work (the transport answers a `$/` request with MethodNotFound), so what the pause costs
    // the pipes, the threads and the JSON on both sides.
    let mut times = Vec::new();
    for _ in 0..paused_edits {
        tokio::time::sleep(PAUSE).await;
        let t = Instant::now();
        let r = c.request("$/wrlc/nothing", json!({})).await;
        times.push(ms(t.elapsed()));
        assert!(r["error"].is_object(), "{r}");
    }
    println!(
        "{label}: {paused_edits} requests answered without work, each after a {} ms pause: {}",
        PAUSE.as_millis(),
        spread(times)
    );

    // A burst: 100 keystrokes typing at the end of the file, sent without waiting, then
    // diagnostics and a hover; measured from the last keystroke.
    // After the last place's typing, on a line of its own.
    let typed_line = places.last().map_or(0, |p| p.line);
    version += 1;
    let p = json!({"line": typed_line, "character": EDITS_PER_PLACE});
    c.send_framed(&frame(
        &json!({"jsonrpc": "2.0", "method": "textDocument/didChange", "params": {
        "textDocument": {"uri": uri, "version": version},
        "contentChanges": [{"range": {"start": p, "end": p}, "text": "\n"}]}}),
    ))
    .await;
    for (end_line, then) in (typed_line + 1..).zip(["diagnostics", "hover"]) {
        let mut frames = Vec::new();
        for i in 0..BURST {
            version += 1;
            let p = json!({"line": end_line, "character": i});
            frames.push(frame(
                &json!({"jsonrpc": "2.0", "method": "textDocument/didChange", "params": {
                "textDocument": {"uri": uri, "version": version},
                "contentChanges": [{"range": {"start": p, "end": p}, "text": "x"}]}}),
            ));
        }
        for f in &frames[..BURST - 1] {
            c.send_framed(f).await;
        }
        let t = Instant::now();
        c.send_framed(&frames[BURST - 1]).await;
        let r = if then == "diagnostics" {
            c.request(
                "textDocument/diagnostic",
                json!({"textDocument": {"uri": uri}}),
            )
            .await
        } else {
            c.request(
                "textDocument/hover",
                json!({"textDocument": {"uri": uri}, "position": hover_at}),
            )
            .await
        };
        assert!(r.get("result").is_some(), "{r}");
        println!(
            "{label}: a burst of {BURST} keystrokes at the end, then {then}: {:.2} ms after the last keystroke",
            ms(t.elapsed())
        );
        // The burst's text stays on its own line.
        version += 1;
        let p = json!({"line": end_line, "character": BURST});
        c.send_framed(&frame(
            &json!({"jsonrpc": "2.0", "method": "textDocument/didChange", "params": {
            "textDocument": {"uri": uri, "version": version},
            "contentChanges": [{"range": {"start": p, "end": p}, "text": "\n"}]}}),
        ))
        .await;
    }

    let mut seed = 0x9e3779b97f4a7c15u64;

    // Hover on the last coded mesh: the first request, then the median of 20.
    let hover = json!({"textDocument": {"uri": uri}, "position": hover_at});
    let t = Instant::now();
    let first: Value = c.request("textDocument/hover", hover.clone()).await;
    let first_ms = ms(t.elapsed());
    let markdown = first["result"]["contents"]["value"]
        .as_str()
        .unwrap_or_default()
        .to_string();
    assert!(markdown.contains("CodedIndexedFaceSet"), "{first}");
    let mut hovers = Vec::new();
    for _ in 0..20 {
        let t = Instant::now();
        c.request("textDocument/hover", hover.clone()).await;
        hovers.push(ms(t.elapsed()));
    }
    hovers.sort_by(f64::total_cmp);
    println!("{label}: hover on the last coded mesh: first {first_ms:.2} ms, median of 20 {:.2} ms ({} bytes of markdown)", quantile(&hovers, 0.5), markdown.len());

    // Hover on the last plain mesh: it codes the node to say what coding would save.
    if let Some(at) = plain_at {
        let hover = json!({"textDocument": {"uri": uri}, "position": at});
        let t = Instant::now();
        let first: Value = c.request("textDocument/hover", hover.clone()).await;
        let first_ms = ms(t.elapsed());
        assert!(
            first["result"]["contents"]["value"]
                .as_str()
                .unwrap_or_default()
                .contains("Table 1"),
            "{first}"
        );
        let t = Instant::now();
        c.request("textDocument/hover", hover.clone()).await;
        println!(
            "{label}: hover on the last plain mesh: first {first_ms:.2} ms, again {:.2} ms",
            ms(t.elapsed())
        );
    }

    // Code actions at 20 random line starts, as a client asks on cursor moves (it resolves
    // edits, so big ones come without them); then, as a client asks after each keystroke, at
    // the place of each of 20 edits, of the new version (its first request, which measures
    // what a version measures once).
    for after_edits in [false, true] {
        let mut actions = Vec::new();
        for _ in 0..20 {
            let p = random_line_start(&mut seed, lines);
            if after_edits {
                version += 1;
                edit_to_diagnostics(&mut c, &uri, version, p.clone(), " ").await;
            }
            let t = Instant::now();
            let r = c.request("textDocument/codeAction", json!({"textDocument": {"uri": uri}, "range": {"start": p, "end": p}, "context": {"diagnostics": []}})).await;
            actions.push(ms(t.elapsed()));
            assert!(r["result"].is_array(), "{r}");
        }
        actions.sort_by(f64::total_cmp);
        let what = if after_edits {
            "at the place of each of 20 edits, the version's first request"
        } else {
            "at 20 random places"
        };
        println!(
            "{label}: code actions {what}: p50 {:.2} ms, max {:.2} ms",
            quantile(&actions, 0.5),
            actions[actions.len() - 1]
        );
    }

    // Semantic tokens: the whole document (names only, so its numbers cost nothing), then a
    // screenful of 60 lines at 20 random places, as a client asks while scrolling.
    let t = Instant::now();
    let r = c
        .request(
            "textDocument/semanticTokens/full",
            json!({"textDocument": {"uri": uri}}),
        )
        .await;
    let full_ms = ms(t.elapsed());
    let count = r["result"]["data"].as_array().map_or(0, Vec::len) / 5;
    assert!(count > 0, "{r}");
    let mut ranged = Vec::new();
    for _ in 0..20 {
        let start = random_line_start(&mut seed, lines);
        let end = json!({"line": start["line"].as_u64().unwrap() + 60, "character": 0});
        let t = Instant::now();
        let r = c
            .request(
                "textDocument/semanticTokens/range",
                json!({"textDocument": {"uri": uri}, "range": {"start": start, "end": end}}),
            )
            .await;
        ranged.push(ms(t.elapsed()));
        assert!(r["result"]["data"].is_array(), "{r}");
    }
    ranged.sort_by(f64::total_cmp);
    println!(
        "{label}: semantic tokens: whole document {full_ms:.1} ms ({count} tokens), 60 lines at 20 random places p50 {:.2} ms, max {:.2} ms",
        quantile(&ranged, 0.5),
        ranged[ranged.len() - 1]
    );

    tokio::time::sleep(Duration::from_secs(1)).await;
    let rss = rss_bytes(&c);
    println!(
        "{label}: resident memory {:.0} MB with the scene open ({:.2}x its size; {:.0} MB before the open)",
        rss as f64 / 1e6,
        rss as f64 / bytes as f64,
        rss_before as f64 / 1e6
    );
    c.notify(
        "textDocument/didClose",
        json!({"textDocument": {"uri": uri}}),
    )
    .await;
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.first().is_some_and(|a| a == "--serve") {
        std::process::exit(wrl_lsp::run_stdio());
    }
    if let [flag, label, path] = args.as_slice() {
        if flag == "--measure" {
            // One thread, as an editor's event loop is (Node's in VS Code, libuv's in
            // Neovim): the client's own thread hand-offs are not the server's latency.
            let runtime = tokio::runtime::Builder::new_current_thread()
                .enable_all()
                .build()
                .expect("a runtime");
            runtime.block_on(run(label, std::path::Path::new(path)));
            return;
        }
    }
    // `cargo bench` passes `--bench`; a size argument picks one scene.
    let only: Vec<&String> = args.iter().filter(|a| !a.starts_with('-')).collect();
    // "50M-coded": the 50 MB scene with its big meshes coded too (about 12 MB of text), so
    // that the hover is on a coded mesh of millions of triangles.
    for (label, bulk, all_coded) in [
        // What the protocol and the server's own work cost, with next to no text to move.
        ("50K", Bulk::Generated(50_000), false),
        ("5M", Bulk::Generated(5_000_000), false),
        ("50M", Bulk::Generated(50_000_000), false),
        ("50M-coded", Bulk::Generated(50_000_000), true),
        // Real files: a CAD export of thousands of top-level shapes, and an avatar that is
        // one statement.
        ("cad-largest", Bulk::LargestOf("cad"), false),
        ("animated-largest", Bulk::LargestOf("animated"), false),
    ] {
        if !(only.is_empty() || only.iter().any(|o| *o == label)) {
            continue;
        }
        let path = std::env::temp_dir().join(format!(
            "wrl-lsp-latency-{label}-{}.wrl",
            std::process::id()
        ));
        std::fs::write(&path, scene(&bulk, all_coded)).expect("a temporary file");
        let status = std::process::Command::new(std::env::current_exe().expect("this binary"))
            .args([
                "--measure",
                label,
                path.to_str().expect("a UTF-8 temp path"),
            ])
            .status()
            .expect("the measuring child");
        let _ = std::fs::remove_file(&path);
        assert!(status.success(), "the {label} run failed");
    }
}
