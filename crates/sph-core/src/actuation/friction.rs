//! The friction compensator of eq. 38 (`V_r` the command, `e = θ* − θ` the
//! raw error):
//!
//! | condition | `V_c` |
//! |---|---|
//! | `|e| ≤ e_min` | in-band rule ([`InBand`]) |
//! | `|e| > e_min`, `|V_r| + V_f^K ≤ V_f^min` | `V_f^min·sign(V_r)` |
//! | otherwise | `V_r + V_f^K·sign(V_r)` |
//!
//! [`Drive`](crate::Drive) composes it with saturation.
//!
//! **Held by stiction.** The compensator counts the samples since the
//! encoder's last edge (the measured increment of [`ActuatorInput`] was not
//! zero). Outside the band eq. 38 drives the motor with at least `V_f^min`;
//! under the slowest of those commands, `V_f^min − V_f^K` on its linear part,
//! the model moves the motor one encoder count from rest after
//! [`FrictionParams::rest_samples`] samples at most (the model delay
//! included; [`rest_samples_for`]). A motor without an edge for that long
//! while outside the band is held.
//!
//! [`InBand::HoldLoadPulse`] applies the argument for holding `−d̂` just
//! *outside* the band too. On a Mecanum chassis three stuck wheels hold the
//! fourth: a wheel can stop a fraction of a pulse outside its band with the
//! chassis at rest. Its plant is then frozen, and driven by `V_r` its loop
//! ramps (about 1.5 V/s at 3 pulses) while `d̂` soaks up the static friction
//! of the other wheels; the chassis breaks free only when this one wheel
//! overcomes them, and the voltage stored by then — in `d̂` and in the
//! models, released only after the delay — throws the chassis 3–5 pulses
//! past, knocking another wheel out of its band (a stick-slip cycle of about
//! 1 s). So, once held outside the band, the rule holds `−d̂` and drives the
//! models with it (nothing ramps), and breaks the stiction with one-sample
//! pulses `−d̂ + sign(e)·V_p` every [`PULSE_PERIOD_SAMPLES`] samples:
//! `V_p = V_f^min` first, [`PULSE_STEP_V`] more after each pulse that moved
//! nothing (at most [`PULSE_MAX_MIN_V`]`·V_f^min`), back to `V_f^min` at the
//! next edge. A pulse's effect is bounded by its height times `Ts` whatever
//! the delay (the delay only shifts it), and the ladder breaks the chassis
//! at most one step above its threshold, so it moves about a pulse at a
//! time. The pulse is not fed to the models (stiction takes most of it, like
//! the Coulomb offset of the third row). docs/in-band-rules.md.
//!
//! **Stall.** A motor outside the band that gets no edge through
//! [`STALL_STRAIN_SAMPLES`] samples of strain — samples at saturation with
//! the reference standing still, or pulses at the top of the ladder — is
//! blocked: the compensator gives up. Until the next edge (or a
//! reset) it outputs, outside the band, the held load limited to the
//! break-away voltage, `clamp(−d̂, ±V_f^min)`, and drives the models with it
//! (an equilibrium: nothing ramps), and
//! [`Drive::fault_status`](crate::Drive::fault_status) reports
//! [`FaultKind::Stall`](crate::FaultKind::Stall). Should the reference come
//! to the blocked motor, the band's rule applies there.

use crate::actuation::actuator::{Actuation, ActuatorInput};
use crate::actuation::saturation::Saturation;
use crate::error::{non_negative, rt, Error, Reason, Result};
use crate::plant::Plant;
use crate::real::Real;
use crate::registry;

