//! Kept results of runs of plain top-level statements: an edit costs a step per run, not a
//! replay per statement.
//!
//! A file of thousands of top-level statements (a KiCad model is one Shape per part of a
//! body) made every edit replay the kept result of each statement ([`Kept`]), at about 0.2 µs
//! each for the check and the scene index together, whatever the edit touched. So consecutive
//! plain statements are kept together as a run: their own results, and one result of the run
//! as a whole ([`Joinable::joined`]). A run whose members are the same green nodes as before,
//! and whose first member has the same key, is replayed as one: the key of each later member
//! follows from the key before it and what the members before it export, which are functions
//! of their text and key (`statement_env`).
//!
//! Where a run ends is decided by its last member's address (about one statement in
//! `target`, and at most `4 × target` statements a run), not by its place in the file: an
//! edit or an insertion changes only the runs around it, and the next edit finds the others
//! again. The members of a run that does not hold as a whole are looked up one by one.

use std::sync::Arc;

use wrl_syntax::SyntaxNode;

use crate::statement_env::{address, Kept, KeptEntry};

/// A kept result that consecutive statements' results can be joined into.
pub trait Joinable: Sized {
    /// The result of consecutive statements as one, from theirs, each given with its start
    /// relative to the first's.
    fn joined(parts: &[(u32, &Self)]) -> Self;
}

/// Consecutive plain statements' results, and the result of them as one.
pub struct Run<T> {
    members: Vec<KeptEntry<T>>,
    /// Each member's start relative to the first's: the text between statements is not in
    /// them, and a change there moves the members after it.
    starts: Vec<u32>,
    joined: T,
}

impl<T> Run<T> {
    /// How many statements it spans.
    pub fn len(&self) -> usize {
        self.members.len()
    }

    /// Its statements' result as one, relative to the first's start.
    pub fn joined(&self) -> &T {
        &self.joined
    }
}

/// The runs of one version of a document, for the next.
pub struct Runs<T> {
    /// Keyed by their first member's address and key.
    runs: Kept<Run<T>>,
    /// The members of the last version's runs that did not hold as a whole in this build.
    loose: Kept<T>,
    /// The run being made: its members, each with its start.
    open: Vec<(u32, KeptEntry<T>)>,
    /// About how many statements a run spans.
    target: usize,
}

/// About how many statements a run spans: more makes a run that an edit opens cost more
/// replays of its members, fewer more steps for the runs around it.
pub(crate) const TARGET: usize = 32;

impl<T: Joinable> Default for Runs<T> {
    fn default() -> Self {
        Runs::with_target(TARGET)
    }
}

impl<T: Joinable> Runs<T> {
    /// Runs of about `target` statements (`TARGET` but in tests).
    pub fn with_target(target: usize) -> Runs<T> {
        Runs {
            runs: Kept::default(),
            loose: Kept::default(),
            open: Vec::new(),
            target: target.max(1),
        }
    }

    pub fn begin(&mut self) {
        self.runs.begin();
        self.loose.forget();
        self.open.clear();
    }

    /// Drops what this build did not use; `pinned`: the statements its keys were made from.
    pub fn end(&mut self, pinned: Vec<Arc<wrl_syntax::GreenNode>>) {
        self.close();
        self.runs.end(pinned);
        self.loose.forget();
    }

