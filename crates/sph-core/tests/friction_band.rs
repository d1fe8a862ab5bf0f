//! The friction compensator's band and minimum kick from the design rule
//! (`friction_band_rad`, `max_kick_v`) do not limit-cycle, at 4, 16 and
//! 1,024 counts per turn, on the true plant with and without Coulomb
//! friction; a band below the rule does.
//!
//! Independent truth: SP-H through the shipped drive (eq. 38 + saturation)
//! on `A/(s(s+B))·e^(−Ls)` integrated in continuous time (closed forms per
//! 0.125 ms substep, the delayed ZOH voltage switching on the substep grid),
//! Coulomb friction and stiction `V_c` (the shaft sticks when its velocity
//! would change sign and the drive voltage is below `V_c`), read by an
//! encoder that floors θ to whole counts.

use sph_core::{
    friction_band_rad, max_kick_v, Drive, Encoder, FrictionParams, InBand, KickModelInput, Plant,
    Scheme, SmithConfig, SpH,
};

const TS: f64 = 0.025;
const SUB: usize = 200;

/// `(1 − e^(−Bt))/B`, `(t − that)/B`.
fn g12(b: f64, t: f64) -> (f64, f64) {
    let g1 = -(-b * t).exp_m1() / b;
    (g1, (t - g1) / b)
}

/// The closed loop for `t_end_s`: measured counts and applied voltages at
/// every sample.
fn run(
    plant: &Plant,
    coulomb_v: f64,
    friction: Option<FrictionParams>,
    target_counts: i64,
    t_end_s: f64,
) -> (Vec<i64>, Vec<f64>) {
    let q = plant.rad_per_count().unwrap();
    let cfg = {
        let mut c = SmithConfig::exact(*plant, TS).unwrap();
        c.output_limit_v = 12.0;
        c
    };
    let mut ctl = SpH::<f64, 16>::new(&cfg).unwrap();
    let mut drive = Drive::<f64>::new(friction, 12.0).unwrap();
    let h = TS / SUB as f64;
    let delay_sub = (plant.delay_s / h).round() as usize;
    let n = (t_end_s / TS) as usize;
    let (a, b) = (plant.a, plant.b);
    let (g1, g2) = g12(b, h);
    let decay = (-b * h).exp();
    let (mut th, mut w) = (0.0f64, 0.0f64);
    let mut applied: Vec<f64> = Vec::with_capacity(n);
    let mut counts = Vec::with_capacity(n);
    for k in 0..n {
        let y = (th / q).floor() as i64;
        counts.push(y);
        let v = ctl
            .step_counts(target_counts, 0.0, y, q, &mut drive)
            .applied_v;
        applied.push(v);
        for s in 0..SUB {
            let idx = (k * SUB + s).checked_sub(delay_sub).map(|i| i / SUB);
            let u = idx.map_or(0.0, |j| applied[j]);
            let moving = w != 0.0;
            let net = if moving {
                u - coulomb_v * w.signum()
            } else if u.abs() > coulomb_v {
                u - coulomb_v * u.signum()
            } else {
                0.0
            };
            let w1 = decay * w + a * net * g1;
            if moving && coulomb_v > 0.0 && w1.signum() != w.signum() {
                // Friction stops the shaft within the substep.
                th += 0.5 * w * h;
                w = 0.0;
            } else {
                th += g1 * w + a * net * g2;
                w = w1;
            }
        }
    }
    (counts, applied)
}

/// The compensator has stopped kicking by `settle_s`: the measured error
/// stays within the band (no kick fires) from then on.
fn rests(counts: &[i64], target: i64, band_counts: f64, settle_s: f64) -> bool {
    let k0 = (settle_s / TS) as usize;
    let tail = &counts[k0..];
    let ok = tail
        .iter()
        .all(|&c| ((target - c).abs() as f64) <= band_counts + 1e-9);
    if !ok {
        let changes = tail.windows(2).filter(|w| w[0] != w[1]).count();
        let (lo, hi) = (tail.iter().min().unwrap(), tail.iter().max().unwrap());
        eprintln!("target {target}, band {band_counts} counts: {changes} changes in [{lo}, {hi}]");
    }
    ok
}

