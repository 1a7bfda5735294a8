//! Edits inside one node for encoding and decoding: rename its type, replace a field's value,
//! add a field after another, remove a field. Everything else in the node (comments, other
//! fields, their formatting) stays as it is.

use crate::edit::TextEdit;
use crate::syntax_view::{FieldView, NodeView};

/// The whitespace at the start of the line that `offset` is on (for continuation lines).
pub fn indent_at(text: &[u8], offset: usize) -> String {
    let line_start = text[..offset]
        .iter()
        .rposition(|&b| b == b'\n' || b == b'\r')
        .map_or(0, |i| i + 1);
    text[line_start..]
        .iter()
        .take_while(|&&b| b == b' ' || b == b'\t')
        .map(|&b| b as char)
        .collect()
}

/// Tokens as a bracketed list, `per_line` tokens a line, continued lines indented.
pub fn token_list<T: std::fmt::Display>(
    values: &[T],
    per_line: usize,
    indent: &str,
    line_end: &str,
) -> String {
    let mut out = String::with_capacity(values.len() * 4 + 2);
    out.push('[');
    for (i, v) in values.iter().enumerate() {
        if i > 0 {
            if i % per_line == 0 {
                out.push_str(line_end);
                out.push_str(indent);
            } else {
                out.push(' ');
            }
        }
        push_display(&mut out, v);
    }
    out.push(']');
    out
}

/// Vectors as a bracketed list, `x y z, x y z`, `per_line` vectors a line.
pub fn vector_list(
    values: &[f32],
    dims: usize,
    per_line: usize,
    indent: &str,
    line_end: &str,
) -> String {
    let mut out = String::with_capacity(values.len() * 8 + 2);
    out.push('[');
    for (i, v) in values.chunks(dims).enumerate() {
        if i > 0 {
            out.push(',');
            if i % per_line == 0 {
                out.push_str(line_end);
                out.push_str(indent);
            } else {
                out.push(' ');
            }
        }
        for (j, x) in v.iter().enumerate() {
            if j > 0 {
                out.push(' ');
            }
            push_plain_f32(&mut out, *x);
        }
    }
    out.push(']');
    out
}

/// A decoded number as a plain VRML file would print it: shortest f32 round trip, no `.0`.
pub fn plain_f32(x: f32) -> String {
    let mut s = String::new();
    push_plain_f32(&mut s, x);
    s
}

/// [`plain_f32`] written onto `out`: a decoded mesh prints millions of them, and a String each
/// took a third of the time.
pub fn push_plain_f32(out: &mut String, x: f32) {
    // Display is the shortest round trip and never writes an exponent; -0 prints as 0.
    if x == 0.0 {
        out.push('0');
    } else {
        push_display(out, &x);
    }
}

fn push_display(out: &mut String, v: &impl std::fmt::Display) {
    use std::fmt::Write;
    write!(out, "{v}").expect("writing to a String");
}

/// Renames the node's type.
pub fn rename_type(node: &NodeView<'_>, new_type: &str) -> Option<TextEdit> {
    let t = node.type_name()?;
    Some(TextEdit {
        start: t.start() as usize,
        end: t.end() as usize,
        insert: new_type.as_bytes().to_vec(),
    })
}

/// Replaces the value of `field` (the text after its name).
pub fn replace_value(field: &FieldView<'_>, text: String) -> Option<TextEdit> {
    let v = field.value()?;
    Some(TextEdit {
        start: v.start() as usize,
        end: v.end() as usize,
        insert: text.into_bytes(),
    })
}

/// Adds `name value` after the end of `after` (a field or the node's type name), on its own
/// line with the indentation of `after`'s line.
pub fn insert_field_after(
    text: &[u8],
    after_end: usize,
    name: &str,
    value: &str,
    line_end: &str,
) -> TextEdit {
    let indent = indent_at(text, after_end);
    TextEdit::insert_at(after_end, format!("{line_end}{indent}{name} {value}"))
}

/// Writes an attribute's index list (`colorIndex`, `texCoordIndex`, ...): replaces the value of
/// `index_field` where the node has the field, or adds it after the attribute's own field
/// `attribute`. `list` writes the values, indented for the field it is given. `None` when the
/// index field has no value to replace.
pub fn set_index_list(
    text: &[u8],
    view: &NodeView<'_>,
    attribute: &str,
    index_field: &str,
    list: impl Fn(&FieldView<'_>) -> String,
    line_end: &str,
) -> Option<TextEdit> {
    match view.field(index_field) {
        Some(f) => replace_value(&f, list(&f)),
        None => {
            let after = view.field(attribute).expect("the attribute's field");
            Some(insert_field_after(
                text,
                after.0.end() as usize,
                index_field,
                &list(&after),
                line_end,
            ))
        }
    }
}

/// Removes a field together with the whitespace before it (so no blank line is left).
pub fn remove_field(text: &[u8], field: &FieldView<'_>) -> TextEdit {
    let start = field.0.start() as usize;
    let ws = text[..start]
        .iter()
        .rev()
        .take_while(|b| matches!(b, b' ' | b'\t' | b'\r' | b'\n' | b','))
        .count();
    TextEdit {
        start: start - ws,
        end: field.0.end() as usize,
        insert: Vec::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::edit::apply_edits;
    use crate::extract::find_nodes;

    #[test]
    fn edits_stay_inside_the_node_and_keep_comments() {
        let src = b"#VRML V2.0 utf8\nDEF P PositionInterpolator {\n  key [ 0 1 ] # two keys\n  keyValue [ 0 0 0, 1 1 1 ]\n}\n";
        let tree = wrl_syntax::parse(src.to_vec());
        let node = find_nodes(&tree, "PositionInterpolator")[0].node;
        let key = node.field("key").unwrap();
        let edits = vec![
            rename_type(&node, "CodedPositionInterpolator").unwrap(),
            replace_value(&key, token_list(&["0.0", "1.0"], 24, "", "\n")).unwrap(),
            insert_field_after(src, key.0.end() as usize, "ks", "1", "\n"),
            remove_field(src, &node.field("keyValue").unwrap()),
        ];
        let out = String::from_utf8(apply_edits(src, &edits)).unwrap();
        assert_eq!(out, "#VRML V2.0 utf8\nDEF P CodedPositionInterpolator {\n  key [0.0 1.0]\n  ks 1 # two keys\n}\n");
        assert_eq!(indent_at(b"a\n\t  x", 5), "\t  ");
        assert_eq!(token_list(&[1, 2, 3], 2, "  ", "\n"), "[1 2\n  3]");
        let printed: Vec<String> = [1.0, -0.0, 0.0, 0.5, -2.0, 1e-7, 3e9]
            .map(plain_f32)
            .to_vec();
        assert_eq!(
            printed,
            ["1", "0", "0", "0.5", "-2", "0.0000001", "3000000000"]
        );
    }

    proptest::proptest! {
        /// The format_f32 text without its `.0` (and -0 as 0), as decoded numbers were printed.
        #[test]
        fn plain_f32_is_format_f32_without_the_point_zero(bits in proptest::prelude::any::<u32>()) {
            let x = f32::from_bits(bits);
            let long = wrl_codec::interpolators::format_f32(x);
            let want = match long.strip_suffix(".0") {
                Some("-0") => "0".to_string(),
                Some(int) => int.to_string(),
                None => long,
            };
            proptest::prop_assert_eq!(plain_f32(x), want);
        }
    }
}
