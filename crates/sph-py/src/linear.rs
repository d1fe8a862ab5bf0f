//! The nominal linear loop of the paper's Fig. 5/6 (`sph_design::linear`,
//! plant integrated exactly) and the robustness functions Φ (eq. 25) and Δ
//! (eq. 24) of `sph_design::robustness`, vectorised over numpy arrays.

use numpy::{AllowTypeChange, Complex64, IntoPyArray, PyArrayDyn, PyArrayLikeDyn};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sph_design::linear::{simulate_scheme, Disturbance, LinearConfig};
use sph_design::robustness;

use crate::controllers::Controller;
use crate::error::{core_err, param_err, BindError, IntoPy};
use crate::plant::Plant;

/// Names of the disturbance shapes, as Python spells them.
const DISTURBANCES: [&str; 4] = ["step", "ramp", "pulse", "none"];

/// The closed loop of the paper's Fig. 5/6: `controller` (a copy, reset)
/// against the linear `plant` `A/(s(s+B))·e^(−L·s)·(u + d)` integrated
/// exactly in continuous time (the delayed ZOH input switching mid-sample),
/// reference step `reference_rad` (rad) from t = 0, input disturbance from
/// `t_disturbance_s` (s): "step" of `amplitude` V, "ramp" of `amplitude`
/// V/s, "pulse" of `amplitude` V lasting `width_s` s, or "none". The
/// controller's own output limit applies (build it with a large
/// `output_limit_v` for the paper's unsaturated comparison).
///
/// Returns a dict: arrays `t_s`, `reference_rad`, `output_rad`, `command_v`,
/// `disturbance_v`, `disturbance_estimate_v` (one value per sample), and the
/// metrics `scheme`, `sse_rad`, `peak_error_rad`, `iae_rad_s`, `settling_s`
/// (None if not settled within `settling_band_rad`), `drift_rad_s`,
/// `settling_band_rad` (one count of the true plant's encoder, else of the
/// controller's model's; None without an encoder). The sampled loop's
/// stability is [`sampled_stability`]'s (`sph.LinearResult.stable`
/// computes it when first read).
#[pyfunction]
#[pyo3(signature = (controller, plant = None, t_end_s = 20.0, reference_rad = std::f64::consts::PI, disturbance = "step".to_string(), amplitude = 2.0, t_disturbance_s = 2.0, width_s = None, substeps = 25, **kwargs), text_signature = "(controller, plant=None, t_end_s=20.0, reference_rad=3.141592653589793, disturbance='step', amplitude=2.0, t_disturbance_s=2.0, width_s=None, substeps=25)")]
#[allow(clippy::too_many_arguments)]
pub fn simulate_linear<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = crate::controllers::arg::controller)] controller: PyRef<'py, Controller>,
    #[pyo3(from_py_with = crate::plant::arg::opt_plant)] plant: Option<Plant>,
    #[pyo3(from_py_with = crate::util::arg::float::t_end_s)] t_end_s: f64,
    #[pyo3(from_py_with = crate::util::arg::float::reference_rad)] reference_rad: f64,
    #[pyo3(from_py_with = crate::util::arg::text::disturbance)] disturbance: String,
    #[pyo3(from_py_with = crate::util::arg::float::amplitude)] amplitude: f64,
    #[pyo3(from_py_with = crate::util::arg::float::t_disturbance_s)] t_disturbance_s: f64,
    #[pyo3(from_py_with = crate::util::arg::opt_float::width_s)] width_s: Option<f64>,
    #[pyo3(from_py_with = crate::util::arg::int::substeps)] substeps: i64,
    kwargs: Option<&Bound<'_, pyo3::types::PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    crate::error::fn_keywords("simulate_linear", kwargs)?;
    let substeps = usize::try_from(substeps).map_err(|_| {
        param_err(
            "substeps",
            sph_core::Reason::OutOfRange.as_str(),
            substeps as f64,
            format!("substeps = {substeps} is out of range (1..=10000)"),
        )
    })?;
    let (model, ts) = controller.model_ts()?;
    let d = match disturbance.as_str() {
        "step" => Disturbance::Step {
            amplitude_v: amplitude,
        },
        "ramp" => Disturbance::Ramp {
            slope_v_per_s: amplitude,
        },
        "pulse" => Disturbance::Pulse {
            amplitude_v: amplitude,
            width_s: width_s.ok_or_else(|| {
                param_err(
                    "width_s",
                    "is required",
                    f64::NAN,
                    "disturbance=\"pulse\" needs width_s (s)".to_string(),
                )
            })?,
        },
        "none" => Disturbance::None,
        _ => {
            return Err(param_err(
                "disturbance",
                "is not a known shape",
                disturbance.as_str(),
                format!(
                    "disturbance = {disturbance:?} is not one of {}",
                    DISTURBANCES.map(|n| format!("{n:?}")).join(", ")
                ),
            ))
        }
    };
    // The simulator reads only the sample time from its `controller` field.
    let mut smith = sph_core::SmithConfig::paper_exact();
    smith.model = model;
    smith.ts_s = ts;
    let cfg = LinearConfig {
        plant: plant.map_or(model, |p| p.inner),
        controller: smith,
        reference_rad,
        disturbance: d,
        disturbance_time_s: t_disturbance_s,
        duration_s: t_end_s,
        substeps,
    };
    let mut scheme = *controller.scheme();
    let has_estimate = scheme.has_disturbance_estimate();
    sph_core::Scheme::reset(&mut scheme);
    drop(controller);
    let run = py
        .detach(move || simulate_scheme(scheme, &cfg))
        .py_renamed(&[
            ("duration_s", "t_end_s"),
            ("disturbance_time_s", "t_disturbance_s"),
            ("amplitude_v", "amplitude"),
            ("slope_v_per_s", "amplitude"),
        ])?;
    let out = PyDict::new(py);
    out.set_item("t_s", run.t_s.into_pyarray(py))?;
    out.set_item("reference_rad", run.reference_rad.into_pyarray(py))?;
    out.set_item("output_rad", run.output_rad.into_pyarray(py))?;
    out.set_item("command_v", run.command_v.into_pyarray(py))?;
    out.set_item("disturbance_v", run.disturbance_v.into_pyarray(py))?;
    let mut estimate = run.disturbance_estimate_v;
    if !has_estimate {
        // A scheme without an estimate (SP): NaN, not a flat 0 V.
        estimate.fill(f64::NAN);
    }
    out.set_item("disturbance_estimate_v", estimate.into_pyarray(py))?;
    let m = run.metrics;
    out.set_item("scheme", m.scheme)?;
    out.set_item("sse_rad", m.sse_rad)?;
    out.set_item("peak_error_rad", m.peak_error_rad)?;
    out.set_item("iae_rad_s", m.iae_rad_s)?;
    out.set_item("settling_s", m.settling_s)?;
    out.set_item("drift_rad_s", m.drift_rad_s)?;
    out.set_item("settling_band_rad", m.settling_band_rad)?;
    Ok(out)
}

