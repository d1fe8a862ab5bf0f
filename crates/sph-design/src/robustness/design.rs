//! Which Smith configuration rebuilds a scheme's design: the rules the
//! robustness functions (and the Python bindings' `sph.phi`) use to read a
//! built controller back as its design.

use sph_core::{
    AnyScheme, DsmcIsConfig, Error, HDiscretisation, PdGains, Reason, Scheme, SmithConfig,
    SpPidConfig,
};

use crate::linear::Result;

/// The name of `scheme` and the Smith configuration from which [`phi`](super::phi)
/// rebuilds exactly the design it implements.
///
/// SP and SP-H carry one; SP-F and SP-IMPACT put their filter time constant
/// (`T_f`, `T0`) in `lambda_s`, as [`AnyScheme::by_name`] reads it. SP-PID
/// and DSMC-IS are rebuilt from the model and sample time by their default
/// tuning only: a design whose PID gains differ from it is refused as
/// `gains`, one whose sliding-mode or inner-PD parameters differ as
/// `compensator` (both [`Reason::OutOfRange`]). DSMC-IS's C(s) follows from
/// its surface weights: `Kp = λ0/A0`, `Kd = (λ1 − B0)/A0`.
pub fn design_of<const N: usize>(
    scheme: &AnyScheme<f64, N>,
) -> Result<(&'static str, SmithConfig)> {
    let smith = |model, ts_s, gains, lambda_s, output_limit_v| SmithConfig {
        model,
        ts_s,
        gains,
        lambda_s,
        h_method: HDiscretisation::Tustin,
        output_limit_v,
    };
    let cfg = match scheme {
        AnyScheme::Sp(s) => *s.config(),
        AnyScheme::SpH(s) => *s.config(),
        AnyScheme::SpF(s) => {
            let c = s.config();
            smith(c.model, c.ts_s, c.gains, c.filter_s, c.output_limit_v)
        }
        AnyScheme::SpImpact(s) => {
            let c = s.config();
            smith(c.model, c.ts_s, c.gains, c.t0_s, c.output_limit_v)
        }
        AnyScheme::SpPid(s) => {
            let c = s.config();
            if SpPidConfig::exact(c.model, c.ts_s)?.gains != c.gains {
                return Err(Error::new("gains", Reason::OutOfRange, f64::NAN));
            }
            SmithConfig::exact(c.model, c.ts_s)?
        }
        AnyScheme::DsmcIs(s) => {
            let c = s.config();
            let gains = PdGains {
                kp: c.lambda0_per_s2 / c.model.a,
                kd: (c.lambda1_per_s - c.model.b) / c.model.a,
                tf_s: 0.0,
            };
            let sc = smith(c.model, c.ts_s, gains, c.compensator.tf_s, c.output_limit_v);
            let d = DsmcIsConfig::from_smith(&sc)?;
            let same = |x: f64, y: f64| (x - y).abs() <= 1e-12 * x.abs().max(y.abs());
            if !(same(d.switching_gain_v, c.switching_gain_v)
                && same(d.boundary_rad_s, c.boundary_rad_s)
                && d.compensator == c.compensator)
            {
                return Err(Error::new("compensator", Reason::OutOfRange, f64::NAN));
            }
            sc
        }
        #[allow(unreachable_patterns)]
        _ => return Err(Error::new("scheme", Reason::OutOfRange, f64::NAN)),
    };
    Ok((scheme.name(), cfg))
}
