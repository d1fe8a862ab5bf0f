//! Host twin of `examples/firmware`: runs [`sph_scenario::run`] with the
//! same inputs and prints the same report on stdout, so `scripts/firmware`
//! can compare the two bit for bit. Lines starting with `#` are
//! platform-specific (type sizes) and are not compared.
//!
//! `sph-firmware-host` prints the report of `sph-firmware`;
//! `--four-motor` that of `sph-firmware-four-motor` (the four-motor robot);
//! `--quiet` leaves out the per-sample lines.

use std::io::Write as _;

fn main() -> std::process::ExitCode {
    let per_step = !std::env::args().any(|a| a == "--quiet");
    let mut out = String::new();
    let result = if std::env::args().any(|a| a == "--four-motor") {
        sph_scenario::four_motor::run(&mut out, per_step)
    } else {
        let r = sph_scenario::run(&mut out, per_step).map(|_| ());
        // Writing into a String cannot fail.
        let _ = sph_scenario::footprint::Footprint::measure().write(&mut out, "host");
        r
    };
    if let Err(e) = &result {
        out.push_str(&format!("scenario failed: {e:?}\n"));
    }
    if std::io::stdout().lock().write_all(out.as_bytes()).is_err() {
        return std::process::ExitCode::FAILURE;
    }
    if result.is_ok() {
        std::process::ExitCode::SUCCESS
    } else {
        std::process::ExitCode::FAILURE
    }
}
