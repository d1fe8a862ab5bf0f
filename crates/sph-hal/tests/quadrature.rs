//! `QuadratureCount` against a true `i64` position whose low 16 or 32 bits
//! the simulated counter register shows.

use std::cell::Cell;
use std::rc::Rc;

use proptest::prelude::*;
use sph_hal::{CountSource, QuadratureCount};

/// A counter register over a shared true position, counts.
fn register16(pos: &Rc<Cell<i64>>) -> impl FnMut() -> u16 {
    let pos = pos.clone();
    move || pos.get().rem_euclid(1 << 16) as u16
}

fn register32(pos: &Rc<Cell<i64>>) -> impl FnMut() -> u32 {
    let pos = pos.clone();
    move || pos.get().rem_euclid(1 << 32) as u32
}

#[test]
fn wraps_both_ways_16_bit() {
    let pos = Rc::new(Cell::new(65_530));
    let mut q = QuadratureCount::start(register16(&pos));
    assert_eq!(q.counts(), 0);
    for (p, want) in [
        (65_541, 11),
        (65_524, -6),
        (40_000, -25_530),
        (10_000, -55_530),
        (-10, -65_540),
        (-30_000, -95_530),
    ] {
        pos.set(p);
        assert_eq!(q.poll(), want, "position {p}");
    }
    assert_eq!(q.counts(), -95_530);
}

#[test]
fn half_range_is_the_limit() {
    let pos = Rc::new(Cell::new(0));
    let mut q = QuadratureCount::start(register16(&pos));
    pos.set(32_767);
    assert_eq!(q.poll(), 32_767);
    // One more than half a range between two reads aliases backwards,
    // as the docs say.
    pos.set(32_767 + 32_768);
    assert_eq!(q.poll(), 32_767 - 32_768);
}

#[test]
fn reversed_and_rehomed() {
    let pos = Rc::new(Cell::new(7));
    let mut q = QuadratureCount::start(register32(&pos)).reversed();
    pos.set(1_007);
    assert_eq!(q.poll(), -1_000);
    q.set_counts(5);
    assert_eq!(q.counts(), 5);
    pos.set(1_000);
    assert_eq!(q.poll(), 12);
    let mut source = q.release();
    assert_eq!(source(), 1_000);
}

/// A counter chip on a bus that fails every third read.
struct Flaky {
    reads: u32,
    pos: Rc<Cell<i64>>,
}

impl CountSource for Flaky {
    type Raw = u16;
    type Error = &'static str;
    fn read_count(&mut self) -> Result<u16, &'static str> {
        self.reads += 1;
        if self.reads % 3 == 0 {
            Err("bus")
        } else {
            Ok(self.pos.get().rem_euclid(1 << 16) as u16)
        }
    }
}

#[test]
fn fallible_source_keeps_count_on_error() {
    let pos = Rc::new(Cell::new(100));
    let mut q = QuadratureCount::new(Flaky {
        reads: 0,
        pos: pos.clone(),
    })
    .unwrap();
    pos.set(200);
    assert_eq!(q.update(), Ok(100));
    pos.set(300);
    assert_eq!(q.update(), Err("bus"));
    assert_eq!(q.counts(), 100);
    // The motion during the failed read is not lost.
    pos.set(30_000);
    assert_eq!(q.update(), Ok(29_900));
}

proptest! {
    /// Any walk with steps under half a range is tracked exactly.
    #[test]
    fn tracks_true_position_16(start in any::<i64>().prop_map(|x| x / 4),
                               steps in prop::collection::vec(-32_767i64..=32_767, 1..200)) {
        let pos = Rc::new(Cell::new(start));
        let mut q = QuadratureCount::start(register16(&pos));
        for s in steps {
            pos.set(pos.get() + s);
            prop_assert_eq!(q.poll(), pos.get() - start);
        }
    }

    #[test]
    fn tracks_true_position_32(start in any::<i64>().prop_map(|x| x / 4),
                               steps in prop::collection::vec(-(i32::MAX as i64)..=i32::MAX as i64, 1..200)) {
        let pos = Rc::new(Cell::new(start));
        let mut q = QuadratureCount::start(register32(&pos));
        for s in steps {
            pos.set(pos.get() + s);
            prop_assert_eq!(q.poll(), pos.get() - start);
        }
    }
}

proptest! {
    /// The one count extender: `QuadratureCount`'s counts are sph-core's
    /// `CountTracker`'s, for both counter widths, over any walk that moves
    /// less than half the counter's range per read.
    #[test]
    fn counts_equal_sph_core_count_tracker(
        start in any::<i64>().prop_map(|x| x >> 20),
        steps in proptest::collection::vec(-32_767i64..=32_767, 1..200),
    ) {
        let pos = Rc::new(Cell::new(start));
        let mut q16 = QuadratureCount::start(register16(&pos));
        let mut q32 = QuadratureCount::start(register32(&pos));
        let mut t16 = sph_core::CountTracker::new();
        let mut t32 = sph_core::CountTracker::new();
        t16.update_u16(pos.get().rem_euclid(1 << 16) as u16);
        t32.update_u32(pos.get().rem_euclid(1 << 32) as u32);
        for d in steps {
            pos.set(pos.get() + d);
            t16.update_u16(pos.get().rem_euclid(1 << 16) as u16);
            t32.update_u32(pos.get().rem_euclid(1 << 32) as u32);
            prop_assert_eq!(q16.poll(), t16.position_counts());
            prop_assert_eq!(q32.poll(), t32.position_counts());
            prop_assert_eq!(q16.counts(), pos.get() - start);
        }
    }
}
