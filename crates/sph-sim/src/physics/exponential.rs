//! The default integrator ([`Integrator::Exponential`](super::Integrator)):
//! exact exponential steps between events, a Lawson RK4 correction while
//! the chassis turns.
//!
//! Between two events (and two voltage switches) the wheel modes and the
//! voltages are fixed, and the body velocity obeys
//!
//! ```text
//! v̇ = A·v + b + N(v, ψ),   A = −G·Kᵀ·diag(ν)·K,   b = G·(Kᵀ(K_m∘V − F_k∘s) + F_g(ψ₀))
//! ```
//!
//! with `G` the constrained inverse mass matrix of the stuck set (cached,
//! see `dynamics.rs`) and `N = G·(F_g(ψ) − F_g(ψ₀) + M·(r·w, −r·u, 0))`
//! the terms that only a turning chassis has. While the yaw rate is zero
//! and nothing can make it move (`A` and `b` do not reach `r`), `N ≡ 0`
//! and the step is exact: `v(h) = e^{Ah}·v₀ + Φ₁·b` and the displacement
//! `∫v = Φ₁·v₀ + Φ₂·b` (from which the motor angles `θ += K·∫v` and the
//! world position follow), whatever `h`. The matrices are summed from the
//! Taylor series at `‖A·h‖∞ ≤ 1` and cached per stuck set and step length
//! (segments repeat from sample to sample). When the chassis turns, the
//! same exact flow is the integrating factor of a Lawson RK4 for `N`, the
//! yaw and the world position, on steps short enough that the yaw moves
//! at most [`YAW_PER_STEP_RAD`] per step.

// Small dense matrices are clearest with index loops.
#![allow(clippy::needless_range_loop)]

use super::backlash;
use super::dynamics::Plant;
use super::integrate::{check_finite, event_margin, events_at, take_event, EVENT_RESOLUTION_S};
use super::linalg::{mat_vec, phi, Phi, M3, V3};
use super::state::{stuck_mask, State};
use super::trig;
use crate::error::Result;

/// The most the yaw may move in one Lawson step, rad.
pub(super) const YAW_PER_STEP_RAD: f64 = 1e-3;

/// Cached step matrices per key (stuck set, and set of engaged motors).
const SLOTS: usize = 16;

/// Two step lengths within this relative difference share their matrices
/// (the same segment of different samples differs in the last bits of
/// `t`): a time error below 1e-10 of the step.
const SAME_STEP: f64 = 1e-10;

/// [`Phi`] per key (the stuck set; with backlash `engaged << 4 | stuck`)
/// and step length, a few of each, replaced in turn; and the two computed
/// afresh for the last step of event location.
///
/// The matrices live in one pool, filled as steps are met (a run meets a
/// few dozen: building a robot does not write all 256 slots), reserved
/// whole up front so that it never reallocates while the robot runs.
#[derive(Debug)]
pub(super) struct PhiCache {
    /// The step lengths of the slots (NaN: empty), s, per key.
    steps: Vec<[f64; SLOTS]>,
    /// Each slot's place in `pool`.
    at: Vec<[u16; SLOTS]>,
    /// The slot each key replaces next.
    next: Vec<usize>,
    /// `pool[0]`, `pool[1]`: computed afresh, over a step and over its
    /// half; then the slots' matrices in the order they were first filled.
    pool: Vec<Phi>,
}

/// Where a step's matrices are in [`PhiCache`]'s pool.
#[derive(Debug, Clone, Copy)]
struct PhiAt(usize);

impl PhiCache {
    /// A cache for `keys` keys (16; 256 with backlash).
    pub(super) fn new(keys: usize) -> Self {
        let mut pool = Vec::with_capacity(2 + keys * SLOTS);
        pool.extend([Phi::default(); 2]);
        PhiCache {
            steps: vec![[f64::NAN; SLOTS]; keys],
            at: vec![[0; SLOTS]; keys],
            next: vec![0; keys],
            pool,
        }
    }

    /// The matrices of `a` (the key `mask`'s) over `h`: the first
    /// slot whose step is within [`SAME_STEP`], else computed into the
    /// next slot.
    fn get(&mut self, mask: usize, a: &M3, h: f64) -> PhiAt {
        let tol = SAME_STEP * h;
        for (hc, at) in self.steps[mask].iter().zip(&self.at[mask]) {
            if (hc - h).abs() <= tol {
                return PhiAt(usize::from(*at));
            }
        }
        let j = self.next[mask];
        let p = phi(a, h);
        if self.steps[mask][j].is_nan() {
            // A slot never filled: its place is the pool's next (within the
            // reserved capacity: no reallocation).
            self.at[mask][j] = self.pool.len() as u16;
            self.pool.push(p);
        } else {
            self.pool[usize::from(self.at[mask][j])] = p;
        }
        self.steps[mask][j] = h;
        self.next[mask] = (j + 1) % SLOTS;
        PhiAt(usize::from(self.at[mask][j]))
    }

