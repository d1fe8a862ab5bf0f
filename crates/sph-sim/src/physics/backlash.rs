//! Backlash: a dead zone of total width `b_i` (motor-shaft rad) between
//! each motor's shaft and its wheel. The encoder is on the motor shaft, so
//! the controller sees the rotor, not the wheel.
//!
//! **Where the friction is.** The motor's viscous loss `ν` (bearings and
//! back-EMF) acts on the rotor; Coulomb friction and stiction act on the
//! wheel side (gear output, wheel, rollers), so a wheel keeps its stick/slip
//! modes whether or not its motor touches it.
//!
//! **Out of contact** (the rotor strictly inside its gap) the rotor turns
//! on its own, `J_m·ω̇_r = K_m·V − ν·ω_r` (solved exactly over a step,
//! [`rotor_flow`]), the gap `δ = θ_rotor − θ_wheel` changes by
//! `ω_r − K_i·v`, and the chassis gets no torque, inertia nor viscous loss
//! from that motor (its dynamics are those of the engaged set, factorised
//! once per set: [`Plant::set_engaged`]).
//!
//! **Engagement** (`|δ|` reaches `b/2`) is a plastic impact: rotor and
//! wheel speeds are equalised with the generalised momentum through the
//! gear conserved, `M_b(E∪i)·v⁺ = M_b(E)·v⁻ + K_iᵀ·J_m,i·ω_r⁻`; then the
//! speeds of the wheels held through the impact are projected out (in the
//! kinetic-energy metric): those blocked by an obstacle and the stuck ones
//! with stiction (static friction taken as impulsive, as the blocked
//! wheel's: a rotor hitting a stuck wheel stops with it, and the drive then
//! breaks it away or not); a wheel without stiction takes its share of the
//! impact. Rotors at an edge and not leaving it take part in another's
//! impact.
//!
//! **Separation.** An engaged motor at the edge `s·b/2` (`s = ±1`) pushes
//! its wheel with the contact torque `τ_c = K_m·V − ν·ω − J_m·ω̇` (what
//! rigid gearing delivers); the contact holds while `s·τ_c ≥ 0`. A motor
//! let go leaves its edge at its wheel's speed and must then accelerate
//! into its gap, `s·(ω̇_r − ω̇) ≤ 0`.
//!
//! **Contacts and wheel modes together** ([`resolve`]). At an event (and at
//! a voltage switch) the contacts and the stick/slip modes depend on each
//! other: a wheel's load depends on which motors push it, and a contact's
//! torque on whether its wheel sticks. They are chosen in one enumeration:
//! for each set of contacts kept (the most first), the wheel modes in
//! those contacts by the friction rule (`friction::resolve`), and the first
//! combination whose contacts all satisfy their complementarity conditions
//! wins. If none does, every set of contacts is tried with the modes the
//! rule chose for the others, kept where they are consistent for the wheels
//! too. (A rotor meeting a stuck wheel can tip the chassis past its
//! stiction: kept, its contact would pull on the break-away's faster
//! wheel; let go, the rule finds the chassis at rest again with the rotor
//! pressing. The consistent answer is the break-away with that rotor let
//! go, which only the second pass finds.) If nothing is consistent, the
//! least violating combination is taken (and counted, as the friction
//! fallbacks are). Resolving the two separately (contacts in
//! the old modes, then modes in the new contacts) lets each undo the other
//! at the same instant.

// Small dense matrices are clearest with index loops.
#![allow(clippy::needless_range_loop)]

use super::dynamics::Plant;
use super::friction::{self, AT_REST_RAD_S};
use super::linalg::{mat_vec, V3};
use super::state::{State, WheelMode};

/// Below this `ν·h/J_m` the rotor's flow is summed from its series.
const SERIES_BELOW: f64 = 1e-2;

/// A rotor at an edge of its gap slower than its wheel by at most this
/// (relative to `1 + |ω|`, rad/s) rides there: it takes part in an impact
/// at another motor's edge.
const RIDING_RAD_S: f64 = 1e-6;