registry! {
    /// What the compensator outputs inside the error band `|e| ≤ e_min`
    /// (docs/in-band-rules.md).
    #[derive(Default)]
    pub enum InBand as "in_band" {
        /// Zero: sp-pid (ref. \[12\]).
        Zero => "zero",
        /// Hold the last output `V_c(t − Ts)`: eq. 38 as printed (the new
        /// scheme). Hunts with stiction on the net voltage.
        HoldLast => "hold-last",
        /// Hold the load-equivalent voltage `−d̂` from the scheme's disturbance
        /// estimate: stops cleanly inside the band, but a motor held by
        /// stiction just outside it ramps.
        HoldLoad => "hold-load",
        /// [`InBand::HoldLoad`] inside the band; outside it, once held by
        /// stiction (no encoder edge for [`FrictionParams::rest_samples`]
        /// samples), hold `−d̂` too and add, every [`PULSE_PERIOD_SAMPLES`]
        /// samples, a one-sample pulse `sign(e)·V_p` toward the reference,
        /// `V_p` starting at `V_f^min` and growing by [`PULSE_STEP_V`] per
        /// pulse that moved nothing (to at most
        /// [`PULSE_MAX_MIN_V`]`·V_f^min`). The models see `−d̂` throughout.
        /// Needs a scheme whose `d̂` is the load (SP-H, SP-F): with `d̂ = 0`
        /// on a slope the motor slides back between pulses. sph's default,
        /// the rule SP-H ships with from the simulator to the firmware.
        #[default]
        HoldLoadPulse => "hold-load-pulse",
    }
}

registry! {
    /// What drives the models in eq. 38's minimum-kick row (outside the
    /// band, `|V_r| + V_f^K ≤ V_f^min`, where the motor gets
    /// `V_f^min·sign(V_r)`); docs/model-inputs.md.
    #[derive(Default)]
    pub enum KickModelInput as "kick_model_input" {
        /// The command `V_r` (sph's default: measured better, the kick is
        /// mostly taken by stiction).
        #[default]
        Command => "command",
        /// What reaches the plant's linear part once it moves:
        /// `V_c − V_f^K·sign(V_c)` (`±(V_f^min − V_f^K)`).
        Plant => "plant",
    }
}

/// Samples between two pulses of [`InBand::HoldLoadPulse`] (one pulse, then
/// the hold: long enough for the pulse to pass the delay and show in the
/// counts).
pub const PULSE_PERIOD_SAMPLES: u16 = 5;
/// Growth of the pulse height per pulse that moved nothing, V (0.15 V walks
/// a wheel in too slowly for the envelope's 3 s hold: docs/envelope.md).
pub const PULSE_STEP_V: f64 = 0.3;
/// The pulse height grows to at most this many times `V_f^min` (9 V with the
/// paper's 0.9 V: beyond the 8.7 V saturation).
pub const PULSE_MAX_MIN_V: f64 = 10.0;
/// Samples of strain (at saturation, or pulses at the top of the ladder)
/// without an encoder edge after which the motor is stalled. Under
/// [`InBand::HoldLoadPulse`] against a blocked wheel: at most 8 saturated
/// one-sample pulses, 0.2 s of saturated voltage at the paper's 25 ms.
pub const STALL_STRAIN_SAMPLES: u8 = 8;
/// [`FrictionParams::rest_samples`] of the paper's robot: its model, 25 ms
/// sampling, 4 counts per motor revolution, `V_f^min − V_f^K = 0.61 V`
/// ([`rest_samples_for`] gives it).
pub const PAPER_REST_SAMPLES: u16 = 5;

