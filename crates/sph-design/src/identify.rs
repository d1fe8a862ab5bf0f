//! System identification of one motor from a logged voltage/encoder record
//! (paper Section 4.2): the IPTD parameters A, B, L and the friction voltages
//! `V_f^S` (stiction break-away) and `V_f^K` (Coulomb).
//!
//! Two estimators, reported side by side:
//! - **eq. 10**, the paper's method: on each voltage step from rest, the
//!   steady-state velocity `θ̇_s` (slope of θ over the last third of the step),
//!   the settling time `t_s` of the numerically differentiated velocity to
//!   95 % of `θ̇_s`, then `B = 3/t_s`, `P_m = θ̇_s/V`, `A = P_m·B`; the delay
//!   is the time from the step to the first encoder count.
//! - **least squares** over every sample of every step: from rest, under a
//!   constant voltage V the motor follows
//!   `θ(t) = c + K·(V − V_f^K·sign V)·g(t − t0 − L)`,
//!   `g(τ) = τ − (1 − e^(−Bτ))/B` (0 for τ < 0), `K = A/B`. For fixed (B, L)
//!   the model is linear in `K`, `K·V_f^K` and the per-step offsets `c`,
//!   which are eliminated exactly (variable projection); (B, L) are found by a
//!   grid search refined by Nelder–Mead.
//!
//! Accuracy (tests/identify.rs, three simulated motors, 4-pulse encoder,
//! 16 steps of ±1.5…6 V plus two slow ramps, logged at 1 kHz): least squares
//! within 0.5 % on A and B and 0.3 ms on L; eq. 10 off by 15–25 %. Logged at
//! 5 ms: 1.5 % and 1 ms; at 25 ms (the control rate): ≈ 4 % and 2 ms. Log
//! identification runs fast.
//!
//! Stiction is bracketed by the largest |V| held at rest without moving and
//! the smallest |V| (seen through the delay) at which the motor broke away; a
//! slow voltage ramp makes the bracket tight.

use serde::{Deserialize, Serialize};

/// What went wrong.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum IdentifyError {
    /// The arrays differ in length or are too short.
    #[error("{0}")]
    Shape(String),
    /// A value is NaN/∞ or time is not increasing.
    #[error("{0}")]
    BadValue(String),
    /// No usable voltage step from rest in the record.
    #[error("no voltage step from rest that moved the motor: nothing to identify")]
    NoSteps,
}

/// The paper's eq. 10 estimate.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Eq10Estimate {
    /// A, rad/(V·s²).
    pub a: f64,
    /// B, 1/s.
    pub b: f64,
    /// Delay, s.
    pub delay_s: f64,
}

/// Identified parameters of one motor (motor-shaft frame).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MotorIdentification {
    /// A, rad/(V·s²) (least squares).
    pub a: f64,
    /// B, 1/s (least squares).
    pub b: f64,
    /// Input delay L, s (least squares).
    pub delay_s: f64,
    /// Stiction break-away voltage `V_f^S`, V (NaN if the record cannot bracket it).
    pub stiction_v: f64,
    /// Coulomb voltage `V_f^K`, V (least squares).
    pub coulomb_v: f64,
    /// The paper's eq. 10 method on the same record.
    pub eq10: Eq10Estimate,
    /// RMS residual of the least-squares fit, rad.
    pub rms_residual_rad: f64,
    /// Voltage steps used.
    pub steps: usize,
}

/// One constant-voltage interval that starts with the motor at rest and moves it.
#[derive(Debug, Clone)]
struct Step {
    t0: f64,
    v: f64,
    /// Sample indices `[i0, i1)`.
    i0: usize,
    i1: usize,
    /// Encoder edges inside the step: (time, boundary crossed relative to
    /// the resting count's lower boundary), rad.
    edges: Vec<(f64, f64)>,
}

/// The times at which θ crossed pulse boundaries between `i0` and `i1`. A
/// truncating encoder reads `floor(θ/q)`: going up from n to n+1 θ crossed
/// `(n+1)·q`, going down from n to n−1 it crossed `n·q`. A crossing is
/// placed at the middle of the sample interval in which it was seen
/// (several crossings in one interval are spread evenly across it).
fn edges(t: &[f64], th: &[f64], q: f64, i0: usize, i1: usize) -> Vec<(f64, f64)> {
    let base = (th[i0] / q).round();
    let mut out = Vec::new();
    for i in (i0 + 1)..i1 {
        let n0 = (th[i - 1] / q).round();
        let n1 = (th[i] / q).round();
        let k = (n1 - n0).abs() as usize;
        for j in 0..k {
            let n = if n1 > n0 {
                n0 + 1.0 + j as f64
            } else {
                n0 - j as f64
            };
            let frac = (j as f64 + 0.5) / k as f64;
            out.push((t[i - 1] + frac * (t[i] - t[i - 1]), (n - base) * q));
        }
    }
    out
}

