//! The C programs against the static library this test was built with,
//! compiled by the host's C compiler (`gcc`, or `$CC`) as a C user would:
//! the C test (`tests/c/test_sph.c`, every function against sph-core's
//! vectors, bit for bit) and the C example (`examples/c/main.c`: the record
//! `sph-sim export examples/template/motor.toml --c` wrote, built with
//! `sph_sph_init_coeffs` on the default-capacity library and run against a
//! simulated motor, which must settle to the count). `scripts/firmware`
//! also builds the C test for the Cortex-M4F and runs it under QEMU.

use std::path::{Path, PathBuf};
use std::process::Command;

fn manifest(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

/// The `libsph_capi.a` cargo built with the library this test links: the
/// newest `target/<profile>/deps/libsph_capi-*.a` (cargo writes the
/// `staticlib` there beside the `rlib`; `target/<profile>/libsph_capi.a` is
/// only refreshed by `cargo build`). The C test checks it is the library
/// of this build: its capacity and every output bit.
fn static_lib() -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    let deps = exe.parent().unwrap();
    let newest = std::fs::read_dir(deps)
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with("libsph_capi-") && n.ends_with(".a"))
        })
        .max_by_key(|p| p.metadata().and_then(|m| m.modified()).ok());
    newest.unwrap_or_else(|| panic!("no libsph_capi-*.a in {}", deps.display()))
}

/// Compiles `sources` (warnings are errors) against the library into
/// `name` in a scratch directory and runs it; returns its stdout.
fn build_and_run(name: &str, sources: &[PathBuf], includes: &[PathBuf]) -> String {
    let cc = std::env::var("CC").unwrap_or_else(|_| "gcc".to_string());
    let dir = std::env::temp_dir().join(format!("sph-capi-c-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let exe = dir.join(name);
    let mut cmd = Command::new(&cc);
    cmd.args([
        "-std=c11",
        "-Wall",
        "-Wextra",
        "-Werror",
        "-pedantic",
        "-O2",
    ]);
    cmd.arg(format!("-I{}", manifest("include").display()));
    for i in includes {
        cmd.arg(format!("-I{}", i.display()));
    }
    cmd.args(sources).arg(static_lib());
    cmd.args(["-lpthread", "-ldl", "-lm", "-o"]).arg(&exe);
    let out = cmd
        .output()
        .unwrap_or_else(|e| panic!("cannot run the C compiler `{cc}` (set CC): {e}"));
    assert!(
        out.status.success(),
        "{cc} failed on {name}:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let run = Command::new(&exe).output().unwrap();
    let stdout = String::from_utf8_lossy(&run.stdout).into_owned();
    assert!(run.status.success(), "{name} failed:\n{stdout}");
    let _ = std::fs::remove_file(&exe);
    stdout
}

#[test]
fn the_c_test_passes_on_the_host() {
    let ct = manifest("tests/c");
    let out = build_and_run(
        "test_sph",
        &[ct.join("test_sph.c"), ct.join("platform_host.c")],
        std::slice::from_ref(&ct),
    );
    let line = out
        .lines()
        .find(|l| l.starts_with("c-test: "))
        .unwrap_or_else(|| panic!("no result line:\n{out}"));
    let (passed, total) = line["c-test: ".len()..]
        .split_once(' ')
        .and_then(|(n, _)| n.split_once('/'))
        .unwrap();
    assert_eq!(passed, total, "{line}");
    assert!(
        line.ends_with(&format!("delay line: {} samples", sph_capi::DELAY_LINE)),
        "{line}"
    );
}

#[test]
fn the_c_example_settles_the_templates_motor() {
    let ex = manifest("../../examples/c");
    let out = build_and_run("motor", &[ex.join("main.c")], std::slice::from_ref(&ex));
    assert!(
        out.contains(&format!(
            "delay line: 5 of {} samples; Ts = 0.025 s",
            sph_capi::DELAY_LINE
        )),
        "{out}"
    );
    // Both moves end on the target count, the voltage within the supply.
    assert!(
        out.contains("t = 10.48 s: target 4096 counts, at 4096 counts, error 0 counts"),
        "{out}"
    );
    assert!(
        out.contains("t = 19.98 s: target 0 counts, at 0 counts, error 0 counts"),
        "{out}"
    );
    assert!(
        out.contains("ok: settled within the band after each move"),
        "{out}"
    );
}
