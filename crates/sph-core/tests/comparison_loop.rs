//! The comparison schemes of the paper's Section 6 (SP-IMPACT, SP-F,
//! DSMC-IS) in the nominal linear loop of Fig. 5 (exact continuous plant,
//! exact 53.9-ms delay, Ts = 25 ms, d = 2 V at t = 2 s), against their
//! final-value results (docs/comparison-schemes.md) and SP-H's set-point response.

mod common;
use common::{run_loop, ExactPlant};
use sph_core::{
    AnyScheme, DsmcIs, DsmcIsConfig, Plant, Scheme, SmithConfig, SpF, SpFConfig, SpImpact,
    SpImpactConfig, SCHEME_NAMES,
};

const TS: f64 = 0.025;
const D: f64 = 2.0;
const R: f64 = core::f64::consts::PI;

fn run<S: Scheme<f64>>(mut s: S, n: usize, d: f64) -> (Vec<f64>, Vec<f64>) {
    let p = Plant::paper();
    let mut plant = ExactPlant::new(p.a, p.b, p.delay_s);
    run_loop(&mut plant, TS, n, d, 2.0, |_, y| s.step(R, y))
}

fn unlimited() -> SmithConfig {
    let mut c = SmithConfig::paper_exact();
    c.output_limit_v = 1e6;
    c
}

#[test]
fn sp_f_and_impact_reject_the_step_to_rounding() {
    let n = 1200;
    let (y, _) = run(
        SpF::<f64, 4>::new(&SpFConfig::from_smith(&unlimited()).unwrap()).unwrap(),
        n,
        D,
    );
    assert!(
        (R - y[n - 1]).abs() < 1e-8,
        "SP-F final error {:e}",
        R - y[n - 1]
    );
    let (y, _) = run(
        SpImpact::<f64, 4>::new(&SpImpactConfig::from_smith(&unlimited()).unwrap()).unwrap(),
        n,
        D,
    );
    assert!(
        (R - y[n - 1]).abs() < 1e-8,
        "IMPACT final error {:e}",
        R - y[n - 1]
    );
}

/// DSMC-IS's linear-regime offset against the final-value theorem,
/// `y∞ − r = (A0/B0)·(L0 − Kc/Ki)·d` with `Ki = (K_D/δ)·λ0`, written out
/// here from the configuration's fields: at the default `Kc = Ki·L0/2`, at
/// `Kc → 0` (the SP+PI offset `(A0/B0)·L0·d`, 8.81 rad) and at `Kc = Ki·L0`
/// (zero).
#[test]
fn dsmc_is_offset_is_the_final_value() {
    let n = 16_000; // 400 s: the reaching pole p = 0.05 1/s has decayed to 1e-8
    let base = DsmcIsConfig::from_smith(&unlimited()).unwrap();
    let m = base.model;
    let ki = base.switching_gain_v / base.boundary_rad_s * base.lambda0_per_s2;
    for (kc, want_rad) in [
        (base.compensator.kp, m.a / m.b * m.delay_s * D / 2.0),
        (
            1e-9 * ki * m.delay_s,
            m.a / m.b * m.delay_s * D * (1.0 - 1e-9),
        ),
        (ki * m.delay_s, 0.0),
    ] {
        let mut cfg = base;
        cfg.compensator.kp = kc;
        let want = m.a / m.b * (m.delay_s - kc / ki) * D;
        assert!((want - want_rad).abs() < 1e-9);
        let (y, _) = run(DsmcIs::<f64, 4>::new(&cfg).unwrap(), n, D);
        let off = y[n - 1] - R;
        assert!(
            (off - want).abs() <= 1e-6 * want.abs().max(1.0),
            "Kc = {kc}: {off} vs {want}"
        );
        assert!((cfg.step_offset_per_v() * D - want).abs() < 1e-9);
    }
    assert!((base.step_offset_per_v() * D - 4.4030).abs() < 1e-3);
}

/// Every scheme's set-point response (no disturbance, 4 s: the step and
/// its settling) against SP-H's on the same exact model.
#[test]
fn set_point_responses_equal_sph() {
    let n = 160;
    let c = unlimited();
    let (yh, _) = run(AnyScheme::<f64, 4>::by_name("sp-h", &c).unwrap(), n, 0.0);
    for name in SCHEME_NAMES {
        let (y, _) = run(AnyScheme::<f64, 4>::by_name(name, &c).unwrap(), n, 0.0);
        let worst = y
            .iter()
            .zip(&yh)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        // The linear schemes share SP-H's C(s) on the same exact model:
        // identical to rounding. The PID scheme's prefilter is discretised by
        // Tustin and its integrator by forward Euler (≈ 2 % of π); DSMC-IS's
        // boundary layer adds the reaching pole p (≈ 1 % overshoot).
        let tol = match *name {
            "sp-pid" => 0.1,
            "dsmc-is" => 0.05,
            _ => 1e-9,
        };
        assert!(worst <= tol, "{name}: max |y − y_SP-H| = {worst:e}");
    }
}

/// sp-pid re-initialised (as the guard does after a
/// non-finite state) while holding at a reference far from zero: the
/// output continues from the error the robot has, with no bump (its law
/// uses no absolute angle). The plant is at rest at the target, so after
/// the reset the command must stay near the 2-V load it holds, and the
/// position must stay within a pulse.
#[test]
fn sp_pid_is_bumpless_after_a_reset_far_from_zero() {
    let p = Plant::paper();
    let mut s =
        sph_core::SpPid::<f64, 4>::new(&sph_core::SpPidConfig::exact(p, TS).unwrap()).unwrap();
    let mut plant = ExactPlant::new(p.a, p.b, p.delay_s);
    let target = 5000.0;
    // Reference ramps to 5000 rad in 10 s, holds; load 0 V; reset at 16 s.
    let n = 1000;
    let k_reset = 640;
    let (y, u) = run_loop(&mut plant, TS, n, 0.0, 0.0, |k, y| {
        if k == k_reset {
            s.reset();
        }
        let t = k as f64 * TS;
        let r = target * (t / 10.0).min(1.0);
        s.step(r, y)
    });
    let before = u[k_reset - 1];
    let worst_u = u[k_reset..]
        .iter()
        .map(|v| (v - before).abs())
        .fold(0.0, f64::max);
    let worst_y = y[k_reset..]
        .iter()
        .map(|v| (v - target).abs())
        .fold(0.0, f64::max);
    assert!(
        (y[k_reset - 1] - target).abs() < 1e-3,
        "not at rest: {}",
        y[k_reset - 1]
    );
    assert!(worst_u < 0.05, "bump of {worst_u} V after the reset");
    assert!(
        worst_y < core::f64::consts::FRAC_PI_2,
        "moved {worst_y} rad"
    );
}
