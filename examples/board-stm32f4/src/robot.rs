//! The four-motor controller, independent of the board: the paper's
//! trapezoid move (Section 7.1: 1 m at 100 mm/s and 200 mm/s², then a 3 s
//! hold) through the Mecanum inverse kinematics to four motor-angle
//! references, one SP-H + eq. 38 drive per motor, each closed through an
//! sph-hal [`MotorChannel`]. The robot drives the move forward, holds,
//! drives it back, holds, and so on.
//!
//! Overruns: a period whose task ran late enough that ticks were lost
//! (the timer's interrupt is one pending flag: the ticks that fall while
//! the task is held up merge into one) is told how many ([`Robot::tick`]'s
//! `lost`). The reference advances through each lost tick, and each
//! controller is stepped once per lost tick through [`Held`] (the voltage
//! the motor kept) on the reading just taken, before the period's own
//! step: the reference and the models keep the clock, as `sph-sim`'s
//! `faults.overrun_mode = "lost"` simulates.

use sph_core::{
    Actuation, BodyMove, BodyMoveCoeffs, Drive, Error, FaultStatus, Held, Mecanum, Reason, Scheme,
    Shuttle, SpH, TrapezoidCoeffs,
};
use sph_hal::{ChannelError, ChannelStep, CountSource, MotorChannel, MotorOutput};

/// The controllers' coefficient record, exported on the host by `sph-sim
/// export paper --rust` (`CONTROLLER_SPH`, `CONTROLLER_DRIVE`,
/// `CONTROLLER_DELAY_SAMPLES`, `CONTROLLER_TS_S`): the paper's Table 1
/// design, committed in `src/controller_coeffs.rs` (sph-design's test
/// `committed_exports_are_current` fails if it differs from what `sph-sim
/// export` writes today).
mod coeffs {
    include!("controller_coeffs.rs");
}
use coeffs::{CONTROLLER_DELAY_SAMPLES, CONTROLLER_DRIVE, CONTROLLER_SPH, CONTROLLER_TS_S};

/// The reference's records, designed on the host by `build.rs` (`LEGS`,
/// `KINEMATICS`, `RAD_PER_COUNT`, `COUNTS_PER_RAD`).
#[allow(clippy::approx_constant)] // exact f32 bits of π/2 and 2/π
mod reference {
    use super::{BodyMoveCoeffs, Mecanum, TrapezoidCoeffs};
    include!(concat!(env!("OUT_DIR"), "/reference.rs"));
}
pub use reference::{COUNTS_PER_RAD, KINEMATICS, LEGS, RAD_PER_COUNT};

/// Sample period, s: the record's (the paper's Ts = 25 ms; the timer task
/// runs at 40 Hz). Rounded to `f32` by the compiler.
pub const TS_S: f32 = CONTROLLER_TS_S as f32;

/// Delay-line capacity of SP-H, samples (`⌈53.9 ms / 25 ms⌉ = 3 ≤ 4`).
pub const DELAY_LINE: usize = 4;

const _: () = assert!(CONTROLLER_DELAY_SAMPLES <= DELAY_LINE);

/// The controller of each motor: SP-H built from coefficients (no design
/// record on the target).
pub type Controller = SpH<f32, DELAY_LINE, ()>;

/// Most lost ticks one period steps the controllers through (8: 200 ms);
/// the reference advances through every lost tick, the models through the
/// last `MAX_CATCH_UP` of them (an overrun that long is a fault of its own).
pub const MAX_CATCH_UP: usize = 8;

/// Wheel names in the kinematics' order, for the log.
pub const WHEELS: [&str; 4] = ["FL", "FR", "BL", "BR"];

/// One motor: its channel, controller and drive.
struct Motor<O, S: CountSource> {
    channel: MotorChannel<O, S>,
    ctl: Controller,
    drive: Drive<f32>,
}

/// The last actuation of each motor's controller (what its bridge keeps
/// through a lost tick).
type LastActuation = [Actuation<f32>; 4];

impl<O: MotorOutput, S: CountSource> Motor<O, S> {
    /// One period of this motor towards `r`, after the lost ticks'
    /// references `lost` (oldest first), each stepped through [`Held`]
    /// under `last` on the reading just taken; `last` becomes this
    /// period's actuation.
    #[inline]
    fn step(
        &mut self,
        lost: &[Reference],
        r: &Reference,
        rad_per_count: f32,
        last: &mut Actuation<f32>,
    ) -> MotorResult<O, S> {
        let (ctl, drive) = (&mut self.ctl, &mut self.drive);
        self.channel.step(|measured| {
            for l in lost {
                ctl.step_counts(l.counts, l.frac, measured, rad_per_count, &mut Held(*last));
            }
            *last = ctl.step_counts(r.counts, r.frac, measured, rad_per_count, drive);
            last.applied_v
        })
    }
}

/// The reference of one motor for one sample, in encoder counts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reference {
    /// Whole counts, `⌊θ*/rad_per_count⌋`.
    pub counts: i64,
    /// Fraction of a count in `[0, 1]`.
    pub frac: f32,
}

/// What one motor did in one period.
pub type MotorResult<O, S> =
    Result<ChannelStep, ChannelError<<S as CountSource>::Error, <O as MotorOutput>::Error>>;

/// Four motors on one 25 ms clock.
pub struct Robot<O, S: CountSource> {
    motors: [Motor<O, S>; 4],
    /// The forward and the return leg, in counts.
    shuttle: Shuttle<f32>,
    references: [Reference; 4],
    /// Each motor's last actuation.
    last: LastActuation,
}

