//! From command to motor voltage: the [`Drive`] that composes the friction
//! compensator of eq. 38 with symmetric [`Saturation`].
//!
//! The applied voltage is `sat(V_c)`; the linear-equivalent voltage that
//! drives the models is `sat(V_c) − (V_c − V_r)`: the command, minus whatever
//! saturation removed.
//!
//! Except while [`InBand::HoldLoad`](crate::InBand::HoldLoad) holds inside the band: then the held
//! voltage `sat(−d̂)` itself drives the models. The plant is meant to be at
//! rest there, held against its load, and the model must see the voltage
//! that holds it: with the command `V_r` instead, the loop around a plant
//! frozen by stiction has a double pole at `z = 1` (H's zero-offset design
//! makes both the DC and the slope conditions vanish), `V_r` and `d̂` ramp,
//! and the robot creeps out of the band into a slow stick-slip cycle. Fed
//! the held voltage, `d̂ = −u` is an equilibrium and everything freezes
//! (docs/in-band-rules.md).

use crate::actuation::actuator::{Actuation, Actuator, ActuatorInput};
use crate::actuation::friction::{FrictionCoeffs, FrictionCompensator, FrictionParams};
use crate::actuation::saturation::Saturation;
use crate::error::{positive, Error, Reason, Result};
use crate::real::Real;
use crate::sensing::input::{FaultKind, FaultStatus};

/// Run-time coefficients of a [`Drive`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct DriveCoeffs<T> {
    /// The compensator, if any.
    pub friction: Option<FrictionCoeffs<T>>,
    /// Saturation `±limit_v`, V (> 0, and ≥ the compensator's minimum kick).
    pub limit_v: T,
}

impl<T: Real> DriveCoeffs<T> {
    /// The coefficients of compensator `friction` (None: none) and limit
    /// `limit_v` (host).
    pub fn design(friction: Option<FrictionParams>, limit_v: f64) -> Result<Self> {
        let coeffs = match &friction {
            Some(p) => Some(FrictionCoeffs::design(p)?),
            None => None,
        };
        let limit_v = positive("limit_v", limit_v)?;
        if let Some(p) = friction {
            if p.min_v > limit_v {
                return Err(Error::new("min_v", Reason::OutOfRange, p.min_v));
            }
        }
        Ok(DriveCoeffs {
            friction: coeffs,
            limit_v: T::of(limit_v),
        })
    }
}

/// Friction compensator (optional) followed by saturation: every rule of
/// eq. 38, the one drive of the simulator, the bindings, the C API and the
/// firmware. Its step keeps the rare arms — the held motor's pulses, a
/// stall — out of line, so the common path costs the firmware what eq. 38
/// alone does (docs/firmware.md).
#[derive(Debug, Clone, Copy)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Drive<T> {
    friction: Option<FrictionCompensator<T>>,
    saturation: Saturation<T>,
}

impl<T: Real> Drive<T> {
    /// A drive with compensator `friction` (None: none) and limit `limit_v`;
    /// the compensator's minimum kick must not exceed the limit (host).
    pub fn new(friction: Option<FrictionParams>, limit_v: f64) -> Result<Self> {
        Self::from_coeffs(&DriveCoeffs::design(friction, limit_v)?)
    }

    /// From run-time coefficients (checked as [`Drive::new`] checks its
    /// parameters), with no `f64`: for a drive built on the target.
    pub fn from_coeffs(c: &DriveCoeffs<T>) -> Result<Self> {
        let saturation = Saturation::from_limit(c.limit_v)?;
        let friction = match c.friction {
            Some(f) => {
                let f = FrictionCompensator::from_coeffs(f)?;
                if f.coeffs().min_v > c.limit_v {
                    let v = f.coeffs().min_v;
                    return Err(Error::new("min_v", Reason::OutOfRange, v.to_f64()));
                }
                Some(f)
            }
            None => None,
        };
        Ok(Self::of_checked(friction, saturation))
    }

