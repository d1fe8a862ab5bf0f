//! Bytes → the scenario parser. Invariants: no panic; a scenario that
//! parses is valid, prints as TOML, and that TOML parses back to the same
//! scenario; a refusal is a one-line message naming a key.
//!
//! The first bytes also draw a value for every `[faults]` key (in range, at
//! its edges, outside, not finite, of the wrong type), merged over the
//! text's scenario; a short run of what that accepts must not panic, and
//! its only errors are typed ones.
#![no_main]

use libfuzzer_sys::fuzz_target;
use sph_sim::{simulate, Scenario, SchemeName};

/// Numbers a fault key is tried with: zeros, small, edges of the ranges
/// (`Ts` = 25 ms), beyond them, not finite.
const NUMBERS: [&str; 16] = [
    "0", "1e-3", "0.01", "0.05", "0.2", "0.5", "0.999", "1", "1.5", "3", "0.0125", "0.025",
    "-0.01", "nan", "inf", "1e9",
];

/// Every `[faults]` key, and whether it holds a name (`Some(names)`) or a
/// number.
const FAULT_KEYS: [(&str, Option<&[&str]>); 13] = [
    ("faults.sample_jitter_s", None),
    ("faults.missed_sample_rate", None),
    ("faults.missed_sample_burst", None),
    (
        "faults.overrun_mode",
        Some(&["told", "late", "lost", "fast"]),
    ),
    ("faults.compute_latency_s", None),
    ("faults.encoder_glitch_rate", None),
    ("faults.encoder_drop_rate", None),
    ("faults.encoder_extra_rate", None),
    (
        "faults.stall_wheel",
        Some(&["none", "fl", "fr", "bl", "br", "x"]),
    ),
    ("faults.stall_from_s", None),
    ("faults.stall_to_s", None),
    ("faults.extra_delay_s", None),
    ("faults.backlash_rad", None),
];

fn check_text(text: &str) {
    match Scenario::from_toml_str(text) {
        Ok(s) => {
            s.validate().expect("a parsed scenario is valid");
            let t = s.to_toml().expect("prints as TOML");
            let back = Scenario::from_toml_str(&t).expect("its own TOML parses");
            assert_eq!(back.to_toml().expect("prints"), t, "round trip");
        }
        Err(e) => one_line(&e.to_string()),
    }
}

fn one_line(msg: &str) {
    assert!(
        !msg.is_empty() && !msg.contains('\n'),
        "one-line error: {msg:?}"
    );
}

fuzz_target!(|data: &[u8]| {
    let n = FAULT_KEYS.len();
    let (head, rest) = data.split_at(data.len().min(n + 1));
    if let Ok(text) = std::str::from_utf8(rest) {
        check_text(text);
    }
    if head.len() < n + 1 {
        return;
    }
    // A short run (0.1 m, 0.5 s hold) with one draw for each fault key:
    // a byte picks the value (the high bit: the key left out).
    let mut sets = vec![
        "trajectory.distance_m=0.1".to_string(),
        "trajectory.hold_s=0.5".to_string(),
    ];
    for (b, (key, names)) in head.iter().zip(FAULT_KEYS) {
        if b & 0x80 != 0 {
            continue;
        }
        let v = match names {
            Some(names) if b & 0x40 == 0 => {
                format!("\"{}\"", names[usize::from(*b) % names.len()])
            }
            _ if b & 0x20 != 0 && names.is_none() => "true".to_string(),
            _ => NUMBERS[usize::from(*b) % NUMBERS.len()].to_string(),
        };
        sets.push(format!("{key}={v}"));
    }
    match Scenario::paper().with_assignments(&sets) {
        Ok(s) => {
            s.validate().expect("an accepted scenario is valid");
            let scheme =
                [SchemeName::SpH, SchemeName::SpPid, SchemeName::Sp][usize::from(head[n]) % 3];
            if let Err(e) = simulate(&s, Some(scheme)) {
                one_line(&e.to_string());
            }
        }
        Err(e) => one_line(&e.to_string()),
    }
});
