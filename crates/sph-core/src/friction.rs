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
    }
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
}

impl FrictionParams {
    /// The paper's values with the given in-band rule.
    pub fn paper(in_band: InBand) -> Self {
        FrictionParams {
            min_v: 0.9,
            coulomb_v: 0.2898,
            band_rad: core::f64::consts::PI,
            in_band,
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
}

impl<T: Real> FrictionCompensator<T> {
    /// Validated: all three values finite and ≥ 0 (host).
    pub fn new(params: FrictionParams) -> Result<Self> {
        Self::from_coeffs(FrictionCoeffs::design(&params)?)
    }

    /// From run-time coefficients (checked: finite and ≥ 0).
    pub fn from_coeffs(c: FrictionCoeffs<T>) -> Result<Self> {
        c.check()?;
        Ok(FrictionCompensator { c, last_v: T::ZERO })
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
        self.compensate_holding(command_v, error_rad, disturbance_v)
            .0
    }

    /// [`compensate`](Self::compensate), and whether the output holds the
    /// load ([`InBand::HoldLoad`] inside the band).
    #[inline]
    pub fn compensate_holding(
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
                InBand::HoldLoad => (-disturbance_v, true),
            }
        } else if command_v == T::ZERO {
            // sign(0) = 0.
            (T::ZERO, false)
        } else {
            // `V_f^min·sign(V_r)` or `V_r + V_f^K·sign(V_r)`: the larger
            // magnitude, with the sign of V_r (`V_r + V_f^K·sign(V_r)` is
            // exactly `sign(V_r)·(|V_r| + V_f^K)`).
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

    /// Clears the held voltage.
    pub fn reset(&mut self) {
        self.last_v = T::ZERO;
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
        assert_eq!(InBand::NAMES, ["zero", "hold-last", "hold-load"]);
        assert_eq!(InBand::default(), InBand::HoldLoad);
        for r in InBand::ALL {
            assert_eq!(r.as_str().parse::<InBand>(), Ok(r));
        }
        assert!("hold".parse::<InBand>().is_err());
    }
}
