//! The four-motor robot of the board example alone (`examples/board-stm32f4`,
//! as `sph_scenario::four_motor` runs it): per 25 ms period the trapezoid
//! legs and the Mecanum inverse kinematics in `f32`, then four SP-H +
//! eq. 38 drives from the exported record through sph-core's count-based
//! step, each against its own plant; the report over semihosting. An image
//! of its own, so that its code does not change what the compiler makes of
//! the single-motor steps `scripts/firmware` budgets in `sph-firmware`.
#![no_std]
#![no_main]

use core::fmt::Write;
use cortex_m_rt::entry;
use sph_firmware::{exit, hard_fault_handler, Host};

hard_fault_handler!();

#[entry]
fn main() -> ! {
    let mut host = Host::new();
    let result = sph_scenario::four_motor::run(&mut host, true);
    if let Err(e) = &result {
        let _ = writeln!(host, "scenario failed: {e:?}");
    }
    exit(result.is_ok())
}
