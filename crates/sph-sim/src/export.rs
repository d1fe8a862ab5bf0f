//! Coefficients for the target, computed here on the host: SP-H and its
//! drive as the plain records [`SpHCoeffs`] and [`DriveCoeffs`] (`f32`),
//! written as Rust `const`s ([`rust_const`]) or as a C initialiser of
//! `sph_sph_coeffs_t` ([`c_initialiser`], `crates/sph-capi/include/sph.h`).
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
//! needs.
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

use sph_core::{
    DelaySplit, DriveCoeffs, Error, FrictionParams, Reason, Result, SmithConfig, SpH, SpHCoeffs,
};

/// Delay-line capacity of the C API's controller as built by default
/// (`cargo build -p sph-capi`), samples.
pub const C_DELAY_LINE: usize = 16;

/// The largest delay-line capacity the C API can be built with (its
/// `delay-line-64` feature), samples: `--c` refuses records needing more.
pub const C_DELAY_LINE_MAX: usize = 64;

/// The C API's build features by the capacity they give, smallest first.
const C_CAPACITY_FEATURES: [(usize, &str); 3] = [
    (C_DELAY_LINE, "sph-capi's default build holds 16"),
    (32, "build sph-capi with --features delay-line-32"),
    (64, "build sph-capi with --features delay-line-64"),
];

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

    /// SP-H as scenario `s` configures it and its drive (friction
    /// compensator and saturation, as for `sp-h`), with the scenario's
    /// encoder. With `friction.in_band = "auto"` the record gets SP-H's
    /// rule, `hold-load-pulse`, as the simulator runs it (sph-core's
    /// `InBand::default()`, the C API's presets): set the rule to export
    /// another.
    pub fn of_scenario(s: &crate::Scenario) -> crate::Result<Self> {
        let drive = s.motor_drive(sph_core::SchemeName::SpH)?;
        Ok(ExportDesign {
            smith: s.smith_config()?,
            friction: drive.friction().map(|f| f.params()),
            drive_limit_v: drive.saturation().limit_v(),
            rad_per_count: s.encoder()?.rad_per_count(),
        })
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
        "// Generated by `sph-sim export` (sph_sim::export::rust_const): SP-H and its"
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
    Ok(s)
}

