//! Compile-time construction of `f32` controllers from their coefficient
//! records: [`SpH::from_coeffs_const`] and [`Drive::from_coeffs_const`] run
//! the checks of `from_coeffs` as `const fn`s (the trait methods of
//! [`Real`](crate::Real) cannot run in a `const` context), and
//! [`const_unwrap!`](crate::const_unwrap) evaluates one in a `const` block,
//! so a `static` or `const` controller needs no `Option` and an invalid
//! record fails the build, naming the parameter, never the run.
//!
//! ```
//! use sph_core::{Drive, DriveCoeffs, SpH, SpHCoeffs};
//! # const REC: SpHCoeffs<f32> = sph_core::SpHCoeffs {
//! #     frame: sph_core::FrameCoeffs {
//! #         model: sph_core::ModelCoeffs { phi12: 0.019680234, phi22: 0.60698575,
//! #             g_th: 0.43456388, g_om: 32.10476, ga_th: 0.31708506, ga_om: 28.088663,
//! #             gb_th: 0.11747882, gb_om: 4.016096, whole: 2 },
//! #         limit_v: 8.7, max_increment_rad: 53.30177 },
//! #     c: sph_core::PdCoeffs { kp: 0.06111629, a: 0.0, b: 0.0 },
//! #     h: sph_core::HCoeffs { a: 0.6, b: 0.24857262 },
//! #     d_scale: 0.7879626,
//! # };
//! # const DRIVE: DriveCoeffs<f32> = DriveCoeffs { friction: None, limit_v: 8.7 };
//! // REC: a `const` SpHCoeffs<f32> (what `sph-sim export --rust` writes).
//! static CTL: SpH<f32, 4, ()> = sph_core::const_unwrap!(SpH::from_coeffs_const(&REC));
//! const OUT: Drive<f32> = sph_core::const_unwrap!(Drive::from_coeffs_const(&DRIVE));
//! ```
//!
//! A delay line too short for the record fails the build:
//!
//! ```compile_fail,E0080
//! # use sph_core::{SpH, SpHCoeffs};
//! # const REC: SpHCoeffs<f32> = sph_core::SpHCoeffs {
//! #     frame: sph_core::FrameCoeffs {
//! #         model: sph_core::ModelCoeffs { phi12: 0.019680234, phi22: 0.60698575,
//! #             g_th: 0.43456388, g_om: 32.10476, ga_th: 0.31708506, ga_om: 28.088663,
//! #             gb_th: 0.11747882, gb_om: 4.016096, whole: 2 },
//! #         limit_v: 8.7, max_increment_rad: 53.30177 },
//! #     c: sph_core::PdCoeffs { kp: 0.06111629, a: 0.0, b: 0.0 },
//! #     h: sph_core::HCoeffs { a: 0.6, b: 0.24857262 },
//! #     d_scale: 0.7879626,
//! # };
//! // The record reads 3 past inputs; a 2-sample line cannot hold them.
//! const CTL: SpH<f32, 2, ()> = sph_core::const_unwrap!(SpH::from_coeffs_const(&REC));
//! ```
//!
//! and so does a bad coefficient (here an unstable pole of H):
//!
//! ```compile_fail,E0080
//! # use sph_core::{SpH, SpHCoeffs};
//! # const REC: SpHCoeffs<f32> = sph_core::SpHCoeffs {
//! #     frame: sph_core::FrameCoeffs {
//! #         model: sph_core::ModelCoeffs { phi12: 0.019680234, phi22: 0.60698575,
//! #             g_th: 0.43456388, g_om: 32.10476, ga_th: 0.31708506, ga_om: 28.088663,
//! #             gb_th: 0.11747882, gb_om: 4.016096, whole: 2 },
//! #         limit_v: 8.7, max_increment_rad: 53.30177 },
//! #     c: sph_core::PdCoeffs { kp: 0.06111629, a: 0.0, b: 0.0 },
//! #     h: sph_core::HCoeffs { a: 1.5, b: 0.24857262 },
//! #     d_scale: 0.7879626,
//! # };
//! const CTL: SpH<f32, 4, ()> = sph_core::const_unwrap!(SpH::from_coeffs_const(&REC));
//! ```

use crate::actuation::drive::{Drive, DriveCoeffs};
use crate::actuation::friction::{FrictionCoeffs, FrictionCompensator};
use crate::actuation::saturation::Saturation;
use crate::error::{Error, Reason, Result};
use crate::real::f32_to_f64;
use crate::schemes::predictor::ModelCoeffs;
use crate::schemes::sph::{SpH, SpHCoeffs};

