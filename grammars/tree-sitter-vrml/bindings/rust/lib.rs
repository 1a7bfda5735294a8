//! Tree-sitter grammar for VRML97 and the X3D classic encoding's statements.
//!
//! ```
//! let mut parser = tree_sitter::Parser::new();
//! parser.set_language(&tree_sitter_vrml::LANGUAGE.into()).expect("the VRML grammar loads");
//! let tree = parser.parse("#VRML V2.0 utf8\nDEF Box1 Shape { geometry Box { size 1 2 3 } }\n", None).unwrap();
//! assert!(!tree.root_node().has_error());
//! ```
//!
//! The grammar is `grammar.js` beside this crate; `src/parser.c` is generated from it by
//! `tree-sitter generate` (see docs/tree-sitter.md). The queries are the editor's: highlights,
//! folds and locals.

use tree_sitter_language::LanguageFn;

extern "C" {
    fn tree_sitter_vrml() -> *const ();
}

/// The VRML language for a `tree_sitter::Parser` (`parser.set_language(&LANGUAGE.into())`).
#[allow(unsafe_code)] // the C function is the generated parser; it takes no arguments
pub const LANGUAGE: LanguageFn = unsafe { LanguageFn::from_raw(tree_sitter_vrml) };

/// The node kinds and their fields, as `tree-sitter generate` describes them.
pub const NODE_TYPES: &str = include_str!("../../src/node-types.json");

/// Syntax highlighting (standard capture names: `@keyword`, `@type`, `@property`, ...).
pub const HIGHLIGHTS_QUERY: &str = include_str!("../../queries/highlights.scm");

/// Folds: node bodies, lists, PROTO interfaces and bodies.
pub const FOLDS_QUERY: &str = include_str!("../../queries/folds.scm");

/// DEF names as definitions and USE and ROUTE names as references, one scope per file and
/// per PROTO.
pub const LOCALS_QUERY: &str = include_str!("../../queries/locals.scm");

/// The highlights with Helix's scope names (`constant.numeric`, `variable.other.member`, ...).
pub const HELIX_HIGHLIGHTS_QUERY: &str = include_str!("../../queries/helix/highlights.scm");
