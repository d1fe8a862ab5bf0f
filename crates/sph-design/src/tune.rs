//! From identified motors to a tuned SP-H: identify every motor of a
//! record ([`identify_motors`], one thread per motor), take their mean
//! ([`Identified::new`]), then write a controller configuration
//! ([`Identified::config_toml`]) that scenario files accept. sph-sim reads
//! the records from its MCAP logs (`sph_sim::design::identify_log`).
//!
//! The configuration is a partial scenario (TOML): a `[model]` section with
//! `source = "identified"` and the identified A0, B0, L0 (the mean of the
//! motors), and the friction compensator's `coulomb_v` and `min_v` from the
//! identified friction voltages. The gains are not stored: sph derives them
//! from the model by the paper's rules (P controller with a double pole at
//! `−B0/2`: `Kp = B0²/(4·A0)`; H of eq. 36, `k = Kp·L0 + B0/A0`,
//! λ = `model.lambda_s`); the file lists them as comments. Run it with
//! `sph-sim run ctl.toml` (over the `paper` scenario) or apply it to any
//! scenario with `sph-sim run SCENARIO --config ctl.toml`.

use std::fmt::Write as _;

use serde::Serialize;
use sph_core::{Plant, SmithConfig};

use crate::identify::{identify, MotorIdentification};

/// What went wrong in identifying a set of motors or tuning for a model.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum TuneError {
    /// A motor's record could not be identified.
    #[error("identify {motor}: {reason}")]
    Identify {
        /// The motor's name.
        motor: String,
        /// Why.
        reason: String,
    },
    /// sph-core refused the model or the controller built on it.
    #[error("{context}: {source}")]
    Core {
        /// What was being built: `model` or `controller`.
        context: &'static str,
        /// The refusal, naming sph-core's parameter.
        source: sph_core::Error,
    },
}

/// Result alias of the tuning functions.
pub type Result<T> = core::result::Result<T, TuneError>;

fn core_err(context: &'static str) -> impl Fn(sph_core::Error) -> TuneError {
    move |source| TuneError::Core { context, source }
}

/// Margin of the friction compensator's minimum kick `V_f^min` above the
/// identified stiction voltage, V (the paper: 0.85 V → 0.9 V).
pub const MIN_KICK_MARGIN_V: f64 = 0.05;

/// One motor's identification, with its name.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NamedIdentification {
    /// Motor name (`fl`, `fr`, `bl`, `br`).
    pub motor: String,
    /// What was identified (A rad/(V·s²), B 1/s, delay s, voltages V).
    #[serde(flatten)]
    pub id: MotorIdentification,
}

/// Every motor of a logged run, identified.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Identified {
    /// The run's scheme name (`open-loop` for the `identify` scenario).
    pub run: String,
    /// Encoder pulse, rad (motor shaft).
    pub pulse_rad: f64,
    /// Per motor, FL, FR, BL, BR.
    pub motors: Vec<NamedIdentification>,
    /// The mean over the motors (stiction over the motors that bracket it).
    pub mean: MeanIdentification,
}

/// The mean of the motors' least-squares estimates.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MeanIdentification {
    /// A, rad/(V·s²).
    pub a: f64,
    /// B, 1/s.
    pub b: f64,
    /// Delay L, s.
    pub delay_s: f64,
    /// Stiction break-away voltage, V (NaN if no motor bracketed it).
    pub stiction_v: f64,
    /// Coulomb voltage, V.
    pub coulomb_v: f64,
}

/// One motor's record: the applied voltage and the measured angle at the
/// record's sample times.
#[derive(Debug, Clone, Copy)]
pub struct MotorRecord<'a> {
    /// Motor name (`fl`, `fr`, `bl`, `br` for the robot).
    pub motor: &'a str,
    /// Applied voltage, V (held constant between samples).
    pub voltage_v: &'a [f64],
    /// Encoder angle, rad (motor shaft, quantised to the pulse).
    pub angle_rad: &'a [f64],
}

