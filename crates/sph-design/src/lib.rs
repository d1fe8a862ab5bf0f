//! # sph-design
//!
//! The host side of designing SP-H (Mehallel et al., *Actuators* 2024, 13,
//! 46): the paper's Section 6 on the linear plant, motor identification
//! (Section 4.2), tuning, and the coefficient records the target builds
//! its controller from. It depends on sph-core (the controllers, run as
//! firmware runs them) and sph-capi (the C layout of the exported records)
//! only; the simulator, sph-sim, builds on it and feeds it from its
//! scenarios and logs (`sph_sim::design`).
//!
//! | module | idea |
//! |---|---|
//! | [`linear`] | the nominal linear loop of Fig. 5/6: every scheme on the exact delayed plant, metrics and curves |
//! | [`robustness`] | robust stability (Section 5.3, Fig. 7): Φ(ω), Δ(jω), margins, the sampled loop's poles, matched tuning of the comparison schemes, the README's comparison summary |
//! | [`realise`] | state-space realisations for other control libraries: the exact sampled plant with its delay states, the Padé plant, every scheme's linear part |
//! | [`identify`] | A, B, L and the friction voltages of one motor from a voltage/encoder record |
//! | [`tune`] | every motor of a record identified, their mean, and the tuned SP-H configuration (TOML) |
//! | [`export`] | SP-H and its drive as `f32` coefficient records: Rust `const`s or a C `sph_sph_coeffs_t` initialiser |
//!
//! **Units.** Motor-shaft radians (rad, rad/s), volts at the
//! servo-amplifier input (V), seconds (s); the plant is
//! `θ(s) = A/(s(s+B))·e^(−Ls)` with A in rad/(V·s²), B in 1/s, L in s.
//! Names carry their unit (`delay_s`, `sse_rad`, `amplitude_v`).
//!
//! ```
//! use sph_design::linear::{simulate_linear, LinearConfig};
//! // Fig. 5: a 2 V input step at t = 2 s. SP-H removes its offset; the
//! // plain Smith predictor with a P controller keeps
//! // e = −d·(1/Kp + A0·L0/B0) (its model's undelayed and delayed outputs
//! // differ by the ramp the held −d drives it along).
//! let cfg = LinearConfig::fig5();
//! let sph = simulate_linear("sp-h", &cfg).unwrap();
//! let sp = simulate_linear("sp", &cfg).unwrap();
//! let (m, kp, d) = (cfg.controller.model, cfg.controller.gains.kp, 2.0);
//! let offset = -d * (1.0 / kp + m.a * m.delay_s / m.b);
//! assert!(sph.metrics.sse_rad.abs() < 1e-6);
//! assert!((sp.metrics.sse_rad - offset).abs() < 1e-3 * offset.abs());
//! ```
#![forbid(unsafe_code)]
#![deny(missing_docs)]

pub mod export;
pub mod identify;
pub mod linear;
pub mod realise;
pub mod robustness;
pub mod tune;
