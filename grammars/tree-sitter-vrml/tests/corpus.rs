//! Runs the examples of `test/corpus/*.txt` as `tree-sitter test` does, without the CLI: each
//! example's input is parsed and the tree's S-expression compared with the expected one.
//!
//! The format: a header (a line of three or more `=`, the example's name, the same line
//! again; `:skip` and `:error` may follow the name), the input, a line of three or more `-`,
//! and the expected tree. Comparison is on S-expressions with whitespace collapsed and lines
//! starting with `;` dropped; field names are compared only when the expected tree has some.

use std::path::Path;

use tree_sitter::Parser;

struct Example {
    file: String,
    name: String,
    input: String,
    expected: String,
    skip: bool,
    error: bool,
}

fn is_line_of(line: &str, c: char) -> bool {
    let line = line.trim_end_matches(['\r', '\n']);
    line.len() >= 3 && line.chars().all(|x| x == c)
}

/// The examples of one corpus file, in order.
fn read_examples(file: &str, text: &str) -> Vec<Example> {
    let lines: Vec<&str> = text.split_inclusive('\n').collect();
    // Headers: `===` / name and attribute lines / `===`.
    let mut headers = Vec::new(); // (first line, line after the header, name, skip, error)
    let mut i = 0;
    while i < lines.len() {
        if !is_line_of(lines[i], '=') {
            i += 1;
            continue;
        }
        let Some(close) = (i + 1..lines.len()).find(|&j| is_line_of(lines[j], '=')) else {
            break;
        };
        let (mut name, mut skip, mut error) = (String::new(), false, false);
        for line in &lines[i + 1..close] {
            match line.trim() {
                ":skip" => skip = true,
                ":error" => error = true,
                other => name.push_str(other),
            }
        }
        headers.push((i, close + 1, name, skip, error));
        i = close + 1;
    }
    let mut out = Vec::new();
    for (k, (_, body_start, name, skip, error)) in headers.iter().enumerate() {
        let body_end = headers.get(k + 1).map_or(lines.len(), |h| h.0);
        let body = &lines[*body_start..body_end];
        // The divider is the last line of dashes (an earlier one may be part of the input).
        let divider = body
            .iter()
            .rposition(|l| is_line_of(l, '-'))
            .unwrap_or_else(|| panic!("{file}: '{name}' has no '---' line"));
        // Every byte between the header and the divider but the last line end, as the CLI has
        // it (so the blank line after the header is part of the input).
        let mut input: String = body[..divider].concat();
        if input.ends_with('\n') {
            input.pop();
        }
        if input.ends_with('\r') {
            input.pop();
        }
        out.push(Example {
            file: file.to_string(),
            name: name.clone(),
            input,
            expected: normalize(&body[divider + 1..].concat()),
            skip: *skip,
            error: *error,
        });
    }
    out
}

/// Whitespace collapsed to single spaces, none before `)`, `;` comment lines dropped.
fn normalize(sexp: &str) -> String {
    let mut out = String::new();
    for line in sexp.lines().filter(|l| !l.trim_start().starts_with(';')) {
        for word in line.split_whitespace() {
            if !out.is_empty() && !word.starts_with(')') {
                out.push(' ');
            }
            out.push_str(word);
        }
    }
    out
}

/// A normalized S-expression without its field names (`name: (x)` becomes `(x)`): an expected
/// tree that has none is compared without them.
fn strip_fields(sexp: &str) -> String {
    let is_field = |w: &str| {
        w.strip_suffix(':').is_some_and(|f| {
            !f.is_empty() && f.bytes().all(|b| b.is_ascii_alphanumeric() || b == b'_')
        })
    };
    sexp.split(' ')
        .filter(|w| !is_field(w))
        .collect::<Vec<_>>()
        .join(" ")
}

fn corpus_examples() -> Vec<Example> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("test/corpus");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .expect("test/corpus exists")
        .map(|e| e.expect("a readable directory entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "txt"))
        .collect();
    files.sort();
    let mut out = Vec::new();
    for path in files {
        let text = std::fs::read_to_string(&path).expect("corpus files are UTF-8");
        let name = path
            .file_name()
            .expect("a file name")
            .to_string_lossy()
            .to_string();
        out.extend(read_examples(&name, &text));
    }
    out
}

#[test]
fn corpus_examples_give_the_expected_trees() {
    let examples = corpus_examples();
    assert!(
        examples.len() >= 30,
        "found only {} examples in test/corpus",
        examples.len()
    );
    let mut parser = Parser::new();
    parser
        .set_language(&tree_sitter_vrml::LANGUAGE.into())
        .expect("the VRML grammar loads");
    let mut failures = Vec::new();
    for ex in examples.iter().filter(|e| !e.skip) {
        let tree = parser
            .parse(&ex.input, None)
            .expect("no timeout or cancellation is set");
        if ex.error {
            if !tree.root_node().has_error() {
                failures.push(format!(
                    "{} / {}: expected an error, the tree has none",
                    ex.file, ex.name
                ));
            }
            continue;
        }
        // `to_sexp` puts a field's name right before its node (`name: (node_name)`).
        let mut actual = normalize(&tree.root_node().to_sexp());
        if !ex.expected.contains(": (") {
            actual = strip_fields(&actual);
        }
        if actual != ex.expected {
            failures.push(format!(
                "{} / {}:\n  expected: {}\n  actual:   {}",
                ex.file, ex.name, ex.expected, actual
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} examples differ:\n{}",
        failures.len(),
        examples.len(),
        failures.join("\n")
    );
}

#[test]
fn the_reader_splits_examples_as_tree_sitter_does() {
    let text = "==========\nFirst\n==========\n\nGroup {}\n\n---\n\n(source_file (node (node_type) (node_body)))\n\n=====\nSecond\n:error\n=====\nGroup {\n-----\n";
    let ex = read_examples("inline", text);
    assert_eq!(ex.len(), 2);
    assert_eq!(
        (ex[0].name.as_str(), ex[0].input.as_str()),
        ("First", "\nGroup {}\n")
    );
    assert_eq!(
        ex[0].expected,
        "(source_file (node (node_type) (node_body)))"
    );
    assert!(!ex[0].error && ex[1].error);
    assert_eq!(ex[1].input, "Group {");
    assert_eq!(normalize("(a\n  ; note\n  x: (b)\n)"), "(a x: (b))");
    assert_eq!(
        strip_fields("(a x: (b) (MISSING \":\") (c))"),
        "(a (b) (MISSING \":\") (c))"
    );
}
