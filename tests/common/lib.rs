//! The harness of sph's end-to-end tests: the repository's files, the
//! `sph-sim` binary and the other programs the tests run (built once per
//! test process by cargo), and the run-assert-parse steps every test
//! repeats.
//!
//! The programs are built by a nested `cargo build` into their own target
//! directory (`target/sph-tests`): the cargo running the tests holds the
//! lock of the main one, and `CARGO_BIN_EXE_*` exists only inside the
//! package that owns the binary. Cargo decides what is stale, so a test
//! never runs an old binary.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

/// The repository's root directory.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("tests/ has a parent")
        .to_path_buf()
}

/// `rel` (a path relative to the repository's root) as an absolute path.
pub fn repo(rel: &str) -> PathBuf {
    root().join(rel)
}

/// The text of the repository file `rel`; panics naming it if unreadable.
pub fn read_repo(rel: &str) -> String {
    let p = repo(rel);
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// A fresh, empty scratch directory for the test `name` (removed first if
/// a failed run left it). The test removes it when it passes.
pub fn scratch_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sph-tests-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap_or_else(|e| panic!("{}: {e}", d.display()));
    d
}

/// The cargo profile the tests were built with (`release` for
/// `cargo test --release`, `debug` otherwise): the test binary lives in
/// `target/<profile>/deps/`.
fn profile_dir() -> (PathBuf, String) {
    let exe = std::env::current_exe().expect("current_exe");
    let deps = exe.parent().expect("deps directory");
    let profile = deps.parent().expect("profile directory");
    let target = profile.parent().expect("target directory");
    let name = profile
        .file_name()
        .and_then(|n| n.to_str())
        .unwrap_or("debug")
        .to_string();
    (target.to_path_buf(), name)
}

/// Runs `cargo build --message-format=json ARGS` for `manifest` into
/// `target_dir` (in the profile of the tests unless `release`) and returns
/// the artifacts it reports: `(target name, file)` of every executable and
/// library file.
pub fn cargo_build(
    manifest: &Path,
    target_dir: &Path,
    release: bool,
    args: &[&str],
) -> Vec<(String, PathBuf)> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut cmd = Command::new(cargo);
    cmd.args([
        "build",
        "--locked",
        "--message-format=json-render-diagnostics",
    ])
    .arg("--manifest-path")
    .arg(manifest)
    .arg("--target-dir")
    .arg(target_dir)
    .args(args);
    let (_, profile) = profile_dir();
    if release || profile == "release" {
        cmd.arg("--release");
    } else if profile != "debug" {
        cmd.args(["--profile", &profile]);
    }
    let out = cmd.output().expect("run cargo");
    assert!(
        out.status.success(),
        "cargo build {args:?} ({}): {}",
        manifest.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    let mut found = Vec::new();
    for line in String::from_utf8_lossy(&out.stdout).lines() {
        let Ok(m) = serde_json::from_str::<serde_json::Value>(line) else {
            continue;
        };
        if m["reason"] != "compiler-artifact" {
            continue;
        }
        let name = m["target"]["name"].as_str().unwrap_or("").to_string();
        if let Some(exe) = m["executable"].as_str() {
            found.push((name.clone(), PathBuf::from(exe)));
        }
        for f in m["filenames"].as_array().into_iter().flatten() {
            if let Some(f) = f.as_str() {
                found.push((name.clone(), PathBuf::from(f)));
            }
        }
    }
    found
}

/// The target directory of the programs this harness builds from the main
/// workspace (`target/sph-tests`).
pub fn harness_target_dir() -> PathBuf {
    profile_dir().0.join("sph-tests")
}

/// The file of `cargo build -p PACKAGE ARGS` in the main workspace whose
/// target is `target` and whose name ends with `suffix`.
fn workspace_artifact(package: &str, args: &[&str], target: &str, suffix: &str) -> PathBuf {
    let mut all = vec!["-p", package];
    all.extend_from_slice(args);
    cargo_build(&repo("Cargo.toml"), &harness_target_dir(), false, &all)
        .into_iter()
        .find(|(n, f)| n == target && f.to_string_lossy().ends_with(suffix))
        .map(|(_, f)| f)
        .unwrap_or_else(|| panic!("cargo build -p {package}: no {target} artifact *{suffix}"))
}

/// The `sph-sim` binary, built once per test process.
pub fn sph_sim_bin() -> &'static Path {
    static BIN: OnceLock<PathBuf> = OnceLock::new();
    BIN.get_or_init(|| {
        workspace_artifact(
            "sph-sim",
            &["--bin", "sph-sim"],
            "sph-sim",
            std::env::consts::EXE_SUFFIX,
        )
    })
}

