//! Work-done progress for the long commands (encode or decode a whole document, analyse a file
//! from disk): `$/progress` begin, reports and end, on the token the client gave with the
//! request or on one the server asks the client to create (`window/workDoneProgress/create`,
//! when the client says it handles it). The user may cancel
//! (`window/workDoneProgress/cancel`): the work stops before its next node and leaves
//! everything as it was.

use std::collections::HashMap;
use std::sync::atomic::{AtomicBool, AtomicU32, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};

use tokio::sync::mpsc;
use tower_lsp_server::ls_types::notification::Progress as ProgressNotification;
use tower_lsp_server::ls_types::*;
use tower_lsp_server::Client;

/// The progress tokens of the work under way, each with its cancel flag.
#[derive(Default)]
pub struct Running {
    cancelled: Mutex<HashMap<String, Arc<AtomicBool>>>,
    next: AtomicU64,
}

fn key(token: &ProgressToken) -> String {
    match token {
        NumberOrString::Number(n) => format!("n{n}"),
        NumberOrString::String(s) => format!("s{s}"),
    }
}

fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

impl Running {
    /// The user cancelled the work of `token` (unknown tokens are work that is over).
    pub fn cancel(&self, token: &ProgressToken) {
        if let Some(flag) = lock(&self.cancelled).get(&key(token)) {
            flag.store(true, Ordering::SeqCst);
        }
    }

    fn start(&self, token: &ProgressToken) -> Arc<AtomicBool> {
        let flag = Arc::new(AtomicBool::new(false));
        lock(&self.cancelled).insert(key(token), flag.clone());
        flag
    }

    fn finish(&self, token: &ProgressToken) {
        lock(&self.cancelled).remove(&key(token));
    }
}

/// One piece of work reported to the client.
pub struct WorkDone {
    client: Client,
    token: ProgressToken,
    cancelled: Arc<AtomicBool>,
    reports: Option<mpsc::UnboundedSender<(u32, String)>>,
    forwarder: Option<tokio::task::JoinHandle<()>>,
}

impl WorkDone {
    /// Begins reporting `title` on the client's `given` token, or on a token created for it
    /// when the client handles `window/workDoneProgress/create` (`can_create`); `None` when
    /// there is no way to report (the work is then done without).
    pub async fn begin(
        client: &Client,
        running: &Arc<Running>,
        given: Option<ProgressToken>,
        can_create: bool,
        title: &str,
    ) -> Option<(WorkDone, WorkDoneGuard)> {
        let (token, create) = match given {
            Some(t) => (t, false),
            None if can_create => {
                let n = running.next.fetch_add(1, Ordering::SeqCst);
                (NumberOrString::String(format!("wrlc-{n}")), true)
            }
            None => return None,
        };
        // Listening for a cancel before the client has the token: none is lost.
        let cancelled = running.start(&token);
        let guard = WorkDoneGuard {
            running: running.clone(),
            token: token.clone(),
        };
        if create
            && client
                .create_work_done_progress(token.clone())
                .await
                .is_err()
        {
            return None;
        }
        let (tx, mut rx) = mpsc::unbounded_channel::<(u32, String)>();
        let (c, t) = (client.clone(), token.clone());
        let forwarder = tokio::spawn(async move {
            while let Some((percentage, message)) = rx.recv().await {
                let report = WorkDoneProgress::Report(WorkDoneProgressReport {
                    cancellable: Some(true),
                    message: Some(message),
                    percentage: Some(percentage),
                });
                send(&c, &t, report).await;
            }
        });
        let begin = WorkDoneProgress::Begin(WorkDoneProgressBegin {
            title: title.to_string(),
            cancellable: Some(true),
            message: None,
            percentage: Some(0),
        });
        send(client, &token, begin).await;
        Some((
            WorkDone {
                client: client.clone(),
                token,
                cancelled,
                reports: Some(tx),
                forwarder: Some(forwarder),
            },
            guard,
        ))
    }

    /// What the blocking work reports through and asks whether to go on.
    pub fn watcher(&self) -> Watcher {
        Watcher {
            cancelled: self.cancelled.clone(),
            reports: self.reports.clone(),
            last: Arc::new(AtomicU32::new(0)),
        }
    }

    pub fn is_cancelled(&self) -> bool {
        self.cancelled.load(Ordering::SeqCst)
    }

    /// Ends the report, after every report sent before it, with `message`.
    pub async fn end(mut self, message: String) {
        self.reports.take();
        if let Some(f) = self.forwarder.take() {
            let _ = f.await;
        }
        let end = WorkDoneProgress::End(WorkDoneProgressEnd {
            message: Some(message),
        });
        send(&self.client, &self.token, end).await;
    }
}

/// Forgets the token's cancel flag when the work is over, however it ends.
pub struct WorkDoneGuard {
    running: Arc<Running>,
    token: ProgressToken,
}

impl Drop for WorkDoneGuard {
    fn drop(&mut self) {
        self.running.finish(&self.token);
    }
}

async fn send(client: &Client, token: &ProgressToken, value: WorkDoneProgress) {
    client
        .send_notification::<ProgressNotification>(ProgressParams {
            token: token.clone(),
            value: ProgressParamsValue::WorkDone(value),
        })
        .await;
}

/// The blocking side of a [`WorkDone`]: reports go to the client as the percentage grows
/// (at most one per percent), and a cancel is seen before the next step.
#[derive(Clone)]
pub struct Watcher {
    cancelled: Arc<AtomicBool>,
    reports: Option<mpsc::UnboundedSender<(u32, String)>>,
    last: Arc<AtomicU32>,
}

impl Watcher {
    /// Reports `percentage` with `message`; false when the work is cancelled.
    pub fn report(&self, percentage: u32, message: String) -> bool {
        if self.cancelled.load(Ordering::SeqCst) {
            return false;
        }
        let percentage = percentage.min(100);
        if percentage > self.last.fetch_max(percentage, Ordering::SeqCst) {
            if let Some(r) = &self.reports {
                let _ = r.send((percentage, message));
            }
        }
        true
    }
}

impl wrl_scene::watch::Watch for Watcher {
    fn step(&self, done: usize, total: usize) -> bool {
        let percentage = (done * 100).checked_div(total).unwrap_or(100) as u32;
        self.report(percentage, format!("{done} of {total} nodes"))
    }
}

/// A cancel flag with no client behind it: work that nobody watches.
pub fn unwatched() -> Watcher {
    Watcher {
        cancelled: Arc::new(AtomicBool::new(false)),
        reports: None,
        last: Arc::new(AtomicU32::new(0)),
    }
}
