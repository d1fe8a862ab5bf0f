//! The equations of motion in given wheel modes: the state, the free
//! forces on the chassis, and the constrained acceleration with the stuck
//! wheels' static friction, from matrices factorised once per set of stuck
//! wheels (16 sets) when the robot is built.

// Small dense matrices are clearest with index loops.
#![allow(clippy::needless_range_loop)]

use super::linalg::{inf_norm, mat_mul, mat_vec, solve, M3, V3};
use super::model::RobotModel;
use super::state::{stuck_mask, State, WheelMode};
use super::trig;
use sph_core::GRAVITY_M_S2;
use std::sync::Arc;

/// The holding torque of a wheel blocked by an obstacle, N·m at the motor
/// shaft: finite (the mode rules divide by it), and far beyond anything a
/// motor or the chassis' weight can exert.
pub(super) const BLOCKED_NM: f64 = 1e9;

/// Share of its stiction a stuck wheel loses while the event that found it
/// past its limit is resolved. The event is located where the load crosses
/// the limit; removing the wheel's residual speed there (`project`) moves
/// the load by rounding, and without a margin it can fall back just under
/// the limit: the wheel stays stuck, the next step finds it past the limit
/// again at the same instant, and the integration stalls.
const BREAK_MARGIN: f64 = 1e-7;

/// Null vector of `Kᵀ`: the internal "twist" of the four wheels.
pub(super) const NULL_TWIST: [f64; 4] = [1.0, 1.0, -1.0, -1.0];

/// The constrained dynamics of one set of stuck wheels (at most two: three
/// stuck wheels fix the chassis).
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct StuckSet {
    /// `v̇ = G·Q` for a free force `Q` (`G` = the inverse mass matrix
    /// restricted to the motions the stuck wheels allow).
    pub(super) g: M3,
    /// `f = H·Q`: the stuck wheels' static friction (zero rows for the
    /// others).
    pub(super) h: [[f64; 3]; 4],
    /// The part of `v̇` linear in `v`: `A = −G·Kᵀ·diag(ν)·K`.
    pub(super) a: M3,
    /// `‖A‖∞`, 1/s: the fastest rate of the linear part.
    pub(super) rate_per_s: f64,
    /// False if the constrained system is singular.
    pub(super) ok: bool,
}

/// What the robot's parameters fix once for one set of motors engaged with
/// their wheels (all four without backlash): `K`, the mass matrix, one
/// [`StuckSet`] per set of stuck wheels, the rest-friction map.
#[derive(Debug, Clone)]
pub(super) struct Dynamics {
    /// The wheel matrix `K`.
    pub(super) k: [[f64; 3]; 4],
    /// `M_b = M_rb + Σ_engaged K_iᵀ·J_m,i·K_i`.
    pub(super) mb: M3,
    /// `M_b⁻¹`.
    pub(super) mb_inv: M3,
    /// Indexed by [`stuck_mask`]; sets of three or four are unused.
    pub(super) sets: [StuckSet; 16],
    /// `K·(KᵀK)⁻¹`: the minimum-norm `f` with `Kᵀf = q` is `P·q`.
    pub(super) rest_pinv: [[f64; 3]; 4],
    /// False if `KᵀK` is singular.
    pub(super) rest_ok: bool,
    /// Gravity along the slope, `M·g·sin α`, N.
    pub(super) slope_n: f64,
}

/// Solves the `n×n` system `a` for each unit vector of the first three
/// coordinates; the columns of the solutions, or `None` if singular.
fn unit_solves(a: &[[f64; 5]; 5], n: usize) -> Option<[[f64; 3]; 5]> {
    let mut out = [[0.0; 3]; 5];
    for c in 0..3 {
        let mut aa = *a;
        let mut b = [0.0; 5];
        b[c] = 1.0;
        if !solve(&mut aa, &mut b, n) {
            return None;
        }
        for r in 0..n {
            out[r][c] = b[r];
        }
    }
    Some(out)
}

