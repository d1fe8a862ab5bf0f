//! The nominal linear comparison of the paper's Section 6 (Fig. 5 and 6):
//! every scheme of sph-core on the linear plant of eq. 13, integrated
//! **exactly** in continuous time.
//!
//! - Plant `θ(s) = A/(s(s+B))·e^(−Ls)·(u + d)` (motor-shaft rad, V); the
//!   disturbance enters with the control and goes through the same delay
//!   (eq. 15/20).
//! - The controller runs at `Ts`: it reads `θ(k·Ts)` and its voltage is held
//!   (ZOH) and reaches the plant `L` later, so the plant input switches
//!   mid-sample at `j·Ts + L`. Between switching instants the input is
//!   `u0 + ρ·t` (a held voltage plus a step or ramp disturbance) and the
//!   state is advanced with the closed forms below — no numerical ODE
//!   solver:
//!
//! ```text
//! ω(τ) = e^(−Bτ)·ω0 + A·u0·e1(τ) + A·ρ·e2(τ)
//! θ(τ) = θ0 + e1(τ)·ω0 + A·u0·e2(τ) + A·ρ·e3(τ)
//! e_k(τ) = τ^k·g_k(Bτ),  g_k(x) = Σ_j (−x)^j/(j+k)!
//! ```
//! - Test inputs: `r = π` rad from t = 0; `d = 2 V` from t = 2 s (Fig. 5) or
//!   `d = (t − 2 s)·1 V/s` (Fig. 6). No saturation (the paper's Section 6
//!   neglects the nonlinearities).
//!
//! Metrics (after the disturbance, on a 1-ms grid of the exact solution):
//! the error `e = r − θ` at the end of the run (`sse_rad`), its peak
//! magnitude, the IAE (trapezoidal), and the settling time: how long after
//! the disturbance `|e|` stays within one count of the plant's encoder
//! (π/2 rad at the motor for the paper's 4 counts per turn;
//! [`settling_band_rad`]) for good (`None` if it is not within it at the
//! end, or if the plant has no encoder).
//!
//! | file | idea |
//! |---|---|
//! | `plant` | the plant's closed forms |
//! | `disturbance` | the input disturbances |
//! | `closed_loop` | one experiment and its metrics |
//! | `tables` | the Fig. 5/6 tables of all six schemes |
//!
//! sph-sim writes the curves as MCAP (`sph_sim::log::write_linear_log`).

mod closed_loop;
mod disturbance;
mod plant;
mod tables;

pub use closed_loop::{
    build_scheme, settling_band_rad, simulate_linear, simulate_scheme, simulate_scheme_noisy,
    LinearConfig, LinearMetrics, LinearRun, DELAY_CAPACITY,
};
pub use disturbance::Disturbance;
pub use plant::{ExactPlant, PULSE_RAD};
/// Result alias (errors are sph-core's: the parameter at fault and why).
pub use sph_core::Result;
pub use tables::{fig5, fig5_runs, fig6, fig6_runs, runs, table, LinearTable, PAPER_SCHEMES};
