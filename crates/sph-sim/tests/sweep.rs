//! The Monte Carlo engine (`sph_sim::sweep`): the same numbers for any
//! thread count and any chunking, every run a plain `simulate` of its drawn
//! scenario, failures reported per run with their reason.

use sph_sim::sweep::{grid, Range, Sampling, SweepSpec, SweepTable, Vary};
use sph_sim::{simulate, Metrics, Scenario};
use sph_sim::{Run, SchemeName};

/// 5 cm up the ramp and a short hold: a few ms per run.
fn short() -> Scenario {
    Scenario::paper()
        .with_assignments(&["trajectory.distance_m = 0.05", "trajectory.hold_s = 0.3"])
        .unwrap()
}

fn spec(runs: usize) -> SweepSpec {
    let mut s = SweepSpec::new(short(), runs);
    s.seed = 11;
    s.schemes = vec![SchemeName::SpH, SchemeName::SpPid];
    s.slope_deg = Some(Range::new(0.0, 20.0));
    s.motor_spread = 0.1;
    s.delay_spread_s = 0.003;
    s.vary = vec![
        Vary {
            key: "terrain.ascent_heading_deg".into(),
            range: Range::new(0.0, 360.0),
        },
        Vary {
            key: "trajectory.distance_m".into(),
            range: Range::new(0.02, 0.08),
        },
    ];
    s
}

/// Bit-for-bit equality, NaN included.
fn same(a: &SweepTable, b: &SweepTable) {
    let bits = |t: &SweepTable| -> Vec<u64> {
        let mut v: Vec<u64> = t
            .parameters
            .iter()
            .flat_map(|c| c.values.iter().map(|x| x.to_bits()))
            .collect();
        for m in &t.metrics {
            for c in &m.columns {
                v.extend(c.iter().map(|x| x.to_bits()));
            }
        }
        v
    };
    assert_eq!(bits(a), bits(b));
    assert_eq!(a.failures, b.failures);
    assert_eq!((a.first_run, a.runs), (b.first_run, b.runs));
}

#[test]
fn any_threads_any_chunks_same_numbers() {
    let s = spec(9);
    let one = s.run(1, None).unwrap();
    assert_eq!(one.runs, 9);
    assert!(one.failures.is_empty(), "{:?}", one.failures);
    same(&one, &s.run(3, None).unwrap());
    for size in [1, 2, 4] {
        let chunks: Vec<SweepTable> = (0..9)
            .step_by(size)
            .rev()
            .map(|first| s.run_chunk(first, size.min(9 - first), 2, None).unwrap())
            .collect();
        same(&one, &SweepTable::concat(chunks).unwrap());
    }
    // Through JSON (what a worker gets) the spec and the table survive.
    let back: SweepSpec = serde_json::from_str(&serde_json::to_string(&s).unwrap()).unwrap();
    assert_eq!(back, s);
    let t: SweepTable = serde_json::from_str(&serde_json::to_string(&one).unwrap()).unwrap();
    same(&one, &t);
    // A chunk outside the sweep is refused before any run.
    assert!(s.run_chunk(8, 2, 1, None).is_err());
    // Another seed, other draws.
    let mut other = s.clone();
    other.seed = 12;
    let o = other.run(2, None).unwrap();
    assert_ne!(
        o.parameter("slope_deg").unwrap().values,
        one.parameter("slope_deg").unwrap().values
    );
}

