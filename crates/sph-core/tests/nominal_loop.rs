//! The nominal linear loop of the paper's Fig. 5 (plant = model, Ts = 25 ms,
//! the exact fractional delay 53.9 ms, plant integrated exactly in continuous
//! time), reference π rad, input step disturbance of 2 V at t = 2 s, against
//! the final-value results of docs/h-discretisation.md.

mod common;
use common::{run_loop, ExactPlant};
use sph_core::{Plant, Scheme, SmithConfig, Sp, SpH, SpPid, SpPidConfig};

const TS: f64 = 0.025;
const D: f64 = 2.0;
const R: f64 = core::f64::consts::PI;
const N: usize = 800; // 20 s

fn run<S: Scheme<f64>>(mut s: S, n: usize) -> (Vec<f64>, Vec<f64>) {
    let p = Plant::paper();
    let mut plant = ExactPlant::new(p.a, p.b, p.delay_s);
    run_loop(&mut plant, TS, n, D, 2.0, |_, y| s.step(R, y))
}

fn unlimited() -> SmithConfig {
    let mut c = SmithConfig::paper_exact();
    c.output_limit_v = 1e6;
    c
}

#[test]
fn sph_rejects_the_step_to_rounding() {
    let (y, _) = run(SpH::<f64, 4>::new(&unlimited()).unwrap(), N);
    let e = R - y[N - 1];
    assert!(e.abs() <= 1e-9, "SP-H final error {e:e} rad");
}

#[test]
fn sp_leaves_the_analytic_offset() {
    let p = Plant::paper();
    let c = unlimited();
    let (y, _) = run(Sp::<f64, 4>::new(&c).unwrap(), N);
    let expected = D * (1.0 / c.gains.kp + p.a * p.delay_s / p.b);
    let off = y[N - 1] - R;
    assert!(
        (off - expected).abs() / expected < 1e-3,
        "SP offset {off} vs {expected}"
    );
    assert!((expected - 41.5).abs() < 0.1);
}

#[test]
fn earlier_pid_scheme_leaves_d_a_l_over_b() {
    let p = Plant::paper();
    let mut cfg = SpPidConfig::paper_exact().unwrap();
    cfg.command_limit_v = 1e6;
    let (y, _) = run(SpPid::<f64, 4>::new(&cfg).unwrap(), N);
    let expected = D * p.a * p.delay_s / p.b;
    let off = y[N - 1] - R;
    assert!(
        (off - expected).abs() / expected < 1e-3,
        "PID offset {off} vs {expected}"
    );
    assert!((expected - 8.81).abs() < 0.01);
}

#[test]
fn sp_and_sph_agree_before_the_disturbance() {
    let (ysp, usp) = run(Sp::<f64, 4>::new(&unlimited()).unwrap(), 80);
    let (ysh, ush) = run(SpH::<f64, 4>::new(&unlimited()).unwrap(), 80);
    for k in 0..80 {
        assert!((ysp[k] - ysh[k]).abs() < 1e-9, "k={k}");
        assert!((usp[k] - ush[k]).abs() < 1e-9, "k={k}");
    }
    // And the set-point response reaches π with no overshoot beyond rounding
    // (critically damped double pole at −B0/2).
    let peak = ysh.iter().cloned().fold(f64::MIN, f64::max);
    assert!(peak <= R * (1.0 + 1e-3), "peak {peak}");
}

#[test]
fn sph_disturbance_estimate_recovers_d() {
    let mut c = SpH::<f64, 4>::new(&unlimited()).unwrap();
    let p = Plant::paper();
    let mut plant = ExactPlant::new(p.a, p.b, p.delay_s);
    let mut last = 0.0;
    run_loop(&mut plant, TS, N, D, 2.0, |_, y| {
        let u = c.step(R, y);
        last = c.signals().disturbance_estimate_v;
        u
    });
    assert!((last - D).abs() < 1e-9, "d̂ = {last}");
    assert!((c.signals().command_v + D).abs() < 1e-9);
}

#[test]
fn paper_preset_reproduces_eq_37_and_still_rejects() {
    // 2-sample model delay on the true 53.9-ms plant: still zero offset,
    // because the condition depends only on the model (docs/h-discretisation.md).
    let mut cfg = SmithConfig::paper();
    cfg.output_limit_v = 1e6;
    let c = SpH::<f64, 4>::new(&cfg).unwrap();
    let hd = c.h_design();
    assert!((hd.k - 0.01529).abs() < 1e-5, "k = {}", hd.k);
    assert_eq!(hd.lambda_s, 0.05);
    let (y, _) = run(c, N);
    assert!((R - y[N - 1]).abs() < 1e-9);
}
