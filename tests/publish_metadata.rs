//! The publishing metadata of the workspace, read from `cargo metadata`:
//! every library crate carries what crates.io and docs.rs need (one
//! version, the license and its texts, a README, keywords, valid category
//! slugs, documentation, docs.rs settings, documented features), the path
//! dependencies between them carry the version `cargo package` writes, and
//! the Python package, the changelog and the crates name the same version
//! and repository. `cargo package` itself runs in `scripts/test`.

use serde_json::Value;
use sph_tests::{read_repo, root};
use std::collections::BTreeSet;
use std::process::Command;

/// The crates published on crates.io. A new workspace member is either
/// listed here (and so checked) or says `publish = false`.
const LIBRARY_CRATES: [&str; 5] = ["sph-core", "sph-design", "sph-sim", "sph-capi", "sph-hal"];

/// Members never published on crates.io: the Python bindings ship as the
/// wheel `sph`, the end-to-end tests and benchmarks stay in the repository.
const UNPUBLISHED: [&str; 3] = ["sph-py", "sph-tests", "sph-benches"];

/// The license expression of every crate and of the Python package.
const LICENSE: &str = "MIT OR Apache-2.0";

/// crates.io category slugs (<https://crates.io/category_slugs>) that sph's
/// crates may use.
const CATEGORY_SLUGS: [&str; 13] = [
    "algorithms",
    "api-bindings",
    "command-line-utilities",
    "development-tools::ffi",
    "embedded",
    "external-ffi-bindings",
    "hardware-support",
    "mathematics",
    "no-std",
    "no-std::no-alloc",
    "science",
    "science::robotics",
    "simulation",
];

fn metadata() -> Value {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = Command::new(cargo)
        .current_dir(root())
        .args(["metadata", "--format-version", "1", "--no-deps", "--locked"])
        .output()
        .expect("cargo metadata runs");
    assert!(
        out.status.success(),
        "cargo metadata failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("cargo metadata prints JSON")
}

fn packages(meta: &Value) -> Vec<&Value> {
    meta["packages"]
        .as_array()
        .expect("packages")
        .iter()
        .collect()
}

fn package<'a>(meta: &'a Value, name: &str) -> &'a Value {
    packages(meta)
        .into_iter()
        .find(|p| p["name"] == name)
        .unwrap_or_else(|| panic!("{name} is a workspace member"))
}

fn str_of<'a>(p: &'a Value, key: &str) -> &'a str {
    p[key]
        .as_str()
        .unwrap_or_else(|| panic!("{}: `{key}` is set", p["name"]))
}

fn strings(p: &Value, key: &str) -> Vec<String> {
    p[key]
        .as_array()
        .unwrap_or_else(|| panic!("{}: `{key}` is a list", p["name"]))
        .iter()
        .map(|v| v.as_str().expect("string").to_string())
        .collect()
}

/// The directory holding a package's Cargo.toml.
fn crate_dir(p: &Value) -> std::path::PathBuf {
    std::path::Path::new(str_of(p, "manifest_path"))
        .parent()
        .expect("manifest has a directory")
        .to_path_buf()
}

/// The one version of the workspace: every member's.
fn workspace_version(meta: &Value) -> String {
    let versions: BTreeSet<&str> = packages(meta)
        .iter()
        .map(|p| str_of(p, "version"))
        .collect();
    assert_eq!(
        versions.len(),
        1,
        "one version for every member, got {versions:?}"
    );
    versions.into_iter().next().unwrap().to_string()
}

#[test]
fn the_published_set_is_the_library_crates() {
    let meta = metadata();
    let mut published = BTreeSet::new();
    for p in packages(&meta) {
        let name = str_of(p, "name");
        // `publish = false` is an empty registry list; unset is null.
        let unpublished = p["publish"].as_array().is_some_and(|r| r.is_empty());
        if !unpublished {
            published.insert(name.to_string());
        }
        if UNPUBLISHED.contains(&name) {
            assert!(unpublished, "{name} has `publish = false`");
        }
    }
    let want: BTreeSet<String> = LIBRARY_CRATES.iter().map(|s| s.to_string()).collect();
    assert_eq!(published, want, "the crates.io set");
}