    /// From parts already checked.
    pub(crate) const fn of_checked(
        friction: Option<FrictionCompensator<T>>,
        saturation: Saturation<T>,
    ) -> Self {
        Drive {
            friction,
            saturation,
        }
    }

    /// The run-time coefficients.
    pub fn coeffs(&self) -> DriveCoeffs<T> {
        DriveCoeffs {
            friction: self.friction.map(|f| f.coeffs()),
            limit_v: self.saturation.limit_v(),
        }
    }

    /// The compensator, if any.
    pub fn friction(&self) -> Option<&FrictionCompensator<T>> {
        self.friction.as_ref()
    }

    /// The saturation.
    pub fn saturation(&self) -> &Saturation<T> {
        &self.saturation
    }

    /// True while the compensator holds a stalled motor (no encoder edge
    /// through [`STALL_STRAIN_SAMPLES`](crate::STALL_STRAIN_SAMPLES) samples
    /// at saturation or at the top of the pulse ladder): the voltage is
    /// limited to `clamp(−d̂, ±V_f^min)` until the next edge or a reset.
    pub fn stalled(&self) -> bool {
        self.friction.is_some_and(|f| f.stalled())
    }

    /// The fault status of a controller driving this drive: the scheme's
    /// own `scheme` ([`Scheme::fault_status`](crate::Scheme::fault_status)),
    /// with a stall folded in — while stalled, `active` and `last =
    /// Some(FaultKind::Stall)` (`count` counts refused samples only).
    pub fn fault_status(&self, scheme: FaultStatus) -> FaultStatus {
        if self.stalled() {
            FaultStatus {
                active: true,
                last: Some(FaultKind::Stall),
                ..scheme
            }
        } else {
            scheme
        }
    }
}

