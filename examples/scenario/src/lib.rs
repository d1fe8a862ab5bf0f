//! # sph-scenario
//!
//! The closed loop the firmware example runs, as `no_std` `f32` code shared
//! by the Cortex-M4F firmware (`examples/firmware`) and its host twin
//! (`examples/firmware-host`), so both execute the same instructions' worth
//! of IEEE-754 arithmetic on the same inputs and must print the same bits.
//!
//! - **Controller**: sph-core's SP-H (`SpH<f32, 4, ()>`, exact 53.9 ms model
//!   delay, paper tuning) followed by the friction compensator of eq. 38
//!   ([`sph_core::InBand::HoldLoadPulse`]) and ±8.7 V saturation, built from the
//!   coefficient record the host exported ([`build_controller`]). The run is made twice,
//!   through two entry points kept out of line so that their code, stack
//!   and instruction count can be measured on the target:
//!   [`controller_step`], the production path (sph-core's count-based
//!   input stage with its NaN/encoder-jump guard, then the control law),
//!   and [`control_law_step`], the control law alone on a sample the
//!   scenario forms itself (see [`Path`]).
//! - **Plant** ([`PlantSim`]): the 7.08 kg robot (robot + trailer) on a 15°
//!   climb, one motor, motor frame (docs/frames-and-units.md): the exact ZOH solution
//!   of `A/(s(s+B))` over the two sub-intervals of each sample that the true
//!   0.0539 s delay creates, sph-core's own [`sph_core::Interval`] coefficients,
//!   rounded to `f32`; slope load −1.31 V at the input; Coulomb friction
//!   0.2898 V and stiction 0.85 V acting on the net voltage with a stop at
//!   velocity reversal; a truncating 4-pulse-per-turn encoder.
//! - **Reference**: Section 7.1's trapezoid, 1 m at 100 mm/s and 200 mm/s²,
//!   then a 3 s hold, as motor angle `θ* = n·x/R` (n = 75, R = 38 mm).
//!
//! Both paths feed the controller from encoder counts (exact differences,
//! docs/model-inputs.md), never from absolute `f32` angles.
//!
//! Arithmetic used per sample: the controller and plant use only `f32`
//! `+ − ×` and comparisons; the reference is evaluated in `f64` (soft-float
//! on the MCU: correctly rounded, hence identical to the host).
#![no_std]
#![forbid(unsafe_code)]
#![deny(missing_docs)]

pub mod footprint;
pub mod four_motor;
pub mod pil;

use core::fmt::{self, Write};
use sph_core::{
    Actuation, Actuator, ActuatorInput, DelaySplit, Drive, Encoder, Interval, MotorPhysics, Real,
    Result, Sample, Scheme, SpH, Trapezoid,
};

/// Delay-line capacity of the controller, samples (`⌈0.0539/0.025⌉ = 3 ≤ 4`).
pub const DELAY_LINE: usize = 4;

/// The controller type the firmware runs: SP-H built from coefficients (no
/// design record).
pub type Controller = SpH<f32, DELAY_LINE, ()>;

/// Format version of the report lines (bump when the line layout changes).
pub const REPORT_VERSION: u32 = 1;

/// The physical scenario (Section 7 of the paper; docs/model-inputs.md).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScenarioConfig {
    /// Travel, m.
    pub distance_m: f64,
    /// Cruise speed, m/s.
    pub speed_m_s: f64,
    /// Acceleration, m/s².
    pub accel_m_s2: f64,
    /// Hold at the end, s.
    pub hold_s: f64,
    /// Robot + payload mass, kg.
    pub mass_kg: f64,
    /// Terrain slope, degrees (positive: climbing).
    pub slope_deg: f64,
    /// True plant delay, s.
    pub delay_s: f64,
    /// Coulomb friction as a voltage, V.
    pub coulomb_v: f64,
    /// Stiction break-away as a voltage, V.
    pub stiction_v: f64,
}

impl ScenarioConfig {
    /// The paper's experiment: 1 m, 100 mm/s, 200 mm/s², 3 s hold, 7.08 kg
    /// on 15°, L = 53.9 ms, V_f^K = 0.2898 V, V_f^S = 0.85 V.
    pub const fn paper() -> Self {
        ScenarioConfig {
            distance_m: 1.0,
            speed_m_s: 0.1,
            accel_m_s2: 0.2,
            hold_s: 3.0,
            mass_kg: 7.08,
            slope_deg: 15.0,
            delay_s: 0.0539,
            coulomb_v: 0.2898,
            stiction_v: 0.85,
        }
    }
}

