//! Compiles the generated parser (`src/parser.c`, made by `tree-sitter generate`).

fn main() {
    let src = std::path::Path::new("src");
    let parser = src.join("parser.c");
    let mut build = cc::Build::new();
    build.std("c11").include(src).file(&parser);
    #[cfg(target_env = "msvc")]
    build.flag("-utf-8");
    build.compile("tree-sitter-vrml");
    println!("cargo:rerun-if-changed={}", parser.display());
    for header in ["parser.h", "alloc.h", "array.h"] {
        println!(
            "cargo:rerun-if-changed={}",
            src.join("tree_sitter").join(header).display()
        );
    }
}
