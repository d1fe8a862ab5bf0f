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
//! [`InBand::HoldLoadPulse`] applies the argument for holding `−d̂` just
//! *outside* the band too. On a Mecanum chassis three stuck wheels hold the
//! fourth: a wheel can stop a fraction of a pulse outside its band with the
//! chassis at rest. Its plant is then frozen, and driven by `V_r` its loop
//! ramps (about 1.5 V/s at 3 pulses) while `d̂` soaks up the static friction
//! of the other wheels; the chassis breaks free only when this one wheel
//! overcomes them, and the voltage stored by then — in `d̂` and in the
//! models, released only after the delay — throws the chassis 3–5 pulses
//! past, knocking another wheel out of its band (a stick-slip cycle of about
//! 1 s). So, once the error has not changed for [`PULSE_REST_SAMPLES`]
//! samples outside the band, the rule holds `−d̂` and drives the models with
//! it (nothing ramps), and breaks the stiction with one-sample pulses
//! `−d̂ + sign(e)·V_p` every [`PULSE_PERIOD_SAMPLES`] samples: `V_p = V_f^min`
//! first, [`PULSE_STEP_V`] more after each pulse that moved nothing (at most
//! [`PULSE_MAX_MIN_V`]`·V_f^min`), back to `V_f^min` as soon as the error
//! changes. A pulse's effect is bounded by its height times `Ts` whatever
//! the delay (the delay only shifts it), and the ladder breaks the chassis
//! at most one step above its threshold, so it moves about a pulse at a
//! time. The pulse is not fed to the models (stiction takes most of it, like
//! the Coulomb offset of the third row). docs/in-band-rules.md.

use crate::error::{non_negative, rt, Result};
use crate::real::Real;
use crate::registry::registry;

registry! {
    /// What the compensator outputs inside the error band `|e| ≤ e_min`
    /// (docs/in-band-rules.md).
    #[derive(Default)]
    pub enum InBand as "in_band" {
        /// Zero: the earlier scheme of ref. \[12\].
        Zero => "zero",
        /// Hold the last output `V_c(t − Ts)`: eq. 38 as printed (the new
        /// scheme). Hunts with stiction on the net voltage.
        HoldLast => "hold-last",
        /// Hold the load-equivalent voltage `−d̂` from the scheme's disturbance
        /// estimate: stops cleanly (sph's default).
        #[default]
        HoldLoad => "hold-load",
        /// [`InBand::HoldLoad`] inside the band; outside it, once the error
        /// has not changed for [`PULSE_REST_SAMPLES`] samples (held by
        /// stiction), hold `−d̂` too and add, every [`PULSE_PERIOD_SAMPLES`]
        /// samples, a one-sample pulse `sign(e)·V_p` toward the reference,
        /// `V_p` starting at `V_f^min` and growing by [`PULSE_STEP_V`] per
        /// pulse that moved nothing (to at most
        /// [`PULSE_MAX_MIN_V`]`·V_f^min`). The models see `−d̂` throughout.
        /// Needs a scheme whose `d̂` is the load (SP-H, SP-F): with `d̂ = 0`
        /// on a slope the motor slides back between pulses.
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

/// Samples of unchanged error after which [`InBand::HoldLoadPulse`] treats
/// a motor outside the band as held by stiction.
pub const PULSE_REST_SAMPLES: u16 = 2;
/// Samples between two pulses of [`InBand::HoldLoadPulse`] (one pulse, then
/// the hold: long enough for the pulse to pass the delay and show in the
/// counts).
pub const PULSE_PERIOD_SAMPLES: u16 = 5;
/// Growth of the pulse height per pulse that moved nothing, V.
pub const PULSE_STEP_V: f64 = 0.15;
/// The pulse height grows to at most this many times `V_f^min` (9 V with the
/// paper's 0.9 V: beyond the 8.7 V saturation).
pub const PULSE_MAX_MIN_V: f64 = 10.0;

/// What drives the predictor's models for one output of the compensator
/// (docs/model-inputs.md).
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum ModelDrive<T> {
    /// The output holds the load and nothing is added to it: the models see
    /// what reaches the plant, `sat(V_c)` (= `sat(−d̂)`).
    Applied,
    /// The output holds the load with a pulse on top: the models see the
    /// held voltage `−d̂` (saturated), not the pulse.
    Held(T),
    /// The compensator added this offset to the command on its way to the
    /// plant (V): the models see `sat(V_c)` minus it.
    Offset(T),
}

/// Friction compensator parameters (eq. 38).
#[derive(Debug, Clone, Copy, PartialEq)]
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
        }
    }
}

/// Run-time coefficients of the friction compensator (eq. 38).
#[derive(Debug, Clone, Copy, PartialEq)]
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
}