    /// The matrices of `a` over `h`, computed into `pool[i]` (`i` < 2).
    fn compute(&mut self, i: usize, a: &M3, h: f64) -> PhiAt {
        self.pool[i] = phi(a, h);
        PhiAt(i)
    }

    fn at(&self, p: PhiAt) -> &Phi {
        &self.pool[p.0]
    }
}

impl Clone for PhiCache {
    /// A copy with the whole pool reserved again (`Vec::clone` would
    /// reserve only what is filled).
    fn clone(&self) -> Self {
        let mut pool = Vec::with_capacity(2 + self.steps.len() * SLOTS);
        pool.extend_from_slice(&self.pool);
        PhiCache {
            steps: self.steps.clone(),
            at: self.at.clone(),
            next: self.next.clone(),
            pool,
        }
    }
}

/// What one step needs besides the state: the segment's constant forcing
/// and its matrices.
struct Step {
    /// The stuck wheels' mask.
    mask: usize,
    /// The constant part of `v̇` (`b`).
    b: V3,
    /// The step length, s.
    h: f64,
    /// The matrices over `h`.
    full: PhiAt,
    /// Over `h/2` (the Lawson stages); `None` on the exact path.
    half: Option<PhiAt>,
}

/// True if the yaw rate is zero and stays zero in the current modes
/// and inputs: then the motion is linear and each step exact.
fn yaw_stays_still(p: &Plant, mask: usize, b: &V3) -> bool {
    let a = &p.dynamics.sets[mask].a;
    p.x.vel[2] == 0.0 && a[2][0] == 0.0 && a[2][1] == 0.0 && b[2] == 0.0
}

/// `b`, the constant part of `v̇` in the current modes, inputs and yaw.
fn forcing(p: &Plant, mask: usize) -> V3 {
    let tau = p.wheel_drive(&p.modes);
    let mut c = p.gravity.body_n;
    for i in 0..4 {
        for j in 0..3 {
            c[j] += p.dynamics.k[i][j] * tau[i];
        }
    }
    mat_vec(&p.dynamics.sets[mask].g, &c)
}

/// The turning terms at a stage: `N(v, ψ₀ + δ)` and the world-frame
/// correction `(R(δ) − I)·(u, w)` (in the frame of ψ₀).
#[inline(always)]
fn turning_terms(p: &Plant, g: &M3, v: &V3, delta: f64) -> (V3, [f64; 2]) {
    let (sh, ch) = trig::sin_cos(0.5 * delta);
    let (s, cm1) = (2.0 * sh * ch, -2.0 * sh * sh);
    let f0 = p.gravity.body_n;
    let m = p.model.mass_kg;
    let q = [
        f0[0] * cm1 + f0[1] * s + m * v[2] * v[1],
        f0[1] * cm1 - f0[0] * s - m * v[2] * v[0],
        0.0,
    ];
    (
        mat_vec(g, &q),
        [cm1 * v[0] - s * v[1], s * v[0] + cm1 * v[1]],
    )
}

