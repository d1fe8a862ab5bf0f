//! `sph-sim sweep`: random runs (`--runs N --seed S --vary KEY=LO:HI ...`)
//! on sph-sim's sweep engine, summarised per scheme, optionally every
//! (run, scheme) row to CSV or JSON Lines; or the grid form (`--key K
//! --values a,b,...`), every scheme on every value.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::Path;

use sph_sim::sweep::{available_threads, grid, Range, Sampling, SweepSpec, SweepTable, Vary};
use sph_sim::{Error, Metrics, Result, SchemeName};

use crate::args::schemes_or_default;
use crate::args::{Source, SweepArgs};
use crate::present::{json_out, progress};

/// Runs `sweep`, printing into `o`.
pub(crate) fn sweep(o: &mut String, a: SweepArgs) -> Result<()> {
    match (&a.key, a.runs) {
        (Some(key), None) => grid_form(o, &a, key),
        (None, Some(runs)) => random_form(o, &a, runs),
        _ => Err(Error::key(
            "sweep",
            "give --runs N (random draws) or --key KEY --values ... (a grid), not both",
        )),
    }
}

/// `sweep --json` of the grid form.
#[derive(serde::Serialize)]
struct Grid<'a> {
    key: &'a str,
    runs: Vec<GridRow<'a>>,
}

#[derive(serde::Serialize)]
struct GridRow<'a> {
    value: &'a str,
    #[serde(flatten)]
    metrics: &'a Metrics,
}

fn grid_form(o: &mut String, a: &SweepArgs, key: &str) -> Result<()> {
    let base = a.source.load()?;
    let schemes = schemes_or_default(&a.schemes)?;
    let pb = progress(schemes.len() * a.values.len());
    let tick = |done: usize| {
        if let Some(pb) = &pb {
            pb.set_position(done as u64);
        }
    };
    let rows = grid(
        &base,
        key,
        &a.values,
        &schemes,
        a.threads.unwrap_or_else(available_threads),
        Some(&tick),
    );
    if let Some(pb) = &pb {
        pb.finish_and_clear();
    }
    let rows = rows?;
    if a.json {
        return json_out(
            o,
            &Grid {
                key,
                runs: rows
                    .iter()
                    .map(|(value, metrics)| GridRow { value, metrics })
                    .collect(),
            },
        );
    }
    let _ = writeln!(o, "{} — sweep of {}", base.name, key);
    let _ = writeln!(
        o,
        "{:>10}  {:8} {:10} {:>8} {:>8} {:>8} {:>10} {:>9} {:>7} {:>9} {:>10}",
        "value",
        "scheme",
        "in-band",
        "SSE mm",
        "RMSE mm",
        "max mm",
        "band mm",
        "restarts",
        "sat %",
        "slope °",
        "wheel pul"
    );
    for (v, m) in &rows {
        let _ = writeln!(
            o,
            "{:>10}  {:8} {:10} {:>8.2} {:>8.2} {:>8.2} {:>10.2} {:>9} {:>7.1} {:>9} {:>10.2}",
            v,
            m.scheme,
            m.friction,
            m.sse_mm,
            m.rmse_mm,
            m.max_error_mm,
            m.hold_band_mm,
            m.hold_breakaways,
            100.0 * m.saturated_fraction,
            m.slope_estimate_deg
                .map_or("-".to_string(), |x| format!("{x:.1}")),
            m.wheel_encoder_sse_pulses,
        );
    }
    Ok(())
}

/// `--vary KEY=LO:HI`.
fn parse_vary(s: &str) -> Result<Vary> {
    let bad = || Error::key(s, "expected --vary KEY=LO:HI, e.g. terrain.slope_deg=0:20");
    let (key, range) = s.split_once('=').ok_or_else(bad)?;
    let (lo, hi) = range.split_once(':').ok_or_else(bad)?;
    let num = |x: &str| x.trim().parse::<f64>().map_err(|_| bad());
    Ok(Vary {
        key: key.trim().to_string(),
        range: Range::new(num(lo)?, num(hi)?),
    })
}

/// One (run, scheme) row of `--json` and `--out`: the run, its drawn
/// parameters, and the metrics as `compare --json` prints them (or the
/// reason the run failed).
#[derive(serde::Serialize)]
#[serde(untagged)]
enum Row {
    Ran {
        run: usize,
        parameters: serde_json::Map<String, serde_json::Value>,
        #[serde(flatten)]
        metrics: Metrics,
    },
    Failed {
        run: usize,
        scheme: &'static str,
        parameters: serde_json::Map<String, serde_json::Value>,
        error: String,
    },
}

/// `sweep --json` of the random form.
#[derive(serde::Serialize)]
struct Runs {
    runs: Vec<Row>,
}