#[test]
fn every_run_is_a_simulate_of_its_drawn_scenario() {
    let s = spec(4);
    let t = s.run(2, None).unwrap();
    let heading = &t.parameter("terrain.ascent_heading_deg").unwrap().values;
    let distance = &t.parameter("trajectory.distance_m").unwrap().values;
    let slope = &t.parameter("slope_deg").unwrap().values;
    let stiction = &t.parameter("stiction_scale").unwrap().values;
    for run in 0..4 {
        // Rebuild run 2's scenario from the reported parameters only.
        let mut sc = short()
            .with_assignments(&[
                format!("terrain.ascent_heading_deg = {}", heading[run]),
                format!("trajectory.distance_m = {}", distance[run]),
                format!("terrain.slope_deg = {}", slope[run]),
            ])
            .unwrap();
        for (name, dst) in [
            (
                "torque_constant_scale",
                &mut sc.spread.torque_constant_scale,
            ),
            ("rotor_inertia_scale", &mut sc.spread.rotor_inertia_scale),
            ("viscous_scale", &mut sc.spread.viscous_scale),
            ("stiction_scale", &mut sc.spread.stiction_scale),
            ("coulomb_scale", &mut sc.spread.coulomb_scale),
            ("delay_offset_s", &mut sc.spread.delay_offset_s),
        ] {
            let c = t.parameter(name).unwrap();
            assert_eq!(c.width, 4);
            assert!(c.drawn);
            dst.copy_from_slice(&c.values[4 * run..4 * run + 4]);
        }
        assert_eq!(sc.spread.stiction_scale[..], stiction[4 * run..4 * run + 4]);
        assert_eq!(s.scenario(run).unwrap(), sc);
        for scheme in [SchemeName::SpH, SchemeName::SpPid] {
            let want = simulate(&sc, Some(scheme)).unwrap().metrics;
            let got = t.run_metrics(run, scheme).unwrap();
            assert_eq!(got, want, "run {run} {scheme}");
        }
    }
    assert!(!t.parameter("payload_kg").unwrap().drawn);
    assert!(t
        .parameter("payload_kg")
        .unwrap()
        .values
        .iter()
        .all(|p| *p == 3.28));
}

#[test]
fn failed_runs_are_reported_with_their_reason() {
    // Below Ts = 6.8 ms the paper's delay needs more than the 8-sample delay
    // line: those runs' controllers cannot be built; the others run.
    let mut s = SweepSpec::new(short(), 12);
    s.sampling = Sampling::LatinHypercube;
    s.vary = vec![Vary {
        key: "controller.ts_s".into(),
        range: Range::new(0.004, 0.03),
    }];
    let t = s.run(2, None).unwrap();
    let ts = &t.parameter("controller.ts_s").unwrap().values;
    let sse = t.metric(SchemeName::SpH, "sse_mm").unwrap();
    let mut failed = 0;
    for run in 0..12 {
        let too_fast = ts[run] < 0.0539 / 8.0;
        match t.failure(run, SchemeName::SpH) {
            Some(f) => {
                failed += 1;
                assert!(
                    too_fast,
                    "run {run} at ts = {} failed: {}",
                    ts[run], f.reason
                );
                assert!(f.reason.contains("controller"), "{}", f.reason);
                assert!(sse[run].is_nan());
            }
            None => {
                assert!(!too_fast, "run {run} at ts = {}", ts[run]);
                assert!(sse[run].is_finite());
            }
        }
    }
    // Latin hypercube: one run per 1/12 of the range, so 1 or 2 below 6.8 ms.
    assert!((1..=2).contains(&failed), "{failed}");
    assert_eq!(t.failures.len(), failed);
}

#[test]
fn the_grid_form_runs_every_value_and_scheme_in_order() {
    let values: Vec<String> = ["0", "5", "10"].iter().map(|s| s.to_string()).collect();
    let schemes = vec![SchemeName::SpH, SchemeName::Sp];
    let rows = grid(&short(), "terrain.slope_deg", &values, &schemes, 3, None).unwrap();
    assert_eq!(rows.len(), 6);
    for (j, (v, m)) in rows.iter().enumerate() {
        assert_eq!(v, &values[j / 2]);
        assert_eq!(m.scheme, Run::Scheme(schemes[j % 2]));
        let s = short()
            .with_assignments(&[format!("terrain.slope_deg={v}")])
            .unwrap();
        let want: Metrics = simulate(&s, Some(schemes[j % 2])).unwrap().metrics;
        assert_eq!(m, &want);
    }
    let e = grid(
        &short(),
        "terrain.slope_deg",
        &["99".into()],
        &schemes,
        1,
        None,
    )
    .unwrap_err();
    assert!(e.to_string().starts_with("terrain.slope_deg"), "{e}");
}