/// The state `st.h` after `x0` (the current state) and the largest
/// |yaw rate| seen at its stages.
fn exp_step(p: &Plant, cache: &PhiCache, st: &Step) -> (State, f64) {
    let x0 = &p.x;
    let v0 = x0.vel;
    let set = &p.dynamics.sets[st.mask];
    let flow = |p: &Phi| {
        let (e0v, e1b, e1v, e2b) = (
            mat_vec(&p.e0, &v0),
            mat_vec(&p.e1, &st.b),
            mat_vec(&p.e1, &v0),
            mat_vec(&p.e2, &st.b),
        );
        let mut v = [0.0; 3];
        let mut d = [0.0; 3];
        for i in 0..3 {
            v[i] = e0v[i] + e1b[i];
            d[i] = e1v[i] + e2b[i];
        }
        (v, d)
    };
    let full = cache.at(st.full);
    let (v, d) = flow(full);
    let mut corr = [0.0; 2];
    let mut r_max = v0[2].abs().max(v[2].abs());
    if let Some(half) = st.half {
        let half = cache.at(half);
        // Lawson RK4: the exact flow carries each stage's N.
        let h = st.h;
        let (vh, dh) = flow(half);
        let add = |v: &V3, d: &V3, p: &Phi, n: &V3, s: f64| {
            let (pn, qn) = (mat_vec(&p.e0, n), mat_vec(&p.e1, n));
            let mut vv = *v;
            let mut dd = *d;
            for i in 0..3 {
                vv[i] += s * pn[i];
                dd[i] += s * qn[i];
            }
            (vv, dd)
        };
        let (n1, c1) = turning_terms(p, &set.g, &v0, 0.0);
        let (v2, d2) = add(&vh, &dh, half, &n1, 0.5 * h);
        let (n2, c2) = turning_terms(p, &set.g, &v2, d2[2]);
        let mut v3 = vh;
        for i in 0..3 {
            v3[i] += 0.5 * h * n2[i];
        }
        let d3 = dh;
        let (n3, c3) = turning_terms(p, &set.g, &v3, d3[2]);
        let (v4, d4) = add(&v, &d, half, &n3, h);
        let (n4, c4) = turning_terms(p, &set.g, &v4, d4[2]);
        let mut n23 = [0.0; 3];
        for i in 0..3 {
            n23[i] = n2[i] + n3[i];
        }
        let (v, d_) = add(&v, &d, full, &n1, h / 6.0);
        let (v, d_) = add(&v, &d_, half, &n23, h / 3.0);
        let mut vn = v;
        for i in 0..3 {
            vn[i] += h / 6.0 * n4[i];
        }
        for j in 0..2 {
            corr[j] = h / 6.0 * (c1[j] + 2.0 * (c2[j] + c3[j]) + c4[j]);
        }
        r_max = r_max
            .max(v2[2].abs())
            .max(v3[2].abs())
            .max(v4[2].abs())
            .max(vn[2].abs());
        return (moved(p, x0, vn, &d_, corr, st), r_max);
    }
    // Exact path: v and d as they are.
    (moved(p, x0, v, &d, corr, st), r_max)
}

/// `x0` moved by the body displacement `d` (and the world correction
/// `corr`, in the frame of `x0`'s yaw), ending at velocity `v`, over the
/// step `st`; the rotors out of contact by their own exact flow.
fn moved(p: &Plant, x0: &State, v: V3, d: &V3, corr: [f64; 2], st: &Step) -> State {
    let mask = st.mask;
    let (s, c) = p.gravity.sin_cos;
    let mut x = *x0;
    let (dx, dy) = (d[0] + corr[0], d[1] + corr[1]);
    x.pose[0] += c * dx - s * dy;
    x.pose[1] += s * dx + c * dy;
    x.pose[2] += d[2];
    x.vel = v;
    let dth = p.dynamics.wheel_speeds(d);
    for i in 0..4 {
        // A stuck wheel's angle is exactly constant.
        if mask & (1 << i) == 0 {
            x.theta[i] += dth[i];
        }
    }
    if p.has_backlash() {
        for i in 0..4 {
            if !p.engaged[i] {
                let (w, turned) = backlash::rotor_flow(p, i, x0.rotor[i], st.h);
                let wheel = if mask & (1 << i) == 0 { dth[i] } else { 0.0 };
                // The encoder follows the rotor, not the wheel.
                x.theta[i] = x0.theta[i] + turned;
                x.rotor[i] = w;
                x.gap[i] = x0.gap[i] + (turned - wheel);
            }
        }
    }
    x
}

/// The step of length `h` from now in the stuck set `mask` under the
/// forcing `b` (the current one), its matrices from the cache or
/// (`fresh`, for event location) computed.
fn step_of(
    p: &Plant,
    cache: &mut PhiCache,
    mask: usize,
    b: V3,
    h: f64,
    linear: bool,
    fresh: bool,
) -> Step {
    let a = &p.dynamics.sets[mask].a;
    let key = if p.has_backlash() {
        p.engaged_mask() << 4 | mask
    } else {
        mask
    };
    let mut get = |i: usize, h: f64| {
        if fresh {
            cache.compute(i, a, h)
        } else {
            cache.get(key, a, h)
        }
    };
    let full = get(0, h);
    let half = (!linear).then(|| get(1, 0.5 * h));
    Step {
        mask,
        b,
        h,
        full,
        half,
    }
}

