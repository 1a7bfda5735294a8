//! `wrlc/documentState`, the server's one request outside LSP: an editor's status bar asks it
//! for the open document's state ([`crate::document_state`]) after the document changed.
//! Params: `{ "textDocument": { "uri" } }`; result: `{ "version", "codedNodes" }` for the
//! latest version received, or an error when the document is not open.

use serde_json::{json, Value};
use tower_lsp_server::jsonrpc::{Error, Result};
use tower_lsp_server::ls_types::Uri;

use super::Backend;

/// The request's method name.
pub const DOCUMENT_STATE: &str = "wrlc/documentState";

impl Backend {
    pub(super) async fn document_state(&self, params: Value) -> Result<Value> {
        let uri: Uri = params["textDocument"]["uri"]
            .as_str()
            .and_then(|s| s.parse().ok())
            .ok_or_else(|| Error::invalid_params("the params are { textDocument: { uri } }"))?;
        self.run(&uri, |doc, _| {
            let state = crate::document_state::document_state(doc);
            json!({ "version": state.version, "codedNodes": state.coded_nodes })
        })
        .await
    }
}
