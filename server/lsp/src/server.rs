//! The protocol glue: tower-lsp-server handlers that turn requests into calls of the feature
//! functions and their results into protocol types (through [`crate::convert`]).
//!
//! Each open document has one owner task, fed by a channel. A `didChange` handler queues its
//! changes before it awaits anything, so the owner applies them in the order they came; the
//! owner publishes every new version on a `watch` channel. A request waits until the version
//! it must see (the last one queued) is there, then runs its feature on that immutable
//! version on the blocking pool, where a panic becomes an error response instead of taking
//! the server down. Diagnostics are published once on open and then 200 ms after the last
//! change, only if no newer version has arrived meanwhile. On save every coded node is also
//! decoded, and the problems join the diagnostics of that version.
//!
//! The coding settings (`wrlc.*`) are read with `workspace/configuration` when the client
//! offers it (after `initialized` and on every `didChangeConfiguration`), else taken from
//! `didChangeConfiguration`'s own settings; code actions use the cached copy.

use std::collections::HashMap;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, OnceLock};
use std::time::Duration;

use tokio::sync::{mpsc, oneshot, watch};
use tower_lsp_server::jsonrpc::{Error, Result};
use tower_lsp_server::ls_types::*;
use tower_lsp_server::{Client, LanguageServer, LspService};

use crate::commands::Command;
use crate::convert;
use crate::deferred_action::Deferred;
use crate::document::{Change, Document, Spare};
use crate::document_cache::DocumentCache;
use crate::lines::Encoding;
use crate::open_documents::{self, Changes, DocHandle, OpenDocuments};
use crate::progress::{Watcher, WorkDone};
use crate::settings::Settings;

mod document_state_request;

/// The `languageId`s of documents the server does not read: X3D's XML encoding and other
/// languages a client may route here by mistake. Every other id is read as VRML: clients name
/// the language as they like (`vrml` from the editor packages and Vim, `wrlc` from Emacs's
/// `wrlc-mode`, an empty id from Neovim on a buffer without a filetype).
pub const NOT_VRML: [&str; 6] = ["x3d", "xml", "json", "html", "javascript", "typescript"];

/// How long diagnostics wait after the last change.
pub const DEBOUNCE: Duration = Duration::from_millis(200);

/// Runs the server on standard input and output until the client says `exit`; the process's
/// exit code: 0 when `shutdown` came first, else 1, as the protocol asks.
///
/// The runtime has one thread, which waits on the streams and runs the server: the server is
/// one task anyway ([`crate::transport`]), with a task per open document and big work on the
/// blocking pool. On a multi-thread runtime every message crossed two or three threads (the
/// one waiting on the stream, the one running the server, the document's owner), and after a
/// pause each crossing wakes an idle CPU: an edit after a 400 ms pause took 0.87–0.93 ms
/// (p50, 50 KB scene) against 0.78–0.79 ms on one thread (docs/language-server.md).
pub fn run_stdio() -> i32 {
    let runtime = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .expect("a tokio runtime");
    // Made inside the runtime: pipes and sockets are registered with its reactor.
    #[cfg(unix)]
    let shut_down =
        runtime.block_on(async { serve(crate::stdio::input(), crate::stdio::output()).await });
    #[cfg(not(unix))]
    let shut_down = runtime.block_on(serve(tokio::io::stdin(), tokio::io::stdout()));
    if shut_down {
        0
    } else {
        1
    }
}

/// Serves one client over any pair of byte streams (stdio, or a duplex pipe in tests), through
/// our own framing loop ([`crate::transport`]); true when the client asked for `shutdown`
/// before it stopped.
pub async fn serve<I, O>(input: I, output: O) -> bool
where
    I: tokio::io::AsyncRead + Unpin,
    O: tokio::io::AsyncWrite,
{
    let (service, socket) = LspService::build(|client| Backend {
        client,
        state: Arc::new(State::default()),
    })
    .custom_method(
        document_state_request::DOCUMENT_STATE,
        Backend::document_state,
    )
    .custom_method("window/workDoneProgress/cancel", Backend::cancel_work)
    .finish();
    crate::transport::run(input, output, service, socket).await
}

#[derive(Default)]
struct State {
    encoding: OnceLock<Encoding>,
    /// The client pulls diagnostics (`textDocument/diagnostic`), so they are not pushed.
    pull: AtomicBool,
    documents: OpenDocuments,
    /// The client answers `workspace/configuration`.
    configuration: AtomicBool,
    /// The client shows disabled code actions with their reason (`disabledSupport`); to other
    /// clients they are not sent, as the protocol asks.
    disabled_actions: AtomicBool,
    /// The client resolves a code action's edit when it is picked (`resolveSupport` with
    /// `edit`): costly actions are then sent without it (`code_actions::DEFER_ABOVE`).
    resolve_edits: AtomicBool,
    /// The `wrlc.*` settings (their defaults until read).
    settings: Mutex<Settings>,
    /// The client takes snippets in completions.
    snippets: AtomicBool,
    /// The client renders Markdown hovers, so mesh hovers may carry a thumbnail image.
    hover_images: AtomicBool,
    /// The client creates work-done progress tokens (`window/workDoneProgress/create`).
    create_progress: AtomicBool,
    /// The long commands under way, for their cancel.
    progress: Arc<crate::progress::Running>,
}

impl State {
    fn encoding(&self) -> Encoding {
        self.encoding.get().copied().unwrap_or_default()
    }

    fn settings(&self) -> Settings {
        self.settings.lock().expect("settings lock").clone()
    }

    fn set_settings(&self, wrlc: &serde_json::Value) {
        *self.settings.lock().expect("settings lock") = Settings::from_json(wrlc);
    }