/// Integrates from now to `t_b` in the current inputs.
pub(super) fn until(p: &mut Plant, cache: &mut PhiCache, t_b: f64, budget: &mut u64) -> Result<()> {
    let mut n_min = 1u32;
    'segment: loop {
        p.refresh_gravity();
        let len = t_b - p.t_s;
        let mask = stuck_mask(&p.modes);
        if len <= 0.0 || (mask.count_ones() >= 3 && !backlash::rotors_active(p)) {
            // Three or four stuck wheels (and no rotor turning in its
            // gap): nothing moves, and the net force is constant until the
            // next switch.
            p.t_s = p.t_s.max(t_b);
            return Ok(());
        }
        let rate_per_s = p.dynamics.sets[mask].rate_per_s;
        // The forcing at the yaw it was computed for (it changes with
        // the yaw only).
        let mut b = forcing(p, mask);
        let mut b_yaw = p.gravity.yaw_rad.to_bits();
        let linear = yaw_stays_still(p, mask, &b);
        // Steps: ‖A·h‖ ≤ 1 for the series; while turning, the yaw moves
        // at most YAW_PER_STEP_RAD a step (from the rate now; checked
        // after each step).
        let mut h_max = if rate_per_s > 0.0 {
            1.0 / rate_per_s
        } else {
            f64::INFINITY
        };
        if !linear {
            h_max = h_max.min(YAW_PER_STEP_RAD / p.x.vel[2].abs().max(1e-300));
        }
        let n = (((len / h_max).ceil() as u32).max(n_min)).next_power_of_two();
        let t0 = p.t_s;
        for j in 1..=n {
            let t_j = if j == n {
                t_b
            } else {
                t0 + len * f64::from(j) / f64::from(n)
            };
            let h = t_j - p.t_s;
            if h <= 0.0 {
                continue;
            }
            if p.gravity.yaw_rad.to_bits() != b_yaw {
                b = forcing(p, mask);
                b_yaw = p.gravity.yaw_rad.to_bits();
            }
            let st = step_of(p, cache, mask, b, h, linear, false);
            let (x1, r_max) = exp_step(p, cache, &st);
            if !linear && r_max * h > 2.0 * YAW_PER_STEP_RAD && n < 1 << 20 {
                // The yaw rate grew within the step: finer steps.
                n_min = 2 * n;
                continue 'segment;
            }
            if event_margin(p, &x1) >= 0.0 {
                p.x = x1;
                p.t_s = t_j;
                p.refresh_gravity();
                check_finite(p)?;
                continue;
            }
            let (xe, tau) = locate_event(p, cache, mask, b, h, linear);
            let flagged = events_at(p, &xe);
            let t_e = if tau >= h { t_j } else { p.t_s + tau };
            take_event(p, xe, t_e, flagged, budget)?;
            check_finite(p)?;
            n_min = 1;
            continue 'segment;
        }
        p.t_s = t_b;
        p.refresh_gravity();
        return Ok(());
    }
}

/// The first instant in `(0, h]` of the step from now at which a wheel
/// has an event (to [`EVENT_RESOLUTION_S`]), and the state there; a
/// secant (Illinois) search on the event margin, bisecting whenever the
/// bracket does not halve. `mask` and `b` are the current stuck set and
/// forcing.
fn locate_event(
    p: &Plant,
    cache: &mut PhiCache,
    mask: usize,
    b: V3,
    h: f64,
    linear: bool,
) -> (State, f64) {
    let at = |cache: &mut PhiCache, tau: f64| {
        let st = step_of(p, cache, mask, b, tau, linear, true);
        let x = exp_step(p, cache, &st).0;
        (event_margin(p, &x), x)
    };
    let (mut lo, mut hi) = (0.0, h);
    let mut g_lo = event_margin(p, &p.x).max(0.0);
    let (mut g_hi, mut x_hi) = at(cache, h);
    let mut width = hi - lo;
    let mut stale = 0;
    // Which end the last step replaced (Illinois).
    let mut last_hi: Option<bool> = None;
    for _ in 0..200 {
        if hi - lo <= EVENT_RESOLUTION_S {
            break;
        }
        let secant = lo + (hi - lo) * g_lo / (g_lo - g_hi);
        let bisect = stale >= 2 || !(secant > lo && secant < hi);
        let t = if bisect { 0.5 * (lo + hi) } else { secant };
        let (g, x) = at(cache, t);
        // Illinois: an end kept twice in a row has its weight halved.
        if g < 0.0 {
            if last_hi == Some(true) {
                g_lo *= 0.5;
            }
            hi = t;
            g_hi = g;
            x_hi = x;
            last_hi = Some(true);
        } else {
            if last_hi == Some(false) {
                g_hi *= 0.5;
            }
            lo = t;
            g_lo = g;
            last_hi = Some(false);
        }
        if bisect || hi - lo <= 0.5 * width {
            stale = 0;
            width = hi - lo;
        } else {
            stale += 1;
        }
    }
    (x_hi, hi)
}
