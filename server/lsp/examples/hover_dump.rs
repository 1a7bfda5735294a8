//! Prints the hover on the first coded node of each type in a file (coded first with the
//! default options when it has none), and how long it took: `cargo run --release -p wrl-lsp
//! --example hover_dump -- FILE`.
use std::time::Instant;

fn main() {
    let path = std::env::args().nth(1).expect("a file");
    let text = String::from_utf8_lossy(&std::fs::read(&path).unwrap()).into_owned();
    let plain = wrl_lsp::Document::new(&text, 1);
    let coded_text = if text.contains("CodedIndexedFaceSet {") {
        text.clone()
    } else {
        let enc = wrl_scene::encode::encode_tree(
            plain.tree(),
            &wrl_scene::encode::EncodeOptions::default(),
        );
        String::from_utf8(wrl_scene::edit::apply_edits(text.as_bytes(), &enc.edits)).unwrap()
    };
    if let Some(out) = std::env::var_os("WRITE_CODED") {
        std::fs::write(out, &coded_text).unwrap();
    }
    let coded = wrl_lsp::Document::new(&coded_text, 2);
    // As the server keeps them for one open document.
    let cache = wrl_lsp::document_cache::DocumentCache::default();
    let t = Instant::now();
    let folds = wrl_lsp::folding::folding_ranges_with(&coded, &cache);
    println!(
        "folding: {} ranges in {:.1} ms",
        folds.len(),
        t.elapsed().as_secs_f64() * 1e3
    );
    let t = Instant::now();
    let again = wrl_lsp::folding::folding_ranges_with(&coded, &cache);
    println!(
        "folding again (summaries known): {} ranges in {:.1} ms",
        again.len(),
        t.elapsed().as_secs_f64() * 1e3
    );
    let t = Instant::now();
    let hints = wrl_lsp::inlay::inlay_hints_with(&coded, (0, 5000), &cache);
    println!(
        "inlay hints in the first 5,000 bytes: {} in {:.2} ms",
        hints.len(),
        t.elapsed().as_secs_f64() * 1e3
    );
    let images = std::env::var_os("IMAGES").is_some();
    let only = std::env::var("ONLY").ok();
    for ty in [
        "CodedIndexedFaceSet {",
        "CodedPositionInterpolator {",
        "CodedOrientationInterpolator {",
        " IndexedFaceSet {",
        " OrientationInterpolator {",
    ] {
        if only.as_deref().is_some_and(|o| !ty.contains(o)) {
            continue;
        }
        let (doc, text) = if ty.contains("Coded") {
            (&coded, &coded_text)
        } else {
            (&plain, &text)
        };
        let nth: usize = std::env::var("NTH")
            .ok()
            .and_then(|n| n.parse().ok())
            .unwrap_or(0);
        let Some((at, _)) = text.match_indices(ty).nth(nth) else {
            continue;
        };
        // The first hover, then the median of 10 more (coded-node hovers are cached by text).
        let mut times = Vec::new();
        let mut h = None;
        for _ in 0..11 {
            let t = Instant::now();
            h = wrl_lsp::hover::hover_with(
                doc,
                at as u32 + 2,
                wrl_lsp::hover::HoverOptions { images },
                &cache,
            );
            times.push(t.elapsed());
        }
        let first = times.remove(0);
        times.sort();
        let again = times[times.len() / 2];
        let md = h.map(|h| h.markdown).unwrap_or_default();
        if let (Some(dir), Some(i)) = (std::env::var_os("PNG_DIR"), md.find("base64,")) {
            use base64::Engine;
            let data = &md[i + 7..md[i..].find(')').map_or(md.len(), |j| i + j)];
            let name = ty.trim().trim_end_matches(" {");
            std::fs::write(
                std::path::Path::new(&dir).join(format!("{name}.png")),
                base64::engine::general_purpose::STANDARD
                    .decode(data)
                    .unwrap(),
            )
            .unwrap();
        }
        let md = match md.find("base64,") {
            Some(i) => format!("{}…({} chars)…)", &md[..i + 27], md.len() - i),
            None => md,
        };
        println!(
            "==== {ty} ({} bytes file) hover took {:.2} ms, again {:.2} ms\n{}\n",
            text.len(),
            first.as_secs_f64() * 1e3,
            again.as_secs_f64() * 1e3,
            md.split("\n---\n").last().unwrap_or("")
        );
    }
}
