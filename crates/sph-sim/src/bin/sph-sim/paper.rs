//! `sph-sim paper fig5|fig6|fig7 [--json] [--out F.mcap]`: the paper's
//! linear figures (Section 6) as a table or JSON.

use sph_sim::{linear, log, robustness, Error, Result};

use crate::args::{Figure, PaperArgs};
use crate::present::{linear_table, margins_table};
use crate::pretty_json;

/// What `sph-sim paper` prints: the Fig. 5 or Fig. 6 table
/// (`sph_sim::linear::fig5`, `fig6`) or the Fig. 7 margins
/// (`sph_sim::robustness::fig7`), as text or as pretty JSON (`{"runs":
/// [...]}` / `{"curves": [...]}`), ending in a newline. For Fig. 5/6, `out`
/// also writes the curves as MCAP; Fig. 7 has no time series, so `out` is
/// refused there.
pub(crate) fn paper(a: &PaperArgs) -> Result<String> {
    let core = |e: sph_core::Error| Error::Core {
        context: "paper".to_string(),
        source: e,
    };
    let mut text = match a.figure {
        Figure::Fig5 | Figure::Fig6 => {
            let runs = if matches!(a.figure, Figure::Fig5) {
                linear::fig5_runs()
            } else {
                linear::fig6_runs()
            }
            .map_err(core)?;
            if let Some(path) = &a.out {
                log::write_linear_log(path, &runs)?;
            }
            let t = linear::LinearTable {
                runs: runs.into_iter().map(|r| r.metrics).collect(),
            };
            if a.json {
                pretty_json(&t)?
            } else {
                linear_table(&t)
            }
        }
        Figure::Fig7 => {
            if a.out.is_some() {
                return Err(Error::key(
                    "out",
                    "fig7 has no time series to log (use --json for its table)",
                ));
            }
            let t = robustness::fig7().map_err(core)?;
            if a.json {
                pretty_json(&t)?
            } else {
                margins_table(&t)
            }
        }
    };
    if !text.ends_with('\n') {
        text.push('\n');
    }
    Ok(text)
}