/// The drawn parameters of run `k` of `t`, by key (whole numbers for
/// integer keys).
fn drawn(spec: &SweepSpec, t: &SweepTable, k: usize) -> serde_json::Map<String, serde_json::Value> {
    let mut m = serde_json::Map::new();
    for c in t.parameters.iter().filter(|c| c.drawn) {
        let v = &c.values[c.width * k..c.width * (k + 1)];
        let integer = spec.vary.iter().any(|q| q.key == c.name)
            && spec
                .scenario
                .number_key(&c.name)
                .is_ok_and(|n| n.is_integer());
        let value = match (v, integer) {
            ([x], true) => serde_json::json!(*x as i64),
            ([x], false) => serde_json::json!(x),
            (xs, _) => serde_json::json!(xs),
        };
        m.insert(c.name.clone(), value);
    }
    m
}

/// Every (run, scheme) row, by run then scheme.
fn rows(spec: &SweepSpec, t: &SweepTable) -> Vec<Row> {
    let mut out = Vec::with_capacity(t.runs * spec.schemes.len());
    for k in 0..t.runs {
        let run = t.first_run + k;
        for s in &spec.schemes {
            let parameters = drawn(spec, t, k);
            out.push(match t.run_metrics(run, *s) {
                Some(metrics) => Row::Ran {
                    run,
                    parameters,
                    metrics,
                },
                None => Row::Failed {
                    run,
                    scheme: s.as_str(),
                    parameters,
                    error: t
                        .failure(run, *s)
                        .map_or_else(String::new, |f| f.reason.clone()),
                },
            });
        }
    }
    out
}

/// A CSV field, quoted when it must be.
fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// A number as CSV writes it: shortest round-trip form, empty for NaN.
fn number(x: f64) -> String {
    if x.is_nan() {
        String::new()
    } else {
        serde_json::Value::from(x).to_string()
    }
}

/// `csv` or `jsonl`, from the file's extension, or the refusal.
fn out_format(path: &Path) -> Result<&'static str> {
    match path.extension().and_then(|e| e.to_str()) {
        Some("csv") => Ok("csv"),
        Some("jsonl") => Ok("jsonl"),
        _ => Err(Error::key(
            "--out",
            format!("{}: write FILE.csv or FILE.jsonl", path.display()),
        )),
    }
}

/// Writes the rows as CSV (`.csv`) or JSON Lines (`.jsonl`).
fn write_rows(path: &Path, spec: &SweepSpec, t: &SweepTable) -> Result<()> {
    let io = |e: std::io::Error| Error::Io {
        path: path.to_path_buf(),
        source: e,
    };
    let mut text = String::new();
    match out_format(path)? {
        "jsonl" => {
            for r in rows(spec, t) {
                let line = serde_json::to_string(&r).map_err(|e| Error::Log {
                    path: path.to_path_buf(),
                    reason: e.to_string(),
                })?;
                let _ = writeln!(text, "{line}");
            }
        }
        "csv" => {
            let params: Vec<(String, usize)> = t
                .parameters
                .iter()
                .filter(|c| c.drawn)
                .flat_map(|c| {
                    let width = c.width;
                    (0..width).map(move |i| {
                        let name = if width == 1 {
                            c.name.clone()
                        } else {
                            format!("{}[{i}]", c.name)
                        };
                        (name, i)
                    })
                })
                .collect();
            let mut head = vec!["run".to_string(), "scheme".to_string()];
            head.extend(params.iter().map(|(n, _)| n.clone()));
            head.extend(["scenario", "friction"].map(String::from));
            head.extend(Metrics::NUMERIC.iter().map(|m| m.to_string()));
            head.push("error".to_string());
            let _ = writeln!(
                text,
                "{}",
                head.iter()
                    .map(|h| csv_field(h))
                    .collect::<Vec<_>>()
                    .join(",")
            );
            let drawn_cols: Vec<_> = t.parameters.iter().filter(|c| c.drawn).collect();
            for k in 0..t.runs {
                let run = t.first_run + k;
                for s in &spec.schemes {
                    let mut f = vec![run.to_string(), csv_field(s.as_str())];
                    for c in &drawn_cols {
                        for i in 0..c.width {
                            f.push(number(c.values[c.width * k + i]));
                        }
                    }
                    let sc = t.scheme(*s);
                    f.push(csv_field(&t.scenario));
                    f.push(sc.map_or_else(String::new, |m| m.friction.clone()));
                    let failed = t.failure(run, *s);
                    for j in 0..Metrics::NUMERIC.len() {
                        let x = sc.map_or(f64::NAN, |m| m.columns[j][k]);
                        f.push(number(x));
                    }
                    f.push(failed.map_or_else(String::new, |e| csv_field(&e.reason)));
                    let _ = writeln!(text, "{}", f.join(","));
                }
            }
        }
        _ => {
            return Err(Error::key(
                "--out",
                format!("{}: write FILE.csv or FILE.jsonl", path.display()),
            ))
        }
    }
    let mut file = std::fs::File::create(path).map_err(io)?;
    file.write_all(text.as_bytes()).map_err(io)?;
    Ok(())
}