    /// The run kept from `stmts[0]` (a plain statement) under `key`, when every member is the
    /// statement at its place in `stmts` and `holds` says its joined result still holds: it is
    /// kept in this build. A run found that does not hold has its members looked up one by one
    /// ([`Runs::statement`]).
    pub fn whole(
        &mut self,
        stmts: &[SyntaxNode<'_>],
        key: u64,
        holds: impl FnOnce(&T) -> bool,
    ) -> Option<Arc<Run<T>>> {
        let first = stmts.first()?;
        let entry = self.runs.take(address(first.green()), key)?;
        let run = &entry.value;
        let first_start = first.start();
        let same = run.members.len() <= stmts.len()
            && run
                .members
                .iter()
                .zip(&run.starts)
                .zip(stmts)
                .all(|((m, &at), s)| {
                    m.address == address(s.green()) && s.start() - first_start == at
                });
        if same && holds(&run.joined) {
            self.close();
            let run = run.clone();
            self.runs.push(entry);
            return Some(run);
        }
        self.loose.offer(run.members.iter().cloned());
        None
    }

    /// The kept result of `stmts[0]` (a plain statement no run kept whole starts at) under
    /// `key`, when `holds` says it still holds: it joins the run being made.
    pub fn statement(
        &mut self,
        stmts: &[SyntaxNode<'_>],
        key: u64,
        holds: impl FnOnce(&T) -> bool,
    ) -> Option<Arc<T>> {
        let stmt = stmts.first()?;
        let at = address(stmt.green());
        let mut entry = self.loose.take(at, key);
        if entry.is_none() && self.loose.peek_next().is_none() {
            // An edit in the first statement of a run, or a statement inserted before one:
            // that run's first member is gone, but the others may follow. Unless the next
            // statement starts it, and it may hold whole.
            let next = stmts.get(1).map(|s| address(s.green()));
            if self.runs.peek_next().map(|r| r.address) != next {
                if let Some(run) = self.runs.take_next() {
                    self.loose.offer(run.value.members.iter().cloned());
                    entry = self.loose.take(at, key);
                }
            }
        }
        let entry = entry.filter(|e| holds(&e.value))?;
        let value = entry.value.clone();
        self.member(stmt.start(), entry);
        Some(value)
    }

    /// `stmt`'s result, made anew, kept under `key`: it joins the run being made.
    pub fn keep(&mut self, stmt: &SyntaxNode<'_>, key: u64, value: Arc<T>) {
        let entry = KeptEntry {
            address: address(stmt.green()),
            key,
            pinned: stmt.green().clone(),
            value,
        };
        self.member(stmt.start(), entry);
    }

    /// A statement whose result is not kept: the run being made ends before it.
    pub fn interrupt(&mut self) {
        self.close();
    }

    fn member(&mut self, start: u32, entry: KeptEntry<T>) {
        let ends = ends_run(entry.address, self.target) || self.open.len() + 1 >= 4 * self.target;
        self.open.push((start, entry));
        if ends {
            self.close();
        }
    }

    /// Keeps the run being made.
    fn close(&mut self) {
        let Some(&(first, _)) = self.open.first() else {
            return;
        };
        let parts: Vec<(u32, &T)> = self
            .open
            .iter()
            .map(|(start, e)| (start - first, &*e.value))
            .collect();
        let joined = T::joined(&parts);
        let starts = parts.iter().map(|(at, _)| *at).collect();
        let members: Vec<KeptEntry<T>> = self.open.drain(..).map(|(_, e)| e).collect();
        let (address, key, pinned) = (
            members[0].address,
            members[0].key,
            members[0].pinned.clone(),
        );
        self.runs.push(KeptEntry {
            address,
            key,
            pinned,
            value: Arc::new(Run {
                members,
                starts,
                joined,
            }),
        });
    }
}

/// Whether a run ends with the statement at `address`: for about one address in `target`.
fn ends_run(address: usize, target: usize) -> bool {
    let mixed = (address as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15);
    (mixed >> 32).is_multiple_of(target as u64)
}

#[cfg(test)]
mod tests {
    use super::*;
    use wrl_syntax::parse;

    /// The statements' texts, as a result: what joining must keep in order.
    impl Joinable for Vec<(u32, String)> {
        fn joined(parts: &[(u32, &Self)]) -> Self {
            parts
                .iter()
                .flat_map(|(at, p)| p.iter().map(move |(s, t)| (s + at, t.clone())))
                .collect()
        }
    }

    /// One build over `tree`, as the scene index and the check make theirs: what it replayed
    /// (runs and statements) and what it made anew.
    fn build(
        runs: &mut Runs<Vec<(u32, String)>>,
        tree: &wrl_syntax::Tree,
    ) -> (usize, usize, usize) {
        let stmts: Vec<SyntaxNode<'_>> = tree.root().child_nodes().collect();
        let (mut whole, mut replayed, mut made) = (0, 0, 0);
        runs.begin();
        let mut i = 0;
        while i < stmts.len() {
            let s = stmts[i];
            let text = String::from_utf8_lossy(&tree.text()[s.start() as usize..s.end() as usize])
                .into_owned();
            if let Some(run) = runs.whole(&stmts[i..], 0, |_| true) {
                let start = s.start();
                for (at, t) in run.joined() {
                    let (a, b) = ((start + at) as usize, (start + at) as usize + t.len());
                    assert_eq!(&tree.text()[a..b], t.as_bytes(), "a run replayed in place");
                }
                whole += 1;
                i += run.len();
                continue;
            }
            match runs.statement(&stmts[i..], 0, |_| true) {
                Some(kept) => {
                    assert_eq!(kept[0].1, text);
                    replayed += 1;
                }
                None => {
                    runs.keep(&s, 0, Arc::new(vec![(0, text)]));
                    made += 1;
                }
            }
            i += 1;
        }
        runs.end(Vec::new());
        (whole, replayed, made)
    }

    fn scene(n: usize) -> String {
        let mut t = String::from("#VRML V2.0 utf8\n");
        for i in 0..n {
            t.push_str(&format!("Shape {{ geometry Box {{ size {i} 1 1 }} }}\n"));
        }
        t
    }

    fn edit(tree: &wrl_syntax::Tree, at: usize, piece: &str) -> wrl_syntax::Tree {
        let (e, text) = wrl_syntax::Edit::apply(tree.text(), at, at, piece.as_bytes());
        wrl_syntax::reparse(tree, &e, text).0
    }

    #[test]
    fn an_edit_walks_one_statement_and_replays_the_runs_around_it() {
        let text = scene(2000);
        let mut runs = Runs::default();
        let tree = parse(text.clone().into_bytes());
        let (_, _, made) = build(&mut runs, &tree);
        assert_eq!(made, 2001, "the header and the shapes");
        let mut tree = tree;
        for (k, line) in [1000usize, 10, 1999, 0, 1000, 1001, 500]
            .into_iter()
            .enumerate()
        {
            // The start of a statement's `size` numbers, and a space there.
            let at = tree
                .text()
                .split(|&b| b == b'\n')
                .take(line + 1)
                .map(|l| l.len() + 1)
                .sum::<usize>()
                + 28;
            tree = edit(&tree, at, " ");
            let (whole, replayed, made) = build(&mut runs, &tree);
            assert_eq!(made, 1, "edit {k}: one statement walked");
            assert!(
                replayed <= 4 * TARGET * 2,
                "edit {k}: {replayed} statements replayed one by one"
            );
            assert!(whole * TARGET < 2000 * 4, "edit {k}: {whole} runs");
        }
    }

    #[test]
    fn text_between_statements_moves_the_members_after_it() {
        let mut runs = Runs::default();
        let tree = parse(scene(300).into_bytes());
        build(&mut runs, &tree);
        let mut tree = tree;
        for line in [150, 3, 299] {
            let at = tree
                .text()
                .split(|&b| b == b'\n')
                .take(line)
                .map(|l| l.len() + 1)
                .sum::<usize>();
            // Between two statements: no statement changes, but those after it move (the
            // build asserts that every replayed run lies where its text is).
            tree = edit(&tree, at, "# a comment\n  ");
            let (_, replayed, made) = build(&mut runs, &tree);
            assert_eq!(made, 0);
            assert!(replayed <= 4 * TARGET, "{replayed} replayed one by one");
        }
    }

    #[test]
    fn an_inserted_statement_leaves_the_runs_after_it_whole() {
        let mut runs = Runs::default();
        let tree = parse(scene(1000).into_bytes());
        build(&mut runs, &tree);
        let at = tree.text().len() / 2;
        let at = at + tree.text()[at..].iter().position(|&b| b == b'\n').unwrap() + 1;
        let tree = edit(&tree, at, "Group {}\n");
        let (_, replayed, made) = build(&mut runs, &tree);
        assert_eq!(made, 1);
        assert!(replayed <= 4 * TARGET * 2, "{replayed} replayed one by one");
        // And the next build replays runs only, but for the run the insertion opened.
        let (whole, replayed, made) = build(&mut runs, &tree);
        assert_eq!((made, replayed), (0, 0));
        assert!(whole < 1000 / 4, "{whole} runs");
    }
}
