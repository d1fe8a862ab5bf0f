//! The open-loop step-test protocol of `[excitation]` (paper Section 4.2)
//! in time: its step voltages, its length, the voltage at any instant.

use super::ExcitationSpec;

impl ExcitationSpec {
    /// The step voltages, V, in the order applied (`+V`, `−V` per level).
    pub fn step_voltages(&self) -> Vec<f64> {
        let n = self.levels.max(1);
        let mut out = Vec::with_capacity(2 * n as usize);
        for i in 0..n {
            let v = if n == 1 {
                self.min_v
            } else {
                self.min_v + (self.max_v - self.min_v) * f64::from(i) / f64::from(n - 1)
            };
            out.push(v);
            out.push(-v);
        }
        out
    }

    /// Total duration of the protocol, s.
    pub fn duration_s(&self) -> f64 {
        let steps = 2.0 * f64::from(self.levels) * (self.on_s + self.off_s);
        let ramps = if self.ramp_v > 0.0 {
            2.0 * (self.ramp_s + self.off_s)
        } else {
            0.0
        };
        self.rest_s + steps + ramps
    }

    /// The commanded voltage at `t_s`, V.
    pub fn voltage_at(&self, t_s: f64) -> f64 {
        let t = t_s - self.rest_s;
        if t < 0.0 {
            return 0.0;
        }
        let period = self.on_s + self.off_s;
        let levels = self.step_voltages();
        let steps_end = 2.0 * f64::from(self.levels) * period;
        if t < steps_end {
            let i = ((t / period) as usize).min(levels.len().saturating_sub(1));
            return if t - i as f64 * period < self.on_s {
                levels[i]
            } else {
                0.0
            };
        }
        if self.ramp_v <= 0.0 {
            return 0.0;
        }
        let r = t - steps_end;
        let leg = self.ramp_s + self.off_s;
        if r < self.ramp_s {
            self.ramp_v * r / self.ramp_s
        } else if r < leg {
            0.0
        } else if r < leg + self.ramp_s {
            -self.ramp_v * (r - leg) / self.ramp_s
        } else {
            0.0
        }
    }
}