impl Dynamics {
    /// Factorises everything for `model` with the motors in the bit mask
    /// `engaged` in contact with their wheels (the others add neither
    /// inertia nor viscous loss to the chassis); `None` if the mass matrix
    /// is singular.
    pub(super) fn new(model: &RobotModel, engaged: usize) -> Option<Self> {
        let k = model.wheel_matrix();
        let mut mb = [[0.0; 3]; 3];
        mb[0][0] = model.mass_kg;
        mb[1][1] = model.mass_kg;
        mb[2][2] = model.yaw_inertia_kg_m2;
        let mut d = [[0.0; 3]; 3];
        for (i, row) in k.iter().enumerate() {
            if engaged & (1 << i) == 0 {
                continue;
            }
            let j_m = model.motors[i].rotor_inertia_kg_m2;
            let nu = model.motors[i].viscous_nm_s_per_rad;
            for a in 0..3 {
                for b in 0..3 {
                    mb[a][b] += row[a] * j_m * row[b];
                    d[a][b] += row[a] * nu * row[b];
                }
            }
        }
        let mut a5 = [[0.0; 5]; 5];
        for r in 0..3 {
            a5[r][..3].copy_from_slice(&mb[r]);
        }
        let inv = unit_solves(&a5, 3)?;
        let mb_inv = [inv[0], inv[1], inv[2]];
        let mut sets = [StuckSet::default(); 16];
        for (mask, set) in sets.iter_mut().enumerate() {
            let n_stuck = (mask as u32).count_ones() as usize;
            if n_stuck >= 3 {
                continue;
            }
            // The KKT system [M_b K_sᵀ; K_s 0]·[v̇; f] = [Q; 0].
            let mut a = a5;
            for (c, i) in (0..4).filter(|&i| mask & (1 << i) != 0).enumerate() {
                for r in 0..3 {
                    a[r][3 + c] = k[i][r];
                    a[3 + c][r] = k[i][r];
                }
            }
            let Some(sol) = unit_solves(&a, 3 + n_stuck) else {
                continue;
            };
            set.g = [sol[0], sol[1], sol[2]];
            let mut c = 0;
            for i in 0..4 {
                if mask & (1 << i) != 0 {
                    set.h[i] = sol[3 + c];
                    c += 1;
                }
            }
            let gd = mat_mul(&set.g, &d);
            for r in 0..3 {
                for c in 0..3 {
                    set.a[r][c] = -gd[r][c];
                }
            }
            set.rate_per_s = inf_norm(&set.a);
            set.ok = set.g.iter().flatten().all(|x| x.is_finite());
        }
        let mut ktk = [[0.0; 5]; 5];
        for r in 0..3 {
            for c in 0..3 {
                ktk[r][c] = (0..4).map(|i| k[i][r] * k[i][c]).sum();
            }
        }
        let (rest_pinv, rest_ok) = match unit_solves(&ktk, 3) {
            Some(s) => {
                let inv = [s[0], s[1], s[2]];
                let mut p = [[0.0; 3]; 4];
                for i in 0..4 {
                    p[i] = mat_vec(&transpose(&inv), &k[i]);
                }
                (p, true)
            }
            None => ([[f64::NAN; 3]; 4], false),
        };
        Some(Dynamics {
            k,
            mb,
            mb_inv,
            sets,
            rest_pinv,
            rest_ok,
            // As `RobotModel::gravity_body` has it.
            slope_n: model.mass_kg * GRAVITY_M_S2 * model.slope_rad.sin(),
        })
    }

    pub(super) fn wheel_speeds(&self, v: &V3) -> [f64; 4] {
        let mut w = [0.0; 4];
        for (wi, row) in w.iter_mut().zip(&self.k) {
            *wi = row[0] * v[0] + row[1] * v[1] + row[2] * v[2];
        }
        w
    }
}

fn transpose(m: &M3) -> M3 {
    let mut t = [[0.0; 3]; 3];
    for r in 0..3 {
        for c in 0..3 {
            t[r][c] = m[c][r];
        }
    }
    t
}

/// Gravity in the body frame and the yaw's sine and cosine, for one yaw.
#[derive(Debug, Clone, Copy)]
pub(super) struct Gravity {
    /// The yaw these are for, rad.
    pub(super) yaw_rad: f64,
    /// Gravity along the slope in the body frame, N.
    pub(super) body_n: V3,
    /// `sin ψ`, `cos ψ`.
    pub(super) sin_cos: (f64, f64),
}

impl Gravity {
    /// At yaw `yaw_rad` for the slope force `slope_n` ([`Dynamics::slope_n`]):
    /// [`RobotModel::gravity_body`] (the sines and cosines of small angles
    /// by `trig::sin_cos`).
    pub(super) fn at(model: &RobotModel, slope_n: f64, yaw_rad: f64) -> Self {
        let sin_cos = trig::sin_cos(yaw_rad);
        let beta = model.ascent_heading_rad;
        // With the ascent straight ahead (β = +0) and ψ ≠ 0, β − ψ is −ψ
        // exactly, and sine and cosine are odd and even to the bit: ψ's
        // own serve (one `sin_cos` instead of two).
        let (sa, ca) = if beta.to_bits() == 0 && yaw_rad != 0.0 {
            (-sin_cos.0, sin_cos.1)
        } else {
            trig::sin_cos(beta - yaw_rad)
        };
        Gravity {
            yaw_rad,
            body_n: [-slope_n * ca, -slope_n * sa, 0.0],
            sin_cos,
        }
    }
}