    /// The diagnostics of a version: the check's, and the decode problems when it was saved.
    fn diagnostics(&self, uri: &Uri, doc: &Document) -> Vec<Diagnostic> {
        let enc = self.encoding();
        let saved = self.documents.saved(uri, doc.version());
        let check = doc.diagnostics();
        let mut all: Vec<wrl_scene::Diagnostic> = check
            .iter()
            .chain(saved.iter().flat_map(|d| d.iter()))
            .cloned()
            .collect();
        if self.settings().strict {
            wrl_scene::check::strict(&mut all);
        }
        all.iter()
            .map(|d| convert::diagnostic(doc.lines(), enc, d))
            .collect()
    }
}

struct Backend {
    client: Client,
    state: Arc<State>,
}

impl Backend {
    fn handle(&self, uri: &Uri) -> Result<DocHandle> {
        self.state.documents.handle(uri).ok_or_else(|| {
            Error::invalid_params(format!("the document {} is not open", uri.as_str()))
        })
    }

    /// What the features keep between requests on this document.
    fn cache(&self, uri: &Uri) -> Result<Arc<DocumentCache>> {
        Ok(self.handle(uri)?.cache)
    }

    /// The document with every change received so far applied.
    async fn document(&self, uri: &Uri) -> Result<Arc<Document>> {
        let handle = self.handle(uri)?;
        let target = handle.queued.load(Ordering::SeqCst);
        let mut latest = handle.latest.clone();
        let doc = latest
            .wait_for(|d| d.version() >= target)
            .await
            .map_err(|_| Error::invalid_params("the document was closed"))?;
        Ok(doc.clone())
    }

    /// Runs a feature on the document off the runtime's threads; a panic becomes an error.
    async fn run<T, F>(&self, uri: &Uri, f: F) -> Result<T>
    where
        T: Send + 'static,
        F: FnOnce(&Document, Encoding) -> T + Send + 'static,
    {
        let doc = self.document(uri).await?;
        self.run_on(doc, f).await
    }

    /// [`Backend::run`] on a version already in hand.
    async fn run_on<T, F>(&self, doc: Arc<Document>, f: F) -> Result<T>
    where
        T: Send + 'static,
        F: FnOnce(&Document, Encoding) -> T + Send + 'static,
    {
        let enc = self.state.encoding();
        let started = std::time::Instant::now();
        let result = tokio::task::spawn_blocking(move || f(&doc, enc)).await;
        crate::memory::after_work(started.elapsed());
        result.map_err(|e| failed_inside(&e.to_string()))
    }

    /// Reads the `wrlc` settings from the client, when it answers `workspace/configuration`.
    async fn refresh_settings(&self) {
        if !self.state.configuration.load(Ordering::SeqCst) {
            return;
        }
        let item = ConfigurationItem {
            scope_uri: None,
            section: Some("wrlc".to_string()),
        };
        if let Ok(values) = self.client.configuration(vec![item]).await {
            let wrlc = values.first().unwrap_or(&serde_json::Value::Null);
            self.state.set_settings(wrlc);
        }
    }

    /// Begins work-done progress for `title` on the client's token, or on one it creates.
    async fn begin_work(
        &self,
        token: Option<ProgressToken>,
        title: &str,
    ) -> Option<(WorkDone, crate::progress::WorkDoneGuard)> {
        let can_create = self.state.create_progress.load(Ordering::SeqCst);
        WorkDone::begin(&self.client, &self.state.progress, token, can_create, title).await
    }

    /// `window/workDoneProgress/cancel`: the work of that token stops before its next step.
    async fn cancel_work(&self, params: WorkDoneProgressCancelParams) {
        self.state.progress.cancel(&params.token);
    }

    /// `wrlc.analyzeFile`: checks and decode-validates a file read from disk, publishes the
    /// diagnostics for its URI and answers with a summary; reported as work-done progress,
    /// and stopped (nothing published) when the user cancels.
    async fn analyze_from_disk(
        &self,
        uri: Uri,
        token: Option<ProgressToken>,
    ) -> std::result::Result<serde_json::Value, Error> {
        let path = uri
            .to_file_path()
            .ok_or_else(|| Error::invalid_params(format!("{} is not a file URI", uri.as_str())))?
            .into_owned();
        let work = self.begin_work(token, "Analysing the file").await;
        let watcher = work
            .as_ref()
            .map_or_else(crate::progress::unwatched, |(w, _)| w.watcher());
        let enc = self.state.encoding();
        let started = std::time::Instant::now();
        let analysed = tokio::task::spawn_blocking(move || {
            let phase = |percentage: u32, what: &str| watcher.report(percentage, what.to_string());
            crate::analyze::analyze_file_watched(&path, &phase).map(|a| {
                a.map(|a| {
                    let diags: Vec<Diagnostic> = a
                        .diagnostics
                        .iter()
                        .map(|d| convert::diagnostic(a.doc.lines(), enc, d))
                        .collect();
                    (a.summary(&path), diags)
                })
            })
        })
        .await;
        crate::memory::after_work(started.elapsed());
        let outcome = analysed
            .map_err(|e| format!("the analysis failed inside the server: {e}"))
            .and_then(|r| r);
        let ending = match &outcome {
            Ok(Ok(_)) => "Analysed".to_string(),
            Ok(Err(_)) => "Cancelled".to_string(),
            Err(e) => e.clone(),
        };
        if let Some((w, _guard)) = work {
            w.end(ending).await;
        }
        match outcome {
            Ok(Ok((summary, diags))) => {
                self.client.publish_diagnostics(uri, diags, None).await;
                Ok(summary)
            }
            Ok(Err(_)) => Err(cancelled()),
            Err(e) => Err(Error::invalid_params(e)),
        }
    }

