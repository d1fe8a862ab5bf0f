//! Choosing a scheme at run time by name, without a heap or `dyn`:
//! [`AnyScheme`] is an enum over every scheme sph-core has.

use crate::config::SmithConfig;
use crate::dsmc_is::{DsmcIs, DsmcIsConfig};
use crate::error::{Error, Reason, Result};
use crate::real::Real;
use crate::scheme::{Actuation, Actuator, FaultStatus, Sample, Scheme, Signals, Tracker};
use crate::sp::Sp;
use crate::sp_f::{SpF, SpFConfig};
use crate::sp_impact::{SpImpact, SpImpactConfig};
use crate::sp_pid::{SpPid, SpPidConfig};
use crate::sph::SpH;

/// Names accepted by [`AnyScheme::by_name`].
pub const SCHEME_NAMES: &[&str] = &["sp", "sp-h", "sp-pid", "sp-impact", "sp-f", "dsmc-is"];

/// Any scheme of sph-core, with a delay line of `N` samples.
#[derive(Debug, Clone, Copy)]
pub enum AnyScheme<T, const N: usize> {
    /// Standard Smith predictor.
    Sp(Sp<T, N>),
    /// SP-H.
    SpH(SpH<T, N>),
    /// The earlier PID scheme of ref. \[12\].
    SpPid(SpPid<T, N>),
    /// SP-IMPACT (ref. \[33\]).
    SpImpact(SpImpact<T, N>),
    /// The filtered Smith predictor SP-F (ref. \[34\]).
    SpF(SpF<T, N>),
    /// DSMC-IS (ref. \[28\]).
    DsmcIs(DsmcIs<T, N>),
}

impl<T: Real, const N: usize> AnyScheme<T, N> {
    /// Builds the scheme called `name` (see [`SCHEME_NAMES`]) with the
    /// paper's tuning rules for the model and sample time of `config`.
    /// The comparison schemes take their filter time constant (SP-F's `T_f`,
    /// SP-IMPACT's `T0`) from `config.lambda_s`, SP-H's λ.
    /// An unknown name is an error naming `scheme`.
    pub fn by_name(name: &str, config: &SmithConfig) -> Result<Self> {
        Ok(match name {
            "sp" => AnyScheme::Sp(Sp::new(config)?),
            "sp-h" => AnyScheme::SpH(SpH::new(config)?),
            "sp-pid" => {
                let mut c = SpPidConfig::exact(config.model, config.ts_s)?;
                c.command_limit_v = c.command_limit_v.min(config.output_limit_v);
                AnyScheme::SpPid(SpPid::new(&c)?)
            }
            "sp-impact" => {
                AnyScheme::SpImpact(SpImpact::new(&SpImpactConfig::from_smith(config)?)?)
            }
            "sp-f" => AnyScheme::SpF(SpF::new(&SpFConfig::from_smith(config)?)?),
            "dsmc-is" => AnyScheme::DsmcIs(DsmcIs::new(&DsmcIsConfig::from_smith(config)?)?),
            _ => return Err(Error::new("scheme", Reason::OutOfRange, f64::NAN)),
        })
    }
}

macro_rules! each {
    ($self:ident, $s:ident => $e:expr) => {
        match $self {
            AnyScheme::Sp($s) => $e,
            AnyScheme::SpH($s) => $e,
            AnyScheme::SpPid($s) => $e,
            AnyScheme::SpImpact($s) => $e,
            AnyScheme::SpF($s) => $e,
            AnyScheme::DsmcIs($s) => $e,
        }
    };
}

impl<T: Real, const N: usize> Scheme<T> for AnyScheme<T, N> {
    fn name(&self) -> &'static str {
        each!(self, s => s.name())
    }
    #[inline]
    fn step_sample<A: Actuator<T>>(
        &mut self,
        sample: &Sample<T>,
        actuator: &mut A,
    ) -> Actuation<T> {
        each!(self, s => s.step_sample(sample, actuator))
    }
    // step_with and step_counts dispatch once, at the top: through the
    // trait's default methods every call inside them (tracker, step_sample,
    // is_finite) would dispatch again.
    #[inline]
    fn step_with<A: Actuator<T>>(
        &mut self,
        reference_rad: T,
        measured_rad: T,
        actuator: &mut A,
    ) -> Actuation<T> {
        each!(self, s => s.step_with(reference_rad, measured_rad, actuator))
    }
    #[inline]
    fn step_counts<A: Actuator<T>>(
        &mut self,
        reference_counts: i64,
        reference_frac: T,
        measured_counts: i64,
        rad_per_count: T,
        actuator: &mut A,
    ) -> Actuation<T> {
        each!(self, s => s.step_counts(
            reference_counts,
            reference_frac,
            measured_counts,
            rad_per_count,
            actuator
        ))
    }
    fn step(&mut self, reference_rad: T, measured_rad: T) -> T {
        each!(self, s => s.step(reference_rad, measured_rad))
    }
    fn reset(&mut self) {
        each!(self, s => s.reset())
    }
    fn signals(&self) -> &Signals<T> {
        each!(self, s => s.signals())
    }
    fn tracker(&mut self) -> &mut Tracker<T> {
        each!(self, s => s.tracker())
    }
    fn is_finite(&self) -> bool {
        each!(self, s => s.is_finite())
    }
    fn fault_status(&self) -> FaultStatus {
        each!(self, s => s.fault_status())
    }
}