// The controller's coefficient record (`CONTROLLER_SPH`, `CONTROLLER_DRIVE`,
// `CONTROLLER_DELAY_SAMPLES`, `CONTROLLER_TS_S`), exported on the host by
// `sph-sim export` (`src/controller_coeffs.rs`, or the file
// `SPH_CONTROLLER_COEFFS` names at build time; see build.rs).
include!(concat!(env!("OUT_DIR"), "/controller_coeffs.rs"));

/// Builds the firmware's controller from the exported record: SP-H
/// ([`CONTROLLER_SPH`]) and the drive ([`CONTROLLER_DRIVE`]: eq. 38 with
/// [`sph_core::InBand::HoldLoadPulse`], ±8.7 V for the paper's record). No `f64`, no
/// division, no libm: `scripts/firmware` checks the minimal image's symbols.
///
/// Out of line so a minimal firmware can measure the construction code.
#[inline(never)]
pub fn build_controller() -> Result<(Controller, Drive<f32>)> {
    // `controller_sph::<DELAY_LINE>` fails the build if the record needs a
    // longer line than DELAY_LINE (CONTROLLER_DELAY_SAMPLES).
    Ok((controller_sph::<DELAY_LINE>()?, controller_drive()?))
}

/// The in-band rule of the exported drive ([`CONTROLLER_DRIVE`]), by its
/// registry name (`"none"` without a compensator).
pub fn in_band_name() -> &'static str {
    match CONTROLLER_DRIVE.friction {
        Some(f) => f.in_band.as_str(),
        None => "none",
    }
}

/// One encoder pulse of the paper's encoder, rad at the motor (π/2).
pub const RAD_PER_COUNT: f32 = core::f32::consts::FRAC_PI_2;

/// One sample's inputs in encoder pulses, as firmware reads them.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct CountInput {
    /// Reference, whole pulses (`⌊θ*/pulse⌋`).
    pub reference_counts: i64,
    /// Reference, fraction of a pulse in `[0, 1)`.
    pub reference_frac: f32,
    /// Encoder reading, pulses.
    pub measured_counts: i64,
}

/// One controller sample, as production firmware calls it: sph-core's
/// count-based input stage ([`Scheme::step_counts`]: integer errors and
/// increments, NaN and encoder-jump guard, non-finite-state recovery), SP-H,
/// then the friction compensator and saturation.
///
/// This is the function whose size, stack and instruction count the
/// firmware budgets measure; it must stay a leaf without division or
/// library calls.
#[inline(never)]
pub fn controller_step(
    ctl: &mut Controller,
    drive: &mut Drive<f32>,
    input: &CountInput,
) -> Actuation<f32> {
    ctl.step_counts(
        input.reference_counts,
        input.reference_frac,
        input.measured_counts,
        RAD_PER_COUNT,
        drive,
    )
}

/// One sample of the control law alone ([`Scheme::step_sample`]: no input
/// stage), for comparison with [`controller_step`].
#[inline(never)]
pub fn control_law_step(
    ctl: &mut Controller,
    drive: &mut Drive<f32>,
    sample: &Sample<f32>,
) -> Actuation<f32> {
    ctl.step_sample(sample, &mut LawDrive(drive))
}

/// The drive under another type, so that [`control_law_step`] gets its own
/// instance of SP-H's step, as a firmware with only that entry point would
/// (with one shared instance the compiler keeps it out of line for both).
/// Same arithmetic: every call is forwarded.
struct LawDrive<'a>(&'a mut Drive<f32>);

impl Actuator<f32> for LawDrive<'_> {
    #[inline]
    fn actuate(&mut self, input: ActuatorInput<f32>) -> Actuation<f32> {
        self.0.actuate(input)
    }
    #[inline]
    fn reset(&mut self) {
        self.0.reset();
    }
}

/// Which entry point of sph-core a run drives.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Path {
    /// [`controller_step`]: the count-based input stage, then SP-H + eq. 38.
    Production,
    /// [`control_law_step`]: SP-H + eq. 38 on a sample the scenario forms
    /// from the counts itself (exact differences, in `f64`, rounded once).
    ControlLaw,
}

impl Path {
    /// Both, in report order.
    pub const ALL: [Path; 2] = [Path::Production, Path::ControlLaw];

