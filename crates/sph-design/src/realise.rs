//! State-space realisations `x' = A·x + B·u, y = C·x + D·u` of the plant and
//! of every scheme, for other control libraries (python-control, scipy).
//!
//! - [`sampled_plant`]: the exact ZOH model of `A/(s(s+B))·e^(−Ls)` at `Ts`
//!   (sph-core's [`DiscreteModel`], the modified z-transform): states θ
//!   (rad), ω (rad/s) and the `⌈L/Ts⌉` past commands `u[k−1] … u[k−⌈L/Ts⌉]`
//!   (V) as exact delay states; input u (V), output θ (rad).
//! - [`continuous_plant`]: `A/(s(s+B))` in series with the `[N/N]` Padé
//!   approximant of `e^(−Ls)` (continuous time; the delay is approximated).
//! - [`scheme_realisation`]: a scheme's linear part from `(reference_rad,
//!   measured_rad)` to `command_v`, discrete at its `Ts`. It is realised by
//!   Ho–Kalman (exact for a linear time-invariant map: the Hankel matrix of
//!   its Markov parameters has the rank of its minimal order) from the
//!   scheme's own `step` on pulses of `PULSE_RAD` (small enough to stay
//!   inside every output limit and DSMC's boundary layer), then checked
//!   against further Markov parameters the Hankel matrix did not use; a
//!   scheme whose response is not reproduced to `1e-9` is refused. The
//!   predictor's delay line appears as (minimal) delay states. The
//!   realisation starts from the state after one sample at zero: a scheme
//!   that reads the reference's increment (SP-PID's prefilter) takes its
//!   first reference after a reset as its starting point, a zero increment,
//!   where the realisation sees a step. Left out:
//!   the output limit, friction compensation, and any nonlinear law outside
//!   its linear regime (DSMC's `sat(σ/δ)` beyond the boundary layer).

use nalgebra::DMatrix;
use sph_core::{DiscreteModel, Error, Plant, Reason, Scheme};

use crate::linear::Result;

/// A state-space realisation. Discrete when `ts_s` is `Some` (sample time,
/// s), continuous otherwise.
#[derive(Debug, Clone, PartialEq)]
pub struct StateSpace {
    /// State matrix, n×n.
    pub a: DMatrix<f64>,
    /// Input matrix, n×m.
    pub b: DMatrix<f64>,
    /// Output matrix, p×n.
    pub c: DMatrix<f64>,
    /// Feedthrough, p×m.
    pub d: DMatrix<f64>,
    /// Sample time, s (`None`: continuous time).
    pub ts_s: Option<f64>,
}

impl StateSpace {
    /// The Markov parameters `D, C·B, C·A·B, …` (`count` of them).
    pub fn markov(&self, count: usize) -> Vec<DMatrix<f64>> {
        let mut out = Vec::with_capacity(count);
        if count == 0 {
            return out;
        }
        out.push(self.d.clone());
        let mut ak_b = self.b.clone();
        for _ in 1..count {
            out.push(&self.c * &ak_b);
            ak_b = &self.a * &ak_b;
        }
        out
    }
}

/// The exact sampled plant at `ts_s` (see the module doc): input u (V),
/// output θ (rad), states `[θ, ω, u[k−1], …, u[k−⌈L/Ts⌉]]`.
pub fn sampled_plant(plant: &Plant, ts_s: f64) -> Result<StateSpace> {
    let m = DiscreteModel::new(*plant, ts_s)?;
    let nd = m.split.samples();
    let n = 2 + nd;
    let mut a = DMatrix::zeros(n, n);
    let mut b = DMatrix::zeros(n, 1);
    a[(0, 0)] = 1.0;
    a[(0, 1)] = m.full.phi12;
    a[(1, 1)] = m.full.phi22;
    // u[k−j] is the input for j = 0, state 1 + j for j ≥ 1.
    let mut add = |j: usize, w: (f64, f64)| {
        if j == 0 {
            b[(0, 0)] += w.0;
            b[(1, 0)] += w.1;
        } else if j <= nd {
            a[(0, 1 + j)] += w.0;
            a[(1, 1 + j)] += w.1;
        }
    };
    add(m.split.whole, m.gamma_a);
    add(m.split.whole + 1, m.gamma_b);
    if nd > 0 {
        b[(2, 0)] = 1.0;
        for i in 3..n {
            a[(i, i - 1)] = 1.0;
        }
    }
    let mut c = DMatrix::zeros(1, n);
    c[(0, 0)] = 1.0;
    Ok(StateSpace {
        a,
        b,
        c,
        d: DMatrix::zeros(1, 1),
        ts_s: Some(ts_s),
    })
}

