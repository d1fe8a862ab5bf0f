//! The paper's Section 6 comparison (Fig. 5, 6, 7) against independent
//! truths: final values of the continuous loops by sympy series expansion
//! and Φ/|Δ| by python-control (`tests/reference/reference_values.py`, its
//! output in `reference_values.txt`), and closed-form discrete poles.

use sph_core::{Plant, SmithConfig};
use sph_design::linear::{fig5, fig6, simulate_scheme, LinearConfig, LinearMetrics, PAPER_SCHEMES};
use sph_design::robustness::{
    delta, discrete_stability, era_poles, fig7, inertia_mismatch, margin_curve, phi,
    smallest_lambda, FrequencyGrid, ROBUST_SCHEMES,
};

/// sympy: coefficients of Y/D(s) = c0 + c1·s + … (rad/V, rad per V/s).
const C0_SP: f64 = 20.76526185;
const C0_PID: f64 = 4.403011918;
/// DSMC-IS's linear-regime offset at its default `Kc = Ki·L0/2` (sympy;
/// the closed form `(A0/B0)·(L0 − Kc/Ki)` is half of SP-PID's; its loop
/// check is sph-core's `comparison_loop`).
const C0_DSMC: f64 = 2.201505959;
const C1_SPH: f64 = 2.858191044;
const C1_SPF: f64 = 4.100675469;
const C1_IMPACT: f64 = 1.391776955;

fn row<'a>(t: &'a [LinearMetrics], name: &str) -> &'a LinearMetrics {
    t.iter().find(|r| r.scheme == name).unwrap()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn fig5_step_offsets_match_the_final_values() {
    let t = fig5().unwrap().runs;
    assert_eq!(t.len(), 6);
    // Error e = r − θ: a positive d pushes θ forward, e < 0.
    assert!(
        row(&t, "sp-h").sse_rad.abs() < 1e-9,
        "{:e}",
        row(&t, "sp-h").sse_rad
    );
    assert!(row(&t, "sp-f").sse_rad.abs() < 1e-8);
    assert!(row(&t, "sp-impact").sse_rad.abs() < 1e-8);
    assert!(rel(-row(&t, "sp").sse_rad, 2.0 * C0_SP) < 1e-5);
    assert!(rel(-row(&t, "sp-pid").sse_rad, 2.0 * C0_PID) < 1e-4);
    // DSMC-IS: small against SP but not zero. Its reaching pole p = 0.05 1/s
    // is slow: at 20 s the offset is still on its way to 2·C0_DSMC, from
    // below (the error moves towards it at a rate that decays).
    let r = row(&t, "dsmc-is");
    let ds = -r.sse_rad;
    assert!(ds > 1.0 && ds < 2.0 * C0_DSMC, "{ds}");
    let dc = sph_core::DsmcIsConfig::from_smith(&SmithConfig::paper_exact()).unwrap();
    assert!(rel(dc.step_offset_per_v(), C0_DSMC) < 1e-8);
    assert!(
        r.drift_rad_s < 0.0 && r.drift_rad_s > -0.2,
        "{}",
        r.drift_rad_s
    );
    // Zero-offset schemes settle within a pulse; the others never do.
    for n in ["sp-h", "sp-f", "sp-impact"] {
        let s = row(&t, n).settling_s.unwrap();
        assert!(s > 0.1 && s < 2.0, "{n}: {s}");
    }
    for n in ["sp", "sp-pid", "dsmc-is"] {
        assert!(row(&t, n).settling_s.is_none());
    }
    // Peaks at least the offsets; IAE consistent with the offsets over 18 s.
    for r in &t {
        assert!(r.peak_error_rad >= r.sse_rad.abs() - 1e-9);
        assert!(r.iae_rad_s > 0.0);
    }
    assert!(row(&t, "sp").iae_rad_s > 18.0 * 0.9 * 2.0 * C0_SP);
}