    /// Report name (prefix of the summary lines).
    pub const fn name(self) -> &'static str {
        match self {
            Path::Production => "production",
            Path::ControlLaw => "control_law",
        }
    }

    /// Tag of the per-sample report lines.
    pub const fn tag(self) -> char {
        match self {
            Path::Production => 'p',
            Path::ControlLaw => 'l',
        }
    }
}

/// Per-interval ZOH coefficients in `f32`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Sub {
    phi12: f32,
    phi22: f32,
    g_th: f32,
    g_om: f32,
}

impl Sub {
    fn of(i: Interval) -> Self {
        Sub {
            phi12: i.phi12 as f32,
            phi22: i.phi22 as f32,
            g_th: i.gamma_theta as f32,
            g_om: i.gamma_omega as f32,
        }
    }
}

/// Input history length of the plant (whole delay + 2 ≤ this).
const HISTORY: usize = 8;

/// One motor of the robot in `f32`: exact ZOH over the delay's two
/// sub-intervals, slope load, Coulomb friction and stiction, encoder.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlantSim {
    early: Sub,
    late: Sub,
    whole: usize,
    /// Applied voltages, newest first (`hist[0] = u[k]`).
    hist: [f32; HISTORY],
    theta: f32,
    omega: f32,
    load_v: f32,
    coulomb_v: f32,
    stiction_v: f32,
    quarter_turns_per_rad: f32,
}

impl PlantSim {
    /// The motor of `cfg` at sample time `ts_s`, at rest at θ = 0.
    pub fn new(cfg: &ScenarioConfig, ts_s: f64) -> Result<Self> {
        let physics = MotorPhysics::paper();
        let plant = physics.plant(cfg.mass_kg, cfg.delay_s)?;
        let split = DelaySplit::new(plant.delay_s, ts_s)?;
        if split.whole + 2 > HISTORY {
            return Err(sph_core::Error::new(
                "delay_s",
                sph_core::Reason::ExceedsCapacity,
                cfg.delay_s,
            ));
        }
        // The plant is driven by u + d; a climb opposes: d = −V_d.
        let load = physics.slope_load_v(cfg.mass_kg, cfg.slope_deg.to_radians())?;
        Ok(PlantSim {
            early: Sub::of(Interval::new(plant.a, plant.b, split.frac * ts_s)),
            late: Sub::of(Interval::new(plant.a, plant.b, (1.0 - split.frac) * ts_s)),
            whole: split.whole,
            hist: [0.0; HISTORY],
            theta: 0.0,
            omega: 0.0,
            load_v: -load as f32,
            coulomb_v: cfg.coulomb_v as f32,
            stiction_v: cfg.stiction_v as f32,
            quarter_turns_per_rad: (1.0 / Encoder::paper().rad_per_count()) as f32,
        })
    }

    /// Input disturbance seen by the motor, V (negative when climbing).
    pub fn load_v(&self) -> f32 {
        self.load_v
    }

    /// Shaft angle, rad.
    pub fn theta_rad(&self) -> f32 {
        self.theta
    }

    /// Encoder reading: whole pulses, truncated toward −∞.
    pub fn counts(&self) -> i32 {
        floor_i32(self.theta * self.quarter_turns_per_rad)
    }

    /// Advances one sample with `applied_v` (V) applied from now on; the
    /// motor sees it after the delay.
    pub fn advance(&mut self, applied_v: f32) {
        self.hist.copy_within(0..HISTORY - 1, 1);
        self.hist[0] = applied_v;
        // [t_k, t_k + φTs): u[k − n − 1]; [t_k + φTs, t_{k+1}): u[k − n].
        let ub = self.hist[self.whole + 1];
        let ua = self.hist[self.whole];
        let (early, late) = (self.early, self.late);
        self.interval(&early, ub);
        self.interval(&late, ua);
    }

    /// Exact ZOH over one interval with friction on the net voltage.
    fn interval(&mut self, c: &Sub, u: f32) {
        let net = u + self.load_v;
        let w0 = self.omega;
        let v = if w0 == 0.0 {
            if net.abs_val() <= self.stiction_v {
                return; // stuck
            }
            net - self.coulomb_v * net.signum0()
        } else {
            net - self.coulomb_v * w0.signum0()
        };
        self.theta += c.phi12 * w0 + c.g_th * v;
        let w1 = c.phi22 * w0 + c.g_om * v;
        // Friction cannot reverse the motion: stop at the reversal.
        self.omega = if w0 * w1 < 0.0 { 0.0 } else { w1 };
    }
}

