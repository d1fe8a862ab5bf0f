//! Coefficients for the target, computed here on the host: SP-H and its
//! drive as the plain records [`SpHCoeffs`] and [`DriveCoeffs`] (`f32`),
//! written as Rust `const`s ([`rust_const`]) or as a C initialiser of
//! `sph_sph_coeffs_t` ([`c_initialiser`], `crates/sph-capi/include/sph.h`:
//! its field names and the C API's delay-line builds come from sph-capi,
//! [`sph_capi::COEFFS_FIELDS`] and [`sph_capi::DELAY_LINE_BUILDS`]).
//! The target builds its controller from them with `SpH::from_coeffs` and
//! `Drive::from_coeffs` (`sph_sph_init_coeffs` in C): no `f64`, no
//! division, no libm there. Every number is written so that it reads back
//! to the same `f32` bits; the design values it came from are listed in
//! comments.
//!
//! Each record carries the delay line it needs (`*_DELAY_SAMPLES`), the
//! sample period and the encoder's `*_RAD_PER_COUNT`. The Rust record adds
//! two builders, `{prefix}_sph::<N>()` and `{prefix}_drive()` (lower case):
//! the first fails the *build* when `N` is below the samples the record
//! needs. Their compile-time forms, `{prefix}_sph_const::<N>()` and
//! `{prefix}_drive_const()` (`const fn`s), build a `static` or `const` controller
//! with the record checked when the firmware is compiled (no `Result`, no
//! `Option`).
//!
//! ```
//! // The committed export of the paper's design needs 3 samples.
//! include!(concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/scenario/src/controller_coeffs.rs"));
//! fn main() {
//!     let sph = controller_sph::<3>().unwrap();
//!     let drive = controller_drive().unwrap();
//!     assert_eq!(CONTROLLER_DELAY_SAMPLES, 3);
//!     # let _ = (sph, drive, CONTROLLER_TS_S, CONTROLLER_RAD_PER_COUNT);
//! }
//! ```
//!
//! ```compile_fail,E0080
//! include!(concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/scenario/src/controller_coeffs.rs"));
//! fn main() {
//!     // A 2-sample line cannot hold the record's 3: the build fails.
//!     let sph = controller_sph::<2>();
//!     # let _ = (sph, controller_drive(), CONTROLLER_TS_S, CONTROLLER_RAD_PER_COUNT);
//! }
//! ```

use std::fmt::Write as _;

use sph_capi::{CoeffValue, CoeffsC, DELAY_LINE_BUILDS, MAX_DELAY_LINE};
use sph_core::{
    DelaySplit, DriveCoeffs, Error, FrictionParams, Reason, Result, SmithConfig, SpH, SpHCoeffs,
};

/// What an export is made from: SP-H's design, its drive's friction
/// compensator (None: none) and saturation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExportDesign {
    /// SP-H's design (model, Ts, C(s), H(s), its own output limit).
    pub smith: SmithConfig,
    /// The drive's friction compensator (eq. 38), if any.
    pub friction: Option<FrictionParams>,
    /// The drive's saturation, V.
    pub drive_limit_v: f64,
    /// One encoder count at the motor shaft, rad (`2π/counts_per_turn`).
    pub rad_per_count: f64,
}

impl ExportDesign {
    /// The paper's design: `SmithConfig::paper_exact()`, eq. 38 with the
    /// `hold-load-pulse` rule (SP-H's, everywhere), ±8.7 V (the firmware
    /// example's controller).
    pub fn paper() -> Self {
        let smith = SmithConfig::paper_exact();
        ExportDesign {
            smith,
            friction: Some(FrictionParams::paper(sph_core::InBand::HoldLoadPulse)),
            drive_limit_v: smith.output_limit_v,
            rad_per_count: sph_core::Encoder::paper().rad_per_count(),
        }
    }

