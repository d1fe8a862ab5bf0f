//! The equations of motion in given wheel modes: the state, the free
//! forces on the chassis, and the constrained acceleration with the stuck
//! wheels' static friction.

// Small dense matrices are clearest with index loops.
#![allow(clippy::needless_range_loop)]

use super::friction::WheelMode;
use super::linalg::solve;
use super::robot::Robot;

#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(super) struct State {
    /// World pose x (m), y (m), yaw (rad).
    pub(super) pose: [f64; 3],
    /// Body velocity u (m/s), w (m/s), r (rad/s).
    pub(super) vel: [f64; 3],
    /// Motor-shaft angles, rad.
    pub(super) theta: [f64; 4],
}

impl State {
    pub(super) fn add_scaled(&self, d: &State, h: f64) -> State {
        let mut s = *self;
        for i in 0..3 {
            s.pose[i] += h * d.pose[i];
            s.vel[i] += h * d.vel[i];
        }
        for i in 0..4 {
            s.theta[i] += h * d.theta[i];
        }
        s
    }

    pub(super) fn is_finite(&self) -> bool {
        self.pose
            .iter()
            .chain(&self.vel)
            .chain(&self.theta)
            .all(|x| x.is_finite())
    }
}

impl Robot {
    pub(super) fn wheel_speeds(&self, v: &[f64; 3]) -> [f64; 4] {
        let mut w = [0.0; 4];
        for (wi, row) in w.iter_mut().zip(&self.k) {
            *wi = row[0] * v[0] + row[1] * v[1] + row[2] * v[2];
        }
        w
    }

    /// Generalised force on the chassis without the stuck wheels' static
    /// friction, body frame.
    pub(super) fn free_force(&self, x: &State, modes: &[WheelMode; 4]) -> [f64; 3] {
        let w = self.wheel_speeds(&x.vel);
        let mut q = self.model.gravity_body(x.pose[2]);
        for i in 0..4 {
            let m = &self.model.motors[i];
            let tau = m.torque_constant_nm_per_v * self.volts[i]
                - m.viscous_nm_s_per_rad * w[i]
                - m.coulomb_nm * modes[i].sign();
            for (j, qj) in q.iter_mut().enumerate() {
                *qj += self.k[i][j] * tau;
            }
        }
        let (mass, u, side, r) = (self.model.mass_kg, x.vel[0], x.vel[1], x.vel[2]);
        q[0] += mass * r * side;
        q[1] -= mass * r * u;
        q
    }

    /// Acceleration and the stuck wheels' static friction in `modes`.
    /// Three or four stuck wheels mean the chassis is at rest.
    pub(super) fn accel(&self, x: &State, modes: &[WheelMode; 4]) -> ([f64; 3], [f64; 4]) {
        let q = self.free_force(x, modes);
        let stuck: Vec<usize> = (0..4).filter(|&i| modes[i] == WheelMode::Stuck).collect();
        let mut f = [0.0; 4];
        if stuck.len() >= 3 {
            let (fs, _) = self.rest_friction(&q);
            return ([0.0; 3], fs);
        }
        let n = 3 + stuck.len();
        let mut a = [[0.0; 5]; 5];
        let mut b = [0.0; 5];
        for r in 0..3 {
            a[r][..3].copy_from_slice(&self.mb[r]);
            b[r] = q[r];
            for (c, &i) in stuck.iter().enumerate() {
                a[r][3 + c] = self.k[i][r];
                a[3 + c][r] = self.k[i][r];
            }
        }
        if !solve(&mut a, &mut b, n) {
            return ([f64::NAN; 3], [f64::NAN; 4]);
        }
        for (c, &i) in stuck.iter().enumerate() {
            f[i] = b[3 + c];
        }
        ([b[0], b[1], b[2]], f)
    }

    /// The state's time derivative in `modes` (stuck wheels' angles held).
    pub(super) fn deriv(&self, x: &State, modes: &[WheelMode; 4]) -> State {
        let (acc, _) = self.accel(x, modes);
        let (s, c) = x.pose[2].sin_cos();
        let (u, w, r) = (x.vel[0], x.vel[1], x.vel[2]);
        let mut theta = self.wheel_speeds(&x.vel);
        for (t, m) in theta.iter_mut().zip(modes) {
            // A stuck wheel's angle is exactly constant (no rounding creep
            // across an encoder edge).
            if *m == WheelMode::Stuck {
                *t = 0.0;
            }
        }
        State {
            pose: [u * c - w * s, u * s + w * c, r],
            vel: acc,
            theta,
        }
    }
}
