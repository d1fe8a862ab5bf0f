//! Bytes → a sequence of calls on every scheme's step API (f32 and f64,
//! absolute, counts, through a friction-compensated drive under every
//! in-band rule, resets, restarts, runs of samples with the encoder blocked
//! — the drive's rest, pulse and stall paths).
//! Invariants: no panic, output finite and within ±V_sat; while the drive
//! reports a stall, the output is within ±V_f^min; an edge ends the stall.
#![no_main]

use std::sync::atomic::{AtomicU64, Ordering};

use libfuzzer_sys::fuzz_target;
use sph_core::{AnyScheme, Drive, FaultKind, FrictionParams, InBand, Scheme, SmithConfig, SCHEME_NAMES};

/// Step-API calls (steps and resets) made by this process; each power of two from 2²⁰ on is
/// reported on stderr (a campaign's size in calls, docs/testing.md).
static CALLS: AtomicU64 = AtomicU64::new(0);

fn count(n: u64) {
    let before = CALLS.fetch_add(n, Ordering::Relaxed);
    let after = before + n;
    if after >= 1 << 20 && after.leading_zeros() < before.leading_zeros() {
        eprintln!("step_api: {after} step-API calls");
    }
}

fn f64_at(d: &[u8], i: usize) -> f64 {
    let mut b = [0u8; 8];
    for (k, v) in b.iter_mut().enumerate() {
        *v = d.get(i + k).copied().unwrap_or(0);
    }
    f64::from_le_bytes(b)
}

fuzz_target!(|data: &[u8]| {
    let Some((&sel, rest)) = data.split_first() else { return };
    let name = SCHEME_NAMES[sel as usize % SCHEME_NAMES.len()];
    let in_band = InBand::ALL[(sel as usize / 8) % InBand::ALL.len()];
    let mut cfg = SmithConfig::paper_exact();
    if sel & 0x80 != 0 {
        cfg = SmithConfig::paper();
    }
    let mut a = AnyScheme::<f64, 4>::by_name(name, &cfg).unwrap();
    let mut b = AnyScheme::<f32, 4>::by_name(name, &cfg).unwrap();
    let mut drive = Drive::<f32>::new(Some(FrictionParams::paper(in_band)), 8.7).unwrap();
    let mut counts: i64 = 0;
    for chunk in rest.chunks(17) {
        let op = chunk[0];
        let x = f64_at(chunk, 1);
        let y = f64_at(chunk, 9);
        count(1);
        let out = match op % 8 {
            0 | 1 => a.step(x, y),
            2 => b.step_with(x as f32, y as f32, &mut drive).applied_v as f64,
            3 => {
                counts = y as i64;
                b.step_counts(x as i64, (y as f32).fract(), counts, core::f32::consts::FRAC_PI_2, &mut drive)
                    .applied_v as f64
            }
            4 => {
                a.reset();
                0.0
            }
            5 => {
                a.tracker().set_max_increment_rad(x);
                a.step(y, x)
            }
            _ => {
                // The encoder blocked for up to 255 samples (a held or
                // stalled motor): the reference `x` counts away, the
                // measurement stuck; then, with op 7, one edge.
                let reference = (x as i64) % 100_000;
                let mut v = 0.0f32;
                let n = chunk.get(9).copied().unwrap_or(0);
                count(u64::from(n) + 2);
                // Outside the 2-pulse band (the compensator's π rad).
                let outside = (reference.wrapping_sub(counts) as i32).unsigned_abs() > 2;
                for _ in 0..n {
                    let was_stalled = drive.stalled();
                    v = b
                        .step_counts(reference, 0.0, counts, core::f32::consts::FRAC_PI_2, &mut drive)
                        .applied_v;
                    assert!(v.is_finite() && v.abs() <= 8.7, "{name}: {v}");
                    // Stalled before and after (a re-synchronisation of the
                    // input stage ends a stall: it may have moved).
                    if was_stalled && drive.stalled() && outside && !b.fault_status().active {
                        assert!(v.abs() <= 0.9, "{name}: stalled at {v}");
                    }
                    if drive.stalled() {
                        let f = drive.fault_status(b.fault_status());
                        assert_eq!((f.active, f.last), (true, Some(FaultKind::Stall)));
                    }
                }
                if op % 8 == 7 {
                    // Two edges: the first may only re-synchronise the
                    // input stage after a refused sample; the second, taken
                    // from an accepted one, is an edge for sure.
                    let mut accepted = 0;
                    for _ in 0..2 {
                        counts = counts.wrapping_add(1);
                        v = b
                            .step_counts(reference, 0.0, counts, core::f32::consts::FRAC_PI_2, &mut drive)
                            .applied_v;
                        accepted += usize::from(!b.fault_status().active);
                    }
                    if accepted == 2 {
                        assert!(!drive.stalled(), "{name}: an edge ends the stall");
                    }
                }
                v as f64
            }
        };
        assert!(out.is_finite() && out.abs() <= 8.7, "{name}: {out}");
    }
});
