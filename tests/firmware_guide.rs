//! docs/your-motor-firmware.md runs as written: every `sph-sim` command of
//! its `sh` blocks runs from the repository root and succeeds, and what an
//! `--out` writes (here into a scratch file) is the committed file it names.

use std::path::PathBuf;

use sph_tests::{assert_success, read_repo, repo, root, scratch_dir, sph_sim};

const PREFIX: &str = "cargo run --release -p sph-sim -- ";

/// The lines of the guide's ```sh blocks.
fn sh_lines(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut inside = false;
    for line in text.lines() {
        match line.trim() {
            "```sh" => inside = true,
            "```" => inside = false,
            l if inside && !l.is_empty() => out.push(l.to_string()),
            _ => {}
        }
    }
    out
}

#[test]
fn the_guides_sph_sim_commands_run_and_write_the_committed_files() {
    let guide = read_repo("docs/your-motor-firmware.md");
    let commands: Vec<String> = sh_lines(&guide)
        .into_iter()
        .filter_map(|l| l.strip_prefix(PREFIX).map(str::to_string))
        .collect();
    assert!(commands.len() >= 3, "{commands:?}");
    let scratch = scratch_dir("guide");
    let mut compared = 0;
    for (i, c) in commands.iter().enumerate() {
        let mut args: Vec<String> = c.split_whitespace().map(str::to_string).collect();
        let mut committed: Option<PathBuf> = None;
        if let Some(k) = args.iter().position(|a| a == "--out") {
            let path = args[k + 1].clone();
            committed = Some(repo(&path));
            args[k + 1] = scratch.join(format!("{i}.out")).display().to_string();
        }
        let out = sph_sim().args(&args).current_dir(root()).output().unwrap();
        assert_success(&out, &format!("sph-sim {c}"));
        if let Some(path) = committed {
            let written = std::fs::read_to_string(scratch.join(format!("{i}.out"))).unwrap();
            let want = std::fs::read_to_string(&path).unwrap();
            assert!(written == want, "sph-sim {c}: {} differs", path.display());
            compared += 1;
        }
    }
    assert_eq!(compared, 2, "the Rust and the C record");
    let _ = std::fs::remove_dir_all(&scratch);
}
