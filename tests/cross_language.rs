//! One controller, four builds, the same bits: SP-H with the shipped
//! friction rule (`hold-load-pulse`), from the committed paper record,
//! stepped through the count-based input stage on one fixed sequence of
//! encoder counts and references, gives bit-identical outputs (command,
//! applied, linear, H and d̂, all `f32`) in
//!
//! - Rust: sph-core's `SpH<f32, 4, ()>` from `examples/scenario/src/controller_coeffs.rs`;
//! - C: a C program against sph-capi's static library with
//!   `crates/sph-capi/tests/c/coeffs_paper.h` (`tests/c/cross_language.c`);
//! - the firmware's host twin (`examples/firmware-host`, the program
//!   `scripts/firmware` compares with the firmware under QEMU), whose
//!   closed loop produced the sequence.
//!
//! The sequence is the twin's own run of the paper's experiment (541
//! samples: the 1 m trapezoid, a 15° climb, stiction, the 4-pulse encoder):
//! its measured counts as it reports them, and its references formed here
//! from the same trajectory as the twin forms them. The two records are
//! `sph-sim export paper`'s Rust and C output (`committed_exports`).
//!
//! The Python module has no `f32` controller: its leg is `f64`. The same
//! sequence through sph-core's `SpH<f64>` with the design `sph.SPH` builds
//! (the paper's exact-delay plant, eq. 38 with `hold-load-pulse`, ±8.7 V) and
//! through `sph.SPH` gives the same `f64` bits. The sequence and both
//! builds' outputs are committed in `tests/data/cross_language.txt` (this
//! test checks it is current; `SPH_BLESS=1` rewrites it), which the Python
//! suite's `test_cross_language.py` replays through `sph` (the test command
//! runs it with the rest of the Python suite, against the `sph` it has just
//! built).

use std::fmt::Write as _;
use std::process::Command;

use sph_core::{
    Drive, Encoder, FrictionParams, InBand, MotorPhysics, Plant, Scheme, SmithConfig, SpH,
    Trapezoid,
};
use sph_tests::{c_program, firmware_host_bin, read_repo, repo, run_with_input, scratch_dir};

mod record {
    include!("../examples/scenario/src/controller_coeffs.rs");
}

/// One sample's inputs, as the firmware reads them (the `f64` build gets
/// the reference's fraction before its rounding to `f32`).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Input {
    reference_counts: i64,
    reference_frac: f32,
    reference_frac_f64: f64,
    measured_counts: i64,
}

/// One sample's outputs: the counts the controller saw, then the bits of
/// command, applied, linear, H and d̂ (V).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Output {
    counts: i64,
    bits: [u32; 5],
}

impl Output {
    /// `counts hex hex hex hex hex`, as the C leg and the twin print them.
    fn parse(fields: &[&str]) -> Output {
        assert_eq!(fields.len(), 6, "{fields:?}");
        let mut bits = [0u32; 5];
        for (b, f) in bits.iter_mut().zip(&fields[1..]) {
            *b = u32::from_str_radix(f, 16).unwrap_or_else(|e| panic!("{f}: {e}"));
        }
        Output {
            counts: fields[0].parse().unwrap(),
            bits,
        }
    }
}

