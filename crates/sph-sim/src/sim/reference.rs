//! The world-frame reference pose: the body-frame move integrated through
//! its own yaw, `ṗ* = R(ψ*(t))·v*(t)` (closed form without rotation,
//! Simpson's rule on steps of at most `h_s` otherwise).

use sph_core::BodyMove;

/// The reference pose along a move, evaluated at non-decreasing times.
pub(super) struct ReferencePose {
    mv: BodyMove,
    h_s: f64,
    rotates: bool,
    t_s: f64,
    p: [f64; 2],
}

impl ReferencePose {
    pub(super) fn new(mv: &BodyMove, h_s: f64) -> Self {
        let (_, _, yaw_end) = mv.displacement(mv.total_s());
        ReferencePose {
            mv: *mv,
            h_s,
            rotates: yaw_end != 0.0,
            t_s: 0.0,
            p: [0.0; 2],
        }
    }

    fn world_velocity(&self, t: f64) -> [f64; 2] {
        let (vx, vy, _) = self.mv.velocity(t);
        let (_, _, yaw) = self.mv.displacement(t);
        let (s, c) = yaw.sin_cos();
        [vx * c - vy * s, vx * s + vy * c]
    }

    /// Pose `[x_m, y_m, yaw_rad]` at `t_s` (non-decreasing calls).
    pub(super) fn at(&mut self, t_s: f64) -> [f64; 3] {
        let (x, y, yaw) = self.mv.displacement(t_s);
        if !self.rotates {
            return [x, y, yaw];
        }
        if t_s > self.t_s {
            let n = (((t_s - self.t_s) / self.h_s).ceil() as usize).max(1);
            let h = (t_s - self.t_s) / n as f64;
            for j in 0..n {
                let a = self.t_s + j as f64 * h;
                let (v0, vm, v1) = (
                    self.world_velocity(a),
                    self.world_velocity(a + 0.5 * h),
                    self.world_velocity(a + h),
                );
                for d in 0..2 {
                    self.p[d] += h / 6.0 * (v0[d] + 4.0 * vm[d] + v1[d]);
                }
            }
            self.t_s = t_s;
        }
        [self.p[0], self.p[1], yaw]
    }
}