/// Largest Padé order [`continuous_plant`] accepts.
pub const MAX_PADE_ORDER: usize = 10;

/// `A/(s(s+B))` in series with the `[N/N]` Padé approximant of `e^(−Ls)`,
/// `N = pade_order` (0: the delay left out). States `[θ, ω, x_pade…]`;
/// input u (V), output θ (rad).
pub fn continuous_plant(plant: &Plant, pade_order: usize) -> Result<StateSpace> {
    let plant = Plant::new(plant.a, plant.b, plant.delay_s)?;
    if pade_order > MAX_PADE_ORDER {
        return Err(Error::new(
            "pade_order",
            Reason::OutOfRange,
            pade_order as f64,
        ));
    }
    let l = plant.delay_s;
    let np = if l > 0.0 { pade_order } else { 0 };
    // P(s) = Σ c_k (L s)^k, c_k = (2N−k)!·N!/((2N)!·k!·(N−k)!);
    // e^(−Ls) ≈ P(−s)/P(s).
    let mut ck = vec![1.0f64; np + 1];
    for k in 1..=np {
        ck[k] = ck[k - 1] * ((np - k + 1) as f64) / (((2 * np - k + 1) * k) as f64);
    }
    // Realised in p = L·s (companion form of the monic P(p), coefficients
    // c_k/c_N), then s = p/L: the Padé block's A and B scale by 1/L, which
    // keeps the matrix entries of the order of (2N)!/N!/L instead of L^−N.
    let den: Vec<f64> = (0..=np).map(|k| ck[k] / ck[np]).collect();
    let sign = |k: usize| if k % 2 == 0 { 1.0 } else { -1.0 };
    let num: Vec<f64> = (0..=np).map(|k| sign(k) * ck[k] / ck[np]).collect();
    let dp = num[np];
    let inv_l = if np > 0 { 1.0 / l } else { 0.0 };
    let n = 2 + np;
    let mut a = DMatrix::zeros(n, n);
    let mut b = DMatrix::zeros(n, 1);
    a[(0, 1)] = 1.0;
    a[(1, 1)] = -plant.b;
    // ω' = −B·ω + A·v, v = Cp·xp + Dp·u.
    b[(1, 0)] = plant.a * dp;
    for i in 0..np {
        a[(1, 2 + i)] = plant.a * (num[i] - dp * den[i]);
        if i + 1 < np {
            a[(2 + i, 3 + i)] = inv_l;
        }
        a[(1 + np, 2 + i)] = -den[i] * inv_l;
    }
    if np > 0 {
        b[(1 + np, 0)] = inv_l;
    }
    let mut c = DMatrix::zeros(1, n);
    c[(0, 0)] = 1.0;
    Ok(StateSpace {
        a,
        b,
        c,
        d: DMatrix::zeros(1, 1),
        ts_s: None,
    })
}

/// Pulse amplitude of the realisation, rad.
pub const PULSE_RAD: f64 = 1e-6;

/// Hankel block rows (and columns) tried, smallest first: the first window
/// wider than the realised order whose realisation reproduces the response
/// is kept (a narrow window is better conditioned when the response grows,
/// as an integrating controller's does; a wide one resolves higher orders).
const HANKEL_BLOCKS: [usize; 4] = [12, 16, 24, 40];

/// Markov parameters compared: three times the widest window.
const CHECK_SAMPLES: usize = 120;

/// Largest relative misfit of the realisation's Markov parameters accepted.
pub const REALISATION_TOL: f64 = 1e-9;

/// The Markov parameters of `scheme` (a copy, reset and primed by one
/// sample at zero, which starts its increment tracker): `count` of them,
/// each `[∂u/∂r, ∂u/∂y]`, from its own `step` on pulses of [`PULSE_RAD`].
pub fn scheme_markov<S: Scheme<f64> + Clone>(scheme: &S, count: usize) -> Vec<[f64; 2]> {
    let mut h = vec![[0.0; 2]; count];
    for input in 0..2 {
        let mut s = scheme.clone();
        s.reset();
        s.step(0.0, 0.0);
        for (k, hk) in h.iter_mut().enumerate() {
            let x = if k == 0 { PULSE_RAD } else { 0.0 };
            let u = if input == 0 {
                s.step(x, 0.0)
            } else {
                s.step(0.0, x)
            };
            hk[input] = u / PULSE_RAD;
        }
    }
    h
}

