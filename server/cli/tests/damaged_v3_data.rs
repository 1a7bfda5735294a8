//! A format version 3 mesh whose `data` text is damaged (cut, a character that is not base64,
//! bits flipped in the middle): `wrlc decode` and `wrlc check` report an error at the node's
//! `data` field (or at the bad character) with its line:column and exit with 1; they never
//! panic, and `decode` writes nothing.

mod run_wrlc;

fn wrlc(args: &[&str], stdin: &str) -> (i32, String, String) {
    let (code, out, err) = run_wrlc::wrlc(args, stdin.as_bytes());
    (code, String::from_utf8_lossy(&out).into_owned(), err)
}

/// A 40 x 40 bumpy grid, coded in version 3: its `data` is a few thousand characters.
fn coded_scene() -> String {
    let n = 40;
    let mut points = Vec::new();
    let mut index = Vec::new();
    for i in 0..n {
        for j in 0..n {
            let h = ((i * 7 + j * 13) % 17) as f64 / 10.0;
            points.push(format!("{i} {h:.3} {j}"));
            if i + 1 < n && j + 1 < n {
                let v = i * n + j;
                index.push(format!(
                    "{} {} {} -1 {} {} {} -1",
                    v,
                    v + 1,
                    v + n + 1,
                    v,
                    v + n + 1,
                    v + n
                ));
            }
        }
    }
    let plain = format!(
        "#VRML V2.0 utf8\nShape {{\n  geometry IndexedFaceSet {{\n    coord Coordinate {{ point [ {} ] }}\n    coordIndex [ {} ]\n  }}\n}}\n",
        points.join(", "),
        index.join(" ")
    );
    let (code, coded, stderr) = wrlc(
        &["encode", "--format", "3", "--decoders", "none", "-"],
        &plain,
    );
    assert_eq!(code, 0, "{stderr}");
    assert!(coded.contains("version 3"), "{coded}");
    coded
}

/// The byte range of the text between the quotes of `data "…"` in the coded node (not the
/// PROTO declaration's empty default).
fn data_span(coded: &str) -> (usize, usize) {
    let key = " data \"";
    let start = coded.rfind(key).unwrap() + key.len();
    let end = start + coded[start..].find('"').unwrap();
    assert!(
        end - start > 1000,
        "the data text is long enough to damage in the middle"
    );
    (start, end)
}

/// 1-based line:column of a byte offset (the scene is ASCII).
fn line_column(text: &str, at: usize) -> String {
    let before = &text[..at];
    let line = before.matches('\n').count() + 1;
    let column = at - before.rfind('\n').map_or(0, |i| i + 1) + 1;
    format!("{line}:{column}")
}

/// Runs `decode` and `check` on a damaged scene and asserts the error, at `place` (line:column),
/// with `message` in it.
fn assert_refused(damaged: &str, place: &str, message: &str, what: &str) {
    let (code, out, stderr) = wrlc(&["decode", "-"], damaged);
    assert!(
        !stderr.contains("panicked"),
        "{what}: decode panicked: {stderr}"
    );
    assert_eq!(code, 1, "{what}: decode must fail: {stderr}");
    assert!(out.is_empty(), "{what}: decode wrote output");
    assert!(
        stderr.starts_with(&format!(
            "-:{place}: error: CodedIndexedFaceSet does not decode: "
        )) && stderr.contains(message),
        "{what}: decode's error should be at {place} and say {message:?}: {stderr}"
    );
    let (code, out, stderr) = wrlc(&["check", "-"], damaged);
    assert!(
        !stderr.contains("panicked"),
        "{what}: check panicked: {stderr}"
    );
    assert_eq!(code, 1, "{what}: check must fail: {out}{stderr}");
    let report = format!("{out}{stderr}");
    assert!(
        report
            .lines()
            .any(|l| l.starts_with(&format!("-:{place}: error: "))
                && l.contains(message)
                && l.contains("[coded-decode]")),
        "{what}: check should report a coded-decode error at {place} saying {message:?}: {report}"
    );
}

const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

