//! The C layout constants other crates read (`COEFFS_FIELDS`,
//! `DELAY_LINE_BUILDS`) against the files they describe: the header's
//! `sph_sph_coeffs_t` and the package's cargo features.

use sph_capi::{CoeffValue, CoeffsC, COEFFS_FIELDS, DELAY_LINE, DELAY_LINE_BUILDS};

fn read(rel: &str) -> String {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(rel);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The member names of `typedef struct sph_sph_coeffs { ... }` in sph.h, in order.
fn header_coeffs_fields() -> Vec<String> {
    let h = read("include/sph.h");
    let start = h
        .find("typedef struct sph_sph_coeffs {")
        .expect("sph_sph_coeffs in sph.h");
    let body = &h[start..];
    let body = &body[body.find('{').unwrap() + 1..body.find("} sph_sph_coeffs_t;").unwrap()];
    body.lines()
        .filter_map(|l| l.split("/*").next())
        .filter_map(|code| code.trim().strip_suffix(';'))
        .map(|decl| decl.split_whitespace().last().unwrap().to_string())
        .collect()
}

#[test]
fn coeffs_fields_are_the_header_struct() {
    let header = header_coeffs_fields();
    assert_eq!(header, COEFFS_FIELDS, "sph.h's sph_sph_coeffs_t");
}

#[test]
fn fields_give_each_value_under_its_name() {
    let c = CoeffsC {
        phi12: 1.5,
        delay_whole: 7,
        friction_rest_samples: -3,
        h_b: -0.25,
        ..CoeffsC::default()
    };
    let f = c.fields();
    let get = |name: &str| f.iter().find(|(n, _)| *n == name).map(|p| p.1);
    assert_eq!(get("phi12"), Some(CoeffValue::F32(1.5)));
    assert_eq!(get("delay_whole"), Some(CoeffValue::U32(7)));
    assert_eq!(get("friction_rest_samples"), Some(CoeffValue::I32(-3)));
    assert_eq!(get("h_b"), Some(CoeffValue::F32(-0.25)));
    let names: Vec<&str> = f.iter().map(|p| p.0).collect();
    assert_eq!(names, COEFFS_FIELDS);
}

#[test]
fn delay_line_builds_are_the_cargo_features() {
    let manifest = read("Cargo.toml");
    let features = &manifest[manifest.find("[features]").unwrap()..];
    let features = &features[..features[1..].find("\n[").map_or(features.len(), |i| i + 1)];
    let declared: Vec<&str> = features
        .lines()
        .filter_map(|l| l.split_once('=').map(|(k, _)| k.trim()))
        .filter(|k| k.starts_with("delay-line-"))
        .collect();
    let listed: Vec<&str> = DELAY_LINE_BUILDS.iter().filter_map(|b| b.feature).collect();
    assert_eq!(listed, declared);
    // Each feature is named after its capacity; capacities grow.
    for b in &DELAY_LINE_BUILDS[1..] {
        assert_eq!(
            b.feature,
            Some(format!("delay-line-{}", b.samples).as_str())
        );
    }
    assert!(DELAY_LINE_BUILDS
        .windows(2)
        .all(|w| w[0].samples < w[1].samples));
    assert_eq!(DELAY_LINE_BUILDS[0].feature, None);
    assert!(DELAY_LINE_BUILDS.iter().any(|b| b.samples == DELAY_LINE));
}
