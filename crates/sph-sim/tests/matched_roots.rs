//! Every root of the matched tuning: SP-F's margin at J = 4·J0 crosses
//! SP-H's twice over 1 ms–1 s (≈ 8.4 ms falling, ≈ 77.6 ms rising), found
//! here on a grid of the test's own (its own T_f points and its own
//! frequency grid) and compared with `match_roots`; `--tuning matched`
//! uses the root with the lower noise gain.

use sph_core::SmithConfig;
use sph_design::robustness::{
    chosen_root, inertia_mismatch, margin_curve, margin_with, match_roots, tuned_designs, Branch,
    FrequencyGrid, Tuning,
};

fn design() -> SmithConfig {
    let mut c = SmithConfig::paper_exact();
    c.output_limit_v = sph_core::PAPER_SATURATION_V;
    c
}

#[test]
fn both_sp_f_roots_at_f4_are_found() {
    let cfg = design();
    let plant = inertia_mismatch(&cfg.model, 4.0).unwrap();
    // The test's own frequency grid: denser, over a wider band.
    let own = FrequencyGrid {
        min_rad_s: 3e-3,
        max_rad_s: 3e3,
        points: 9001,
    };
    let target = margin_curve("sp-h", &cfg, &plant, &own).unwrap().min_margin;
    // Its own T_f grid: 500 points, uniform in T_f (not in log T_f).
    let tf: Vec<f64> = (0..500)
        .map(|i| 1e-3 + i as f64 * (1.0 - 1e-3) / 499.0)
        .collect();
    let m: Vec<f64> = tf
        .iter()
        .map(|&v| {
            margin_with("sp-f", &cfg, Some(v), &plant, &own)
                .unwrap()
                .min_margin
                - target
        })
        .collect();
    let crossings: Vec<(f64, f64, Branch)> = (1..tf.len())
        .filter(|&i| m[i - 1].signum() != m[i].signum())
        .map(|i| {
            let b = if m[i] > m[i - 1] {
                Branch::Rising
            } else {
                Branch::Falling
            };
            (tf[i - 1], tf[i], b)
        })
        .collect();
    assert_eq!(crossings.len(), 2, "{crossings:?}");
    // Between the roots the margin dips below SP-H's (≈ 0.984 near 38 ms).
    let dip = m.iter().cloned().fold(f64::INFINITY, f64::min) + target;
    assert!(dip < target && dip > 0.97, "{dip}");

    let roots = match_roots("sp-f", &cfg, target, &plant, &FrequencyGrid::default()).unwrap();
    assert_eq!(roots.len(), 2, "{roots:?}");
    for (r, (a, b, branch)) in roots.iter().zip(&crossings) {
        // Each root lies in the cell of the test's grid where the sign
        // changes (within the frequency grids' difference).
        assert!(
            r.free_value > a - 2e-3 && r.free_value < b + 2e-3,
            "{r:?} not in [{a}, {b}]"
        );
        assert_eq!(r.branch, *branch);
    }
    assert!((roots[0].free_value - 8.4e-3).abs() < 0.1e-3, "{roots:?}");
    assert!((roots[1].free_value - 77.6e-3).abs() < 0.3e-3, "{roots:?}");
}

#[test]
fn matched_uses_the_root_with_the_lower_noise_gain() {
    let d = tuned_designs(&["sp-h", "sp-f"], &design(), Tuning::Matched, 4.0).unwrap();
    let spf = &d[1];
    assert_eq!(spf.roots.len(), 2);
    let i = chosen_root(&spf.roots).unwrap();
    let other = 1 - i;
    assert!(spf.roots[i].noise_gain_v_per_rad < spf.roots[other].noise_gain_v_per_rad);
    assert_eq!(spf.free_value, Some(spf.roots[i].free_value));
    assert_eq!(spf.noise_gain_v_per_rad, spf.roots[i].noise_gain_v_per_rad);
    // Both roots are at SP-H's margin; the fast filter rejects the step
    // better and moves the command more for the same encoder.
    for r in &spf.roots {
        assert!((r.min_margin / d[0].min_margin - 1.0).abs() < 0.005);
        assert!(r.spectral_radius < 1.0);
    }
    let (fast, slow) = (&spf.roots[0], &spf.roots[1]);
    assert!(fast.peak_rad < slow.peak_rad && fast.noise_rms_v > slow.noise_rms_v);
    // The lambda tuning lists the same roots and keeps 50 ms.
    let l = tuned_designs(&["sp-f"], &design(), Tuning::Lambda, 4.0).unwrap();
    assert_eq!(l[0].free_value, Some(0.05));
    assert_eq!(l[0].roots, spf.roots);
}

#[test]
fn an_unreachable_margin_is_refused() {
    let cfg = design();
    let plant = inertia_mismatch(&cfg.model, 4.0).unwrap();
    let g = FrequencyGrid::default();
    assert!(match_roots("sp-f", &cfg, 1e6, &plant, &g).is_err());
    assert!(match_roots("sp-h", &cfg, 1.0, &plant, &g).is_err());
    assert!(match_roots("sp-f", &cfg, f64::NAN, &plant, &g).is_err());
}