#[test]
fn fig6_every_scheme_keeps_an_error_under_the_ramp() {
    let t = fig6().unwrap().runs;
    for r in &t {
        assert!(r.sse_rad.abs() > 0.5, "{}: {}", r.scheme, r.sse_rad);
    }
    // Bounded: constant offsets (drift ≈ 0).
    for n in ["sp-h", "sp-f", "sp-impact"] {
        assert!(row(&t, n).drift_rad_s.abs() < 1e-6, "{n}");
    }
    // Unbounded: the error grows at c0·ρ, exact at any Ts (a DC quantity).
    assert!(rel(-row(&t, "sp").drift_rad_s, C0_SP) < 1e-6);
    assert!(rel(-row(&t, "sp-pid").drift_rad_s, C0_PID) < 1e-6);
    // DSMC-IS: on its way to C0_DSMC per V/s (slow reaching pole p = 0.05).
    let dr = -row(&t, "dsmc-is").drift_rad_s;
    assert!(dr > 0.5 * C0_DSMC && dr < C0_DSMC, "{dr}");
}

/// Ramp offsets at Ts = 25 ms differ from the continuous c1 by O(Ts)
/// (7 % for SP-H); extrapolated to Ts → 0 from 2 ms and 1 ms they must be
/// the continuous values.
#[test]
fn ramp_offsets_tend_to_the_continuous_values() {
    let off = |name: &str, ts: f64| {
        let mut c = LinearConfig::fig6();
        c.controller.ts_s = ts;
        c.duration_s = 6.0;
        c.substeps = 1;
        let s = sph_core::AnyScheme::<f64, 64>::by_name(name, &c.controller).unwrap();
        -simulate_scheme(s, &c).unwrap().metrics.sse_rad
    };
    for (name, c1) in [("sp-h", C1_SPH), ("sp-f", C1_SPF), ("sp-impact", C1_IMPACT)] {
        let (a, b) = (off(name, 0.002), off(name, 0.001));
        let limit = 2.0 * b - a;
        assert!(rel(limit, c1) < 2e-3, "{name}: {a} {b} → {limit} vs {c1}");
    }
}

#[test]
fn json_has_the_documented_shape() {
    let v: serde_json::Value = serde_json::to_value(fig5().unwrap()).unwrap();
    let runs = v["runs"].as_array().unwrap();
    assert_eq!(runs.len(), PAPER_SCHEMES.len());
    for key in [
        "scheme",
        "sse_rad",
        "peak_error_rad",
        "iae_rad_s",
        "settling_s",
    ] {
        assert!(runs[0].get(key).is_some(), "{key}");
    }
    let v: serde_json::Value = serde_json::to_value(fig7().unwrap()).unwrap();
    for key in ["scheme", "min_margin", "omega_at_min_rad_s"] {
        assert!(v["curves"][0].get(key).is_some(), "{key}");
    }
}

/// python-control values (reference_values.txt), J = 4·J0.
#[test]
fn phi_and_delta_match_python_control() {
    let cfg = SmithConfig::paper_exact();
    let plant = inertia_mismatch(&cfg.model, 4.0).unwrap();
    #[rustfmt::skip]
    let table: [(f64, [f64; 6], f64); 4] = [
        (0.5, [1.00250751691, 0.991418348415, 0.990221485501, 0.987763331088, 0.995776073966, 0.992711695809], 0.0747387866383),
        (5.0, [1.25075169088, 0.708264538289, 0.75789770298, 0.653410638743, 0.766909828343, 0.70696586326], 0.530727982498),
        (30.0, [10.0270608717, 1.96898517578, 4.81908870866, 3.05331746967, 0.945277723114, 1.96272371362], 0.739825413909),
        (200.0, [402.20270541, 66.4289165463, 200.852901649, 573.381913473, 24.8830896078, 66.2053709157], 0.749766436747),
    ];
    let names = ["sp", "sp-h", "sp-pid", "sp-f", "sp-impact", "dsmc-is"];
    for (w, phis, d) in table {
        for (name, want) in names.iter().zip(phis) {
            let got = phi(name, &cfg, w).unwrap();
            assert!(rel(got, want) < 1e-9, "{name} at {w}: {got} vs {want}");
        }
        let got = delta(&cfg.model, &plant, w).norm();
        assert!(rel(got, d) < 1e-9, "Δ at {w}: {got} vs {d}");
    }
}