/// The sampled loop's stability: `(spectral_radius, stable)`, the largest
/// closed-loop pole |z| of `controller` (a copy, reset) at its ts on
/// `plant` (default: its model), from the loop's 1-V pulse response
/// (Ho–Kalman realisation; sph_design::robustness::discrete_stability_of),
/// and `spectral_radius < 1`. The scheme's own output limit applies.
#[pyfunction]
#[pyo3(signature = (controller, plant = None))]
pub fn sampled_stability(
    py: Python<'_>,
    #[pyo3(from_py_with = crate::controllers::arg::controller)] controller: PyRef<'_, Controller>,
    #[pyo3(from_py_with = crate::plant::arg::opt_plant)] plant: Option<Plant>,
) -> PyResult<(f64, bool)> {
    let (model, ts) = controller.model_ts()?;
    let mut scheme = *controller.scheme();
    sph_core::Scheme::reset(&mut scheme);
    drop(controller);
    let plant = plant.map_or(model, |p| p.inner);
    let s = py
        .detach(move || {
            let name = sph_core::Scheme::name(&scheme);
            robustness::discrete_stability_of(name, scheme, ts, &plant)
        })
        .py()?;
    Ok((s.spectral_radius, s.stable))
}

/// The error of a design the robustness functions cannot rebuild.
fn design_err(controller: &Controller, e: sph_core::Error) -> PyErr {
    let what = match e.param {
        "gains" => "the PID gains",
        "compensator" => "the sliding-mode or inner-PD parameters",
        _ => return core_err(e),
    };
    BindError::value(format!(
        "{}: {what} differ from the default tuning, which is the only one \
         sph-design's robustness functions rebuild for this scheme",
        sph_core::Scheme::name(controller.scheme())
    ))
    .into()
}