    /// The two records, and the past inputs the predictor reads (the
    /// smallest delay line that holds them).
    pub fn coeffs(&self) -> Result<(SpHCoeffs<f32>, DriveCoeffs<f32>, usize)> {
        let sph = SpHCoeffs::<f32>::design(&self.smith)?;
        let drive = DriveCoeffs::<f32>::design(self.friction, self.drive_limit_v)?;
        Ok((sph, drive, sph.frame.model.samples()))
    }

    /// The design values, one comment line each (without the comment marker).
    fn design_lines(&self) -> Result<Vec<String>> {
        let c = &self.smith;
        let split = DelaySplit::new(c.model.delay_s, c.ts_s)?;
        // The H design as SP-H implements it (k from the implemented delay).
        let h = SpH::<f64, 1024>::new(c)?.h_design();
        // An exact multiple is stored as (n − 1) + 1: print it as n.
        let samples = if split.frac == 0.0 || split.frac == 1.0 {
            format!("{} samples", split.samples())
        } else {
            format!("({} + {:.6}) samples", split.whole, split.frac)
        };
        let mut v = vec![
            format!(
                "model: A0 = {} rad/(V·s²), B0 = {} 1/s, L0 = {} s = {samples}",
                c.model.a, c.model.b, c.model.delay_s
            ),
            format!("sample time Ts = {} s", c.ts_s),
            format!(
                "C(s): Kp = {} V/rad, Kd = {} V·s/rad, Tf = {} s",
                c.gains.kp, c.gains.kd, c.gains.tf_s
            ),
            format!(
                "H(s) = k·s/(1 + λs): k = {} V·s/rad, λ = {} s, {}",
                h.k, h.lambda_s, h.method
            ),
            format!("SP-H output limit ±{} V", c.output_limit_v),
        ];
        v.push(match self.friction {
            Some(f) => format!(
                "drive: eq. 38 V_f^min = {} V, V_f^K = {} V, e_min = {} rad, in band: {}, kick models: {}, held after {} samples without an edge; saturation ±{} V",
                f.min_v, f.coulomb_v, f.band_rad, f.in_band, f.kick_model_input, f.rest_samples, self.drive_limit_v
            ),
            None => format!("drive: no friction compensator; saturation ±{} V", self.drive_limit_v),
        });
        v.push(format!(
            "encoder: {} rad per count ({} counts per turn)",
            self.rad_per_count,
            (std::f64::consts::TAU / self.rad_per_count).round()
        ));
        Ok(v)
    }
}

/// An `f32` as a Rust literal that reads back to the same bits.
fn rust_f32(x: f32) -> String {
    if x.is_finite() {
        format!("{x:?}")
    } else if x > 0.0 {
        "f32::INFINITY".into()
    } else {
        "f32::NEG_INFINITY".into()
    }
}

/// What a field of `sph_sph_coeffs_t` holds, for the initialiser's comments.
fn c_field_note(field: &str) -> Option<&'static str> {
    Some(match field {
        "phi12" => "Phi12, s",
        "phi22" => "Phi22 = exp(-B0 Ts)",
        "g_th" => "Gamma_theta, rad/V",
        "g_om" => "Gamma_omega, rad/(V s)",
        "ga_th" => "weight of u[k-whole] on theta, rad/V",
        "ga_om" => "weight of u[k-whole] on omega, rad/(V s)",
        "gb_th" => "weight of u[k-whole-1] on theta, rad/V",
        "gb_om" => "weight of u[k-whole-1] on omega, rad/(V s)",
        "delay_whole" => "whole samples of L0",
        "output_limit_v" | "drive_limit_v" | "friction_min_v" | "friction_coulomb_v" => "V",
        "max_increment_rad" => "jump limit per sample, rad",
        "kp" => "C(z), V/rad",
        "pd_a" => "C(z) derivative pole",
        "pd_b" => "C(z) derivative gain, V/rad",
        "h_a" => "H(z) pole",
        "h_b" => "H(z) gain, V/rad",
        "d_scale" => "d_hat = d_scale h",
        "friction_band_rad" => "rad",
        _ => return None,
    })
}

