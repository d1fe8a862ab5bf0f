//! The friction compensator's band and minimum kick for any encoder: a
//! host design rule (eq. 38's `e_min` and `V_f^min`) that keeps the kick
//! from limit-cycling around the target.
//!
//! **The rule.** Near the target `|V_r|` is small, so outside the band the
//! compensator outputs the minimum kick `V_f^min·sign(V_r)` and inside it
//! stops kicking. The loop sees a kick only through the delay `L` and the
//! encoder: a kick issued at rest moves nothing measurable until its voltage
//! has reached the plant (`L`) and moved the shaft one count `q` (time
//! `t_q`), and the next sample reads it. So the kick lasts at least
//!
//! ```text
//! n = ⌈(L + t_q)/Ts⌉ + 1 samples
//! ```
//!
//! and the shaft then travels `Δ(n)`: the whole travel of an `n`-sample
//! pulse of `V_f^min` from rest on `A/(s(s+B))`, with the plant's Coulomb
//! friction `V_c` opposing the motion until it stops (`A·(V_f^min − V_c)·n·Ts/B`
//! plus the coasting, braked by `V_c`; frictionless, the worst case:
//! `A·V_f^min·n·Ts/B`). Entering the band from just outside it, the motion
//! ends inside it only if the band's width `2·e_min` covers that travel
//! plus the quantisation of the reading that stopped the kick:
//!
//! ```text
//! 2·e_min ≥ Δ(n) + q,   e_min ≥ q
//! ```
//!
//! — the band is rounded up to whole counts. A smaller band makes every
//! kick overshoot to the other side: the limit cycle. The paper's 2 pulses
//! (π rad with 4 counts per turn) came from the same balance on its robot,
//! whose Coulomb friction shortens the travel. With a fine encoder `q` is
//! negligible and the band is set by the kick's travel: either the band
//! grows ([`friction_band_rad`]) or the kick shrinks ([`max_kick_v`]).
//!
//! `Δ` grows with `V_f^min` and with `n`, so [`max_kick_v`] is found by
//! bisection. With `B = 0` and no friction the shaft never stops after a
//! kick: every band is too small (an error).

use crate::error::{finite, non_negative, positive, Error, Reason, Result};
use crate::plant::Plant;

/// A band and minimum kick that do not limit-cycle on a plant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KickDesign {
    /// The error band `e_min`, rad (whole counts).
    pub band_rad: f64,
    /// The minimum kick `V_f^min`, V.
    pub min_v: f64,
    /// Samples the kick lasts before the loop sees it, `n`.
    pub kick_samples: u32,
    /// The shaft's travel after such a kick, `Δ(n)`, rad.
    pub kick_travel_rad: f64,
    /// One encoder count `q`, rad.
    pub rad_per_count: f64,
}

/// `(1 − e^(−B·t))/B` and `(t − (1 − e^(−B·t))/B)/B`: the velocity and the
/// angle per unit acceleration after `t` from rest (series near `B·t = 0`).
fn g12(b: f64, t: f64) -> (f64, f64) {
    let x = b * t;
    if x.abs() < 1e-4 {
        (
            t * (1.0 - x / 2.0 + x * x / 6.0),
            t * t * (0.5 - x / 6.0 + x * x / 24.0),
        )
    } else {
        let g1 = -libm::expm1(-x) / b;
        (g1, (t - g1) / b)
    }
}

/// The whole travel, rad, of a pulse of `kick_v` (V) lasting `duration_s`
/// from rest on `plant` (A, B; its delay only shifts the pulse), with a
/// Coulomb friction of `coulomb_v` (V) opposing the motion until the shaft
/// stops. `f64::INFINITY` if it never stops (B = 0, no friction).
pub fn kick_travel_rad(plant: &Plant, kick_v: f64, coulomb_v: f64, duration_s: f64) -> Result<f64> {
    let v = finite("kick_v", kick_v)?.abs();
    let vc = non_negative("coulomb_v", coulomb_v)?;
    let t = non_negative("duration_s", duration_s)?;
    let net = v - vc;
    if net <= 0.0 {
        // The kick does not overcome the friction: no motion.
        return Ok(0.0);
    }
    let (a, b) = (plant.a, plant.b);
    let (g1, g2) = g12(b, t);
    let w0 = a * net * g1;
    let th0 = a * net * g2;
    // Coasting: ω' = −B·ω − A·V_c until ω = 0.
    if vc == 0.0 {
        return Ok(if b > 0.0 { th0 + w0 / b } else { f64::INFINITY });
    }
    let decel = a * vc;
    let coast = if b * w0 < 1e-9 * decel {
        w0 * w0 / (2.0 * decel)
    } else {
        let ts = libm::log1p(b * w0 / decel) / b;
        (w0 + decel / b) * (-libm::expm1(-b * ts)) / b - decel * ts / b
    };
    Ok(th0 + coast)
}