/// `⌊x⌋` as `i32` without libm (saturating for |x| ≥ 2³¹).
#[inline]
fn floor_i32(x: f32) -> i32 {
    let t = x as i32;
    if (t as f32) > x {
        t - 1
    } else {
        t
    }
}

/// 64-bit FNV-1a over the bytes of the outputs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Fnv64(u64);

impl Default for Fnv64 {
    fn default() -> Self {
        Self::new()
    }
}

impl Fnv64 {
    /// The FNV offset basis.
    pub const fn new() -> Self {
        Fnv64(0xcbf2_9ce4_8422_2325)
    }
    /// Mixes in four little-endian bytes.
    pub fn word(&mut self, w: u32) {
        for b in w.to_le_bytes() {
            self.0 ^= b as u64;
            self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    /// The digest so far.
    pub const fn value(&self) -> u64 {
        self.0
    }
}

/// What one sample produced.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepRecord {
    /// Sample index.
    pub k: u32,
    /// Encoder reading the controller saw, pulses.
    pub counts: i32,
    /// Linear command V_r of SP-H, V.
    pub command_v: f32,
    /// Voltage applied to the motor, V.
    pub applied_v: f32,
    /// Linear-equivalent voltage fed to the models, V.
    pub linear_v: f32,
    /// Output of H, V.
    pub h_v: f32,
    /// Disturbance estimate d̂, V.
    pub disturbance_estimate_v: f32,
}

impl StepRecord {
    /// The outputs mixed into the digest, as raw bits.
    pub fn words(&self) -> [u32; 6] {
        [
            self.counts as u32,
            self.command_v.to_bits(),
            self.applied_v.to_bits(),
            self.linear_v.to_bits(),
            self.h_v.to_bits(),
            self.disturbance_estimate_v.to_bits(),
        ]
    }

    /// One report line: `tag k counts` and the five `f32` outputs
    /// (command, applied, linear, H, d̂) as hex bits.
    pub fn write_line<W: Write>(&self, w: &mut W, tag: char) -> fmt::Result {
        let [_, e, a, l, h, d] = self.words();
        writeln!(
            w,
            "{tag} {} {} {:08x} {:08x} {:08x} {:08x} {:08x}",
            self.k, self.counts, e, a, l, h, d
        )
    }
}

/// Whole-run figures.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Summary {
    /// The entry point driven.
    pub path: Path,
    /// Samples run.
    pub steps: u32,
    /// Samples sph-core's input stage refused (production path).
    pub faults: u32,
    /// FNV-1a 64 of every [`StepRecord::words`], in order.
    pub digest: u64,
    /// `θ* − θ_enc` at the last sample, encoder pulses.
    pub final_error_pulses: f64,
    /// The same as travel, mm.
    pub final_error_mm: f64,
    /// RMS of the travel error over the run, mm.
    pub rmse_mm: f64,
    /// Largest |travel error|, mm.
    pub max_abs_error_mm: f64,
    /// Last disturbance estimate d̂, V.
    pub final_disturbance_estimate_v: f32,
    /// True slope load at the input, V.
    pub load_v: f32,
}

impl Summary {
    /// The summary lines both sides print and compare.
    pub fn write<W: Write>(&self, w: &mut W) -> fmt::Result {
        let p = self.path.name();
        writeln!(w, "{p} steps: {}", self.steps)?;
        writeln!(w, "{p} faults: {}", self.faults)?;
        writeln!(w, "{p} digest: {:016x}", self.digest)?;
        writeln!(w, "{p} final_error_pulses: {}", self.final_error_pulses)?;
        writeln!(w, "{p} final_error_mm: {:.4}", self.final_error_mm)?;
        writeln!(w, "{p} rmse_mm: {:.4}", self.rmse_mm)?;
        writeln!(w, "{p} max_abs_error_mm: {:.4}", self.max_abs_error_mm)?;
        writeln!(
            w,
            "{p} final_disturbance_estimate_v: {:.6} (bits {:08x}; true load {:.6})",
            self.final_disturbance_estimate_v,
            self.final_disturbance_estimate_v.to_bits(),
            self.load_v
        )
    }
}

