//! The bindings without maturin: an embedded interpreter builds the module
//! and drives it (proves `cargo test --workspace` links and runs pyo3).

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyModule};

#[test]
fn module_builds_and_steps_in_an_embedded_interpreter() {
    Python::initialize();
    Python::attach(|py| {
        let m = PyModule::new(py, "_sph").unwrap();
        _sph::sph_module(&m).unwrap();
        let g = PyDict::new(py);
        g.set_item("sph", &m).unwrap();
        py.run(
            cr#"
import math
p = sph.Plant.paper()
c = sph.SPH(p)
v = c.step(math.pi, 0.0)
assert abs(v - c.kp * math.pi) < 1e-12, v
assert abs(sph.SPH.paper().k - 0.01529) < 1e-5
try:
    sph.Plant(-1.0, b=1.0, delay_s=0.0)
except ValueError as e:
    assert isinstance(e, sph.ParameterError) and e.param == "a", e
else:
    raise AssertionError("no error")
try:
    sph.SPH(p).step(float("nan"), 0.0)
except ValueError as e:
    assert e.param == "reference_rad"
else:
    raise AssertionError("no error")
"#,
            Some(&g),
            None,
        )
        .unwrap();
    });
}