fn validate(time_s: &[f64], voltage_v: &[f64], angle_rad: &[f64]) -> Result<(), IdentifyError> {
    let n = time_s.len();
    if voltage_v.len() != n || angle_rad.len() != n {
        return Err(IdentifyError::Shape(format!(
            "time_s, voltage_v and angle_rad must have the same length (got {}, {}, {})",
            n,
            voltage_v.len(),
            angle_rad.len()
        )));
    }
    if n < 10 {
        return Err(IdentifyError::Shape(format!(
            "need at least 10 samples, got {n}"
        )));
    }
    for (name, xs) in [
        ("time_s", time_s),
        ("voltage_v", voltage_v),
        ("angle_rad", angle_rad),
    ] {
        if let Some(i) = xs.iter().position(|x| !x.is_finite()) {
            return Err(IdentifyError::BadValue(format!(
                "{name}[{i}] is not finite"
            )));
        }
    }
    if let Some(i) = time_s.windows(2).position(|w| w[1] <= w[0]) {
        return Err(IdentifyError::BadValue(format!(
            "time_s must increase (at index {})",
            i + 1
        )));
    }
    Ok(())
}

/// Splits the record at voltage changes; keeps intervals of constant nonzero
/// voltage that start at rest (θ unchanged over the preceding `rest_s`) and
/// move the motor by more than two pulses.
fn find_steps(t: &[f64], v: &[f64], th: &[f64], pulse: f64, rest_s: f64) -> Vec<Step> {
    let n = t.len();
    let mut out = Vec::new();
    let mut i = 1;
    while i < n {
        if (v[i] - v[i - 1]).abs() > 1e-9 && v[i].abs() > 1e-9 {
            let i0 = i;
            let mut i1 = i0 + 1;
            while i1 < n && (v[i1] - v[i0]).abs() <= 1e-9 {
                i1 += 1;
            }
            // At rest before the step?
            let mut j = i0;
            while j > 0 && t[i0] - t[j - 1] <= rest_s {
                j -= 1;
            }
            let at_rest = t[i0] - t[j] >= 0.5 * rest_s
                && th[j..=i0].iter().all(|x| (x - th[i0]).abs() < 0.5 * pulse);
            let moved = (th[i1 - 1] - th[i0]).abs() > 2.0 * pulse;
            if at_rest && moved && i1 - i0 >= 8 {
                let e = edges(t, th, pulse, i0, i1);
                out.push(Step {
                    t0: t[i0],
                    v: v[i0],
                    i0,
                    i1,
                    edges: e,
                });
            }
            i = i1;
        } else {
            i += 1;
        }
    }
    out
}

fn g(tau: f64, b: f64) -> f64 {
    if tau <= 0.0 {
        0.0
    } else {
        let x = b * tau;
        if x < 1e-6 {
            0.5 * b * tau * tau
        } else {
            tau + (-x).exp_m1() / b
        }
    }
}

/// Residual sum of squares and the linear solution `(K, K·V_k)` for fixed
/// (B, L), over the encoder edges of every step; each step's unknown
/// starting position within its resting pulse is eliminated exactly.
fn project(steps: &[Step], b: f64, l: f64) -> Option<(f64, f64, f64)> {
    let (mut s11, mut s12, mut s22, mut r1, mut r2, mut yy) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    for s in steps {
        if s.edges.is_empty() {
            continue;
        }
        let m = s.edges.len() as f64;
        let sg = s.v.signum();
        let (mut mg, mut my) = (0.0, 0.0);
        for &(te, y) in &s.edges {
            mg += g(te - s.t0 - l, b);
            my += y;
        }
        mg /= m;
        my /= m;
        for &(te, y) in &s.edges {
            let gc = g(te - s.t0 - l, b) - mg;
            let x1 = s.v * gc;
            let x2 = -sg * gc;
            let y = y - my;
            s11 += x1 * x1;
            s12 += x1 * x2;
            s22 += x2 * x2;
            r1 += x1 * y;
            r2 += x2 * y;
            yy += y * y;
        }
    }
    let det = s11 * s22 - s12 * s12;
    if det.abs() <= 1e-300 || !det.is_finite() {
        return None;
    }
    let k = (r1 * s22 - r2 * s12) / det;
    let kvk = (s11 * r2 - s12 * r1) / det;
    let rss = yy - k * r1 - kvk * r2;
    Some((rss.max(0.0), k, kvk))
}

