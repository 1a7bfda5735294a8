//! Prints the syntax errors of the files named on the command line (a debugging aid).
fn main() {
    for path in std::env::args().skip(1) {
        let bytes = std::fs::read(&path).expect("readable file");
        let bytes = if bytes.starts_with(&[0x1f, 0x8b]) {
            use std::io::Read;
            let mut out = Vec::new();
            if flate2::read::MultiGzDecoder::new(&bytes[..]).read_to_end(&mut out).is_err() {
                println!("{path}: gzip error");
                continue;
            }
            out
        } else {
            bytes
        };
        let tree = wrl_syntax::parse(bytes);
        let index = wrl_syntax::LineIndex::new(tree.text());
        for e in tree.errors() {
            let (line, col) = index.line_col(tree.text(), e.start);
            println!("{path}:{line}:{col}: {}", e.message);
        }
    }
}
