//! Four motors per 25 ms period, as the board example
//! (`examples/board-stm32f4`) runs them: the robot drives the paper's
//! trapezoid 1 m forward, holds 3 s, drives it back, holds; the body move
//! goes through the Mecanum inverse kinematics to four motor-angle
//! references, evaluated in `f32` relative to the leg's start
//! ([`sph_core::BodyMove<f32>`]); four SP-H controllers and drives from the
//! exported record run sph-core's count-based step. Each motor closes on
//! its own [`PlantSim`] (the scenario's 7.08 kg on the 15° slope: climbing
//! the forward leg, descending the return leg).
//!
//! [`four_motor_period`] is the period the firmware budgets measure (out of
//! line; the reference and the four steps, not the plants).

use core::fmt::{self, Write};
use sph_core::{BodyMove, Drive, Mecanum, Result, Scheme, Shuttle};

use crate::{
    build_controller, Controller, Fnv64, PlantSim, ScenarioConfig, CONTROLLER_TS_S, RAD_PER_COUNT,
};

/// Sample period in `f32`, s.
pub const TS_S: f32 = 0.025;

/// Encoder counts per rad at the motor (2/π).
pub const COUNTS_PER_RAD: f32 = core::f32::consts::FRAC_2_PI;

/// Legs the run drives (forward, back).
pub const LEGS_RUN: u32 = 2;

/// The four-motor controller: references and four SP-H + eq. 38 drives.
#[derive(Debug, Clone, Copy)]
pub struct FourMotor {
    ctl: [Controller; 4],
    drive: [Drive<f32>; 4],
    /// The forward and the return leg, in counts.
    reference: Shuttle<f32>,
}

impl FourMotor {
    /// The board's robot: the legs ±1 m (100 mm/s, 200 mm/s², 3 s hold)
    /// and the paper's chassis, designed in `f64` and rounded once to the
    /// `f32` records the board's build script writes; the controllers
    /// from the exported record.
    pub fn paper() -> Result<Self> {
        let leg = |d: f64| -> Result<BodyMove<f32>> {
            BodyMove::from_coeffs(&BodyMove::straight(d, 0.0, 0.1, 0.2, 3.0)?.coeffs())
        };
        let (c, d) = build_controller()?;
        Ok(FourMotor {
            ctl: [c; 4],
            drive: [d; 4],
            reference: Shuttle::new(
                [leg(1.0)?, leg(-1.0)?],
                Mecanum::paper().cast(),
                COUNTS_PER_RAD,
                TS_S,
            ),
        })
    }

    /// Samples of one leg (its motion and hold), the last one included.
    pub fn leg_samples(&self) -> u32 {
        (self.reference.legs()[0].total_s() / TS_S + 0.5) as u32 + 1
    }

    /// The controllers.
    pub fn controllers(&self) -> &[Controller; 4] {
        &self.ctl
    }

    /// The next references (FL, FR, BL, BR): whole counts and fraction.
    #[inline]
    fn advance_reference(&mut self) -> [(i64, f32); 4] {
        self.reference.next_counts()
    }
}

/// One 25 ms period of the four motors: the references (trajectory and
/// inverse kinematics in `f32`), then per motor sph-core's count-based
/// step (input guard, SP-H, eq. 38, saturation) on its encoder count.
/// Returns the four applied voltages and writes the references.
#[inline(never)]
pub fn four_motor_period(
    robot: &mut FourMotor,
    measured_counts: &[i64; 4],
    references: &mut [(i64, f32); 4],
) -> [f32; 4] {
    *references = robot.advance_reference();
    let mut v = [0.0f32; 4];
    for (((ctl, drive), (r, m)), out) in robot
        .ctl
        .iter_mut()
        .zip(&mut robot.drive)
        .zip(references.iter().zip(measured_counts))
        .zip(&mut v)
    {
        *out = ctl
            .step_counts(r.0, r.1, *m, RAD_PER_COUNT, drive)
            .applied_v;
    }
    v
}