/// The robustness of `controller`'s design against the true plant
/// `true_plant`: `min_margin` = min Φ(ω)/|Δ(jω)| over a log grid of
/// `points` frequencies from `omega_min_rad_s` to `omega_max_rad_s` (> 1:
/// eq. 23 holds on the grid), `omega_at_min_rad_s`, the curves
/// `omega_rad_s`, `phi`, `delta_abs`; beside it the sampled loop's
/// `spectral_radius` (largest closed-loop |z| of the controller at ts on
/// `true_plant`, no output limit) and `stable`, and `nyquist_rad_s` = π/ts.
/// Φ is the continuous-time loop's and the grid runs past Nyquist: the
/// spectral radius is the sampled loop's verdict.
#[pyfunction]
#[pyo3(signature = (controller, true_plant, *, omega_min_rad_s = 0.01, omega_max_rad_s = 1000.0, points = 4001, **kwargs), text_signature = "(controller, true_plant, *, omega_min_rad_s=0.01, omega_max_rad_s=1000.0, points=4001)")]
pub fn margin<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = crate::controllers::arg::controller)] controller: PyRef<'py, Controller>,
    #[pyo3(from_py_with = crate::plant::arg::true_plant)] true_plant: Plant,
    #[pyo3(from_py_with = crate::util::arg::float::omega_min_rad_s)] omega_min_rad_s: f64,
    #[pyo3(from_py_with = crate::util::arg::float::omega_max_rad_s)] omega_max_rad_s: f64,
    #[pyo3(from_py_with = crate::util::arg::int::points)] points: i64,
    kwargs: Option<&Bound<'_, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    crate::error::fn_keywords("margin", kwargs)?;
    let grid = robustness::FrequencyGrid {
        min_rad_s: omega_min_rad_s,
        max_rad_s: omega_max_rad_s,
        points: usize::try_from(points).unwrap_or(0),
    };
    let scheme = *controller.scheme();
    let m = py
        .detach(move || robustness::margin_against(&scheme, &true_plant.inner, &grid))
        .map_err(|e| match e.param {
            "gains" | "compensator" => design_err(&controller, e),
            _ => crate::error::core_arg_err(
                e,
                &[
                    ("min_rad_s", "omega_min_rad_s"),
                    ("max_rad_s", "omega_max_rad_s"),
                ],
            )
            .into(),
        })?;
    let out = PyDict::new(py);
    out.set_item("scheme", &m.curve.scheme)?;
    out.set_item("min_margin", m.curve.min_margin)?;
    out.set_item("omega_at_min_rad_s", m.curve.omega_at_min_rad_s)?;
    out.set_item("spectral_radius", m.spectral_radius)?;
    out.set_item("stable", m.stable)?;
    out.set_item("nyquist_rad_s", m.nyquist_rad_s)?;
    out.set_item("omega_rad_s", m.curve.omega_rad_s.into_pyarray(py))?;
    out.set_item("phi", m.curve.phi.into_pyarray(py))?;
    out.set_item("delta_abs", m.curve.delta_abs.into_pyarray(py))?;
    Ok(out)
}