/// C source defining `static const sph_sph_coeffs_t {name}` (see
/// `sph.h`) and the macros `{NAME}_DELAY_SAMPLES` (the delay line it needs:
/// check it against `sph_capacity()`), `{NAME}_TS_S` and
/// `{NAME}_RAD_PER_COUNT` (`NAME`: `name` in upper case), with the design in
/// comments. `name` must be a C identifier. Refused (`delay_s`, exceeds
/// capacity, with the samples needed and held) if the model's delay needs
/// more than the largest line the C API can be built with
/// ([`C_DELAY_LINE_MAX`]), and (`kick_model_input`, out of range) for
/// [`KickModelInput::Plant`](sph_core::KickModelInput::Plant), which the C
/// API's drive does not run. A record beyond the default build's
/// [`C_DELAY_LINE`] says which build feature it needs.
pub fn c_initialiser(design: &ExportDesign, name: &str) -> Result<String> {
    let (k, d, samples) = design.coeffs()?;
    if samples > C_DELAY_LINE_MAX {
        return Err(Error::exceeds_capacity(
            "delay_s",
            design.smith.model.delay_s,
            samples,
            C_DELAY_LINE_MAX,
        ));
    }
    let build = C_CAPACITY_FEATURES
        .iter()
        .find(|(n, _)| samples <= *n)
        .map_or("build sph-capi with --features delay-line-64", |(_, f)| *f);
    let upper = name.to_uppercase();
    let m = &k.frame.model;
    let f = d.friction;
    // The C API's drive models the minimum-kick row with `V_r` only.
    if let Some(f) = f {
        if f.kick_model_input != sph_core::KickModelInput::Command {
            return Err(Error::new("kick_model_input", Reason::OutOfRange, f64::NAN));
        }
    }
    let rule = f.map_or(sph_core::InBand::HoldLoadPulse, |f| f.in_band);
    let rule_index = sph_core::InBand::ALL
        .iter()
        .position(|r| *r == rule)
        .unwrap_or(0);
    let mut s = String::new();
    let w = &mut s;
    let _ = writeln!(
        w,
        "/* Generated by `sph-sim export --c` (sph_sim::export::c_initialiser): SP-H and"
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
    let fields: [(&str, String, &str); 21] = [
        ("phi12", c_f32(m.phi12), "Phi12, s"),
        ("phi22", c_f32(m.phi22), "Phi22 = exp(-B0 Ts)"),
        ("g_th", c_f32(m.g_th), "Gamma_theta, rad/V"),
        ("g_om", c_f32(m.g_om), "Gamma_omega, rad/(V s)"),
        (
            "ga_th",
            c_f32(m.ga_th),
            "weight of u[k-whole] on theta, rad/V",
        ),
        (
            "ga_om",
            c_f32(m.ga_om),
            "weight of u[k-whole] on omega, rad/(V s)",
        ),
        (
            "gb_th",
            c_f32(m.gb_th),
            "weight of u[k-whole-1] on theta, rad/V",
        ),
        (
            "gb_om",
            c_f32(m.gb_om),
            "weight of u[k-whole-1] on omega, rad/(V s)",
        ),
        (
            "delay_whole",
            format!("{}u", m.whole),
            "whole samples of L0",
        ),
        ("output_limit_v", c_f32(k.frame.limit_v), "V"),
        (
            "max_increment_rad",
            c_f32(k.frame.max_increment_rad),
            "jump limit per sample, rad",
        ),
        ("kp", c_f32(k.c.kp), "C(z), V/rad"),
        ("pd_a", c_f32(k.c.a), "C(z) derivative pole"),
        ("pd_b", c_f32(k.c.b), "C(z) derivative gain, V/rad"),
        ("h_a", c_f32(k.h.a), "H(z) pole"),
        ("h_b", c_f32(k.h.b), "H(z) gain, V/rad"),
        ("d_scale", c_f32(k.d_scale), "d_hat = d_scale h"),
        ("drive_limit_v", c_f32(d.limit_v), "V"),
        ("friction_min_v", c_f32(f.map_or(0.0, |f| f.min_v)), "V"),
        (
            "friction_coulomb_v",
            c_f32(f.map_or(0.0, |f| f.coulomb_v)),
            "V",
        ),
        (
            "friction_band_rad",
            c_f32(f.map_or(0.0, |f| f.band_rad)),
            "rad",
        ),
    ];
    for (field, value, what) in fields {
        let _ = writeln!(w, "    .{field} = {value}, /* {what} */");
    }
    let _ = writeln!(w, "    .friction_enabled = {},", i32::from(f.is_some()));
    let _ = writeln!(
        w,
        "    .friction_in_band = {rule_index}, /* SPH_IN_BAND_{} */",
        rule.as_str().to_uppercase().replace('-', "_")
    );
    let _ = writeln!(
        w,
        "    .friction_rest_samples = {},",
        f.map_or(sph_core::PAPER_REST_SAMPLES, |f| f.rest_samples)
    );
    let _ = writeln!(w, "}};");
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;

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
                held_samples: C_DELAY_LINE_MAX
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

    fn repo(rel: &str) -> PathBuf {
        PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("../..")
            .join(rel)
    }

    /// The committed exports (the firmware and board examples' Rust const,
    /// the C test's initialiser) are this module's output for the paper's
    /// design, the template's and the C example's for
    /// `examples/template/motor.toml`;
    /// `SPH_BLESS=1 cargo test -p sph-sim --lib export` rewrites them.
    #[test]
    fn committed_exports_are_current() {
        let d = ExportDesign::paper();
        let motor = crate::Scenario::from_path(&repo("examples/template/motor.toml")).unwrap();
        let m = ExportDesign::of_scenario(&motor).unwrap();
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
                "{rel} is stale: run `SPH_BLESS=1 cargo test -p sph-sim --lib export`"
            );
        }
    }
}