    /// `wrlc.encodeAll` and `wrlc.decodeAll`: the whole document's edit, made under work-done
    /// progress; cancelled, there is no edit.
    async fn whole_document_edit(
        &self,
        command: Command,
        uri: &Uri,
        token: Option<ProgressToken>,
    ) -> Result<WorkspaceEdit> {
        let encode = command == Command::EncodeAll;
        let title = if encode {
            "Encoding the document"
        } else {
            "Decoding the document"
        };
        let work = self.begin_work(token, title).await;
        let watcher: Watcher = work
            .as_ref()
            .map_or_else(crate::progress::unwatched, |(w, _)| w.watcher());
        let options = self.state.settings().coding;
        let target = uri.clone();
        let made = self
            .run(uri, move |doc, enc| {
                let action = if encode {
                    crate::code_actions::encode_all_watched(doc, &options, &watcher)
                } else {
                    crate::code_actions::decode_all_watched(doc, &watcher)
                };
                action.map(|a| {
                    let none = if encode {
                        "the document has no node to encode"
                    } else {
                        "the document has no coded node"
                    };
                    let a = a.ok_or_else(|| none.to_string())?;
                    match a.disabled {
                        Some(reason) => Err(reason),
                        None => Ok(convert::workspace_edit(doc.lines(), enc, &target, &a.edits)),
                    }
                })
            })
            .await;
        let ending = match &made {
            Ok(Ok(Ok(_))) => "Done".to_string(),
            Ok(Ok(Err(reason))) => reason.clone(),
            Ok(Err(_)) => "Cancelled".to_string(),
            Err(e) => e.message.to_string(),
        };
        if let Some((w, _guard)) = work {
            w.end(ending).await;
        }
        match made? {
            Ok(edit) => edit.map_err(Error::invalid_params),
            Err(_stopped) => Err(cancelled()),
        }
    }

    /// Formatting edits, or an error that says why the document is not formatted.
    async fn format(
        &self,
        uri: &Uri,
        range: Option<Range>,
        options: &FormattingOptions,
    ) -> Result<Option<Vec<TextEdit>>> {
        let (tab, spaces) = (options.tab_size, options.insert_spaces);
        let wrap = self.state.settings().wrap_arrays;
        self.run(uri, move |doc, enc| {
            let range = range.map(|r| convert::offsets(doc.lines(), enc, r));
            let edits = crate::formatting::format(doc, range, tab, spaces, wrap)?;
            let mut edits = convert::into_text_edits(doc.lines(), enc, edits);
            // A reformatted big document is one or a few big texts: they travel beside the
            // reply, not through its JSON value (held_text).
            for edit in &mut edits {
                edit.new_text = crate::held_text::hold(std::mem::take(&mut edit.new_text));
            }
            Ok(edits)
        })
        .await?
        .map(Some)
        // LSP's RequestFailed (-32803): the request was valid, the document cannot be formatted.
        .map_err(|e: String| Error {
            code: tower_lsp_server::jsonrpc::ErrorCode::ServerError(-32803),
            message: e.into(),
            data: None,
        })
    }

    /// Asks the client to apply `edit`; an error when it does not.
    async fn apply(&self, edit: WorkspaceEdit) -> Result<Option<serde_json::Value>> {
        let applied = self.client.apply_edit(edit).await?;
        if !applied.applied {
            return Err(Error::invalid_params(
                applied
                    .failure_reason
                    .unwrap_or_else(|| "the client did not apply the edit".to_string()),
            ));
        }
        Ok(None)
    }

    async fn offset_and_run<T, F>(&self, pos: &TextDocumentPositionParams, f: F) -> Result<T>
    where
        T: Send + 'static,
        F: FnOnce(&Document, Encoding, u32) -> T + Send + 'static,
    {
        let p = pos.position;
        self.run(&pos.text_document.uri, move |doc, enc| {
            let offset = convert::offset(doc.lines(), enc, p) as u32;
            f(doc, enc, offset)
        })
        .await
    }
}

/// Diagnostics that took at most this long last time are made in a task of the runtime, which
/// the thread that asked usually runs next (a cached check after a keystroke takes 0.1-0.3 ms
/// on 5 to 50 MB); longer ones go to the blocking pool, which costs two thread hand-offs but
/// never holds the runtime's thread for long. A check that turns out slow after a quick one
/// holds that thread once (`run_stdio`'s runtime has one: nothing is read meanwhile).
pub const INLINE_AT_MOST: Duration = Duration::from_millis(2);

/// The answer to a request whose work panicked.
fn failed_inside(what: &str) -> Error {
    let mut err = Error::internal_error();
    err.message = format!("the request failed inside the server: {what}").into();
    err
}

/// The answer to work the user cancelled (LSP's RequestCancelled).
fn cancelled() -> Error {
    Error {
        code: tower_lsp_server::jsonrpc::ErrorCode::RequestCancelled,
        message: "cancelled; nothing was changed".into(),
        data: None,
    }
}

/// A copy of `doc`'s text as a spare buffer, made on a blocking thread.
fn copy_in_background(doc: &Arc<Document>) -> oneshot::Receiver<Spare> {
    let (send, receive) = oneshot::channel();
    let doc = doc.clone();
    tokio::task::spawn_blocking(move || {
        let spare = doc.spare_copy();
        // Let go of the version first: the owner, once it has the copy, reuses that
        // version's own buffer only when nothing else holds it.
        drop(doc);
        let _ = send.send(spare);
    });
    receive
}

