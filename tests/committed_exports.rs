//! The committed exports (the firmware, board and scenario examples' Rust
//! records, the template's, the C example's and the C test's initialisers)
//! are what `sph_design::export` writes today: the paper's design, and the
//! template's and the C example's for `examples/template/motor.toml`.
//! `SPH_BLESS=1 cargo test -p sph-tests -- committed_exports` rewrites them.

use sph_design::export::{c_initialiser, rust_const, ExportDesign};
use sph_sim::Scenario;
use sph_tests::repo;

#[test]
fn committed_exports_are_current() {
    let d = ExportDesign::paper();
    let motor = Scenario::from_path(&repo("examples/template/motor.toml")).unwrap();
    let m = motor.export_design().unwrap();
    for (rel, text) in [
        (
            "examples/template/src/controller_coeffs.rs",
            rust_const(&m, "CONTROLLER").unwrap(),
        ),
        (
            "examples/c/motor_coeffs.h",
            c_initialiser(&m, "sph_coeffs").unwrap(),
        ),
        (
            "examples/scenario/src/controller_coeffs.rs",
            rust_const(&d, "CONTROLLER").unwrap(),
        ),
        (
            "examples/board-stm32f4/src/controller_coeffs.rs",
            rust_const(&d, "CONTROLLER").unwrap(),
        ),
        (
            "crates/sph-capi/tests/c/coeffs_paper.h",
            c_initialiser(&d, "sph_paper_coeffs").unwrap(),
        ),
    ] {
        let path = repo(rel);
        if std::env::var_os("SPH_BLESS").is_some() {
            std::fs::write(&path, &text).unwrap();
        }
        let committed = std::fs::read_to_string(&path).unwrap_or_default();
        assert!(
            committed == text,
            "{rel} is stale: run `SPH_BLESS=1 cargo test -p sph-tests -- committed_exports`"
        );
    }
}
