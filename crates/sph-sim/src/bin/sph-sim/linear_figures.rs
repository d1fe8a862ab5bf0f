//! `sph-sim paper fig5|fig6|fig7|summary [--tuning matched|lambda]
//! [--inertia-factor F] [--json] [--out F.mcap]`: the paper's linear figures
//! (Section 6) as a table or JSON.

use sph_design::linear::LinearConfig;
use sph_design::robustness::{comparison_summary, tuned_fig7, tuned_runs, Tuning};
use sph_sim::{log, Error, Result};

use crate::args::{Figure, LinearFiguresArgs, TuningArg};
use crate::present::pretty_json;
use crate::present::{tuned_linear_table, tuned_margins_table};

/// What `sph-sim paper` prints: the Fig. 5 or Fig. 6 table or the Fig. 7
/// margins (`sph_design::robustness::tuned_runs`, `tuned_fig7`) under the
/// tuning asked for, as text or as pretty JSON (`{"tuning",
/// "inertia_factor", "runs": [...]}` / `{..., "curves": [...]}`, each row
/// with `free_parameter`, `free_value` and `min_margin`), ending in a
/// newline. For Fig. 5/6, `out` also writes the curves as MCAP; Fig. 7 has
/// no time series, so `out` is refused there.
pub(crate) fn linear_figures(a: &LinearFiguresArgs) -> Result<String> {
    let core = |e: sph_core::Error| Error::Core {
        context: "paper".to_string(),
        source: e,
    };
    let tuning = match a.tuning {
        TuningArg::Matched => Tuning::Matched,
        TuningArg::Lambda => Tuning::Lambda,
    };
    let f = a.inertia_factor;
    if !(f.is_finite() && f > 0.0) {
        return Err(Error::key("inertia-factor", "must be a positive number"));
    }
    let mut text = match a.figure {
        Figure::Fig5 | Figure::Fig6 => {
            let cfg = if matches!(a.figure, Figure::Fig5) {
                LinearConfig::fig5()
            } else {
                LinearConfig::fig6()
            };
            let (runs, t) = tuned_runs(&cfg, tuning, f).map_err(core)?;
            if let Some(path) = &a.out {
                log::write_linear_log(path, &runs)?;
            }
            if a.json {
                pretty_json(&t)?
            } else {
                tuned_linear_table(&t)
            }
        }
        Figure::Summary => {
            if a.out.is_some() || a.json {
                return Err(Error::key(
                    "summary",
                    "is Markdown: it takes neither --out nor --json",
                ));
            }
            comparison_summary().map_err(core)?
        }
        Figure::Fig7 => {
            if a.out.is_some() {
                return Err(Error::key(
                    "out",
                    "fig7 has no time series to log (use --json for its table)",
                ));
            }
            let t = tuned_fig7(tuning, f).map_err(core)?;
            if a.json {
                pretty_json(&t)?
            } else {
                tuned_margins_table(&t)
            }
        }
    };
    if !text.ends_with('\n') {
        text.push('\n');
    }
    Ok(text)
}