/// The twin's production-path run (`p k counts ...` lines of its report):
/// its outputs, in sample order.
fn twin_run() -> Vec<Output> {
    let out = Command::new(firmware_host_bin())
        .output()
        .expect("run sph-firmware-host");
    assert!(
        out.status.success(),
        "sph-firmware-host: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("in_band: hold-load-pulse"), "{text}");
    let mut runs = Vec::new();
    for line in text.lines() {
        let f: Vec<&str> = line.split_whitespace().collect();
        if f.first() == Some(&"p") {
            assert_eq!(f[1].parse::<usize>().unwrap(), runs.len(), "{line}");
            runs.push(Output::parse(&f[2..]));
        }
    }
    runs
}

/// The references of the twin's run at samples `0..n` (the paper's
/// experiment: 1 m at 100 mm/s and 200 mm/s², 3 s hold, as motor angle in
/// pulses of the 4-pulse encoder, split into whole pulses and an `f32`
/// fraction), with the twin's measured counts.
fn inputs(twin: &[Output]) -> Vec<Input> {
    let trajectory = Trapezoid::new(1.0, 0.1, 0.2, 3.0).unwrap();
    let rad_per_m = 1.0 / MotorPhysics::paper().travel_m_per_rad();
    let rad_per_count = Encoder::paper().rad_per_count();
    twin.iter()
        .enumerate()
        .map(|(k, o)| {
            let reference_rad = rad_per_m * trajectory.position(k as f64 * record::CONTROLLER_TS_S);
            let pulses = reference_rad / rad_per_count;
            let whole = pulses.floor();
            Input {
                reference_counts: whole as i64,
                reference_frac: (pulses - whole) as f32,
                reference_frac_f64: pulses - whole,
                measured_counts: o.counts,
            }
        })
        .collect()
}

/// The Rust leg: sph-core from the Rust record.
fn rust_run(inputs: &[Input]) -> Vec<Output> {
    let mut ctl = record::controller_sph::<4>().unwrap();
    let mut drive = record::controller_drive().unwrap();
    inputs
        .iter()
        .map(|i| {
            let a = ctl.step_counts(
                i.reference_counts,
                i.reference_frac,
                i.measured_counts,
                record::CONTROLLER_RAD_PER_COUNT,
                &mut drive,
            );
            let s = ctl.signals();
            Output {
                counts: i.measured_counts,
                bits: [
                    s.command_v.to_bits(),
                    a.applied_v.to_bits(),
                    a.linear_v.to_bits(),
                    s.h_v.to_bits(),
                    s.disturbance_estimate_v.to_bits(),
                ],
            }
        })
        .collect()
}

/// The `f64` leg: sph-core's `SpH<f64>` with the design `sph.SPH(Plant.paper(),
/// friction=FrictionCompensator.paper("hold-load-pulse"))` builds; per
/// sample the bits of command, applied, linear, H and d̂.
fn rust_f64_run(inputs: &[Input]) -> Vec<[u64; 5]> {
    // As sph.SPH designs it: the exact-delay model, Ts = 25 ms, Kp from the
    // paper's default poles, Kd = 0, λ = 50 ms, Tustin, ±8.7 V.
    let mut cfg = SmithConfig::exact(Plant::paper(), 0.025).unwrap();
    cfg.gains.kd = 0.0;
    let mut ctl = SpH::<f64, 4>::new(&cfg).unwrap();
    let mut drive =
        Drive::<f64>::new(Some(FrictionParams::paper(InBand::HoldLoadPulse)), 8.7).unwrap();
    inputs
        .iter()
        .map(|i| {
            let a = ctl.step_counts(
                i.reference_counts,
                i.reference_frac_f64,
                i.measured_counts,
                Encoder::paper().rad_per_count(),
                &mut drive,
            );
            let s = ctl.signals();
            [
                s.command_v.to_bits(),
                a.applied_v.to_bits(),
                a.linear_v.to_bits(),
                s.h_v.to_bits(),
                s.disturbance_estimate_v.to_bits(),
            ]
        })
        .collect()
}

/// The committed vectors: one line a sample, `k reference_counts
/// reference_frac(f32 bits) reference_frac(f64 bits) measured_counts`, the
/// five `f32` outputs' bits and the five `f64` outputs' bits.
fn vectors(inputs: &[Input], f32_out: &[Output], f64_out: &[[u64; 5]]) -> String {
    let mut t = String::from(
        "# The cross-language vectors of SP-H with eq. 38 (hold-load-pulse): written by\n\
         # tests/cross_language.rs (SPH_BLESS=1 cargo test -p sph-tests -- cross_language),\n\
         # replayed by tests/python/test_cross_language.py. Inputs: the firmware host\n\
         # twin's run of the paper's experiment. Columns: k reference_counts\n\
         # reference_frac_f32_bits reference_frac_f64_bits measured_counts, then the bits\n\
         # of command_v applied_v linear_v h_v disturbance_estimate_v in f32, then in f64.\n",
    );
    for (k, ((i, a), b)) in inputs.iter().zip(f32_out).zip(f64_out).enumerate() {
        let _ = write!(
            t,
            "{k} {} {:08x} {:016x} {}",
            i.reference_counts,
            i.reference_frac.to_bits(),
            i.reference_frac_f64.to_bits(),
            i.measured_counts
        );
        for w in a.bits {
            let _ = write!(t, " {w:08x}");
        }
        for w in b {
            let _ = write!(t, " {w:016x}");
        }
        t.push('\n');
    }
    t
}

/// The C leg: `tests/c/cross_language.c` against sph-capi and the C record.
fn c_run(inputs: &[Input]) -> Vec<Output> {
    let dir = scratch_dir("cross-language-c");
    let exe = c_program(
        &dir,
        "cross_language",
        &[repo("tests/c/cross_language.c")],
        &[repo("crates/sph-capi/tests/c")],
    );
    let stdin: String = inputs
        .iter()
        .map(|i| {
            format!(
                "{} {:08x} {}\n",
                i.reference_counts,
                i.reference_frac.to_bits(),
                i.measured_counts
            )
        })
        .collect();
    let text = run_with_input(&mut Command::new(&exe), &stdin);
    std::fs::remove_dir_all(&dir).unwrap();
    text.lines()
        .map(|l| Output::parse(&l.split_whitespace().collect::<Vec<_>>()))
        .collect()
}

/// The first sample where `got` differs from `want`, for the message.
fn first_difference(want: &[Output], got: &[Output]) -> Option<(usize, Output, Output)> {
    want.iter()
        .zip(got)
        .enumerate()
        .find(|(_, (a, b))| a != b)
        .map(|(k, (a, b))| (k, *a, *b))
}

#[test]
fn rust_c_and_the_firmware_twin_give_the_same_bits() {
    let twin = twin_run();
    assert_eq!(twin.len(), 541, "1 m trapezoid and 3 s hold at 25 ms");
    let inputs = inputs(&twin);
    // The sequence exercises what it claims: the reference moves 1 m
    // (1,256 pulses of 0.796 mm), the loop follows it, and the
    // friction rule acts (applied ≠ linear on some samples, the kick's
    // pulse at the end of the hold inside the band).
    let last = inputs.last().unwrap();
    assert_eq!(last.reference_counts, 1256, "{last:?}");
    assert!(
        (last.reference_counts - last.measured_counts).abs() <= 2,
        "{last:?}"
    );
    let acting = twin.iter().filter(|o| o.bits[1] != o.bits[2]).count();
    assert!(acting > 10, "the friction rule acted on {acting} samples");

    let rust = rust_run(&inputs);
    assert_eq!(rust.len(), twin.len());
    assert!(
        rust == twin,
        "Rust vs firmware twin: first difference (sample, twin, rust) {:?}",
        first_difference(&twin, &rust)
    );
    let c = c_run(&inputs);
    assert_eq!(c.len(), twin.len());
    assert!(
        c == twin,
        "C vs firmware twin: first difference (sample, twin, C) {:?}",
        first_difference(&twin, &c)
    );

    // The f64 build on the same inputs: finite, and the friction rule acts
    // there too (what the Python leg then checks bit for bit).
    let wide = rust_f64_run(&inputs);
    assert!(wide
        .iter()
        .flatten()
        .all(|b| f64::from_bits(*b).is_finite()));
    let acting = wide.iter().filter(|b| b[1] != b[2]).count();
    assert!(
        acting > 10,
        "f64: the friction rule acted on {acting} samples"
    );
    let text = vectors(&inputs, &twin, &wide);
    let rel = "tests/data/cross_language.txt";
    if std::env::var_os("SPH_BLESS").is_some() {
        std::fs::create_dir_all(repo("tests/data")).unwrap();
        std::fs::write(repo(rel), &text).unwrap();
    }
    assert!(
        read_repo(rel) == text,
        "{rel} is stale: run `SPH_BLESS=1 cargo test -p sph-tests -- cross_language`"
    );
}
