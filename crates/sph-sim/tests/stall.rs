//! A blocked wheel (`[faults] stall_*`): the drive detects it, gives up
//! (no more saturated pulses), says so in the controller's fault status and
//! the log's `fault` signal, and recovers at the first edge after the
//! release; and the rest detection with encoders of 4, 16 and 1,024 counts
//! per motor revolution (`motor.counts_per_turn`).

use sph_core::FaultKind;
use sph_sim::SchemeName;
use sph_sim::{simulate, Metrics, RunResult, Scenario};

/// The C API's / the log's code of a fault kind: 1 + its registry index.
fn code(k: FaultKind) -> f64 {
    1.0 + FaultKind::ALL.iter().position(|x| *x == k).unwrap() as f64
}

/// In band at the end: every wheel's measured error within its band
/// (`band_rad`) and the true chassis error within 3 of the paper's pulses
/// ((π/2 rad)·R/n of travel each).
fn in_band(r: &RunResult, band_rad: f64) -> bool {
    let pulse_mm = std::f64::consts::FRAC_PI_2 * 38.0 / 75.0;
    let m: &Metrics = &r.metrics;
    let n = r.series.len() - 1;
    r.series
        .motors
        .iter()
        .all(|mo| (mo.reference_rad[n] - mo.measured_rad[n]).abs() <= band_rad + 1e-9)
        && m.sse_mm <= 3.0 * pulse_mm
}

fn run(keys: &[&str]) -> RunResult {
    let s = Scenario::paper().with_assignments(keys).unwrap();
    simulate(&s, Some(SchemeName::SpH)).unwrap()
}

#[test]
fn a_blocked_wheel_stalls_gives_up_and_recovers_after_the_release() {
    // 0.5 m, then the front-left wheel blocked from 5 s (the trajectory
    // ending) to 25 s, and a long hold after the release.
    let r = run(&[
        "trajectory.distance_m = 0.5",
        "trajectory.hold_s = 30",
        "faults.stall_wheel = \"fl\"",
        "faults.stall_from_s = 5",
        "faults.stall_to_s = 25",
    ]);
    let sat = r.scenario.motor.supply_v;
    let t = &r.series.time_s;
    let fl = &r.series.motors[0];
    let blocked = |k: usize| t[k] >= 5.0 && t[k] < 25.0;
    // At most 1 s of saturated voltage on the blocked wheel in all: the
    // reference's last 0.3 s (the loop saturates as the trajectory asks),
    // then STALL_STRAIN_SAMPLES saturated samples once it stands still.
    let ts = r.scenario.controller.ts_s;
    let saturated = (0..t.len())
        .filter(|&k| blocked(k) && fl.applied_v[k].abs() >= sat)
        .count();
    eprintln!("saturated {saturated} samples, {} s", saturated as f64 * ts);
    assert!(saturated as f64 * ts <= 1.0, "{saturated}");
    // The fault is raised within 1 s of the block, and held until the
    // release.
    let stall = code(FaultKind::Stall);
    let first = (0..t.len()).find(|&k| fl.fault[k] == stall).unwrap();
    assert!(
        t[first] >= 5.0 && t[first] <= 6.0,
        "raised at {} s",
        t[first]
    );
    let release = (0..t.len()).find(|&k| t[k] >= 25.0).unwrap();
    let min_v = r.scenario.friction.min_v;
    for ((tk, f), v) in t
        .iter()
        .zip(&fl.fault)
        .zip(&fl.applied_v)
        .take(release)
        .skip(first + 1)
    {
        assert_eq!(*f, stall, "t = {tk}");
        // Stalled: the load held, limited to ±V_f^min.
        assert!(v.abs() <= min_v + 1e-12, "t = {tk}: {v} V");
    }
    // It recovers by itself at the first edge after the release, and the
    // run ends in band.
    let recovered = (release..t.len()).find(|&k| fl.fault[k] == 0.0).unwrap();
    assert!(t[recovered] <= 25.5, "recovered at {} s", t[recovered]);
    assert!(fl.counts[recovered] != fl.counts[release - 1]);
    assert!(fl.fault[recovered..].iter().all(|&f| f == 0.0));
    assert!(in_band(&r, std::f64::consts::PI), "{:?}", r.metrics);
}

