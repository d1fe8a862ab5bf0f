//! What measurement noise costs the motor: the sampled loop's gain from
//! noise on the measured angle to the command, and the RMS command that
//! encoder quantisation causes.
//!
//! The loop is the one of Fig. 5 (the scheme as implemented at `Ts`, the
//! plant integrated exactly with its continuous delay, no saturation), run
//! with `r = 0`, no disturbance and a 1-rad impulse added to the angle the
//! controller reads at sample [`NOISE_ONSET`]. The command it answers with
//! from then on, `h[k]` (V/rad), is the impulse response of the linear map
//! `N(z) → U(z)`, so
//!
//! ```text
//! gain(ω) = |Σ_k h[k]·e^(−jωk·Ts)|,    peak over 0 < ω ≤ π/Ts
//! RMS(u)  = σ·√(Σ_k h[k]²),            σ² = q²/12
//! ```
//!
//! the second for white noise of variance σ² at the measurement: the
//! quantisation error of an encoder with pulse `q` rad, uniform on ±q/2.

use serde::{Deserialize, Serialize};
use sph_core::{Error, Plant, Reason, Scheme, SmithConfig};

use crate::linear::{simulate_scheme_noisy, Disturbance, LinearConfig, Result, PULSE_RAD};

/// Samples of the noise-to-command impulse response (819 s at 25 ms: the
/// slowest nominal mode, DSMC-IS's reaching pole at 0.05 1/s, decays by
/// e^(−40) in it).
pub const NOISE_SAMPLES: usize = 1 << 15;

/// The sample the impulse is applied at. Not the first: there the
/// schemes' input stage has no previous angle, so the parts that run on
/// increments (H, the filters, the derivative) do not see an impulse at
/// sample 0, and the response is not the stationary loop's (for SP-H its
/// peak gain reads 0.61 instead of 0.37 V/rad). From the second sample on
/// the loop is time-invariant (a unit test checks two onsets agree).
pub const NOISE_ONSET: usize = 8;

/// Frequencies of the first scan of the peak gain (uniform on (0, π/Ts]),
/// before a golden-section refinement around the largest.
const PEAK_SCAN: usize = 1024;

/// The measurement-noise sensitivity of one sampled loop.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NoiseSensitivity {
    /// Peak over 0 < ω ≤ π/Ts of the gain from measurement noise to
    /// command, V/rad.
    pub gain_v_per_rad: f64,
    /// Where the peak is, rad/s.
    pub omega_at_peak_rad_s: f64,
    /// The quantisation step `q` the RMS is for, rad.
    pub quantum_rad: f64,
    /// RMS command caused by white measurement noise of variance `q²/12`, V.
    pub rms_v: f64,
}

/// The command `h[k]` (V per rad of noise) of `built` (sample time `ts_s`,
/// built without an output limit) on `plant`, for a 1-rad impulse added to
/// its measurement at sample `onset` (≥ 1; [`NOISE_ONSET`]), over `samples`
/// samples from the impulse on.
pub fn noise_response<S: Scheme<f64>>(
    built: S,
    ts_s: f64,
    plant: &Plant,
    onset: usize,
    samples: usize,
) -> Result<Vec<f64>> {
    if onset == 0 {
        return Err(Error::new("onset", Reason::OutOfRange, 0.0));
    }
    let mut controller = SmithConfig::paper_exact();
    controller.ts_s = ts_s;
    controller.output_limit_v = 1e12;
    let cfg = LinearConfig {
        plant: *plant,
        controller,
        reference_rad: 0.0,
        disturbance: Disturbance::Step { amplitude_v: 0.0 },
        disturbance_time_s: 0.0,
        duration_s: ts_s * (onset + samples) as f64,
        substeps: 1,
    };
    let mut noise = vec![0.0; onset + 1];
    noise[onset] = 1.0;
    let u = simulate_scheme_noisy(built, &cfg, &noise)?.command_v;
    Ok(u.get(onset..).map(<[f64]>::to_vec).unwrap_or_default())
}

/// `|Σ h[k]·z^(−k)|` at `z = e^(jθ)` (Horner).
fn dtft_abs(h: &[f64], theta: f64) -> f64 {
    let (s, c) = (-theta).sin_cos();
    let (mut re, mut im) = (0.0f64, 0.0f64);
    for &v in h.iter().rev() {
        let r = re * c - im * s;
        im = re * s + im * c;
        re = r + v;
    }
    re.hypot(im)
}

