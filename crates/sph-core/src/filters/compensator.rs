//! The SP-H compensator `H(s) = k·s/(1 + λs)` (paper eq. 36) acting on the
//! model error `m = y − ŷ_L`.
//!
//! Zero steady-state error under a step input disturbance needs `H(0) = 0`
//! and `H'(0) = k = Kp·L0 + B0/A0` (eq. 31–35), where `L0`, `A0`, `B0` are
//! the values **inside the predictor**. In the sampled loop the
//! conditions read `H(z=1) = 0` and `dH/dz|₁ = k/Ts` (docs/h-discretisation.md). All three
//! discretisations offered satisfy both exactly; a plain ZOH of H would not
//! (its DC slope is off by `(Ts/λ)/(1 − e^(−Ts/λ))`).
//!
//! Every form is `h[k] = a·h[k−1] + b·Δm[k]`: H is driven by the increment of
//! `m`, which is bounded even when `m` itself ramps.

use crate::error::{positive, rt, Result};
use crate::real::Real;
use crate::registry;

registry! {
    /// How `H(s)` is mapped to `H(z)` (docs/h-discretisation.md).
    #[derive(Default)]
    pub enum HDiscretisation as "h_method" {
        /// Bilinear `s = (2/Ts)(z−1)/(z+1)`: pole `(2λ−Ts)/(2λ+Ts)`.
        #[default]
        Tustin => "tustin",
        /// `s = (1 − z⁻¹)/Ts`: pole `λ/(λ+Ts)`.
        BackwardEuler => "backward-euler",
        /// Pole mapped exactly, `e^(−Ts/λ)`, gain set so `dH/dz|₁ = k/Ts`.
        MatchedPole => "matched-pole",
    }
}

/// `H(s)` design: `k` (V·s/rad) and `λ` (s).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct HDesign {
    /// Numerator gain `k = Kp·L0 + B0/A0`, V·s/rad.
    pub k: f64,
    /// Filter time constant `λ > 0`, s.
    pub lambda_s: f64,
    /// Discretisation.
    pub method: HDiscretisation,
}

/// Run-time coefficients of `H(z)`: `h[k] = a·h[k−1] + b·Δm[k]`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct HCoeffs<T> {
    /// Pole (`|a| < 1`).
    pub a: T,
    /// Gain on the model-error increment, V/rad.
    pub b: T,
}

impl<T: Real> HCoeffs<T> {
    /// Discretises `design` at `ts_s` (host, `f64`). `k` may be any finite
    /// value (it is normally > 0), `λ > 0`.
    pub fn design(design: &HDesign, ts_s: f64) -> Result<Self> {
        let ts = positive("ts_s", ts_s)?;
        let lam = positive("lam", design.lambda_s)?;
        let k = crate::error::finite("k", design.k)?;
        let (a, b) = match design.method {
            HDiscretisation::Tustin => (
                (2.0 * lam - ts) / (2.0 * lam + ts),
                2.0 * k / (2.0 * lam + ts),
            ),
            HDiscretisation::BackwardEuler => (lam / (lam + ts), k / (lam + ts)),
            HDiscretisation::MatchedPole => {
                let p = libm::exp(-ts / lam);
                (p, k * (1.0 - p) / ts)
            }
        };
        Ok(HCoeffs {
            a: T::of(a),
            b: T::of(b),
        })
    }

    /// Checks a record built elsewhere: finite, `|a| < 1`.
    pub(crate) fn check(&self) -> Result<()> {
        rt::stable_pole("h_a", self.a)?;
        rt::finite("h_b", self.b)?;
        Ok(())
    }
}

/// Discrete `H(z)` with its state.
#[derive(Debug, Clone, Copy)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct HFilter<T> {
    c: HCoeffs<T>,
    h: T,
}

impl<T: Real> HFilter<T> {
    /// Discretises `design` at `ts_s` (see [`HCoeffs::design`]).
    pub fn new(design: HDesign, ts_s: f64) -> Result<Self> {
        Self::from_coeffs(HCoeffs::design(&design, ts_s)?)
    }

    /// From run-time coefficients (checked: finite, `|a| < 1`).
    pub fn from_coeffs(c: HCoeffs<T>) -> Result<Self> {
        c.check()?;
        Ok(Self::of_checked(c))
    }

    /// From coefficients already checked, at rest.
    pub(crate) const fn of_checked(c: HCoeffs<T>) -> Self {
        HFilter { c, h: T::ZERO }
    }

    /// The run-time coefficients.
    pub fn coeffs(&self) -> HCoeffs<T> {
        self.c
    }

    /// The discrete coefficients `(a, b)` of `h[k] = a·h[k−1] + b·Δm[k]`.
    pub fn coefficients(&self) -> (T, T) {
        (self.c.a, self.c.b)
    }

    /// Output for a model-error increment `dm_rad`, V.
    #[inline]
    pub fn update(&mut self, dm_rad: T) -> T {
        self.h = self.c.a * self.h + self.c.b * dm_rad;
        self.h
    }

    /// Last output, V.
    pub fn output(&self) -> T {
        self.h
    }

    /// Sets the state (V), for bumpless start-up on a known load.
    pub fn set_output(&mut self, h_v: T) {
        self.h = h_v;
    }

    /// True if the state is finite.
    pub fn is_finite(&self) -> bool {
        self.probe() == T::ZERO
    }

    /// `0` if the state is finite, NaN otherwise (no branch).
    #[inline]
    pub fn probe(&self) -> T {
        self.h.probe()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Under a unit ramp of m (Δm = Ts per sample) every form must settle at
    /// `k` — the discrete statement of `H'(0) = k`.
    #[test]
    fn dc_slope_is_k_for_every_method() {
        let ts = 0.025;
        for method in HDiscretisation::ALL {
            let mut h = HFilter::<f64>::new(
                HDesign {
                    k: 0.015296,
                    lambda_s: 0.05,
                    method,
                },
                ts,
            )
            .unwrap();
            let mut out = 0.0;
            for _ in 0..2000 {
                out = h.update(ts);
            }
            assert!((out - 0.015296).abs() < 1e-15, "{method:?}: {out}");
        }
    }
}
