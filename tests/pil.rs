//! Processor-in-the-loop: the PIL image (`examples/firmware`, binary
//! `sph-firmware-pil`) under QEMU drives the simulated robot and gives the
//! same bits as the board's `f32` twin on the host (`--controller
//! host-f32`), every signal of every sample; the twin stays close to the
//! simulator's `f64` controller; a missing or wrong image is a clear error.

use std::path::PathBuf;
use std::process::Command;
use std::sync::OnceLock;

use sph_sim::pil::ControllerKind;
use sph_sim::{simulate_with, Scenario};
use sph_tests::{refused, repo};

/// Builds the PIL image once (release, as `sph-sim` expects it) and
/// returns its path; `None` (the test is skipped, and says so) without
/// `qemu-system-arm`.
fn image() -> Option<&'static PathBuf> {
    static IMAGE: OnceLock<Option<PathBuf>> = OnceLock::new();
    IMAGE
        .get_or_init(|| {
            if Command::new("qemu-system-arm")
                .arg("--version")
                .output()
                .is_err()
            {
                eprintln!("qemu-system-arm not installed: PIL tests skipped");
                return None;
            }
            let dir = repo("examples/firmware");
            let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
            let out = Command::new(cargo)
                .current_dir(&dir)
                .args([
                    "build",
                    "--locked",
                    "--release",
                    "--bin",
                    "sph-firmware-pil",
                ])
                .output()
                .expect("run cargo");
            assert!(
                out.status.success(),
                "build of sph-firmware-pil: {}",
                String::from_utf8_lossy(&out.stderr)
            );
            let p = PathBuf::from(sph_sim::pil::DEFAULT_IMAGE);
            assert!(p.is_file(), "{} not built", p.display());
            Some(p)
        })
        .as_ref()
}

#[test]
fn the_image_under_qemu_gives_the_board_twins_bits_on_the_paper_run() {
    if image().is_none() {
        return;
    }
    let s = Scenario::paper();
    let qemu = simulate_with(&s, None, ControllerKind::Qemu).unwrap();
    let twin = simulate_with(&s, None, ControllerKind::HostF32).unwrap();
    assert_eq!(qemu.series.len(), 541);
    // Every signal of every sample, and every metric, bit for bit.
    assert_eq!(qemu.series, twin.series);
    assert_eq!(format!("{:?}", qemu.metrics), format!("{:?}", twin.metrics));
    // The f32 board controller is not the f64 one, but it runs the same
    // design: the travel error stays within a pulse (0.80 mm) of it.
    let host = simulate_with(&s, None, ControllerKind::Host).unwrap();
    assert!((host.metrics.rmse_mm - twin.metrics.rmse_mm).abs() < 0.8);
    assert!((host.metrics.max_error_mm - twin.metrics.max_error_mm).abs() < 0.8);
}

#[test]
fn a_missing_or_foreign_image_is_an_error_naming_the_cause() {
    let (_, err) = refused_with_image("/nonexistent/sph-firmware-pil");
    assert!(
        err.contains("controller") && err.contains("not found"),
        "{err}"
    );
    if image().is_none() {
        return;
    }
    // An image that is not the PIL image exits at once: no start-up line.
    let dir = repo("examples/firmware");
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let out = Command::new(cargo)
        .current_dir(&dir)
        .args([
            "build",
            "--locked",
            "--release",
            "--bin",
            "sph-firmware-baseline",
        ])
        .output()
        .expect("run cargo");
    assert!(out.status.success());
    let baseline = dir.join("target/thumbv7em-none-eabihf/release/sph-firmware-baseline");
    let (_, err) = refused_with_image(baseline.to_str().unwrap());
    assert!(
        err.contains("start-up line") && err.contains("QEMU exited"),
        "{err}"
    );
    // An unknown controller names the flag.
    let (_, err) = refused(&["run", "paper", "--controller", "fpga"]);
    assert!(
        err.contains("--controller") && err.contains("fpga"),
        "{err}"
    );
}

fn refused_with_image(image: &str) -> (Option<i32>, String) {
    let out = sph_tests::sph_sim()
        .env("SPH_PIL_IMAGE", image)
        .args(["run", "paper", "--controller", "qemu"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn the_image_under_qemu_gives_the_board_twins_bits_on_envelope_draws() {
    if image().is_none() {
        return;
    }
    // Two draws of the shipped envelope (seed 0): slope, payload, motor and
    // delay spreads, travel and heading all drawn; the controller's record
    // is the scenario's design, which the draws leave unchanged.
    let spec = sph_sim::envelope::EnvelopeSpec::new(Scenario::paper(), 2);
    for (heading_deg, run) in [(45.0, 0), (225.0, 1)] {
        let s = spec.scenario(heading_deg, run).unwrap();
        let qemu = simulate_with(&s, Some(sph_sim::SchemeName::SpH), ControllerKind::Qemu)
            .unwrap_or_else(|e| panic!("draw {heading_deg}/{run}: {e}"));
        let twin =
            simulate_with(&s, Some(sph_sim::SchemeName::SpH), ControllerKind::HostF32).unwrap();
        assert_eq!(qemu.series, twin.series, "draw {heading_deg}/{run}");
        assert_eq!(format!("{:?}", qemu.metrics), format!("{:?}", twin.metrics));
    }
}