/// An `f32` as a C `float` constant that reads back to the same bits.
fn c_f32(x: f32) -> String {
    if x.is_finite() {
        format!("{x:?}f")
    } else if x > 0.0 {
        "INFINITY".into()
    } else {
        "-INFINITY".into()
    }
}

/// Rust source defining `pub const {PREFIX}_SPH: sph_core::SpHCoeffs<f32>`,
/// `pub const {PREFIX}_DRIVE: sph_core::DriveCoeffs<f32>`, `pub const
/// {PREFIX}_DELAY_SAMPLES: usize` (the smallest delay line that holds the
/// model's delay), `pub const {PREFIX}_TS_S: f64` (the sample period),
/// `pub const {PREFIX}_RAD_PER_COUNT: f32` (the encoder the band was
/// computed for) and the builders `{prefix}_sph::<N>()` (SP-H with a line
/// of `N`; an `N` below `{PREFIX}_DELAY_SAMPLES` fails the build) and
/// `{prefix}_drive()`, with the design in comments. Every item allows
/// `dead_code`, so a firmware that uses part of the record builds without
/// warnings. `prefix` must be an upper-case Rust identifier.
pub fn rust_const(design: &ExportDesign, prefix: &str) -> Result<String> {
    let (k, d, samples) = design.coeffs()?;
    let m = &k.frame.model;
    let lower = prefix.to_lowercase();
    let (drive_ty, drive_new) = ("Drive", "Drive::from_coeffs");
    let mut s = String::new();
    let w = &mut s;
    // Writing into a String cannot fail.
    let _ = writeln!(
        w,
        "// Generated by `sph-sim export` (sph_design::export::rust_const): SP-H and its"
    );
    let _ = writeln!(
        w,
        "// drive as run-time coefficients for `SpH::<f32, N, ()>::from_coeffs` and"
    );
    let _ = writeln!(
        w,
        "// `{drive_new}` (no f64, no division, no libm on the target),"
    );
    let _ = writeln!(
        w,
        "// or the builders `{lower}_sph::<N>()` and `{lower}_drive()` below."
    );
    let _ = writeln!(w, "// Design:");
    for l in design.design_lines()? {
        let _ = writeln!(w, "// - {l}");
    }
    let _ = writeln!(w);
    let _ = writeln!(
        w,
        "/// The sample period the coefficients are designed for, s."
    );
    let _ = writeln!(w, "#[allow(dead_code)]");
    let _ = writeln!(w, "pub const {prefix}_TS_S: f64 = {:?};", design.smith.ts_s);
    let _ = writeln!(w);
    let _ = writeln!(
        w,
        "/// Past inputs the predictor reads: the delay line must hold at least this many."
    );
    let _ = writeln!(w, "#[allow(dead_code)]");
    let _ = writeln!(w, "pub const {prefix}_DELAY_SAMPLES: usize = {samples};");
    let _ = writeln!(w);
    let _ = writeln!(
        w,
        "/// One encoder count at the motor shaft, rad (the friction band was computed with it)."
    );
    let _ = writeln!(w, "#[allow(dead_code, clippy::approx_constant)]");
    let _ = writeln!(
        w,
        "pub const {prefix}_RAD_PER_COUNT: f32 = {};",
        rust_f32(design.rad_per_count as f32)
    );
    let _ = writeln!(w);
    let _ = writeln!(w, "/// SP-H's run-time coefficients.");
    let _ = writeln!(
        w,
        "#[allow(dead_code, clippy::approx_constant)] // exact f32 bits, not a rounded π"
    );
    let _ = writeln!(
        w,
        "pub const {prefix}_SPH: sph_core::SpHCoeffs<f32> = sph_core::SpHCoeffs {{"
    );
    let _ = writeln!(w, "    frame: sph_core::FrameCoeffs {{");
    let _ = writeln!(w, "        model: sph_core::ModelCoeffs {{");
    for (name, x, what) in [
        ("phi12", m.phi12, "Φ₁₂, s"),
        ("phi22", m.phi22, "Φ₂₂ = e^(−B0·Ts)"),
        ("g_th", m.g_th, "Γθ, rad/V"),
        ("g_om", m.g_om, "Γω, rad/(V·s)"),
        ("ga_th", m.ga_th, "weight of u[k−whole] on θ, rad/V"),
        ("ga_om", m.ga_om, "weight of u[k−whole] on ω, rad/(V·s)"),
        ("gb_th", m.gb_th, "weight of u[k−whole−1] on θ, rad/V"),
        ("gb_om", m.gb_om, "weight of u[k−whole−1] on ω, rad/(V·s)"),
    ] {
        let _ = writeln!(w, "            {name}: {}, // {what}", rust_f32(x));
    }
    let _ = writeln!(w, "            whole: {}, // whole samples of L0", m.whole);
    let _ = writeln!(w, "        }},");
    let _ = writeln!(w, "        limit_v: {}, // V", rust_f32(k.frame.limit_v));
    let _ = writeln!(
        w,
        "        max_increment_rad: {}, // jump limit per sample, rad",
        rust_f32(k.frame.max_increment_rad)
    );
    let _ = writeln!(w, "    }},");
    let _ = writeln!(
        w,
        "    c: sph_core::PdCoeffs {{ kp: {}, a: {}, b: {} }},",
        rust_f32(k.c.kp),
        rust_f32(k.c.a),
        rust_f32(k.c.b)
    );
    let _ = writeln!(
        w,
        "    h: sph_core::HCoeffs {{ a: {}, b: {} }},",
        rust_f32(k.h.a),
        rust_f32(k.h.b)
    );
    let _ = writeln!(w, "    d_scale: {},", rust_f32(k.d_scale));
    let _ = writeln!(w, "}};");
    let _ = writeln!(w);
    let _ = writeln!(w, "/// The drive's run-time coefficients.");
    let _ = writeln!(
        w,
        "#[allow(dead_code, clippy::approx_constant)] // exact f32 bits, not a rounded π"
    );
    let _ = writeln!(
        w,
        "pub const {prefix}_DRIVE: sph_core::DriveCoeffs<f32> = sph_core::DriveCoeffs {{"
    );
    match d.friction {
        Some(f) => {
            let _ = writeln!(w, "    friction: Some(sph_core::FrictionCoeffs {{");
            let _ = writeln!(w, "        min_v: {},", rust_f32(f.min_v));
            let _ = writeln!(w, "        coulomb_v: {},", rust_f32(f.coulomb_v));
            let _ = writeln!(w, "        band_rad: {},", rust_f32(f.band_rad));
            let _ = writeln!(w, "        in_band: sph_core::InBand::{:?},", f.in_band);
            let _ = writeln!(
                w,
                "        kick_model_input: sph_core::KickModelInput::{:?},",
                f.kick_model_input
            );
            let _ = writeln!(w, "        rest_samples: {},", f.rest_samples);
            let _ = writeln!(w, "    }}),");
        }
        None => {
            let _ = writeln!(w, "    friction: None,");
        }
    }
    let _ = writeln!(w, "    limit_v: {},", rust_f32(d.limit_v));
    let _ = writeln!(w, "}};");
    let _ = writeln!(w);
    let _ = writeln!(
        w,
        "/// SP-H from [`{prefix}_SPH`] with a delay line of `N` samples. An `N` below"
    );
    let _ = writeln!(
        w,
        "/// [`{prefix}_DELAY_SAMPLES`] fails the build (a `const` assertion), not the run."
    );
    let _ = writeln!(w, "#[allow(dead_code)]");
    let _ = writeln!(
        w,
        "pub fn {lower}_sph<const N: usize>() -> sph_core::Result<sph_core::SpH<f32, N, ()>> {{"
    );
    let _ = writeln!(w, "    const {{");
    let _ = writeln!(
        w,
        "        assert!(N >= {prefix}_DELAY_SAMPLES, \"the delay line N is shorter than {prefix}_DELAY_SAMPLES\")"
    );
    let _ = writeln!(w, "    }};");
    let _ = writeln!(w, "    sph_core::SpH::from_coeffs(&{prefix}_SPH)");
    let _ = writeln!(w, "}}");
    let _ = writeln!(w);
    let _ = writeln!(w, "/// The drive from [`{prefix}_DRIVE`].");
    let _ = writeln!(w, "#[allow(dead_code)]");
    let _ = writeln!(
        w,
        "pub fn {lower}_drive() -> sph_core::Result<sph_core::{drive_ty}<f32>> {{"
    );
    let _ = writeln!(w, "    sph_core::{drive_new}(&{prefix}_DRIVE)");
    let _ = writeln!(w, "}}");
    let _ = writeln!(w);
    let _ = writeln!(
        w,
        "/// [`{lower}_sph`] built when the program is compiled, for a `static` or"
    );
    let _ = writeln!(
        w,
        "/// `const` controller: an `N` below [`{prefix}_DELAY_SAMPLES`] or a bad record fails the build."
    );
    let _ = writeln!(w, "#[allow(dead_code)]");
    let _ = writeln!(
        w,
        "pub const fn {lower}_sph_const<const N: usize>() -> sph_core::SpH<f32, N, ()> {{"
    );
    let _ = writeln!(w, "    const {{");
    let _ = writeln!(
        w,
        "        assert!(N >= {prefix}_DELAY_SAMPLES, \"the delay line N is shorter than {prefix}_DELAY_SAMPLES\")"
    );
    let _ = writeln!(w, "    }};");
    let _ = writeln!(
        w,
        "    sph_core::const_unwrap!(sph_core::SpH::from_coeffs_const(&{prefix}_SPH))"
    );
    let _ = writeln!(w, "}}");
    let _ = writeln!(w);
    let _ = writeln!(
        w,
        "/// [`{lower}_drive`] built when the program is compiled (a bad record fails the build)."
    );
    let _ = writeln!(w, "#[allow(dead_code)]");
    let _ = writeln!(
        w,
        "pub const fn {lower}_drive_const() -> sph_core::{drive_ty}<f32> {{"
    );
    let _ = writeln!(
        w,
        "    sph_core::const_unwrap!(sph_core::{drive_ty}::from_coeffs_const(&{prefix}_DRIVE))"
    );
    let _ = writeln!(w, "}}");
    Ok(s)
}

