//! The plant: a rigid Mecanum chassis on an inclined plane, four motors,
//! each with its own continuous input delay, saturation, viscous and
//! Coulomb friction and stiction, under perfect grip.
//!
//! # Model
//!
//! **Coordinates.** World (plane) pose `(x, y, ψ)`; body-frame velocity
//! `v = (u, w, r)` (forward m/s, left m/s, yaw rate rad/s). Perfect grip ties
//! the motor-shaft speeds to the chassis by the Mecanum inverse kinematics
//! (model.md §10), `ω = K·v` with `K` the 4×3 matrix of
//! [`Mecanum::inverse`] (rows FL, FR, BL, BR, entries `±n/R`, `±n·l/R`).
//!
//! **Dynamics.** Each motor (eq. 3–4, motor frame) delivers to its wheel
//! `τ_i = K_m,i·V_i − ν_i·ω_i − f_i − J_m,i·ω̇_i`; by virtual work the four
//! wheel torques act on the chassis as the generalised force `Kᵀτ`. With
//! the rigid body's Newton–Euler equations in the body frame this gives
//!
//! ```text
//! (M_rb + Kᵀ·J_m·K)·v̇ = Kᵀ(K_m∘V − ν∘ω − f) + M·(r·w, −r·u, 0) + F_g(ψ)
//! ```
//!
//! with `M_rb = diag(M, M, I_z)` and `F_g` gravity along the slope,
//! `−M·g·sin α·(cos(β−ψ), sin(β−ψ), 0)` in the body frame (β the ascent
//! heading). For straight travel along x with four identical motors the
//! first row, multiplied by `R/(4n)`, is exactly eq. 7 in the motor frame:
//! `(J_m + M·R²/(4n²))·θ̈ + ν·θ̇ + f + R·M·g·sin α/(4n) = K_m·V`.
//! (The rotors' gyroscopic torques are out of the plane and taken by the
//! ground.) The payload is a point mass at the centre: it adds to `M`, not
//! to `I_z`.
//!
//! **Friction: per-wheel stick/slip, event-driven.** Each motor's friction
//! acts on the *net* torque at its shaft (drive minus its share of the
//! slope load). A wheel is either *slipping* (`f_i = F_k,i·sign`, sign fixed
//! until its speed crosses zero) or *stuck* (`ω_i = 0` is a constraint and
//! `f_i` is the constraint force, allowed while `|f_i| ≤ F_s,i`). Because
//! any three rows of `K` are independent, three stuck wheels stop the
//! chassis: then **the chassis sticks as a whole**, and it stays at rest as
//! long as *some* distribution of static friction over the four wheels
//! within their limits balances the net force (`Kᵀf = Q` has a one-parameter
//! family of solutions `f = f_p + t·(1, 1, −1, −1)`; rest holds while the
//! interval of admissible `t` is non-empty). With two wheels stuck the
//! chassis moves in the one direction they allow (diagonal travel keeps the
//! idle pair stuck), with one in a plane.
//!
//! Transitions are events, located by bisection of the RK4 step to 1 ps:
//! a slipping wheel's speed crossing zero, or a stuck wheel's required
//! friction reaching its limit. At an event, and whenever a delayed voltage
//! switches while a wheel is at rest, the wheels at rest are assigned
//! stuck / slipping forward / slipping backward. The rigid friction problem
//! can have several self-consistent answers (a symmetric load just above
//! break-away also admits "pivot about one side"), so sph takes the one a
//! very stiff compliant contact would reach: all at-rest wheels stuck, then
//! release the most overloaded wheels (ties together), each slipping the
//! way its friction pushed, until the rest hold; it must then be
//! self-consistent (released wheels accelerate the way their kinetic
//! friction assumes). If it is not, the first consistent assignment with
//! the most stuck wheels is used. No `sign(ω)` chatter, no regularisation
//! band.
//!
//! **Delay.** The voltage commanded at `t_k` reaches motor `i` at
//! `t_k + L_i` exactly: integration segments end at every switch instant
//! (the input switches mid-sample).
//!
//! **Integrator.** Classical RK4 with a fixed step of at most `h_max`
//! between switch instants; in every segment the steps are equal. While
//! the chassis is stuck nothing moves and no step is taken.

// Small dense matrices are clearest with index loops.
#![allow(clippy::needless_range_loop)]

use std::collections::VecDeque;

use sph_core::Mecanum;
use sph_core::GRAVITY_M_S2;

use crate::error::{Error, Result};
use crate::scenario::Scenario;

/// Speed below which a wheel counts as at rest for mode resolution, rad/s.
const AT_REST_RAD_S: f64 = 1e-9;
/// Time resolution of event location, s.
const EVENT_RESOLUTION_S: f64 = 1e-12;
/// Upper bound on events in one [`Robot::advance_to`] call.
const MAX_EVENTS_PER_CALL: u64 = 100_000;
/// Null vector of `Kᵀ`: the internal "twist" of the four wheels.
const NULL_TWIST: [f64; 4] = [1.0, 1.0, -1.0, -1.0];

