//! Coefficient records: a controller built on the target from the record
//! the host designed (`from_coeffs`, no `f64`) is the controller the host
//! builds (`new`), output for output, bit for bit; and a record that could
//! not be a design is refused, naming the field.

use sph_core::{
    Drive, DriveCoeffs, DsmcIs, DsmcIsCoeffs, DsmcIsConfig, FrictionParams, InBand, Reason, Scheme,
    SmithConfig, Sp, SpCoeffs, SpF, SpFCoeffs, SpFConfig, SpH, SpHCoeffs, SpImpact, SpImpactCoeffs,
    SpImpactConfig, SpPid, SpPidCoeffs, SpPidConfig,
};

/// A closed loop on a crude integrating plant, long enough to exercise
/// every state (motion, saturation, friction kicks, the in-band rule).
fn run<S: Scheme<f32>>(mut s: S, drive: &mut Drive<f32>) -> Vec<u32> {
    let (mut theta, mut omega) = (0.0f32, 0.0f32);
    let mut out = Vec::new();
    for k in 0..600 {
        let r = if k < 300 { 40.0 } else { -15.0 };
        let a = s.step_counts(
            (r / 1.5707964) as i64,
            0.25,
            (theta / 1.5707964).floor() as i64,
            1.5707964,
            drive,
        );
        omega += 0.025 * (1631.32 * (a.applied_v - 1.0) - 19.97 * omega);
        theta += 0.025 * omega;
        let g = s.signals();
        out.extend([a.applied_v, a.linear_v, a.compensated_v, g.command_v, g.h_v]);
        out.push(g.disturbance_estimate_v);
    }
    out.iter().map(|x| x.to_bits()).collect()
}

fn drive() -> Drive<f32> {
    Drive::new(Some(FrictionParams::paper(InBand::HoldLoad)), 8.7).unwrap()
}

#[test]
fn every_scheme_from_its_record_is_the_host_design() {
    let sc = SmithConfig::paper_exact();
    let d = drive();
    let mut dc = Drive::from_coeffs(
        &DriveCoeffs::design(Some(FrictionParams::paper(InBand::HoldLoad)), 8.7).unwrap(),
    )
    .unwrap();
    assert_eq!(dc.coeffs(), d.coeffs());

    let h = SpH::<f32, 4>::new(&sc).unwrap();
    let k = SpHCoeffs::design(&sc).unwrap();
    assert_eq!(h.coeffs(), k);
    let t = SpH::<f32, 4, ()>::from_coeffs(&k).unwrap();
    assert_eq!(run(h, &mut drive()), run(t, &mut dc));

    let s = Sp::<f32, 4>::new(&sc).unwrap();
    let k = SpCoeffs::design(&sc).unwrap();
    assert_eq!(s.coeffs(), k);
    assert_eq!(
        run(s, &mut drive()),
        run(Sp::<f32, 4, ()>::from_coeffs(&k).unwrap(), &mut drive())
    );

    let c = SpPidConfig::paper_exact().unwrap();
    let s = SpPid::<f32, 4>::new(&c).unwrap();
    let k = SpPidCoeffs::design(&c).unwrap();
    assert_eq!(s.coeffs(), k);
    assert_eq!(
        run(s, &mut drive()),
        run(SpPid::<f32, 4, ()>::from_coeffs(&k).unwrap(), &mut drive())
    );

    let c = SpFConfig::from_smith(&sc).unwrap();
    let s = SpF::<f32, 4>::new(&c).unwrap();
    let k = SpFCoeffs::design(&c).unwrap();
    assert_eq!(s.coeffs(), k);
    assert_eq!(
        run(s, &mut drive()),
        run(SpF::<f32, 4, ()>::from_coeffs(&k).unwrap(), &mut drive())
    );

    let c = SpImpactConfig::from_smith(&sc).unwrap();
    let s = SpImpact::<f32, 4>::new(&c).unwrap();
    let k = SpImpactCoeffs::design(&c).unwrap();
    assert_eq!(s.coeffs(), k);
    assert_eq!(
        run(s, &mut drive()),
        run(
            SpImpact::<f32, 4, ()>::from_coeffs(&k).unwrap(),
            &mut drive()
        )
    );

    let c = DsmcIsConfig::from_smith(&sc).unwrap();
    let s = DsmcIs::<f32, 4>::new(&c).unwrap();
    let k = DsmcIsCoeffs::design(&c).unwrap();
    assert_eq!(s.coeffs(), k);
    assert_eq!(
        run(s, &mut drive()),
        run(DsmcIs::<f32, 4, ()>::from_coeffs(&k).unwrap(), &mut drive())
    );

    // The design record is only a record: dropping it changes nothing.
    let h = SpH::<f32, 4>::new(&sc).unwrap();
    assert_eq!(run(h, &mut drive()), run(h.without_design(), &mut drive()));
}