#[test]
fn every_library_crate_has_its_crates_io_and_docs_rs_metadata() {
    let meta = metadata();
    let version = workspace_version(&meta);
    let repository = str_of(package(&meta, "sph-core"), "repository").to_string();
    assert!(
        repository.starts_with("https://"),
        "repository URL: {repository}"
    );
    let root_mit = read_repo("LICENSE-MIT");
    let root_apache = read_repo("LICENSE-APACHE");
    assert!(root_mit.contains("Permission is hereby granted, free of charge"));
    assert!(
        root_apache.contains("Apache License") && root_apache.contains("Version 2.0, January 2004")
    );
    assert!(
        root_apache.contains("END OF TERMS AND CONDITIONS"),
        "the full Apache-2.0 text"
    );

    for name in LIBRARY_CRATES {
        let p = package(&meta, name);
        let dir = crate_dir(p);
        assert_eq!(str_of(p, "version"), version, "{name}: version");
        assert_eq!(str_of(p, "license"), LICENSE, "{name}: license");
        assert_eq!(str_of(p, "repository"), repository, "{name}: repository");
        assert_eq!(str_of(p, "homepage"), repository, "{name}: homepage");
        assert_eq!(
            str_of(p, "documentation"),
            format!("https://docs.rs/{name}"),
            "{name}: documentation"
        );
        assert!(!str_of(p, "description").is_empty(), "{name}: description");
        assert!(
            !str_of(p, "rust_version").is_empty(),
            "{name}: rust-version"
        );

        // The README that crates.io shows, in the crate (so it is packaged).
        let readme = dir.join(str_of(p, "readme"));
        let text = std::fs::read_to_string(&readme)
            .unwrap_or_else(|e| panic!("{name}: readme {}: {e}", readme.display()));
        assert!(readme.starts_with(&dir), "{name}: readme inside the crate");
        assert_eq!(
            text.lines().next(),
            Some(format!("# {name}").as_str()),
            "{name}: README title"
        );
        assert!(text.contains(LICENSE), "{name}: README states the license");

        // Both license texts, identical to the repository's.
        for (file, want) in [("LICENSE-MIT", &root_mit), ("LICENSE-APACHE", &root_apache)] {
            let got = std::fs::read_to_string(dir.join(file))
                .unwrap_or_else(|e| panic!("{name}: {file}: {e}"));
            assert_eq!(&got, want, "{name}: {file} is the repository's");
        }

        // crates.io: at most 5 keywords of at most 20 characters, ASCII
        // alphanumerics, `_`, `-` or `+`, starting with a letter.
        let keywords = strings(p, "keywords");
        assert!(
            (1..=5).contains(&keywords.len()),
            "{name}: 1 to 5 keywords, got {keywords:?}"
        );
        for k in &keywords {
            let ok = k.len() <= 20
                && k.starts_with(|c: char| c.is_ascii_alphabetic())
                && k.chars()
                    .all(|c| c.is_ascii_alphanumeric() || "_-+".contains(c));
            assert!(ok, "{name}: keyword {k:?} is not valid on crates.io");
        }
        let categories = strings(p, "categories");
        assert!(
            (1..=5).contains(&categories.len()),
            "{name}: 1 to 5 categories"
        );
        for c in &categories {
            assert!(
                CATEGORY_SLUGS.contains(&c.as_str()),
                "{name}: category {c:?} is not a crates.io slug"
            );
        }

        let docs_rs = &p["metadata"]["docs"]["rs"];
        assert!(docs_rs.is_object(), "{name}: [package.metadata.docs.rs]");
        let features = p["features"].as_object().expect("features");
        let named: Vec<&String> = features.keys().filter(|f| *f != "default").collect();
        if !named.is_empty() {
            assert!(
                docs_rs["all-features"] == true || docs_rs["features"].is_array(),
                "{name}: docs.rs builds with its features"
            );
        }

        // Every feature is documented where it is declared: a `##` comment
        // line right above it in [features].
        let manifest = std::fs::read_to_string(str_of(p, "manifest_path")).expect("manifest");
        let lines: Vec<&str> = manifest.lines().collect();
        for f in named {
            let at = lines
                .iter()
                .position(|l| l.starts_with(&format!("{f} = ")))
                .unwrap_or_else(|| panic!("{name}: feature {f} in [features]"));
            assert!(
                at > 0 && lines[at - 1].starts_with("## "),
                "{name}: feature {f} has a `##` doc comment above it"
            );
        }

        // Dependencies on other members: a path for the workspace and the
        // workspace's version for the published manifest.
        for dep in p["dependencies"].as_array().expect("dependencies") {
            if dep["path"].is_string() {
                let dep_name = str_of(dep, "name");
                assert!(
                    LIBRARY_CRATES.contains(&dep_name) || dep["kind"] == "dev",
                    "{name} depends on the unpublished {dep_name}"
                );
                if dep["kind"] != "dev" {
                    assert_eq!(
                        str_of(dep, "req"),
                        format!("^{version}"),
                        "{name} -> {dep_name}: `version =` of the path dependency"
                    );
                }
            }
        }
    }

    // sph-core runs on the Cortex-M4F: docs.rs documents that target too.
    let core_targets = strings(
        &package(&meta, "sph-core")["metadata"]["docs"]["rs"],
        "targets",
    );
    assert!(
        core_targets.iter().any(|t| t == "thumbv7em-none-eabihf"),
        "sph-core docs.rs targets: {core_targets:?}"
    );
}