/// The owner of one document: applies changes in order, publishes versions and diagnostics.
async fn own_document(
    uri: Uri,
    mut doc: Arc<Document>,
    mut changes: mpsc::UnboundedReceiver<Changes>,
    versions: watch::Sender<Arc<Document>>,
    client: Client,
    state: Arc<State>,
) {
    let enc = state.encoding();
    let publish = |doc: Arc<Document>| {
        let (client, uri, state, latest) = (
            client.clone(),
            uri.clone(),
            state.clone(),
            versions.subscribe(),
        );
        tokio::spawn(async move {
            if state.pull.load(Ordering::SeqCst) {
                return;
            }
            let (checked, uri2) = (doc.clone(), uri.clone());
            let Ok(diags) =
                tokio::task::spawn_blocking(move || state.diagnostics(&uri2, &checked)).await
            else {
                return;
            };
            // Stale: a newer version will publish its own.
            if latest.borrow().version() == doc.version() {
                client
                    .publish_diagnostics(uri, diags, Some(doc.version()))
                    .await;
            }
        });
    };
    publish(doc.clone());
    let mut dirty = false;
    // While edits come, the version before the current one is kept: once no request uses it,
    // its text buffer takes the next version's text. When the edits pause, that buffer is
    // patched to the current text and kept at rest, so that the first keystroke after the
    // pause (or after the open, from a copy made meanwhile) patches a buffer instead of
    // writing a fresh one: one more copy of the text resident, for no page faults while the
    // user types.
    let mut retired: Option<Arc<Document>> = None;
    let mut at_rest: Option<Spare> = None;
    let mut copying = Some(copy_in_background(&doc));
    loop {
        let next = if dirty {
            tokio::select! {
                m = changes.recv() => m,
                () = tokio::time::sleep(DEBOUNCE) => {
                    dirty = false;
                    at_rest = retired
                        .take()
                        .and_then(|d| Arc::try_unwrap(d).ok())
                        .and_then(|d| d.into_spare_for(&doc));
                    if at_rest.is_none() {
                        copying = Some(copy_in_background(&doc));
                    }
                    publish(doc.clone());
                    continue;
                }
            }
        } else {
            changes.recv().await
        };
        let Some((mut version, mut batch)) = next else {
            break;
        };
        // Changes that queued up while the last ones were applied are applied together: a
        // burst of keystrokes costs one text and one reparse, not one each.
        while let Ok((later, more)) = changes.try_recv() {
            version = later;
            batch.extend(more);
        }
        if let Some(copy) = copying.as_mut() {
            match copy.try_recv() {
                Ok(spare) => (at_rest, copying) = (Some(spare), None),
                Err(oneshot::error::TryRecvError::Closed) => copying = None,
                Err(oneshot::error::TryRecvError::Empty) => {}
            }
        }
        let from_retired = retired
            .take()
            .and_then(|d| Arc::try_unwrap(d).ok())
            .and_then(Document::into_spare);
        // Without any spare, a copy under way is awaited rather than a fresh one made: it
        // is the same work, begun earlier (and it holds the version the copier was given,
        // which keeps the retired one from being reused meanwhile).
        if at_rest.is_none() && from_retired.is_none() {
            if let Some(copy) = copying.take() {
                at_rest = copy.await.ok();
            }
        }
        // The spare that holds the current text takes one patch; otherwise the retired one
        // takes two; a spare holding neither still lends its memory.
        let spare = match (at_rest.take(), from_retired) {
            (Some(rest), _) if rest.holds(&doc) => Some(rest),
            (rest, retired) => retired.or(rest),
        };
        let next = Arc::new(doc.apply_reusing(&batch, version, enc, spare));
        retired = Some(std::mem::replace(&mut doc, next));
        versions.send_replace(doc.clone());
        dirty = true;
    }
    // Closed: clear what was published, unless the document was opened again meanwhile.
    let reopened = state.documents.is_open(&uri);
    if !state.pull.load(Ordering::SeqCst) && !reopened {
        client.publish_diagnostics(uri, Vec::new(), None).await;
    }
}

