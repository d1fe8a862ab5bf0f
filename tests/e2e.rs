//! The end-to-end tests of sph, one module per subject (harness:
//! `sph_tests`, in `common/`). Run them with `cargo test -p sph-tests`;
//! one subject with `cargo test -p sph-tests -- cli_paper::`.

mod cli;
mod cli_compare_tuned;
mod cli_paper;
mod committed_exports;
mod cross_language;
mod envelope_cli;
mod export_cli;
mod firmware_guide;
mod foxglove_layout;
mod identify_cli;
mod motor_config;
mod pil;
mod publish_metadata;
mod summary_current;