/// One motor, motor-shaft frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotorModel {
    /// Torque per volt `K_m`, N·m/V.
    pub torque_constant_nm_per_v: f64,
    /// Rotor + gear inertia `J_m`, kg·m².
    pub rotor_inertia_kg_m2: f64,
    /// Viscous friction `ν`, N·m·s/rad.
    pub viscous_nm_s_per_rad: f64,
    /// Stiction break-away torque `K_m·V_f^S`, N·m.
    pub stiction_nm: f64,
    /// Coulomb torque `K_m·V_f^K`, N·m.
    pub coulomb_nm: f64,
    /// Amplifier saturation, V.
    pub saturation_v: f64,
    /// Input delay, s.
    pub delay_s: f64,
}

/// The whole plant's parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotModel {
    /// Total mass (robot + payload), kg.
    pub mass_kg: f64,
    /// Chassis yaw inertia, kg·m².
    pub yaw_inertia_kg_m2: f64,
    /// Geometry (wheel base, radius, gear ratio).
    pub kinematics: Mecanum,
    /// The four motors, FL, FR, BL, BR.
    pub motors: [MotorModel; 4],
    /// Slope angle α, rad.
    pub slope_rad: f64,
    /// Direction of steepest ascent in the world frame, rad.
    pub ascent_heading_rad: f64,
}

impl RobotModel {
    /// The plant a scenario describes (nominal motor × spread).
    pub fn from_scenario(s: &Scenario) -> Result<Self> {
        s.validate()?;
        let m = &s.motor;
        let sp = &s.spread;
        let kinematics = Mecanum::new(s.robot.lx_m, s.robot.ly_m, m.wheel_radius_m, m.gear_ratio)
            .map_err(|e| Error::core("robot", e))?;
        let motor = |i: usize| {
            let km = m.torque_constant_nm_per_v * sp.torque_constant_scale[i];
            MotorModel {
                torque_constant_nm_per_v: km,
                rotor_inertia_kg_m2: m.rotor_inertia_kg_m2 * sp.rotor_inertia_scale[i],
                viscous_nm_s_per_rad: m.viscous_nm_s_per_rad * sp.viscous_scale[i],
                stiction_nm: km * m.stiction_v * sp.stiction_scale[i],
                coulomb_nm: km * m.coulomb_v * sp.coulomb_scale[i],
                saturation_v: m.saturation_v,
                delay_s: m.delay_s + sp.delay_offset_s[i],
            }
        };
        Ok(RobotModel {
            mass_kg: s.total_mass_kg(),
            yaw_inertia_kg_m2: s.robot.yaw_inertia_kg_m2,
            kinematics,
            motors: [motor(0), motor(1), motor(2), motor(3)],
            slope_rad: s.terrain.slope_deg.to_radians(),
            ascent_heading_rad: s.terrain.ascent_heading_deg.to_radians(),
        })
    }

    /// The `K` matrix: motor-shaft speeds (rad/s) per body velocity.
    pub fn wheel_matrix(&self) -> [[f64; 3]; 4] {
        let mut k = [[0.0; 3]; 4];
        for (j, unit) in [(1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)]
            .iter()
            .enumerate()
        {
            let col = self.kinematics.inverse(unit.0, unit.1, unit.2);
            for i in 0..4 {
                k[i][j] = col[i];
            }
        }
        k
    }

    /// Gravity along the slope in the body frame of a robot at yaw `yaw_rad`:
    /// `(F_x N, F_y N, 0)`.
    pub fn gravity_body(&self, yaw_rad: f64) -> [f64; 3] {
        let g = self.mass_kg * GRAVITY_M_S2 * self.slope_rad.sin();
        let a = self.ascent_heading_rad - yaw_rad;
        [-g * a.cos(), -g * a.sin(), 0.0]
    }
}

/// What a wheel's friction is doing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WheelMode {
    /// At rest, held by stiction.
    Stuck,
    /// Turning (or just released) forward: kinetic friction `+F_k`.
    Forward,
    /// Turning (or just released) backward: kinetic friction `−F_k`.
    Backward,
}

impl WheelMode {
    fn sign(self) -> f64 {
        match self {
            WheelMode::Stuck => 0.0,
            WheelMode::Forward => 1.0,
            WheelMode::Backward => -1.0,
        }
    }
}

#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct State {
    /// World pose x (m), y (m), yaw (rad).
    pose: [f64; 3],
    /// Body velocity u (m/s), w (m/s), r (rad/s).
    vel: [f64; 3],
    /// Motor-shaft angles, rad.
    theta: [f64; 4],
}

