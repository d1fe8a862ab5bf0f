//! All-or-nothing steps without a copy per call.
//!
//! `step`, `step_counts`, `step_many` and `run` promise to leave the
//! controller unchanged when the inputs would drive its state out of the
//! finite range. The state (`AnyScheme<f64, 512>`: several KB) is stepped
//! in place; what makes a failed call undoable is a checkpoint — a full
//! copy taken once every [`CHECKPOINT_EVERY`] accepted calls, or after a
//! batch — and the journal of the calls accepted since. Undoing restores
//! the checkpoint and replays the journal: the step is deterministic, so
//! this gives back the state bit for bit, and its cost falls on the failed
//! call only.

/// Accepted calls between two checkpoints: a checkpoint costs one copy of
/// the state (~9 KB: ~9 bytes a call, amortised), an undo at most this many
/// replayed steps (~50 µs, on the refused call only), the journal
/// `CHECKPOINT_EVERY` inputs (≤ 40 KB).
pub(crate) const CHECKPOINT_EVERY: usize = 1024;

/// What a stepped state does.
pub(crate) trait Replay: Clone {
    /// One call's inputs.
    type Input: Copy;
    /// Applies `input`; `Err(())` if the state must not be kept.
    fn apply(&mut self, input: Self::Input) -> Result<f64, ()>;
}

/// A state `S` stepped in place, with the checkpoint and journal that undo
/// a refused call.
#[derive(Debug, Clone)]
pub(crate) struct Journaled<S: Replay> {
    live: S,
    checkpoint: Box<S>,
    journal: Vec<S::Input>,
}

impl<S: Replay> Journaled<S> {
    /// Starts at `state`.
    pub(crate) fn new(state: S) -> Self {
        Journaled {
            checkpoint: Box::new(state.clone()),
            live: state,
            journal: Vec::with_capacity(CHECKPOINT_EVERY),
        }
    }

    /// The current state.
    #[inline]
    pub(crate) fn get(&self) -> &S {
        &self.live
    }

    /// Changes the state outside the journal (reset, a new jump limit) and
    /// takes a checkpoint of the result.
    pub(crate) fn modify<R>(&mut self, f: impl FnOnce(&mut S) -> R) -> R {
        let r = f(&mut self.live);
        self.commit();
        r
    }

    /// One call: the output, or `Err(())` with the state as before it.
    #[inline]
    pub(crate) fn step(&mut self, input: S::Input) -> Result<f64, ()> {
        match self.live.apply(input) {
            Ok(v) => {
                if self.journal.len() < CHECKPOINT_EVERY {
                    self.journal.push(input);
                } else {
                    self.commit();
                }
                Ok(v)
            }
            Err(()) => {
                self.undo();
                Err(())
            }
        }
    }

    /// Reads through an API that needs `&mut` but changes nothing.
    pub(crate) fn read_mut<R>(&mut self, f: impl FnOnce(&mut S) -> R) -> R {
        f(&mut self.live)
    }

    /// A batch of calls, all or nothing: `f` steps the state through them
    /// and returns the index of the first refused one, after which the
    /// state is as before the batch.
    pub(crate) fn batch(
        &mut self,
        f: impl FnOnce(&mut S) -> Result<(), usize>,
    ) -> Result<(), usize> {
        match f(&mut self.live) {
            Ok(()) => {
                self.commit();
                Ok(())
            }
            Err(i) => {
                self.undo();
                Err(i)
            }
        }
    }

    /// The current state becomes the checkpoint.
    fn commit(&mut self) {
        (*self.checkpoint).clone_from(&self.live);
        self.journal.clear();
    }

    /// Back to the state after the last accepted call: the checkpoint, then
    /// the journal replayed (each of its calls was accepted from exactly
    /// this state, so each is again).
    fn undo(&mut self) {
        self.live.clone_from(&self.checkpoint);
        for &input in &self.journal {
            // Cannot fail: the same call from the same state succeeded.
            let _ = self.live.apply(input);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A sum refusing results above 100.
    #[derive(Debug, Clone, PartialEq)]
    struct Sum(Vec<f64>);

    impl Replay for Sum {
        type Input = f64;
        fn apply(&mut self, x: f64) -> Result<f64, ()> {
            let s = self.0.iter().sum::<f64>() + x;
            self.0.push(x);
            if s > 100.0 {
                Err(())
            } else {
                Ok(s)
            }
        }
    }

    /// Applies `inputs` in turn, the outputs into `seen`; the index of the
    /// first refused one.
    fn apply_all(s: &mut Sum, inputs: &[f64], seen: &mut Vec<f64>) -> Result<(), usize> {
        for (i, &x) in inputs.iter().enumerate() {
            seen.push(s.apply(x).map_err(|()| i)?);
        }
        Ok(())
    }

    #[test]
    fn a_refused_call_leaves_the_state_as_before() {
        let mut j = Journaled::new(Sum(vec![]));
        // Past several checkpoints, then one refused call.
        for _ in 0..(3 * CHECKPOINT_EVERY + 5) {
            // 1/64: exact sums, below the limit after 3 checkpoints.
            j.step(1.0 / 64.0).unwrap();
        }
        let before = j.get().clone();
        assert_eq!(j.step(1e3), Err(()));
        assert_eq!(j.get(), &before);
        assert_eq!(j.step(1.0).unwrap(), before.0.iter().sum::<f64>() + 1.0);
    }

    #[test]
    fn a_refused_batch_leaves_the_state_as_before() {
        let mut j = Journaled::new(Sum(vec![]));
        j.step(1.0).unwrap();
        let before = j.get().clone();
        let mut seen = vec![];
        let r = j.batch(|s| apply_all(s, &[1.0, 2.0, 1e3, 4.0], &mut seen));
        assert_eq!(r, Err(2));
        assert_eq!(seen, [2.0, 4.0]);
        assert_eq!(j.get(), &before);
        assert_eq!(j.batch(|s| apply_all(s, &[1.0], &mut vec![])), Ok(()));
        assert_eq!(j.get().0, [1.0, 1.0]);
        // A modification is kept, and an undo after it returns to it.
        j.modify(|s| s.0.clear());
        assert_eq!(j.step(1e3), Err(()));
        assert!(j.get().0.is_empty());
    }
}
