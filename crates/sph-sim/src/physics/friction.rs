//! Friction: the wheels' modes (stuck, slipping forward or backward), the
//! static friction that holds a chassis at rest, and the choice of modes
//! at an event (the compliant-limit rule of the module docs).

// Small dense matrices are clearest with index loops.
#![allow(clippy::needless_range_loop)]

use super::dynamics::{Plant, NULL_TWIST};
use super::linalg::solve;
use super::state::{indices, WheelMode};

/// Speed below which a wheel counts as at rest for mode resolution, rad/s.
pub(super) const AT_REST_RAD_S: f64 = 1e-9;

/// Removes the velocity components that turn the wheels in `mask`,
/// in the kinetic-energy metric (an inelastic impulse, negligible after
/// event location).
pub(super) fn project(p: &mut Plant, mask: [bool; 4]) {
    let (rows, m) = indices(&mask);
    let rows = &rows[..m];
    if m == 0 {
        return;
    }
    if m >= 3 {
        p.x.vel = [0.0; 3];
        return;
    }
    // y = M⁻¹ K_zᵀ (3×m); S = K_z y (m×m); λ = S⁻¹ K_z v; v −= y λ.
    let mut y = [[0.0; 2]; 3];
    for (c, &i) in rows.iter().enumerate() {
        for (r, yr) in y.iter_mut().enumerate() {
            yr[c] = (0..3)
                .map(|k| p.dynamics.mb_inv[r][k] * p.dynamics.k[i][k])
                .sum();
        }
    }
    let w = p.wheel_speeds(&p.x.vel);
    let mut a = [[0.0; 5]; 5];
    let mut b = [0.0; 5];
    for (r, &i) in rows.iter().enumerate() {
        for c in 0..m {
            a[r][c] = (0..3).map(|k| p.dynamics.k[i][k] * y[k][c]).sum();
        }
        b[r] = w[i];
    }
    if solve(&mut a, &mut b, m) {
        for (r, yr) in y.iter().enumerate() {
            p.x.vel[r] -= (0..m).map(|c| yr[c] * b[c]).sum::<f64>();
        }
    }
}

/// The wheels whose modes are to be chosen: those stuck, within
/// `AT_REST_RAD_S` of rest, or flagged in `at_rest`.
pub(super) fn at_rest_set(p: &Plant, at_rest: [bool; 4]) -> [bool; 4] {
    let w = p.wheel_speeds(&p.x.vel);
    let mut z = [false; 4];
    for i in 0..4 {
        // `|`, not `||`: no branches.
        z[i] = at_rest[i] | (p.modes[i] == WheelMode::Stuck) | (w[i].abs() <= AT_REST_RAD_S);
    }
    z
}

/// Chooses the wheels' modes (model docs): every wheel at rest (stuck,
/// within `AT_REST_RAD_S`, or flagged in `at_rest`) is assigned stuck,
/// forward or backward; the first self-consistent assignment with the
/// most stuck wheels wins.
pub(super) fn resolve(p: &mut Plant, at_rest: [bool; 4]) {
    let z = at_rest_set(p, at_rest);
    if !z.iter().any(|&b| b) {
        return;
    }
    project(p, z);
    let w = p.wheel_speeds(&p.x.vel);
    let (zi, n) = indices(&z);
    let zi = &zi[..n];
    let mut base = p.modes;
    for i in 0..4 {
        if !z[i] {
            base[i] = if w[i] > 0.0 {
                WheelMode::Forward
            } else {
                WheelMode::Backward
            };
        }
    }
    if let Some(modes) = release_most_violated(p, base, &z) {
        set_modes(p, modes);
        return;
    }
    let total = 3usize.pow(n as u32);
    let mut best: Option<(f64, [WheelMode; 4])> = None;
    let mut chosen = None;
    'levels: for n_stuck in (0..=n).rev() {
        for code in 0..total {
            let mut modes = base;
            let mut c = code;
            let mut stuck_here = 0;
            for &i in zi {
                modes[i] = match c % 3 {
                    0 => {
                        stuck_here += 1;
                        WheelMode::Stuck
                    }
                    1 => WheelMode::Forward,
                    _ => WheelMode::Backward,
                };
                c /= 3;
            }
            if stuck_here != n_stuck {
                continue;
            }
            let violation = violation(p, &modes, &z);
            if violation <= 0.0 {
                chosen = Some(modes);
                break 'levels;
            }
            if best.is_none_or(|(v, _)| violation < v) {
                best = Some((violation, modes));
            }
        }
    }
    let modes = match (chosen, best) {
        (Some(m), _) => m,
        (None, Some((_, m))) => {
            p.fallbacks += 1;
            m
        }
        (None, None) => base,
    };
    set_modes(p, modes);
}