/// Identifies every motor of `motors` over the common sample times
/// `time_s` (s, increasing), encoder pulse `pulse_rad` (rad), one thread
/// per motor, in order. An error names the first failing motor.
pub fn identify_motors(
    time_s: &[f64],
    motors: &[MotorRecord<'_>],
    pulse_rad: f64,
) -> Result<Vec<NamedIdentification>> {
    let results: Vec<_> = std::thread::scope(|scope| {
        let handles: Vec<_> = motors
            .iter()
            .map(|m| scope.spawn(move || identify(time_s, m.voltage_v, m.angle_rad, pulse_rad)))
            .collect();
        handles.into_iter().map(|h| h.join()).collect()
    });
    let mut out = Vec::with_capacity(motors.len());
    for (m, r) in motors.iter().zip(results) {
        let fail = |reason: String| TuneError::Identify {
            motor: m.motor.to_string(),
            reason,
        };
        let id = r
            .map_err(|_| fail("the identification thread failed".to_string()))?
            .map_err(|e| fail(e.to_string()))?;
        out.push(NamedIdentification {
            motor: m.motor.to_string(),
            id,
        });
    }
    Ok(out)
}

impl Identified {
    /// The identification of run `run` (encoder pulse `pulse_rad`, rad)
    /// from its motors, with their mean.
    pub fn new(run: impl Into<String>, pulse_rad: f64, motors: Vec<NamedIdentification>) -> Self {
        Identified {
            run: run.into(),
            pulse_rad,
            mean: mean(&motors),
            motors,
        }
    }
}

fn mean(motors: &[NamedIdentification]) -> MeanIdentification {
    let n = motors.len().max(1) as f64;
    let avg =
        |f: &dyn Fn(&MotorIdentification) -> f64| motors.iter().map(|m| f(&m.id)).sum::<f64>() / n;
    let st: Vec<f64> = motors
        .iter()
        .map(|m| m.id.stiction_v)
        .filter(|x| x.is_finite())
        .collect();
    MeanIdentification {
        a: avg(&|m| m.a),
        b: avg(&|m| m.b),
        delay_s: avg(&|m| m.delay_s),
        stiction_v: if st.is_empty() {
            f64::NAN
        } else {
            st.iter().sum::<f64>() / st.len() as f64
        },
        coulomb_v: avg(&|m| m.coulomb_v),
    }
}

/// The SP-H tuning the paper's rules give for a model.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Tuning {
    /// Sample time, s.
    pub ts_s: f64,
    /// `Kp = B0²/(4·A0)`, V/rad (double pole at `−B0/2`).
    pub kp: f64,
    /// H(s) gain `k = Kp·L0 + B0/A0` (eq. 36), V·s/rad ÷ (V/rad) = s.
    pub k: f64,
    /// H(s) time constant λ, s.
    pub lambda_s: f64,
}

/// The paper's SP-H tuning for `A0 = a` rad/(V·s²), `B0 = b` 1/s, model
/// delay `delay_s` s, sample time `ts_s` s, H time constant `lambda_s` s.
pub fn tuning(a: f64, b: f64, delay_s: f64, ts_s: f64, lambda_s: f64) -> Result<Tuning> {
    let plant = Plant::new(a, b, delay_s).map_err(core_err("model"))?;
    let mut cfg = SmithConfig::exact(plant, ts_s).map_err(core_err("controller"))?;
    cfg.lambda_s = lambda_s;
    let h = cfg.h_design().map_err(core_err("controller"))?;
    Ok(Tuning {
        ts_s,
        kp: cfg.gains.kp,
        k: h.k,
        lambda_s,
    })
}

impl Identified {
    /// The controller configuration (a partial scenario, TOML) built on the
    /// mean identified model, with the gains for sample time `ts_s` s
    /// listed as comments (sph recomputes them from the model).
    pub fn config_toml(&self, ts_s: f64) -> Result<String> {
        let m = &self.mean;
        let lambda_s = sph_core::PAPER_LAMBDA_S;
        let t = tuning(m.a, m.b, m.delay_s, ts_s, lambda_s)?;
        let mut o = String::new();
        let _ = writeln!(
            o,
            "# sph controller configuration, identified from run `{}` ({} motors, pulse {:.6} rad).",
            self.run,
            self.motors.len(),
            self.pulse_rad
        );
        let _ = writeln!(
            o,
            "# A partial scenario: `sph-sim run ctl.toml` (over `paper`), or\n\
             # `sph-sim run SCENARIO --config ctl.toml`."
        );
        let _ = writeln!(o, "#\n# Per motor (least squares | eq. 10):");
        for n in &self.motors {
            let i = &n.id;
            let _ = writeln!(
                o,
                "#   {:2}: A {:.2} B {:.3} L {:.4} s Vs {:.3} V Vk {:.4} V | A {:.1} B {:.2} L {:.4} s",
                n.motor, i.a, i.b, i.delay_s, i.stiction_v, i.coulomb_v, i.eq10.a, i.eq10.b, i.eq10.delay_s
            );
        }
        let _ = writeln!(
            o,
            "#\n# SP-H gains by the paper's rules at Ts = {ts_s} s (derived by sph from [model]):\n\
             #   double pole at -B0/2: Kp = B0^2/(4 A0) = {:.6} V/rad\n\
             #   H(s) = k s/(lambda s + 1), k = Kp L0 + B0/A0 = {:.6} s (eq. 36), lambda = {} s",
            t.kp, t.k, t.lambda_s
        );
        let _ = writeln!(o, "\n[model]\nsource = \"identified\"");
        let _ = writeln!(o, "a = {}\nb = {}\ndelay_s = {}", m.a, m.b, m.delay_s);
        let _ = writeln!(o, "lambda_s = {lambda_s}");
        let _ = writeln!(o, "\n[controller]\nts_s = {ts_s}\nmodel = \"exact\"");
        let _ = writeln!(o, "\n[friction]\ncoulomb_v = {}", m.coulomb_v);
        if m.stiction_v.is_finite() {
            let _ = writeln!(
                o,
                "# V_f^min: identified stiction {:.4} V + {MIN_KICK_MARGIN_V} V",
                m.stiction_v
            );
            let _ = writeln!(o, "min_v = {}", m.stiction_v + MIN_KICK_MARGIN_V);
        } else {
            let _ = writeln!(
                o,
                "# min_v: stiction not bracketed by the log; default kept"
            );
        }
        Ok(o)
    }
}