impl LanguageServer for Backend {
    async fn initialize(&self, params: InitializeParams) -> Result<InitializeResult> {
        let caps = &params.capabilities;
        let markdown = caps
            .text_document
            .as_ref()
            .and_then(|t| t.hover.as_ref())
            .and_then(|h| h.content_format.as_ref())
            .is_some_and(|f| f.contains(&MarkupKind::Markdown));
        self.state.hover_images.store(markdown, Ordering::SeqCst);
        let progress = caps
            .window
            .as_ref()
            .and_then(|w| w.work_done_progress)
            .unwrap_or(false);
        self.state.create_progress.store(progress, Ordering::SeqCst);
        let offered = caps
            .general
            .as_ref()
            .and_then(|g| g.position_encodings.as_deref());
        let enc = convert::negotiate_encoding(offered);
        let _ = self.state.encoding.set(enc);
        let pull = caps
            .text_document
            .as_ref()
            .is_some_and(|t| t.diagnostic.is_some());
        self.state.pull.store(pull, Ordering::SeqCst);
        let configuration = caps
            .workspace
            .as_ref()
            .and_then(|w| w.configuration)
            .unwrap_or(false);
        self.state
            .configuration
            .store(configuration, Ordering::SeqCst);
        let disabled = caps
            .text_document
            .as_ref()
            .and_then(|t| t.code_action.as_ref())
            .and_then(|c| c.disabled_support)
            .unwrap_or(false);
        self.state
            .disabled_actions
            .store(disabled, Ordering::SeqCst);
        let resolve = caps
            .text_document
            .as_ref()
            .and_then(|t| t.code_action.as_ref())
            .and_then(|c| c.resolve_support.as_ref())
            .is_some_and(|r| r.properties.iter().any(|p| p == "edit"));
        self.state.resolve_edits.store(resolve, Ordering::SeqCst);
        let snippets = caps
            .text_document
            .as_ref()
            .and_then(|t| t.completion.as_ref())
            .and_then(|c| c.completion_item.as_ref())
            .and_then(|i| i.snippet_support)
            .unwrap_or(false);
        self.state.snippets.store(snippets, Ordering::SeqCst);
        let capabilities = ServerCapabilities {
            position_encoding: Some(convert::position_encoding(enc)),
            text_document_sync: Some(TextDocumentSyncCapability::Options(
                TextDocumentSyncOptions {
                    open_close: Some(true),
                    change: Some(TextDocumentSyncKind::INCREMENTAL),
                    save: Some(TextDocumentSyncSaveOptions::Supported(true)),
                    ..Default::default()
                },
            )),
            hover_provider: Some(HoverProviderCapability::Simple(true)),
            inlay_hint_provider: Some(OneOf::Left(true)),
            folding_range_provider: Some(FoldingRangeProviderCapability::Simple(true)),
            document_symbol_provider: Some(OneOf::Left(true)),
            definition_provider: Some(OneOf::Left(true)),
            references_provider: Some(OneOf::Left(true)),
            document_highlight_provider: Some(OneOf::Left(true)),
            rename_provider: Some(OneOf::Right(RenameOptions {
                prepare_provider: Some(true),
                work_done_progress_options: Default::default(),
            })),
            code_action_provider: Some(CodeActionProviderCapability::Options(CodeActionOptions {
                // Every kind the actions come in (convert::code_action), so that clients that
                // filter by kind, VS Code's "Quick Fix..." among them, find them.
                code_action_kinds: Some(vec![
                    CodeActionKind::QUICKFIX,
                    CodeActionKind::REFACTOR_REWRITE,
                    CodeActionKind::SOURCE,
                ]),
                resolve_provider: Some(true),
                ..Default::default()
            })),
            execute_command_provider: Some(ExecuteCommandOptions {
                commands: Command::ALL.map(|c| c.name().to_string()).to_vec(),
                ..Default::default()
            }),
            semantic_tokens_provider: Some(
                SemanticTokensOptions {
                    legend: SemanticTokensLegend {
                        token_types: crate::semantic_tokens::TOKEN_TYPES
                            .map(SemanticTokenType::new)
                            .to_vec(),
                        token_modifiers: crate::semantic_tokens::TOKEN_MODIFIERS
                            .map(SemanticTokenModifier::new)
                            .to_vec(),
                    },
                    range: Some(true),
                    full: Some(SemanticTokensFullOptions::Bool(true)),
                    work_done_progress_options: Default::default(),
                }
                .into(),
            ),
            document_link_provider: Some(DocumentLinkOptions {
                resolve_provider: Some(false),
                work_done_progress_options: Default::default(),
            }),
            selection_range_provider: Some(SelectionRangeProviderCapability::Simple(true)),
            workspace_symbol_provider: Some(OneOf::Left(true)),
            document_formatting_provider: Some(OneOf::Left(true)),
            document_range_formatting_provider: Some(OneOf::Left(true)),
            completion_provider: Some(CompletionOptions {
                trigger_characters: Some(vec![".".to_string()]),
                ..Default::default()
            }),
            diagnostic_provider: pull.then(|| {
                DiagnosticServerCapabilities::Options(DiagnosticOptions {
                    identifier: Some("wrlc".to_string()),
                    inter_file_dependencies: false,
                    workspace_diagnostics: false,
                    work_done_progress_options: Default::default(),
                })
            }),
            ..Default::default()
        };
        Ok(InitializeResult {
            capabilities,
            server_info: Some(ServerInfo {
                name: "wrlc".to_string(),
                version: Some(env!("CARGO_PKG_VERSION").to_string()),
            }),
            ..Default::default()
        })
    }

    async fn initialized(&self, _: InitializedParams) {
        self.refresh_settings().await;
    }

    async fn shutdown(&self) -> Result<()> {
        Ok(())
    }

    async fn did_change_configuration(&self, params: DidChangeConfigurationParams) {
        if self.state.configuration.load(Ordering::SeqCst) {
            self.refresh_settings().await;
        } else if let Some(wrlc) = params.settings.get("wrlc") {
            self.state.set_settings(wrlc);
        }
    }

    async fn did_save(&self, params: DidSaveTextDocumentParams) {
        let uri = params.text_document.uri;
        let Ok(doc) = self.document(&uri).await else {
            // Saved but not open here: a file too big for the client to send.
            if let Err(e) = self.analyze_from_disk(uri, None).await {
                self.client
                    .log_message(MessageType::WARNING, e.message)
                    .await;
            }
            return;
        };
        let checked = doc.clone();
        let Ok(problems) =
            tokio::task::spawn_blocking(move || crate::diagnostics::decode_problems(&checked))
                .await
        else {
            return;
        };
        self.state
            .documents
            .set_saved(&uri, doc.version(), problems.into());
        if self.state.pull.load(Ordering::SeqCst) {
            return;
        }
        let state = self.state.clone();
        let (u, d) = (uri.clone(), doc.clone());
        let Ok(diags) = tokio::task::spawn_blocking(move || state.diagnostics(&u, &d)).await else {
            return;
        };
        let latest = self.handle(&uri).map(|h| h.latest.borrow().version());
        if latest.is_ok_and(|v| v == doc.version()) {
            self.client
                .publish_diagnostics(uri, diags, Some(doc.version()))
                .await;
        }
    }

    async fn code_action(&self, params: CodeActionParams) -> Result<Option<CodeActionResponse>> {
        let uri = params.text_document.uri.clone();
        let options = self.state.settings().coding;
        let r = params.range;
        let only = params.context.only.clone();
        let show_disabled = self.state.disabled_actions.load(Ordering::SeqCst);
        let defer = self.state.resolve_edits.load(Ordering::SeqCst);
        self.run(&params.text_document.uri, move |doc, enc| {
            let range = convert::offsets(doc.lines(), enc, r);
            let actions = crate::code_actions::code_actions(doc, range, &options, defer);
            let wanted = |k: &CodeActionKind| {
                only.as_ref()
                    .is_none_or(|o| o.iter().any(|w| k.as_str().starts_with(w.as_str())))
            };
            Some(
                actions
                    .iter()
                    .filter(|a| show_disabled || a.disabled.is_none())
                    .map(|a| {
                        let mut action = convert::code_action(doc.lines(), enc, &uri, a);
                        if a.deferred {
                            action.data = Some(
                                Deferred {
                                    uri: open_documents::key(&uri),
                                    version: doc.version(),
                                    kind: a.kind,
                                    range,
                                }
                                .to_json(),
                            );
                        }
                        action
                    })
                    .filter(|a| a.kind.as_ref().is_none_or(wanted))
                    .map(CodeActionOrCommand::CodeAction)
                    .collect(),
            )
        })
        .await
    }