/// Runs [`LEGS_RUN`] legs of the four-motor robot against four plants and
/// writes one line per period (`f k`, the four counts, the four applied
/// voltages as bits) and the summary lines (`four_motor ...`).
pub fn run<W: Write>(w: &mut W, per_step: bool) -> core::result::Result<(), crate::RunError> {
    use crate::RunError;
    let mut robot = FourMotor::paper().map_err(RunError::Config)?;
    let plant =
        PlantSim::new(&ScenarioConfig::paper(), CONTROLLER_TS_S).map_err(RunError::Config)?;
    let mut plants = [plant; 4];
    let periods = LEGS_RUN * robot.leg_samples();
    let mut digest = Fnv64::new();
    let mut refs = [(0i64, 0.0f32); 4];
    let mut worst_pulses = 0i64;
    for k in 0..periods {
        let counts = plants.each_ref().map(|p| p.counts() as i64);
        let v = four_motor_period(&mut robot, &counts, &mut refs);
        for ((p, u), (c, r)) in plants.iter_mut().zip(v).zip(counts.iter().zip(&refs)) {
            p.advance(u);
            digest.word(*c as u32);
            digest.word(u.to_bits());
            worst_pulses = worst_pulses.max((r.0 - c).abs());
        }
        if per_step {
            writeln!(
                w,
                "f {k} {} {} {} {} {:08x} {:08x} {:08x} {:08x}",
                counts[0],
                counts[1],
                counts[2],
                counts[3],
                v[0].to_bits(),
                v[1].to_bits(),
                v[2].to_bits(),
                v[3].to_bits()
            )
            .map_err(|_| RunError::Write)?;
        }
    }
    if !robot.ctl.iter().all(|c| c.is_finite()) {
        return Err(RunError::NotFinite);
    }
    let faults: u32 = robot.ctl.iter().map(|c| c.fault_status().count).sum();
    let last: [i64; 4] = plants.each_ref().map(|p| p.counts() as i64);
    let write = |w: &mut W| -> fmt::Result {
        writeln!(w, "four_motor periods: {periods}")?;
        writeln!(w, "four_motor faults: {faults}")?;
        writeln!(w, "four_motor digest: {:016x}", digest.value())?;
        writeln!(w, "four_motor worst_tracking_error_pulses: {worst_pulses}")?;
        writeln!(
            w,
            "four_motor final_counts: {} {} {} {} (final reference {} {} {} {})",
            last[0], last[1], last[2], last[3], refs[0].0, refs[1].0, refs[2].0, refs[3].0
        )
    };
    write(w).map_err(|_| RunError::Write)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_robot_drives_both_legs_and_comes_back() {
        struct Sink;
        impl Write for Sink {
            fn write_str(&mut self, _: &str) -> fmt::Result {
                Ok(())
            }
        }
        run(&mut Sink, false).unwrap();
        // The f32 reference against the f64 design, sample by sample.
        let mut robot = FourMotor::paper().unwrap();
        let design = BodyMove::straight(1.0, 0.0, 0.1, 0.2, 3.0).unwrap();
        let k = Mecanum::paper();
        let n = robot.leg_samples();
        assert_eq!(n, 541);
        for i in 0..n {
            let r = robot.advance_reference();
            let want =
                design.motor_angles_rad(&k, i as f64 * 0.025)[0] / core::f64::consts::FRAC_PI_2;
            let got = r[0].0 as f64 + r[0].1 as f64;
            assert!((got - want).abs() < 2e-3, "{i}: {got} {want}");
        }
        // The return leg ends where the robot started, to f32's ~1e-4 count.
        for _ in 0..n {
            robot.advance_reference();
        }
        let r = robot.advance_reference();
        assert!((r[0].0 as f64 + r[0].1 as f64).abs() < 1e-3, "{r:?}");
    }
}
