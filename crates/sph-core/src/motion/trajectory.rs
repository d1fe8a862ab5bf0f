//! Trapezoidal-velocity motion profiles (Section 7.1): accelerate at
//! `a_max`, cruise at `v_max`, decelerate, then hold. A distance too short
//! to reach `v_max` gives a triangular profile. Units are whatever the
//! caller uses consistently (m, m/s, m/s² for travel; rad, rad/s, rad/s² for
//! yaw).
//!
//! ```
//! use sph_core::Trapezoid;
//! let t = Trapezoid::new(1.0, 0.1, 0.2, 3.0).unwrap(); // the paper's profile
//! assert!((t.motion_s() - 10.5).abs() < 1e-12);
//! assert!((t.position(5.25) - 0.5).abs() < 1e-12);
//! assert_eq!(t.position(100.0), 1.0);
//! ```

use crate::error::{non_negative, positive, rt, Result};
use crate::motion::kinematics::Mecanum;
use crate::real::Real;
use core::ops::Div;

/// A trapezoidal profile for a signed distance, in the scalar `T`.
///
/// `Trapezoid<f64>` (the default) is the design: [`Trapezoid::new`]
/// computes the profile's times and peak speed (divisions, a square root).
/// A target evaluates it in `f32` without that design maths: the host
/// writes [`Trapezoid::coeffs`], the target builds
/// [`Trapezoid::from_coeffs`] from the record, and [`position`](Self::position)
/// and [`velocity`](Self::velocity) use only `+ − ×` and comparisons in `T`.
///
/// ```
/// use sph_core::{Trapezoid, TrapezoidCoeffs};
/// let design = Trapezoid::new(1.0, 0.1, 0.2, 3.0).unwrap();
/// let record: TrapezoidCoeffs<f32> = design.coeffs();
/// let t = Trapezoid::<f32>::from_coeffs(&record).unwrap();
/// assert!((t.position(5.25) - 0.5).abs() < 1e-6);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Trapezoid<T: Real = f64> {
    distance: T,
    sign: T,
    v_peak: T,
    accel: T,
    t_acc: T,
    t_flat: T,
    hold_s: T,
}

/// The run-time parameters of a [`Trapezoid`], as the host's design
/// ([`Trapezoid::coeffs`]) gives them to a target
/// ([`Trapezoid::from_coeffs`]). Units are the profile's (m, m/s, m/s² for
/// travel; rad, rad/s, rad/s² for yaw); times in s.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct TrapezoidCoeffs<T> {
    /// The signed distance.
    pub distance: T,
    /// Peak speed (`v_max`, or less for a triangular profile), ≥ 0.
    pub v_peak: T,
    /// Acceleration, > 0.
    pub accel: T,
    /// Duration of the acceleration (and of the deceleration), s.
    pub t_acc_s: T,
    /// Duration of the cruise, s.
    pub t_flat_s: T,
    /// Hold after the motion, s.
    pub hold_s: T,
}

impl Trapezoid<f64> {
    /// `distance` (any sign), `v_max > 0`, `a_max > 0`, `hold_s ≥ 0` after the motion.
    pub fn new(distance: f64, v_max: f64, a_max: f64, hold_s: f64) -> Result<Self> {
        let d = crate::error::finite("distance", distance)?;
        let v = positive("v_max", v_max)?;
        let a = positive("a_max", a_max)?;
        let hold = non_negative("hold_s", hold_s)?;
        let dist = d.abs();
        let (v_peak, t_acc, t_flat) = if dist * a >= v * v {
            (v, v / a, (dist - v * v / a) / v)
        } else {
            let vp = libm::sqrt(dist * a);
            (vp, if a > 0.0 { vp / a } else { 0.0 }, 0.0)
        };
        Ok(Trapezoid {
            distance: d,
            sign: if d < 0.0 { -1.0 } else { 1.0 },
            v_peak,
            accel: a,
            t_acc,
            t_flat,
            hold_s: hold,
        })
    }

    /// The profile's run-time parameters in `U`, each rounded once (host
    /// side: the record a target builds [`Trapezoid::from_coeffs`] from).
    pub fn coeffs<U: Real>(&self) -> TrapezoidCoeffs<U> {
        TrapezoidCoeffs {
            distance: U::of(self.distance),
            v_peak: U::of(self.v_peak),
            accel: U::of(self.accel),
            t_acc_s: U::of(self.t_acc),
            t_flat_s: U::of(self.t_flat),
            hold_s: U::of(self.hold_s),
        }
    }
}