    async fn code_action_resolve(&self, mut action: CodeAction) -> Result<CodeAction> {
        let Some(d) = action.data.as_ref().and_then(Deferred::from_json) else {
            // Not one of ours to make: it already has what it needs.
            return Ok(action);
        };
        let uri: Uri = d
            .uri
            .parse()
            .map_err(|_| Error::invalid_params("the action's document URI does not parse"))?;
        let options = self.state.settings().coding;
        let target = uri.clone();
        let edit = self
            .run(&uri, move |doc, enc| {
                if doc.version() != d.version {
                    return Err(Error { code: tower_lsp_server::jsonrpc::ErrorCode::ContentModified, message: "the document changed since the action was offered; ask for the actions again".into(), data: None });
                }
                let made = crate::code_actions::resolve(doc, d.kind, d.range, &options).map_err(Error::invalid_params)?;
                Ok(convert::workspace_edit(doc.lines(), enc, &target, &made.edits))
            })
            .await??;
        action.edit = Some(edit);
        Ok(action)
    }

    async fn execute_command(
        &self,
        params: ExecuteCommandParams,
    ) -> Result<Option<serde_json::Value>> {
        let Some(command) = Command::parse(&params.command) else {
            return Err(Error::invalid_params(format!(
                "unknown command {}",
                params.command
            )));
        };
        let uri: Uri = params
            .arguments
            .first()
            .and_then(|a| a.as_str())
            .and_then(|s| s.parse().ok())
            .ok_or_else(|| Error::invalid_params("the argument is the document's URI"))?;
        let token = params.work_done_progress_params.work_done_token.clone();
        if command == Command::AnalyzeFile {
            return self.analyze_from_disk(uri, token).await.map(Some);
        }
        if matches!(command, Command::EncodeAll | Command::DecodeAll) {
            let edit = self.whole_document_edit(command, &uri, token).await?;
            return self.apply(edit).await;
        }
        let range: Option<Range> = params
            .arguments
            .get(1)
            .and_then(|r| serde_json::from_value(r.clone()).ok());
        if command.takes_range() && range.is_none() {
            return Err(Error::invalid_params(
                "the second argument is the range whose nodes are coded or decoded",
            ));
        }
        let options = self.state.settings().coding;
        let target = uri.clone();
        let edit = self
            .run(&uri, move |doc, enc| {
                let offsets = range
                    .map(|r| convert::offsets(doc.lines(), enc, r))
                    .unwrap_or((0, 0));
                let (action, none) = match command {
                    Command::Encode => (
                        crate::code_actions::encode_range(doc, offsets, &options),
                        "no node to encode in the range",
                    ),
                    Command::Decode => (
                        crate::code_actions::decode_range(doc, offsets),
                        "no coded node in the range",
                    ),
                    Command::AnalyzeFile | Command::EncodeAll | Command::DecodeAll => {
                        unreachable!("answered above")
                    }
                };
                let action = action.ok_or_else(|| none.to_string())?;
                match action.disabled {
                    Some(reason) => Err(reason),
                    None => Ok(convert::workspace_edit(
                        doc.lines(),
                        enc,
                        &target,
                        &action.edits,
                    )),
                }
            })
            .await?
            .map_err(Error::invalid_params)?;
        self.apply(edit).await
    }
    async fn did_open(&self, params: DidOpenTextDocumentParams) {
        let item = params.text_document;
        if NOT_VRML.contains(&item.language_id.as_str()) {
            let message = format!(
                "{} is not opened: its languageId {:?} is not VRML or X3D's classic encoding",
                item.uri.as_str(),
                item.language_id
            );
            self.client.log_message(MessageType::WARNING, message).await;
            return;
        }
        // Parsing happens before anything awaits, so changes queued next find the handle.
        let doc = Arc::new(Document::from_string(item.text, item.version));
        let (handle, rx, versions) = DocHandle::new(doc.clone());
        self.state.documents.open(&item.uri, handle);
        tokio::spawn(own_document(
            item.uri,
            doc,
            rx,
            versions,
            self.client.clone(),
            self.state.clone(),
        ));
    }

    async fn did_change(&self, params: DidChangeTextDocumentParams) {
        let batch: Vec<Change> = params
            .content_changes
            .into_iter()
            .map(|c| Change {
                range: c
                    .range
                    .map(|r| (convert::line_pos(r.start), convert::line_pos(r.end))),
                text: c.text,
            })
            .collect();
        let version = params.text_document.version;
        // Queued before any await: the owner sees changes in the order they came.
        self.state
            .documents
            .queue(&params.text_document.uri, version, batch);
    }

    async fn did_close(&self, params: DidCloseTextDocumentParams) {
        self.state.documents.close(&params.text_document.uri);
        crate::memory::after_close();
    }

    async fn diagnostic(
        &self,
        params: DocumentDiagnosticParams,
    ) -> Result<DocumentDiagnosticReportResult> {
        let uri = params.text_document.uri;
        let cache = self.cache(&uri)?;
        let doc = self.document(&uri).await?;
        let state = self.state.clone();
        let made = cache.clone();
        let asked = uri.clone();
        let work = move |doc: &Document| {
            let started = std::time::Instant::now();
            let items = state.diagnostics(&asked, doc);
            made.made_diagnostics(started.elapsed());
            items
        };
        let items = if cache
            .last_diagnostics()
            .is_some_and(|t| t <= INLINE_AT_MOST)
        {
            // As quick as the last one, most likely: a task of the runtime, which the thread
            // that asked runs next, without the two thread hand-offs of the blocking pool
            // (after a pause, these cost more than the work).
            tokio::spawn(async move { work(&doc) })
                .await
                .map_err(|e| failed_inside(&e.to_string()))?
        } else {
            self.run_on(doc, move |doc, _| work(doc)).await?
        };
        Ok(DocumentDiagnosticReportResult::Report(
            DocumentDiagnosticReport::Full(RelatedFullDocumentDiagnosticReport {
                related_documents: None,
                full_document_diagnostic_report: FullDocumentDiagnosticReport {
                    result_id: None,
                    items,
                },
            }),
        ))
    }

