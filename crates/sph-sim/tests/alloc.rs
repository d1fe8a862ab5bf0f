//! Once running, a simulated sample allocates nothing: the plant's
//! `Robot::advance_to` and `Robot::command` and each motor's controller step
//! (`step_counts` through the friction-compensated drive, on its encoder
//! counts, as the simulator and firmware call it), over
//! whole runs with stick/slip events, delay switches and a turn, counted by
//! a global allocator. The counter is process-wide, so this file is its
//! own `main` (`harness = false`): no test-harness thread runs beside it.

use sph_core::Scheme;
use sph_sim::physics::{Integrator, Robot};
use sph_sim::Scenario;
use sph_sim::SchemeName;
use stats_alloc::{Region, StatsAlloc, INSTRUMENTED_SYSTEM};

#[global_allocator]
static GLOBAL: &StatsAlloc<std::alloc::System> = &INSTRUMENTED_SYSTEM;

/// Samples before counting (the command queues reach their size).
const WARM_UP: usize = 8;

fn main() {
    a_running_sample_allocates_nothing();
    println!("alloc: a running sample allocates nothing (4 cases): ok");
}

fn a_running_sample_allocates_nothing() {
    for (name, integrator) in [
        ("paper", Integrator::Exponential),
        ("turning", Integrator::Exponential),
        ("uneven", Integrator::Exponential),
        ("uneven", Integrator::Rk4 { h_max_s: 5e-4 }),
    ] {
        let s = Scenario::builtin(name).unwrap();
        let model = s.robot_model().unwrap();
        let kin = model.kinematics;
        let mut robot = Robot::new(model, integrator).unwrap();
        let scheme = s.motor_scheme(SchemeName::SpH).unwrap();
        let mut schemes = [scheme; 4];
        let mut drives = [s.motor_drive(SchemeName::SpH).unwrap(); 4];
        let enc = s.encoder().unwrap();
        let rad_per_count = enc.rad_per_count();
        let mv = s.body_move().unwrap();
        let ts = s.controller.ts_s;
        let n = (mv.total_s() / ts).ceil() as usize;
        let mut region = None;
        let mut moved = 0.0f64;
        for k in 0..=n {
            if k == WARM_UP {
                region = Some(Region::new(GLOBAL));
            }
            let t = k as f64 * ts;
            robot.advance_to(t).unwrap();
            let theta = robot.motor_angles_rad();
            let refs = mv.motor_angles_rad(&kin, t);
            let mut volts = [0.0; 4];
            for i in 0..4 {
                let counts = enc.rad_to_counts(theta[i]);
                let x = refs[i] / rad_per_count;
                let (whole, frac) = (x.floor(), x - x.floor());
                volts[i] = schemes[i]
                    .step_counts(whole as i64, frac, counts, rad_per_count, &mut drives[i])
                    .applied_v;
            }
            robot.command(volts);
            moved = moved.max(theta[0].abs());
        }
        let change = region.unwrap().change();
        assert!(
            robot.event_count() > 0 && moved > 10.0,
            "{name}: nothing happened"
        );
        assert_eq!(
            (change.allocations, change.reallocations),
            (0, 0),
            "{name} ({integrator:?}): {change:?}"
        );
    }
}
