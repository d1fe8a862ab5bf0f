//! Time series of a run: one `Vec<f64>` per signal, one value per
//! controller sample (`t_k = k·Ts`, `k = 0..=n`).
//!
//! [`Series::columns`] names them flatly (`time_s`, `motor.fl.applied_v`,
//! `chassis.x_m`, ...): the same names the log reader returns, and what
//! language bindings expose.

use serde::{Deserialize, Serialize};

use crate::names::WHEEL_NAMES;

/// One motor's signals. Angles are motor-shaft rad.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct MotorSeries {
    /// Reference θ*, rad.
    pub reference_rad: Vec<f64>,
    /// Encoder counts (integers, truncating decoder).
    pub counts: Vec<f64>,
    /// Measured angle, counts × rad per count, rad.
    pub measured_rad: Vec<f64>,
    /// Predicted delay-free output `θ + (ŷ − ŷ_L)`, rad.
    pub prediction_rad: Vec<f64>,
    /// Model error `m = θ − ŷ_L`, rad.
    pub model_error_rad: Vec<f64>,
    /// Output of H (SP-H) or the scheme's disturbance path, V.
    pub h_v: Vec<f64>,
    /// Controller voltage `V_r`, V.
    pub command_v: Vec<f64>,
    /// Friction-compensated voltage `V_c` (before saturation), V.
    pub compensated_v: Vec<f64>,
    /// Applied (saturated) voltage sent to the amplifier, V.
    pub applied_v: Vec<f64>,
    /// Linear-equivalent voltage that drove the predictor, V.
    pub linear_v: Vec<f64>,
    /// Disturbance estimate `d̂`, V (a climb gives `d̂ < 0`).
    pub disturbance_estimate_v: Vec<f64>,
    /// True motor-shaft angle, rad.
    pub angle_rad: Vec<f64>,
    /// True motor-shaft speed, rad/s.
    pub speed_rad_s: Vec<f64>,
    /// Voltage at the motor terminals at `t_k` (the delayed command), V.
    pub terminal_v: Vec<f64>,
    /// 1 while the wheel is held by stiction, else 0.
    pub stuck: Vec<f64>,
    /// The controller's active fault: 0 none, else the C API's
    /// `SPH_FAULT_*` code (1 + the index in `sph_core::FaultKind::ALL`;
    /// 5: stall).
    pub fault: Vec<f64>,
}

/// One motor at one sample: one value of each [`MotorSeries`] signal.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct MotorSample {
    /// Reference θ*, rad.
    pub reference_rad: f64,
    /// Encoder counts.
    pub counts: i64,
    /// Measured angle, rad.
    pub measured_rad: f64,
    /// Predicted delay-free output, rad.
    pub prediction_rad: f64,
    /// Model error, rad.
    pub model_error_rad: f64,
    /// H output, V.
    pub h_v: f64,
    /// Controller voltage `V_r`, V.
    pub command_v: f64,
    /// Friction-compensated voltage `V_c`, V.
    pub compensated_v: f64,
    /// Applied voltage, V.
    pub applied_v: f64,
    /// Linear-equivalent voltage, V.
    pub linear_v: f64,
    /// Disturbance estimate `d̂`, V.
    pub disturbance_estimate_v: f64,
    /// True angle, rad.
    pub angle_rad: f64,
    /// True speed, rad/s.
    pub speed_rad_s: f64,
    /// Terminal voltage, V.
    pub terminal_v: f64,
    /// Held by stiction.
    pub stuck: bool,
    /// The controller's active fault (see [`MotorSeries::fault`]).
    pub fault: u8,
}

/// The chassis' signals, world (plane) frame unless noted.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct ChassisSeries {
    /// Position x, m.
    pub x_m: Vec<f64>,
    /// Position y, m.
    pub y_m: Vec<f64>,
    /// Yaw, rad.
    pub yaw_rad: Vec<f64>,
    /// Body-frame forward speed, m/s.
    pub vx_m_s: Vec<f64>,
    /// Body-frame leftward speed, m/s.
    pub vy_m_s: Vec<f64>,
    /// Yaw rate, rad/s.
    pub yaw_rate_rad_s: Vec<f64>,
    /// Reference position x, m.
    pub ref_x_m: Vec<f64>,
    /// Reference position y, m.
    pub ref_y_m: Vec<f64>,
    /// Reference yaw, rad.
    pub ref_yaw_rad: Vec<f64>,
}