pub(super) fn set_modes(p: &mut Plant, modes: [WheelMode; 4]) {
    p.modes = modes;
    let mut stuck = [false; 4];
    for i in 0..4 {
        stuck[i] = modes[i] == WheelMode::Stuck;
    }
    project(p, stuck);
}

/// The compliant-limit choice: start with every wheel at rest stuck;
/// while some stuck wheel needs more friction than it has, release the
/// most overloaded ones (ties together, so symmetric loads break away
/// symmetrically), each slipping the way its friction was pushing.
/// With all four stuck the static friction is spread as evenly as the
/// kinematics allow (the Chebyshev point of the one-parameter family),
/// and at least two wheels go (three stuck wheels fix the chassis).
/// `None` if the result is not self-consistent.
pub(super) fn release_most_violated(
    p: &Plant,
    base: [WheelMode; 4],
    z: &[bool; 4],
) -> Option<[WheelMode; 4]> {
    let mut modes = base;
    for i in 0..4 {
        if z[i] {
            modes[i] = WheelMode::Stuck;
        }
    }
    for _ in 0..4 {
        let mut is_stuck = [false; 4];
        for i in 0..4 {
            is_stuck[i] = modes[i] == WheelMode::Stuck;
        }
        let (stuck, ns) = indices(&is_stuck);
        let stuck = &stuck[..ns];
        if ns == 0 {
            break;
        }
        let (f, ok) = if ns == 4 {
            let q = p.free_force(&p.x, &modes);
            if p.rest_friction(&q).1 {
                // Rest holds: all four stay stuck, and `violation` of
                // these modes is −1 (the same test).
                return Some(modes);
            }
            (even_rest_friction(p, &q), false)
        } else {
            let (acc, f) = p.accel(&p.x, &modes);
            if !acc.iter().all(|a| a.is_finite()) {
                return None;
            }
            let ok = stuck.iter().all(|&i| f[i].abs() <= p.stiction_bound(i));
            (f, ok)
        };
        if ok {
            break;
        }
        let ratio = |i: usize| f[i].abs() / p.stiction_bound(i);
        // Stable insertion sort, most overloaded first.
        let mut order = [0usize; 4];
        order[..ns].copy_from_slice(stuck);
        for a in 1..ns {
            let mut b = a;
            while b > 0 && ratio(order[b]).total_cmp(&ratio(order[b - 1])).is_gt() {
                order.swap(b, b - 1);
                b -= 1;
            }
        }
        let top = ratio(order[0]);
        let mut release = [false; 4];
        let mut n_release = 0;
        for &i in &order[..ns] {
            if ratio(i) >= top * (1.0 - 1e-9) {
                release[i] = true;
                n_release += 1;
            }
        }
        if ns == 4 && n_release < 2 {
            release[order[1]] = true;
        }
        for i in (0..4).filter(|&i| release[i]) {
            modes[i] = if f[i] >= 0.0 {
                WheelMode::Forward
            } else {
                WheelMode::Backward
            };
        }
    }
    (violation(p, &modes, z) <= 0.0).then_some(modes)
}

