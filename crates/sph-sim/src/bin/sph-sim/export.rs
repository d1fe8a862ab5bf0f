//! `sph-sim export`: SP-H as the scenario configures it and its drive
//! (friction compensator and saturation, as for `sp-h`), as coefficients.
//! With `friction.in_band = "auto"` the record gets the target's default
//! rule, `hold-load` (sph-core's `InBand::default()`, the C API's presets),
//! not the simulator's `hold-load-pulse`: set the rule to export another.

use sph_sim::{Error, InBandChoice, Result};

use crate::args::ExportArgs;

/// Writes the exported record to `--out` or appends it to `o`.
pub(crate) fn export(o: &mut String, a: ExportArgs) -> Result<()> {
    let mut s = a.source.load()?;
    if s.friction.in_band == InBandChoice::Auto {
        s.friction.in_band = InBandChoice::HoldLoad;
    }
    let drive = s.motor_drive("sp-h")?;
    let design = sph_sim::export::ExportDesign {
        smith: s.smith_config()?,
        friction: drive.friction().map(|f| f.params()),
        drive_limit_v: drive.saturation().limit_v(),
        rad_per_count: s.encoder()?.rad_per_count(),
    };
    let text = if a.rust {
        sph_sim::export::rust_const(&design, "CONTROLLER")
    } else {
        sph_sim::export::c_initialiser(&design, "sph_coeffs")
    }
    .map_err(|e| Error::Core {
        context: "export".to_string(),
        source: e,
    })?;
    match &a.out {
        Some(p) => std::fs::write(p, &text).map_err(|e| Error::Io {
            path: p.clone(),
            source: e,
        }),
        None => {
            o.push_str(&text);
            Ok(())
        }
    }
}
