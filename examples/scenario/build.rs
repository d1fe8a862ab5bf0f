//! Build-time controller: the coefficient record the firmware's controller is
//! built from, as Rust `const`s (`CONTROLLER_SPH`, `CONTROLLER_DRIVE`,
//! `CONTROLLER_DELAY_SAMPLES`, `CONTROLLER_TS_S`). With
//! `SPH_CONTROLLER_COEFFS` set to a file that `sph-sim export CONFIG.toml
//! --rust --out FILE.rs` wrote (e.g. for the configuration `sph-sim identify
//! LOG.mcap --write-config ctl.toml` wrote), that record; unset, the
//! committed `src/controller_coeffs.rs` (the paper's Table 1 controller, the
//! same export of the paper's design). The record is copied into `OUT_DIR`
//! and included by `src/lib.rs`.

use std::path::PathBuf;

fn main() {
    println!("cargo:rerun-if-env-changed=SPH_CONTROLLER_COEFFS");
    println!("cargo:rerun-if-changed=build.rs");
    let src = match std::env::var("SPH_CONTROLLER_COEFFS") {
        Ok(path) => PathBuf::from(path),
        Err(_) => PathBuf::from("src/controller_coeffs.rs"),
    };
    println!("cargo:rerun-if-changed={}", src.display());
    let text = std::fs::read_to_string(&src).unwrap_or_else(|e| {
        eprintln!("SPH_CONTROLLER_COEFFS={}: {e}", src.display());
        std::process::exit(1);
    });
    let out = PathBuf::from(std::env::var("OUT_DIR").unwrap_or_else(|_| ".".into()))
        .join("controller_coeffs.rs");
    if let Err(e) = std::fs::write(&out, text) {
        eprintln!("{}: {e}", out.display());
        std::process::exit(1);
    }
}
