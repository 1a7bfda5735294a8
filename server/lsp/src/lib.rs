//! wrl-lsp: the VRML97 language server (`wrlc lsp`).
//!
//! Features are plain functions of a [`Document`] and a byte offset that return this crate's
//! own types, one file per feature: [`hover`] (with [`node_hover`] for meshes and
//! interpolators), [`folding`], [`inlay`], [`symbols`], [`navigation`], [`completion`],
//! [`formatting`], [`code_actions`] (encode and decode in place), [`diagnostics`] (the
//! decode check on save; the rest is `wrl_scene::check`, as in `wrlc check`),
//! [`semantic_tokens`], [`links`] (document links), [`selection`] (selection ranges) and
//! [`workspace_symbols`]; [`analyze`] checks a file read from disk; [`document_state`] counts
//! the coded nodes for an editor's status bar (the request `wrlc/documentState`, in the
//! server's `document_state_request`).
//!
//! What they share: [`document`] (one version of an open document), [`lines`] (lines,
//! columns and byte offsets), [`locate`] (the tokens and nodes at an offset), [`members`]
//! (node types and the fields and events of a node), [`display`] (counts and VRML text for
//! people), [`document_cache`] (what features keep between requests on one document) over
//! [`bounded_cache`].
//!
//! Protocol types appear only in [`server`] (the tower-lsp-server glue, thin over the
//! features), [`convert`] (the conversion of positions and results), [`open_documents`] (the
//! server's state of each open document, by URI), [`progress`] (work-done progress) and
//! [`transport`] (the base protocol's frames). The server also uses [`settings`] (the `wrlc.*` settings, parsed in one place),
//! [`commands`] (the commands of `workspace/executeCommand`), [`deferred_action`] (the data
//! of a code action whose edit is made on resolve), [`progress`] (work-done progress and its
//! cancelling, for the long commands) and [`memory`] (memory given back after big requests).

// Standard output is the protocol's channel: nothing in the server prints to it.
#![deny(clippy::print_stdout)]

pub mod analyze;
pub mod bounded_cache;
pub mod code_actions;
pub mod commands;
pub mod completion;
pub mod convert;
pub mod deferred_action;
pub mod diagnostics;
pub mod display;
pub mod document;
pub mod document_cache;
pub mod document_state;
pub mod folding;
pub mod formatting;
pub mod held_text;
pub mod hover;
pub mod inlay;
pub mod lines;
pub mod links;
pub mod locate;
pub mod members;
pub mod memory;
pub mod navigation;
pub mod node_hover;
pub mod open_documents;
pub mod progress;
pub mod selection;
pub mod semantic_tokens;
pub mod server;
pub mod settings;
#[cfg(unix)]
pub mod stdio;
pub mod symbols;
pub mod transport;
pub mod workspace_symbols;

pub use document::{Change, Document, Spare};
pub use server::{run_stdio, serve};