impl<T: Real> FrictionCoeffs<T> {
    /// `params` in the run-time type (host), validated: all three values
    /// finite and ≥ 0.
    pub fn design(params: &FrictionParams) -> Result<Self> {
        Ok(FrictionCoeffs {
            min_v: T::of(non_negative("min_v", params.min_v)?),
            coulomb_v: T::of(non_negative("coulomb_v", params.coulomb_v)?),
            band_rad: T::of(non_negative("band_rad", params.band_rad)?),
            in_band: params.in_band,
            kick_model_input: params.kick_model_input,
        })
    }

    /// Checks a record built elsewhere: all three values finite and ≥ 0.
    pub(crate) fn check(&self) -> Result<()> {
        rt::non_negative("min_v", self.min_v)?;
        rt::non_negative("coulomb_v", self.coulomb_v)?;
        rt::non_negative("band_rad", self.band_rad)?;
        Ok(())
    }
}

/// The friction compensator of eq. 38.
#[derive(Debug, Clone, Copy)]
pub struct FrictionCompensator<T> {
    c: FrictionCoeffs<T>,
    last_v: T,
    /// Error at the last sample (pulse rule: unchanged = at rest).
    last_error: T,
    /// Samples with an unchanged error: counts to [`PULSE_REST_SAMPLES`],
    /// then cycles through one pulse period (never saturates).
    rest_samples: u16,
    /// Height of the next pulse, V.
    pulse_v: T,
}

impl<T: Real> FrictionCompensator<T> {
    /// Validated: all three values finite and ≥ 0 (host).
    pub fn new(params: FrictionParams) -> Result<Self> {
        Self::from_coeffs(FrictionCoeffs::design(&params)?)
    }