/// All signals of a run.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Series {
    /// Sample times, s.
    pub time_s: Vec<f64>,
    /// Motors FL, FR, BL, BR.
    pub motors: [MotorSeries; 4],
    /// Chassis.
    pub chassis: ChassisSeries,
}

/// Names of the [`MotorSeries`] fields, in order.
pub const MOTOR_FIELDS: &[&str] = &[
    "reference_rad",
    "counts",
    "measured_rad",
    "prediction_rad",
    "model_error_rad",
    "h_v",
    "command_v",
    "compensated_v",
    "applied_v",
    "linear_v",
    "disturbance_estimate_v",
    "angle_rad",
    "speed_rad_s",
    "terminal_v",
    "stuck",
    "fault",
];

/// Names of the [`ChassisSeries`] fields, in order.
pub const CHASSIS_FIELDS: &[&str] = &[
    "x_m",
    "y_m",
    "yaw_rad",
    "vx_m_s",
    "vy_m_s",
    "yaw_rate_rad_s",
    "ref_x_m",
    "ref_y_m",
    "ref_yaw_rad",
];

impl MotorSeries {
    /// The fields in [`MOTOR_FIELDS`] order.
    pub fn fields(&self) -> [&Vec<f64>; 16] {
        [
            &self.reference_rad,
            &self.counts,
            &self.measured_rad,
            &self.prediction_rad,
            &self.model_error_rad,
            &self.h_v,
            &self.command_v,
            &self.compensated_v,
            &self.applied_v,
            &self.linear_v,
            &self.disturbance_estimate_v,
            &self.angle_rad,
            &self.speed_rad_s,
            &self.terminal_v,
            &self.stuck,
            &self.fault,
        ]
    }

    /// Appends one sample.
    pub fn push(&mut self, s: &MotorSample) {
        let row = [
            s.reference_rad,
            s.counts as f64,
            s.measured_rad,
            s.prediction_rad,
            s.model_error_rad,
            s.h_v,
            s.command_v,
            s.compensated_v,
            s.applied_v,
            s.linear_v,
            s.disturbance_estimate_v,
            s.angle_rad,
            s.speed_rad_s,
            s.terminal_v,
            if s.stuck { 1.0 } else { 0.0 },
            f64::from(s.fault),
        ];
        for (f, x) in self.fields_mut().into_iter().zip(row) {
            f.push(x);
        }
    }

    /// The fields in [`MOTOR_FIELDS`] order, mutable.
    pub fn fields_mut(&mut self) -> [&mut Vec<f64>; 16] {
        [
            &mut self.reference_rad,
            &mut self.counts,
            &mut self.measured_rad,
            &mut self.prediction_rad,
            &mut self.model_error_rad,
            &mut self.h_v,
            &mut self.command_v,
            &mut self.compensated_v,
            &mut self.applied_v,
            &mut self.linear_v,
            &mut self.disturbance_estimate_v,
            &mut self.angle_rad,
            &mut self.speed_rad_s,
            &mut self.terminal_v,
            &mut self.stuck,
            &mut self.fault,
        ]
    }
}

impl ChassisSeries {
    /// The fields in [`CHASSIS_FIELDS`] order.
    pub fn fields(&self) -> [&Vec<f64>; 9] {
        [
            &self.x_m,
            &self.y_m,
            &self.yaw_rad,
            &self.vx_m_s,
            &self.vy_m_s,
            &self.yaw_rate_rad_s,
            &self.ref_x_m,
            &self.ref_y_m,
            &self.ref_yaw_rad,
        ]
    }

    /// Appends one sample: pose `[x_m, y_m, yaw_rad]`, body velocity
    /// `[vx_m_s, vy_m_s, yaw_rate_rad_s]`, reference pose.
    pub fn push(&mut self, pose: [f64; 3], velocity: [f64; 3], reference: [f64; 3]) {
        let row = [
            pose[0],
            pose[1],
            pose[2],
            velocity[0],
            velocity[1],
            velocity[2],
            reference[0],
            reference[1],
            reference[2],
        ];
        for (f, x) in self.fields_mut().into_iter().zip(row) {
            f.push(x);
        }
    }

