//! The server's state of each open document, by URI: the channel to the task that owns it,
//! its latest version, the decode problems found when it was saved, and its
//! [`DocumentCache`]. Closing a document lets go of all of it.

use std::collections::HashMap;
use std::sync::atomic::{AtomicI32, Ordering};
use std::sync::{Arc, Mutex};

use tokio::sync::{mpsc, watch};
use tower_lsp_server::ls_types::Uri;
use wrl_scene::Diagnostic;

use crate::document::{Change, Document};
use crate::document_cache::DocumentCache;

/// What the owner task of a document receives: a version and the changes that make it.
pub type Changes = (i32, Vec<Change>);

#[derive(Clone)]
pub struct DocHandle {
    pub changes: mpsc::UnboundedSender<Changes>,
    pub latest: watch::Receiver<Arc<Document>>,
    /// The last version queued for the owner.
    pub queued: Arc<AtomicI32>,
    pub cache: Arc<DocumentCache>,
}

impl DocHandle {
    /// The handle of a document just opened, with the ends its owner task keeps: where the
    /// changes come from and where it publishes versions.
    pub fn new(
        doc: Arc<Document>,
    ) -> (
        DocHandle,
        mpsc::UnboundedReceiver<Changes>,
        watch::Sender<Arc<Document>>,
    ) {
        let (changes, received) = mpsc::unbounded_channel();
        let queued = Arc::new(AtomicI32::new(doc.version()));
        let (versions, latest) = watch::channel(doc);
        let handle = DocHandle {
            changes,
            latest,
            queued,
            cache: Arc::default(),
        };
        (handle, received, versions)
    }
}

/// The decode problems found on save, and the version they are of.
type Saved = (i32, Arc<[Diagnostic]>);

#[derive(Default)]
pub struct OpenDocuments {
    handles: Mutex<HashMap<String, DocHandle>>,
    saved: Mutex<HashMap<String, Saved>>,
}

/// The key of a document's state.
pub fn key(uri: &Uri) -> String {
    uri.as_str().to_string()
}

impl OpenDocuments {
    /// Opening a document that is open already starts it afresh.
    pub fn open(&self, uri: &Uri, handle: DocHandle) {
        lock(&self.handles).insert(key(uri), handle);
    }

    pub fn handle(&self, uri: &Uri) -> Option<DocHandle> {
        lock(&self.handles).get(&key(uri)).cloned()
    }

    /// Every open document's key and handle (for what spans documents: workspace symbols).
    pub fn all(&self) -> Vec<(String, DocHandle)> {
        lock(&self.handles)
            .iter()
            .map(|(k, h)| (k.clone(), h.clone()))
            .collect()
    }

    pub fn is_open(&self, uri: &Uri) -> bool {
        lock(&self.handles).contains_key(&key(uri))
    }

    /// Queues changes for the document's owner; they are queued in the order of the calls.
    pub fn queue(&self, uri: &Uri, version: i32, batch: Vec<Change>) {
        // Under the lock: a request that reads `queued` next waits for this version.
        let handles = lock(&self.handles);
        if let Some(h) = handles.get(&key(uri)) {
            h.queued.store(version, Ordering::SeqCst);
            let _ = h.changes.send((version, batch));
        }
    }

    /// Lets go of the document's state: dropping its handle closes the owner's channel (the
    /// owner then clears the diagnostics and ends), and its cache goes with the handle once
    /// no running request holds it.
    pub fn close(&self, uri: &Uri) {
        lock(&self.handles).remove(&key(uri));
        lock(&self.saved).remove(&key(uri));
    }

    pub fn set_saved(&self, uri: &Uri, version: i32, problems: Arc<[Diagnostic]>) {
        lock(&self.saved).insert(key(uri), (version, problems));
    }

    /// The decode problems found when `version` was saved.
    pub fn saved(&self, uri: &Uri, version: i32) -> Option<Arc<[Diagnostic]>> {
        lock(&self.saved)
            .get(&key(uri))
            .filter(|(v, _)| *v == version)
            .map(|(_, d)| d.clone())
    }
}

fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().expect("open documents lock")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hover::{hover_with, HoverOptions};

    #[test]
    fn closing_a_document_drops_its_cache_and_save_problems() {
        let text = format!("#VRML V2.0 utf8\n{}", crate::code_actions::tests::grid("A"));
        let uri: Uri = "file:///a.wrl".parse().unwrap();
        let docs = OpenDocuments::default();
        let doc = Arc::new(Document::new(&text, 1));
        let (handle, _changes, _versions) = DocHandle::new(doc.clone());
        docs.open(&uri, handle);
        let cache = docs.handle(&uri).unwrap().cache;
        let at = text.find("IndexedFaceSet").unwrap() as u32 + 1;
        assert!(hover_with(&doc, at, HoverOptions::default(), &cache).is_some());
        assert_eq!(cache.len().0, 1, "the mesh hover is kept");
        docs.set_saved(&uri, 1, Arc::from(Vec::new()));
        assert!(docs.saved(&uri, 1).is_some() && docs.saved(&uri, 2).is_none());

        let kept = Arc::downgrade(&cache);
        drop(cache);
        docs.close(&uri);
        assert!(kept.upgrade().is_none(), "the cache went with the document");
        assert!(!docs.is_open(&uri) && docs.saved(&uri, 1).is_none());
        let (handle, _changes, _versions) = DocHandle::new(doc);
        docs.open(&uri, handle);
        assert_eq!(
            docs.handle(&uri).unwrap().cache.len(),
            (0, 0),
            "opened again: empty"
        );
    }
}