    /// From run-time coefficients (checked: finite and ≥ 0).
    pub fn from_coeffs(c: FrictionCoeffs<T>) -> Result<Self> {
        c.check()?;
        Ok(FrictionCompensator {
            c,
            last_v: T::ZERO,
            last_error: T::ZERO,
            rest_samples: 0,
            pulse_v: c.min_v,
        })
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
        }
    }

    /// True if `error_rad` is inside the band `|e| ≤ e_min`.
    #[inline]
    pub fn in_band(&self, error_rad: T) -> bool {
        error_rad.abs_val() <= self.c.band_rad
    }

    /// `V_c` for command `command_v` (V), raw error `error_rad`, and the
    /// scheme's disturbance estimate `disturbance_v` (V).
    #[inline]
    pub fn compensate(&mut self, command_v: T, error_rad: T, disturbance_v: T) -> T {
        self.compensate_for_models(command_v, error_rad, disturbance_v)
            .0
    }

    /// [`compensate`](Self::compensate), and whether the output holds the
    /// load (then the models see `−d̂`, see [`ModelDrive::Held`]).
    #[inline]
    pub fn compensate_holding(
        &mut self,
        command_v: T,
        error_rad: T,
        disturbance_v: T,
    ) -> (T, bool) {
        let (v, m) = self.compensate_for_models(command_v, error_rad, disturbance_v);
        (v, !matches!(m, ModelDrive::Offset(_)))
    }

    /// Eq. 38's three rows under a rule other than the pulse rule (whose
    /// band holds the load as [`InBand::HoldLoad`]): the output, and whether
    /// it holds the load. Inlined into [`Drive`](crate::Drive)'s step.
    #[inline(always)]
    pub(crate) fn eq38_holding(
        &mut self,
        command_v: T,
        error_rad: T,
        disturbance_v: T,
    ) -> (T, bool) {
        let c = &self.c;
        let (v, holding) = if self.in_band(error_rad) {
            match c.in_band {
                InBand::Zero => (T::ZERO, false),
                InBand::HoldLast => (self.last_v, false),
                InBand::HoldLoad | InBand::HoldLoadPulse => (-disturbance_v, true),
            }
        } else if command_v == T::ZERO {
            // sign(0) = 0.
            (T::ZERO, false)
        } else {
            // `V_f^min·sign(V_r)` or `V_r + V_f^K·sign(V_r)`: the larger
            // magnitude, with the sign of V_r (`V_r + V_f^K·sign(V_r)` is
            // exactly `sign(V_r)·(|V_r| + V_f^K)`). The models get `V_r` in
            // both rows here; in the minimum-kick row
            // [`KickModelInput::Plant`] gives them `V_c − V_f^K·sign(V_c)`
            // instead (`compensate_eq38`; docs/model-inputs.md: measured
            // worse).
            let kicked = command_v.abs_val() + c.coulomb_v;
            let magnitude = if kicked <= c.min_v { c.min_v } else { kicked };
            let v = if command_v < T::ZERO {
                -magnitude
            } else {
                magnitude
            };
            (v, false)
        };
        self.last_v = v;
        (v, holding)
    }

    /// [`compensate`](Self::compensate), and what the models must be driven
    /// by (docs/model-inputs.md): the held `−d̂` while a load-holding rule
    /// holds; otherwise the offset `V_c − V_r` the compensator added, so
    /// that the models see `sat(V_c) − (V_c − V_r)`: the command, minus what
    /// saturation removed (in the minimum-kick row too, unless
    /// [`KickModelInput::Plant`] asks for `V_c − V_f^K·sign(V_c)`, which was
    /// measured worse).
    #[inline]
    pub fn compensate_for_models(
        &mut self,
        command_v: T,
        error_rad: T,
        disturbance_v: T,
    ) -> (T, ModelDrive<T>) {
        if self.pulses() {
            return self.compensate_pulse_rule(command_v, error_rad, disturbance_v);
        }
        self.compensate_eq38(command_v, error_rad, disturbance_v)
    }

    /// Whether the rule is [`InBand::HoldLoadPulse`] (it keeps a rest count
    /// and pulses: [`Drive`](crate::Drive) takes it out of line).
    #[inline(always)]
    pub fn pulses(&self) -> bool {
        self.c.in_band == InBand::HoldLoadPulse
    }

    /// Eq. 38's three rows with the in-band rule, as
    /// [`compensate_holding`](Self::compensate_holding), with the models'
    /// drive.
    #[inline(always)]
    fn compensate_eq38(
        &mut self,
        command_v: T,
        error_rad: T,
        disturbance_v: T,
    ) -> (T, ModelDrive<T>) {
        match self.eq38_holding(command_v, error_rad, disturbance_v) {
            (v, true) => (v, ModelDrive::Applied),
            (v, false) if self.kick_feeds_plant_input(command_v, error_rad) => {
                // The models see `V_c − V_f^K·sign(V_c)`.
                (v, ModelDrive::Offset(self.c.coulomb_v * v.signum0()))
            }
            (v, false) => (v, ModelDrive::Offset(v - command_v)),
        }
    }

    /// Whether the models follow [`ModelDrive`] rather than eq. 38's plain
    /// rows: under [`InBand::HoldLoadPulse`] or
    /// [`KickModelInput::Plant`] (the host's general path in
    /// [`Drive`](crate::Drive)).
    #[inline(always)]
    pub fn needs_model_drive(&self) -> bool {
        self.pulses() || self.c.kick_model_input == KickModelInput::Plant
    }

    /// Under [`KickModelInput::Plant`], whether `command_v` at `error_rad`
    /// falls in the minimum-kick row.
    #[inline(always)]
    fn kick_feeds_plant_input(&self, command_v: T, error_rad: T) -> bool {
        self.c.kick_model_input == KickModelInput::Plant
            && !self.in_band(error_rad)
            && command_v != T::ZERO
            && command_v.abs_val() + self.c.coulomb_v <= self.c.min_v
    }

    /// [`InBand::HoldLoadPulse`]: the rest count, then the held load and
    /// its pulses outside the band once at rest, else eq. 38.
    #[inline(always)]
    fn compensate_pulse_rule(
        &mut self,
        command_v: T,
        error_rad: T,
        disturbance_v: T,
    ) -> (T, ModelDrive<T>) {
        if error_rad == self.last_error {
            self.rest_samples = self.rest_samples.saturating_add(1);
            if self.rest_samples >= PULSE_REST_SAMPLES + PULSE_PERIOD_SAMPLES {
                self.rest_samples = PULSE_REST_SAMPLES;
            }
        } else {
            self.rest_samples = 0;
            self.pulse_v = self.c.min_v;
        }
        self.last_error = error_rad;
        if self.in_band(error_rad) || self.rest_samples < PULSE_REST_SAMPLES {
            return self.compensate_eq38(command_v, error_rad, disturbance_v);
        }
        let held = -disturbance_v;
        let (v, m) = if self.rest_samples == PULSE_REST_SAMPLES {
            let p = self.pulse_v;
            let next = p + T::of(PULSE_STEP_V);
            let cap = T::of(PULSE_MAX_MIN_V) * self.c.min_v;
            self.pulse_v = if next > cap { cap } else { next };
            (held + p * error_rad.signum0(), ModelDrive::Held(held))
        } else {
            (held, ModelDrive::Applied)
        };
        self.last_v = v;
        (v, m)
    }

    /// Clears the held voltage.
    pub fn reset(&mut self) {
        self.last_v = T::ZERO;
        self.last_error = T::ZERO;
        self.rest_samples = 0;
        self.pulse_v = self.c.min_v;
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
        assert_eq!(InBand::default(), InBand::HoldLoad);
        for r in InBand::ALL {
            assert_eq!(r.as_str().parse::<InBand>(), Ok(r));
        }
        assert!("hold".parse::<InBand>().is_err());
        assert_eq!(KickModelInput::NAMES, ["command", "plant"]);
        assert_eq!(KickModelInput::default(), KickModelInput::Command);
        assert_eq!("plant".parse(), Ok(KickModelInput::Plant));
    }
}