/// The plant in its present inputs: the parameters, their factorisation,
/// the state, the voltages at the terminals, the blocked wheels; and the
/// forces, accelerations and static friction in given wheel modes. The
/// integrators and the mode resolution are functions of it.
#[derive(Debug, Clone)]
pub(super) struct Plant {
    pub(super) model: RobotModel,
    pub(super) dynamics: Dynamics,
    /// Gravity and the yaw's sine and cosine at the current yaw.
    pub(super) gravity: Gravity,
    pub(super) x: State,
    pub(super) modes: [WheelMode; 4],
    /// Simulated time, s.
    pub(super) t_s: f64,
    /// Voltages at the terminals, V.
    pub(super) volts: [f64; 4],
    /// Stick/slip events so far.
    pub(super) events: u64,
    /// Mode resolutions without a consistent assignment so far.
    pub(super) fallbacks: u64,
    /// Wheels blocked by an obstacle: stuck, held whatever the torque.
    pub(super) blocked: [bool; 4],
    /// Stuck wheels found past their limit at the event being resolved
    /// (`integrate::take_event`): while it is resolved they keep only
    /// `1 − BREAK_MARGIN` of their stiction.
    pub(super) breaking: [bool; 4],
    /// Half of each motor's backlash, rad (0: rigidly geared).
    pub(super) half_gap: [f64; 4],
    /// The motors in contact with their wheels (all, without backlash).
    pub(super) engaged: [bool; 4],
    /// With backlash, the dynamics of each set of engaged motors (indexed
    /// by its bit mask), shared by copies of the plant; `None` without.
    pub(super) by_engaged: Option<Arc<[Dynamics]>>,
}

impl Plant {
    /// At rest at the origin, all voltages zero, every wheel stuck (the
    /// modes not yet resolved); `None` if the mass matrix is singular.
    pub(super) fn new(model: RobotModel) -> Option<Self> {
        let dynamics = Dynamics::new(&model, 0b1111)?;
        let gravity = Gravity::at(&model, dynamics.slope_n, 0.0);
        let half_gap = model.motors.map(|m| 0.5 * m.backlash_rad);
        let by_engaged = if half_gap.iter().any(|&h| h > 0.0) {
            let mut sets = Vec::with_capacity(16);
            for mask in 0..16 {
                sets.push(Dynamics::new(&model, mask)?);
            }
            Some(Arc::from(sets))
        } else {
            None
        };
        let mut plant = Plant {
            model,
            dynamics,
            gravity,
            x: State::default(),
            modes: [WheelMode::Stuck; 4],
            t_s: 0.0,
            volts: [0.0; 4],
            events: 0,
            fallbacks: 0,
            blocked: [false; 4],
            breaking: [false; 4],
            half_gap,
            engaged: [true; 4],
            by_engaged,
        };
        // Each rotor with backlash starts in the middle of its gap.
        let rigid = (0..4)
            .filter(|&i| half_gap[i] == 0.0)
            .fold(0, |m, i| m | (1 << i));
        plant.set_engaged(rigid);
        Some(plant)
    }

    /// True if some motor has backlash.
    pub(super) fn has_backlash(&self) -> bool {
        self.by_engaged.is_some()
    }

    /// The bit mask of the engaged motors.
    pub(super) fn engaged_mask(&self) -> usize {
        (0..4)
            .filter(|&i| self.engaged[i])
            .fold(0, |m, i| m | (1 << i))
    }

    /// Puts the motors of the bit mask `mask` in contact with their wheels,
    /// the others out, and takes that set's dynamics (with backlash; without,
    /// every motor is always engaged).
    pub(super) fn set_engaged(&mut self, mask: usize) {
        if let Some(sets) = &self.by_engaged {
            for i in 0..4 {
                self.engaged[i] = mask & (1 << i) != 0;
            }
            self.dynamics = sets[mask].clone();
        }
    }

    pub(super) fn wheel_speeds(&self, v: &V3) -> [f64; 4] {
        self.dynamics.wheel_speeds(v)
    }