/// Copies an array argument of any shape, refusing non-finite entries.
fn omegas(
    omega: &PyArrayLikeDyn<'_, f64, AllowTypeChange>,
) -> PyResult<numpy::ndarray::ArrayD<f64>> {
    let a = omega.as_array().to_owned();
    if let Some(x) = a.iter().find(|x| !x.is_finite()) {
        return Err(param_err(
            "omega",
            sph_core::Reason::NotFinite.as_str(),
            *x,
            format!("omega contains {x}: every frequency must be finite (rad/s)"),
        ));
    }
    if let Some(x) = a.iter().find(|x| **x < 0.0) {
        return Err(param_err(
            "omega",
            sph_core::Reason::Negative.as_str(),
            *x,
            format!("omega contains {x}: every frequency must be >= 0 (rad/s)"),
        ));
    }
    Ok(a)
}

/// Φ(ω) of eq. 25 (SP-H; each scheme's counterpart, see sph_design::robustness)
/// for the design of `controller`, at every frequency of `omega` (rad/s, any
/// shape; a scalar gives a 0-d array). The loop is robustly stable against
/// a mismatch Δ if Φ(ω) > |Δ(jω)| for every ω (eq. 23).
#[pyfunction]
pub fn phi<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = crate::controllers::arg::controller)] controller: PyRef<'py, Controller>,
    #[pyo3(from_py_with = crate::util::arg::omega)] omega: PyArrayLikeDyn<
        'py,
        f64,
        AllowTypeChange,
    >,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let (name, cfg) =
        robustness::design_of(controller.scheme()).map_err(|e| design_err(&controller, e))?;
    let w = omegas(&omega)?;
    let out = py.detach(move || {
        let mut out = w.clone();
        for (o, &x) in out.iter_mut().zip(w.iter()) {
            *o = robustness::phi(name, &cfg, x)?;
        }
        Ok::<_, sph_core::Error>(out)
    });
    Ok(out
        .py_renamed(&[("omega_rad_s", "omega")])?
        .into_pyarray(py))
}

/// Δ(jω) of eq. 24, the relative mismatch of the true `plant` against the
/// `model` inside the predictor, at every frequency of `omega` (rad/s, any
/// shape): complex values.
#[pyfunction]
pub fn delta<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = crate::plant::arg::plant)] plant: Plant,
    #[pyo3(from_py_with = crate::plant::arg::model)] model: Plant,
    #[pyo3(from_py_with = crate::util::arg::omega)] omega: PyArrayLikeDyn<
        'py,
        f64,
        AllowTypeChange,
    >,
) -> PyResult<Bound<'py, PyArrayDyn<Complex64>>> {
    let w = omegas(&omega)?;
    let (p, m) = (plant.inner, model.inner);
    Ok(w.mapv(|x| robustness::delta(&m, &p, x)).into_pyarray(py))
}

/// The plant with inertia `factor`·J0 (A and B divided by `factor`), same
/// delay: Fig. 7's mismatch is `inertia_mismatch(Plant.paper(), 4.0)`.
#[pyfunction]
pub fn inertia_mismatch(
    #[pyo3(from_py_with = crate::plant::arg::model)] model: Plant,
    #[pyo3(from_py_with = crate::util::arg::float::factor)] factor: f64,
) -> PyResult<Plant> {
    Ok(Plant::from_core(
        robustness::inertia_mismatch(&model.inner, factor).py()?,
    ))
}