/// The samples without an encoder edge after which a motor outside the band
/// is held by stiction: the samples the model `plant` (its delay included),
/// started from rest under the slowest voltage eq. 38 applies outside the
/// band — `V_f^min − V_f^K` on the linear part — needs to move one count of
/// `rad_per_count` rad, rounded up (at least 1). Any motor driven outside
/// the band that moves at all shows an edge by then. Host.
///
/// With `min_v ≤ coulomb_v` the model predicts no motion under the minimum
/// kick: `u16::MAX` (a motor is not judged held by time).
///
/// # Errors
/// `rad_per_count` or `ts_s` not finite and > 0, `min_v` or `coulomb_v`
/// not finite; a plant with `A ≤ 0` ([`Reason::OutOfRange`]).
pub fn rest_samples_for(
    plant: &Plant,
    ts_s: f64,
    rad_per_count: f64,
    min_v: f64,
    coulomb_v: f64,
) -> Result<u16> {
    let count = crate::error::positive("rad_per_count", rad_per_count)?;
    let ts = crate::error::positive("ts_s", ts_s)?;
    let u = crate::error::finite("min_v", min_v)? - crate::error::finite("coulomb_v", coulomb_v)?;
    if u <= 0.0 {
        return Ok(u16::MAX);
    }
    if !(plant.a > 0.0 && plant.b >= 0.0 && plant.delay_s >= 0.0) {
        return Err(Error::new("a", Reason::OutOfRange, plant.a));
    }
    // θ(t) = (A·u/B)·(t − (1 − e^(−Bt))/B) after the delay (A·u·t²/2 for
    // B = 0): increasing, so bisect for θ(t) = one count.
    let theta = |t: f64| {
        if plant.b > 0.0 {
            plant.a * u / plant.b * (t - (1.0 - libm::exp(-plant.b * t)) / plant.b)
        } else {
            0.5 * plant.a * u * t * t
        }
    };
    let mut hi = ts;
    while theta(hi) < count {
        hi *= 2.0;
        if hi > 1e6 {
            return Err(Error::new("rad_per_count", Reason::OutOfRange, count));
        }
    }
    let mut lo = 0.0;
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if theta(mid) < count {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let samples = libm::ceil((plant.delay_s + hi) / ts);
    Ok(if samples >= f64::from(u16::MAX) {
        u16::MAX
    } else {
        (samples as u16).max(1)
    })
}

/// Friction compensator parameters (eq. 38).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct FrictionParams {
    /// Minimum kick `V_f^min`, V (paper: 0.9).
    pub min_v: f64,
    /// Coulomb equivalent `V_f^K`, V (paper: 0.2898).
    pub coulomb_v: f64,
    /// Error band `e_min`, rad (paper: 2 pulses = π rad at the motor).
    pub band_rad: f64,
    /// In-band rule.
    pub in_band: InBand,
    /// What the models get in the minimum-kick row.
    pub kick_model_input: KickModelInput,
    /// Samples without an encoder edge after which a motor outside the band
    /// is held by stiction (≥ 1; [`rest_samples_for`] from the model and
    /// the encoder; paper: [`PAPER_REST_SAMPLES`]).
    pub rest_samples: u16,
}

impl FrictionParams {
    /// The paper's values with the given in-band rule.
    pub fn paper(in_band: InBand) -> Self {
        FrictionParams {
            min_v: 0.9,
            coulomb_v: 0.2898,
            band_rad: core::f64::consts::PI,
            in_band,
            kick_model_input: KickModelInput::Command,
            rest_samples: PAPER_REST_SAMPLES,
        }
    }

    /// These parameters with [`rest_samples`](Self::rest_samples) from the
    /// model `plant`, sampled every `ts_s` s, and an encoder of
    /// `rad_per_count` rad per count ([`rest_samples_for`]). Host.
    pub fn with_encoder(mut self, plant: &Plant, ts_s: f64, rad_per_count: f64) -> Result<Self> {
        self.rest_samples =
            rest_samples_for(plant, ts_s, rad_per_count, self.min_v, self.coulomb_v)?;
        Ok(self)
    }
}

/// Run-time coefficients of the friction compensator (eq. 38).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct FrictionCoeffs<T> {
    /// Minimum kick `V_f^min`, V (≥ 0).
    pub min_v: T,
    /// Coulomb equivalent `V_f^K`, V (≥ 0).
    pub coulomb_v: T,
    /// Error band `e_min`, rad (≥ 0).
    pub band_rad: T,
    /// In-band rule.
    pub in_band: InBand,
    /// What the models get in the minimum-kick row.
    pub kick_model_input: KickModelInput,
    /// Samples without an encoder edge after which a motor outside the band
    /// is held (≥ 1).
    pub rest_samples: u16,
}