fn params(min_v: f64, coulomb_v: f64, band_rad: f64) -> FrictionParams {
    FrictionParams {
        min_v,
        coulomb_v,
        band_rad,
        in_band: InBand::HoldLoad,
        kick_model_input: KickModelInput::Command,
        // Unused by hold-load (the pulse rule's rest time).
        rest_samples: sph_core::PAPER_REST_SAMPLES,
    }
}

/// The motor of docs/your-motor.md.
fn motor(counts_per_turn: u32) -> Plant {
    Plant::new(500.0, 8.0, 0.12)
        .unwrap()
        .with_encoder(Some(Encoder::new(counts_per_turn).unwrap()))
}

#[test]
fn the_rule_s_band_does_not_limit_cycle() {
    // The motor of the guide at three resolutions, and the paper's robot
    // (Table 1, its 0.9 V kick against its 0.2898 V Coulomb friction).
    let paper = Plant::paper();
    let cases = [4u32, 16, 1024]
        .into_iter()
        .flat_map(|cpt| [(motor(cpt), 0.0, 0.6), (motor(cpt), 0.3, 0.9)])
        .chain([(paper, 0.2898, 0.9), (paper, 0.0, 0.9)]);
    for (p, vc, kick) in cases {
        let cpt = p.encoder.unwrap().counts_per_turn();
        {
            let q = p.rad_per_count().unwrap();
            let d = friction_band_rad(&p, TS, kick, vc).unwrap();
            assert!(2.0 * d.band_rad >= d.kick_travel_rad + q);
            let target = (20.0 / q).round() as i64;
            let (c, _) = run(&p, vc, Some(params(kick, vc, d.band_rad)), target, 40.0);
            assert!(
                rests(&c, target, d.band_rad / q, 30.0),
                "{cpt} counts, V_c = {vc}: {d:?}, last counts {:?}",
                &c[c.len() - 8..]
            );
        }
    }
}

#[test]
fn the_rule_s_kick_does_not_limit_cycle() {
    for cpt in [4u32, 16, 1024] {
        for vc in [0.0, 0.3] {
            let p = motor(cpt);
            let q = p.rad_per_count().unwrap();
            // A band of 0.2 rad (at least two counts: with one, only a kick
            // too weak to overcome V_c would fit).
            let band = (0.2 / q).ceil().max(2.0) * q;
            let d = max_kick_v(&p, TS, band, vc).unwrap();
            assert!(d.min_v > vc);
            let target = (20.0 / q).round() as i64;
            let (c, _) = run(&p, vc, Some(params(d.min_v, vc, band)), target, 40.0);
            assert!(
                rests(&c, target, band / q, 30.0),
                "{cpt} counts, V_c = {vc}: {d:?}, last counts {:?}",
                &c[c.len() - 8..]
            );
        }
    }
}

#[test]
fn a_band_below_the_rule_limit_cycles_where_the_plain_loop_settles() {
    // 1,024 counts, a 0.6 V kick and a 2-count band, frictionless: the
    // kick overshoots the band every time; without the compensator the
    // loop settles exactly.
    let p = motor(1024);
    let q = p.rad_per_count().unwrap();
    let target = (20.0 / q).round() as i64;
    let rule = friction_band_rad(&p, TS, 0.6, 0.0).unwrap();
    assert!(rule.band_rad > 2.0 * q * 100.0, "{rule:?}");
    let (c, _) = run(&p, 0.0, Some(params(0.6, 0.0, 2.0 * q)), target, 40.0);
    assert!(
        !rests(&c, target, 2.0, 30.0),
        "no limit cycle: {:?}",
        &c[c.len() - 8..]
    );
    // Without the compensator the loop stays within a count of the target
    // (the encoder's quantisation).
    let (c, _) = run(&p, 0.0, None, target, 40.0);
    assert!(rests(&c, target, 1.0, 30.0), "{:?}", &c[c.len() - 8..]);
}