/// Share of a motor's largest drive torque (`K_m·V_sat`) by which a
/// contact's complementarity conditions may be missed at a resolution
/// (rounding in the contact torque and the accelerations). A contact found
/// pulling at the event being resolved gets none: it must push to stay.
const CONTACT_TOL: f64 = 1e-9;

/// Motor `i`'s rotor out of contact over `h` s from speed `w0` (rad/s)
/// under the present voltage, exactly: its speed then (rad/s) and the angle
/// it turned (rad). With `a = ν/J_m`, `c = K_m·V/J_m`:
/// `ω(h) = ω₀ + (c − a·ω₀)·φ₁`, `Δθ = ω₀·φ₁ + c·φ₂`, `φ₁ = (1 − e^{−ah})/a`,
/// `φ₂ = (h − φ₁)/a` (their series for small `a·h`).
pub(super) fn rotor_flow(p: &Plant, i: usize, w0: f64, h: f64) -> (f64, f64) {
    let m = &p.model.motors[i];
    let a = m.viscous_nm_s_per_rad / m.rotor_inertia_kg_m2;
    let c = m.torque_constant_nm_per_v * p.volts[i] / m.rotor_inertia_kg_m2;
    let z = a * h;
    let (p1, p2) = if z < SERIES_BELOW {
        // φ₁ = h·Σ(−z)^k/(k+1)!, φ₂ = h²·Σ(−z)^k/(k+2)!.
        let (mut s1, mut s2, mut pow, mut f1, mut f2) = (0.0, 0.0, 1.0, 1.0, 0.5);
        for k in 0..8 {
            s1 += pow * f1;
            s2 += pow * f2;
            pow *= -z;
            f1 /= f64::from(k + 2);
            f2 /= f64::from(k + 3);
        }
        (h * s1, h * h * s2)
    } else {
        let p1 = -(-z).exp_m1() / a;
        (p1, (h - p1) / a)
    };
    (w0 + (c - a * w0) * p1, w0 * p1 + c * p2)
}

/// True if some rotor out of contact turns or is driven (then the plant
/// moves although three or four wheels stick).
pub(super) fn rotors_active(p: &Plant) -> bool {
    p.has_backlash() && (0..4).any(|i| !p.engaged[i] && (p.x.rotor[i] != 0.0 || p.volts[i] != 0.0))
}

/// Wheel `i`'s speed and acceleration at `x` under the chassis
/// acceleration `acc` (zero if it sticks), rad/s and rad/s².
fn wheel_motion(p: &Plant, x: &State, acc: &V3, i: usize) -> (f64, f64) {
    if p.modes[i] == WheelMode::Stuck {
        return (0.0, 0.0);
    }
    let k = &p.dynamics.k[i];
    (
        k[0] * x.vel[0] + k[1] * x.vel[1] + k[2] * x.vel[2],
        k[0] * acc[0] + k[1] * acc[1] + k[2] * acc[2],
    )
}

/// Motor `i`'s margin to leaving its contact at `x` (engaged, with the
/// chassis accelerating by `acc`): `s·τ_c` as a share of its largest drive
/// torque; negative: it pulls, and must separate.
fn pull_margin(p: &Plant, x: &State, acc: &V3, i: usize) -> f64 {
    let m = &p.model.motors[i];
    let (w, wdot) = wheel_motion(p, x, acc, i);
    let tau = m.torque_constant_nm_per_v * p.volts[i]
        - m.viscous_nm_s_per_rad * w
        - m.rotor_inertia_kg_m2 * wdot;
    x.gap[i].signum() * tau / (m.torque_constant_nm_per_v * m.saturation_v)
}

/// Motor `i`'s rotor, out of contact at an edge of its gap at `x`: its
/// acceleration relative to its wheel's towards that edge, as a share of
/// `K_m·V_sat/J_m` (positive: it presses against the edge).
fn press_margin(p: &Plant, x: &State, acc: &V3, i: usize) -> f64 {
    let m = &p.model.motors[i];
    let (_, wdot) = wheel_motion(p, x, acc, i);
    let rotor_acc = (m.torque_constant_nm_per_v * p.volts[i] - m.viscous_nm_s_per_rad * x.rotor[i])
        / m.rotor_inertia_kg_m2;
    x.gap[i].signum() * (rotor_acc - wdot) * m.rotor_inertia_kg_m2
        / (m.torque_constant_nm_per_v * m.saturation_v)
}