    async fn hover(&self, params: HoverParams) -> Result<Option<Hover>> {
        let options = crate::hover::HoverOptions {
            images: self.state.hover_images.load(Ordering::SeqCst),
        };
        let cache = self.cache(&params.text_document_position_params.text_document.uri)?;
        self.offset_and_run(
            &params.text_document_position_params,
            move |doc, enc, offset| {
                let h = crate::hover::hover_with(doc, offset, options, &cache)?;
                Some(Hover {
                    contents: HoverContents::Markup(MarkupContent {
                        kind: MarkupKind::Markdown,
                        value: h.markdown,
                    }),
                    range: Some(convert::range(doc.lines(), enc, h.range.0, h.range.1)),
                })
            },
        )
        .await
    }

    async fn inlay_hint(&self, params: InlayHintParams) -> Result<Option<Vec<InlayHint>>> {
        let r = params.range;
        let cache = self.cache(&params.text_document.uri)?;
        self.run(&params.text_document.uri, move |doc, enc| {
            let range = convert::offsets(doc.lines(), enc, r);
            let hints = crate::inlay::inlay_hints_with(doc, range, &cache);
            Some(
                hints
                    .into_iter()
                    .map(|h| InlayHint {
                        position: convert::lsp_position(
                            doc.lines().position(h.offset as usize, enc),
                        ),
                        label: InlayHintLabel::String(h.label),
                        kind: None,
                        text_edits: None,
                        tooltip: None,
                        padding_left: Some(true),
                        padding_right: Some(true),
                        data: None,
                    })
                    .collect(),
            )
        })
        .await
    }

    async fn folding_range(&self, params: FoldingRangeParams) -> Result<Option<Vec<FoldingRange>>> {
        let cache = self.cache(&params.text_document.uri)?;
        self.run(&params.text_document.uri, move |doc, _| {
            let folds = crate::folding::folding_ranges_with(doc, &cache);
            Some(
                folds
                    .iter()
                    .filter_map(|f| convert::folding_range(doc.lines(), f))
                    .collect(),
            )
        })
        .await
    }

    async fn document_symbol(
        &self,
        params: DocumentSymbolParams,
    ) -> Result<Option<DocumentSymbolResponse>> {
        self.run(&params.text_document.uri, |doc, enc| {
            let syms = crate::symbols::document_symbols(doc);
            Some(DocumentSymbolResponse::Nested(
                syms.iter()
                    .map(|s| convert::document_symbol(doc.lines(), enc, s))
                    .collect(),
            ))
        })
        .await
    }

    async fn goto_definition(
        &self,
        params: GotoDefinitionParams,
    ) -> Result<Option<GotoDefinitionResponse>> {
        let uri = params
            .text_document_position_params
            .text_document
            .uri
            .clone();
        self.offset_and_run(
            &params.text_document_position_params,
            move |doc, enc, offset| {
                let (a, b) = crate::navigation::definition(doc, offset)?;
                Some(GotoDefinitionResponse::Scalar(Location {
                    uri,
                    range: convert::range(doc.lines(), enc, a, b),
                }))
            },
        )
        .await
    }

    async fn references(&self, params: ReferenceParams) -> Result<Option<Vec<Location>>> {
        let uri = params.text_document_position.text_document.uri.clone();
        let include = params.context.include_declaration;
        self.offset_and_run(&params.text_document_position, move |doc, enc, offset| {
            let refs = crate::navigation::references(doc, offset, include);
            Some(
                refs.iter()
                    .map(|r| Location {
                        uri: uri.clone(),
                        range: convert::range(doc.lines(), enc, r.span.0, r.span.1),
                    })
                    .collect(),
            )
        })
        .await
    }

    async fn document_highlight(
        &self,
        params: DocumentHighlightParams,
    ) -> Result<Option<Vec<DocumentHighlight>>> {
        self.offset_and_run(&params.text_document_position_params, |doc, enc, offset| {
            let refs = crate::navigation::highlights(doc, offset);
            Some(
                refs.iter()
                    .map(|r| DocumentHighlight {
                        range: convert::range(doc.lines(), enc, r.span.0, r.span.1),
                        kind: Some(if r.is_definition {
                            DocumentHighlightKind::WRITE
                        } else {
                            DocumentHighlightKind::READ
                        }),
                    })
                    .collect(),
            )
        })
        .await
    }

    async fn prepare_rename(
        &self,
        params: TextDocumentPositionParams,
    ) -> Result<Option<PrepareRenameResponse>> {
        self.offset_and_run(&params, |doc, enc, offset| {
            let (a, b) = crate::navigation::prepare_rename(doc, offset)?;
            Some(PrepareRenameResponse::Range(convert::range(
                doc.lines(),
                enc,
                a,
                b,
            )))
        })
        .await
    }

    async fn rename(&self, params: RenameParams) -> Result<Option<WorkspaceEdit>> {
        let uri = params.text_document_position.text_document.uri.clone();
        let new_name = params.new_name.clone();
        let edits = self
            .offset_and_run(&params.text_document_position, move |doc, enc, offset| {
                crate::navigation::rename(doc, offset, &new_name).map(|edits| {
                    edits
                        .into_iter()
                        .map(|((a, b), text)| TextEdit {
                            range: convert::range(doc.lines(), enc, a, b),
                            new_text: text,
                        })
                        .collect::<Vec<_>>()
                })
            })
            .await?
            .map_err(|e| Error::invalid_params(e.to_string()))?;
        Ok(Some(WorkspaceEdit::new(HashMap::from([(uri, edits)]))))
    }

