//! `sph.discretise`: the exact ZOH discretisation of `A/(s(s+B))·e^(−Ls)`
//! with a fractional delay (modified z-transform), and H(z)'s coefficients.

use numpy::ndarray::{arr1, arr2};
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;

use crate::error::IntoPy;
use crate::plant::Plant;

/// The exact discrete model of `A/(s(s+B))·e^(−L·s)` at sample time ts,
/// states x = (θ rad, ω rad/s), input u in V:
///
/// `x[k+1] = phi·x[k] + gamma_a·u[k−whole] + gamma_b·u[k−whole−1]`
///
/// with `L = (whole + frac)·ts`. Without delay `gamma_a = gamma` and
/// `gamma_b = 0`; `(phi, gamma)` is the plain ZOH pair (as
/// `scipy.signal.cont2discrete(..., method="zoh")` gives). An exact multiple
/// `L = n·ts` (n >= 1) is stored as `whole = n−1, frac = 1`.
#[pyclass(frozen, module = "sph._sph")]
#[derive(Debug, Clone, Copy)]
pub struct DiscreteModel {
    inner: sph_core::DiscreteModel,
}

#[pymethods]
impl DiscreteModel {
    /// The plant that was discretised.
    #[getter]
    fn plant(&self) -> Plant {
        Plant::from_core(self.inner.plant)
    }

    /// Sample time, s.
    #[getter]
    fn ts(&self) -> f64 {
        self.inner.ts_s
    }

    /// Whole samples of delay n.
    #[getter]
    fn whole(&self) -> usize {
        self.inner.split.whole
    }

    /// Fraction of a sample φ in [0, 1].
    #[getter]
    fn frac(&self) -> f64 {
        self.inner.split.frac
    }

    /// ⌈L/ts⌉: past inputs the delay line must hold.
    #[getter]
    fn samples(&self) -> usize {
        self.inner.split.samples()
    }

    /// The delay the discrete model implements, s.
    #[getter]
    fn delay_s(&self) -> f64 {
        self.inner.delay_s()
    }

    /// State matrix Φ(ts), 2×2.
    #[getter]
    fn phi<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let f = &self.inner.full;
        arr2(&[[1.0, f.phi12], [0.0, f.phi22]]).into_pyarray(py)
    }

    /// Input vector Γ(ts) of the undelayed model, rad/V and rad/(V·s).
    #[getter]
    fn gamma<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let f = &self.inner.full;
        arr1(&[f.gamma_theta, f.gamma_omega]).into_pyarray(py)
    }

    /// Weights of u[k−whole]: Γ((1−φ)·ts).
    #[getter]
    fn gamma_a<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let (t, w) = self.inner.gamma_a;
        arr1(&[t, w]).into_pyarray(py)
    }

    /// Weights of u[k−whole−1]: Φ((1−φ)·ts)·Γ(φ·ts).
    #[getter]
    fn gamma_b<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let (t, w) = self.inner.gamma_b;
        arr1(&[t, w]).into_pyarray(py)
    }

    fn __repr__(&self) -> String {
        let m = &self.inner;
        format!(
            "DiscreteModel(plant=Plant(a={:?}, b={:?}, delay_s={:?}), ts={:?}, whole={}, frac={:?})",
            m.plant.a, m.plant.b, m.plant.delay_s, m.ts_s, m.split.whole, m.split.frac
        )
    }
}

/// The exact ZOH discretisation of `plant` (its delay included, fractional
/// part by the modified z-transform) at sample time `ts` (s).
#[pyfunction]
#[pyo3(signature = (plant, ts = 0.025))]
pub fn discretise(
    #[pyo3(from_py_with = crate::plant::arg::plant)] plant: Plant,
    #[pyo3(from_py_with = crate::util::arg::float::ts)] ts: f64,
) -> PyResult<DiscreteModel> {
    Ok(DiscreteModel {
        inner: sph_core::DiscreteModel::new(plant.inner, ts).py()?,
    })
}

/// The coefficients `(a, b)` of `h[k] = a·h[k−1] + b·Δm[k]`, the discrete
/// `H(s) = k·s/(1 + λs)` at sample time `ts` (s): `k` in V·s/rad, `lam` (λ)
/// in s, `method` "tustin" (default), "backward-euler" or "matched-pole".
/// Every method keeps `H(1) = 0` and `dH/dz(1) = k/ts`.
#[pyfunction]
#[pyo3(signature = (k, lam = 0.05, ts = 0.025, method = "tustin".to_string(), **kwargs), text_signature = "(k, lam=0.05, ts=0.025, method='tustin')")]
pub fn h_coefficients(
    #[pyo3(from_py_with = crate::util::arg::float::k)] k: f64,
    #[pyo3(from_py_with = crate::util::arg::float::lam)] lam: f64,
    #[pyo3(from_py_with = crate::util::arg::float::ts)] ts: f64,
    #[pyo3(from_py_with = crate::util::arg::text::method)] method: String,
    kwargs: Option<&Bound<'_, pyo3::types::PyDict>>,
) -> PyResult<(f64, f64)> {
    crate::error::fn_keywords("h_coefficients", kwargs)?;
    let design = sph_core::HDesign {
        k,
        lambda_s: lam,
        method: crate::controllers::h_method_from(&method)?,
    };
    let f = sph_core::HFilter::<f64>::new(design, ts).py()?;
    Ok(f.coefficients())
}