/// The `sph-sim run ... --set` line that replays run `run` of `scheme`.
fn replay_line(src: &Source, spec: &SweepSpec, run: usize, scheme: SchemeName) -> Result<String> {
    Ok(src
        .run_source()
        .line(scheme, &sph_sim::replay::sweep_assignments(spec, run)?))
}

fn random_form(o: &mut String, a: &SweepArgs, runs: usize) -> Result<()> {
    let base = a.source.load()?;
    let mut spec = SweepSpec::new(base, runs);
    spec.schemes = schemes_or_default(&a.schemes)?;
    spec.seed = a.seed;
    spec.sampling = a.sampling.parse::<Sampling>()?;
    spec.vary = a
        .vary
        .iter()
        .map(|v| parse_vary(v))
        .collect::<Result<_>>()?;
    spec.validate()?;
    if let Some(path) = &a.out {
        out_format(path)?;
    }
    let pb = progress(runs);
    let tick = |done: usize| {
        if let Some(pb) = &pb {
            pb.set_position(done as u64);
        }
    };
    let threads = a.threads.unwrap_or_else(available_threads);
    let t = spec.run(threads, Some(&tick));
    if let Some(pb) = &pb {
        pb.finish_and_clear();
    }
    let t = t?;
    if let Some(path) = &a.out {
        write_rows(path, &spec, &t)?;
    }
    if a.json {
        return json_out(
            o,
            &Runs {
                runs: rows(&spec, &t),
            },
        );
    }
    let pulse_mm = spec.scenario.pulse_mm()?;
    let band_mm = 2.0 * pulse_mm;
    let ranges: Vec<String> = spec
        .vary
        .iter()
        .map(|v| format!("{} in [{}, {}]", v.key, v.range.lo, v.range.hi))
        .collect();
    let _ = writeln!(
        o,
        "{} — {runs} random runs (seed {}, {}){}{}",
        spec.scenario.name,
        spec.seed,
        spec.sampling,
        if ranges.is_empty() { "" } else { ": " },
        ranges.join(", ")
    );
    let _ = writeln!(
        o,
        "{:8} {:>6} {:>6} {:>10} {:>10} {:>9} {:>9} {:>10} {:>10} {:>9} {:>6}",
        "scheme",
        "runs",
        "failed",
        "in ±2 pul",
        "wheels ±2",
        "SSE med",
        "SSE p95",
        "RMSE med",
        "RMSE p95",
        "worst mm",
        "run"
    );
    let summary = t.summary(band_mm);
    for s in &summary {
        // Runs whose every wheel ends within ±2 of its encoder's pulses.
        let wheels = t
            .metric(s.scheme, "wheel_encoder_sse_pulses")
            .unwrap_or_default();
        let wheels = wheels.iter().filter(|e| **e <= 2.0).count() as f64 / s.runs.max(1) as f64;
        let _ = writeln!(
            o,
            "{:8} {:>6} {:>6} {:>9.1}% {:>9.1}% {:>9.2} {:>9.2} {:>10.2} {:>10.2} {:>9.2} {:>6}",
            s.scheme.as_str(),
            s.runs,
            s.failed,
            100.0 * s.sse_within_band_fraction,
            100.0 * wheels,
            s.sse_median_mm,
            s.sse_p95_mm,
            s.rmse_median_mm,
            s.rmse_p95_mm,
            s.worst_sse_mm,
            s.worst_run.map_or("-".to_string(), |r| r.to_string())
        );
    }
    let _ = writeln!(
        o,
        "SSE, RMSE in mm; in ±2 pul: runs ending within ±2 encoder pulses ({band_mm:.2} mm); \
         wheels ±2: runs whose every wheel's measured error ends within ±2 pulses; worst: largest \
         SSE. Replay the worst run:"
    );
    for s in &summary {
        if let Some(run) = s.worst_run {
            let _ = writeln!(o, "  {}", replay_line(&a.source, &spec, run, s.scheme)?);
        }
    }
    for f in t.failures.iter().take(5) {
        let _ = writeln!(o, "failed: run {} {}: {}", f.run, f.scheme, f.reason);
    }
    if t.failures.len() > 5 {
        let _ = writeln!(o, "failed: ... {} more", t.failures.len() - 5);
    }
    if let Some(p) = &a.out {
        let _ = writeln!(
            o,
            "rows: {} ({} runs × {} schemes)",
            p.display(),
            runs,
            spec.schemes.len()
        );
    }
    Ok(())
}
