//! `sph-sim identify LOG.mcap`: A, B, L and the friction voltages of every
//! motor from a log of open-loop step tests; optionally the tuned SP-H
//! configuration.

use std::fmt::Write as _;

use sph_sim::{Error, Result, Scenario};

use crate::args::IdentifyArgs;
use crate::present::json_out;

/// Runs `identify`, printing into `o`.
pub(crate) fn identify(o: &mut String, a: IdentifyArgs) -> Result<()> {
    let log = sph_sim::read_log(&a.log)?;
    let id = sph_sim::design::identify_log(&log, a.run.as_deref())?;
    let config = match &a.write_config {
        Some(p) => {
            if !(a.ts.is_finite() && (1e-4..=1.0).contains(&a.ts)) {
                return Err(Error::key(
                    "--ts",
                    format!("must be in [0.0001, 1] s (got {})", a.ts),
                ));
            }
            let text = id.config_toml(a.ts)?;
            // Refuse to write a configuration scenarios would not accept.
            Scenario::paper().merged(&toml::from_str(&text).map_err(|e| Error::Log {
                path: p.clone(),
                reason: format!("generated configuration does not parse: {e}"),
            })?)?;
            std::fs::write(p, &text).map_err(|e| Error::Io {
                path: p.clone(),
                source: e,
            })?;
            Some(p)
        }
        None => None,
    };
    if a.json {
        return json_out(o, &id);
    }
    let _ = writeln!(
        o,
        "{}: run `{}`, pulse {:.4} rad — least squares │ eq. 10",
        a.log.display(),
        id.run,
        id.pulse_rad
    );
    let _ = writeln!(
        o,
        "{:5} {:>9} {:>8} {:>8} {:>8} {:>8} {:>6} {:>9} │ {:>9} {:>8} {:>8}",
        "motor", "A", "B", "L ms", "Vs V", "Vk V", "steps", "rms rad", "A", "B", "L ms"
    );
    for m in &id.motors {
        let i = &m.id;
        let _ = writeln!(
            o,
            "{:5} {:>9.2} {:>8.3} {:>8.2} {:>8.3} {:>8.4} {:>6} {:>9.4} │ {:>9.1} {:>8.2} {:>8.1}",
            m.motor,
            i.a,
            i.b,
            1e3 * i.delay_s,
            i.stiction_v,
            i.coulomb_v,
            i.steps,
            i.rms_residual_rad,
            i.eq10.a,
            i.eq10.b,
            1e3 * i.eq10.delay_s
        );
    }
    let m = &id.mean;
    let _ = writeln!(
        o,
        "{:5} {:>9.2} {:>8.3} {:>8.2} {:>8.3} {:>8.4}",
        "mean",
        m.a,
        m.b,
        1e3 * m.delay_s,
        m.stiction_v,
        m.coulomb_v
    );
    let _ = writeln!(o, "A rad/(V·s²), B 1/s, L ms; Vs stiction, Vk Coulomb (V).");
    if let Some(p) = config {
        let _ = writeln!(
            o,
            "config: {} (now: sph-sim run {})",
            p.display(),
            p.display()
        );
    }
    Ok(())
}
