//! Writes the JavaScript decoders' test vectors (the same files tests/js_decoders.rs writes and
//! checks) into a directory, for working on the decoders:
//!
//! `cargo run --release -p wrlc --example js_vectors -- DIR`

#[path = "../tests/js_vectors/mod.rs"]
mod js_vectors;

fn main() {
    let dir = std::env::args().nth(1).unwrap_or_else(|| {
        eprintln!("usage: js_vectors DIR");
        std::process::exit(2)
    });
    let started = std::time::Instant::now();
    let files = js_vectors::corpus();
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    for (path, counts) in js_vectors::write_all(std::path::Path::new(&dir), &files, threads) {
        println!(
            "{}: {} vectors ({})",
            path.display(),
            counts.total(),
            counts.summary()
        );
    }
    eprintln!("{:.1} s", started.elapsed().as_secs_f64());
}
