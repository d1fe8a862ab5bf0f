//! Property tests over random plants, gains, delays, sample times and λ:
//! SP-H's steady-state error under a constant input disturbance is zero
//! (the final-value theorem, eq. 30–36, in its sampled form), and the
//! f32 controller tracks the f64 one over the paper's trajectory.
//!
//! The plant here is the exact discretisation of `A/(s(s+B))·e^(−Ls)` at the
//! sample instants (verified against the matrix exponential to 1e-12 in
//! `zoh.rs`), driven by `u + d` through its own delay buffer.

mod common;
use common::SampledPlant;
use proptest::prelude::*;
use sph_core::Trapezoid;
use sph_core::{Encoder, Plant, Poles, Scheme, SmithConfig, SpH};

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, .. ProptestConfig::default() })]

    #[test]
    fn sph_zero_offset_for_random_designs(
        a in 100.0f64..5000.0,
        b in 2.0f64..50.0,
        ts in 0.01f64..0.05,
        delay_samples in 0.0f64..3.9,
        w1 in 3.0f64..30.0,
        w2 in 3.0f64..30.0,
        lam_samples in 1.0f64..6.0,
        d in -3.0f64..3.0,
    ) {
        // Poles well inside the sampling band (ω·Ts ≤ 0.3) keep the sampled loop stable.
        let w1 = w1.min(0.3 / ts);
        let w2 = w2.min(0.3 / ts);
        let plant = Plant::new(a, b, delay_samples * ts).unwrap();
        let mut cfg = SmithConfig::exact(plant, ts).unwrap()
            .with_poles(Poles::Real(-w1, -w2), 0.0).unwrap();
        cfg.lambda_s = lam_samples * ts;
        cfg.output_limit_v = 1e9;
        let mut c = SpH::<f64, 4>::new(&cfg).unwrap();
        let mut p = SampledPlant::new(plant, ts);
        let r = 1.0;
        let slowest = w1.min(w2).min(b).min(1.0 / cfg.lambda_s);
        // The discrete poles sit near the continuous design; 120 time constants
        // of the slowest mode leave far less than the tolerance.
        let n = ((2.0 + 120.0 / slowest) / ts) as usize;
        let k_dist = (2.0 / ts) as usize;
        for k in 0..n {
            let u = c.step(r, p.theta);
            prop_assert!(u.is_finite());
            p.advance(u + if k >= k_dist { d } else { 0.0 });
        }
        let e = r - p.theta;
        prop_assert!(e.abs() <= 1e-7, "error {e:e} rad (a={a}, b={b}, ts={ts}, L={}·Ts)", delay_samples);
        // The disturbance estimate converges to d.
        prop_assert!((c.signals().disturbance_estimate_v - d).abs() <= 1e-7 * (1.0 + d.abs()));
    }
}

/// Closed loop over the paper's 1 m trajectory with the paper's slope load
/// (−1.31 V) and a truncating 4-pulse encoder; returns θ per sample.
fn trajectory_run<T: sph_core::Real>() -> Vec<f64> {
    let plant = Plant::paper();
    let ts = 0.025;
    let cfg = SmithConfig::paper_exact();
    let mut c = SpH::<T, 4>::new(&cfg).unwrap();
    let mut p = SampledPlant::new(plant, ts);
    let enc = Encoder::paper();
    let traj = Trapezoid::new(1.0, 0.1, 0.2, 3.0).unwrap();
    let rad_per_m = 75.0 / 0.038;
    let n = (traj.total_s() / ts) as usize;
    let mut out = Vec::with_capacity(n);
    for k in 0..n {
        let r = traj.position(k as f64 * ts) * rad_per_m;
        let y = enc.counts_to_rad::<f64>(enc.rad_to_counts(p.theta));
        let u = c.step(T::of(r), T::of(y)).to_f64();
        p.advance(u - 1.31);
        out.push(p.theta);
    }
    out
}

#[test]
fn f32_controller_tracks_f64_within_one_pulse() {
    let a = trajectory_run::<f64>();
    let b = trajectory_run::<f32>();
    let pulse = core::f64::consts::FRAC_PI_2;
    let worst = a
        .iter()
        .zip(&b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    assert!(worst <= pulse, "worst f32/f64 gap {worst} rad > one pulse");
    // And both reach the target (1 m = 1973.7 rad) within two pulses.
    let target = 75.0 / 0.038;
    assert!((a[a.len() - 1] - target).abs() <= 2.0 * pulse);
    assert!((b[b.len() - 1] - target).abs() <= 2.0 * pulse);
}