/// Minimises `f` over 2-D by Nelder–Mead from `x0` with initial steps `dx`.
fn nelder_mead(f: impl Fn([f64; 2]) -> f64, x0: [f64; 2], dx: [f64; 2], iters: usize) -> [f64; 2] {
    let mut p = [x0, [x0[0] + dx[0], x0[1]], [x0[0], x0[1] + dx[1]]];
    let mut fv = p.map(&f);
    for _ in 0..iters {
        let mut idx = [0, 1, 2];
        idx.sort_by(|&a, &b| fv[a].total_cmp(&fv[b]));
        let (bi, mi, wi) = (idx[0], idx[1], idx[2]);
        let c = [(p[bi][0] + p[mi][0]) / 2.0, (p[bi][1] + p[mi][1]) / 2.0];
        let at = |s: f64| [c[0] + s * (p[wi][0] - c[0]), c[1] + s * (p[wi][1] - c[1])];
        let xr = at(-1.0);
        let fr = f(xr);
        if fr < fv[bi] {
            let xe = at(-2.0);
            let fe = f(xe);
            if fe < fr {
                p[wi] = xe;
                fv[wi] = fe;
            } else {
                p[wi] = xr;
                fv[wi] = fr;
            }
        } else if fr < fv[mi] {
            p[wi] = xr;
            fv[wi] = fr;
        } else {
            let xc = at(0.5);
            let fc = f(xc);
            if fc < fv[wi] {
                p[wi] = xc;
                fv[wi] = fc;
            } else {
                for &k in &[mi, wi] {
                    p[k] = [(p[k][0] + p[bi][0]) / 2.0, (p[k][1] + p[bi][1]) / 2.0];
                    fv[k] = f(p[k]);
                }
            }
        }
    }
    let best = (0..3).min_by(|&a, &b| fv[a].total_cmp(&fv[b])).unwrap_or(0);
    p[best]
}

/// The paper's eq. 10 on each step, averaged.
fn eq10(steps: &[Step], t: &[f64], th: &[f64], pulse: f64) -> Eq10Estimate {
    let (mut sa, mut sb, mut sl, mut n) = (0.0, 0.0, 0.0, 0.0);
    for s in steps {
        let (i0, i1) = (s.i0, s.i1);
        // Steady-state velocity: least-squares slope over the last third.
        let j0 = i1 - (i1 - i0) / 3;
        let m = (i1 - j0) as f64;
        let tm = t[j0..i1].iter().sum::<f64>() / m;
        let ym = th[j0..i1].iter().sum::<f64>() / m;
        let (mut sxy, mut sxx) = (0.0, 0.0);
        for i in j0..i1 {
            sxy += (t[i] - tm) * (th[i] - ym);
            sxx += (t[i] - tm) * (t[i] - tm);
        }
        let vs = sxy / sxx;
        // Motion start: first count change.
        let Some(k_move) = (i0..i1).find(|&i| (th[i] - th[i0]).abs() >= 0.5 * pulse) else {
            continue;
        };
        let delay = t[k_move] - s.t0;
        // Velocity by central differences over a window of ten pulses at the
        // steady speed (the encoder's quantisation then costs < 10 %); the
        // settling time is the last time it is outside ±5 % of θ̇_s.
        let w_s = (30.0 * pulse / vs.abs()).max(2.0 * (t[i0 + 1] - t[i0]));
        let mut ts = f64::NAN;
        for i in k_move..i1 {
            let (Some(a), Some(c)) = (
                (k_move..=i).rev().find(|&j| t[i] - t[j] >= 0.5 * w_s),
                (i..i1).find(|&j| t[j] - t[i] >= 0.5 * w_s),
            ) else {
                continue;
            };
            let vel = (th[c] - th[a]) / (t[c] - t[a]);
            if (vel - vs).abs() > 0.05 * vs.abs() {
                ts = t[i] - t[k_move];
            }
        }
        if ts.is_nan() || ts <= 0.0 {
            continue;
        }
        let b = 3.0 / ts;
        sa += vs / s.v * b;
        sb += b;
        sl += delay;
        n += 1.0;
    }
    Eq10Estimate {
        a: sa / n,
        b: sb / n,
        delay_s: sl / n,
    }
}

