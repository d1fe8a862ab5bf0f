//! State-space realisations for python-control and scipy (`Controller` and
//! `Plant` `.state_space()`, `.to_control()`, `.to_scipy()`): the matrices
//! come from `sph_design::realise`; `sph._control` wraps them.

use nalgebra::DMatrix;
use numpy::{IntoPyArray, PyArray2};
use pyo3::prelude::*;
use sph_design::realise::{self, StateSpace, MAX_PADE_ORDER};

use crate::error::{param_err, IntoPy};

/// `(A, B, C, D, ts)` as numpy arrays (`ts` None: continuous time).
pub(crate) type Matrices<'py> = (
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray2<f64>>,
    Option<f64>,
);

/// One matrix as a C-ordered numpy array of its shape.
fn array<'py>(py: Python<'py>, m: &DMatrix<f64>) -> PyResult<Bound<'py, PyArray2<f64>>> {
    // nalgebra stores column-major: the transpose's storage is row-major.
    let rows: Vec<f64> = m.transpose().as_slice().to_vec();
    let flat = numpy::ndarray::Array2::from_shape_vec((m.nrows(), m.ncols()), rows)
        .map_err(|e| crate::error::BindError::value(e.to_string()))?;
    Ok(flat.into_pyarray(py))
}

/// The realisation as numpy arrays.
pub(crate) fn matrices<'py>(py: Python<'py>, ss: &StateSpace) -> PyResult<Matrices<'py>> {
    Ok((
        array(py, &ss.a)?,
        array(py, &ss.b)?,
        array(py, &ss.c)?,
        array(py, &ss.d)?,
        ss.ts_s,
    ))
}

/// A scheme's linear part at `ts_s` (see `sph_design::realise`).
pub(crate) fn scheme<'py>(
    py: Python<'py>,
    scheme: crate::controllers::inner::Inner,
    ts_s: f64,
) -> PyResult<Matrices<'py>> {
    let ss = py
        .detach(move || realise::scheme_realisation(&scheme, ts_s))
        .py()?;
    matrices(py, &ss)
}

/// The plant: sampled exactly at `ts_s`, or continuous with a Padé delay
/// of `pade_order`.
pub(crate) fn plant<'py>(
    py: Python<'py>,
    plant: &sph_core::Plant,
    ts_s: Option<f64>,
    pade_order: i64,
) -> PyResult<Matrices<'py>> {
    let ss = match ts_s {
        Some(ts) => realise::sampled_plant(plant, ts).py()?,
        None => {
            let order = usize::try_from(pade_order)
                .ok()
                .filter(|n| *n <= MAX_PADE_ORDER)
                .ok_or_else(|| {
                    param_err(
                        "pade_order",
                        sph_core::Reason::OutOfRange.as_str(),
                        pade_order as f64,
                        format!("pade_order = {pade_order} is out of range (0..={MAX_PADE_ORDER})"),
                    )
                })?;
            realise::continuous_plant(plant, order).py()?
        }
    };
    matrices(py, &ss)
}

/// Calls `sph._control.<func>(*args)`: the Python side that wraps the
/// matrices in python-control or scipy objects.
pub(crate) fn wrap<'py>(
    py: Python<'py>,
    func: &str,
    args: Bound<'py, pyo3::types::PyTuple>,
) -> PyResult<Bound<'py, PyAny>> {
    py.import("sph._control")?.getattr(func)?.call1(args)
}