    /// Gravity for `yaw_rad`: the cached one while the yaw has not moved.
    pub(super) fn gravity(&self, yaw_rad: f64) -> Gravity {
        if yaw_rad == self.gravity.yaw_rad {
            self.gravity
        } else {
            Gravity::at(&self.model, self.dynamics.slope_n, yaw_rad)
        }
    }

    /// Brings the cached gravity to the current yaw.
    pub(super) fn refresh_gravity(&mut self) {
        if self.x.pose[2] != self.gravity.yaw_rad {
            self.gravity = Gravity::at(&self.model, self.dynamics.slope_n, self.x.pose[2]);
        }
    }

    /// The part of each wheel's torque that does not depend on the motion
    /// (drive, if its motor is engaged, and kinetic friction), N·m.
    pub(super) fn wheel_drive(&self, modes: &[WheelMode; 4]) -> [f64; 4] {
        let mut tau = [0.0; 4];
        for i in 0..4 {
            let m = &self.model.motors[i];
            tau[i] = if self.engaged[i] {
                m.torque_constant_nm_per_v * self.volts[i] - m.coulomb_nm * modes[i].sign()
            } else {
                -m.coulomb_nm * modes[i].sign()
            };
        }
        tau
    }

    /// Generalised force on the chassis without the stuck wheels' static
    /// friction, body frame.
    pub(super) fn free_force(&self, x: &State, modes: &[WheelMode; 4]) -> V3 {
        let w = self.wheel_speeds(&x.vel);
        let mut q = self.gravity(x.pose[2]).body_n;
        for i in 0..4 {
            let m = &self.model.motors[i];
            let tau = if self.engaged[i] {
                m.torque_constant_nm_per_v * self.volts[i]
                    - m.viscous_nm_s_per_rad * w[i]
                    - m.coulomb_nm * modes[i].sign()
            } else {
                -m.coulomb_nm * modes[i].sign()
            };
            for (j, qj) in q.iter_mut().enumerate() {
                *qj += self.dynamics.k[i][j] * tau;
            }
        }
        let (mass, u, side, r) = (self.model.mass_kg, x.vel[0], x.vel[1], x.vel[2]);
        q[0] += mass * r * side;
        q[1] -= mass * r * u;
        q
    }

    /// Acceleration and the stuck wheels' static friction in `modes`.
    /// Three or four stuck wheels mean the chassis is at rest.
    pub(super) fn accel(&self, x: &State, modes: &[WheelMode; 4]) -> (V3, [f64; 4]) {
        let q = self.free_force(x, modes);
        self.accel_under(&q, modes)
    }

    /// [`accel`](Plant::accel) for a given free force `q`.
    pub(super) fn accel_under(&self, q: &V3, modes: &[WheelMode; 4]) -> (V3, [f64; 4]) {
        let mask = stuck_mask(modes);
        if mask.count_ones() >= 3 {
            let (fs, _) = self.rest_friction(q);
            return ([0.0; 3], fs);
        }
        let set = &self.dynamics.sets[mask];
        if !set.ok {
            return ([f64::NAN; 3], [f64::NAN; 4]);
        }
        let mut f = [0.0; 4];
        for i in 0..4 {
            if mask & (1 << i) != 0 {
                f[i] = set.h[i][0] * q[0] + set.h[i][1] * q[1] + set.h[i][2] * q[2];
            }
        }
        (mat_vec(&set.g, q), f)
    }

    /// The state's time derivative in `modes` (stuck wheels' angles held).
    pub(super) fn deriv(&self, x: &State, modes: &[WheelMode; 4]) -> State {
        let (acc, _) = self.accel(x, modes);
        let (s, c) = self.gravity(x.pose[2]).sin_cos;
        let (u, w, r) = (x.vel[0], x.vel[1], x.vel[2]);
        let mut theta = self.wheel_speeds(&x.vel);
        for (t, m) in theta.iter_mut().zip(modes) {
            // A stuck wheel's angle is exactly constant (no rounding creep
            // across an encoder edge).
            if *m == WheelMode::Stuck {
                *t = 0.0;
            }
        }
        let mut rotor = [0.0; 4];
        let mut gap = [0.0; 4];
        for i in 0..4 {
            if !self.engaged[i] {
                // Out of contact: the rotor turns on its own, the encoder
                // with it, and the gap takes the difference.
                let m = &self.model.motors[i];
                rotor[i] = (m.torque_constant_nm_per_v * self.volts[i]
                    - m.viscous_nm_s_per_rad * x.rotor[i])
                    / m.rotor_inertia_kg_m2;
                gap[i] = x.rotor[i] - theta[i];
                theta[i] = x.rotor[i];
            }
        }
        State {
            pose: [u * c - w * s, u * s + w * c, r],
            vel: acc,
            theta,
            rotor,
            gap,
        }
    }