impl<T: Real> FrictionCoeffs<T> {
    /// `params` in the run-time type (host), validated: all three values
    /// finite and ≥ 0, `rest_samples` ≥ 1.
    pub fn design(params: &FrictionParams) -> Result<Self> {
        let c = FrictionCoeffs {
            min_v: T::of(non_negative("min_v", params.min_v)?),
            coulomb_v: T::of(non_negative("coulomb_v", params.coulomb_v)?),
            band_rad: T::of(non_negative("band_rad", params.band_rad)?),
            in_band: params.in_band,
            kick_model_input: params.kick_model_input,
            rest_samples: params.rest_samples,
        };
        c.check()?;
        Ok(c)
    }

    /// Checks a record built elsewhere: all three values finite and ≥ 0,
    /// `rest_samples` ≥ 1.
    pub(crate) fn check(&self) -> Result<()> {
        rt::non_negative("min_v", self.min_v)?;
        rt::non_negative("coulomb_v", self.coulomb_v)?;
        rt::non_negative("band_rad", self.band_rad)?;
        if self.rest_samples == 0 {
            return Err(Error::new("rest_samples", Reason::OutOfRange, 0.0));
        }
        Ok(())
    }
}

/// The friction compensator of eq. 38.
#[derive(Debug, Clone, Copy)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct FrictionCompensator<T> {
    c: FrictionCoeffs<T>,
    last_v: T,
    /// Pulses since the last edge ([`InBand::HoldLoadPulse`]).
    pulses: u8,
    /// Samples of strain since the last edge (saturating).
    strain: u8,
}

impl<T: Real> FrictionCompensator<T> {
    /// Validated: all three values finite and ≥ 0 (host).
    pub fn new(params: FrictionParams) -> Result<Self> {
        Self::from_coeffs(FrictionCoeffs::design(&params)?)
    }

    /// From run-time coefficients (checked: finite and ≥ 0, `rest_samples`
    /// ≥ 1).
    pub fn from_coeffs(c: FrictionCoeffs<T>) -> Result<Self> {
        c.check()?;
        Ok(Self::of_checked(c))
    }

    /// From coefficients already checked, at rest.
    pub(crate) const fn of_checked(c: FrictionCoeffs<T>) -> Self {
        FrictionCompensator {
            c,
            last_v: T::ZERO,
            pulses: 0,
            strain: 0,
        }
    }

    /// The run-time coefficients.
    pub fn coeffs(&self) -> FrictionCoeffs<T> {
        self.c
    }

    /// The parameters (the run-time values in `f64`: exact for `T = f64`).
    pub fn params(&self) -> FrictionParams {
        FrictionParams {
            min_v: self.c.min_v.to_f64(),
            coulomb_v: self.c.coulomb_v.to_f64(),
            band_rad: self.c.band_rad.to_f64(),
            in_band: self.c.in_band,
            kick_model_input: self.c.kick_model_input,
            rest_samples: self.c.rest_samples,
        }
    }

    /// True if `error_rad` is inside the band `|e| ≤ e_min`.
    #[inline]
    pub fn in_band(&self, error_rad: T) -> bool {
        error_rad.abs_val() <= self.c.band_rad
    }

    /// True while the motor is stalled (see the module docs): the output is
    /// limited to `clamp(−d̂, ±V_f^min)` until the next edge or a reset.
    #[inline]
    pub fn stalled(&self) -> bool {
        self.strain >= STALL_STRAIN_SAMPLES
    }

