//! Independent truth for the closed-loop tests: `A/(s(s+B))` integrated in
//! continuous time with nalgebra's matrix exponential, the controller's ZOH
//! voltage delayed by exactly L (it switches mid-sample), and a step input
//! disturbance that enters with the control (plant driven by `u + d`, as in
//! the paper's eq. 15/20).
#![allow(dead_code, missing_docs)]

use nalgebra::{Matrix3, Vector3};
use sph_core::DiscreteModel;
use sph_core::Plant;

pub struct ExactPlant {
    pub a: f64,
    pub b: f64,
    pub delay_s: f64,
    pub theta: f64,
    pub omega: f64,
}

impl ExactPlant {
    pub fn new(a: f64, b: f64, delay_s: f64) -> Self {
        ExactPlant {
            a,
            b,
            delay_s,
            theta: 0.0,
            omega: 0.0,
        }
    }

    fn advance(&mut self, tau: f64, u: f64) {
        if tau <= 0.0 {
            return;
        }
        let m = Matrix3::new(0.0, 1.0, 0.0, 0.0, -self.b, self.a, 0.0, 0.0, 0.0) * tau;
        let x = m.exp() * Vector3::new(self.theta, self.omega, u);
        self.theta = x[0];
        self.omega = x[1];
    }
}

/// Closed loop: `ctl(k, θ[k]) -> u[k]` at `t = k·Ts`; the plant sees
/// `u(t − L) + d(t − L)` with `d = dist_v·1(t − t_dist_s)`. Returns θ[k]
/// and u[k] for `k = 0..n`.
pub fn run_loop(
    plant: &mut ExactPlant,
    ts: f64,
    n: usize,
    dist_v: f64,
    t_dist_s: f64,
    mut ctl: impl FnMut(usize, f64) -> f64,
) -> (Vec<f64>, Vec<f64>) {
    let l = plant.delay_s;
    let mut ys = Vec::with_capacity(n);
    let mut us: Vec<f64> = Vec::with_capacity(n);
    // Input seen by the plant at time t: u[j] + d for the latest j with j·Ts + L ≤ t.
    let input_at = |us: &Vec<f64>, t: f64| -> f64 {
        let j = ((t - l) / ts + 1e-9).floor();
        let u = if j < 0.0 {
            0.0
        } else {
            us.get(j as usize).copied().unwrap_or(0.0)
        };
        let d = if t - l >= t_dist_s - 1e-12 {
            dist_v
        } else {
            0.0
        };
        u + d
    };
    for k in 0..n {
        let t0 = k as f64 * ts;
        ys.push(plant.theta);
        let u = ctl(k, plant.theta);
        us.push(u);
        // Events inside (t0, t0 + Ts]: input switches at j·Ts + L and at t_dist + L.
        let t1 = t0 + ts;
        let mut events: Vec<f64> = Vec::new();
        let mut j = ((t0 - l) / ts).floor() as i64;
        loop {
            let te = j as f64 * ts + l;
            if te >= t1 - 1e-12 {
                break;
            }
            if te > t0 + 1e-12 {
                events.push(te);
            }
            j += 1;
        }
        let td = t_dist_s + l;
        if td > t0 + 1e-12 && td < t1 - 1e-12 {
            events.push(td);
        }
        events.sort_by(|a, b| a.partial_cmp(b).unwrap());
        events.push(t1);
        let mut t = t0;
        for te in events {
            let v = input_at(&us, t + 1e-12);
            plant.advance(te - t, v);
            t = te;
        }
    }
    (ys, us)
}

/// The plant at the sample instants (the exact discretisation, verified
/// against the matrix exponential in `zoh.rs`), input history in a Vec.
/// Memory grows with the run: for long runs use [`RingPlant`].
pub struct SampledPlant {
    pub m: DiscreteModel,
    pub theta: f64,
    pub omega: f64,
    inputs: Vec<f64>,
}

impl SampledPlant {
    pub fn new(p: Plant, ts: f64) -> Self {
        SampledPlant {
            m: DiscreteModel::new(p, ts).unwrap(),
            theta: 0.0,
            omega: 0.0,
            inputs: Vec::new(),
        }
    }
    pub fn advance(&mut self, u: f64) {
        self.inputs.push(u);
        let k = self.inputs.len() as isize - 1;
        let n = self.m.split.whole as isize;
        let get = |j: isize| if j < 0 { 0.0 } else { self.inputs[j as usize] };
        let (ua, ub) = (get(k - n), get(k - n - 1));
        let f = &self.m.full;
        self.theta += f.phi12 * self.omega + self.m.gamma_a.0 * ua + self.m.gamma_b.0 * ub;
        self.omega = f.phi22 * self.omega + self.m.gamma_a.1 * ua + self.m.gamma_b.1 * ub;
    }
}

/// As [`SampledPlant`] with a bounded input history (long runs).
pub struct RingPlant {
    pub m: DiscreteModel,
    pub theta: f64,
    pub omega: f64,
    hist: [f64; 8],
}

impl RingPlant {
    pub fn new(p: Plant, ts: f64) -> Self {
        RingPlant {
            m: DiscreteModel::new(p, ts).unwrap(),
            theta: 0.0,
            omega: 0.0,
            hist: [0.0; 8],
        }
    }
    pub fn advance(&mut self, u: f64) {
        self.hist.rotate_right(1);
        self.hist[0] = u;
        let n = self.m.split.whole;
        let (ua, ub) = (self.hist[n], self.hist[n + 1]);
        let f = &self.m.full;
        self.theta += f.phi12 * self.omega + self.m.gamma_a.0 * ua + self.m.gamma_b.0 * ub;
        self.omega = f.phi22 * self.omega + self.m.gamma_a.1 * ua + self.m.gamma_b.1 * ub;
    }
}