/// The linear part of `scheme` at `ts_s` from `(reference_rad,
/// measured_rad)` to `command_v` (see the module doc): discrete, minimal.
pub fn scheme_realisation<S: Scheme<f64> + Clone>(scheme: &S, ts_s: f64) -> Result<StateSpace> {
    let h = scheme_markov(scheme, CHECK_SAMPLES + 1);
    if h.iter().flatten().any(|v| !v.is_finite()) {
        return Err(Error::new("command_v", Reason::NotFinite, f64::NAN));
    }
    let mut best = f64::INFINITY;
    for blocks in HANKEL_BLOCKS {
        let (ss, n) = era(&h, blocks, ts_s)?;
        let misfit = misfit(&ss, &h);
        if n < blocks && misfit <= REALISATION_TOL {
            return Ok(ss);
        }
        best = best.min(misfit);
    }
    // Not linear time-invariant over the window, or of a higher order than
    // the widest Hankel matrix resolves.
    Err(Error::new("realisation", Reason::OutOfRange, best))
}

/// Largest misfit of `ss`'s Markov parameters to `h`, relative to max |h|.
fn misfit(ss: &StateSpace, h: &[[f64; 2]]) -> f64 {
    let scale = h.iter().flatten().fold(0.0f64, |a, v| a.max(v.abs()));
    ss.markov(h.len())
        .iter()
        .zip(h)
        .flat_map(|(m, v)| [(m[(0, 0)] - v[0]).abs(), (m[(0, 1)] - v[1]).abs()])
        .fold(0.0f64, f64::max)
        / scale.max(f64::MIN_POSITIVE)
}

