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