/// Static friction holding the chassis at rest under `q` with the
/// largest load ratio `|f_i|/F_s,i` as small as possible.
pub(super) fn even_rest_friction(p: &Plant, q: &[f64; 3]) -> [f64; 4] {
    let (f0, _) = p.rest_friction(q);
    // f(t) = f0 + t·w; minimise max |f_i(t)|/s_i over the breakpoints.
    let mut s = [0.0; 4];
    for (i, si) in s.iter_mut().enumerate() {
        *si = p.stiction_bound(i);
    }
    let worst = |t: f64| {
        (0..4)
            .map(|i| (f0[i] + t * NULL_TWIST[i]).abs() / s[i])
            .fold(0.0, f64::max)
    };
    // 0, the four zeros, and the 32 pairwise crossings.
    let mut cands = [f64::NAN; 37];
    let mut n = 0;
    let mut push = |t: f64| {
        cands[n] = t;
        n += 1;
    };
    push(0.0);
    for i in 0..4 {
        push(-f0[i] / NULL_TWIST[i]);
        for j in 0..4 {
            // (f0_i + t w_i)/s_i = ±(f0_j + t w_j)/s_j
            for sign in [1.0, -1.0] {
                let den = NULL_TWIST[i] / s[i] - sign * NULL_TWIST[j] / s[j];
                if den != 0.0 {
                    push((sign * f0[j] / s[j] - f0[i] / s[i]) / den);
                }
            }
        }
    }
    let t = cands[..n]
        .iter()
        .copied()
        .filter(|t| t.is_finite())
        .min_by(|a, b| worst(*a).total_cmp(&worst(*b)))
        .unwrap_or(0.0);
    let mut f = f0;
    for i in 0..4 {
        f[i] += t * NULL_TWIST[i];
    }
    f
}

/// How far `modes` is from consistent (≤ 0: consistent).
pub(super) fn violation(p: &Plant, modes: &[WheelMode; 4], z: &[bool; 4]) -> f64 {
    let stuck = modes.iter().filter(|m| **m == WheelMode::Stuck).count();
    if stuck == 3 {
        // Three stuck wheels fix the chassis, so the fourth is at rest
        // too: that case is "all four stuck".
        return f64::INFINITY;
    }
    if stuck == 4 {
        let q = p.free_force(&p.x, modes);
        let (f, ok) = p.rest_friction(&q);
        if ok {
            return -1.0;
        }
        return (0..4)
            .map(|i| (f[i].abs() - p.stiction_bound(i)) / p.stiction_bound(i))
            .fold(f64::NEG_INFINITY, f64::max)
            .max(1e-300);
    }
    let (acc, f) = p.accel(&p.x, modes);
    if !acc.iter().all(|a| a.is_finite()) {
        return f64::INFINITY;
    }
    let wdot = p.wheel_speeds(&acc);
    let mut worst = f64::NEG_INFINITY;
    for i in 0..4 {
        let v = match modes[i] {
            WheelMode::Stuck => (f[i].abs() - p.stiction_bound(i)) / p.stiction_bound(i),
            m if z[i] => {
                // Released from rest: must accelerate the way it is assumed to slip.
                let a = m.sign() * wdot[i];
                if a > 0.0 {
                    -1.0
                } else {
                    1.0 - a
                }
            }
            _ => -1.0,
        };
        worst = worst.max(v);
    }
    worst
}

#[cfg(test)]
mod tests {
    use sph_core::Mecanum;

    use super::super::dynamics::NULL_TWIST;
    use super::super::model::{MotorModel, RobotModel};

    #[test]
    fn null_twist_is_in_the_null_space_of_k_transpose() {
        let motor = MotorModel {
            torque_constant_nm_per_v: 1e-3,
            rotor_inertia_kg_m2: 1e-6,
            viscous_nm_s_per_rad: 1e-5,
            stiction_nm: 1e-3,
            coulomb_nm: 5e-4,
            saturation_v: 10.0,
            delay_s: 0.05,
            backlash_rad: 0.0,
        };
        for (lx, ly) in [(0.1, 0.1), (0.12, 0.07)] {
            let kin = Mecanum::new(lx, ly, 0.038, 75.0).unwrap();
            let k = RobotModel::new(3.8, 0.05, kin, [motor; 4], 0.0, 0.0)
                .unwrap()
                .wheel_matrix();
            for c in 0..3 {
                let s: f64 = (0..4).map(|i| k[i][c] * NULL_TWIST[i]).sum();
                assert!(s.abs() < 1e-9, "{s}");
            }
        }
    }
}
