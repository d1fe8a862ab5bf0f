//! The names of the schemes: [`SchemeName`], the registry every scheme
//! reports itself by ([`Scheme::scheme_name`](crate::Scheme::scheme_name))
//! and [`AnyScheme`](crate::AnyScheme) builds from.

use crate::registry;

registry! {
    /// The schemes of sph-core, by the names the simulator, the logs and
    /// Python select them with.
    pub enum SchemeName as "scheme" {
        /// The standard Smith predictor ([`Sp`](crate::Sp)).
        Sp => "sp",
        /// SP-H ([`SpH`](crate::SpH)).
        SpH => "sp-h",
        /// sp-pid, the SP + PID scheme of ref. \[12\] ([`SpPid`](crate::SpPid)).
        SpPid => "sp-pid",
        /// SP-IMPACT, ref. \[33\] ([`SpImpact`](crate::SpImpact)).
        SpImpact => "sp-impact",
        /// The filtered Smith predictor SP-F, ref. \[34\] ([`SpF`](crate::SpF)).
        SpF => "sp-f",
        /// DSMC-IS, ref. \[28\] ([`DsmcIs`](crate::DsmcIs)).
        DsmcIs => "dsmc-is",
    }
}

impl SchemeName {
    /// Whether the scheme estimates the input disturbance
    /// ([`Signals::disturbance_estimate_v`](crate::Signals::disturbance_estimate_v)): every scheme but the standard
    /// SP, whose signal is 0 only so that a drive's in-band rule holding
    /// −d̂ holds 0 V. Reports (Python's signals, the robot's slope estimate)
    /// show NaN for an estimate the scheme does not have.
    pub const fn has_disturbance_estimate(self) -> bool {
        !matches!(self, SchemeName::Sp)
    }
}

/// Names accepted by [`AnyScheme::by_name`](crate::AnyScheme::by_name): [`SchemeName::NAMES`].
pub const SCHEME_NAMES: &[&str] = &SchemeName::NAMES;