/// `?` for a `const fn` (the operator is not available there).
macro_rules! tri {
    ($e:expr) => {
        match $e {
            Ok(v) => v,
            Err(e) => return Err(e),
        }
    };
}

/// The checks of `error::rt` for `f32`, as `const fn`s (same order, same
/// errors).
mod ct {
    use super::{f32_to_f64, Error, Reason, Result};

    pub(super) const fn finite(param: &'static str, x: f32) -> Result<f32> {
        if x.is_finite() {
            Ok(x)
        } else {
            Err(Error::new(param, Reason::NotFinite, f32_to_f64(x)))
        }
    }

    pub(super) const fn positive(param: &'static str, x: f32) -> Result<f32> {
        if tri!(finite(param, x)) > 0.0 {
            Ok(x)
        } else {
            Err(Error::new(param, Reason::NotPositive, f32_to_f64(x)))
        }
    }

    pub(super) const fn non_negative(param: &'static str, x: f32) -> Result<f32> {
        if tri!(finite(param, x)) >= 0.0 {
            Ok(x)
        } else {
            Err(Error::new(param, Reason::Negative, f32_to_f64(x)))
        }
    }

    pub(super) const fn stable_pole(param: &'static str, a: f32) -> Result<f32> {
        if tri!(finite(param, a)).abs() < 1.0 {
            Ok(a)
        } else {
            Err(Error::new(param, Reason::Unstable, f32_to_f64(a)))
        }
    }
}

/// [`ModelCoeffs::check`] for `f32`: finite, `0 ≤ Φ₂₂ ≤ 1`, the delay
/// within a line of `n` samples.
const fn check_model(m: &ModelCoeffs<f32>, n: usize) -> Result<()> {
    tri!(ct::finite("phi12", m.phi12));
    tri!(ct::finite("g_th", m.g_th));
    tri!(ct::finite("g_om", m.g_om));
    tri!(ct::finite("ga_th", m.ga_th));
    tri!(ct::finite("ga_om", m.ga_om));
    tri!(ct::finite("gb_th", m.gb_th));
    tri!(ct::finite("gb_om", m.gb_om));
    if tri!(ct::non_negative("phi22", m.phi22)) > 1.0 {
        return Err(Error::new("phi22", Reason::Unstable, f32_to_f64(m.phi22)));
    }
    let samples = if m.whole == 0 && m.gb_th == 0.0 && m.gb_om == 0.0 {
        0
    } else {
        m.whole as usize + 1
    };
    if samples > n {
        let whole = if m.whole < 1 << 24 { m.whole } else { 1 << 24 };
        return Err(Error::exceeds_capacity(
            "whole",
            f32_to_f64(whole as f32),
            samples,
            n,
        ));
    }
    Ok(())
}

/// [`FrictionCoeffs::check`] for `f32`.
const fn check_friction(c: &FrictionCoeffs<f32>) -> Result<()> {
    tri!(ct::non_negative("min_v", c.min_v));
    tri!(ct::non_negative("coulomb_v", c.coulomb_v));
    tri!(ct::non_negative("band_rad", c.band_rad));
    if c.rest_samples == 0 {
        return Err(Error::new("rest_samples", Reason::OutOfRange, 0.0));
    }
    Ok(())
}

impl<const N: usize> SpH<f32, N, ()> {
    /// [`SpH::from_coeffs`] as a `const fn`: the same checks in the same
    /// order, the same errors, the same controller. In a `const` or
    /// `static` item through [`const_unwrap!`](crate::const_unwrap) the
    /// record is checked when the firmware is compiled.
    pub const fn from_coeffs_const(c: &SpHCoeffs<f32>) -> Result<Self> {
        let f = &c.frame;
        let jump = f.max_increment_rad;
        if jump.is_nan() || jump <= 0.0 {
            return Err(Error::new(
                "max_increment_rad",
                Reason::NotPositive,
                f32_to_f64(jump),
            ));
        }
        tri!(check_model(&f.model, N));
        tri!(ct::positive("limit_v", f.limit_v));
        tri!(ct::positive("kp", c.c.kp));
        tri!(ct::stable_pole("pd_a", c.c.a));
        tri!(ct::finite("pd_b", c.c.b));
        tri!(ct::stable_pole("h_a", c.h.a));
        tri!(ct::finite("h_b", c.h.b));
        tri!(ct::finite("d_scale", c.d_scale));
        Ok(SpH::of_checked(c, (), c.c.b != 0.0))
    }
}