impl<T: Real> Trapezoid<T> {
    /// The profile of a record [`Trapezoid::coeffs`] wrote, with no `f64`,
    /// division or libm: checks that every value is finite, the
    /// acceleration positive and the speed and times non-negative (the
    /// consistency of the times with the distance is the design's).
    pub fn from_coeffs(c: &TrapezoidCoeffs<T>) -> Result<Self> {
        let d = rt::finite("distance", c.distance)?;
        Ok(Trapezoid {
            distance: d,
            sign: if d < T::ZERO { -T::ONE } else { T::ONE },
            v_peak: rt::non_negative("v_peak", c.v_peak)?,
            accel: rt::positive("accel", c.accel)?,
            t_acc: rt::non_negative("t_acc_s", c.t_acc_s)?,
            t_flat: rt::non_negative("t_flat_s", c.t_flat_s)?,
            hold_s: rt::non_negative("hold_s", c.hold_s)?,
        })
    }

    /// Duration of the motion (without the hold), s.
    pub fn motion_s(&self) -> T {
        // 2·t_acc, exactly.
        self.t_acc + self.t_acc + self.t_flat
    }

    /// Duration including the hold, s.
    pub fn total_s(&self) -> T {
        self.motion_s() + self.hold_s
    }

    /// The signed distance.
    pub fn distance(&self) -> T {
        self.distance
    }

    /// Position at time `t_s` (0 before the start, `distance` after the end).
    pub fn position(&self, t_s: T) -> T {
        let (ta, tf, a, vp) = (self.t_acc, self.t_flat, self.accel, self.v_peak);
        let half = T::of(0.5);
        let p = if t_s.is_nan_val() || t_s <= T::ZERO {
            T::ZERO
        } else if t_s < ta {
            half * a * t_s * t_s
        } else if t_s < ta + tf {
            half * a * ta * ta + vp * (t_s - ta)
        } else if t_s < ta + ta + tf {
            let r = ta + ta + tf - t_s;
            self.distance.abs_val() - half * a * r * r
        } else {
            self.distance.abs_val()
        };
        self.sign * p
    }

    /// Velocity at time `t_s`.
    pub fn velocity(&self, t_s: T) -> T {
        let (ta, tf, a) = (self.t_acc, self.t_flat, self.accel);
        let v = if t_s.is_nan_val() || t_s <= T::ZERO {
            T::ZERO
        } else if t_s < ta {
            a * t_s
        } else if t_s < ta + tf {
            self.v_peak
        } else if t_s < ta + ta + tf {
            a * (ta + ta + tf - t_s)
        } else {
            T::ZERO
        };
        self.sign * v
    }
}

/// A planar move of a Mecanum robot, defined in its **body frame** as
/// firmware commands it: translate by `distance` (m) along `heading_rad`
/// (0 = forward, π/2 = left) while turning by `rotation` (rad,
/// counter-clockwise), each component with its own trapezoid, both starting
/// at `t = 0`; then hold for `hold_s`.
///
/// Positions are the *odometric* body-frame displacement — the integral of
/// the body-frame velocity — which the linear inverse kinematics turns into
/// the four motor-angle references (rad at the motor shaft). Without
/// rotation this is the straight line of Section 7.1; with rotation and
/// translation together the world path is a curve (the body frame turns
/// under the commanded heading).
///
/// In the scalar `T`: `BodyMove<f64>` (the default) is the design
/// ([`BodyMove::new`], [`BodyMove::straight`]: the profiles, the heading's
/// cosine and sine); a target builds `BodyMove<f32>` from the record the
/// host wrote ([`BodyMove::coeffs`], [`BodyMove::from_coeffs`]) and
/// evaluates it with `+ − ×`, comparisons and, in the kinematics, one
/// division.
///
/// ```
/// use sph_core::Mecanum;
/// use sph_core::BodyMove;
/// // The paper's run: 1 m forward, 100 mm/s, 200 mm/s², then a 3 s hold.
/// let m = BodyMove::straight(1.0, 0.0, 0.1, 0.2, 3.0).unwrap();
/// assert!((m.total_s() - 13.5).abs() < 1e-12);
/// let th = m.motor_angles_rad(&Mecanum::paper(), 100.0);
/// assert!(th.iter().all(|a| (a - 75.0 / 0.038).abs() < 1e-9)); // θ* = n·x/R
/// // The same move in f32 on a target, from the host's record.
/// let m32 = BodyMove::<f32>::from_coeffs(&m.coeffs()).unwrap();
/// let th = m32.motor_angles_rad(&Mecanum::paper().cast(), 100.0);
/// assert!(th.iter().all(|a| (a - 75.0 / 0.038).abs() < 1e-3));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct BodyMove<T: Real = f64> {
    translation: Trapezoid<T>,
    rotation: Trapezoid<T>,
    cos_h: T,
    sin_h: T,
    hold_s: T,
}