/// The closed loop, one sample per [`Scenario::next_step`].
#[derive(Debug, Clone, Copy)]
pub struct Scenario {
    path: Path,
    ctl: Controller,
    drive: Drive<f32>,
    plant: PlantSim,
    trajectory: Trapezoid,
    ts_s: f64,
    rad_per_m: f64,
    mm_per_rad: f64,
    rad_per_count: f64,
    steps: u32,
    k: u32,
    prev_reference_rad: f64,
    prev_counts: i32,
    /// Samples since the count last changed (what the input stage counts).
    samples_without_edge: u16,
    digest: Fnv64,
    sum_sq_mm: f64,
    max_abs_mm: f64,
    last_error_rad: f64,
    last_d_hat: f32,
}

impl Scenario {
    /// The paper's experiment with the firmware's controller, through `path`.
    pub fn paper(path: Path) -> Result<Self> {
        Self::new(&ScenarioConfig::paper(), path)
    }

    /// The experiment `cfg` with the firmware's controller, through `path`.
    pub fn new(cfg: &ScenarioConfig, path: Path) -> Result<Self> {
        let (ctl, drive) = build_controller()?;
        let ts_s = CONTROLLER_TS_S;
        let physics = MotorPhysics::paper();
        let trajectory = Trapezoid::new(cfg.distance_m, cfg.speed_m_s, cfg.accel_m_s2, cfg.hold_s)?;
        let m_per_rad = physics.travel_m_per_rad();
        // Samples 0..=round(T/Ts): the last one is the end of the hold.
        let steps = (trajectory.total_s() / ts_s + 0.5) as u32 + 1;
        Ok(Scenario {
            path,
            ctl,
            drive,
            plant: PlantSim::new(cfg, ts_s)?,
            trajectory,
            ts_s,
            rad_per_m: 1.0 / m_per_rad,
            mm_per_rad: 1000.0 * m_per_rad,
            rad_per_count: Encoder::paper().rad_per_count(),
            steps,
            k: 0,
            prev_reference_rad: 0.0,
            prev_counts: 0,
            samples_without_edge: 0,
            digest: Fnv64::new(),
            sum_sq_mm: 0.0,
            max_abs_mm: 0.0,
            last_error_rad: 0.0,
            last_d_hat: 0.0,
        })
    }

    /// Total samples of the run.
    pub fn steps(&self) -> u32 {
        self.steps
    }

    /// The controller (for its size and signals).
    pub fn controller(&self) -> &Controller {
        &self.ctl
    }

    /// The plant.
    pub fn plant(&self) -> &PlantSim {
        &self.plant
    }

    /// Runs one sample: read the encoder, step the controller, advance the
    /// plant. `None` once the run is over.
    pub fn next_step(&mut self) -> Option<StepRecord> {
        if self.k >= self.steps {
            return None;
        }
        let k = self.k;
        let reference_rad = self.rad_per_m * self.trajectory.position(k as f64 * self.ts_s);
        let counts = self.plant.counts();
        let measured_rad = counts as f64 * self.rad_per_count;
        let error_rad = reference_rad - measured_rad;
        let reference_pulses = reference_rad / self.rad_per_count;
        let whole = libm::floor(reference_pulses);
        let input = CountInput {
            reference_counts: whole as i64,
            reference_frac: (reference_pulses - whole) as f32,
            measured_counts: counts as i64,
        };
        let act = match self.path {
            Path::Production => controller_step(&mut self.ctl, &mut self.drive, &input),
            Path::ControlLaw => {
                self.samples_without_edge = if counts == self.prev_counts && k > 0 {
                    self.samples_without_edge.saturating_add(1)
                } else {
                    0
                };
                let sample = Sample {
                    reference_rad: reference_rad as f32,
                    measured_rad: measured_rad as f32,
                    error_rad: error_rad as f32,
                    reference_increment_rad: (reference_rad - self.prev_reference_rad) as f32,
                    measured_increment_rad: (counts.wrapping_sub(self.prev_counts) as f64
                        * self.rad_per_count) as f32,
                    samples_without_edge: self.samples_without_edge,
                };
                self.prev_reference_rad = reference_rad;
                self.prev_counts = counts;
                control_law_step(&mut self.ctl, &mut self.drive, &sample)
            }
        };
        self.plant.advance(act.applied_v);
        let sig = self.ctl.signals();
        let rec = StepRecord {
            k,
            counts,
            command_v: sig.command_v,
            applied_v: act.applied_v,
            linear_v: act.linear_v,
            h_v: sig.h_v,
            disturbance_estimate_v: sig.disturbance_estimate_v,
        };
        for w in rec.words() {
            self.digest.word(w);
        }
        let e_mm = error_rad * self.mm_per_rad;
        self.sum_sq_mm += e_mm * e_mm;
        let abs_mm = if e_mm < 0.0 { -e_mm } else { e_mm };
        if abs_mm > self.max_abs_mm {
            self.max_abs_mm = abs_mm;
        }
        self.last_error_rad = error_rad;
        self.last_d_hat = sig.disturbance_estimate_v;
        self.k += 1;
        Some(rec)
    }

