//! The random faults' processes, each a pure function of the run's fault
//! stream ([`unit`]): which ticks are missed (a two-state chain, so that
//! misses come in bursts of a given mean length) and what the decoder makes
//! of the edges it sees (lost or doubled for good).

use crate::random::unit;

/// Which control ticks are missed: a two-state (Gilbert) chain with
/// stationary miss rate `p` and mean run length `B` of missed ticks.
///
/// After a missed tick the next is missed with probability `stay = 1 − 1/B`
/// (so a run's length is geometric with mean `B`); after a tick that ran,
/// with probability `enter = p/(B·(1 − p))` (so that the stationary share of
/// missed ticks, `enter/(enter + 1/B)`, is `p`). Independent misses are the
/// case `stay = enter = p`, `B = 1/(1 − p)`: any `B` up to that gives them,
/// the same draws as a chain-free comparison `u < p`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct MissChain {
    enter: f64,
    stay: f64,
    missed: bool,
}

impl MissChain {
    /// The chain for miss rate `rate` in `[0, 1)` and mean run length
    /// `burst ≥ 1`; it starts after a tick that ran.
    pub(crate) fn new(rate: f64, burst: f64) -> Self {
        let independent_run = 1.0 / (1.0 - rate);
        let (enter, stay) = if rate <= 0.0 {
            (0.0, 0.0)
        } else if burst <= independent_run {
            (rate, rate)
        } else {
            (rate / (burst * (1.0 - rate)), 1.0 - 1.0 / burst)
        };
        MissChain {
            enter,
            stay,
            missed: false,
        }
    }

    /// The next tick, from a uniform draw `u` in `[0, 1)`: true if missed.
    pub(crate) fn next(&mut self, u: f64) -> bool {
        let p = if self.missed { self.stay } else { self.enter };
        self.missed = u < p;
        self.missed
    }
}

/// Per-wheel dimension blocks of the edge draws (disjoint from the
/// per-sample dimensions of `closed_loop`).
const DIM_EDGE: u64 = 1 << 40;
/// Edges between two readings above which their fates are drawn in bulk.
const EXACT_EDGES: u64 = 256;

/// The decoder's lost and extra edges: per wheel, each edge the true count
/// passes between two readings is lost with probability `drop` (the count
/// falls one behind the motion) or counted twice with probability `extra`
/// (one ahead), for good. The true position is not affected; the count the
/// controller reads is the true one plus the drift so far.
#[derive(Debug, Clone)]
pub(crate) struct EdgeFaults {
    seed: u64,
    drop: f64,
    extra: f64,
    last_true: [i64; 4],
    drift: [i64; 4],
    /// Edges lost so far, per wheel.
    pub(crate) dropped: [u64; 4],
    /// Edges counted twice so far, per wheel.
    pub(crate) added: [u64; 4],
}

impl EdgeFaults {
    /// No edge passed yet, every wheel at count 0.
    pub(crate) fn new(seed: u64, drop: f64, extra: f64) -> Self {
        EdgeFaults {
            seed,
            drop,
            extra,
            last_true: [0; 4],
            drift: [0; 4],
            dropped: [0; 4],
            added: [0; 4],
        }
    }

    /// The count wheel `i` reports at tick `k` when its true count is
    /// `true_counts`: the edges passed since the last reading get their
    /// fates (drawn for (`k`, `i`)), then the drift is added.
    pub(crate) fn read(&mut self, k: usize, i: usize, true_counts: i64) -> i64 {
        let moved = true_counts - self.last_true[i];
        self.last_true[i] = true_counts;
        if moved == 0 || (self.drop <= 0.0 && self.extra <= 0.0) {
            return true_counts + self.drift[i];
        }
        let sign = moved.signum();
        let n = moved.unsigned_abs();
        let base = DIM_EDGE * (i as u64 + 1);
        let (lost, doubled) = if n <= EXACT_EDGES {
            let (mut lost, mut doubled) = (0u64, 0u64);
            for j in 0..n {
                let u = unit(self.seed, k as u64, base + j);
                if u < self.drop {
                    lost += 1;
                } else if u < self.drop + self.extra {
                    doubled += 1;
                }
            }
            (lost, doubled)
        } else {
            // Many edges: the multinomial counts by their normal limit.
            let draw = |d: u64| unit(self.seed, k as u64, base + EXACT_EDGES + d);
            let lost = binomial_normal(n, self.drop, draw(0), draw(1));
            let rest = n - lost;
            let p_extra = if self.drop < 1.0 {
                self.extra / (1.0 - self.drop)
            } else {
                0.0
            };
            (lost, binomial_normal(rest, p_extra, draw(2), draw(3)))
        };
        self.dropped[i] += lost;
        self.added[i] += doubled;
        self.drift[i] += sign * (doubled as i64 - lost as i64);
        true_counts + self.drift[i]
    }
}

