//! What the commands print: headers, tables, JSON, the progress bar.

use std::fmt::Write as _;
use std::io::IsTerminal;
use std::path::PathBuf;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use sph_design::robustness::{chosen_root, Branch, MatchedRoot, TunedMargins, TunedTable};
use sph_sim::metrics::paper_figure;
use sph_sim::{Error, Result, RunResult, Scenario};

/// True if `s` is the paper's physical setup (whatever its controller).
fn is_paper_setup(s: &Scenario) -> bool {
    let p = Scenario::paper();
    s.terrain == p.terrain
        && s.robot == p.robot
        && s.motor == p.motor
        && s.spread == p.spread
        && s.trajectory == p.trajectory
        && s.controller.ts_s == p.controller.ts_s
}

/// `name: description`.
pub(crate) fn print_header(o: &mut String, s: &Scenario) {
    let _ = writeln!(o, "{}: {}", s.name, s.description);
}

/// The metrics table of `runs` (beside the paper's figures on its setup).
pub(crate) fn print_table(o: &mut String, s: &Scenario, runs: &[&RunResult]) {
    let paper = is_paper_setup(s);
    let _ = write!(
        o,
        "{:8} {:15} {:>8} {:>9} {:>8} {:>8} {:>10} {:>9} {:>7} {:>9}",
        "scheme",
        "in-band",
        "SSE mm",
        "along mm",
        "RMSE mm",
        "max mm",
        "band mm",
        "restarts",
        "sat %",
        "slope °"
    );
    if paper {
        let _ = write!(o, " │ {:>9} {:>10}", "paper SSE", "paper RMSE");
    }
    let _ = writeln!(o);
    for r in runs {
        let m = &r.metrics;
        let _ = write!(
            o,
            "{:8} {:15} {:>8.2} {:>+9.2} {:>8.2} {:>8.2} {:>10.2} {:>9} {:>7.1} {:>9}",
            m.scheme,
            m.friction,
            m.sse_mm,
            m.along_track_sse_mm,
            m.rmse_mm,
            m.max_error_mm,
            m.hold_band_mm,
            m.hold_breakaways,
            100.0 * m.saturated_fraction,
            m.slope_estimate_deg
                .map_or("-".to_string(), |x| format!("{x:.1}")),
        );
        if paper {
            match m.scheme.scheme().and_then(paper_figure) {
                Some(f) => {
                    let _ = write!(o, " │ {:>9.2} {:>10.2}", f.sse_mm, f.rmse_mm);
                }
                None => {
                    let _ = write!(o, " │ {:>9} {:>10}", "-", "-");
                }
            }
        }
        let _ = writeln!(o);
    }
    if paper {
        let _ = writeln!(o,
            "SSE: position error at the end of the hold (along: signed along the travel, > 0 short \
             of the target); band: largest error over its last second; restarts: wheel \
             break-aways during the hold; ±2 pulses = 1.6 mm."
        );
    }
}

fn free(p: &Option<String>, v: Option<f64>) -> String {
    match (p, v) {
        (Some(p), Some(v)) => format!("{p}={v:.5}"),
        _ => "-".to_string(),
    }
}

/// sp-pid's rest-state window on `s`
/// ([`Scenario::rest_window`]), one line.
pub(crate) fn print_rest_window(o: &mut String, s: &Scenario) -> sph_sim::Result<()> {
    match s.rest_window()? {
        Some(w) => {
            let _ = writeln!(
                o,
                "sp-pid rest states (stiction holds the wheels outside the band, load {:.2} V): \
                 measured error ({:.2}, {:.2}] rad = {:.2}–{:.2} mm short of the target; \
                 where a run stops in it depends on the approach.",
                w.load_v,
                w.measured_min_rad,
                w.measured_max_rad,
                w.position_min_mm,
                w.position_max_mm
            );
        }
        None => {
            let _ = writeln!(
                o,
                "sp-pid rest states: none outside the band on this scenario."
            );
        }
    }
    Ok(())
}

/// The roots block under a tuned table: every root of the matched tuning
/// of each scheme that has them, the one `matched` uses marked `*`.
/// One scheme's roots: its name, its free parameter's name, and the roots.
type RootsRow<'a> = (&'a str, &'a Option<String>, &'a [MatchedRoot]);

