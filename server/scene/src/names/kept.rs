//! The scene index built again for the next version of a document from what the last one
//! found: a plain top-level statement whose green node and `StatementEnv` key are unchanged
//! adds the same DEFs, occurrences and ROUTEs, with its positions shifted (the reasoning is in
//! `statement_env`). Only the statements an edit touched, and those that see a changed
//! declaration, are walked.

use std::sync::{Arc, Mutex};

use wrl_syntax::{GreenNode, Tree};

use super::{Builder, DefEntry, Index, Occurrence, RouteEntry, TypeRef};
use crate::statement_env::{
    declarations_read, declarations_unchanged, is_plain, moved, Kept, StatementEnv,
};

/// What one plain statement added to the index, with spans relative to its start.
struct Fragment {
    defs: Vec<DefEntry>,
    occurrences: Vec<Occurrence>,
    routes: Vec<RouteEntry>,
    /// The PROTO declarations its node types named, with their green nodes: it holds only
    /// while they are unchanged (an instance's fields are looked up in them).
    proto_reads: Vec<(usize, Arc<GreenNode>)>,
}

/// The fragments of the last build, kept for the next one.
#[derive(Default)]
pub struct IndexCache {
    /// Held for a whole build: two builds at once would each drop what the other keeps.
    fragments: Mutex<Kept<Fragment>>,
}

impl std::fmt::Debug for IndexCache {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("IndexCache")
    }
}

impl Fragment {
    /// What `b` added since the marks, made relative to `start`.
    fn since(
        b: &Builder,
        marks: (usize, usize, usize),
        start: u32,
        proto_reads: Vec<(usize, Arc<GreenNode>)>,
    ) -> Fragment {
        let by = -(start as i64);
        Fragment {
            proto_reads,
            defs: b.index.defs[marks.0..]
                .iter()
                .map(|d| DefEntry {
                    name_span: moved(d.name_span, by),
                    node_span: moved(d.node_span, by),
                    ..d.clone()
                })
                .collect(),
            occurrences: b.index.occurrences[marks.1..]
                .iter()
                .map(|o| Occurrence {
                    span: moved(o.span, by),
                    ..*o
                })
                .collect(),
            routes: b.index.routes[marks.2..]
                .iter()
                .map(|r| RouteEntry {
                    span: moved(r.span, by),
                    ..r.clone()
                })
                .collect(),
        }
    }

    /// What later statements see of its DEFs: their names (and so their indices and what they
    /// hide) and types.
    fn exported(&self) -> impl Iterator<Item = String> + '_ {
        self.defs.iter().map(|d| match d.ty {
            TypeRef::Builtin(def) => format!("{} {}", d.name, def.name),
            TypeRef::Proto(p) => format!("{} proto {p}", d.name),
            TypeRef::Unknown => format!("{} unknown {}", d.name, d.type_name),
        })
    }

    /// Adds it to `b` for the statement now at `start`, as walking it would.
    fn replay(&self, b: &mut Builder, start: u32) {
        let by = start as i64;
        for d in &self.defs {
            let i = b.index.defs.len();
            b.defs
                .last_mut()
                .expect("a DEF scope")
                .1
                .insert(d.name.clone(), i);
            b.index.defs.push(DefEntry {
                name_span: moved(d.name_span, by),
                node_span: moved(d.node_span, by),
                ..d.clone()
            });
        }
        b.index
            .occurrences
            .extend(self.occurrences.iter().map(|o| Occurrence {
                span: moved(o.span, by),
                ..*o
            }));
        b.index
            .routes
            .extend(self.routes.iter().map(|r| RouteEntry {
                span: moved(r.span, by),
                ..r.clone()
            }));
    }
}

impl Index {
    /// [`Index::build`], reusing what `cache` kept of the last version's statements.
    pub fn build_kept(tree: &Tree, cache: &IndexCache) -> Index {
        let mut kept = cache.fragments.lock().unwrap_or_else(|e| e.into_inner());
        kept.begin();
        let mut env = StatementEnv::for_tree(tree);
        let mut b = Builder::for_tree(tree);
        let root = tree.root();
        for stmt in root.child_nodes() {
            let green = stmt.green();
            let key = env.key();
            let plain = is_plain(&stmt);
            if plain {
                let kept = kept.get_if(green, key, |f| {
                    declarations_unchanged(&root, &b.index.protos, &f.proto_reads)
                });
                if let Some(fragment) = kept {
                    fragment.replay(&mut b, stmt.start());
                    env.exports(fragment.exported());
                    continue;
                }
            }
            let marks = (
                b.index.defs.len(),
                b.index.occurrences.len(),
                b.index.routes.len(),
            );
            let (protos, scopes) = (b.index.protos.len(), b.index.scopes.len());
            b.proto_reads.clear();
            b.statement(stmt);
            // Statements come in text order, so sorting each one's occurrences sorts them all.
            b.index.occurrences[marks.1..].sort_by_key(|o| o.span);
            let declares_nothing_else =
                b.index.protos.len() == protos && b.index.scopes.len() == scopes;
            if plain && declares_nothing_else {
                let reads = declarations_read(&root, &b.index.protos, &b.proto_reads);
                let fragment = Fragment::since(&b, marks, stmt.start(), reads);
                env.exports(fragment.exported());
                kept.keep(green, key, Arc::new(fragment));
            } else if plain {
                env.declares(green);
            } else {
                let shown = crate::statement_env::shown(
                    &stmt,
                    || {
                        b.index.protos[protos..]
                            .iter()
                            .map(|p| (p.name.as_str(), p.external))
                            .collect()
                    },
                    || b.index.defs.len() - marks.0,
                    || b.index.scopes.len() - scopes,
                );
                match shown {
                    Some(shown) => env.exports(shown.into_iter()),
                    None => env.declares(green),
                }
            }
        }
        kept.end(env.into_pinned());
        b.index
    }
}
