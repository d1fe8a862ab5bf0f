//! The motor of `examples/template/motor.toml` (A = 500, B = 8, L = 0.12 s,
//! Ts = 25 ms, ±12 V, 1,024 counts) end to end: `sph-sim run` and
//! `export --rust|--c` accept the motor-only file, the records they print
//! are the committed ones of the template and the C example, and the
//! template's record, built on the host with sph-core as the target has
//! it, is the controller the scenario designs (the scenario's own keys:
//! crates/sph-sim/tests/motor_config.rs).

use sph_sim::Scenario;
use sph_tests::{read_repo, repo, stdout};

fn template_motor() -> Scenario {
    Scenario::from_path(&repo("examples/template/motor.toml")).unwrap()
}

#[test]
fn run_and_export_accept_a_motor_only_file() {
    let path = repo("examples/template/motor.toml").display().to_string();
    stdout(&["run", &path]);
    let rust = stdout(&["export", &path, "--rust"]);
    // 0.12 s / 25 ms = 4.8 samples: whole 4, a line of 5.
    let rpc = (std::f64::consts::TAU / 1024.0) as f32;
    for want in [
        "L0 = 0.12 s = (4 + 0.800000) samples".to_string(),
        "pub const CONTROLLER_DELAY_SAMPLES: usize = 5;".to_string(),
        format!("pub const CONTROLLER_RAD_PER_COUNT: f32 = {rpc:?};"),
        "whole: 4,".to_string(),
        "SP-H output limit ±11 V".to_string(),
        "limit_v: 12.0,".to_string(),
        "pub fn controller_drive() -> sph_core::Result<sph_core::Drive<f32>>".to_string(),
    ] {
        assert!(rust.contains(&want), "{want}\n{rust}");
    }
    let c = stdout(&["export", &path, "--c"]);
    for want in [
        "#define SPH_COEFFS_DELAY_SAMPLES 5u".to_string(),
        format!("#define SPH_COEFFS_RAD_PER_COUNT {rpc:?}f"),
        ".delay_whole = 4u,".to_string(),
        ".drive_limit_v = 12.0f,".to_string(),
        ".output_limit_v = 11.0f,".to_string(),
    ] {
        assert!(c.contains(&want), "{want}\n{c}");
    }
    // The committed records of the template and the C example are these.
    assert_eq!(
        read_repo("examples/template/src/controller_coeffs.rs"),
        rust
    );
    assert_eq!(read_repo("examples/c/motor_coeffs.h"), c);
}

// The template's record builds on the host, with sph-core as the target
// has it, and is the controller the scenario designs (same step, bit for
// bit, as SpH::new on the f64 design rounded to f32 coefficients).
mod template_record {
    include!("../examples/template/src/controller_coeffs.rs");
}

#[test]
fn the_template_record_is_the_scenario_design() {
    use sph_core::Scheme;
    let s = template_motor();
    let mut from_record = template_record::controller_sph::<8>().unwrap();
    let mut drive = template_record::controller_drive().unwrap();
    let design = sph_core::SpHCoeffs::<f32>::design(&s.smith_config().unwrap()).unwrap();
    let mut designed = sph_core::SpH::<f32, 8, ()>::from_coeffs(&design).unwrap();
    assert_eq!(from_record.coeffs(), design);
    let mut drive2 =
        sph_core::Drive::<f32>::from_coeffs(&template_record::CONTROLLER_DRIVE).unwrap();
    let rpc = template_record::CONTROLLER_RAD_PER_COUNT;
    for k in 0..200i64 {
        let target = if k < 100 { 4096 } else { -512 };
        let measured = k * 13 % 4096;
        let a = from_record.step_counts(target, 0.0, measured, rpc, &mut drive);
        let b = designed.step_counts(target, 0.0, measured, rpc, &mut drive2);
        assert_eq!(a.applied_v.to_bits(), b.applied_v.to_bits(), "step {k}");
    }
    assert_eq!(template_record::CONTROLLER_TS_S, 0.025);
}