    /// The friction limit a stuck wheel may use (with a relative tolerance
    /// so that a just-accepted mode is not rejected by rounding).
    pub(super) fn stiction_bound(&self, i: usize) -> f64 {
        if self.blocked[i] {
            return BLOCKED_NM;
        }
        if self.breaking[i] {
            return self.model.motors[i].stiction_nm * (1.0 - BREAK_MARGIN);
        }
        self.model.motors[i].stiction_nm * (1.0 + 1e-9) + 1e-15
    }

    /// Static friction holding the chassis at rest under `q`, and whether it
    /// is admissible: `Kᵀf = q`, `f = f_p + t·(1,1,−1,−1)`, choosing the
    /// admissible `t` nearest the minimum-norm solution.
    pub(super) fn rest_friction(&self, q: &[f64; 3]) -> ([f64; 4], bool) {
        if !self.dynamics.rest_ok {
            return ([f64::NAN; 4], false);
        }
        let mut fp = [0.0; 4];
        for (fi, p) in fp.iter_mut().zip(&self.dynamics.rest_pinv) {
            *fi = p[0] * q[0] + p[1] * q[1] + p[2] * q[2];
        }
        let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
        for i in 0..4 {
            let s = self.stiction_bound(i);
            let (mut t0, mut t1) = ((-s - fp[i]) / NULL_TWIST[i], (s - fp[i]) / NULL_TWIST[i]);
            if t0 > t1 {
                std::mem::swap(&mut t0, &mut t1);
            }
            lo = lo.max(t0);
            hi = hi.min(t1);
        }
        let ok = lo <= hi;
        let t = if ok {
            0.0f64.clamp(lo, hi)
        } else {
            0.5 * (lo + hi)
        };
        let mut f = fp;
        for i in 0..4 {
            f[i] += t * NULL_TWIST[i];
        }
        (f, ok)
    }
}

#[cfg(test)]
mod tests {
    use sph_core::Mecanum;

    use super::super::model::{MotorModel, RobotModel};
    use super::{Dynamics, Gravity};

    #[test]
    fn gravity_is_the_models_to_the_last_bit() {
        let motor = MotorModel {
            torque_constant_nm_per_v: 1.74e-3,
            rotor_inertia_kg_m2: 1e-6,
            viscous_nm_s_per_rad: 1e-5,
            stiction_nm: 1.5e-3,
            coulomb_nm: 5e-4,
            saturation_v: 8.7,
            delay_s: 0.05,
            backlash_rad: 0.0,
        };
        let kin = Mecanum::new(0.1, 0.1, 0.038, 75.0).unwrap();
        for (slope, beta) in [
            (0.26, 0.0),
            (0.26, -0.0),
            (0.0, 0.0),
            (0.1, 0.4),
            (0.2, -2.0),
        ] {
            let model = RobotModel::new(7.08, 0.05, kin, [motor; 4], slope, beta).unwrap();
            let d = Dynamics::new(&model, 0b1111).unwrap();
            // Yaws of every size and sign, and the zeros.
            let mut yaws = vec![0.0, -0.0, 1e-300, -1e-12, 3.0, -3.0, 100.0];
            let mut y = 1e-9f64;
            while y < 50.0 {
                yaws.push(y);
                yaws.push(-y * 1.37);
                y *= 1.013;
            }
            for yaw in yaws {
                let g = Gravity::at(&model, d.slope_n, yaw);
                let want = model.gravity_body(yaw);
                // Equal, or one unit in the last place apart (a small angle's
                // sine by its polynomial, `trig`), and the zeros' signs kept.
                let ulp = |a: f64, b: f64| (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs();
                for j in 0..3 {
                    assert!(
                        ulp(g.body_n[j], want[j]) <= 1,
                        "slope {slope}, β {beta}, ψ {yaw}"
                    );
                }
                let (s, c) = yaw.sin_cos();
                assert!(
                    ulp(g.sin_cos.0, s) <= 1 && ulp(g.sin_cos.1, c) <= 1,
                    "ψ {yaw}"
                );
                if yaw.abs() > 1.0 / 512.0 {
                    assert_eq!(g.body_n.map(f64::to_bits), want.map(f64::to_bits));
                    assert_eq!(g.sin_cos, (s, c));
                }
            }
        }
    }
}