/// `libsph_capi.a` (default features: a 16-sample delay line), built once
/// per test process.
pub fn capi_static_lib() -> &'static Path {
    static LIB: OnceLock<PathBuf> = OnceLock::new();
    LIB.get_or_init(|| workspace_artifact("sph-capi", &["--lib"], "sph_capi", ".a"))
}

/// The firmware example's host twin (`examples/firmware-host`), built once
/// per test process in the examples' own workspace and target directory,
/// in release as `scripts/firmware` builds it.
pub fn firmware_host_bin() -> &'static Path {
    static BIN: OnceLock<PathBuf> = OnceLock::new();
    BIN.get_or_init(|| {
        let examples = repo("examples");
        cargo_build(
            &examples.join("Cargo.toml"),
            &examples.join("target"),
            true,
            &["-p", "sph-firmware-host"],
        )
        .into_iter()
        .find(|(n, f)| n == "sph-firmware-host" && f.extension().is_none_or(|e| e == "exe"))
        .map(|(_, f)| f)
        .expect("cargo build -p sph-firmware-host: no executable")
    })
}

/// A `sph-sim` command (the binary this harness built).
pub fn sph_sim() -> Command {
    Command::new(sph_sim_bin())
}

/// Runs `sph-sim ARGS` and returns what it did, whatever its status.
pub fn output<S: AsRef<std::ffi::OsStr>>(args: &[S]) -> Output {
    sph_sim().args(args).output().expect("run sph-sim")
}

/// Asserts that `out` succeeded, showing `what` and its stderr if not.
pub fn assert_success(out: &Output, what: &str) {
    assert!(
        out.status.success(),
        "{what}: status {:?}: {}",
        out.status.code(),
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Runs `sph-sim ARGS`, asserts it succeeded, and returns its stdout.
pub fn stdout<S: AsRef<std::ffi::OsStr> + std::fmt::Debug>(args: &[S]) -> String {
    let out = output(args);
    assert_success(&out, &format!("sph-sim {args:?}"));
    String::from_utf8(out.stdout).expect("stdout is UTF-8")
}

/// Runs `sph-sim ARGS`, asserts it succeeded, and parses its stdout as JSON.
pub fn json<S: AsRef<std::ffi::OsStr> + std::fmt::Debug>(args: &[S]) -> serde_json::Value {
    let out = output(args);
    assert_success(&out, &format!("sph-sim {args:?}"));
    serde_json::from_slice(&out.stdout)
        .unwrap_or_else(|e| panic!("sph-sim {args:?}: stdout is not JSON: {e}"))
}

/// Runs `sph-sim ARGS`, expecting a refusal: returns its exit status and
/// stderr.
pub fn refused<S: AsRef<std::ffi::OsStr>>(args: &[S]) -> (Option<i32>, String) {
    let out = output(args);
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Compiles the C `sources` against sph-capi's static library
/// ([`capi_static_lib`]) and `crates/sph-capi/include/sph.h` plus
/// `includes`, as a C user would (C11, warnings are errors; `$CC`, else
/// `gcc`), into the executable `name` in `dir`, and returns its path.
pub fn c_program(dir: &Path, name: &str, sources: &[PathBuf], includes: &[PathBuf]) -> PathBuf {
    let cc = std::env::var("CC").unwrap_or_else(|_| "gcc".to_string());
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
    cmd.arg(format!("-I{}", repo("crates/sph-capi/include").display()));
    for i in includes {
        cmd.arg(format!("-I{}", i.display()));
    }
    cmd.args(sources).arg(capi_static_lib());
    cmd.args(["-lpthread", "-ldl", "-lm", "-o"]).arg(&exe);
    let out = cmd
        .output()
        .unwrap_or_else(|e| panic!("cannot run the C compiler `{cc}` (set CC): {e}"));
    assert!(
        out.status.success(),
        "{cc} failed on {name}:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    exe
}

/// Runs `program` with `input` on its stdin; asserts it succeeded and
/// returns its stdout.
pub fn run_with_input(program: &mut Command, input: &str) -> String {
    use std::io::Write as _;
    use std::process::Stdio;
    let mut child = program
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| panic!("{program:?}: {e}"));
    let mut stdin = child.stdin.take().expect("stdin");
    let text = input.to_string();
    let writer = std::thread::spawn(move || stdin.write_all(text.as_bytes()));
    let out = child.wait_with_output().expect("wait");
    writer.join().expect("writer thread").expect("write stdin");
    assert_success(&out, &format!("{program:?}"));
    String::from_utf8(out.stdout).expect("stdout is UTF-8")
}