/// The comparison schemes' designs under `tuning`, as `sph-sim paper
/// fig5|fig6 --tuning` sets them (docs/comparison.md): "matched" (each
/// comparison scheme's free parameter set so that its min Φ/|Δ| against
/// the plant with inertia `inertia_factor`·J0 equals SP-H's within 0.5 %)
/// or "lambda" (every filter time constant λ = 50 ms). Designed from
/// `plant` (default: Table 1) at sample time `ts` (s) with the paper's
/// rules and the 8.7 V limit.
///
/// Returns one dict per scheme of `schemes` (default: the six of Fig. 5/6):
/// `scheme`, `free_parameter` (the constructor keyword that takes the
/// value: "lam" for SPH, "t0_s" for SPIMPACT, "filter_s" for SPF,
/// "compensator_kd" for DSMCIS; None for SP and SP-PID), `free_value`,
/// `min_margin` (min Φ/|Δ|), `omega_at_min_rad_s`,
/// `sampled_spectral_radius` (< 1: the sampled loop is stable on the
/// mismatched plant), `noise_gain_v_per_rad` (peak gain from measurement
/// noise to command of the nominal sampled loop), `noise_rms_v` (RMS
/// command from ±½-pulse quantisation noise) and `roots`: every value of the
/// free parameter that matches SP-H's margin, each a dict with
/// `free_value`, `branch` ("rising"/"falling"), `min_margin`, `sse_rad`,
/// `peak_rad`, `iae_rad_s` (Fig. 5), `noise_gain_v_per_rad`, `noise_rms_v`
/// and `spectral_radius`; "matched" uses the root with the lowest noise
/// gain.
#[pyfunction]
#[pyo3(signature = (tuning = "matched".to_string(), inertia_factor = 4.0, plant = None, ts = 0.025, schemes = None, **kwargs), text_signature = "(tuning='matched', inertia_factor=4.0, plant=None, ts=0.025, schemes=None)")]
pub fn tuned_designs<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = crate::util::arg::text::tuning)] tuning: String,
    #[pyo3(from_py_with = crate::util::arg::float::inertia_factor)] inertia_factor: f64,
    #[pyo3(from_py_with = crate::plant::arg::opt_plant)] plant: Option<Plant>,
    #[pyo3(from_py_with = crate::util::arg::float::ts)] ts: f64,
    #[pyo3(from_py_with = crate::util::arg::opt_names::schemes)] schemes: Option<Vec<String>>,
    kwargs: Option<&Bound<'_, pyo3::types::PyDict>>,
) -> PyResult<Bound<'py, PyAny>> {
    crate::error::fn_keywords("tuned_designs", kwargs)?;
    let tuning: robustness::Tuning = tuning.parse().map_err(|_| {
        let names: Vec<String> = robustness::Tuning::NAMES
            .iter()
            .map(|n| format!("{n:?}"))
            .collect();
        param_err(
            "tuning",
            "is not a known tuning",
            tuning.as_str(),
            format!("tuning = {tuning:?} is not one of {}", names.join(", ")),
        )
    })?;
    let model = plant.map_or_else(sph_core::Plant::paper, |p| p.inner);
    let mut cfg = sph_core::SmithConfig::exact(model, ts).py()?;
    cfg.output_limit_v = sph_core::PAPER_SATURATION_V;
    let names: Vec<String> = schemes.unwrap_or_else(|| {
        sph_design::linear::PAPER_SCHEMES
            .iter()
            .map(|s| s.to_string())
            .collect()
    });
    for n in &names {
        if !sph_design::linear::PAPER_SCHEMES.contains(&n.as_str()) {
            return Err(param_err(
                "schemes",
                "is not a scheme of the comparison",
                f64::NAN,
                format!(
                    "schemes: {n:?} is not one of {}",
                    sph_design::linear::PAPER_SCHEMES.join(", ")
                ),
            ));
        }
    }
    let mut designs = py
        .detach(move || {
            let refs: Vec<&str> = names.iter().map(String::as_str).collect();
            robustness::tuned_designs(&refs, &cfg, tuning, inertia_factor)
        })
        .py()?;
    // The free parameter as the constructor's keyword (SP-H's λ is `lam`).
    for d in &mut designs {
        if let Some(p) = &mut d.free_parameter {
            *p = crate::error::python_name(p).to_string();
        }
    }
    crate::json::to_py(py, &designs)
}