impl<T: Real> Actuator<T> for Drive<T> {
    #[inline(always)]
    fn actuate(&mut self, input: ActuatorInput<T>) -> Actuation<T> {
        let sat = self.saturation;
        match &mut self.friction {
            Some(f) => f.step(input, sat),
            None => {
                let vr = input.command_v;
                let vs = sat.apply(vr);
                // `vs − (V_c − V_r)` with `V_c = V_r`: NaN for an infinite
                // command, as every other row.
                let offset = |vc: T| vc - vr;
                Actuation {
                    applied_v: vs,
                    linear_v: vs - offset(vr),
                    compensated_v: vr,
                }
            }
        }
    }
    fn reset(&mut self) {
        if let Some(f) = &mut self.friction {
            f.reset();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{InBand, KickModelInput};

    #[test]
    fn the_pulse_rule_is_hold_load_while_the_motor_moves() {
        // An edge every sample: never at rest, so the pulse rule runs
        // eq. 38 with hold-load's band, bit for bit.
        let c = |rule| DriveCoeffs::<f32>::design(Some(FrictionParams::paper(rule)), 8.7).unwrap();
        let mut pulse = Drive::from_coeffs(&c(InBand::HoldLoadPulse)).unwrap();
        let mut load = Drive::from_coeffs(&c(InBand::HoldLoad)).unwrap();
        for k in 0..400 {
            let x = k as f32;
            let input = ActuatorInput {
                command_v: 9.5 * (0.05 * x).sin(),
                error_rad: 6.0 * (0.031 * x).cos(),
                disturbance_estimate_v: -1.3 + 0.2 * (0.2 * x).sin(),
                reference_increment_rad: 0.0,
                samples_without_edge: 0,
            };
            assert_eq!(pulse.actuate(input), load.actuate(input), "{k}");
        }
    }

    #[test]
    fn drive_reports_the_linear_equivalent() {
        let mut d = Drive::<f64>::new(Some(FrictionParams::paper(InBand::Zero)), 8.7).unwrap();
        let a = d.actuate(ActuatorInput {
            command_v: 3.0,
            error_rad: 100.0,
            disturbance_estimate_v: 0.0,
            reference_increment_rad: 0.0,
            samples_without_edge: 0,
        });
        assert!((a.applied_v - 3.2898).abs() < 1e-15 && (a.linear_v - 3.0).abs() < 1e-15);
        assert_eq!(a.compensated_v, a.applied_v);
        let a = d.actuate(ActuatorInput {
            command_v: 20.0,
            error_rad: 100.0,
            disturbance_estimate_v: 0.0,
            reference_increment_rad: 0.0,
            samples_without_edge: 0,
        });
        assert_eq!(a.applied_v, 8.7);
        assert!((a.linear_v - (8.7 - 0.2898)).abs() < 1e-12);
        // V_c before saturation: 20 + V_f^K.
        assert!((a.compensated_v - 20.2898).abs() < 1e-12);
        assert!(Drive::<f64>::new(None, 0.0).is_err());
        // Without a compensator V_c is the command.
        let mut n = Drive::<f64>::new(None, 8.7).unwrap();
        let a = n.actuate(ActuatorInput {
            command_v: -12.0,
            error_rad: 1.0,
            disturbance_estimate_v: 3.0,
            reference_increment_rad: 0.0,
            samples_without_edge: 0,
        });
        assert_eq!((a.applied_v, a.compensated_v), (-8.7, -12.0));
    }

    #[test]
    fn every_row_drives_the_models_as_docs_model_inputs_says() {
        // (rule, V_r, e, d̂) → (applied, models), docs/model-inputs.md's table.
        let pi = core::f64::consts::PI;
        let cases: [(InBand, f64, f64, f64, f64, f64); 7] = [
            // Minimum kick: the plant gets V_f^min, the models V_r.
            (InBand::HoldLoad, 0.3, 10.0, -1.0, 0.9, 0.3),
            (InBand::HoldLoad, -0.3, -10.0, -1.0, -0.9, -0.3),
            // Coulomb offset: V_r + V_f^K to the plant, V_r to the models.
            (InBand::Zero, 2.0, 10.0, 0.0, 2.2898, 2.0),
            // In band: Zero and HoldLast keep V_r for the models.
            (InBand::Zero, 0.4, 1.0, -1.0, 0.0, 0.4),
            (InBand::HoldLast, 0.4, 1.0, -1.0, 0.0, 0.4),
            // HoldLoad, HoldLoadPulse: the held −d̂ for both.
            (InBand::HoldLoad, 0.4, 1.0, -1.0, 1.0, 1.0),
            (InBand::HoldLoadPulse, 0.4, 0.5 * pi, -1.0, 1.0, 1.0),
        ];
        // KickModelInput::Plant: in the minimum-kick row the models get
        // V_c − V_f^K·sign(V_c) = ±0.6102 V; every other row as before.
        let plant = |rule| FrictionParams {
            kick_model_input: KickModelInput::Plant,
            ..FrictionParams::paper(rule)
        };
        let plant_cases: [(InBand, f64, f64, f64, f64, f64); 5] = [
            (InBand::HoldLoad, 0.3, 10.0, -1.0, 0.9, 0.6102),
            (InBand::HoldLoadPulse, -0.3, -10.0, -1.0, -0.9, -0.6102),
            (InBand::Zero, 2.0, 10.0, 0.0, 2.2898, 2.0),
            (InBand::HoldLast, 0.4, 1.0, -1.0, 0.0, 0.4),
            (InBand::HoldLoad, 0.4, 1.0, -1.0, 1.0, 1.0),
        ];
        for (rule, vr, e, d, applied, models) in plant_cases {
            let mut dr = Drive::<f64>::new(Some(plant(rule)), 8.7).unwrap();
            let a = dr.actuate(ActuatorInput {
                command_v: vr,
                error_rad: e,
                disturbance_estimate_v: d,
                reference_increment_rad: 0.0,
                samples_without_edge: 0,
            });
            assert!(
                (a.applied_v - applied).abs() < 1e-12 && (a.linear_v - models).abs() < 1e-12,
                "plant {rule:?} {vr}: {a:?}"
            );
        }
        for (rule, vr, e, d, applied, models) in cases {
            let mut dr = Drive::<f64>::new(Some(FrictionParams::paper(rule)), 8.7).unwrap();
            let a = dr.actuate(ActuatorInput {
                command_v: vr,
                error_rad: e,
                disturbance_estimate_v: d,
                reference_increment_rad: 0.0,
                samples_without_edge: 0,
            });
            assert!(
                (a.applied_v - applied).abs() < 1e-12,
                "{rule:?} {vr}: {a:?}"
            );
            assert!((a.linear_v - models).abs() < 1e-12, "{rule:?} {vr}: {a:?}");
        }
    }

    #[test]
    fn holding_the_load_drives_the_models_with_the_held_voltage() {
        let mut d = Drive::<f64>::new(Some(FrictionParams::paper(InBand::HoldLoad)), 8.7).unwrap();
        let inside = ActuatorInput {
            command_v: 2.0,
            error_rad: 1.0,
            disturbance_estimate_v: -1.3,
            reference_increment_rad: 0.0,
            samples_without_edge: 0,
        };
        let a = d.actuate(inside);
        assert_eq!((a.applied_v, a.linear_v, a.compensated_v), (1.3, 1.3, 1.3));
        // Outside the band the command drives the models, as before.
        let a = d.actuate(ActuatorInput {
            error_rad: 10.0,
            ..inside
        });
        assert!((a.applied_v - 2.2898).abs() < 1e-15 && a.linear_v == 2.0);
        // The printed rule keeps the command as the models' input.
        let mut p = Drive::<f64>::new(Some(FrictionParams::paper(InBand::HoldLast)), 8.7).unwrap();
        assert_eq!(p.actuate(inside).linear_v, 2.0);
    }

    #[test]
    fn hold_load_compensated_voltage_is_minus_the_estimate_before_saturation() {
        // SP-H through the drive, the plant held still inside the band: at
        // every sample the compensator's V_c is exactly −d̂ of that sample
        // (the estimate the scheme handed the drive, recorded in its
        // signals), even when saturation then cuts it.
        use crate::{Scheme, SmithConfig, SpH};
        for load_v in [-1.3, -12.0] {
            let mut c = SpH::<f64, 4>::new(&SmithConfig::paper_exact()).unwrap();
            c.start_at(0.0, 0.0, load_v);
            let mut d =
                Drive::<f64>::new(Some(FrictionParams::paper(InBand::HoldLoad)), 8.7).unwrap();
            let mut cut = 0;
            for k in 0..50 {
                // |e| = 1 rad < π rad: inside the band.
                let a = c.step_with(1.0, 0.0, &mut d);
                let d_hat = c.signals().disturbance_estimate_v;
                assert_eq!(a.compensated_v, -d_hat, "k={k}");
                assert_eq!(a.applied_v, (-d_hat).clamp(-8.7, 8.7), "k={k}");
                assert_ne!(a.compensated_v, c.signals().command_v, "k={k}");
                cut += usize::from(a.applied_v != a.compensated_v);
            }
            // The 12 V load is beyond the limit: saturation cut V_c.
            assert_eq!(cut > 0, load_v < -8.7, "{load_v}: {cut}");
        }
    }

    #[test]
    fn sph_holding_a_stuck_plant_freezes() {
        // The plant is held by stiction (its angle never changes) with the
        // error inside the band: after the first samples SP-H's voltage, d̂
        // and H stay constant for good (no ramp, hence no creep).
        use crate::{Scheme, SmithConfig, SpH};
        let mut c = SpH::<f64, 4>::new(&SmithConfig::paper_exact()).unwrap();
        c.start_at(0.0, 0.0, -1.3);
        let mut d = Drive::<f64>::new(Some(FrictionParams::paper(InBand::HoldLoad)), 8.7).unwrap();
        let mut v = [0.0; 2];
        for k in 0..4000 {
            let a = c.step_with(1.0, 0.0, &mut d);
            if k == 200 {
                v = [a.applied_v, c.signals().disturbance_estimate_v];
            }
            if k > 200 {
                assert!(
                    (a.applied_v - v[0]).abs() < 1e-9,
                    "k={k}: {} vs {}",
                    a.applied_v,
                    v[0]
                );
                assert!((c.signals().disturbance_estimate_v - v[1]).abs() < 1e-9);
            }
        }
        assert!((v[0] + v[1]).abs() < 1e-9 && v[0] > 0.5, "{v:?}");
    }

    #[test]
    fn pulse_rule_holds_the_load_and_pulses_out_of_stiction() {
        use crate::{PAPER_REST_SAMPLES, PULSE_PERIOD_SAMPLES, PULSE_STEP_V};
        use core::f64::consts::PI;
        let mut d =
            Drive::<f64>::new(Some(FrictionParams::paper(InBand::HoldLoadPulse)), 8.7).unwrap();
        // 3 pulses (1.5π rad) outside a 2-pulse band, held: no encoder edge.
        // d̂ = −1.2 V (a climb), the command 1.6 V.
        let held = ActuatorInput {
            command_v: 1.6,
            error_rad: 1.5 * PI,
            disturbance_estimate_v: -1.2,
            reference_increment_rad: 0.0,
            samples_without_edge: 1,
        };
        // The (q)-th sample without an edge.
        let quiet = |input: ActuatorInput<f64>, q: usize| ActuatorInput {
            samples_without_edge: q as u16,
            ..input
        };
        let rest = PAPER_REST_SAMPLES as usize;
        let period = PULSE_PERIOD_SAMPLES as usize;
        let mut pulses = 0;
        // Sample k is the (k+1)-th without an edge.
        for k in 0..rest - 1 + 4 * period {
            let a = d.actuate(quiet(held, k + 1));
            let quiet = k + 1;
            if quiet < rest {
                // Not yet known to be held: eq. 38's third row, V_r to the models.
                assert!(
                    (a.applied_v - 1.8898).abs() < 1e-12 && a.linear_v == 1.6,
                    "k={k}: {a:?}"
                );
            } else if (quiet - rest) % period == 0 {
                let height = 0.9 + PULSE_STEP_V * pulses as f64;
                assert!((a.applied_v - (1.2 + height)).abs() < 1e-12, "k={k}: {a:?}");
                assert_eq!(a.linear_v, 1.2, "the pulse is not fed to the models");
                pulses += 1;
            } else {
                assert_eq!((a.applied_v, a.linear_v), (1.2, 1.2), "k={k}");
            }
        }
        assert_eq!(pulses, 4);
        // An edge (it moved, now behind the reference): eq. 38 again, and
        // the ladder restarts at V_f^min, toward the reference (negative).
        let behind = ActuatorInput {
            command_v: 0.4,
            error_rad: -1.5 * PI,
            ..held
        };
        let a = d.actuate(quiet(behind, 0));
        assert!((a.applied_v - 0.9).abs() < 1e-12, "{a:?}");
        for k in 1..=rest {
            let a = d.actuate(quiet(behind, k));
            if k < rest {
                assert!((a.applied_v - 0.9).abs() < 1e-12, "k={k}: {a:?}");
            } else {
                assert!((a.applied_v - (1.2 - 0.9)).abs() < 1e-12, "{a:?}");
                assert_eq!(a.linear_v, 1.2);
            }
        }
        // Inside the band: hold −d̂, as HoldLoad does.
        let a = d.actuate(ActuatorInput {
            error_rad: 0.5 * PI,
            ..held
        });
        assert_eq!((a.applied_v, a.linear_v), (1.2, 1.2));
        // Saturation bounds the pulse, and the models see sat(−d̂).
        let mut d =
            Drive::<f64>::new(Some(FrictionParams::paper(InBand::HoldLoadPulse)), 8.7).unwrap();
        let steep = ActuatorInput {
            disturbance_estimate_v: -8.5,
            ..held
        };
        for k in 1..=rest + period {
            let a = d.actuate(quiet(steep, k));
            assert!(a.applied_v <= 8.7);
        }
        // While the reference moves the motor is not held: eq. 38.
        let mut m =
            Drive::<f64>::new(Some(FrictionParams::paper(InBand::HoldLoadPulse)), 8.7).unwrap();
        for k in 1..3 * rest {
            let a = m.actuate(ActuatorInput {
                reference_increment_rad: 0.01,
                ..quiet(held, k)
            });
            assert!((a.applied_v - 1.8898).abs() < 1e-12, "k={k}: {a:?}");
        }
        // The ladder stops at 10·V_f^min (the compensator alone, no
        // saturation); after STALL_STRAIN_SAMPLES pulses there the motor is
        // stalled: clamp(−d̂, ±V_f^min) from then on.
        let mut f =
            FrictionCompensator::<f64>::new(FrictionParams::paper(InBand::HoldLoadPulse)).unwrap();
        let (mut top, mut at_top, mut n): (f64, u32, u32) = (0.0, 0, 0);
        while !f.stalled() {
            let v = f
                .compensate_sample(quiet(held, n as usize + 1))
                .compensated_v;
            at_top += u32::from((v - (1.2 + 9.0)).abs() < 1e-9);
            top = top.max(v);
            n += 1;
            assert!(n < 1000);
        }
        assert!((top - (1.2 + 9.0)).abs() < 1e-9, "{top}");
        assert_eq!(at_top, u32::from(crate::STALL_STRAIN_SAMPLES));
        assert_eq!(
            f.compensate_sample(quiet(held, n as usize + 1))
                .compensated_v,
            0.9
        );
        // Reset forgets the rest count.
        d.reset();
        let a = d.actuate(held);
        assert!((a.applied_v - 1.8898).abs() < 1e-12);
    }

    /// The pulse ladder against a blocked wheel holding `held_v` on the
    /// paper's drive (V_f^min = 0.9 V, ±8.7 V), in the drive's arithmetic:
    /// the index of the pulse at which the strain (a saturated pulse, and
    /// once more a pulse at the ladder's top) reaches
    /// STALL_STRAIN_SAMPLES, and the saturated pulses by then.
    fn ladder_to_stall(held_v: f64) -> (usize, u32) {
        let (mut strain, mut saturated) = (0u32, 0u32);
        for n in 0.. {
            let p = 0.9 + crate::PULSE_STEP_V * f64::from(n);
            let top = p >= 9.0;
            let sat = held_v + p.min(9.0) > 8.7;
            strain += u32::from(top) + u32::from(sat);
            saturated += u32::from(sat);
            if strain >= u32::from(crate::STALL_STRAIN_SAMPLES) {
                return (n as usize, saturated);
            }
        }
        unreachable!()
    }

    /// A blocked motor (no edge ever): under the pulse rule the ladder climbs
    /// to saturation and the drive stalls after STALL_STRAIN_SAMPLES
    /// saturated pulses; under hold-load the command ramps to saturation and
    /// the drive stalls after as many saturated samples. Stalled, the drive
    /// applies clamp(−d̂, ±V_f^min), drives the models with it and reports
    /// FaultKind::Stall; the first edge ends it.
    #[test]
    fn a_blocked_motor_stalls_and_an_edge_frees_it() {
        use crate::{FaultKind, FaultStatus, STALL_STRAIN_SAMPLES};
        use core::f64::consts::PI;
        let blocked = ActuatorInput {
            command_v: 1.6,
            error_rad: 3.0 * PI,
            disturbance_estimate_v: -1.2,
            reference_increment_rad: 0.0,
            samples_without_edge: 0,
        };
        for rule in [InBand::HoldLoadPulse, InBand::HoldLoad, InBand::Zero] {
            let mut d = Drive::<f64>::new(Some(FrictionParams::paper(rule)), 8.7).unwrap();
            let (mut saturated, mut k) = (0u32, 0u32);
            let mut input = blocked;
            while !d.stalled() {
                // hold-load and zero: a command ramping 0.05 V per sample.
                if rule != InBand::HoldLoadPulse {
                    input.command_v = 1.6 + 0.05 * f64::from(k);
                }
                input.samples_without_edge = k as u16 + 1;
                let a = d.actuate(input);
                // Cut by the saturation.
                saturated += u32::from(a.applied_v != a.compensated_v);
                k += 1;
                assert!(k < 2000, "{rule:?}");
            }
            if rule == InBand::HoldLoadPulse {
                // A pulse at the top of the ladder strains once more: at
                // most STALL_STRAIN_SAMPLES saturated samples.
                assert_eq!(saturated, ladder_to_stall(1.2).1, "{rule:?}");
            } else {
                assert_eq!(saturated, u32::from(STALL_STRAIN_SAMPLES), "{rule:?}");
            }
            let f = d.fault_status(FaultStatus::default());
            assert_eq!((f.active, f.last), (true, Some(FaultKind::Stall)));
            for _ in 0..100 {
                input.samples_without_edge += 1;
                let a = d.actuate(input);
                assert_eq!((a.applied_v, a.linear_v), (0.9, 0.9), "{rule:?}");
            }
            // An edge: eq. 38 again (third row), the fault gone.
            let a = d.actuate(ActuatorInput {
                samples_without_edge: 0,
                ..input
            });
            assert!(a.applied_v > 0.9 && !d.stalled(), "{rule:?} {a:?}");
            assert_eq!(
                d.fault_status(FaultStatus::default()),
                FaultStatus::default()
            );
        }
        // Pulse rule: pulse n comes `rest + period·n` samples after the
        // last edge; the stall at the pulse whose strain reaches
        // STALL_STRAIN_SAMPLES.
        let mut d =
            Drive::<f64>::new(Some(FrictionParams::paper(InBand::HoldLoadPulse)), 8.7).unwrap();
        let mut k = 0usize;
        while !d.stalled() {
            k += 1;
            d.actuate(ActuatorInput {
                samples_without_edge: k as u16,
                ..blocked
            });
        }
        let rest = crate::PAPER_REST_SAMPLES as usize;
        let period = crate::PULSE_PERIOD_SAMPLES as usize;
        assert_eq!(
            k,
            rest + period * ladder_to_stall(1.2).0,
            "samples to the stall"
        );
    }

    /// SP-H on a plant held by stiction 3 pulses short of its reference (the
    /// measurement never changes). With `HoldLoad` the command drives the
    /// models outside the band and the loop integrates: the voltage ramps at
    /// the analytic rate until it saturates. With `HoldLoadPulse` the held
    /// loop freezes (`d̂ = −u` is an equilibrium) and only the scheduled
    /// one-sample pulses stand out, on their ladder.
    #[test]
    fn sph_held_outside_the_band_ramps_unless_it_pulses() {
        use crate::PULSE_STEP_V;
        use crate::{Scheme, SmithConfig, SpH, PAPER_REST_SAMPLES, PULSE_PERIOD_SAMPLES};
        let run = |rule: InBand| {
            let mut c = SpH::<f64, 4>::new(&SmithConfig::paper_exact()).unwrap();
            c.start_at(0.0, 0.0, -1.3);
            let mut d = Drive::<f64>::new(Some(FrictionParams::paper(rule)), 8.7).unwrap();
            let mut out = [[0.0; 2]; 200];
            for o in out.iter_mut() {
                let a = c.step_with(1.5 * core::f64::consts::PI, 0.0, &mut d);
                *o = [a.applied_v, c.signals().disturbance_estimate_v];
            }
            out
        };
        let old = run(InBand::HoldLoad);
        // The loop around a frozen plant driven by V_r is an integrator (its
        // characteristic D(s) = 1 + Ĝ0·[Kp(1 − e^(−L0 s)) − H·e^(−L0 s)] has
        // D(0) = 0 by H's design): V_r and d̂ ramp at Kp·e/D'(0), with
        // D'(0) = (A0/B0)·[k(λ + L0) + 1/A0 − Kp·L0²/2] plus half a sample for
        // the ZOH, until saturation.
        let cfg = SmithConfig::paper_exact();
        let (a0, b0, l0) = (cfg.model.a, cfg.model.b, cfg.model.delay_s);
        let (kp, lam, ts) = (cfg.gains.kp, cfg.lambda_s, cfg.ts_s);
        let k = kp * l0 + b0 / a0;
        let d1 = (a0 / b0) * (k * (lam + l0) + 1.0 / a0 - kp * l0 * l0 / 2.0) + ts / 2.0;
        let rate = kp * 1.5 * core::f64::consts::PI / d1 * ts;
        assert!((rate / ts - 1.54).abs() < 0.01, "{} V/s", rate / ts);
        for k in [40, 80, 120] {
            let v = (old[k + 20][0] - old[k][0]) / 20.0;
            let dd = (old[k + 20][1] - old[k][1]) / 20.0;
            assert!(
                (v - rate).abs() < 2e-3 * rate,
                "k={k}: {v} vs {rate} V/sample"
            );
            assert!((dd + rate).abs() < 2e-3 * rate, "k={k}: d̂ {dd}");
        }
        // It saturates; STALL_STRAIN_SAMPLES saturated samples without an
        // edge later the drive stalls and limits the voltage to V_f^min.
        let first = old.iter().position(|o| o[0] == 8.7).expect("saturates");
        let stall = first + crate::STALL_STRAIN_SAMPLES as usize;
        assert!(old[first..stall].iter().all(|o| o[0] == 8.7));
        assert!(old[stall..].iter().all(|o| o[0] == 0.9), "stalled");

        let new = run(InBand::HoldLoadPulse);
        let rest = PAPER_REST_SAMPLES as usize;
        let period = PULSE_PERIOD_SAMPLES as usize;
        // Frozen by sample 40 (no pulse there); the pulse that stalls it
        // (sample k is the (k+1)-th without an edge) ends the ladder.
        let hold = new[40][0];
        let d_hat = new[40][1];
        assert!(
            (hold + d_hat).abs() < 1e-9 && hold > 0.5 && hold < 2.0,
            "{:?}",
            new[40]
        );
        let stall = rest - 1 + period * ladder_to_stall(hold).0;
        assert!(stall < 199, "the ladder stalls within the run: {stall}");
        for [v, _] in &new[stall + 1..] {
            assert!((v - hold.min(0.9)).abs() < 1e-9, "stalled: {v}");
        }
        for (k, [v, d]) in new.iter().copied().enumerate().take(stall + 1).skip(40) {
            assert!((d - d_hat).abs() < 1e-9, "k={k}: d̂ moved: {d}");
            // Sample k is the (k+1)-th without an edge.
            let pulse = (k + 1 - rest) % period == 0;
            if pulse {
                let n = (k + 1 - rest) / period;
                let height = (0.9 + PULSE_STEP_V * n as f64).min(9.0);
                assert!((v - (hold + height).min(8.7)).abs() < 1e-9, "k={k}: {v}");
            } else {
                assert!((v - hold).abs() < 1e-9, "k={k}: {v}");
            }
        }
    }
}
