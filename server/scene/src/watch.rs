//! Following a long operation over a scene's nodes (coding or decoding a whole file): told
//! before each node how many of how many are done, the one watching answers whether to go on.
//! An editor shows the count as progress and stops the work when the user cancels.

use std::cell::Cell;

/// Someone following an operation node by node.
pub trait Watch {
    /// `done` of `total` nodes are done; false stops the operation before the next one.
    fn step(&self, done: usize, total: usize) -> bool;
}

/// The operation was stopped by its [`Watch`]; nothing it made is kept.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Stopped;

/// The count an operation keeps for its watch (none: nobody watches, nothing is counted).
pub(crate) struct Steps<'a> {
    watch: Option<&'a dyn Watch>,
    total: usize,
    done: Cell<usize>,
    stopped: Cell<bool>,
}

impl<'a> Steps<'a> {
    pub(crate) fn unwatched() -> Steps<'a> {
        Steps::new(None, 0)
    }

    pub(crate) fn new(watch: Option<&'a dyn Watch>, total: usize) -> Steps<'a> {
        Steps {
            watch,
            total,
            done: Cell::new(0),
            stopped: Cell::new(false),
        }
    }

    /// Steps over the nodes of `types` in `tree` that `selected` keeps (by their byte span),
    /// counted only when someone watches.
    pub(crate) fn over_nodes(
        watch: Option<&'a dyn Watch>,
        tree: &wrl_syntax::Tree,
        types: &[&str],
        selected: impl Fn(u32, u32) -> bool,
    ) -> Steps<'a> {
        if watch.is_none() {
            return Steps::unwatched();
        }
        let total = types
            .iter()
            .flat_map(|t| crate::extract::find_nodes(tree, t))
            .filter(|f| selected(f.node.0.start(), f.node.0.end()))
            .count();
        Steps::new(watch, total)
    }

    /// Called before each node: false when the watch has said to stop (now or before).
    pub(crate) fn next(&self) -> bool {
        if self.stopped.get() {
            return false;
        }
        let Some(watch) = self.watch else {
            return true;
        };
        let done = self.done.get();
        self.done.set(done + 1);
        let go_on = watch.step(done, self.total.max(done));
        self.stopped.set(!go_on);
        go_on
    }

    pub(crate) fn stopped(&self) -> bool {
        self.stopped.get()
    }

    /// The end, told to the watch as every node done (unless it stopped the work).
    pub(crate) fn finish(&self) -> Result<(), Stopped> {
        if self.stopped.get() {
            return Err(Stopped);
        }
        if let Some(watch) = self.watch {
            let done = self.done.get().max(self.total);
            if !watch.step(done, done) {
                return Err(Stopped);
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::encode::{encode_selection, encode_selection_watched, EncodeOptions};

    /// Records each step and stops once `stop_at` nodes are done.
    struct StopAt(usize, std::cell::RefCell<Vec<(usize, usize)>>);

    impl Watch for StopAt {
        fn step(&self, done: usize, total: usize) -> bool {
            self.1.borrow_mut().push((done, total));
            done < self.0
        }
    }

    fn two_meshes() -> wrl_syntax::Tree {
        let mesh = |name: &str| {
            format!("Shape {{ geometry DEF {name} IndexedFaceSet {{ coord Coordinate {{ point [ 0 0 0, 1 0 0, 1 1 0, 0 1 0, 0 0 1, 1 0 1, 1 1 1, 0 1 1 ] }} coordIndex [ 0 1 2 3 -1 4 5 6 7 -1 0 1 5 4 -1 2 3 7 6 -1 ] }} }}\n")
        };
        let text = format!("#VRML V2.0 utf8\n{}{}", mesh("A"), mesh("B"));
        wrl_syntax::parse(text.into_bytes())
    }

    #[test]
    fn a_watch_sees_every_node_and_can_stop_between_them() {
        let tree = two_meshes();
        let options = EncodeOptions {
            only_if_smaller: false,
            ..EncodeOptions::default()
        };
        let all = StopAt(usize::MAX, Default::default());
        let watched = encode_selection_watched(&tree, &options, None, Some(&all)).unwrap();
        assert_eq!(*all.1.borrow(), [(0, 2), (1, 2), (2, 2)]);
        let unwatched = encode_selection(&tree, &options, None);
        assert_eq!(watched.edits, unwatched.edits);
        assert_eq!(watched.nodes.len(), 2);

        let one = StopAt(1, Default::default());
        assert_eq!(
            encode_selection_watched(&tree, &options, None, Some(&one)).err(),
            Some(Stopped)
        );
        assert_eq!(
            *one.1.borrow(),
            [(0, 2), (1, 2)],
            "stopped before the second"
        );

        let coded = crate::edit::apply_edits(tree.text(), &unwatched.edits);
        let coded = wrl_syntax::parse(coded);
        let none = StopAt(0, Default::default());
        assert_eq!(
            crate::decode::decode_selection_watched(&coded, None, Some(&none)).err(),
            Some(Stopped)
        );
        let all = StopAt(usize::MAX, Default::default());
        let decoded = crate::decode::decode_selection_watched(&coded, None, Some(&all)).unwrap();
        assert_eq!(decoded.nodes.len(), 2);
        assert_eq!(*all.1.borrow(), [(0, 2), (1, 2), (2, 2)]);
    }
}