/// The run-time parameters of a [`BodyMove`], as the host's design
/// ([`BodyMove::coeffs`]) gives them to a target ([`BodyMove::from_coeffs`]).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct BodyMoveCoeffs<T> {
    /// The translation's profile, m.
    pub translation: TrapezoidCoeffs<T>,
    /// The rotation's profile, rad.
    pub rotation: TrapezoidCoeffs<T>,
    /// Cosine of the heading.
    pub cos_heading: T,
    /// Sine of the heading.
    pub sin_heading: T,
    /// Hold after the longer component ends, s.
    pub hold_s: T,
}

impl BodyMove<f64> {
    /// A move from its two profiles (their own `hold_s` is ignored; the
    /// move holds for `hold_s ≥ 0` after the longer of the two ends).
    /// `translation` is in m, `rotation` in rad; `heading_rad` finite.
    pub fn new(
        translation: Trapezoid,
        heading_rad: f64,
        rotation: Trapezoid,
        hold_s: f64,
    ) -> Result<Self> {
        let h = crate::error::finite("heading_rad", heading_rad)?;
        let hold = non_negative("hold_s", hold_s)?;
        Ok(BodyMove {
            translation,
            rotation,
            cos_h: libm::cos(h),
            sin_h: libm::sin(h),
            hold_s: hold,
        })
    }

    /// A translation only: `distance_m` along `heading_rad` with speed limit
    /// `v_max_m_s` (> 0) and acceleration limit `a_max_m_s2` (> 0), then `hold_s`.
    pub fn straight(
        distance_m: f64,
        heading_rad: f64,
        v_max_m_s: f64,
        a_max_m_s2: f64,
        hold_s: f64,
    ) -> Result<Self> {
        let t = Trapezoid::new(distance_m, v_max_m_s, a_max_m_s2, 0.0)?;
        let r = Trapezoid::new(0.0, 1.0, 1.0, 0.0)?;
        Self::new(t, heading_rad, r, hold_s)
    }

    /// The move's run-time parameters in `U`, each rounded once (host
    /// side: the record a target builds [`BodyMove::from_coeffs`] from).
    pub fn coeffs<U: Real>(&self) -> BodyMoveCoeffs<U> {
        BodyMoveCoeffs {
            translation: self.translation.coeffs(),
            rotation: self.rotation.coeffs(),
            cos_heading: U::of(self.cos_h),
            sin_heading: U::of(self.sin_h),
            hold_s: U::of(self.hold_s),
        }
    }
}

impl<T: Real> BodyMove<T> {
    /// The move of a record [`BodyMove::coeffs`] wrote, with no `f64`,
    /// division or libm (the checks of [`Trapezoid::from_coeffs`], finite
    /// heading cosine and sine, `hold_s ≥ 0`).
    pub fn from_coeffs(c: &BodyMoveCoeffs<T>) -> Result<Self> {
        Ok(BodyMove {
            translation: Trapezoid::from_coeffs(&c.translation)?,
            rotation: Trapezoid::from_coeffs(&c.rotation)?,
            cos_h: rt::finite("cos_heading", c.cos_heading)?,
            sin_h: rt::finite("sin_heading", c.sin_heading)?,
            hold_s: rt::non_negative("hold_s", c.hold_s)?,
        })
    }

    /// Duration of the motion (the longer component), s.
    pub fn motion_s(&self) -> T {
        let (t, r) = (self.translation.motion_s(), self.rotation.motion_s());
        if r > t {
            r
        } else {
            t
        }
    }