#[test]
fn a_record_that_cannot_be_a_design_is_refused() {
    let good = SpHCoeffs::<f32>::design(&SmithConfig::paper_exact()).unwrap();
    let refused = |k: SpHCoeffs<f32>| {
        let e = SpH::<f32, 4, ()>::from_coeffs(&k).unwrap_err();
        (e.param, e.reason)
    };
    let mut k = good;
    k.frame.model.phi12 = f32::NAN;
    assert_eq!(refused(k), ("phi12", Reason::NotFinite));
    let mut k = good;
    k.h.a = 1.0;
    assert_eq!(refused(k), ("h_a", Reason::Unstable));
    let mut k = good;
    k.c.kp = -0.1;
    assert_eq!(refused(k), ("kp", Reason::NotPositive));
    let mut k = good;
    k.frame.limit_v = 0.0;
    assert_eq!(refused(k), ("limit_v", Reason::NotPositive));
    let mut k = good;
    k.frame.model.phi22 = 1.5;
    assert_eq!(refused(k), ("phi22", Reason::Unstable));
    // 2.156 samples of delay need 3 past inputs: a 2-sample line is too short.
    let e = SpH::<f32, 2, ()>::from_coeffs(&good).unwrap_err();
    assert_eq!(
        (e.param, e.reason, e.value),
        ("whole", Reason::ExceedsCapacity, 2.0)
    );
    assert_eq!(
        e.capacity,
        Some(sph_core::Capacity {
            needed_samples: 3,
            held_samples: 2
        })
    );
    let msg = e.to_string();
    assert!(
        msg.contains("needs a delay line of 3 samples, but the line holds 2 samples:")
            && msg.contains("the N of SpH<T, N>")
            && msg.contains("delay-line-32")
            && msg.contains("a longer sample time or a shorter model delay"),
        "{msg}"
    );
    // The design path names the delay and counts the same samples.
    let e = SpH::<f64, 2>::new(&sph_core::SmithConfig::paper_exact()).unwrap_err();
    assert_eq!((e.param, e.value), ("delay_s", 0.0539));
    assert_eq!(
        e.capacity.map(|c| (c.needed_samples, c.held_samples)),
        Some((3, 2))
    );
    // The motor: 0.12 s at 25 ms is 4.8 samples, 5 past inputs.
    let mut cfg = sph_core::SmithConfig::paper_exact();
    cfg.model.delay_s = 0.12;
    let e = SpH::<f64, 4>::new(&cfg).unwrap_err();
    assert_eq!(
        e.capacity.map(|c| (c.needed_samples, c.held_samples)),
        Some((5, 4))
    );
    assert!(SpH::<f64, 5>::new(&cfg).is_ok());
    assert!(SpH::<f32, 3, ()>::from_coeffs(&good).is_ok());
    // The value in the error is the field's, exactly.
    let mut k = good;
    k.d_scale = f32::INFINITY;
    let e = SpH::<f32, 4, ()>::from_coeffs(&k).unwrap_err();
    assert_eq!((e.param, e.value), ("d_scale", f64::INFINITY));

    let mut d =
        DriveCoeffs::<f32>::design(Some(FrictionParams::paper(InBand::HoldLoad)), 8.7).unwrap();
    d.limit_v = 0.5; // below the 0.9 V minimum kick
    let e = Drive::from_coeffs(&d).unwrap_err();
    assert_eq!(
        (e.param, e.reason, e.value),
        ("min_v", Reason::OutOfRange, 0.9f32 as f64)
    );
}