    async fn formatting(&self, params: DocumentFormattingParams) -> Result<Option<Vec<TextEdit>>> {
        self.format(&params.text_document.uri, None, &params.options)
            .await
    }

    async fn range_formatting(
        &self,
        params: DocumentRangeFormattingParams,
    ) -> Result<Option<Vec<TextEdit>>> {
        self.format(
            &params.text_document.uri,
            Some(params.range),
            &params.options,
        )
        .await
    }

    async fn completion(&self, params: CompletionParams) -> Result<Option<CompletionResponse>> {
        let snippets = self.state.snippets.load(Ordering::SeqCst);
        self.offset_and_run(&params.text_document_position, move |doc, enc, offset| {
            let c = crate::completion::completions(doc, offset);
            let items = c
                .entries
                .iter()
                .map(|e| convert::completion_item(doc.lines(), enc, c.replace, e, snippets))
                .collect();
            Some(CompletionResponse::Array(items))
        })
        .await
    }

    async fn semantic_tokens_full(
        &self,
        params: SemanticTokensParams,
    ) -> Result<Option<SemanticTokensResult>> {
        self.run(&params.text_document.uri, |doc, enc| {
            let data = semantic_tokens(doc, enc, None);
            Some(SemanticTokensResult::Tokens(data))
        })
        .await
    }

    async fn semantic_tokens_range(
        &self,
        params: SemanticTokensRangeParams,
    ) -> Result<Option<SemanticTokensRangeResult>> {
        let r = params.range;
        self.run(&params.text_document.uri, move |doc, enc| {
            let range = convert::offsets(doc.lines(), enc, r);
            let data = semantic_tokens(doc, enc, Some(range));
            Some(SemanticTokensRangeResult::Tokens(data))
        })
        .await
    }

    async fn document_link(&self, params: DocumentLinkParams) -> Result<Option<Vec<DocumentLink>>> {
        let base = params.text_document.uri.as_str().to_string();
        self.run(&params.text_document.uri, move |doc, enc| {
            let links = crate::links::links(doc, &base);
            Some(
                links
                    .into_iter()
                    .filter_map(|l| {
                        Some(DocumentLink {
                            range: convert::range(doc.lines(), enc, l.start, l.end),
                            target: Some(l.target.parse().ok()?),
                            tooltip: None,
                            data: None,
                        })
                    })
                    .collect(),
            )
        })
        .await
    }

    async fn selection_range(
        &self,
        params: SelectionRangeParams,
    ) -> Result<Option<Vec<SelectionRange>>> {
        let positions = params.positions;
        self.run(&params.text_document.uri, move |doc, enc| {
            let chains = positions.iter().map(|&p| {
                let offset = convert::offset(doc.lines(), enc, p) as u32;
                let ranges = crate::selection::selection_ranges(doc, offset);
                // Outermost first, each the parent of the next.
                let mut chain: Option<SelectionRange> = None;
                for &(a, b) in ranges.iter().rev() {
                    chain = Some(SelectionRange {
                        range: convert::range(doc.lines(), enc, a, b),
                        parent: chain.map(Box::new),
                    });
                }
                chain.unwrap_or(SelectionRange {
                    range: Range::new(p, p),
                    parent: None,
                })
            });
            Some(chains.collect())
        })
        .await
    }

    async fn symbol(
        &self,
        params: WorkspaceSymbolParams,
    ) -> Result<Option<WorkspaceSymbolResponse>> {
        let open = self.state.documents.all();
        let docs: Vec<(Uri, Arc<Document>)> = open
            .into_iter()
            .filter_map(|(key, h)| Some((key.parse().ok()?, h.latest.borrow().clone())))
            .collect();
        let enc = self.state.encoding();
        let query = params.query;
        let started = std::time::Instant::now();
        let found = tokio::task::spawn_blocking(move || {
            let refs: Vec<&Document> = docs.iter().map(|(_, d)| d.as_ref()).collect();
            let found = crate::workspace_symbols::workspace_symbols(&refs, &query);
            found
                .into_iter()
                .map(|f| {
                    let (uri, doc) = &docs[f.document];
                    #[allow(deprecated)]
                    SymbolInformation {
                        name: f.name,
                        kind: match f.kind {
                            crate::workspace_symbols::SymbolKind::Node => SymbolKind::OBJECT,
                            crate::workspace_symbols::SymbolKind::Proto
                            | crate::workspace_symbols::SymbolKind::ExternProto => {
                                SymbolKind::CLASS
                            }
                        },
                        tags: None,
                        deprecated: None,
                        location: Location {
                            uri: uri.clone(),
                            range: convert::range(doc.lines(), enc, f.span.0, f.span.1),
                        },
                        container_name: f.container.or(f.detail),
                    }
                })
                .collect::<Vec<_>>()
        })
        .await;
        crate::memory::after_work(started.elapsed());
        let found = found.map_err(|e| {
            let mut err = Error::internal_error();
            err.message = format!("the request failed inside the server: {e}").into();
            err
        })?;
        Ok(Some(WorkspaceSymbolResponse::Flat(found)))
    }
}

/// The semantic tokens of `range` (all: `None`), as the protocol sends them.
fn semantic_tokens(doc: &Document, enc: Encoding, range: Option<(u32, u32)>) -> SemanticTokens {
    let tokens = crate::semantic_tokens::tokens(doc, range);
    let data = crate::semantic_tokens::encode(doc, &tokens, enc)
        .into_iter()
        .map(
            |[delta_line, delta_start, length, token_type, token_modifiers_bitset]| SemanticToken {
                delta_line,
                delta_start,
                length,
                token_type,
                token_modifiers_bitset,
            },
        )
        .collect();
    SemanticTokens {
        result_id: None,
        data,
    }
}
