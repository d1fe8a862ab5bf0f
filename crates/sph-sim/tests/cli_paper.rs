//! `sph-sim paper fig5|fig6|fig7 [--json] [--out F.mcap]`: the documented
//! JSON keys, the MCAP curves, and the refusals.

use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_sph-sim"))
}

#[test]
fn fig5_json_and_mcap() {
    let dir = std::env::temp_dir().join(format!("sph-sim-cli-paper-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("fig5.mcap");
    let out = bin()
        .args(["paper", "fig5", "--json", "--out"])
        .arg(&path)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let runs = v["runs"].as_array().unwrap();
    let names: Vec<&str> = runs.iter().map(|r| r["scheme"].as_str().unwrap()).collect();
    assert_eq!(
        names,
        ["sp", "sp-h", "sp-pid", "sp-impact", "sp-f", "dsmc-is"]
    );
    for r in runs {
        for k in ["sse_rad", "peak_error_rad", "iae_rad_s", "settling_s"] {
            assert!(r.get(k).is_some(), "{k}");
        }
    }
    let bytes = std::fs::read(&path).unwrap();
    let n = mcap::MessageStream::new(&bytes).unwrap().count();
    assert_eq!(n, 6 * 800);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn fig7_json_has_every_robust_scheme_and_fig6_text_one_line_each() {
    let out = bin().args(["paper", "fig7", "--json"]).output().unwrap();
    assert!(out.status.success());
    let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(
        j["curves"].as_array().unwrap().len(),
        sph_sim::robustness::ROBUST_SCHEMES.len()
    );
    let out = bin().args(["paper", "fig6"]).output().unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains("sp-impact") && text.lines().count() == 7,
        "{text}"
    );
}

#[test]
fn fig7_text_and_refusals() {
    let out = bin().args(["paper", "fig7"]).output().unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("min_margin") && text.contains("sp-h"));
    let out = bin()
        .args(["paper", "fig7", "--out", "x.mcap"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let out = bin().args(["paper", "fig9"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
}
