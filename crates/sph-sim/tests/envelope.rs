//! The operating envelope (docs/envelope.md).
//!
//! Runs that ended outside SP-H's band with the `hold-load` rule, replayed by
//! their `--set` keys (as `sph-sim envelope` prints them): a wheel stops
//! just outside its band with the chassis held by the other three, its
//! voltage ramps until the chassis tears loose and overshoots, and the
//! stick-slip cycle is still running at the end of the hold. The
//! `hold-load-pulse` rule ends them inside the band.
//!
//! The band is judged per wheel (every wheel's measured error within its
//! 2-pulse band at the end, the true error within 3 pulses); the chassis
//! criterion (odometry within 2 pulses) is reported beside it.

use sph_sim::envelope::EnvelopeSpec;
use sph_sim::SchemeName;
use sph_sim::{simulate, Metrics, Scenario};

/// One encoder pulse of travel, mm: (π/2 rad)·R/n.
const PULSE_MM: f64 = std::f64::consts::FRAC_PI_2 * 38.0 / 75.0;

/// The envelope's band criterion ("in band"): every wheel's measured error at the end within
/// ±2 pulses, the true error within 3 pulses of travel.
fn meets_band_criterion(m: &Metrics) -> bool {
    m.wheel_encoder_sse_pulses <= 2.0 && m.sse_mm <= 3.0 * PULSE_MM
}

/// The chassis criterion: the measured (encoder odometry) error at the end
/// within ±2 pulses, the true error within 3.
fn meets_chassis_criterion(m: &Metrics) -> bool {
    m.encoder_sse_mm <= 2.0 * PULSE_MM && m.sse_mm <= 3.0 * PULSE_MM
}

fn replay(keys: &[&str], rule: &str) -> Metrics {
    let mut k: Vec<String> = keys.iter().map(|s| s.to_string()).collect();
    k.push(format!("friction.in_band={rule}"));
    let s = Scenario::paper().with_assignments(&k).unwrap();
    simulate(&s, Some(SchemeName::SpH)).unwrap().metrics
}

/// Uphill line (ascent heading 0°), 1.38 m sideways-left (travel heading 102°).
const UPHILL_SIDEWAYS: &[&str] = &[
    "terrain.ascent_heading_deg=0",
    "terrain.slope_deg=16.760706371334102",
    "robot.payload_kg=2.8227384593641616",
    "spread.torque_constant_scale=[0.9272143614096366,0.9954678631830203,1.0408354524495838,1.0136356608338282]",
    "spread.rotor_inertia_scale=[0.9886883782473275,0.9604686259656454,0.9323644553241788,0.9294587918393296]",
    "spread.viscous_scale=[0.950599275306107,1.0197039839679205,0.9717468254796264,0.9890084467209241]",
    "spread.stiction_scale=[1.0293153723423332,0.9653431285748367,1.0657640381707862,0.9829244593477274]",
    "spread.coulomb_scale=[0.91203928502323,0.9664336925502927,0.9251800081549926,1.0548575360269679]",
    "spread.delay_offset_s=[0.002517329509120647,0.0018494841676430906,0.0035938873160383774,-0.00010030442418743502]",
    "trajectory.distance_m=1.384780465901497",
    "trajectory.heading_deg=101.88797188535233",
];

/// The paper's 1 m run, but downhill (ascent heading 180°) on 6.6°.
const PAPER_DOWNHILL: &[&str] = &[
    "terrain.ascent_heading_deg=180",
    "terrain.slope_deg=6.601752927949473",
    "robot.payload_kg=2.231885091319151",
    "spread.torque_constant_scale=[0.9482286332072436,0.9489973880753096,0.970891919659555,0.9515999566310696]",
    "spread.rotor_inertia_scale=[0.9042508281726268,1.0687444754703892,1.009230249390623,1.00116314292119]",
    "spread.viscous_scale=[1.098354807777794,0.9257081123605275,0.9219625825872696,0.9435053400134304]",
    "spread.stiction_scale=[1.0991968860344206,0.9999692636786143,1.0686903918093067,0.9883635360718066]",
    "spread.coulomb_scale=[1.060509603489662,0.9498670509355888,1.0501018693208517,1.0213852507839056]",
    "spread.delay_offset_s=[-0.00368375618500666,0.0004577041521615175,-0.003308197530402076,-0.0014152927659405136]",
];

#[test]
fn runs_that_hunted_with_hold_load_end_in_band_with_hold_load_pulse() {
    for keys in [UPHILL_SIDEWAYS, PAPER_DOWNHILL] {
        let old = replay(keys, "hold-load");
        assert!(
            !meets_chassis_criterion(&old),
            "{} no longer fails: {old:?}",
            keys[0]
        );
        assert!(
            !meets_band_criterion(&old),
            "{} no longer fails: {old:?}",
            keys[0]
        );
        assert!(old.hold_breakaways >= 4, "{old:?}");
        let new = replay(keys, "hold-load-pulse");
        assert_eq!(new.friction, "hold-load-pulse");
        assert!(meets_chassis_criterion(&new), "{}: {new:?}", keys[0]);
        assert!(meets_band_criterion(&new), "{}: {new:?}", keys[0]);
        // Tracking is the same rule outside the stops: RMSE within 1 %.
        assert!(
            (new.rmse_mm - old.rmse_mm).abs() < 0.01 * old.rmse_mm,
            "{} vs {}",
            new.rmse_mm,
            old.rmse_mm
        );
    }
}

#[test]
fn sph_defaults_to_the_pulse_rule_the_earlier_scheme_to_zero() {
    let s = Scenario::paper();
    assert_eq!(
        simulate(&s, Some(SchemeName::SpH))
            .unwrap()
            .metrics
            .friction,
        "hold-load-pulse"
    );
    assert_eq!(
        simulate(&s, Some(SchemeName::SpPid))
            .unwrap()
            .metrics
            .friction,
        "zero"
    );
}