/// C source defining `static const sph_sph_coeffs_t {name}` (see
/// `sph.h`) and the macros `{NAME}_DELAY_SAMPLES` (the delay line it needs:
/// check it against `sph_capacity()`), `{NAME}_TS_S` and
/// `{NAME}_RAD_PER_COUNT` (`NAME`: `name` in upper case), with the design in
/// comments. `name` must be a C identifier. Refused (`delay_s`, exceeds
/// capacity, with the samples needed and held) if the model's delay needs
/// more than the largest line the C API can be built with
/// ([`sph_capi::MAX_DELAY_LINE`]), and (`kick_model_input`, out of range) for
/// [`KickModelInput::Plant`](sph_core::KickModelInput::Plant), which the C
/// API's drive does not run. A record beyond the default build's
/// [`sph_capi::DEFAULT_DELAY_LINE`] says which build feature it needs.
pub fn c_initialiser(design: &ExportDesign, name: &str) -> Result<String> {
    let (k, d, samples) = design.coeffs()?;
    if samples > MAX_DELAY_LINE {
        return Err(Error::exceeds_capacity(
            "delay_s",
            design.smith.model.delay_s,
            samples,
            MAX_DELAY_LINE,
        ));
    }
    // The smallest build that holds the record (one does: checked above).
    let build = match DELAY_LINE_BUILDS.iter().find(|b| samples <= b.samples) {
        Some(b) => match b.feature {
            None => format!("sph-capi's default build holds {}", b.samples),
            Some(feature) => format!("build sph-capi with --features {feature}"),
        },
        None => format!("no build of sph-capi holds {samples} samples"),
    };
    let upper = name.to_uppercase();
    // The C API's drive models the minimum-kick row with `V_r` only.
    if let Some(f) = d.friction {
        if f.kick_model_input != sph_core::KickModelInput::Command {
            return Err(Error::new("kick_model_input", Reason::OutOfRange, f64::NAN));
        }
    }
    let record = CoeffsC::from_core(&k, &d);
    let mut s = String::new();
    let w = &mut s;
    let _ = writeln!(
        w,
        "/* Generated by `sph-sim export --c` (sph_design::export::c_initialiser): SP-H and"
    );
    let _ = writeln!(
        w,
        " * its drive as run-time coefficients for sph_sph_init_coeffs (float only: no"
    );
    let _ = writeln!(w, " * double, no division, no libm on the target).");
    let _ = writeln!(w, " * Needs a delay line of {samples} samples: {build}");
    let _ = writeln!(w, " * (sph_capacity() >= {upper}_DELAY_SAMPLES).");
    let _ = writeln!(w, " * Design:");
    for l in design.design_lines()? {
        let _ = writeln!(w, " * - {l}");
    }
    let _ = writeln!(w, " */");
    if !k.frame.max_increment_rad.is_finite() {
        let _ = writeln!(w, "#include <math.h> /* INFINITY */");
    }
    let _ = writeln!(w, "#include \"sph.h\"");
    let _ = writeln!(w);
    let _ = writeln!(
        w,
        "/* Past inputs the predictor reads: sph_capacity() must be at least this. */"
    );
    let _ = writeln!(w, "#define {upper}_DELAY_SAMPLES {samples}u");
    let _ = writeln!(
        w,
        "/* The sample period the coefficients are designed for, s. */"
    );
    let _ = writeln!(w, "#define {upper}_TS_S {:?}", design.smith.ts_s);
    let _ = writeln!(
        w,
        "/* One encoder count at the motor shaft, rad (sph_sph_step_counts' rad_per_count). */"
    );
    let _ = writeln!(
        w,
        "#define {upper}_RAD_PER_COUNT {}",
        c_f32(design.rad_per_count as f32)
    );
    let _ = writeln!(w);
    let _ = writeln!(w, "static const sph_sph_coeffs_t {name} = {{");
    for (field, value) in record.fields() {
        let text = match value {
            CoeffValue::F32(x) => c_f32(x),
            CoeffValue::U32(n) => format!("{n}u"),
            CoeffValue::I32(n) => n.to_string(),
        };
        let note = match (field, value) {
            // The in-band rule's C name: SPH_IN_BAND_ plus the rule's.
            ("friction_in_band", CoeffValue::I32(i)) => usize::try_from(i)
                .ok()
                .and_then(|i| sph_core::InBand::ALL.get(i))
                .map(|r| {
                    format!(
                        "SPH_IN_BAND_{}",
                        r.as_str().to_uppercase().replace('-', "_")
                    )
                }),
            _ => c_field_note(field).map(str::to_string),
        };
        let _ = match note {
            Some(what) => writeln!(w, "    .{field} = {text}, /* {what} */"),
            None => writeln!(w, "    .{field} = {text},"),
        };
    }
    let _ = writeln!(w, "}};");
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The `name: value` / `.name = value` pairs of an emitted text, values
    /// parsed as `f32` (the bit-exact read-back any compiler does).
    fn numbers(text: &str) -> Vec<(String, f32)> {
        let mut out = Vec::new();
        for line in text.lines() {
            let code = line
                .split("//")
                .next()
                .unwrap_or("")
                .split("/*")
                .next()
                .unwrap_or("");
            for part in code.split(['{', ',']) {
                let Some((k, v)) = part.split_once([':', '=']) else {
                    continue;
                };
                let k = k.trim().trim_start_matches('.').to_string();
                let v = v.trim().trim_end_matches(['f', 'u', '}', ' ', ';']);
                if let Ok(x) = v.parse::<f32>() {
                    out.push((k, x));
                }
            }
        }
        out
    }

    #[test]
    fn every_number_reads_back_to_the_record_bits() {
        let d = ExportDesign::paper();
        let (k, dr, samples) = d.coeffs().unwrap();
        assert_eq!(samples, 3);
        let m = k.frame.model;
        let f = dr.friction.unwrap();
        let want = [
            ("phi12", m.phi12),
            ("phi22", m.phi22),
            ("g_th", m.g_th),
            ("g_om", m.g_om),
            ("ga_th", m.ga_th),
            ("ga_om", m.ga_om),
            ("gb_th", m.gb_th),
            ("gb_om", m.gb_om),
            ("max_increment_rad", k.frame.max_increment_rad),
            ("kp", k.c.kp),
            ("d_scale", k.d_scale),
            ("coulomb_v", f.coulomb_v),
            ("band_rad", f.band_rad),
        ];
        let rust = numbers(&rust_const(&d, "X").unwrap());
        let text = rust_const(&d, "X").unwrap();
        let h_line = text
            .lines()
            .find(|l| l.contains(" sph_core::HCoeffs {"))
            .unwrap();
        let h: Vec<u32> = numbers(h_line).iter().map(|p| p.1.to_bits()).collect();
        assert_eq!(h, [k.h.a.to_bits(), k.h.b.to_bits()]);
        let c = numbers(&c_initialiser(&d, "x").unwrap());
        for (name, x) in want {
            let r = rust.iter().find(|(n, _)| n == name).map(|p| p.1);
            assert_eq!(r.map(f32::to_bits), Some(x.to_bits()), "rust {name}");
        }
        for (name, x) in [
            ("phi12", m.phi12),
            ("h_a", k.h.a),
            ("friction_band_rad", f.band_rad),
        ] {
            let v = c.iter().find(|(n, _)| n == name).map(|p| p.1);
            assert_eq!(v.map(f32::to_bits), Some(x.to_bits()), "c {name}");
        }
        assert_eq!(
            c.iter().find(|(n, _)| n == "delay_whole").map(|p| p.1),
            Some(2.0)
        );
    }

    #[test]
    fn a_delay_beyond_the_c_line_is_refused() {
        let mut d = ExportDesign::paper();
        d.smith.model.delay_s = 2.0; // 80 samples of 25 ms
        let e = c_initialiser(&d, "x").unwrap_err();
        assert_eq!((e.param, e.reason), ("delay_s", Reason::ExceedsCapacity));
        assert_eq!(
            e.capacity,
            Some(sph_core::Capacity {
                needed_samples: 80,
                held_samples: MAX_DELAY_LINE
            })
        );
        let msg = e.to_string();
        assert!(
            msg.contains("needs a delay line of 80 samples, but the line holds 64 samples:"),
            "{msg}"
        );
        assert!(rust_const(&d, "X")
            .unwrap()
            .contains("X_DELAY_SAMPLES: usize = 80;"));
        // 0.2 s = 8 samples: the default build holds it; 0.5 s = 20
        // samples needs the delay-line-32 build, and says so.
        d.smith.model.delay_s = 0.2;
        let c = c_initialiser(&d, "x").unwrap();
        assert!(c.contains("#define X_DELAY_SAMPLES 8u") && c.contains("default build holds 16"));
        assert!(c.contains("= 8 samples\n"), "{c}");
        d.smith.model.delay_s = 0.5;
        let c = c_initialiser(&d, "x").unwrap();
        assert!(c.contains("#define X_DELAY_SAMPLES 20u") && c.contains("delay-line-32"));
        // The paper preset's 2-sample delay prints as 2 samples.
        d.smith = SmithConfig::paper();
        let r = rust_const(&d, "X").unwrap();
        assert!(r.contains("L0 = 0.05 s = 2 samples\n"), "{r}");
        let mut nf = ExportDesign::paper();
        nf.friction = None;
        assert!(rust_const(&nf, "X").unwrap().contains("friction: None,"));
    }
}