/// Ho–Kalman on `blocks`×`blocks` Hankel blocks of `h`: the realisation and
/// its order.
fn era(h: &[[f64; 2]], blocks: usize, ts_s: f64) -> Result<(StateSpace, usize)> {
    let r = blocks;
    let hk = |k: usize, c: usize| h.get(k).map_or(0.0, |v| v[c]);
    let h0 = DMatrix::from_fn(r, 2 * r, |i, j| hk(i + j / 2 + 1, j % 2));
    let h1 = DMatrix::from_fn(r, 2 * r, |i, j| hk(i + j / 2 + 2, j % 2));
    let mut d = DMatrix::zeros(1, 2);
    d[(0, 0)] = hk(0, 0);
    d[(0, 1)] = hk(0, 1);
    let svd = h0.svd(true, true);
    let (u, vt) = match (svd.u, svd.v_t) {
        (Some(u), Some(vt)) => (u, vt),
        _ => return Err(Error::new("svd", Reason::OutOfRange, f64::NAN)),
    };
    let sv = &svd.singular_values;
    let s0 = sv.iter().cloned().fold(0.0, f64::max);
    let n = sv.iter().filter(|s| **s > s0 * 1e-11).count();
    if n == 0 {
        let ss = StateSpace {
            a: DMatrix::zeros(0, 0),
            b: DMatrix::zeros(0, 2),
            c: DMatrix::zeros(1, 0),
            d,
            ts_s: Some(ts_s),
        };
        return Ok((ss, 0));
    }
    let un = u.columns(0, n);
    let vn = vt.rows(0, n);
    let sq = DMatrix::from_fn(n, n, |i, j| if i == j { sv[i].sqrt() } else { 0.0 });
    let isq = DMatrix::from_fn(n, n, |i, j| if i == j { 1.0 / sv[i].sqrt() } else { 0.0 });
    let obs = un * &sq;
    let ctr = &sq * vn;
    let ss = StateSpace {
        a: &isq * un.transpose() * &h1 * vn.transpose() * &isq,
        b: ctr.columns(0, 2).into_owned(),
        c: obs.rows(0, 1).into_owned(),
        d,
        ts_s: Some(ts_s),
    };
    Ok((ss, n))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linear::build_scheme;
    use sph_core::{SmithConfig, SCHEME_NAMES};

    /// The realisation's impulse responses equal the scheme's own step
    /// (long past the Hankel window), and its response to an arbitrary
    /// input sequence equals the scheme's: the paper's delay and one of
    /// nearly the delay line's capacity.
    #[test]
    fn realisation_reproduces_every_scheme() {
        for (delay, name) in [0.0539, 0.19]
            .into_iter()
            .flat_map(|l| SCHEME_NAMES.iter().map(move |n| (l, *n)))
        {
            let mut cfg = SmithConfig::paper_exact();
            cfg.output_limit_v = 1e12;
            cfg.model = Plant::paper().with_delay(delay).unwrap();
            let s = build_scheme(name, &cfg).unwrap();
            let ss = scheme_realisation(&s, cfg.ts_s).unwrap();
            let own = scheme_markov(&s, 400);
            let real = ss.markov(400);
            let scale = own.iter().flatten().fold(0.0f64, |a, v| a.max(v.abs()));
            for (k, (o, m)) in own.iter().zip(&real).enumerate() {
                for c in 0..2 {
                    assert!(
                        (o[c] - m[(0, c)]).abs() <= 1e-9 * scale,
                        "{name} h[{k}][{c}]: {} vs {}",
                        o[c],
                        m[(0, c)]
                    );
                }
            }
            // A forced response (the state-space recursion vs the step), small
            // enough for DSMC to stay inside its boundary layer.
            let mut live = s;
            live.reset();
            live.step(0.0, 0.0);
            let mut x = DMatrix::zeros(ss.a.nrows(), 1);
            let mut peak = 0.0f64;
            for k in 0..300 {
                let r = 1e-5 * (0.05 * k as f64).sin();
                let y = 1e-5 * (0.13 * k as f64).cos() - 1e-5;
                let w = DMatrix::from_column_slice(2, 1, &[r, y]);
                let u_ss = (&ss.c * &x + &ss.d * &w)[(0, 0)];
                x = &ss.a * &x + &ss.b * &w;
                let u = live.step(r, y);
                peak = peak.max(u.abs());
                assert!(
                    (u - u_ss).abs() <= 1e-9 * peak,
                    "{name} k={k}: {u} vs {u_ss}"
                );
            }
        }
    }

    /// The sampled plant's step response equals the exact continuous
    /// solution with the delayed input (θ = A/B·((t−L) − (1−e^(−B(t−L)))/B)).
    #[test]
    fn sampled_plant_is_the_exact_step_response() {
        for delay in [0.0, 0.025, 0.0539, 0.1] {
            let p = Plant::new(3.0, 2.5, delay).unwrap();
            let ss = sampled_plant(&p, 0.025).unwrap();
            let mut x = DMatrix::zeros(ss.a.nrows(), 1);
            for k in 0..200 {
                let t = k as f64 * 0.025 - delay;
                let exact = if t > 0.0 {
                    p.a / p.b * (t + (-(p.b * t)).exp_m1() / p.b)
                } else {
                    0.0
                };
                let y = (&ss.c * &x)[(0, 0)];
                assert!(
                    (y - exact).abs() <= 1e-12 * exact.abs().max(1.0),
                    "L={delay} k={k}"
                );
                x = &ss.a * &x + &ss.b;
            }
        }
    }

    /// The Padé plant's frequency response: |·| that of A/(jω(jω+B))
    /// (the approximant is all-pass), phase within the approximant's error.
    #[test]
    fn pade_plant_frequency_response() {
        let p = Plant::paper();
        let ss = continuous_plant(&p, 6).unwrap();
        for w in [0.1, 1.0, 5.0, 20.0] {
            let n = ss.a.nrows();
            let jw = num_complex::Complex64::new(0.0, w);
            let m = DMatrix::from_fn(n, n, |i, j| {
                let v = num_complex::Complex64::new(-ss.a[(i, j)], 0.0);
                if i == j {
                    v + jw
                } else {
                    v
                }
            });
            let b = ss.b.map(|v| num_complex::Complex64::new(v, 0.0));
            let x = m.lu().solve(&b).unwrap();
            let g: num_complex::Complex64 = (0..n).map(|i| x[(i, 0)] * ss.c[(0, i)]).sum();
            let exact = p.a / (jw * (jw + p.b)) * (-jw * p.delay_s).exp();
            assert!(
                (g - exact).norm() <= 1e-6 * exact.norm(),
                "w={w}: {g} vs {exact}"
            );
        }
        assert!(continuous_plant(&p, MAX_PADE_ORDER + 1).is_err());
    }
}