#[test]
fn the_python_package_and_changelog_agree_with_the_crates() {
    let meta = metadata();
    let version = workspace_version(&meta);
    let repository = str_of(package(&meta, "sph-core"), "repository").to_string();

    // pyproject.toml takes its version from Cargo (maturin's dynamic
    // version: sph-py's, the workspace's) and names the same repository.
    let pyproject = read_repo("pyproject.toml");
    assert!(
        pyproject.contains("dynamic = [\"version\"]"),
        "pyproject.toml reads its version from Cargo"
    );
    assert!(
        !pyproject
            .lines()
            .any(|l| l.trim_start().starts_with("version =")),
        "pyproject.toml states no version of its own"
    );
    assert!(
        pyproject.contains(&format!("license = \"{LICENSE}\"")),
        "pyproject license"
    );
    for line in pyproject.lines().filter(|l| l.contains("https://")) {
        assert!(
            line.contains(&repository),
            "pyproject URL is the repository's: {line}"
        );
    }
    assert!(
        pyproject.contains(&format!("Repository = \"{repository}\"")),
        "pyproject names the repository"
    );

    // Keep a Changelog: an Unreleased section and one for this version,
    // with their link references under the repository.
    let changelog = read_repo("CHANGELOG.md");
    assert!(changelog.starts_with("# Changelog\n"), "CHANGELOG.md title");
    let unreleased = changelog
        .find("\n## [Unreleased]\n")
        .expect("## [Unreleased]");
    let this = changelog
        .find(&format!("\n## [{version}]"))
        .unwrap_or_else(|| panic!("## [{version}] in CHANGELOG.md"));
    assert!(unreleased < this, "[Unreleased] comes first");
    for tag in ["Unreleased".to_string(), version.clone()] {
        let reference = changelog
            .lines()
            .find(|l| l.starts_with(&format!("[{tag}]: ")))
            .unwrap_or_else(|| panic!("link reference [{tag}]"));
        assert!(
            reference.contains(&repository),
            "[{tag}] links into the repository: {reference}"
        );
    }
}
