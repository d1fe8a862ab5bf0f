//! The four-motor controller, independent of the board: the paper's
//! trapezoid move (Section 7.1: 1 m at 100 mm/s and 200 mm/s², then a 3 s
//! hold) through the Mecanum inverse kinematics to four motor-angle
//! references, one SP-H + eq. 38 drive per motor, each closed through an
//! sph-hal [`MotorChannel`]. The robot drives the move forward, holds,
//! drives it back, holds, and so on.

use sph_core::Mecanum;
use sph_core::BodyMove;
use sph_core::{
    Drive, Encoder, Error, FaultStatus, FrictionParams, InBand, Reason, Scheme, SmithConfig, SpH,
};
use sph_hal::{ChannelError, ChannelStep, CountSource, MotorChannel, MotorOutput};

/// Sample period, s (the paper's Ts = 25 ms; the timer task runs at 40 Hz).
pub const TS_S: f64 = 0.025;

/// Delay-line capacity of SP-H, samples (`⌈53.9 ms / 25 ms⌉ = 3 ≤ 4`).
pub const DELAY_LINE: usize = 4;

/// The controller of each motor.
pub type Controller = SpH<f32, DELAY_LINE>;

/// Travel of one leg, m (the paper's 1 m; the return leg is −1 m).
pub const LEG_M: f64 = 1.0;
/// Cruise speed, m/s.
pub const SPEED_M_S: f64 = 0.1;
/// Acceleration, m/s².
pub const ACCEL_M_S2: f64 = 0.2;
/// Hold at the end of each leg, s.
pub const HOLD_S: f64 = 3.0;

/// Wheel names in the kinematics' order, for the log.
pub const WHEELS: [&str; 4] = ["FL", "FR", "BL", "BR"];

/// One motor: its channel, controller and drive.
struct Motor<O, S: CountSource> {
    channel: MotorChannel<O, S>,
    ctl: Controller,
    drive: Drive<f32>,
}

impl<O: MotorOutput, S: CountSource> Motor<O, S> {
    /// One period of this motor towards `r`.
    #[inline]
    fn step(&mut self, r: &Reference, rad_per_count: f32) -> MotorResult<O, S> {
        let (ctl, drive) = (&mut self.ctl, &mut self.drive);
        self.channel.step(|measured| {
            ctl.step_counts(r.counts, r.frac, measured, rad_per_count, drive)
                .applied_v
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
    kinematics: Mecanum,
    counts_per_rad: f64,
    rad_per_count: f32,
    /// The forward and the return leg.
    legs: [BodyMove; 2],
    /// Index of the current leg in `legs`.
    leg: usize,
    /// Motor angles at the start of the current leg, rad.
    base_rad: [f64; 4],
    /// Samples since the start of the current leg.
    leg_tick: u32,
    references: [Reference; 4],
}

/// SP-H with `SmithConfig::paper_exact()` and the drive of eq. 38
/// ([`InBand::HoldLoad`], ±8.7 V), as the QEMU firmware builds it.
fn controller() -> sph_core::Result<(Controller, Drive<f32>)> {
    let config = SmithConfig::paper_exact();
    let ctl = Controller::new(&config)?;
    let drive = Drive::new(
        Some(FrictionParams::paper(InBand::HoldLoad)),
        config.output_limit_v,
    )?;
    Ok((ctl, drive))
}

/// `⌊x⌋` for `|x| < 2⁶³` without libm.
fn floor_i64(x: f64) -> i64 {
    let t = x as i64;
    if (t as f64) > x {
        t - 1
    } else {
        t
    }
}

impl<O: MotorOutput, S: CountSource> Robot<O, S> {
    /// The robot on its four channels (FL, FR, BL, BR) with the paper's
    /// encoder (4 counts per motor turn) and chassis, at rest at the
    /// channels' present counts (taken as 0).
    ///
    /// # Errors
    /// A controller or trajectory parameter sph-core refuses, or a bridge
    /// supply (`supply_v`) below the controller's output limit: the bridge
    /// would saturate first and the models would be fed voltages the motor
    /// never saw.
    pub fn new(channels: [MotorChannel<O, S>; 4]) -> sph_core::Result<Self> {
        let [c0, c1, c2, c3] = channels;
        let limit_v = SmithConfig::paper_exact().output_limit_v;
        let motor = |channel: MotorChannel<O, S>| -> sph_core::Result<Motor<O, S>> {
            let supply_v = channel.output().scale().supply_v() as f64;
            if supply_v < limit_v {
                return Err(Error::new("supply_v", Reason::OutOfRange, supply_v));
            }
            let (ctl, drive) = controller()?;
            Ok(Motor {
                channel,
                ctl,
                drive,
            })
        };
        let encoder = Encoder::paper();
        Ok(Robot {
            motors: [motor(c0)?, motor(c1)?, motor(c2)?, motor(c3)?],
            kinematics: Mecanum::paper(),
            counts_per_rad: 1.0 / encoder.rad_per_count(),
            rad_per_count: encoder.rad_per_count() as f32,
            legs: [
                BodyMove::straight(LEG_M, 0.0, SPEED_M_S, ACCEL_M_S2, HOLD_S)?,
                BodyMove::straight(-LEG_M, 0.0, SPEED_M_S, ACCEL_M_S2, HOLD_S)?,
            ],
            leg: 0,
            base_rad: [0.0; 4],
            leg_tick: 0,
            references: [Reference {
                counts: 0,
                frac: 0.0,
            }; 4],
        })
    }

    /// Advances the trajectory by one sample and forms the four references.
    fn advance_reference(&mut self) {
        let mut leg = self.legs[self.leg];
        let mut t_s = self.leg_tick as f64 * TS_S;
        if t_s > leg.total_s() {
            let end = leg.motor_angles_rad(&self.kinematics, leg.total_s());
            for (b, e) in self.base_rad.iter_mut().zip(end) {
                *b += e;
            }
            self.leg = 1 - self.leg;
            leg = self.legs[self.leg];
            self.leg_tick = 0;
            t_s = 0.0;
        }
        self.leg_tick += 1;
        let angles = leg.motor_angles_rad(&self.kinematics, t_s);
        for ((r, a), b) in self.references.iter_mut().zip(angles).zip(self.base_rad) {
            let q = (b + a) * self.counts_per_rad;
            let counts = floor_i64(q);
            *r = Reference {
                counts,
                frac: (q - counts as f64) as f32,
            };
        }
    }

    /// One 25 ms period for all four motors: the next reference, then per
    /// motor: read its counter, SP-H's count-based step (input guard, law,
    /// eq. 38, saturation), write its bridge. A motor whose channel fails
    /// is at its zero output (see [`MotorChannel::step`]); the others run.
    pub fn tick(&mut self) -> [MotorResult<O, S>; 4] {
        self.advance_reference();
        let rpc = self.rad_per_count;
        let [r0, r1, r2, r3] = self.references;
        let [m0, m1, m2, m3] = &mut self.motors;
        [
            m0.step(&r0, rpc),
            m1.step(&r1, rpc),
            m2.step(&r2, rpc),
            m3.step(&r3, rpc),
        ]
    }

    /// The references of the last period (FL, FR, BL, BR).
    pub fn references(&self) -> &[Reference; 4] {
        &self.references
    }

    /// Fault status of each motor's controller (refused samples: NaN or
    /// encoder jumps).
    pub fn faults(&self) -> [FaultStatus; 4] {
        self.motors.each_ref().map(|m| m.ctl.fault_status())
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