    /// `V_c` for command `command_v` (V), raw error `error_rad`, and the
    /// scheme's disturbance estimate `disturbance_v` (V), the motor having
    /// moved (an encoder edge this sample): eq. 38 with the in-band rule,
    /// never at rest. [`compensate_sample`](Self::compensate_sample) tells
    /// it the measured increment.
    #[inline]
    pub fn compensate(&mut self, command_v: T, error_rad: T, disturbance_v: T) -> T {
        self.compensate_sample(ActuatorInput {
            command_v,
            error_rad,
            disturbance_estimate_v: disturbance_v,
            reference_increment_rad: T::ZERO,
            samples_without_edge: 0,
        })
        .compensated_v
    }

    /// One sample without saturation ([`Drive`](crate::Drive) adds it, and
    /// counts its samples as strain; here only the ladder's top strains the
    /// motor): `compensated_v = applied_v = V_c`, and `linear_v` what the
    /// models must be driven by (docs/model-inputs.md) — the held `−d̂`
    /// while a load-holding rule holds (under a pulse too); otherwise
    /// `V_c − (V_c − V_r)`, the command (in the minimum-kick row too,
    /// unless [`KickModelInput::Plant`] asks for `V_c − V_f^K·sign(V_c)`,
    /// which was measured worse). With saturation the models see
    /// `sat(V_c) − (V_c − V_r)`: the command, minus what saturation removed.
    pub fn compensate_sample(&mut self, input: ActuatorInput<T>) -> Actuation<T> {
        self.step(
            input,
            Saturation {
                limit_v: T::INFINITY,
            },
        )
    }

    /// One sample through the saturation `sat`: applied, linear-equivalent
    /// and compensated voltage. Outside the band, once the motor is held (no
    /// edge for `rest_samples` samples), the rare arms — the pulse rule, the
    /// strain count, the stall — run out of line
    /// ([`held_outside`](Self::held_outside)).
    ///
    /// The ladder and the strain count only at rest (`rest_samples` or more
    /// samples without an edge), so they restart at every sample fewer than
    /// `rest_samples` after the last edge: the same as restarting at the
    /// edge, and no test on the common path.
    #[inline(always)]
    pub(crate) fn step(&mut self, input: ActuatorInput<T>, sat: Saturation<T>) -> Actuation<T> {
        let quiet = input.samples_without_edge;
        let c = &self.c;
        let in_band = self.in_band(input.error_rad);
        // `(V_c, m)`: the models see `sat(V_c) − m`.
        let (v, m) = if quiet < c.rest_samples {
            self.pulses = 0;
            self.strain = 0;
            if in_band {
                self.in_band_row(input)
            } else {
                self.eq38_row(input.command_v)
            }
        } else if in_band {
            self.in_band_row(input)
        } else {
            return self.held_outside(
                input.command_v,
                input.error_rad,
                input.reference_increment_rad,
                quiet,
                -input.disturbance_estimate_v,
                sat.limit_v,
            );
        };
        self.last_v = v;
        let vs = sat.apply(v);
        Actuation {
            applied_v: vs,
            linear_v: vs - m,
            compensated_v: v,
        }
    }

    /// The in-band rule: `(V_c, V_c − model input)`.
    #[inline(always)]
    fn in_band_row(&self, input: ActuatorInput<T>) -> (T, T) {
        match self.c.in_band {
            InBand::Zero => (T::ZERO, -input.command_v),
            InBand::HoldLast => (self.last_v, self.last_v - input.command_v),
            InBand::HoldLoad | InBand::HoldLoadPulse => (-input.disturbance_estimate_v, T::ZERO),
        }
    }

    /// Eq. 38's two rows outside the band: `(V_c, V_c − model input)`.
    /// `V_f^min·sign(V_r)` or `V_r + V_f^K·sign(V_r)`, the larger magnitude
    /// with the sign of V_r (`V_r + V_f^K·sign(V_r)` is exactly
    /// `sign(V_r)·(|V_r| + V_f^K)`); sign(0) = 0.
    #[inline(always)]
    fn eq38_row(&self, command_v: T) -> (T, T) {
        let c = &self.c;
        let kicked = command_v.abs_val() + c.coulomb_v;
        if kicked <= c.min_v {
            return self.kick_row(command_v);
        }
        // The Coulomb row (NaN stays NaN: `kicked` is NaN).
        let v = if command_v.is_positive_bits() {
            kicked
        } else if command_v.is_negative_bits() {
            -kicked
        } else {
            return (T::ZERO, T::ZERO);
        };
        (v, v - command_v)
    }

