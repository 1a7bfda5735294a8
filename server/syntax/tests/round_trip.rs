//! The tree prints back byte for byte on every corpus file, and its tokens tile the input.

use wrl_syntax::parse;

#[test]
fn every_corpus_file_prints_back_byte_for_byte() {
    let mut checked = 0;
    for (name, content) in wrl_corpus::corpus_files() {
        let Ok(bytes) = content else { continue };
        let tree = parse(bytes.clone());
        assert!(
            tree.print() == bytes,
            "{name}: printed tree differs from the input"
        );
        if let Err(e) = tree.check_tiling() {
            panic!("{name}: {e}");
        }
        checked += 1;
    }
    eprintln!("round trip held on {checked} files");
}
