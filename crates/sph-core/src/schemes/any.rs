//! Choosing a scheme at run time by name, without a heap or `dyn`:
//! [`AnyScheme`] is an enum over every scheme sph-core has, built from a
//! [`SchemeName`].

use crate::actuation::actuator::{Actuation, Actuator};
use crate::config::SmithConfig;
use crate::error::Result;
use crate::real::Real;
use crate::schemes::dsmc_is::{DsmcIs, DsmcIsConfig};
use crate::schemes::scheme::Scheme;
use crate::schemes::scheme_name::SchemeName;
use crate::schemes::sp::Sp;
use crate::schemes::sp_f::{SpF, SpFConfig};
use crate::schemes::sp_impact::{SpImpact, SpImpactConfig};
use crate::schemes::sp_pid::{SpPid, SpPidConfig};
use crate::schemes::sph::SpH;
use crate::sensing::input::{FaultStatus, Sample, Tracker};
use crate::signals::Signals;

/// Any scheme of sph-core, with a delay line of `N` samples.
///
/// Not `#[non_exhaustive]`: it exists to be matched, one arm per scheme, to
/// reach the concrete type; [`SchemeName`] is the open registry.
#[derive(Debug, Clone, Copy)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum AnyScheme<T, const N: usize> {
    /// Standard Smith predictor.
    Sp(Sp<T, N>),
    /// SP-H.
    SpH(SpH<T, N>),
    /// sp-pid, the PID scheme of ref. \[12\].
    SpPid(SpPid<T, N>),
    /// SP-IMPACT (ref. \[33\]).
    SpImpact(SpImpact<T, N>),
    /// The filtered Smith predictor SP-F (ref. \[34\]).
    SpF(SpF<T, N>),
    /// DSMC-IS (ref. \[28\]).
    DsmcIs(DsmcIs<T, N>),
}

impl<T: Real, const N: usize> AnyScheme<T, N> {
    /// Whether this scheme estimates the input disturbance
    /// ([`SchemeName::has_disturbance_estimate`]).
    pub const fn has_disturbance_estimate(&self) -> bool {
        !matches!(self, AnyScheme::Sp(_))
    }

    /// Builds the scheme `name` with the paper's tuning rules for the model
    /// and sample time of `config`. The comparison schemes take their filter
    /// time constant (SP-F's `T_f`, SP-IMPACT's `T0`) from `config.lambda_s`,
    /// SP-H's λ.
    pub fn new(name: SchemeName, config: &SmithConfig) -> Result<Self> {
        Ok(match name {
            SchemeName::Sp => AnyScheme::Sp(Sp::new(config)?),
            SchemeName::SpH => AnyScheme::SpH(SpH::new(config)?),
            SchemeName::SpPid => {
                let mut c = SpPidConfig::exact(config.model, config.ts_s)?;
                c.command_limit_v = c.command_limit_v.min(config.output_limit_v);
                AnyScheme::SpPid(SpPid::new(&c)?)
            }
            SchemeName::SpImpact => {
                AnyScheme::SpImpact(SpImpact::new(&SpImpactConfig::from_smith(config)?)?)
            }
            SchemeName::SpF => AnyScheme::SpF(SpF::new(&SpFConfig::from_smith(config)?)?),
            SchemeName::DsmcIs => {
                AnyScheme::DsmcIs(DsmcIs::new(&DsmcIsConfig::from_smith(config)?)?)
            }
        })
    }

    /// [`AnyScheme::new`] for the scheme called `name` (see
    /// [`SchemeName::NAMES`]); an unknown name is an error naming `scheme`.
    pub fn by_name(name: &str, config: &SmithConfig) -> Result<Self> {
        Self::new(name.parse()?, config)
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
    fn scheme_name(&self) -> SchemeName {
        each!(self, s => s.scheme_name())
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
    fn probe(&self) -> T {
        each!(self, s => s.probe())
    }
    fn step_sum(&self) -> T {
        each!(self, s => s.step_sum())
    }
    fn fault_status(&self) -> FaultStatus {
        each!(self, s => s.fault_status())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::schemes::scheme_name::SCHEME_NAMES;

    #[test]
    fn every_name_builds_its_scheme() {
        let cfg = SmithConfig::paper_exact();
        assert_eq!(
            SCHEME_NAMES,
            ["sp", "sp-h", "sp-pid", "sp-impact", "sp-f", "dsmc-is"]
        );
        for n in SchemeName::ALL {
            let s = AnyScheme::<f64, 4>::new(n, &cfg).unwrap();
            assert_eq!((s.scheme_name(), s.name()), (n, n.as_str()));
            assert_eq!(n.as_str().parse::<SchemeName>(), Ok(n));
        }
        let e = AnyScheme::<f64, 4>::by_name("sph", &cfg).unwrap_err();
        assert_eq!((e.param, e.reason), ("scheme", crate::Reason::UnknownName));
    }
}