    /// The minimum-kick row, `|V_r| + V_f^K ≤ V_f^min`.
    #[inline(always)]
    fn kick_row(&self, command_v: T) -> (T, T) {
        let c = &self.c;
        let v = if command_v < T::ZERO {
            -c.min_v
        } else if command_v == T::ZERO {
            return (T::ZERO, T::ZERO);
        } else {
            c.min_v
        };
        if c.kick_model_input == KickModelInput::Plant {
            // The models see `V_c − V_f^K·sign(V_c)`.
            return (v, c.coulomb_v * v.signum0());
        }
        (v, v - command_v)
    }

    /// Outside the band, no edge for `rest_samples` samples: stalled, the
    /// limited load; while the reference stands still under
    /// [`InBand::HoldLoadPulse`] (held by stiction), `−d̂`, and on schedule
    /// a pulse on top; otherwise eq. 38's rows. A sample at saturation with
    /// the reference standing still, or a pulse at the top of the ladder,
    /// is one more sample of strain. Out of line: the common path stays
    /// short.
    #[inline(never)]
    #[cold]
    fn held_outside(
        &mut self,
        command_v: T,
        error_rad: T,
        reference_increment_rad: T,
        quiet: u16,
        held: T,
        limit_v: T,
    ) -> Actuation<T> {
        let sat = Saturation { limit_v };
        let plain = |v: T, m: T| {
            let vs = sat.apply(v);
            Actuation {
                applied_v: vs,
                linear_v: vs - m,
                compensated_v: v,
            }
        };
        let a = if self.strain >= STALL_STRAIN_SAMPLES {
            plain(held.clamp_sym(self.c.min_v), T::ZERO)
        } else if self.c.in_band != InBand::HoldLoadPulse || reference_increment_rad != T::ZERO {
            let (v, m) = self.eq38_row(command_v);
            plain(v, m)
        } else {
            let due = u32::from(self.c.rest_samples)
                + u32::from(PULSE_PERIOD_SAMPLES) * u32::from(self.pulses);
            if u32::from(quiet) < due {
                plain(held, T::ZERO)
            } else {
                let min_v = self.c.min_v;
                let cap = T::of(PULSE_MAX_MIN_V) * min_v;
                let p = min_v + T::of(PULSE_STEP_V) * T::of_i32(i32::from(self.pulses));
                self.pulses = self.pulses.saturating_add(1);
                let (p, top) = if p >= cap { (cap, true) } else { (p, false) };
                let v = held + p * error_rad.signum0();
                if top {
                    self.strain += 1;
                }
                // The models see the held load, not the pulse.
                Actuation {
                    applied_v: sat.apply(v),
                    linear_v: sat.apply(held),
                    compensated_v: v,
                }
            }
        };
        if a.applied_v != a.compensated_v
            && self.strain < STALL_STRAIN_SAMPLES
            && reference_increment_rad == T::ZERO
        {
            // At saturation, the reference standing still (while it moves
            // the loop saturates as the trajectory asks).
            self.strain += 1;
        }
        self.last_v = a.compensated_v;
        a
    }