/// DSMC-IS's Φ in its linear regime, written out from the tuning rule:
/// `C_x = Kp + p·B0/A0 + p·Kp/s + (p/A0)·s`, `H_PD = Kc + k·s/(λs + 1)`,
/// `Kc = p·Kp·L0/2`, `Φ = |1 + C_x Ĝ0| / |(C_x + H_PD)·Ĝ0|`.
#[test]
fn dsmc_is_phi_closed_form() {
    use num_complex::Complex64;
    let cfg = SmithConfig::paper_exact();
    let (a, b, l0) = (cfg.model.a, cfg.model.b, cfg.model.delay_s);
    let kp = cfg.gains.kp;
    let p = 0.05;
    let k = kp * l0 + b / a;
    for w in [0.5, 5.0, 9.3325, 30.0, 200.0] {
        let s = Complex64::new(0.0, w);
        let g0 = a / (s * (s + b));
        let cx = kp + p * b / a + p * kp / s + p / a * s;
        let h = p * kp * l0 / 2.0 + k * s / (0.05 * s + 1.0);
        let want = (1.0 + cx * g0).norm() / ((cx + h) * g0).norm();
        let got = phi("dsmc-is", &cfg, w).unwrap();
        assert!(rel(got, want) < 1e-12, "{w}: {got} vs {want}");
    }
}

/// Hand values: Φ_SP at ω → 0 is 1 + O(ω²) and |Δ| for a pure delay error
/// is `|e^(−jωΔL) − 1| = 2|sin(ωΔL/2)|`.
#[test]
fn phi_and_delta_hand_values() {
    let cfg = SmithConfig::paper_exact();
    let kp = cfg.gains.kp;
    let (a, b) = (cfg.model.a, cfg.model.b);
    let w = 3.0;
    // Φ_SP = |1 + 1/(Kp Ĝ0)| = |1 + jw(jw + B)/(Kp A)|.
    let re = 1.0 - w * w / (kp * a);
    let im = w * b / (kp * a);
    assert!(rel(phi("sp", &cfg, w).unwrap(), (re * re + im * im).sqrt()) < 1e-12);
    let p = Plant::new(a, b, 0.0539 + 0.01).unwrap();
    for w in [1.0, 10.0, 100.0] {
        let want = 2.0 * (w * 0.01f64 / 2.0).sin().abs();
        assert!(rel(delta(&cfg.model, &p, w).norm(), want) < 1e-12);
    }
}

#[test]
fn fig7_reproduces_the_paper_ranking() {
    let t = fig7().unwrap().curves;
    let m = |n: &str| t.iter().find(|c| c.scheme == n).unwrap().min_margin;
    // Paper: SP-H the least robust of the three, all three satisfy eq. 23
    // for J = 4·J0.
    assert!(m("sp") > m("sp-pid") && m("sp-pid") > m("sp-h") && m("sp-h") > 1.0);
    // Regression values (continuous test, 0.01–1000 rad/s).
    assert!((m("sp") - 2.347).abs() < 2e-3);
    assert!((m("sp-pid") - 1.299).abs() < 2e-3);
    assert!((m("sp-h") - 1.039).abs() < 2e-3);
    // The schemes with the strongest disturbance rejection fail the
    // sufficient test here.
    assert!(m("sp-impact") < 1.0 && m("sp-f") < 1.0);
    assert_eq!(t.len(), ROBUST_SCHEMES.len());
}