    /// The fields in [`CHASSIS_FIELDS`] order, mutable.
    pub fn fields_mut(&mut self) -> [&mut Vec<f64>; 9] {
        [
            &mut self.x_m,
            &mut self.y_m,
            &mut self.yaw_rad,
            &mut self.vx_m_s,
            &mut self.vy_m_s,
            &mut self.yaw_rate_rad_s,
            &mut self.ref_x_m,
            &mut self.ref_y_m,
            &mut self.ref_yaw_rad,
        ]
    }
}

impl Series {
    /// Room for `n` more samples in every signal.
    pub fn reserve(&mut self, n: usize) {
        self.time_s.reserve(n);
        for m in &mut self.motors {
            for f in m.fields_mut() {
                f.reserve(n);
            }
        }
        for f in self.chassis.fields_mut() {
            f.reserve(n);
        }
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.time_s.len()
    }

    /// True if no sample was recorded.
    pub fn is_empty(&self) -> bool {
        self.time_s.is_empty()
    }

    /// Every signal with its flat name: `time_s`, `motor.<fl|fr|bl|br>.<field>`,
    /// `chassis.<field>`.
    pub fn columns(&self) -> Vec<(String, &[f64])> {
        let mut out: Vec<(String, &[f64])> = vec![("time_s".to_string(), &self.time_s)];
        for (w, m) in WHEEL_NAMES.iter().zip(&self.motors) {
            for (name, v) in MOTOR_FIELDS.iter().zip(m.fields()) {
                out.push((format!("motor.{w}.{name}"), v));
            }
        }
        for (name, v) in CHASSIS_FIELDS.iter().zip(self.chassis.fields()) {
            out.push((format!("chassis.{name}"), v));
        }
        out
    }

    /// Checks that every signal has one value per sample.
    pub fn check(&self) -> crate::Result<()> {
        let n = self.len();
        // Names are formatted for a failing signal only (a sweep checks
        // every run).
        let bad = |name: String, len: usize| {
            Err(crate::Error::Series {
                reason: format!("`{name}` has {len} values for {n} samples"),
            })
        };
        for (w, m) in WHEEL_NAMES.iter().zip(&self.motors) {
            for (name, v) in MOTOR_FIELDS.iter().zip(m.fields()) {
                if v.len() != n {
                    return bad(format!("motor.{w}.{name}"), v.len());
                }
            }
        }
        for (name, v) in CHASSIS_FIELDS.iter().zip(self.chassis.fields()) {
            if v.len() != n {
                return bad(format!("chassis.{name}"), v.len());
            }
        }
        Ok(())
    }

    /// Position error `|p* − p|` at every sample, mm (over the samples all
    /// four position signals have).
    pub fn position_error_mm(&self) -> Vec<f64> {
        let c = &self.chassis;
        let n = [&c.x_m, &c.y_m, &c.ref_x_m, &c.ref_y_m]
            .iter()
            .map(|v| v.len())
            .min()
            .unwrap_or(0);
        (0..n)
            .map(|k| 1e3 * (c.ref_x_m[k] - c.x_m[k]).hypot(c.ref_y_m[k] - c.y_m[k]))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A series of `n` samples, every signal full.
    fn full(n: usize) -> Series {
        let mut s = Series {
            time_s: vec![0.0; n],
            ..Series::default()
        };
        for m in &mut s.motors {
            for f in m.fields_mut() {
                f.resize(n, 0.0);
            }
        }
        for f in s.chassis.fields_mut() {
            f.resize(n, 0.0);
        }
        s
    }

    #[test]
    fn check_names_the_signal_with_the_wrong_length() {
        assert!(full(3).check().is_ok());
        let mut s = full(3);
        s.motors[1].fields_mut()[2].pop();
        let e = s.check().unwrap_err().to_string();
        assert!(
            e.contains("`motor.fr.measured_rad` has 2 values for 3 samples"),
            "{e}"
        );
        let mut s = full(3);
        s.chassis.fields_mut()[1].push(1.0);
        let e = s.check().unwrap_err().to_string();
        assert!(
            e.contains("`chassis.y_m` has 4 values for 3 samples"),
            "{e}"
        );
    }
}