    /// Duration including the hold, s.
    pub fn total_s(&self) -> T {
        self.motion_s() + self.hold_s
    }

    /// Body-frame odometric displacement at `t_s`: `(x_m, y_m, yaw_rad)`.
    pub fn displacement(&self, t_s: T) -> (T, T, T) {
        let s = self.translation.position(t_s);
        (s * self.cos_h, s * self.sin_h, self.rotation.position(t_s))
    }

    /// Body-frame velocity at `t_s`: `(vx_m_s, vy_m_s, yaw_rate_rad_s)`.
    pub fn velocity(&self, t_s: T) -> (T, T, T) {
        let v = self.translation.velocity(t_s);
        (v * self.cos_h, v * self.sin_h, self.rotation.velocity(t_s))
    }
}

impl<T: Real + Div<Output = T>> BodyMove<T> {
    /// The four motor-angle references (FL, FR, BL, BR), rad at the motor
    /// shaft, by inverse kinematics of [`displacement`](Self::displacement).
    pub fn motor_angles_rad(&self, kinematics: &Mecanum<T>, t_s: T) -> [T; 4] {
        let (x, y, yaw) = self.displacement(t_s);
        kinematics.inverse(x, y, yaw)
    }

    /// The four motor-speed references, rad/s at the motor shaft.
    pub fn motor_speeds_rad_s(&self, kinematics: &Mecanum<T>, t_s: T) -> [T; 4] {
        let (vx, vy, w) = self.velocity(t_s);
        kinematics.inverse(vx, vy, w)
    }
}

/// Two body moves driven in turn — the first, then the second, then the
/// first again, … — as four motor references in encoder counts, one sample
/// at a time: what a firmware's timer task feeds
/// [`Scheme::step_counts`](crate::Scheme::step_counts).
///
/// Each leg is evaluated in `T` relative to its own start (a leg of 1 m is
/// about 2000 rad at the motor, where `f32` resolves 2·10⁻⁴ rad, far below a
/// count), and its end is added to the start of the next leg in whole
/// counts plus a fraction, so the reference does not lose precision however
/// long it runs. No `f64`, no libm, no division.
#[derive(Debug, Clone, Copy)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Shuttle<T: Real = f64> {
    legs: [BodyMove<T>; 2],
    kinematics: Mecanum<T>,
    counts_per_rad: T,
    ts_s: T,
    /// Index of the current leg in `legs` (0 or 1).
    leg: usize,
    /// Samples since the start of the current leg.
    tick: u32,
    /// Motor angles at the start of the current leg: whole counts…
    base_counts: [i64; 4],
    /// …plus a fraction of a count in `[0, 1)`.
    base_frac: [T; 4],
}

impl<T: Real + Div<Output = T>> Shuttle<T> {
    /// Legs `legs` (driven in turn from `legs[0]`) through `kinematics`, for
    /// an encoder of `counts_per_rad` counts per motor radian, sampled every
    /// `ts_s` seconds, starting at 0 counts.
    pub fn new(legs: [BodyMove<T>; 2], kinematics: Mecanum<T>, counts_per_rad: T, ts_s: T) -> Self {
        Shuttle {
            legs,
            kinematics,
            counts_per_rad,
            ts_s,
            leg: 0,
            tick: 0,
            base_counts: [0; 4],
            base_frac: [T::ZERO; 4],
        }
    }

    /// The two legs.
    pub fn legs(&self) -> &[BodyMove<T>; 2] {
        &self.legs
    }

    /// The next sample's references (FL, FR, BL, BR): whole counts and the
    /// fraction of a count in `[0, 1)`. A leg ends after its hold; the next
    /// sample starts the other leg from where it ended.
    #[inline]
    pub fn next_counts(&mut self) -> [(i64, T); 4] {
        let mut t_s = T::of_i32(self.tick as i32) * self.ts_s;
        // `& 1`: the index is provably in bounds (no panic path), and the
        // legs are not copied.
        let leg = &self.legs[self.leg & 1];
        if t_s > leg.total_s() {
            let end = leg.motor_angles_rad(&self.kinematics, leg.total_s());
            let cpr = self.counts_per_rad;
            for ((c, f), e) in self
                .base_counts
                .iter_mut()
                .zip(&mut self.base_frac)
                .zip(end)
            {
                (*c, *f) = add_counts(*c, *f, e, cpr);
            }
            self.leg ^= 1;
            self.tick = 0;
            t_s = T::ZERO;
        }
        self.tick += 1;
        let a = self.legs[self.leg & 1].motor_angles_rad(&self.kinematics, t_s);
        let (c, f, cpr) = (self.base_counts, self.base_frac, self.counts_per_rad);
        [
            add_counts(c[0], f[0], a[0], cpr),
            add_counts(c[1], f[1], a[1], cpr),
            add_counts(c[2], f[2], a[2], cpr),
            add_counts(c[3], f[3], a[3], cpr),
        ]
    }
}

