//! The nominal linear loop of the paper's Fig. 5/6 (`sph_sim::linear`,
//! plant integrated exactly) and the robustness functions Φ (eq. 25) and Δ
//! (eq. 24) of `sph_sim::robustness`, vectorised over numpy arrays.

use numpy::{AllowTypeChange, Complex64, IntoPyArray, PyArrayDyn, PyArrayLikeDyn};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sph_sim::linear::{simulate_scheme, Disturbance, LinearConfig};
use sph_sim::robustness;

use crate::controllers::Controller;
use crate::error::{core_err, param_err, IntoPy};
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
/// (None if not settled within one pulse), `drift_rad_s`.
#[pyfunction]
#[pyo3(signature = (controller, plant = None, t_end_s = 20.0, reference_rad = std::f64::consts::PI, disturbance = "step", amplitude = 2.0, t_disturbance_s = 2.0, width_s = None, substeps = 25), text_signature = "(controller, plant=None, t_end_s=20.0, reference_rad=3.141592653589793, disturbance='step', amplitude=2.0, t_disturbance_s=2.0, width_s=None, substeps=25)")]
#[allow(clippy::too_many_arguments)]
pub fn simulate_linear<'py>(
    py: Python<'py>,
    controller: PyRef<'py, Controller>,
    plant: Option<PyRef<'py, Plant>>,
    #[pyo3(from_py_with = crate::util::float)] t_end_s: f64,
    #[pyo3(from_py_with = crate::util::float)] reference_rad: f64,
    disturbance: &str,
    #[pyo3(from_py_with = crate::util::float)] amplitude: f64,
    #[pyo3(from_py_with = crate::util::float)] t_disturbance_s: f64,
    #[pyo3(from_py_with = crate::util::opt_float)] width_s: Option<f64>,
    #[pyo3(from_py_with = crate::util::int)] substeps: i64,
) -> PyResult<Bound<'py, PyDict>> {
    let substeps = usize::try_from(substeps).map_err(|_| {
        param_err(
            "substeps",
            sph_core::Reason::OutOfRange.as_str(),
            substeps as f64,
            format!("substeps = {substeps} is out of range (1..=10000)"),
        )
    })?;
    let (model, ts) = controller.model_ts()?;
    let d = match disturbance {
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
                f64::NAN,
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
    out.set_item(
        "disturbance_estimate_v",
        run.disturbance_estimate_v.into_pyarray(py),
    )?;
    let m = run.metrics;
    out.set_item("scheme", m.scheme)?;
    out.set_item("sse_rad", m.sse_rad)?;
    out.set_item("peak_error_rad", m.peak_error_rad)?;
    out.set_item("iae_rad_s", m.iae_rad_s)?;
    out.set_item("settling_s", m.settling_s)?;
    out.set_item("drift_rad_s", m.drift_rad_s)?;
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
    Ok(a)
}

/// Φ(ω) of eq. 25 (SP-H; each scheme's counterpart, see sph_sim::robustness)
/// for the design of `controller`, at every frequency of `omega` (rad/s, any
/// shape; a scalar gives a 0-d array). The loop is robustly stable against
/// a mismatch Δ if Φ(ω) > |Δ(jω)| for every ω (eq. 23).
#[pyfunction]
pub fn phi<'py>(
    py: Python<'py>,
    controller: PyRef<'py, Controller>,
    #[pyo3(from_py_with = crate::util::array_dyn)] omega: PyArrayLikeDyn<'py, f64, AllowTypeChange>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let (name, cfg) = robustness::design_of(controller.scheme()).map_err(|e| {
        let what = match e.param {
            "gains" => "the PID gains",
            "compensator" => "the sliding-mode or inner-PD parameters",
            _ => return core_err(e),
        };
        PyValueError::new_err(format!(
            "{}: {what} differ from the default tuning, which is the only one \
             sph-sim's robustness functions rebuild for this scheme",
            sph_core::Scheme::name(controller.scheme())
        ))
    })?;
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
    plant: &Plant,
    model: &Plant,
    #[pyo3(from_py_with = crate::util::array_dyn)] omega: PyArrayLikeDyn<'py, f64, AllowTypeChange>,
) -> PyResult<Bound<'py, PyArrayDyn<Complex64>>> {
    let w = omegas(&omega)?;
    let (p, m) = (plant.inner, model.inner);
    Ok(w.mapv(|x| robustness::delta(&m, &p, x)).into_pyarray(py))
}

/// The plant with inertia `factor`·J0 (A and B divided by `factor`), same
/// delay: Fig. 7's mismatch is `inertia_mismatch(Plant.paper(), 4.0)`.
#[pyfunction]
pub fn inertia_mismatch(
    model: &Plant,
    #[pyo3(from_py_with = crate::util::float)] factor: f64,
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
/// value: "t0_s" for SPIMPACT, "filter_s" for SPF, "compensator_kd" for
/// DSMCIS; "lambda_s" for SP-H, whose keyword is `lam`; None for SP and
/// SP-PID), `free_value`, `min_margin` (min Φ/|Δ|), `omega_at_min_rad_s`,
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
#[pyo3(signature = (tuning = "matched", inertia_factor = 4.0, plant = None, ts = 0.025, schemes = None))]
pub fn tuned_designs<'py>(
    py: Python<'py>,
    tuning: &str,
    #[pyo3(from_py_with = crate::util::float)] inertia_factor: f64,
    plant: Option<PyRef<'py, Plant>>,
    #[pyo3(from_py_with = crate::util::float)] ts: f64,
    schemes: Option<Vec<String>>,
) -> PyResult<Bound<'py, PyAny>> {
    let tuning = match tuning {
        "matched" => robustness::Tuning::Matched,
        "lambda" => robustness::Tuning::Lambda,
        other => {
            return Err(param_err(
                "tuning",
                "is not a known tuning",
                f64::NAN,
                format!("tuning = {other:?} is not one of \"matched\", \"lambda\""),
            ))
        }
    };
    let model = plant.map_or_else(sph_core::Plant::paper, |p| p.inner);
    let mut cfg = sph_core::SmithConfig::exact(model, ts).py()?;
    cfg.output_limit_v = sph_core::PAPER_SATURATION_V;
    let names: Vec<String> = schemes.unwrap_or_else(|| {
        sph_sim::linear::PAPER_SCHEMES
            .iter()
            .map(|s| s.to_string())
            .collect()
    });
    for n in &names {
        if !sph_sim::linear::PAPER_SCHEMES.contains(&n.as_str()) {
            return Err(param_err(
                "schemes",
                "is not a scheme of the comparison",
                f64::NAN,
                format!(
                    "schemes: {n:?} is not one of {}",
                    sph_sim::linear::PAPER_SCHEMES.join(", ")
                ),
            ));
        }
    }
    let designs = py
        .detach(move || {
            let refs: Vec<&str> = names.iter().map(String::as_str).collect();
            robustness::tuned_designs(&refs, &cfg, tuning, inertia_factor)
        })
        .py()?;
    crate::sim::to_py(py, &designs)
}