/// The time, s, a kick of `kick_v` (V) against `coulomb_v` (V) takes from
/// rest to turn the shaft by `angle_rad` on `plant` (bisection on the
/// monotone angle; `f64::INFINITY` if it never gets there).
fn time_to_turn(plant: &Plant, kick_v: f64, coulomb_v: f64, angle_rad: f64) -> f64 {
    let net = kick_v.abs() - coulomb_v;
    if net <= 0.0 {
        return f64::INFINITY;
    }
    let angle = |t: f64| plant.a * net * g12(plant.b, t).1;
    let mut hi = 1e-3;
    while angle(hi) < angle_rad {
        hi *= 2.0;
        if hi > 1e12 {
            return f64::INFINITY;
        }
    }
    let mut lo = 0.0;
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        if angle(mid) < angle_rad {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    hi
}

/// One count of `plant`'s encoder, or the error naming it.
fn count_of(plant: &Plant) -> Result<f64> {
    plant
        .rad_per_count()
        .ok_or(Error::new("counts_per_turn", Reason::NotPositive, f64::NAN))
}

/// The kick's length `n` (samples of `ts_s`) and travel `Δ(n)` (rad) for a
/// minimum kick `min_v` (V) against the plant's Coulomb friction
/// `coulomb_v` (V) on `plant` (its delay and encoder).
pub fn kick_extent(plant: &Plant, ts_s: f64, min_v: f64, coulomb_v: f64) -> Result<(u32, f64)> {
    let ts = positive("ts_s", ts_s)?;
    let q = count_of(plant)?;
    let vc = non_negative("coulomb_v", coulomb_v)?;
    if finite("min_v", min_v)?.abs() <= vc {
        // The kick cannot overcome the friction: it moves nothing.
        return Ok((1, 0.0));
    }
    let tq = time_to_turn(plant, min_v, vc, q);
    if !tq.is_finite() {
        // The loop never sees the kick, which then never ends.
        return Ok((u32::MAX, f64::INFINITY));
    }
    let n = libm::ceil((plant.delay_s + tq) / ts) + 1.0;
    let travel = kick_travel_rad(plant, min_v, coulomb_v, n * ts)?;
    // `as` saturates: a kick too weak to move a count within u32::MAX
    // samples reports that many.
    Ok((n as u32, travel))
}

/// The smallest band `e_min`, rad (whole counts of `plant`'s encoder), for
/// which a minimum kick `min_v` (V) does not limit-cycle: `2·e_min ≥ Δ(n) +
/// q`, `e_min ≥ q` (module docs). `coulomb_v` is the plant's Coulomb
/// friction, V (0: the frictionless worst case). Errors if the plant has no
/// encoder, or if the shaft never stops after a kick.
pub fn friction_band_rad(
    plant: &Plant,
    ts_s: f64,
    min_v: f64,
    coulomb_v: f64,
) -> Result<KickDesign> {
    let q = count_of(plant)?;
    let (n, travel) = kick_extent(plant, ts_s, min_v, coulomb_v)?;
    if !travel.is_finite() {
        return Err(Error::new("b", Reason::NotPositive, plant.b));
    }
    let counts = libm::ceil((travel + q) / (2.0 * q) - 1e-9).max(1.0);
    Ok(KickDesign {
        band_rad: counts * q,
        min_v,
        kick_samples: n,
        kick_travel_rad: travel,
        rad_per_count: q,
    })
}

/// The largest minimum kick, V, that does not limit-cycle with the band
/// `band_rad` (rad, at least one count) on `plant`, against the plant's
/// Coulomb friction `coulomb_v` (V; a kick must exceed it to move at all):
/// the rule of [`friction_band_rad`] solved for `V_f^min` by bisection.
/// Errors if the band is below one count, or if no kick above `coulomb_v`
/// fits (then widen the band).
pub fn max_kick_v(plant: &Plant, ts_s: f64, band_rad: f64, coulomb_v: f64) -> Result<KickDesign> {
    let q = count_of(plant)?;
    let band = finite("band_rad", band_rad)?;
    if band < q * (1.0 - 1e-9) {
        return Err(Error::new("band_rad", Reason::OutOfRange, band));
    }
    let vc = non_negative("coulomb_v", coulomb_v)?;
    let fits = |v: f64| -> Result<bool> {
        let (_, travel) = kick_extent(plant, ts_s, v, vc)?;
        Ok(travel + q <= 2.0 * band)
    };
    // Bracket: lo fits, hi does not.
    let mut lo = vc;
    let mut hi = vc + 1.0;
    while fits(hi)? {
        lo = hi;
        hi = vc + 2.0 * (hi - vc);
        if hi > 1e6 {
            break;
        }
    }
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if fits(mid)? {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    if lo <= vc {
        return Err(Error::new("band_rad", Reason::OutOfRange, band));
    }
    let (n, travel) = kick_extent(plant, ts_s, lo, vc)?;
    Ok(KickDesign {
        band_rad: band,
        min_v: lo,
        kick_samples: n,
        kick_travel_rad: travel,
        rad_per_count: q,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frictionless_travel_is_the_pulse_area_over_b() {
        // θ(∞) of a pulse V·τ on A/(s(s+B)) is A·V·τ/B.
        let p = Plant::new(500.0, 8.0, 0.12).unwrap();
        let d = kick_travel_rad(&p, 0.6, 0.0, 0.15).unwrap();
        assert!((d - 500.0 * 0.6 * 0.15 / 8.0).abs() < 1e-9, "{d}");
        // Against friction it stops earlier.
        assert!(kick_travel_rad(&p, 0.6, 0.2, 0.15).unwrap() < 500.0 * 0.4 * 0.15 / 8.0);
        assert_eq!(kick_travel_rad(&p, 0.1, 0.2, 0.15).unwrap(), 0.0);
        let di = Plant::new(500.0, 0.0, 0.12).unwrap();
        assert!(kick_travel_rad(&di, 0.6, 0.0, 0.15).unwrap().is_infinite());
        // Double integrator with friction: v·t²/2 + ω²/(2·A·V_c).
        let got = kick_travel_rad(&di, 0.6, 0.2, 0.1).unwrap();
        let w = 500.0 * 0.4 * 0.1;
        let want = 500.0 * 0.4 * 0.01 / 2.0 + w * w / (2.0 * 500.0 * 0.2);
        assert!((got - want).abs() < 1e-9 * want, "{got} {want}");
    }

    #[test]
    fn band_and_kick_rules_agree() {
        let enc = crate::Encoder::new(1024).unwrap();
        let p = Plant::new(500.0, 8.0, 0.12)
            .unwrap()
            .with_encoder(Some(enc));
        let d = friction_band_rad(&p, 0.025, 0.6, 0.0).unwrap();
        assert!(d.band_rad * 2.0 >= d.kick_travel_rad + d.rad_per_count);
        let k = max_kick_v(&p, 0.025, d.band_rad, 0.0).unwrap();
        assert!(k.min_v >= 0.6 - 1e-9, "{k:?}");
        // A 2-count band needs a far smaller kick.
        let k2 = max_kick_v(&p, 0.025, 2.0 * enc.rad_per_count(), 0.0).unwrap();
        assert!(
            k2.min_v < 0.01 && k2.kick_travel_rad + k2.rad_per_count <= 4.0 * enc.rad_per_count()
        );
        assert!(
            friction_band_rad(&Plant::new(500.0, 8.0, 0.12).unwrap(), 0.025, 0.6, 0.0).is_err()
        );
        assert!(max_kick_v(&p, 0.025, 0.5 * enc.rad_per_count(), 0.0).is_err());
    }
}
