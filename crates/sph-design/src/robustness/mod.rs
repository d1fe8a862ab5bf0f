//! Robust stability (the paper's Section 5.3 and Fig. 7), and what it means
//! for the sampled loop.
//!
//! **Continuous test.** With the true plant `Ĝ(s)e^(−Ls)` and the model
//! `Ĝ0(s)e^(−L0 s)`, the relative mismatch is (eq. 24)
//! `Δ(jω) = [Ĝ(jω)e^(−jωL) − Ĝ0(jω)e^(−jωL0)] / [Ĝ0(jω)e^(−jωL0)]`, and the
//! loop stays stable if `Φ(ω) > |Δ(jω)|` at every ω (eq. 23), where for the
//! SP-H structure (eq. 25) `Φ = |1 + C·Ĝ0| / |(C + H)·Ĝ0|`. Each scheme's
//! Φ is `1/|T_Δ|`, `T_Δ` the transfer function the mismatch sees (the same
//! small-gain argument as eq. 23):
//!
//! | scheme | Φ(ω) |
//! |---|---|
//! | `sp` (SP + P) | `|1 + C Ĝ0| / |C Ĝ0|` |
//! | `sp-pid` (SP + the PID of ref. \[12\]) | same, C the PID |
//! | `sp-h` (SP-H + P) | `|1 + C Ĝ0| / |(C + H) Ĝ0|` |
//! | `sp-f` | `|1 + C Ĝ0| / |C·Fr·Ĝ0|` (`H = C·(Fr − 1)`) |
//! | `sp-impact` | `1/|W|` (the set-point loop is closed on the model only) |
//! | `dsmc-is` | `|1 + C_x Ĝ0| / |(C_x + H_PD) Ĝ0|`, C_x the SMC's linear-regime PID on x |
//!
//! The default mismatch is the paper's: `J = 4·J0`, which divides both A and
//! B by 4 (`A = K_m/J`, `B = ν/J`; the velocity gain A/B is unchanged, so `Δ → 0` as
//! `ω → 0`).
//!
//! **Sampled reality.** The continuous condition ignores the sampling. At
//! `Ts = 25 ms` [`discrete_stability`] simulates the real sampled loop (the
//! scheme as implemented, the mismatched plant integrated exactly with its
//! continuous delay) and extracts the closed-loop poles from its impulse
//! response by the eigensystem realisation algorithm (Ho–Kalman: SVD of the
//! Hankel matrix of the response, nalgebra eigenvalues of the realised state
//! matrix). It sees every mode the plant can excite; modes internal to the
//! controller that no plant signal reaches (they do not depend on the
//! mismatch) are not in it.
//!
//! **λ for robustness.** [`smallest_lambda`] finds the smallest SP-H filter
//! time constant λ meeting a required margin `min Φ/|Δ|`, and runs Fig. 5
//! with it to show the price in disturbance rejection.

//!
//! | file | idea |
//! |---|---|
//! | `phi` | Φ(ω), Δ(jω), the frequency grid, the inertia mismatch |
//! | `margins` | `min Φ/|Δ|` per scheme; the Fig. 7 table |
//! | `discrete` | the sampled loop's poles (Ho–Kalman) |
//! | `lambda` | the smallest λ meeting a margin |
//! | `design` | the Smith configuration that rebuilds a built scheme's design |
//! | `matched` | the matched-robustness comparison (`--tuning matched|lambda`), every root |
//! | `summary` | the README's comparison tables and ranking sentences, from the numbers |
//! | `noise` | the measurement-noise-to-command gain and the quantisation RMS |
//! | `against` | one built design against a true plant: margin and spectral radius |

mod against;
mod design;
mod discrete;
mod lambda;
mod margins;
mod matched;
mod noise;
mod phi;
mod summary;

pub use against::{margin_against, MarginAgainst};
pub use design::design_of;
pub use discrete::{discrete_stability, discrete_stability_of, era_poles, DiscreteStability};
pub use lambda::{smallest_lambda, LambdaChoice};
pub use margins::{
    fig7, fig7_curves, margin_curve, MarginCurve, MarginSummary, RobustnessTable, FIG7_SCHEMES,
    ROBUST_SCHEMES,
};
pub use matched::{
    chosen_root, free_parameter, free_range, margin_with, match_margin, match_roots, scheme_with,
    tuned_designs, tuned_fig7, tuned_runs, Branch, MatchRoot, MatchedRoot, TunedDesign,
    TunedMargins, TunedRun, TunedTable, Tuning, DEFAULT_INERTIA_FACTOR, MATCH_TOLERANCE,
};
pub use noise::{
    noise_response, noise_sensitivity_of, sensitivity_of, NoiseSensitivity, NOISE_ONSET,
    NOISE_SAMPLES,
};
pub use phi::{delta, inertia_mismatch, phi, phi_dsmc_is, FrequencyGrid};
pub use summary::{comparison_summary, embedded_summary, SUMMARY_BEGIN, SUMMARY_END};
