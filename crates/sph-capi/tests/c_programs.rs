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

/// `libsph_capi.a` with this test's features, built once per test run by
/// `cargo build -p sph-capi` into its own target directory (`target/c-programs`:
/// the cargo running this test holds the lock of the main one, and
/// `cargo test` leaves the `staticlib` it builds under a hashed name).
fn static_lib() -> PathBuf {
    static LIB: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    LIB.get_or_init(|| {
        let exe = std::env::current_exe().unwrap();
        // target/<profile>/deps/<test> → target
        let target = exe.ancestors().nth(3).unwrap().to_path_buf();
        let dir = target.join("c-programs");
        let mut features = Vec::new();
        if cfg!(feature = "delay-line-32") {
            features.push("delay-line-32");
        }
        if cfg!(feature = "delay-line-64") {
            features.push("delay-line-64");
        }
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_string());
        let mut cmd = Command::new(cargo);
        cmd.args([
            "build",
            "--quiet",
            "-p",
            "sph-capi",
            "--lib",
            "--target-dir",
        ])
        .arg(&dir)
        .arg("--manifest-path")
        .arg(manifest("../../Cargo.toml"));
        if !features.is_empty() {
            cmd.arg("--features").arg(features.join(","));
        }
        let out = cmd.output().expect("run cargo");
        assert!(
            out.status.success(),
            "cargo build -p sph-capi: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        dir.join("debug").join("libsph_capi.a")
    })
    .clone()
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
    // docs/your-motor-firmware.md shows this output (default build).
    if sph_capi::DELAY_LINE == 16 {
        let guide = std::fs::read_to_string(manifest("../../docs/your-motor-firmware.md")).unwrap();
        let shown = guide
            .split("```text\n")
            .nth(1)
            .and_then(|b| b.split("```").next())
            .unwrap();
        assert_eq!(
            shown, out,
            "docs/your-motor-firmware.md shows another output"
        );
    }
}

/// The ```c blocks of README.md and docs/*.md, each a complete program,
/// compile against the library (warnings are errors) and run to exit 0;
/// `examples/c` gives them the exported record `motor_coeffs.h`.
#[test]
fn the_docs_c_blocks_compile_and_run() {
    let root = manifest("../..");
    let mut docs = vec![root.join("README.md")];
    let mut pages: Vec<PathBuf> = std::fs::read_dir(root.join("docs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "md"))
        .collect();
    pages.sort();
    docs.extend(pages);
    let dir = std::env::temp_dir().join(format!("sph-capi-doc-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut ran = 0;
    for doc in &docs {
        let text = std::fs::read_to_string(doc).unwrap();
        for (i, block) in text.split("\n```c\n").skip(1).enumerate() {
            let code = block.split("\n```").next().unwrap();
            let name = format!(
                "{}-{i}",
                doc.file_stem().unwrap().to_string_lossy().to_lowercase()
            );
            let src = dir.join(format!("{name}.c"));
            std::fs::write(&src, format!("{code}\n")).unwrap();
            build_and_run(&name, &[src], &[manifest("../../examples/c")]);
            ran += 1;
        }
    }
    assert!(
        ran >= 2,
        "README.md and docs/firmware.md each show a C program"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