impl Drive<f32> {
    /// [`Drive::from_coeffs`] as a `const fn`: the same checks in the same
    /// order, the same errors, the same drive (see
    /// [`SpH::from_coeffs_const`]).
    pub const fn from_coeffs_const(c: &DriveCoeffs<f32>) -> Result<Self> {
        let limit_v = tri!(ct::positive("limit_v", c.limit_v));
        let friction = match &c.friction {
            Some(f) => {
                tri!(check_friction(f));
                if f.min_v > limit_v {
                    return Err(Error::new("min_v", Reason::OutOfRange, f32_to_f64(f.min_v)));
                }
                Some(FrictionCompensator::of_checked(*f))
            }
            None => None,
        };
        Ok(Drive::of_checked(friction, Saturation { limit_v }))
    }
}

/// The text of an [`Error`] built in a `const` context, for the compile-time
/// panic of [`const_unwrap!`](crate::const_unwrap): "invalid coefficient
/// record: `param` reason".
#[doc(hidden)]
pub struct ErrorText {
    buf: [u8; 128],
    len: usize,
}

impl ErrorText {
    /// The text of `e`.
    pub const fn of(e: &Error) -> Self {
        let mut t = ErrorText {
            buf: [0; 128],
            len: 0,
        };
        t.push("invalid coefficient record: `");
        t.push(e.param);
        t.push("` ");
        t.push(e.reason.as_str());
        if let Some(c) = e.capacity {
            t.push(" (");
            t.push_usize(c.needed_samples);
            t.push(" samples needed, ");
            t.push_usize(c.held_samples);
            t.push(" held)");
        }
        t
    }

    const fn push(&mut self, s: &str) {
        let b = s.as_bytes();
        let mut i = 0;
        while i < b.len() && self.len < self.buf.len() {
            self.buf[self.len] = b[i];
            self.len += 1;
            i += 1;
        }
    }

    const fn push_usize(&mut self, mut x: usize) {
        let mut digits = [0u8; 20];
        let mut n = 0;
        loop {
            digits[n] = b'0' + (x % 10) as u8;
            n += 1;
            x /= 10;
            if x == 0 {
                break;
            }
        }
        while n > 0 && self.len < self.buf.len() {
            n -= 1;
            self.buf[self.len] = digits[n];
            self.len += 1;
        }
    }

    /// The text.
    pub const fn as_str(&self) -> &str {
        match core::str::from_utf8(self.buf.split_at(self.len).0) {
            Ok(s) => s,
            Err(_) => "invalid coefficient record",
        }
    }
}