/// ERA on the nominal SP: the dominant pair must be the roots of
/// `(z−1)(z−φ22) + Kp·(gθ(z − φ22) + φ12·gω)`, the discrete P loop on the
/// exact ZOH model (coefficients from closed forms written out here).
#[test]
fn sampled_poles_match_the_discrete_characteristic_polynomial() {
    let cfg = SmithConfig::paper_exact();
    let d = discrete_stability("sp", &cfg, &Plant::paper()).unwrap();
    let (a, b, ts, kp) = (cfg.model.a, cfg.model.b, cfg.ts_s, cfg.gains.kp);
    let e = (-b * ts).exp();
    let phi12 = (1.0 - e) / b;
    let g_om = a * phi12;
    let g_th = a * (ts - phi12) / b;
    let c1 = kp * g_th - 1.0 - e;
    let c0 = e + kp * (phi12 * g_om - g_th * e);
    let disc = c1 * c1 - 4.0 * c0;
    let (re, im) = (-c1 / 2.0, (-disc).max(0.0).sqrt() / 2.0);
    let found = d
        .poles
        .iter()
        .any(|&(pr, pi)| (pr - re).abs() < 1e-6 && (pi.abs() - im).abs() < 1e-6);
    assert!(found, "{re}±{im}j not in {:?}", d.poles);
    assert!(d.stable && d.tail_peak_rad < 1e-9);
    // A known sequence: h[k] = 0.9^k + 0.5^k has exactly those two poles.
    let h: Vec<f64> = (0..60).map(|k| 0.9f64.powi(k) + 0.5f64.powi(k)).collect();
    let (p, n) = era_poles(&h).unwrap();
    assert_eq!(n, 2);
    assert!((p[0].re - 0.9).abs() < 1e-9 && (p[1].re - 0.5).abs() < 1e-9);
}

#[test]
fn sampled_loops_under_four_times_the_inertia() {
    let cfg = SmithConfig::paper_exact();
    let plant = inertia_mismatch(&cfg.model, 4.0).unwrap();
    for name in ["sp", "sp-pid", "sp-h", "sp-f", "dsmc-is"] {
        let d = discrete_stability(name, &cfg, &plant).unwrap();
        assert!(d.stable, "{name}: {}", d.spectral_radius);
    }
    // SP-IMPACT fails the continuous test (margin 0.85) and its sampled
    // loop is indeed unstable: the response grows.
    let d = discrete_stability("sp-impact", &cfg, &plant).unwrap();
    assert!(!d.stable && d.tail_peak_rad > 1.0, "{d:?}");
}

#[test]
fn a_larger_lambda_buys_margin_at_a_price() {
    let cfg = SmithConfig::paper_exact();
    let plant = inertia_mismatch(&cfg.model, 4.0).unwrap();
    let grid = FrequencyGrid {
        points: 801,
        ..FrequencyGrid::default()
    };
    let c = smallest_lambda(1.5, &cfg, &plant, &grid).unwrap();
    assert!(c.min_margin >= 1.5 && c.lambda_s > cfg.lambda_s);
    // Just below it the margin is not met.
    let mut lower = cfg;
    lower.lambda_s = c.lambda_s * 0.99;
    assert!(
        margin_curve("sp-h", &lower, &plant, &grid)
            .unwrap()
            .min_margin
            < 1.5
    );
    assert!(c.discrete.stable);
    assert!(c.peak_error_rad > c.baseline_peak_error_rad);
    assert!(c.iae_rad_s > c.baseline_iae_rad_s);
    // SP-H can never be more robust than the SP it reduces to (H → 0).
    assert!(smallest_lambda(3.0, &cfg, &plant, &grid).is_err());
}

#[test]
fn fig5_curves_round_trip_through_mcap() {
    let runs = sph_design::linear::fig5_runs().unwrap();
    let dir = std::env::temp_dir().join(format!("sph-sim-mcap-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("fig5.mcap");
    sph_sim::log::write_linear_log(&path, &runs).unwrap();
    let bytes = std::fs::read(&path).unwrap();
    let mut counts = std::collections::BTreeMap::<String, usize>::new();
    let mut last_output = std::collections::BTreeMap::<String, f64>::new();
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        *counts.entry(m.channel.topic.clone()).or_default() += 1;
        let v: serde_json::Value = serde_json::from_slice(&m.data).unwrap();
        last_output.insert(m.channel.topic.clone(), v["output_rad"].as_f64().unwrap());
    }
    assert_eq!(counts.len(), PAPER_SCHEMES.len());
    for r in &runs {
        let topic = format!("/{}/linear", r.metrics.scheme);
        assert_eq!(counts[&topic], r.t_s.len());
        assert_eq!(last_output[&topic], *r.output_rad.last().unwrap());
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