/// SP-H from the exported record, built and checked when the firmware is
/// compiled (a bad record fails the build): no `f64`, no division, no libm.
const CONTROLLER: Controller =
    sph_core::const_unwrap!(Controller::from_coeffs_const(&CONTROLLER_SPH));

/// The drive of eq. 38 ([`sph_core::InBand::HoldLoadPulse`], ±8.7 V) from
/// the exported record, built when the firmware is compiled.
const DRIVE: Drive<f32> = sph_core::const_unwrap!(Drive::from_coeffs_const(&CONTROLLER_DRIVE));

impl<O: MotorOutput, S: CountSource> Robot<O, S> {
    /// The robot on its four channels (FL, FR, BL, BR) with the paper's
    /// encoder (4 counts per motor turn) and chassis, at rest at the
    /// channels' present counts (taken as 0).
    ///
    /// # Errors
    /// A leg record sph-core refuses (the controller's records are checked
    /// when the firmware is compiled), or a bridge supply
    /// (`supply_v`) below the controller's output limit: the bridge would
    /// saturate first and the models would be fed voltages the motor never
    /// saw.
    pub fn new(channels: [MotorChannel<O, S>; 4]) -> sph_core::Result<Self> {
        let [c0, c1, c2, c3] = channels;
        let limit_v = CONTROLLER_DRIVE.limit_v;
        let motor = |channel: MotorChannel<O, S>| -> sph_core::Result<Motor<O, S>> {
            let supply_v = channel.output().scale().supply_v();
            // NaN fails the comparison: refused too.
            if supply_v.partial_cmp(&limit_v).is_none_or(|o| o.is_lt()) {
                return Err(Error::new(
                    "supply_v",
                    Reason::OutOfRange,
                    sph_core::Real::to_f64(supply_v),
                ));
            }
            Ok(Motor {
                channel,
                ctl: CONTROLLER,
                drive: DRIVE,
            })
        };
        Ok(Robot {
            motors: [motor(c0)?, motor(c1)?, motor(c2)?, motor(c3)?],
            shuttle: Shuttle::new(
                [
                    BodyMove::from_coeffs(&LEGS[0])?,
                    BodyMove::from_coeffs(&LEGS[1])?,
                ],
                KINEMATICS,
                COUNTS_PER_RAD,
                TS_S,
            ),
            references: [Reference {
                counts: 0,
                frac: 0.0,
            }; 4],
            last: [Actuation::default(); 4],
        })
    }

    /// Advances the trajectory by one sample and forms the four references,
    /// in `f32` (no `f64`, no libm): the leg's motor angles relative to its
    /// start, added to the start in counts.
    fn advance_reference(&mut self) {
        for (r, (counts, frac)) in self.references.iter_mut().zip(self.shuttle.next_counts()) {
            *r = Reference { counts, frac };
        }
    }

    /// One 25 ms period for all four motors, `lost` ticks after the last
    /// period that ran (0 unless the task overran): the reference through
    /// the lost ticks and to this one, then per motor: read its counter,
    /// step its controller through [`Held`] once per lost tick (at most
    /// [`MAX_CATCH_UP`]) on that reading, then SP-H's count-based step
    /// (input guard, law, eq. 38, saturation), write its bridge. A motor
    /// whose channel fails is at its zero output (see
    /// [`MotorChannel::step`]); the others run.
    pub fn tick(&mut self, lost: u32) -> [MotorResult<O, S>; 4] {
        let zero = Reference {
            counts: 0,
            frac: 0.0,
        };
        let mut caught = [[zero; MAX_CATCH_UP]; 4];
        let first_kept = lost.saturating_sub(MAX_CATCH_UP as u32);
        let mut n = 0;
        for j in 0..lost {
            self.advance_reference();
            if j >= first_kept {
                for (c, r) in caught.iter_mut().zip(&self.references) {
                    c[n] = *r;
                }
                n += 1;
            }
        }
        self.advance_reference();
        let rpc = RAD_PER_COUNT;
        let [r0, r1, r2, r3] = self.references;
        let [c0, c1, c2, c3] = &caught;
        let [m0, m1, m2, m3] = &mut self.motors;
        let [l0, l1, l2, l3] = &mut self.last;
        [
            m0.step(&c0[..n], &r0, rpc, l0),
            m1.step(&c1[..n], &r1, rpc, l1),
            m2.step(&c2[..n], &r2, rpc, l2),
            m3.step(&c3[..n], &r3, rpc, l3),
        ]
    }

    /// The references of the last period (FL, FR, BL, BR).
    pub fn references(&self) -> &[Reference; 4] {
        &self.references
    }

    /// Fault status of each motor's controller (refused samples: NaN or
    /// encoder jumps; a stalled wheel, `FaultKind::Stall`, from its drive).
    pub fn faults(&self) -> [FaultStatus; 4] {
        self.motors
            .each_ref()
            .map(|m| m.drive.fault_status(m.ctl.fault_status()))
    }

    /// Sets every motor to its zero output.
    ///
    /// # Errors
    /// The first bridge error (every bridge is still tried).
    pub fn stop(&mut self) -> Result<(), O::Error> {
        let mut first = Ok(());
        for m in &mut self.motors {
            if let Err(e) = m.channel.output_mut().stop() {
                if first.is_ok() {
                    first = Err(e);
                }
            }
        }
        first
    }
}