/// The noise sensitivity of the impulse response `h` (V/rad, sample time
/// `ts_s`) for quantisation step `quantum_rad`. Refused (`noise_response`,
/// [`Reason::OutOfRange`]) when the response has not decayed by its end:
/// the loop is unstable, or slower than [`NOISE_SAMPLES`] resolves.
pub fn sensitivity_of(h: &[f64], ts_s: f64, quantum_rad: f64) -> Result<NoiseSensitivity> {
    let energy: f64 = h.iter().map(|v| v * v).sum();
    if !(energy.is_finite() && energy > 0.0) {
        return Err(Error::new("noise_response", Reason::OutOfRange, energy));
    }
    let tail: f64 = h[h.len() - h.len() / 4..].iter().map(|v| v * v).sum();
    if tail > 1e-12 * energy {
        return Err(Error::new(
            "noise_response",
            Reason::OutOfRange,
            tail / energy,
        ));
    }
    // The part that carries anything (the rest is below rounding).
    let big = h.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let end = h
        .iter()
        .rposition(|v| v.abs() > 1e-14 * big)
        .map_or(1, |i| i + 1);
    let h = &h[..end];
    let step = core::f64::consts::PI / PEAK_SCAN as f64;
    let (mut best, mut at) = (0.0f64, step);
    for i in 1..=PEAK_SCAN {
        let th = i as f64 * step;
        let g = dtft_abs(h, th);
        if g > best {
            best = g;
            at = th;
        }
    }
    // Golden section on the bracket around the scan's maximum.
    let (mut a, mut b) = (
        (at - step).max(1e-9),
        (at + step).min(core::f64::consts::PI),
    );
    let r = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..60 {
        let x1 = b - r * (b - a);
        let x2 = a + r * (b - a);
        if dtft_abs(h, x1) > dtft_abs(h, x2) {
            b = x2;
        } else {
            a = x1;
        }
    }
    let th = 0.5 * (a + b);
    let g = dtft_abs(h, th);
    if g > best {
        best = g;
        at = th;
    }
    let sigma = quantum_rad / 12f64.sqrt();
    Ok(NoiseSensitivity {
        gain_v_per_rad: best,
        omega_at_peak_rad_s: at / ts_s,
        quantum_rad,
        rms_v: sigma * energy.sqrt(),
    })
}

/// The noise sensitivity of `built` (sample time `ts_s`, no output limit)
/// on `plant`, with the RMS for one encoder pulse at the motor shaft
/// ([`PULSE_RAD`]).
pub fn noise_sensitivity_of<S: Scheme<f64>>(
    built: S,
    ts_s: f64,
    plant: &Plant,
) -> Result<NoiseSensitivity> {
    let h = noise_response(built, ts_s, plant, NOISE_ONSET, NOISE_SAMPLES)?;
    sensitivity_of(&h, ts_s, PULSE_RAD)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_first_order_response_has_its_closed_forms() {
        // h[k] = a^k: H(z) = 1/(1 − a·z⁻¹); for a < 0 the peak is at
        // ω = π/Ts, 1/(1 − |a|); the energy is 1/(1 − a²).
        let a: f64 = -0.6;
        let h: Vec<f64> = (0..400).map(|k| a.powi(k)).collect();
        let s = sensitivity_of(&h, 0.025, 1.0).unwrap();
        assert!((s.gain_v_per_rad - 1.0 / (1.0 - a.abs())).abs() < 1e-9);
        assert!((s.omega_at_peak_rad_s - core::f64::consts::PI / 0.025).abs() < 1e-3);
        let rms = (1.0 / 12.0 / (1.0 - a * a)).sqrt();
        assert!((s.rms_v - rms).abs() < 1e-12);
    }

    #[test]
    fn the_loop_is_time_invariant_after_the_first_sample() {
        let cfg = SmithConfig::paper_exact();
        let mut c = cfg;
        c.output_limit_v = 1e12;
        for name in ["sp-h", "sp-f", "sp-pid", "dsmc-is"] {
            let run = |onset| {
                let s = crate::linear::build_scheme(name, &c).unwrap();
                noise_response(s, c.ts_s, &cfg.model, onset, 400).unwrap()
            };
            let (a, b) = (run(1), run(NOISE_ONSET));
            let big = a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for (x, y) in a.iter().zip(&b) {
                assert!((x - y).abs() <= 1e-12 * big, "{name}: {x} vs {y}");
            }
            let s = crate::linear::build_scheme(name, &c).unwrap();
            assert!(noise_response(s, c.ts_s, &cfg.model, 0, 10).is_err());
        }
    }

    #[test]
    fn a_response_that_does_not_decay_is_refused() {
        let h = vec![1.0; 100];
        assert!(sensitivity_of(&h, 0.025, 1.0).is_err());
        assert!(sensitivity_of(&[0.0; 10], 0.025, 1.0).is_err());
    }
}
