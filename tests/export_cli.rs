//! `sph-sim export`: the paper scenario's export is the committed record
//! the firmware example builds from; an identified configuration changes
//! it; a delay the C API's line cannot hold is refused.

use sph_tests::{assert_success, output as sph_sim, read_repo, scratch_dir};

#[test]
fn export_writes_the_records_the_targets_build_from() {
    let rust = sph_sim(&["export", "paper", "--rust"]);
    assert_success(&rust, "export paper --rust");
    let committed = read_repo("examples/scenario/src/controller_coeffs.rs");
    assert_eq!(String::from_utf8(rust.stdout).unwrap(), committed);

    let dir = scratch_dir("export");
    let cfg = dir.join("ctl.toml");
    std::fs::write(
        &cfg,
        "[model]\nsource = \"identified\"\na = 1500.0\nb = 18.0\ndelay_s = 0.06\nlambda_s = 0.05\n",
    )
    .unwrap();
    let out = dir.join("ctl.h");
    let c = sph_sim(&[
        "export",
        cfg.to_str().unwrap(),
        "--c",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_success(&c, "export ctl.toml --c --out ctl.h");
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(
        text.contains("A0 = 1500 rad/(V·s²)")
            && text.contains("static const sph_sph_coeffs_t sph_coeffs = {")
    );
    // 0.06 s = 2.4 samples of 25 ms: whole = 2.
    assert!(text.contains(".delay_whole = 2u,"), "{text}");

    // 0.5 s = 20 samples: beyond the default C build's 16, within the
    // delay-line-32 build's, and the record says so.
    let long = dir.join("long.toml");
    std::fs::write(
        &long,
        "[model]\nsource = \"identified\"\na = 1500.0\nb = 18.0\ndelay_s = 0.5\nlambda_s = 0.05\n",
    )
    .unwrap();
    let c = sph_sim(&["export", long.to_str().unwrap(), "--c"]);
    assert_success(&c, "export long.toml --c");
    let text = String::from_utf8(c.stdout).unwrap();
    assert!(
        text.contains("#define SPH_COEFFS_DELAY_SAMPLES 20u")
            && text.contains("--features delay-line-32"),
        "{text}"
    );
    // 0.9 s at 10 ms = 90 samples: beyond every C build (64).
    let far = dir.join("far.toml");
    std::fs::write(
        &far,
        "controller.ts_s = 0.01\n[model]\nsource = \"identified\"\na = 1500.0\nb = 18.0\ndelay_s = 0.9\nlambda_s = 0.05\n",
    )
    .unwrap();
    let refused = sph_sim(&["export", far.to_str().unwrap(), "--c"]);
    assert!(!refused.status.success());
    let err = String::from_utf8_lossy(&refused.stderr);
    assert!(
        err.contains(
            "delay_s = 0.9 needs a delay line of 90 samples, but the line holds 64 samples:"
        ) && err.contains("a longer sample time or a shorter model delay"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