/// The smallest margin to a contact event at `x`: for a rotor out of
/// contact the share of its half gap still free, `(b/2 − |δ|)/(b/2)`; for
/// an engaged motor with backlash its pull margin. Negative where a contact
/// is made or lost; NaN if the state is not finite; ∞ without backlash.
pub(super) fn contact_margin(p: &Plant, x: &State) -> f64 {
    let mut g = f64::INFINITY;
    if !p.has_backlash() {
        return g;
    }
    let mut acc: Option<V3> = None;
    for i in 0..4 {
        let half = p.half_gap[i];
        if half == 0.0 {
            continue;
        }
        let gi = if p.engaged[i] {
            let a = *acc.get_or_insert_with(|| p.accel(x, &p.modes).0);
            pull_margin(p, x, &a, i)
        } else {
            (half - x.gap[i].abs()) / half
        };
        if gi.is_nan() {
            return f64::NAN;
        }
        g = g.min(gi);
    }
    g
}

/// The engaged motors with backlash whose contact pulls at the present
/// state (flagged at an event: they must push to stay).
pub(super) fn pulling(p: &Plant) -> [bool; 4] {
    let mut out = [false; 4];
    if !p.has_backlash() {
        return out;
    }
    let acc = p.accel(&p.x, &p.modes).0;
    for i in 0..4 {
        out[i] = p.engaged[i] && p.half_gap[i] > 0.0 && !pull_margin(p, &p.x, &acc, i).ge(&0.0);
    }
    out
}

/// True if rotor `i`, out of contact, is at an edge of its gap and not
/// moving away from it (to rounding).
fn at_edge(p: &Plant, i: usize) -> bool {
    let half = p.half_gap[i];
    if half == 0.0 || p.engaged[i] || p.x.gap[i].abs() < half * (1.0 - 1e-12) {
        return false;
    }
    let w = wheel_motion(p, &p.x, &[0.0; 3], i).0;
    let rel = p.x.gap[i].signum() * (p.x.rotor[i] - w);
    rel >= -RIDING_RAD_S * (1.0 + w.abs())
}

/// The rotors that reached an edge of their gap (and those riding at an
/// edge with them) engage together in a plastic impact conserving the
/// generalised momentum through the gears; blocked and stuck wheels hold
/// through it, and wheels it sets moving slip their way.
fn impact(p: &mut Plant) {
    let before = p.engaged_mask();
    let hit =
        (0..4).any(|i| p.half_gap[i] > 0.0 && !p.engaged[i] && p.x.gap[i].abs() >= p.half_gap[i]);
    if !hit {
        return;
    }
    let mut mask = before;
    for i in 0..4 {
        if at_edge(p, i) {
            mask |= 1 << i;
        }
    }
    if mask == before {
        return;
    }
    let mut q = mat_vec(&p.dynamics.mb, &p.x.vel);
    for i in (0..4).filter(|&i| (mask & !before) & (1 << i) != 0) {
        let jw = p.model.motors[i].rotor_inertia_kg_m2 * p.x.rotor[i];
        for r in 0..3 {
            q[r] += p.dynamics.k[i][r] * jw;
        }
        p.x.gap[i] = p.half_gap[i].copysign(p.x.gap[i]);
        p.x.rotor[i] = 0.0;
    }
    p.set_engaged(mask);
    p.x.vel = mat_vec(&p.dynamics.mb_inv, &q);
    let mut hold = p.blocked;
    for i in 0..4 {
        hold[i] |= p.modes[i] == WheelMode::Stuck && p.model.motors[i].stiction_nm > 0.0;
    }
    friction::project(p, hold);
    let w = p.wheel_speeds(&p.x.vel);
    for i in 0..4 {
        if !hold[i] && w[i].abs() > AT_REST_RAD_S {
            p.modes[i] = if w[i] > 0.0 {
                WheelMode::Forward
            } else {
                WheelMode::Backward
            };
        }
    }
}

