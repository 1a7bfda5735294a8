//! Document and range formatting: `wrl_scene::format` with the client's indentation, and
//! re-wrapping of long number lists when the `wrlc.wrapArrays` setting asks for it
//! ([`crate::settings::Settings::wrap_arrays`]).

use wrl_scene::edit::TextEdit;
use wrl_scene::format::{format_edits, FormatOptions};

use crate::document::Document;

/// The formatting edits of a document, or of the lines that start in `range` (byte offsets);
/// an error that says why when the document has syntax errors.
pub fn format(
    doc: &Document,
    range: Option<(u32, u32)>,
    tab_size: u32,
    insert_spaces: bool,
    wrap_arrays: bool,
) -> Result<Vec<TextEdit>, String> {
    let indent = if insert_spaces {
        " ".repeat(tab_size.clamp(1, 16) as usize)
    } else {
        "\t".to_string()
    };
    let options = FormatOptions {
        indent,
        wrap_arrays,
        ..FormatOptions::default()
    };
    format_edits(
        doc.tree(),
        range.map(|(a, b)| (a as usize, b as usize)),
        &options,
    )
    .map_err(|e| e.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn indentation_follows_the_client_and_errors_say_why() {
        let doc = Document::new("#VRML V2.0 utf8\nGroup {\nchildren [ ]\n}\n", 1);
        let with = |tab, spaces| {
            format(&doc, None, tab, spaces, false).unwrap()[0]
                .insert
                .clone()
        };
        assert_eq!(with(4, true), b"    ");
        assert_eq!(with(4, false), b"\t");
        let broken = Document::new("#VRML V2.0 utf8\nGroup {\n", 1);
        assert!(format(&broken, None, 2, true, false)
            .unwrap_err()
            .contains("syntax errors"));
    }
}
