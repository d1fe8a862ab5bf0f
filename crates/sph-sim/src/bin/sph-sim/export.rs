//! `sph-sim export`: SP-H as the scenario configures it and its drive
//! (friction compensator and saturation, as for `sp-h`), as coefficients.
//! With `friction.in_band = "auto"` the record gets SP-H's rule,
//! `hold-load-pulse`, as the simulator runs it (sph-core's
//! `InBand::default()`, the C API's presets): set the rule to export another.

use sph_sim::{Error, Result};

use crate::args::ExportArgs;

/// Writes the exported record to `--out` or appends it to `o`.
pub(crate) fn export(o: &mut String, a: ExportArgs) -> Result<()> {
    let design = a.source.load()?.export_design()?;
    let text = if a.rust {
        sph_design::export::rust_const(&design, "CONTROLLER")
    } else {
        sph_design::export::c_initialiser(&design, "sph_coeffs")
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