/// How far the contacts of `p` are from their complementarity conditions
/// (≤ 0: consistent): each motor in `cand` kept in contact (not in `off`)
/// must push, with [`CONTACT_TOL`] unless it is `pulling`; each let go must
/// not press against its edge.
fn contact_violation(p: &Plant, cand: usize, off: usize, pulling: &[bool; 4]) -> f64 {
    let acc = p.accel(&p.x, &p.modes).0;
    let mut worst = f64::NEG_INFINITY;
    for i in (0..4).filter(|&i| cand & (1 << i) != 0) {
        let v = if off & (1 << i) == 0 {
            let need = if pulling[i] { 0.0 } else { -CONTACT_TOL };
            need - pull_margin(p, &p.x, &acc, i)
        } else {
            press_margin(p, &p.x, &acc, i) - CONTACT_TOL
        };
        // NaN is the worst.
        worst = if v.is_nan() {
            f64::INFINITY
        } else {
            worst.max(v)
        };
    }
    worst
}

/// `p` with the motors of `off` (engaged, of `full`) let go, each leaving
/// its edge at its wheel's speed (`speeds`).
fn released(p: &Plant, full: usize, off: usize, speeds: &[f64; 4]) -> Plant {
    let mut t = p.clone();
    if off != 0 {
        t.set_engaged(full & !off);
        for i in (0..4).filter(|&i| off & (1 << i) != 0) {
            t.x.rotor[i] = speeds[i];
        }
    }
    t
}

/// Chooses the contacts and the wheel modes together (module docs): the
/// rotors that reached their edges engage (an impact), then for each set
/// of engaged motors with backlash let go (the fewest first) the wheel
/// modes are chosen by `friction::resolve` (`at_rest` as there), and the
/// first consistent combination is taken. `pulling`: the contacts found
/// pulling at the event. Without backlash, `friction::resolve` alone.
pub(super) fn resolve(p: &mut Plant, at_rest: [bool; 4], pulling: [bool; 4]) {
    if !p.has_backlash() {
        friction::resolve(p, at_rest);
        return;
    }
    impact(p);
    let full = p.engaged_mask();
    let mut cand = 0usize;
    for i in 0..4 {
        if p.engaged[i] && p.half_gap[i] > 0.0 {
            cand |= 1 << i;
        }
    }
    let speeds = {
        let mut w = p.wheel_speeds(&p.x.vel);
        for i in 0..4 {
            if p.modes[i] == WheelMode::Stuck {
                w[i] = 0.0;
            }
        }
        w
    };
    // First the wheel modes the friction rule chooses in each set of
    // contacts; then every combination of a set of contacts with any of
    // those modes that is consistent for the wheels too.
    let mut trials: [Option<Plant>; 16] = Default::default();
    let mut order = [0usize; 16];
    let mut n = 0;
    for n_off in 0..=cand.count_ones() {
        for off in 0..16usize {
            if off & !cand == 0 && off.count_ones() == n_off {
                order[n] = off;
                n += 1;
            }
        }
    }
    let mut best: Option<(f64, Plant)> = None;
    for &off in &order[..n] {
        let mut t = released(p, full, off, &speeds);
        friction::resolve(&mut t, at_rest);
        let v = contact_violation(&t, cand, off, &pulling);
        if v <= 0.0 {
            *p = t;
            return;
        }
        if best.as_ref().is_none_or(|(bv, _)| v < *bv) {
            best = Some((v, t.clone()));
        }
        trials[off] = Some(t);
    }
    for &off in &order[..n] {
        for other in order[..n].iter().filter(|&&o| o != off) {
            let Some(modes) = trials[*other].as_ref().map(|t| t.modes) else {
                continue;
            };
            if trials[off].as_ref().is_some_and(|t| t.modes == modes) {
                continue;
            }
            let mut t = released(p, full, off, &speeds);
            let z = friction::at_rest_set(&t, at_rest);
            friction::project(&mut t, z);
            if friction::violation(&t, &modes, &z) > 0.0 {
                continue;
            }
            friction::set_modes(&mut t, modes);
            if contact_violation(&t, cand, off, &pulling) <= 0.0 {
                *p = t;
                return;
            }
        }
    }
    if let Some((_, t)) = best {
        *p = t;
        p.fallbacks += 1;
    }
}