/// Evaluates a `const` constructor (a [`Result`], e.g.
/// [`SpH::from_coeffs_const`]) when the program is compiled: its value, or
/// a build error with the refused parameter ("evaluation of constant value
/// failed: invalid coefficient record: `h_a` gives an unstable closed
/// loop"). Never a run-time panic: the expression is a `const` block.
#[macro_export]
macro_rules! const_unwrap {
    ($constructor:expr) => {
        const {
            match $constructor {
                ::core::result::Result::Ok(v) => v,
                ::core::result::Result::Err(e) => {
                    ::core::panic!("{}", $crate::ErrorText::of(&e).as_str())
                }
            }
        }
    };
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{DriveCoeffs, FrictionParams, InBand, Scheme, SmithConfig, SpHCoeffs};

    const fn paper_sph() -> SpHCoeffs<f32> {
        crate::SpHCoeffs {
            frame: crate::FrameCoeffs {
                model: crate::ModelCoeffs {
                    phi12: 0.019680234,
                    phi22: 0.60698575,
                    g_th: 0.43456388,
                    g_om: 32.10476,
                    ga_th: 0.31708506,
                    ga_om: 28.088663,
                    gb_th: 0.11747882,
                    gb_om: 4.016096,
                    whole: 2,
                },
                limit_v: 8.7,
                max_increment_rad: 53.30177,
            },
            c: crate::PdCoeffs {
                kp: 0.06111629,
                a: 0.0,
                b: 0.0,
            },
            h: crate::HCoeffs {
                a: 0.6,
                b: 0.24857262,
            },
            d_scale: 0.7879626,
        }
    }

    const REC: SpHCoeffs<f32> = paper_sph();
    const CTL: SpH<f32, 4, ()> = crate::const_unwrap!(SpH::from_coeffs_const(&REC));

    /// The const controller and drive step bit for bit as the ones
    /// `from_coeffs` builds at run time, for the exported paper record and
    /// for a host design with a derivative path and the compensator.
    #[test]
    fn const_built_controllers_step_bit_identically() {
        let mut cfg = SmithConfig::paper_exact();
        cfg.gains.kd = 0.004;
        cfg.gains.tf_s = 0.01;
        let designed = SpHCoeffs::<f32>::design(&cfg).unwrap();
        let drive =
            DriveCoeffs::<f32>::design(Some(FrictionParams::paper(InBand::HoldLoadPulse)), 8.7)
                .unwrap();
        for rec in [REC, designed] {
            let mut a = SpH::<f32, 4, ()>::from_coeffs_const(&rec).unwrap();
            if rec == REC {
                a = CTL;
            }
            let mut b = SpH::<f32, 4, ()>::from_coeffs(&rec).unwrap();
            let mut da = Drive::from_coeffs_const(&drive).unwrap();
            let mut db = Drive::from_coeffs(&drive).unwrap();
            assert_eq!(a.coeffs(), b.coeffs());
            for k in 0..600i64 {
                let r = 40 * k / 7 - if k > 300 { 2 * (k - 300) } else { 0 };
                let y = (3 * k) / 5 + (k % 11) / 5;
                let frac = ((k * 37) % 100) as f32 / 100.0;
                let x = a.step_counts(r, frac, y, core::f32::consts::FRAC_PI_2, &mut da);
                let w = b.step_counts(r, frac, y, core::f32::consts::FRAC_PI_2, &mut db);
                let bits = |v: crate::Actuation<f32>| {
                    [v.applied_v, v.linear_v, v.compensated_v].map(f32::to_bits)
                };
                assert_eq!(bits(x), bits(w), "k={k}");
                assert_eq!(
                    a.signals().disturbance_estimate_v.to_bits(),
                    b.signals().disturbance_estimate_v.to_bits()
                );
            }
        }
    }

    /// Every refusal of `from_coeffs` is the const constructor's too, with
    /// the same error.
    #[test]
    fn const_checks_refuse_as_the_run_time_checks() {
        // The error with its value as bits (NaN included).
        let key = |e: Error| (e.param, e.reason, e.value.to_bits(), e.capacity);
        let bad: [fn(&mut SpHCoeffs<f32>); 14] = [
            |c| c.frame.max_increment_rad = f32::NAN,
            |c| c.frame.max_increment_rad = 0.0,
            |c| c.frame.model.phi12 = f32::INFINITY,
            |c| c.frame.model.gb_om = f32::NAN,
            |c| c.frame.model.phi22 = 1.5,
            |c| c.frame.model.phi22 = -0.1,
            |c| c.frame.model.whole = 4,
            |c| c.frame.limit_v = 0.0,
            |c| c.c.kp = -1.0,
            |c| c.c.a = 1.0,
            |c| c.c.b = f32::NAN,
            |c| c.h.a = -1.0,
            |c| c.h.b = f32::INFINITY,
            |c| c.d_scale = f32::NAN,
        ];
        for (i, f) in bad.iter().enumerate() {
            let mut c = REC;
            f(&mut c);
            let want = SpH::<f32, 4, ()>::from_coeffs(&c).map(|s| s.coeffs());
            let got = SpH::<f32, 4, ()>::from_coeffs_const(&c).map(|s| s.coeffs());
            assert!(want.is_err(), "{i}");
            assert_eq!(got.map_err(key), want.map_err(key), "{i}");
        }
        let ok =
            DriveCoeffs::<f32>::design(Some(FrictionParams::paper(InBand::HoldLoad)), 8.7).unwrap();
        let bad: [fn(&mut DriveCoeffs<f32>); 6] = [
            |c| c.limit_v = f32::NAN,
            |c| c.limit_v = 0.5,
            |c| c.friction.as_mut().unwrap().min_v = -1.0,
            |c| c.friction.as_mut().unwrap().coulomb_v = f32::NAN,
            |c| c.friction.as_mut().unwrap().band_rad = f32::INFINITY,
            |c| c.friction.as_mut().unwrap().rest_samples = 0,
        ];
        for (i, f) in bad.iter().enumerate() {
            let mut c = ok;
            f(&mut c);
            let want = Drive::from_coeffs(&c).map(|d| d.coeffs());
            let got = Drive::from_coeffs_const(&c).map(|d| d.coeffs());
            assert!(want.is_err(), "{i}");
            assert_eq!(got.map_err(key), want.map_err(key), "{i}");
        }
    }

    #[test]
    fn the_build_error_names_the_parameter() {
        let e = SpH::<f32, 2, ()>::from_coeffs_const(&REC).unwrap_err();
        assert_eq!(
            ErrorText::of(&e).as_str(),
            "invalid coefficient record: `whole` exceeds the delay line's capacity (3 samples needed, 2 held)"
        );
    }
}
