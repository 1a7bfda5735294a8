//! wrl-lsp: the VRML97 language server (`wrlc lsp`).
//!
//! Features are plain functions of a [`Document`] and a byte offset that return this crate's
//! own types, one file per feature: [`hover`], [`folding`], [`symbols`], [`navigation`],
//! [`code_actions`] (encode and decode in place, the decode check on save),
//! [`completion`]; diagnostics are `wrl_scene::check`, as in `wrlc check`. Protocol types
//! appear only in [`server`] (the tower-lsp-server glue), [`transport`] (the base protocol's
//! frames) and [`convert`] (positions and the conversion of results).

// Standard output is the protocol's channel: nothing in the server prints to it.
#![deny(clippy::print_stdout)]

pub mod analyze;
pub mod code_actions;
pub mod completion;
pub mod convert;
pub mod document;
pub mod folding;
pub mod formatting;
pub mod hover;
pub mod inlay;
pub mod locate;
pub mod memory;
pub mod navigation;
pub mod node_hover;
pub mod server;
pub mod symbols;
pub mod transport;

pub use document::{Change, Document};
pub use server::{run_stdio, serve};