/// `⌊x⌋` for `|x| < 2³¹` in `T` arithmetic.
#[inline]
fn floor_i32<T: Real>(x: T) -> i32 {
    let t = x.trunc_i32();
    if T::of_i32(t) > x {
        t - 1
    } else {
        t
    }
}

/// `base + angle` in counts: `(whole, fraction in [0, 1))`.
#[inline]
fn add_counts<T: Real>(
    base_counts: i64,
    base_frac: T,
    angle_rad: T,
    counts_per_rad: T,
) -> (i64, T) {
    let q = base_frac + angle_rad * counts_per_rad;
    let whole = floor_i32(q);
    (base_counts + whole as i64, q - T::of_i32(whole))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn body_move_components_and_inverse_kinematics() {
        let k = Mecanum::paper();
        // Sideways 0.3 m (heading 90°) while turning 90°: the rotation is the
        // longer component and sets the motion time.
        let t = Trapezoid::new(0.3, 0.1, 0.2, 0.0).unwrap();
        let r = Trapezoid::new(core::f64::consts::FRAC_PI_2, 0.5, 1.0, 0.0).unwrap();
        let m = BodyMove::new(t, core::f64::consts::FRAC_PI_2, r, 1.0).unwrap();
        assert!((m.motion_s() - r.motion_s()).abs() < 1e-15 && r.motion_s() > t.motion_s());
        let (x, y, yaw) = m.displacement(m.total_s());
        assert!(x.abs() < 1e-15 && (y - 0.3).abs() < 1e-15);
        assert!((yaw - core::f64::consts::FRAC_PI_2).abs() < 1e-15);
        // Motor angles are the inverse kinematics of the displacement, and
        // the forward kinematics gives it back.
        let th = m.motor_angles_rad(&k, 1.3);
        let (x, y, yaw) = k.forward(th);
        let d = m.displacement(1.3);
        assert!((x - d.0).abs() < 1e-12 && (y - d.1).abs() < 1e-12 && (yaw - d.2).abs() < 1e-12);
        // Speeds are the time derivative of the angles (central difference).
        let h = 1e-6;
        let a0 = m.motor_angles_rad(&k, 0.7 - h);
        let a1 = m.motor_angles_rad(&k, 0.7 + h);
        let w = m.motor_speeds_rad_s(&k, 0.7);
        for i in 0..4 {
            assert!(((a1[i] - a0[i]) / (2.0 * h) - w[i]).abs() < 1e-5, "{i}");
        }
        assert!(BodyMove::new(t, f64::NAN, r, 0.0).is_err());
        assert!(BodyMove::straight(1.0, 0.0, 0.1, 0.2, -1.0).is_err());
    }
    #[test]
    fn records_rebuild_the_design_and_its_f32_twin_tracks_it() {
        let k = Mecanum::paper();
        for m in [
            BodyMove::straight(1.0, 0.0, 0.1, 0.2, 3.0).unwrap(),
            BodyMove::straight(-1.0, 0.0, 0.1, 0.2, 3.0).unwrap(),
            // Triangular translation (never reaches v_max), sideways, turning.
            BodyMove::new(
                Trapezoid::new(0.01, 0.1, 0.2, 0.0).unwrap(),
                0.7,
                Trapezoid::new(-1.2, 0.5, 1.0, 0.0).unwrap(),
                0.5,
            )
            .unwrap(),
        ] {
            // In f64 the record gives back the design, bit for bit.
            assert_eq!(BodyMove::from_coeffs(&m.coeffs::<f64>()).unwrap(), m);
            let m32 = BodyMove::<f32>::from_coeffs(&m.coeffs()).unwrap();
            let k32 = k.cast::<f32>();
            assert!((m32.total_s() as f64 - m.total_s()).abs() < 1e-5);
            let n = 2000;
            for i in 0..=n {
                let t = m.total_s() * 1.1 * i as f64 / n as f64;
                let (a, a32) = (
                    m.motor_angles_rad(&k, t),
                    m32.motor_angles_rad(&k32, t as f32),
                );
                let (w, w32) = (
                    m.motor_speeds_rad_s(&k, t),
                    m32.motor_speeds_rad_s(&k32, t as f32),
                );
                for j in 0..4 {
                    // ~2000 rad per metre at the motor: f32 keeps ~1e-3 rad,
                    // far below the encoder's π/2 rad per count.
                    assert!(
                        (a[j] - a32[j] as f64).abs() < 2e-3,
                        "{t} {j}: {} {}",
                        a[j],
                        a32[j]
                    );
                    // The profile's speed is continuous: ~200 rad/s, f32 to ~1e-4.
                    assert!(
                        (w[j] - w32[j] as f64).abs() < 1e-3,
                        "{t} {j}: {} {}",
                        w[j],
                        w32[j]
                    );
                }
            }
        }
        // A record the design cannot have written is refused.
        let mut bad = Trapezoid::new(1.0, 0.1, 0.2, 0.0).unwrap().coeffs::<f32>();
        bad.accel = 0.0;
        assert!(Trapezoid::from_coeffs(&bad).is_err());
        bad.accel = 0.2;
        bad.t_flat_s = f32::NAN;
        assert!(Trapezoid::from_coeffs(&bad).is_err());
        let mut mv = BodyMove::straight(1.0, 0.0, 0.1, 0.2, 3.0)
            .unwrap()
            .coeffs::<f32>();
        mv.hold_s = -1.0;
        assert!(BodyMove::from_coeffs(&mv).is_err());
    }

    #[test]
    fn velocity_integrates_to_position() {
        for &(d, v, a) in &[(1.0, 0.1, 0.2), (-0.3, 0.5, 0.2), (0.01, 0.1, 0.2)] {
            let t = Trapezoid::new(d, v, a, 1.0).unwrap();
            let n = 200_000;
            let dt = t.total_s() / n as f64;
            let mut x = 0.0;
            for k in 0..n {
                x += t.velocity((k as f64 + 0.5) * dt) * dt;
            }
            assert!((x - d).abs() < 1e-6, "{d}: {x}");
            assert!((t.position(t.total_s()) - d).abs() < 1e-15);
        }
        assert!(Trapezoid::new(1.0, 0.0, 1.0, 0.0).is_err());
    }

    #[test]
    fn shuttle_follows_its_legs_in_counts() {
        // Against the f64 legs evaluated from 0 and accumulated in f64.
        let k = Mecanum::paper();
        let legs = [
            BodyMove::straight(0.3, 0.0, 0.1, 0.2, 0.5).unwrap(),
            BodyMove::straight(-0.3, 0.0, 0.1, 0.2, 0.5).unwrap(),
        ];
        let cpr = 2.0 / core::f64::consts::PI;
        let mut s = Shuttle::new(legs, k, cpr, 0.025);
        let (mut base, mut tick, mut leg) = ([0.0f64; 4], 0u32, 0usize);
        for n in 0..400 {
            let mut t = tick as f64 * 0.025;
            if t > legs[leg].total_s() {
                let end = legs[leg].motor_angles_rad(&k, legs[leg].total_s());
                for (b, e) in base.iter_mut().zip(end) {
                    *b += e;
                }
                leg ^= 1;
                (tick, t) = (0, 0.0);
            }
            tick += 1;
            let a = legs[leg].motor_angles_rad(&k, t);
            for ((c, f), (b, a)) in s.next_counts().into_iter().zip(base.into_iter().zip(a)) {
                assert!((0.0..1.0).contains(&f), "{n}: {f}");
                let want = (b + a) * cpr;
                assert!(
                    (c as f64 + f - want).abs() < 1e-9,
                    "{n}: {c} + {f} vs {want}"
                );
            }
        }
        assert_eq!(s.legs()[1].total_s(), legs[1].total_s());
    }
}