#[test]
fn envelope_cells_agree_with_their_runs_replayed() {
    // 2 headings × 3 draws: every cell's figures are those of its runs,
    // each rebuilt from its replay keys and simulated on its own.
    let mut spec = EnvelopeSpec::new(Scenario::paper(), 3);
    spec.headings_deg = vec![90.0, 225.0];
    spec.schemes = vec![SchemeName::SpH];
    spec.seed = 7;
    let e = spec.run(2, None).unwrap();
    assert_eq!(e.cells.len(), 2);
    for c in &e.cells {
        let runs: Vec<Metrics> = (0..3)
            .map(|k| {
                let keys = spec.replay_keys(c.ascent_heading_deg, k).unwrap();
                let s = Scenario::paper().with_assignments(&keys).unwrap();
                simulate(&s, Some(SchemeName::SpH)).unwrap().metrics
            })
            .collect();
        let inside = runs.iter().filter(|m| meets_band_criterion(m)).count();
        assert_eq!(c.band_criterion_fraction, inside as f64 / 3.0);
        let inside = runs.iter().filter(|m| meets_chassis_criterion(m)).count();
        assert_eq!(c.chassis_criterion_fraction, inside as f64 / 3.0);
        let worst = runs.iter().map(|m| m.encoder_sse_mm).fold(0.0, f64::max);
        assert_eq!(c.worst_encoder_sse_mm, worst);
        let worst = runs
            .iter()
            .map(|m| m.wheel_encoder_sse_pulses)
            .fold(0.0, f64::max);
        assert_eq!(c.worst_wheel_encoder_sse_pulses, worst);
        for w in &c.worst_runs {
            let m = &runs[w.run];
            assert_eq!(
                (w.meets_band_criterion, w.meets_chassis_criterion),
                (meets_band_criterion(m), meets_chassis_criterion(m))
            );
            assert_eq!(w.wheel_encoder_sse_pulses, m.wheel_encoder_sse_pulses);
        }
        let worst = runs.iter().map(|m| m.sse_mm).fold(0.0, f64::max);
        assert_eq!(c.worst_sse_mm, worst);
        let mut r: Vec<f64> = runs.iter().map(|m| m.rmse_mm).collect();
        r.sort_by(f64::total_cmp);
        assert_eq!(c.median_rmse_mm, r[1]);
        assert_eq!(c.friction, "hold-load-pulse");
        assert_eq!(c.worst_runs.len(), 3);
    }
}

#[test]
fn the_paper_run_is_unchanged_by_the_pulse_rule() {
    // No wheel stops outside its band on the paper's run: no pulse fires.
    let old = replay(&[], "hold-load");
    let new = replay(&[], "hold-load-pulse");
    assert_eq!(
        (new.sse_mm, new.rmse_mm, new.hold_breakaways),
        (old.sse_mm, old.rmse_mm, old.hold_breakaways)
    );
}

/// The wheel metrics of real runs, from their series with the encoder's
/// constants written out: each wheel's error is `θ*/(2π/N) − counts` pulses
/// of the N-count encoder, its final error the median of the last three;
/// the hold starts where the 0.2013 m move ends,
/// `d/v + v/a` = 2.013 + 0.5 s (between two samples, so that no rounding
/// decides the first one).
#[test]
fn wheel_metrics_are_each_wheels_error_in_pulses_of_the_scenario_encoder() {
    for counts in [4u32, 16, 1024] {
        let s = Scenario::paper()
            .with_assignments(&[
                "trajectory.distance_m=0.2013".to_string(),
                "trajectory.hold_s=1".to_string(),
                format!("motor.counts_per_turn={counts}"),
            ])
            .unwrap();
        let r = simulate(&s, Some(SchemeName::SpH)).unwrap();
        let (m, se) = (&r.metrics, &r.series);
        let rad_per_count = std::f64::consts::TAU / f64::from(counts);
        let n = se.len();
        let err = |k: usize| -> f64 {
            se.motors
                .iter()
                .map(|mo| (mo.reference_rad[k] / rad_per_count - mo.counts[k]).abs())
                .fold(0.0, f64::max)
        };
        // Final: each wheel's median error over the last three samples.
        let last = se
            .motors
            .iter()
            .map(|mo| {
                let mut e: Vec<f64> = (n - 3..n)
                    .map(|k| mo.reference_rad[k] / rad_per_count - mo.counts[k])
                    .collect();
                e.sort_by(f64::total_cmp);
                e[1].abs()
            })
            .fold(0.0, f64::max);
        assert!(
            (m.wheel_encoder_sse_pulses - last).abs() < 1e-9,
            "{counts}: {} vs {last}",
            m.wheel_encoder_sse_pulses
        );
        let hold: Vec<usize> = (0..n).filter(|&k| se.time_s[k] > 2.513).collect();
        // The 1 s hold, 25-ms samples from 2.525 s to the end.
        assert!((40..=41).contains(&hold.len()), "{}", hold.len());
        let inside = hold.iter().filter(|&&k| err(k) <= 2.0 + 1e-9).count();
        assert_eq!(
            m.wheel_in_band_fraction,
            inside as f64 / hold.len() as f64,
            "{counts} counts"
        );
        // Not a vacuous 0 = 0 at the paper's encoder and at 16 counts (at
        // 1,024 counts the 2-count band is 0.012 rad, which 1 s of hold
        // does not reach).
        if counts <= 16 {
            assert!(m.wheel_in_band_fraction > 0.0, "{counts}: {m:?}");
        }
    }
}