impl State {
    fn add_scaled(&self, d: &State, h: f64) -> State {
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

    fn is_finite(&self) -> bool {
        self.pose
            .iter()
            .chain(&self.vel)
            .chain(&self.theta)
            .all(|x| x.is_finite())
    }
}

/// The simulated robot. Drive it with [`command`](Robot::command) once per
/// controller sample and [`advance_to`](Robot::advance_to) in between.
#[derive(Debug, Clone)]
pub struct Robot {
    model: RobotModel,
    k: [[f64; 3]; 4],
    mb: [[f64; 3]; 3],
    mb_inv: [[f64; 3]; 3],
    x: State,
    modes: [WheelMode; 4],
    t_s: f64,
    volts: [f64; 4],
    pending: [VecDeque<(f64, f64)>; 4],
    h_max_s: f64,
    events: u64,
    fallbacks: u64,
}

impl Robot {
    /// At rest at the origin, all voltages zero; RK4 steps of at most
    /// `h_max_s` (> 0).
    pub fn new(model: RobotModel, h_max_s: f64) -> Result<Self> {
        if !(h_max_s.is_finite() && h_max_s > 0.0) {
            return Err(Error::key("sim.substeps", "gives a non-positive step"));
        }
        let k = model.wheel_matrix();
        let mut mb = [[0.0; 3]; 3];
        mb[0][0] = model.mass_kg;
        mb[1][1] = model.mass_kg;
        mb[2][2] = model.yaw_inertia_kg_m2;
        for (i, row) in k.iter().enumerate() {
            let j_m = model.motors[i].rotor_inertia_kg_m2;
            for a in 0..3 {
                for b in 0..3 {
                    mb[a][b] += row[a] * j_m * row[b];
                }
            }
        }
        let mut mb_inv = [[0.0; 3]; 3];
        for (c, col) in [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
            .iter()
            .enumerate()
        {
            let mut a = [[0.0; 5]; 5];
            let mut b = [0.0; 5];
            for r in 0..3 {
                a[r][..3].copy_from_slice(&mb[r]);
                b[r] = col[r];
            }
            if !solve(&mut a, &mut b, 3) {
                return Err(Error::key("robot", "singular mass matrix"));
            }
            for r in 0..3 {
                mb_inv[r][c] = b[r];
            }
        }
        let mut robot = Robot {
            model,
            k,
            mb,
            mb_inv,
            x: State::default(),
            modes: [WheelMode::Stuck; 4],
            t_s: 0.0,
            volts: [0.0; 4],
            pending: Default::default(),
            h_max_s,
            events: 0,
            fallbacks: 0,
        };
        robot.resolve([true; 4]);
        Ok(robot)
    }

    /// The parameters.
    pub fn model(&self) -> &RobotModel {
        &self.model
    }

    /// Simulated time, s.
    pub fn time_s(&self) -> f64 {
        self.t_s
    }

    /// World (plane) pose: x (m), y (m), yaw (rad).
    pub fn pose(&self) -> [f64; 3] {
        self.x.pose
    }

    /// Body-frame velocity: forward (m/s), left (m/s), yaw rate (rad/s).
    pub fn body_velocity(&self) -> [f64; 3] {
        self.x.vel
    }

    /// True motor-shaft angles, rad.
    pub fn motor_angles_rad(&self) -> [f64; 4] {
        self.x.theta
    }

    /// True motor-shaft speeds, rad/s.
    pub fn motor_speeds_rad_s(&self) -> [f64; 4] {
        let mut w = self.wheel_speeds(&self.x.vel);
        for (wi, m) in w.iter_mut().zip(&self.modes) {
            if *m == WheelMode::Stuck {
                *wi = 0.0;
            }
        }
        w
    }

    /// Voltages at the motor terminals now (delayed, saturated), V.
    pub fn terminal_voltages_v(&self) -> [f64; 4] {
        self.volts
    }

    /// What each wheel's friction is doing.
    pub fn wheel_modes(&self) -> [WheelMode; 4] {
        self.modes
    }

    /// Stick/slip events so far.
    pub fn event_count(&self) -> u64 {
        self.events
    }

    /// Mode resolutions that found no fully consistent assignment (the least
    /// inconsistent was used); 0 in every case tried.
    pub fn fallback_count(&self) -> u64 {
        self.fallbacks
    }

    /// Commands `volts_v` (V, FL, FR, BL, BR) now: each reaches its motor
    /// after that motor's delay, saturated.
    pub fn command(&mut self, volts_v: [f64; 4]) {
        for (i, v) in volts_v.iter().enumerate() {
            let v = if v.is_finite() { *v } else { 0.0 };
            let sat = self.model.motors[i].saturation_v;
            self.pending[i]
                .push_back((self.t_s + self.model.motors[i].delay_s, v.clamp(-sat, sat)));
        }
        self.apply_due();
    }

    /// Integrates to `t_end_s` (≥ the current time).
    pub fn advance_to(&mut self, t_end_s: f64) -> Result<()> {
        if !(t_end_s.is_finite() && t_end_s >= self.t_s) {
            return Err(Error::Simulation {
                t_s: self.t_s,
                reason: format!("cannot advance to {t_end_s} s"),
            });
        }
        let mut budget = MAX_EVENTS_PER_CALL;
        loop {
            self.apply_due();
            if self.t_s >= t_end_s {
                return Ok(());
            }
            let next = self
                .pending
                .iter()
                .filter_map(|q| q.front().map(|p| p.0))
                .fold(t_end_s, f64::min);
            self.integrate_until(next, &mut budget)?;
        }
    }

    fn apply_due(&mut self) {
        let mut changed = false;
        for i in 0..4 {
            while let Some(&(t, v)) = self.pending[i].front() {
                if t > self.t_s {
                    break;
                }
                self.pending[i].pop_front();
                changed |= self.volts[i] != v;
                self.volts[i] = v;
            }
        }
        if changed {
            self.resolve([false; 4]);
        }
    }

    fn wheel_speeds(&self, v: &[f64; 3]) -> [f64; 4] {
        let mut w = [0.0; 4];
        for (wi, row) in w.iter_mut().zip(&self.k) {
            *wi = row[0] * v[0] + row[1] * v[1] + row[2] * v[2];
        }
        w
    }

    /// Generalised force on the chassis without the stuck wheels' static
    /// friction, body frame.
    fn free_force(&self, x: &State, modes: &[WheelMode; 4]) -> [f64; 3] {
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

    /// The friction limit a stuck wheel may use (with a relative tolerance
    /// so that a just-accepted mode is not rejected by rounding).
    fn stiction_bound(&self, i: usize) -> f64 {
        self.model.motors[i].stiction_nm * (1.0 + 1e-9) + 1e-15
    }

    /// Acceleration and the stuck wheels' static friction in `modes`.
    /// Three or four stuck wheels mean the chassis is at rest.
    fn accel(&self, x: &State, modes: &[WheelMode; 4]) -> ([f64; 3], [f64; 4]) {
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

    /// Static friction holding the chassis at rest under `q`, and whether it
    /// is admissible: `Kᵀf = q`, `f = f_p + t·(1,1,−1,−1)`, choosing the
    /// admissible `t` nearest the minimum-norm solution.
    fn rest_friction(&self, q: &[f64; 3]) -> ([f64; 4], bool) {
        let mut a = [[0.0; 5]; 5];
        let mut b = [0.0; 5];
        for r in 0..3 {
            for c in 0..3 {
                a[r][c] = (0..4).map(|i| self.k[i][r] * self.k[i][c]).sum();
            }
            b[r] = q[r];
        }
        if !solve(&mut a, &mut b, 3) {
            return ([f64::NAN; 4], false);
        }
        let mut fp = [0.0; 4];
        for (i, fi) in fp.iter_mut().enumerate() {
            *fi = self.k[i][0] * b[0] + self.k[i][1] * b[1] + self.k[i][2] * b[2];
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

    fn deriv(&self, x: &State, modes: &[WheelMode; 4]) -> State {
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

    fn rk4(&self, x: &State, h: f64) -> State {
        let m = &self.modes;
        let k1 = self.deriv(x, m);
        let k2 = self.deriv(&x.add_scaled(&k1, 0.5 * h), m);
        let k3 = self.deriv(&x.add_scaled(&k2, 0.5 * h), m);
        let k4 = self.deriv(&x.add_scaled(&k3, h), m);
        let mut out = *x;
        for i in 0..3 {
            out.pose[i] +=
                h / 6.0 * (k1.pose[i] + 2.0 * k2.pose[i] + 2.0 * k3.pose[i] + k4.pose[i]);
            out.vel[i] += h / 6.0 * (k1.vel[i] + 2.0 * k2.vel[i] + 2.0 * k3.vel[i] + k4.vel[i]);
        }
        for i in 0..4 {
            out.theta[i] +=
                h / 6.0 * (k1.theta[i] + 2.0 * k2.theta[i] + 2.0 * k3.theta[i] + k4.theta[i]);
        }
        out
    }

    /// Which wheels have an event at `x` (in the current modes).
    fn events_at(&self, x: &State) -> [bool; 4] {
        let w = self.wheel_speeds(&x.vel);
        let stuck = self
            .modes
            .iter()
            .filter(|m| **m == WheelMode::Stuck)
            .count();
        let f = if stuck > 0 && stuck < 3 {
            self.accel(x, &self.modes).1
        } else {
            [0.0; 4]
        };
        let mut e = [false; 4];
        for i in 0..4 {
            e[i] = match self.modes[i] {
                // NaN counts as an event (every comparison with NaN is false).
                WheelMode::Stuck => stuck < 3 && !f[i].abs().le(&self.stiction_bound(i)),
                m => m.sign() * w[i] < 0.0,
            };
        }
        e
    }

    fn all_stuck(&self) -> bool {
        self.modes.iter().all(|m| *m == WheelMode::Stuck)
    }

    fn integrate_until(&mut self, t_b: f64, budget: &mut u64) -> Result<()> {
        let t0 = self.t_s;
        let len = t_b - t0;
        if len <= 0.0 {
            self.t_s = self.t_s.max(t_b);
            return Ok(());
        }
        let n = ((len / self.h_max_s).ceil() as u64).max(1);
        let mut j = 1;
        while j <= n {
            if self.all_stuck() {
                // Nothing moves, and the net force is constant until the next
                // voltage switch: rest stays admissible.
                self.t_s = t_b;
                return Ok(());
            }
            let t_j = if j == n {
                t_b
            } else {
                t0 + len * (j as f64) / (n as f64)
            };
            let h = t_j - self.t_s;
            if h <= 0.0 {
                j += 1;
                continue;
            }
            let x1 = self.rk4(&self.x, h);
            let e1 = self.events_at(&x1);
            if !e1.iter().any(|&e| e) {
                self.x = x1;
                self.t_s = t_j;
                j += 1;
            } else {
                let (mut lo, mut hi) = (0.0, h);
                while hi - lo > EVENT_RESOLUTION_S {
                    let mid = 0.5 * (lo + hi);
                    if self.events_at(&self.rk4(&self.x, mid)).iter().any(|&e| e) {
                        hi = mid;
                    } else {
                        lo = mid;
                    }
                }
                let xe = self.rk4(&self.x, hi);
                let flagged = self.events_at(&xe);
                self.x = xe;
                self.t_s = if hi >= h { t_j } else { self.t_s + hi };
                // Slipping wheels that reached zero are candidates to stick;
                // a stuck wheel past its limit is released by `resolve`.
                let mut at_rest = [false; 4];
                for i in 0..4 {
                    at_rest[i] = flagged[i] && self.modes[i] != WheelMode::Stuck;
                }
                self.resolve(at_rest);
                self.events += 1;
                *budget = budget.saturating_sub(1);
                if *budget == 0 {
                    return Err(Error::Simulation {
                        t_s: self.t_s,
                        reason: "too many stick/slip events (chatter)".to_string(),
                    });
                }
            }
            if !self.x.is_finite() {
                return Err(Error::Simulation {
                    t_s: self.t_s,
                    reason: "non-finite state".to_string(),
                });
            }
        }
        self.t_s = t_b;
        Ok(())
    }

    /// Removes the velocity components that turn the wheels in `mask`,
    /// in the kinetic-energy metric (an inelastic impulse, negligible after
    /// event location).
    fn project(&mut self, mask: [bool; 4]) {
        let rows: Vec<usize> = (0..4).filter(|&i| mask[i]).collect();
        if rows.is_empty() {
            return;
        }
        if rows.len() >= 3 {
            self.x.vel = [0.0; 3];
            return;
        }
        let m = rows.len();
        // y = M⁻¹ K_zᵀ (3×m); S = K_z y (m×m); λ = S⁻¹ K_z v; v −= y λ.
        let mut y = [[0.0; 2]; 3];
        for (c, &i) in rows.iter().enumerate() {
            for (r, yr) in y.iter_mut().enumerate() {
                yr[c] = (0..3).map(|k| self.mb_inv[r][k] * self.k[i][k]).sum();
            }
        }
        let w = self.wheel_speeds(&self.x.vel);
        let mut a = [[0.0; 5]; 5];
        let mut b = [0.0; 5];
        for (r, &i) in rows.iter().enumerate() {
            for c in 0..m {
                a[r][c] = (0..3).map(|k| self.k[i][k] * y[k][c]).sum();
            }
            b[r] = w[i];
        }
        if solve(&mut a, &mut b, m) {
            for (r, yr) in y.iter().enumerate() {
                self.x.vel[r] -= (0..m).map(|c| yr[c] * b[c]).sum::<f64>();
            }
        }
    }

    /// Chooses the wheels' modes (model docs): every wheel at rest (stuck,
    /// within `AT_REST_RAD_S`, or flagged in `at_rest`) is assigned stuck,
    /// forward or backward; the first self-consistent assignment with the
    /// most stuck wheels wins.
    fn resolve(&mut self, at_rest: [bool; 4]) {
        let w = self.wheel_speeds(&self.x.vel);
        let mut z = [false; 4];
        for i in 0..4 {
            z[i] = at_rest[i] || self.modes[i] == WheelMode::Stuck || w[i].abs() <= AT_REST_RAD_S;
        }
        if !z.iter().any(|&b| b) {
            return;
        }
        self.project(z);
        let w = self.wheel_speeds(&self.x.vel);
        let zi: Vec<usize> = (0..4).filter(|&i| z[i]).collect();
        let mut base = self.modes;
        for i in 0..4 {
            if !z[i] {
                base[i] = if w[i] > 0.0 {
                    WheelMode::Forward
                } else {
                    WheelMode::Backward
                };
            }
        }
        if let Some(modes) = self.release_most_violated(base, &z) {
            self.set_modes(modes);
            return;
        }
        let n = zi.len();
        let total = 3usize.pow(n as u32);
        let mut best: Option<(f64, [WheelMode; 4])> = None;
        let mut chosen = None;
        'levels: for n_stuck in (0..=n).rev() {
            for code in 0..total {
                let mut modes = base;
                let mut c = code;
                let mut stuck_here = 0;
                for &i in &zi {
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
                let violation = self.violation(&modes, &z);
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
                self.fallbacks += 1;
                m
            }
            (None, None) => base,
        };
        self.set_modes(modes);
    }

    fn set_modes(&mut self, modes: [WheelMode; 4]) {
        self.modes = modes;
        let mut stuck = [false; 4];
        for i in 0..4 {
            stuck[i] = modes[i] == WheelMode::Stuck;
        }
        self.project(stuck);
    }

    /// The compliant-limit choice: start with every wheel at rest stuck;
    /// while some stuck wheel needs more friction than it has, release the
    /// most overloaded ones (ties together, so symmetric loads break away
    /// symmetrically), each slipping the way its friction was pushing.
    /// With all four stuck the static friction is spread as evenly as the
    /// kinematics allow (the Chebyshev point of the one-parameter family),
    /// and at least two wheels go (three stuck wheels fix the chassis).
    /// `None` if the result is not self-consistent.
    fn release_most_violated(&self, base: [WheelMode; 4], z: &[bool; 4]) -> Option<[WheelMode; 4]> {
        let mut modes = base;
        for i in 0..4 {
            if z[i] {
                modes[i] = WheelMode::Stuck;
            }
        }
        for _ in 0..4 {
            let stuck: Vec<usize> = (0..4).filter(|&i| modes[i] == WheelMode::Stuck).collect();
            if stuck.is_empty() {
                break;
            }
            let (f, ok) = if stuck.len() == 4 {
                let q = self.free_force(&self.x, &modes);
                let (_, ok) = self.rest_friction(&q);
                (self.even_rest_friction(&q), ok)
            } else {
                let (acc, f) = self.accel(&self.x, &modes);
                if !acc.iter().all(|a| a.is_finite()) {
                    return None;
                }
                let ok = stuck.iter().all(|&i| f[i].abs() <= self.stiction_bound(i));
                (f, ok)
            };
            if ok {
                break;
            }
            let ratio = |i: usize| f[i].abs() / self.stiction_bound(i);
            let mut order = stuck.clone();
            order.sort_by(|&a, &b| ratio(b).total_cmp(&ratio(a)));
            let top = ratio(order[0]);
            let mut release: Vec<usize> = order
                .iter()
                .copied()
                .filter(|&i| ratio(i) >= top * (1.0 - 1e-9))
                .collect();
            if stuck.len() == 4 && release.len() < 2 {
                release.push(order[1]);
            }
            for i in release {
                modes[i] = if f[i] >= 0.0 {
                    WheelMode::Forward
                } else {
                    WheelMode::Backward
                };
            }
        }
        (self.violation(&modes, z) <= 0.0).then_some(modes)
    }

    /// Static friction holding the chassis at rest under `q` with the
    /// largest load ratio `|f_i|/F_s,i` as small as possible.
    fn even_rest_friction(&self, q: &[f64; 3]) -> [f64; 4] {
        let (f0, _) = self.rest_friction(q);
        // f(t) = f0 + t·w; minimise max |f_i(t)|/s_i over the breakpoints.
        let s: Vec<f64> = (0..4).map(|i| self.stiction_bound(i)).collect();
        let worst = |t: f64| {
            (0..4)
                .map(|i| (f0[i] + t * NULL_TWIST[i]).abs() / s[i])
                .fold(0.0, f64::max)
        };
        let mut cands = vec![0.0];
        for i in 0..4 {
            cands.push(-f0[i] / NULL_TWIST[i]);
            for j in 0..4 {
                // (f0_i + t w_i)/s_i = ±(f0_j + t w_j)/s_j
                for sign in [1.0, -1.0] {
                    let den = NULL_TWIST[i] / s[i] - sign * NULL_TWIST[j] / s[j];
                    if den != 0.0 {
                        cands.push((sign * f0[j] / s[j] - f0[i] / s[i]) / den);
                    }
                }
            }
        }
        let t = cands
            .into_iter()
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
    fn violation(&self, modes: &[WheelMode; 4], z: &[bool; 4]) -> f64 {
        let stuck = modes.iter().filter(|m| **m == WheelMode::Stuck).count();
        if stuck == 3 {
            // Three stuck wheels fix the chassis, so the fourth is at rest
            // too: that case is "all four stuck".
            return f64::INFINITY;
        }
        if stuck == 4 {
            let q = self.free_force(&self.x, modes);
            let (f, ok) = self.rest_friction(&q);
            if ok {
                return -1.0;
            }
            return (0..4)
                .map(|i| (f[i].abs() - self.stiction_bound(i)) / self.stiction_bound(i))
                .fold(f64::NEG_INFINITY, f64::max)
                .max(1e-300);
        }
        let (acc, f) = self.accel(&self.x, modes);
        if !acc.iter().all(|a| a.is_finite()) {
            return f64::INFINITY;
        }
        let wdot = self.wheel_speeds(&acc);
        let mut worst = f64::NEG_INFINITY;
        for i in 0..4 {
            let v = match modes[i] {
                WheelMode::Stuck => (f[i].abs() - self.stiction_bound(i)) / self.stiction_bound(i),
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
}

/// Gaussian elimination with partial pivoting on the leading `n×n` block;
/// the solution replaces `b`. False if singular.
fn solve(a: &mut [[f64; 5]; 5], b: &mut [f64; 5], n: usize) -> bool {
    for col in 0..n {
        let mut piv = col;
        for r in col + 1..n {
            if a[r][col].abs() > a[piv][col].abs() {
                piv = r;
            }
        }
        if a[piv][col].abs().partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
            return false;
        }
        a.swap(col, piv);
        b.swap(col, piv);
        for r in col + 1..n {
            let f = a[r][col] / a[col][col];
            for c in col..n {
                a[r][c] -= f * a[col][c];
            }
            b[r] -= f * b[col];
        }
    }
    for r in (0..n).rev() {
        let mut s = b[r];
        for c in r + 1..n {
            s -= a[r][c] * b[c];
        }
        b[r] = s / a[r][r];
    }
    b[..n].iter().all(|x| x.is_finite())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model(slope_deg: f64, payload_kg: f64) -> RobotModel {
        let mut s = Scenario::paper();
        s.terrain.slope_deg = slope_deg;
        s.robot.payload_kg = payload_kg;
        RobotModel::from_scenario(&s).unwrap()
    }

    /// Eq. 7 in the motor frame for straight travel from rest under a constant
    /// net torque `tau` (N·m): `J θ̈ + ν θ̇ = tau`, θ(0) = θ̇(0) = 0.
    fn eq7_angle(j: f64, nu: f64, tau: f64, t: f64) -> f64 {
        let b = nu / j;
        let a = tau / j;
        (a / b) * (t - (1.0 - (-b * t).exp()) / b)
    }

    #[test]
    fn null_twist_is_in_the_null_space_of_k_transpose() {
        let k = model(0.0, 0.0).wheel_matrix();
        for c in 0..3 {
            let s: f64 = (0..4).map(|i| k[i][c] * NULL_TWIST[i]).sum();
            assert!(s.abs() < 1e-9, "{s}");
        }
    }

    #[test]
    fn straight_climb_reduces_to_eq_7() {
        // 3.8 kg on 15°: the load (0.70 V) is below stiction, so the robot
        // waits at rest through the delay; then 3 V drives it up the slope.
        let m = model(15.0, 0.0);
        let mot = m.motors[0];
        let (km, n, r) = (mot.torque_constant_nm_per_v, 75.0, 0.038);
        let j = mot.rotor_inertia_kg_m2 + 3.8 * r * r / (4.0 * n * n);
        let load = r * 3.8 * GRAVITY_M_S2 * 15f64.to_radians().sin() / (4.0 * n);
        let tau = km * 3.0 - mot.coulomb_nm - load;
        let mut robot = Robot::new(m, 0.025 / 50.0).unwrap();
        robot.command([3.0; 4]);
        for &t in &[0.03, 0.0539, 0.06, 0.2, 0.5, 1.0] {
            robot.advance_to(t).unwrap();
            let want = eq7_angle(j, mot.viscous_nm_s_per_rad, tau, (t - 0.0539).max(0.0));
            for (i, th) in robot.motor_angles_rad().iter().enumerate() {
                assert!(
                    (th - want).abs() <= 1e-9 * (1.0 + want.abs()),
                    "t={t} motor {i}: {th} vs eq.7 {want}"
                );
            }
            // Chassis travel is R·θ/n; no drift, no turn.
            let p = robot.pose();
            assert!(
                (p[0] - r * want / n).abs() < 1e-11 && p[1].abs() < 1e-12 && p[2].abs() < 1e-12
            );
        }
    }

    #[test]
    fn break_away_just_above_stiction_is_symmetric() {
        // 3.8 kg on 15° holds at rest (0.70 V load < 0.85 V). Four equal
        // voltages just above load + stiction break all four wheels free
        // together: the robot goes straight, it does not pivot about one
        // side (an asymmetric mode is also self-consistent for the rigid
        // friction problem, but not the limit of any compliant contact).
        for extra in [0.001, 0.05, 0.3] {
            let m = model(15.0, 0.0);
            let v = m.motors[0].torque_constant_nm_per_v;
            let load = 0.038 * 3.8 * GRAVITY_M_S2 * 15f64.to_radians().sin() / (4.0 * 75.0 * v);
            let mut robot = Robot::new(m, 5e-4).unwrap();
            robot.command([load + 0.85 + extra; 4]);
            robot.advance_to(0.5).unwrap();
            let th = robot.motor_angles_rad();
            assert!(th[0] > 0.0, "{extra}: did not move");
            for t in th {
                assert_eq!(t, th[0], "{extra}: {th:?}");
            }
            assert_eq!(robot.pose()[2], 0.0, "{extra}: turned");
        }
    }

    #[test]
    fn parked_robot_slides_back_only_on_a_slope_steeper_than_stiction() {
        // 7.08 kg, gravity straight along the body x (or y) axis: the load
        // V_d = R·M·g·sin α/(4·n·K_m) equals the 0.85 V break-away at 9.68°.
        let mass = 7.08;
        let km = 1.74e-3;
        let sin0 = 0.85 * 4.0 * 75.0 * km / (0.038 * mass * GRAVITY_M_S2);
        assert!((sin0.asin().to_degrees() - 9.68).abs() < 0.01);
        // Locked Mecanum wheels hold a force F only while
        // |F_x| + |F_y| ≤ 4·n·F_s/R (a force along a diagonal is resisted by
        // two wheels only; the other two roll on their rollers), so the
        // threshold for ascent heading β is sin α = sin α0/(|cos β| + |sin β|).
        for heading in [0.0f64, 90.0, 180.0, -90.0, 33.0, 45.0, 150.0] {
            let b = heading.to_radians();
            let threshold = (sin0 / (b.cos().abs() + b.sin().abs())).asin().to_degrees();
            for (delta, slides) in [(-0.2, false), (0.2, true)] {
                let mut s = Scenario::paper();
                s.terrain.ascent_heading_deg = heading;
                s.terrain.slope_deg = threshold + delta;
                let mut robot = Robot::new(RobotModel::from_scenario(&s).unwrap(), 5e-4).unwrap();
                robot.advance_to(1.0).unwrap();
                let p = robot.pose();
                if slides {
                    // Downhill, at least a pulse (0.8 mm) in a second.
                    let down = -(p[0] * b.cos() + p[1] * b.sin());
                    assert!(down > 1e-3, "heading {heading}: did not slide ({p:?})");
                } else {
                    assert_eq!(p, [0.0; 3], "heading {heading}: moved on a gentle slope");
                    assert!(robot.wheel_modes().iter().all(|m| *m == WheelMode::Stuck));
                }
                assert_eq!(robot.fallback_count(), 0);
            }
        }
        // Steeper, straight ahead uphill: slides back, every motor following
        // eq. 7 with the net torque −(load − Coulomb).
        let alpha = sin0.asin().to_degrees() + 2.0;
        let m = model(alpha, 3.28);
        let mot = m.motors[0];
        let j = mot.rotor_inertia_kg_m2 + mass * 0.038f64.powi(2) / (4.0 * 75.0f64.powi(2));
        let load = 0.038 * mass * GRAVITY_M_S2 * alpha.to_radians().sin() / 300.0;
        let mut robot = Robot::new(m, 5e-4).unwrap();
        robot.advance_to(0.5).unwrap();
        let want = eq7_angle(j, mot.viscous_nm_s_per_rad, -(load - mot.coulomb_nm), 0.5);
        assert!(want < -20.0);
        for th in robot.motor_angles_rad() {
            assert!((th - want).abs() < 1e-9 * want.abs(), "{th} vs {want}");
        }
    }

    #[test]
    fn coasting_robot_stops_where_coulomb_friction_says_and_stays() {
        // Flat ground: drive at 4 V until t = 0.5 s, then 0 V. After the
        // switch J·ω̇ = −ν·ω − F_k: it stops at t* = ln(1 + ν·ω0/F_k)·J/ν and
        // then stays stuck (no chatter, no creep).
        let m = model(0.0, 3.28);
        let mot = m.motors[0];
        let j = mot.rotor_inertia_kg_m2 + 7.08 * 0.038f64.powi(2) / (4.0 * 75.0f64.powi(2));
        let mut robot = Robot::new(m, 5e-4).unwrap();
        robot.command([4.0; 4]);
        robot.advance_to(0.5 - mot.delay_s).unwrap();
        robot.command([0.0; 4]);
        robot.advance_to(0.5).unwrap();
        let w0 = robot.motor_speeds_rad_s()[0];
        let th0 = robot.motor_angles_rad()[0];
        let b = mot.viscous_nm_s_per_rad / j;
        let c = mot.coulomb_nm / j;
        let t_stop = (1.0 + b * w0 / c).ln() / b;
        let th_stop = th0 + (w0 + c / b) * (1.0 - (-b * t_stop).exp()) / b - c / b * t_stop;
        robot.advance_to(0.5 + t_stop + 0.5).unwrap();
        assert!(robot.wheel_modes().iter().all(|m| *m == WheelMode::Stuck));
        assert!(
            robot.event_count() >= 1 && robot.event_count() <= 4,
            "{}",
            robot.event_count()
        );
        for th in robot.motor_angles_rad() {
            assert!((th - th_stop).abs() < 1e-6, "{th} vs {th_stop}");
        }
        let p = robot.pose();
        robot.advance_to(5.0).unwrap();
        assert_eq!(robot.pose(), p);
        assert_eq!(robot.fallback_count(), 0);
    }

    #[test]
    fn diagonal_drive_keeps_the_idle_pair_stuck() {
        // FR and BL driven forward, FL and BR unpowered: the chassis moves
        // along the 45° diagonal, FL and BR never turn.
        let mut robot = Robot::new(model(0.0, 0.0), 5e-4).unwrap();
        robot.command([0.0, 3.0, 3.0, 0.0]);
        robot.advance_to(1.0).unwrap();
        let th = robot.motor_angles_rad();
        assert_eq!(th[0], 0.0);
        assert_eq!(th[3], 0.0);
        assert!(th[1] > 100.0 && (th[1] - th[2]).abs() < 1e-9 * th[1]);
        let p = robot.pose();
        assert!((p[0] - p[1]).abs() < 1e-12 && p[0] > 0.01 && p[2].abs() < 1e-12);
        assert_eq!(robot.wheel_modes()[0], WheelMode::Stuck);
        assert_eq!(robot.wheel_modes()[3], WheelMode::Stuck);
    }

    #[test]
    fn integration_converges_far_below_a_pulse() {
        // Open loop with delays, break-away, reversal and sticking, on the
        // slope, turning: halve the step and compare the end pose.
        let run = |h: f64| {
            let mut s = Scenario::paper();
            s.terrain.ascent_heading_deg = 30.0;
            let mut robot = Robot::new(RobotModel::from_scenario(&s).unwrap(), h).unwrap();
            for k in 0..120 {
                let t = k as f64 * 0.025;
                robot.advance_to(t).unwrap();
                let a = 4.0 * (t * 2.0).sin();
                robot.command([a + 1.0, a + 2.0, a + 1.5, a + 0.5]);
            }
            robot.advance_to(3.5).unwrap();
            (robot.pose(), robot.motor_angles_rad(), robot.event_count())
        };
        let (p1, th1, e1) = run(0.025 / 25.0);
        let (p2, th2, e2) = run(0.025 / 50.0);
        assert!(e1 > 2 && e1 == e2, "{e1} {e2}");
        let d = ((p1[0] - p2[0]).powi(2) + (p1[1] - p2[1]).powi(2)).sqrt();
        // A pulse is 0.796 mm of travel; ask for a thousandth of it.
        assert!(d < 1e-3 * 0.796e-3, "end position moved by {d} m");
        for i in 0..4 {
            assert!((th1[i] - th2[i]).abs() < 1e-6, "{} {}", th1[i], th2[i]);
        }
    }
}