/// Time from rest for the model `K·(V − V_k)·g(τ)` to travel one pulse, s
/// (∞ if the voltage cannot move it).
fn time_to_travel(q: f64, k: f64, b: f64, drive_v: f64) -> f64 {
    let rate = k * drive_v;
    if rate.is_nan() || rate <= 0.0 {
        return f64::INFINITY;
    }
    let (mut lo, mut hi) = (0.0f64, 10.0f64);
    if g(hi, b) * rate < q {
        return f64::INFINITY;
    }
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if g(mid, b) * rate < q {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    hi
}

/// Stiction `V_f^S` bracketed with the identified model: at each
/// break-away (first encoder edge after rest at `t_e`), the motor broke away
/// between `t_e − τ_q` and `t_e` (`τ_q` the time to travel one pulse), so
/// `V_f^S` lies between the smallest and the largest |V| seen through the
/// delay in that window; a voltage held at rest for longer than `τ_q + 0.1 s`
/// is a lower bound. The estimate is the middle of the intersection; NaN if
/// the bounds do not meet.
#[allow(clippy::too_many_arguments)]
fn stiction(t: &[f64], v: &[f64], th: &[f64], q: f64, l: f64, k: f64, b: f64, vk: f64) -> f64 {
    let v_at = |time: f64| -> f64 {
        match t.iter().rposition(|&x| x <= time) {
            Some(i) => v[i].abs(),
            None => 0.0,
        }
    };
    let (mut lower, mut upper) = (0.0f64, f64::INFINITY);
    let mut rest_since = t[0];
    let mut rest_pos = th[0];
    let mut moving = false;
    let mut last_edge = t[0];
    for i in 1..t.len() {
        if th[i] != th[i - 1] {
            last_edge = t[i];
        }
        if !moving {
            if (th[i] - rest_pos).abs() >= 0.5 * q {
                moving = true;
                let te = t[i];
                let hi = v_at(te - l);
                let tq = time_to_travel(q, k, b, hi - vk);
                if tq.is_finite() {
                    let (mut wlo, mut whi) = (f64::INFINITY, 0.0f64);
                    for j in 0..t.len() {
                        let tj = t[j] + l;
                        // Two samples of margin: the window must reach back to
                        // a voltage seen before the break-away.
                        if tj >= te - tq - 2.0 * (t[i] - t[i - 1]) && tj <= te {
                            wlo = wlo.min(v[j].abs());
                            whi = whi.max(v[j].abs());
                        }
                    }
                    whi = whi.max(hi);
                    lower = lower.max(wlo);
                    upper = upper.min(whi);
                }
            } else {
                // Held at rest: every voltage seen long enough ago is a lower bound.
                let seen = v_at(t[i] - l);
                let tq = time_to_travel(q, k, b, seen - vk);
                if t[i] - rest_since > tq + 0.1 && v_at(t[i] - l - tq - 0.1) >= seen {
                    lower = lower.max(seen);
                }
            }
        } else if t[i] - last_edge > 0.2 {
            // No edge for 0.2 s: at rest again.
            moving = false;
            rest_pos = th[i];
            rest_since = t[i];
        }
    }
    if upper.is_finite() && lower <= upper {
        0.5 * (lower + upper)
    } else {
        f64::NAN
    }
}

/// Identifies one motor from `time_s` (s, increasing), the applied
/// `voltage_v` (V, held constant between samples) and the encoder
/// `angle_rad` (rad, motor shaft, quantised to `pulse_rad`).
pub fn identify(
    time_s: &[f64],
    voltage_v: &[f64],
    angle_rad: &[f64],
    pulse_rad: f64,
) -> Result<MotorIdentification, IdentifyError> {
    validate(time_s, voltage_v, angle_rad)?;
    if pulse_rad.is_nan() || pulse_rad <= 0.0 || pulse_rad.is_infinite() {
        return Err(IdentifyError::BadValue(format!(
            "pulse_rad = {pulse_rad} must be > 0"
        )));
    }
    let (t, v, th) = (time_s, voltage_v, angle_rad);
    let steps = find_steps(t, v, th, pulse_rad, 0.1);
    if steps.is_empty() {
        return Err(IdentifyError::NoSteps);
    }
    // Grid over (ln B, L), then Nelder–Mead.
    let cost = |x: [f64; 2]| -> f64 {
        let (b, l) = (x[0].exp(), x[1]);
        if !(0.0..=0.5).contains(&l) || !(0.01..=1e4).contains(&b) {
            return f64::INFINITY;
        }
        project(&steps, b, l).map_or(f64::INFINITY, |r| r.0)
    };
    let mut best = ([3.0f64.ln(), 0.0], f64::INFINITY);
    for ib in 0..24 {
        let lb = (0.5f64).ln() + ib as f64 * ((500.0f64).ln() - (0.5f64).ln()) / 23.0;
        for il in 0..26 {
            let x = [lb, il as f64 * 0.008];
            let c = cost(x);
            if c < best.1 {
                best = (x, c);
            }
        }
    }
    let x = nelder_mead(cost, best.0, [0.15, 0.004], 200);
    let (b, l) = (x[0].exp(), x[1]);
    let (rss, k, kvk) = project(&steps, b, l).ok_or(IdentifyError::NoSteps)?;
    let n: usize = steps.iter().map(|s| s.edges.len()).sum::<usize>().max(1);
    let eq = eq10(&steps, t, th, pulse_rad);
    Ok(MotorIdentification {
        a: k * b,
        b,
        delay_s: l,
        stiction_v: stiction(t, v, th, pulse_rad, l, k, b, kvk / k),
        coulomb_v: kvk / k,
        eq10: eq,
        rms_residual_rad: (rss / n as f64).sqrt(),
        steps: steps.len(),
    })
}