/// Draws where a wheel is held just outside its band at the end
/// (tests/envelope.rs: hold-load hunts there, the pulse rule frees it).
const HELD_DRAWS: [&[&str]; 2] = [
    &[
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
    ],
    &[
        "terrain.ascent_heading_deg=180",
        "terrain.slope_deg=6.601752927949473",
        "robot.payload_kg=2.231885091319151",
        "spread.torque_constant_scale=[0.9482286332072436,0.9489973880753096,0.970891919659555,0.9515999566310696]",
        "spread.rotor_inertia_scale=[0.9042508281726268,1.0687444754703892,1.009230249390623,1.00116314292119]",
        "spread.viscous_scale=[1.098354807777794,0.9257081123605275,0.9219625825872696,0.9435053400134304]",
        "spread.stiction_scale=[1.0991968860344206,0.9999692636786143,1.0686903918093067,0.9883635360718066]",
        "spread.coulomb_scale=[1.060509603489662,0.9498670509355888,1.0501018693208517,1.0213852507839056]",
        "spread.delay_offset_s=[-0.00368375618500666,0.0004577041521615175,-0.003308197530402076,-0.0014152927659405136]",
    ],
];

/// The pulse samples of one motor: the models driven by the held `sat(−d̂)`
/// while the applied voltage differs from it.
fn pulses(m: &sph_sim::series::MotorSeries, sat: f64) -> Vec<usize> {
    (1..m.applied_v.len())
        .filter(|&k| {
            let held = (-m.disturbance_estimate_v[k]).clamp(-sat, sat);
            m.linear_v[k] == held && m.applied_v[k] != held
        })
        .collect()
}

/// With 4, 16 and 1,024 counts per motor revolution (the band kept at π
/// rad, two of the paper's pulses), on the paper's run and on draws where
/// a wheel ends held just outside its band: every pulse lands on a wheel
/// the physics held by stiction, or saw reversing, within the rest time
/// (none on a wheel coasting one way),
/// the held wheels are freed, and every run ends in band.
#[test]
fn rest_detection_for_4_16_and_1024_counts() {
    let mut total = 0;
    for cpt in [4u32, 16, 1024] {
        let draws: [&[&str]; 3] = [&[], HELD_DRAWS[0], HELD_DRAWS[1]];
        for (d, keys) in draws.into_iter().enumerate() {
            let mut k: Vec<String> = keys.iter().map(|s| s.to_string()).collect();
            k.push(format!("motor.counts_per_turn = {cpt}"));
            k.push(format!("friction.band_pulses = {}", f64::from(cpt) / 2.0));
            let k: Vec<&str> = k.iter().map(|s| s.as_str()).collect();
            let r = run(&k);
            let sat = r.scenario.motor.supply_v;
            let rest = usize::from(
                r.scenario
                    .friction_params(SchemeName::SpH)
                    .unwrap()
                    .unwrap()
                    .rest_samples,
            );
            // The model's time to one count under V_f^min − V_f^K.
            let i = [4, 16, 1024].iter().position(|&c| c == cpt).unwrap();
            assert_eq!(rest, [5, 4, 3][i]);
            let mut n = 0;
            for (w, m) in r.series.motors.iter().enumerate() {
                for k in pulses(m, sat) {
                    n += 1;
                    // Not coasting (moving one way throughout): within the
                    // rest time that judged it held the physics had it
                    // stuck, or its speed changed sign (chattering in place).
                    let window = k - rest..=k;
                    let stuck = window.clone().any(|j| m.stuck[j] == 1.0);
                    let (lo, hi) = window.fold((f64::MAX, f64::MIN), |(lo, hi), j| {
                        (lo.min(m.speed_rad_s[j]), hi.max(m.speed_rad_s[j]))
                    });
                    assert!(
                        stuck || (lo < 0.0 && hi > 0.0),
                        "{cpt} counts, draw {d}: wheel {w} pulsed while coasting at {} s",
                        r.series.time_s[k]
                    );
                }
                assert!(m.fault.iter().all(|&f| f == 0.0), "no stall");
            }
            eprintln!("{cpt} counts, draw {d}: {n} pulses, {:?}", r.metrics);
            total += n;
            assert!(
                in_band(&r, std::f64::consts::PI),
                "{cpt} counts, draw {d}: {:?}",
                r.metrics
            );
        }
    }
    // The held draws need pulses.
    assert!(total > 0);
}