    /// Clears the held voltage, the ladder and a stall.
    pub fn reset(&mut self) {
        self.last_v = T::ZERO;
        self.pulses = 0;
        self.strain = 0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fc(in_band: InBand) -> FrictionCompensator<f64> {
        FrictionCompensator::new(FrictionParams::paper(in_band)).unwrap()
    }

    #[test]
    fn eq_38_rows() {
        let mut c = fc(InBand::HoldLast);
        // Outside the band, small command: the minimum kick.
        assert_eq!(c.compensate(0.3, 10.0, 0.0), 0.9);
        assert_eq!(c.compensate(-0.3, -10.0, 0.0), -0.9);
        // Outside the band, large command: Coulomb offset added.
        assert!((c.compensate(2.0, 10.0, 0.0) - 2.2898).abs() < 1e-15);
        // Inside the band: hold the last.
        assert!((c.compensate(0.01, 1.0, 0.0) - 2.2898).abs() < 1e-15);
        let mut z = fc(InBand::Zero);
        z.compensate(2.0, 10.0, 0.0);
        assert_eq!(z.compensate(2.0, 1.0, 0.0), 0.0);
        let mut l = fc(InBand::HoldLoad);
        assert_eq!(l.compensate(2.0, 1.0, -1.31), 1.31);
        // sign(0) = 0: a zero command outside the band gives zero.
        assert_eq!(l.compensate(0.0, 10.0, 0.0), 0.0);
    }

    #[test]
    fn in_band_names() {
        assert_eq!(
            InBand::NAMES,
            ["zero", "hold-last", "hold-load", "hold-load-pulse"]
        );
        assert_eq!(InBand::default(), InBand::HoldLoadPulse);
        for r in InBand::ALL {
            assert_eq!(r.as_str().parse::<InBand>(), Ok(r));
        }
        assert!("hold".parse::<InBand>().is_err());
        assert_eq!(KickModelInput::NAMES, ["command", "plant"]);
        assert_eq!(KickModelInput::default(), KickModelInput::Command);
        assert_eq!("plant".parse(), Ok(KickModelInput::Plant));
    }

    /// The rest time against an independent truth: the exact discrete
    /// simulation of the plant (first-order velocity, its delay in whole
    /// and fractional samples, fine Euler steps) under `V_f^min − V_f^K`
    /// from rest, read once per sample, until one count shows.
    #[test]
    fn rest_samples_are_the_model_time_to_one_count() {
        let plant = Plant::paper();
        let ts = 0.025;
        let first_edge = |count: f64| {
            let u = 0.9 - 0.2898;
            let dt = 1e-6;
            let (mut th, mut om, mut t) = (0.0f64, 0.0f64, 0.0f64);
            let mut k = 0u32;
            loop {
                k += 1;
                let end = f64::from(k) * ts;
                while t < end {
                    let v = if t >= plant.delay_s { u } else { 0.0 };
                    om += (plant.a * v - plant.b * om) * dt;
                    th += om * dt;
                    t += dt;
                }
                if th >= count {
                    return k;
                }
            }
        };
        for cpt in [4u32, 16, 1024] {
            let count = 2.0 * core::f64::consts::PI / f64::from(cpt);
            let n = rest_samples_for(&plant, ts, count, 0.9, 0.2898).unwrap();
            assert_eq!(u32::from(n), first_edge(count), "{cpt} counts");
        }
        assert_eq!(
            rest_samples_for(&plant, ts, core::f64::consts::FRAC_PI_2, 0.9, 0.2898),
            Ok(PAPER_REST_SAMPLES)
        );
        assert_eq!(rest_samples_for(&plant, ts, 1.0, 0.2, 0.3), Ok(u16::MAX));
        let e = rest_samples_for(&plant, ts, 1.0, f64::NAN, 0.3).unwrap_err();
        assert_eq!(e.param, "min_v");
        let e = rest_samples_for(&plant, ts, 0.0, 0.9, 0.3).unwrap_err();
        assert_eq!(e.param, "rad_per_count");
        let bad = FrictionParams {
            rest_samples: 0,
            ..FrictionParams::paper(InBand::HoldLoadPulse)
        };
        let e = FrictionCompensator::<f32>::new(bad).unwrap_err();
        assert_eq!((e.param, e.reason), ("rest_samples", Reason::OutOfRange));
    }
}