fn roots_block(s: &mut String, rows: &[RootsRow<'_>]) {
    if rows.iter().all(|r| r.2.is_empty()) {
        return;
    }
    let _ = writeln!(
        s,
        "roots of the matched tuning (all at SP-H's margin; * the one --tuning matched uses: the lowest noise gain)\n\
         scheme                     free value   branch  min_margin  peak_rad  iae_rad_s  noise V/rad  noise rms V  |z|max"
    );
    for (scheme, param, roots) in rows {
        let chosen = chosen_root(roots);
        for (i, r) in roots.iter().enumerate() {
            let _ = writeln!(
                s,
                "{:<10} {} {:>24} {:>8} {:>11.4} {:>9.3} {:>10.3} {:>12.3} {:>12.4} {:>6.4}",
                scheme,
                if Some(i) == chosen { "*" } else { " " },
                free(param, Some(r.free_value)),
                match r.branch {
                    Branch::Rising => "rising",
                    Branch::Falling => "falling",
                },
                r.min_margin,
                r.peak_rad,
                r.iae_rad_s,
                r.noise_gain_v_per_rad,
                r.noise_rms_v,
                r.spectral_radius
            );
        }
    }
}

/// The Fig. 5/6 table: a header naming the tuning, a fixed-width line per
/// scheme, then every root of the matched tuning.
pub(crate) fn tuned_linear_table(t: &TunedTable) -> String {
    let mut s = format!(
        "tuning {}, margins and |z|max (the sampled loop's largest pole) at J = {}·J0; noise: measurement to command, nominal loop\n\
         scheme       sse_rad   peak_error_rad  iae_rad_s  settling_s  drift_rad_s  min_margin  |z|max  noise V/rad  noise rms V  free parameter\n",
        t.tuning.as_str(),
        t.inertia_factor
    );
    for row in &t.runs {
        let r = &row.metrics;
        let settle = r
            .settling_s
            .map_or_else(|| "-".to_string(), |v| format!("{v:.3}"));
        let _ = writeln!(
            s,
            "{:<10} {:>10.4} {:>14.4} {:>10.4} {:>11} {:>12.4} {:>11.4} {:>7.4} {:>12.3} {:>12.4}  {}",
            r.scheme,
            r.sse_rad,
            r.peak_error_rad,
            r.iae_rad_s,
            settle,
            r.drift_rad_s,
            row.min_margin,
            row.spectral_radius,
            row.noise_gain_v_per_rad,
            row.noise_rms_v,
            free(&row.free_parameter, row.free_value)
        );
    }
    let rows: Vec<_> = t
        .runs
        .iter()
        .map(|r| {
            (
                r.metrics.scheme.as_str(),
                &r.free_parameter,
                r.roots.as_slice(),
            )
        })
        .collect();
    roots_block(&mut s, &rows);
    s
}

/// The Fig. 7 table: a header naming the tuning, a fixed-width line per
/// scheme, then every root of the matched tuning (peak and IAE of Fig. 5).
pub(crate) fn tuned_margins_table(t: &TunedMargins) -> String {
    let mut s = format!(
        "tuning {}, J = {}·J0 (sampled |z|max: the Ts = 25 ms loop's largest pole on it; noise: measurement to command, nominal loop)\n\
         scheme      min_margin  omega_at_min_rad_s  sampled |z|max  noise V/rad  noise rms V  free parameter\n",
        t.tuning.as_str(),
        t.inertia_factor
    );
    for c in &t.curves {
        let _ = writeln!(
            s,
            "{:<10} {:>11.4} {:>19.4} {:>15.4} {:>12.3} {:>12.4}  {}",
            c.scheme,
            c.min_margin,
            c.omega_at_min_rad_s,
            c.sampled_spectral_radius,
            c.noise_gain_v_per_rad,
            c.noise_rms_v,
            free(&c.free_parameter, c.free_value)
        );
    }
    let rows: Vec<_> = t
        .curves
        .iter()
        .map(|c| (c.scheme.as_str(), &c.free_parameter, c.roots.as_slice()))
        .collect();
    roots_block(&mut s, &rows);
    s
}

/// `v` as pretty JSON.
pub(crate) fn pretty_json(v: &impl serde::Serialize) -> Result<String> {
    serde_json::to_string_pretty(v).map_err(|e| Error::Log {
        path: PathBuf::from("<stdout>"),
        reason: e.to_string(),
    })
}

/// Prints `v` as pretty JSON and a newline.
pub(crate) fn json_out(o: &mut String, v: &impl serde::Serialize) -> Result<()> {
    let text = pretty_json(v)?;
    let _ = writeln!(o, "{text}");
    Ok(())
}

/// A progress bar on stderr for `total` runs, when a person is watching.
pub(crate) fn progress(total: usize) -> Option<ProgressBar> {
    // Only long work, and only for a person watching.
    if total < 4 || !std::io::stdout().is_terminal() {
        return None;
    }
    let pb = ProgressBar::with_draw_target(Some(total as u64), ProgressDrawTarget::stderr());
    if let Ok(style) = ProgressStyle::with_template("{bar:40} {pos}/{len} runs  {msg}") {
        pb.set_style(style);
    }
    Some(pb)
}