fn with_data(coded: &str, (start, end): (usize, usize), data: &str) -> String {
    format!("{}{data}{}", &coded[..start], &coded[end..])
}

#[test]
fn the_undamaged_scene_decodes() {
    let coded = coded_scene();
    let (code, out, stderr) = wrlc(&["decode", "-"], &coded);
    assert_eq!(code, 0, "{stderr}");
    assert!(
        out.contains("IndexedFaceSet") && !out.contains("data \""),
        "{out}"
    );
    let (code, _, stderr) = wrlc(&["check", "-"], &coded);
    assert_eq!(code, 0, "{stderr}");
}

#[test]
fn a_cut_data_text_is_an_error_at_the_data_field() {
    let coded = coded_scene();
    let span = data_span(&coded);
    let data = &coded[span.0..span.1];
    // The field's position: the `data` keyword.
    let place = line_column(&coded, span.0 - " data \"".len() + 1);
    let n = data.len();
    // Cut to a whole number of groups, to 4k + 1, 4k + 2 and 4k + 3 characters, and to nothing.
    let cuts = [
        n / 2 / 4 * 4,
        n / 4 * 4 + 1,
        n / 3 / 4 * 4 + 2,
        n / 5 / 4 * 4 + 2,
        n / 3 / 4 * 4 + 3,
        n - 4,
        n - 1,
        0,
    ];
    for cut in cuts {
        let damaged = with_data(&coded, span, &data[..cut]);
        let what = format!("cut to {cut} of {n} characters");
        // The last character of a group of 2 or 3 has 4 or 2 bits beyond the last byte.
        let spare = |c: u8| ALPHABET.iter().position(|&a| a == c).unwrap() & [0, 0, 15, 3][cut % 4];
        if cut % 4 == 1 {
            // A lone character in the last group: the error points at it.
            let at = line_column(&damaged, span.0 + cut - 1);
            assert_refused(&damaged, &at, "a base64 text cannot end", &what);
        } else if cut % 4 != 0 && spare(data.as_bytes()[cut - 1]) != 0 {
            let at = line_column(&damaged, span.0 + cut - 1);
            assert_refused(&damaged, &at, "bits beyond the last byte", &what);
        } else {
            assert_refused(&damaged, &place, "data: ", &what);
        }
    }
}

#[test]
fn a_character_outside_base64_is_an_error_at_that_character() {
    let coded = coded_scene();
    let span = data_span(&coded);
    let data = &coded[span.0..span.1];
    for (at, c) in [
        (data.len() / 2, '='),
        (data.len() / 3, '*'),
        (7, ' '),
        (data.len() - 1, '.'),
    ] {
        let mut d = data.to_string();
        d.replace_range(at..at + 1, &c.to_string());
        let damaged = with_data(&coded, span, &d);
        let place = line_column(&damaged, span.0 + at);
        assert_refused(
            &damaged,
            &place,
            "not a base64 character",
            &format!("{c:?} at character {at}"),
        );
    }
}

#[test]
fn flipped_bits_in_the_middle_are_an_error_at_the_data_field() {
    let coded = coded_scene();
    let span = data_span(&coded);
    let data = &coded.as_bytes()[span.0..span.1];
    let place = line_column(&coded, span.0 - " data \"".len() + 1);
    let n = data.len();
    // Each flip changes one character to another base64 character, so the text stays valid
    // base64 and the damage reaches the range decoder (labels, then positions).
    for (at, bits) in [
        (n / 2, 1),
        (n / 2 + 1, 32),
        (n / 3, 7),
        (2 * n / 3, 16),
        (n / 5, 63),
        (12, 4),
    ] {
        let v = ALPHABET.iter().position(|&c| c == data[at]).unwrap();
        let mut d = data.to_vec();
        d[at] = ALPHABET[v ^ bits];
        let damaged = with_data(&coded, span, std::str::from_utf8(&d).unwrap());
        assert_refused(
            &damaged,
            &place,
            "data",
            &format!("bits {bits:#b} of character {at} flipped"),
        );
    }
}