/// A Binomial(`n`, `p`) count from two uniform draws by its normal limit
/// (Box–Muller), rounded and clamped to `[0, n]`: for `n` above
/// [`EXACT_EDGES`], where its error is far below one edge per reading.
fn binomial_normal(n: u64, p: f64, u1: f64, u2: f64) -> u64 {
    if p <= 0.0 {
        return 0;
    }
    if p >= 1.0 {
        return n;
    }
    let z = (-2.0 * (1.0 - u1).ln()).sqrt() * (std::f64::consts::TAU * u2).cos();
    let nf = n as f64;
    let x = nf * p + z * (nf * p * (1.0 - p)).sqrt();
    x.round().clamp(0.0, nf) as u64
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Runs `n` ticks of the chain; the share missed and the mean length of
    /// the runs of missed ticks.
    fn run_chain(rate: f64, burst: f64, n: u64) -> (f64, f64) {
        let mut c = MissChain::new(rate, burst);
        let (mut missed, mut runs, mut prev) = (0u64, 0u64, false);
        for k in 0..n {
            let m = c.next(unit(42, k, 1));
            missed += u64::from(m);
            runs += u64::from(m && !prev);
            prev = m;
        }
        (missed as f64 / n as f64, missed as f64 / runs as f64)
    }

    #[test]
    fn bursts_have_the_mean_length_and_the_rate_asked() {
        for (rate, burst) in [(0.01, 3.0), (0.05, 2.0), (0.2, 10.0), (0.01, 1.5)] {
            let n = 4_000_000;
            let (share, mean_run) = run_chain(rate, burst, n);
            // The share of a two-state chain's time: its standard error is
            // √(p(1−p)·(1+ρ)/(1−ρ)/n), ρ = stay − enter the chain's
            // correlation; 5 of them.
            let c = MissChain::new(rate, burst);
            let rho = c.stay - c.enter;
            let se = (rate * (1.0 - rate) * (1.0 + rho) / (1.0 - rho) / n as f64).sqrt();
            assert!((share - rate).abs() < 5.0 * se, "{rate} {burst}: {share}");
            // Runs are geometric with mean B, standard deviation √(B(B−1)):
            // about n·p/B of them.
            let runs = n as f64 * rate / burst;
            let se_run = (burst * (burst - 1.0) / runs).sqrt();
            assert!(
                (mean_run - burst).abs() < 5.0 * se_run + 0.01 * burst,
                "{rate} {burst}: mean run {mean_run}"
            );
        }
    }

    #[test]
    fn a_burst_of_one_is_the_independent_draws() {
        let mut c = MissChain::new(0.1, 1.0);
        for k in 0..100_000 {
            let u = unit(7, k, 1);
            assert_eq!(c.next(u), u < 0.1);
        }
        // And their mean run is 1/(1 − p).
        let (_, mean_run) = run_chain(0.1, 1.0, 2_000_000);
        assert!((mean_run - 1.0 / 0.9).abs() < 0.005, "{mean_run}");
        let mut never = MissChain::new(0.0, 5.0);
        assert!((0..1000).all(|k| !never.next(unit(1, k, 1))));
    }

    #[test]
    fn the_drift_is_the_extra_edges_less_the_lost_ones() {
        // A count that goes up 3000, down 1200, with steps of every size
        // (also above the bulk threshold).
        let mut f = EdgeFaults::new(9, 0.1, 0.05);
        let mut c = 0i64;
        let mut passed = 0u64;
        for k in 0..4000usize {
            let step = if k < 2000 {
                (k % 5) as i64
            } else {
                -((k % 3) as i64)
            };
            let step = if k == 1000 { 5000 } else { step };
            c += step;
            passed += step.unsigned_abs();
            let read = f.read(k, 2, c);
            let drift = read - c;
            // Up and down legs: each edge's fate moves the count the way
            // the wheel moved at that edge; the total is bounded by the
            // events.
            assert!(drift.unsigned_abs() <= f.dropped[2] + f.added[2]);
        }
        let (d, a) = (f.dropped[2] as f64, f.added[2] as f64);
        let n = passed as f64;
        assert!(
            (d / n - 0.1).abs() < 5.0 * (0.1 * 0.9 / n).sqrt() + 1e-3,
            "{d} of {n}"
        );
        assert!(
            (a / n - 0.05).abs() < 5.0 * (0.05 * 0.95 / n).sqrt() + 1e-3,
            "{a} of {n}"
        );
        // One way only: the drift is exactly added − dropped.
        let mut g = EdgeFaults::new(3, 0.2, 0.1);
        let mut c = 0;
        for k in 0..3000usize {
            c += (k % 4) as i64;
            let read = g.read(k, 0, c);
            assert_eq!(read - c, g.added[0] as i64 - g.dropped[0] as i64);
        }
        // Every edge lost: the count never moves; every edge doubled: twice.
        let mut all_lost = EdgeFaults::new(1, 1.0, 0.0);
        let mut all_double = EdgeFaults::new(1, 0.0, 1.0);
        for (k, c) in [3i64, 10, 400, -20].into_iter().enumerate() {
            assert_eq!(all_lost.read(k, 1, c), 0);
            assert_eq!(all_double.read(k, 1, c), 2 * c);
        }
    }
}
