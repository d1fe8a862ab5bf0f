//! Links sph-core into a `no_std`, `no_main` host binary (see Cargo.toml).
#![no_std]
#![no_main]

use core::hint::black_box;
use sph_core::{Drive, FrictionParams, InBand, Scheme, SmithConfig, SpH, SpPid, SpPidConfig};

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {}
}

#[no_mangle]
extern "C" fn rust_eh_personality() {}

#[no_mangle]
extern "C" fn main(_argc: i32, _argv: *const *const u8) -> i32 {
    let Ok(mut sph) = SpH::<f32, 4>::new(&SmithConfig::paper_exact()) else {
        return 1;
    };
    let Ok(mut drive) = Drive::<f32>::new(Some(FrictionParams::paper(InBand::HoldLoad)), 8.7) else {
        return 2;
    };
    let Ok(cfg) = SpPidConfig::paper_exact() else {
        return 3;
    };
    let Ok(mut pid) = SpPid::<f64, 4>::new(&cfg) else {
        return 4;
    };
    let mut acc = 0.0f32;
    for k in 0..100 {
        let r = black_box(k as f32 * 0.5);
        acc += sph.step_with(r, black_box(0.0), &mut drive).applied_v;
        acc += pid.step(r as f64, 0.0) as f32;
    }
    if black_box(acc).is_finite() {
        0
    } else {
        5
    }
}