    /// Figures of the run so far.
    pub fn summary(&self) -> Summary {
        let n = self.k.max(1) as f64;
        Summary {
            path: self.path,
            steps: self.k,
            faults: self.ctl.fault_status().count,
            digest: self.digest.value(),
            final_error_pulses: self.last_error_rad / self.rad_per_count,
            final_error_mm: self.last_error_rad * self.mm_per_rad,
            rmse_mm: libm::sqrt(self.sum_sq_mm / n),
            max_abs_error_mm: self.max_abs_mm,
            final_disturbance_estimate_v: self.last_d_hat,
            load_v: self.plant.load_v,
        }
    }
}

/// Runs the whole scenario through both [`Path`]s, writing the report both
/// sides compare: a header, then per path one line per sample (if
/// `per_step`) and the [`Summary`].
pub fn run<W: Write>(w: &mut W, per_step: bool) -> core::result::Result<[Summary; 2], RunError> {
    let mut out = [None, None];
    for (i, path) in Path::ALL.into_iter().enumerate() {
        let mut sc = Scenario::paper(path).map_err(RunError::Config)?;
        if i == 0 {
            writeln!(
                w,
                "sph-scenario v{REPORT_VERSION}: SP-H<f32,{DELAY_LINE}> + eq.38, 1 m trapezoid, 7.08 kg, 15 deg, load {:.6} V",
                sc.plant().load_v()
            )
            .map_err(|_| RunError::Write)?;
            writeln!(w, "in_band: {}", in_band_name()).map_err(|_| RunError::Write)?;
        }
        while let Some(rec) = sc.next_step() {
            if per_step {
                rec.write_line(w, path.tag()).map_err(|_| RunError::Write)?;
            }
        }
        if !sc.controller().is_finite() {
            return Err(RunError::NotFinite);
        }
        let s = sc.summary();
        s.write(w).map_err(|_| RunError::Write)?;
        out[i] = Some(s);
    }
    match out {
        [Some(a), Some(b)] => Ok([a, b]),
        _ => Err(RunError::Write),
    }
}

/// Why [`run`] failed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RunError {
    /// A parameter was refused.
    Config(sph_core::Error),
    /// The writer failed.
    Write,
    /// The controller's state went non-finite.
    NotFinite,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floor_matches_definition() {
        for &(x, f) in &[
            (0.0f32, 0),
            (0.5, 0),
            (-0.5, -1),
            (-1.0, -1),
            (3.999, 3),
            (-3.001, -4),
        ] {
            assert_eq!(floor_i32(x), f, "{x}");
        }
    }

    #[test]
    fn stiction_acts_on_the_net_voltage() {
        // Flat ground: 0.5 V stays below the 0.85 V break-away, 2 V moves.
        let flat = ScenarioConfig {
            slope_deg: 0.0,
            ..ScenarioConfig::paper()
        };
        let mut p = PlantSim::new(&flat, 0.025).unwrap();
        for _ in 0..20 {
            p.advance(0.5);
        }
        assert_eq!(p.theta_rad(), 0.0);
        for _ in 0..20 {
            p.advance(2.0);
        }
        assert!(p.theta_rad() > 0.0 && p.counts() > 0);
        // On the 15° climb the 1.31 V load alone exceeds the break-away:
        // unpowered, the robot rolls back.
        let mut p = PlantSim::new(&ScenarioConfig::paper(), 0.025).unwrap();
        assert!(p.load_v() < -0.85);
        for _ in 0..10 {
            p.advance(0.0);
        }
        assert!(p.theta_rad() < 0.0 && p.counts() < 0);
    }

    #[test]
    fn run_finishes_inside_the_band() {
        struct Sink;
        impl Write for Sink {
            fn write_str(&mut self, _: &str) -> fmt::Result {
                Ok(())
            }
        }
        for s in run(&mut Sink, true).unwrap() {
            assert_eq!(s.steps, 541);
            assert_eq!(s.faults, 0);
            // ±2 pulses band of eq. 38.
            assert!(s.final_error_pulses.abs() <= 2.0, "{s:?}");
        }
    }
}
