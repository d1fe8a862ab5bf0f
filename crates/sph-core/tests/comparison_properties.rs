//! Property tests of the comparison schemes over random plants, poles,
//! delays, sample times and filter time constants: SP-F and SP-IMPACT
//! reject a constant input disturbance to rounding (their zero-offset
//! conditions are built from the delay the predictor implements), DSMC-IS
//! leaves exactly its linear-regime offset `(A0/B0)·(L0 − Kc/Ki)·d`, and no
//! configuration, valid or not, panics.

mod common;
use common::SampledPlant;
use proptest::prelude::*;
use sph_core::{
    DsmcIs, DsmcIsConfig, Plant, Poles, Scheme, SmithConfig, SpF, SpFConfig, SpImpact,
    SpImpactConfig,
};

fn final_error<S: Scheme<f64>>(mut c: S, plant: Plant, ts: f64, n: usize, d: f64) -> f64 {
    let mut p = SampledPlant::new(plant, ts);
    let k_dist = (1.0 / ts) as usize;
    for k in 0..n {
        let u = c.step(1.0, p.theta);
        assert!(u.is_finite());
        p.advance(u + if k >= k_dist { d } else { 0.0 });
    }
    1.0 - p.theta
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 32, .. ProptestConfig::default() })]

    #[test]
    fn zero_offset_and_d_over_kc_for_random_designs(
        a in 100.0f64..5000.0,
        b in 2.0f64..50.0,
        ts in 0.01f64..0.05,
        delay_samples in 0.2f64..3.9,
        w in 3.0f64..30.0,
        lam_samples in 2.0f64..6.0,
        d in -3.0f64..3.0,
    ) {
        let w = w.min(0.3 / ts);
        let plant = Plant::new(a, b, delay_samples * ts).unwrap();
        let mut cfg = SmithConfig::exact(plant, ts).unwrap()
            .with_poles(Poles::Real(-w, -w), 0.0).unwrap();
        cfg.lambda_s = lam_samples * ts;
        cfg.output_limit_v = 1e9;
        let slowest = w.min(b).min(1.0 / cfg.lambda_s);
        let n = ((1.0 + 150.0 / slowest) / ts) as usize;
        let e = final_error(SpF::<f64, 4>::new(&SpFConfig::from_smith(&cfg).unwrap()).unwrap(), plant, ts, n, d);
        prop_assert!(e.abs() <= 1e-7, "SP-F error {e:e}");
        let e = final_error(SpImpact::<f64, 4>::new(&SpImpactConfig::from_smith(&cfg).unwrap()).unwrap(), plant, ts, n, d);
        prop_assert!(e.abs() <= 1e-7, "IMPACT error {e:e}");
        let dc = DsmcIsConfig::from_smith(&cfg).unwrap();
        // The boundary layer's reaching pole p = 0.05 1/s is slow: run it out.
        let n = ((1.0 + 150.0 / slowest + 400.0) / ts) as usize;
        let e = final_error(DsmcIs::<f64, 4>::new(&dc).unwrap(), plant, ts, n, d);
        let want = -d * dc.step_offset_per_v();
        prop_assert!((e - want).abs() <= 1e-3 * want.abs() + 1e-9, "DSMC-IS {e} vs {want}");
    }

    #[test]
    fn any_configuration_is_refused_or_runs(
        a in prop::num::f64::ANY,
        b in prop::num::f64::ANY,
        delay in prop::num::f64::ANY,
        ts in prop::num::f64::ANY,
        lam in prop::num::f64::ANY,
        kp in prop::num::f64::ANY,
        y in prop::num::f64::ANY,
    ) {
        let mut cfg = SmithConfig::paper_exact();
        cfg.model = Plant { a, b, delay_s: delay, encoder: None };
        cfg.ts_s = ts;
        cfg.lambda_s = lam;
        cfg.gains.kp = kp;
        if let Ok(c) = SpFConfig::from_smith(&cfg) {
            if let Ok(mut s) = SpF::<f32, 4>::new(&c) { let _ = s.step(1.0, y as f32); }
        }
        if let Ok(c) = SpImpactConfig::from_smith(&cfg) {
            if let Ok(mut s) = SpImpact::<f32, 4>::new(&c) { let _ = s.step(1.0, y as f32); }
        }
        if let Ok(c) = DsmcIsConfig::from_smith(&cfg) {
            if let Ok(mut s) = DsmcIs::<f32, 4>::new(&c) { let _ = s.step(1.0, y as f32); }
        }
    }
}
