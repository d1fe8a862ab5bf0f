//! The processor-in-the-loop image: the board example's four controllers
//! (`sph_scenario::pil`, the exported record with its in-band rule) stepped
//! by the host simulator over UART0 (QEMU's `-serial stdio`), one request and
//! one reply per controller step (protocol: `sph_scenario::pil`). Run by
//! `sph-sim run --controller qemu`, never by hand.
#![no_std]
#![no_main]

use core::fmt::Write;
use cortex_m_rt::entry;
use sph_firmware::{exit, hard_fault_handler, Host};
use sph_scenario::pil::{hello_line, Pil, Request, OP_HELD, OP_QUIT, OP_STEP, REQUEST_BYTES};

hard_fault_handler!();

/// UART0 of the MPS2 (CMSDK APB UART), which QEMU connects to `-serial`.
const UART0: usize = 0x4000_4000;
const DATA: usize = UART0;
const STATE: usize = UART0 + 0x4;
const CTRL: usize = UART0 + 0x8;
const BAUDDIV: usize = UART0 + 0x10;
const STATE_TX_FULL: u32 = 1;
const STATE_RX_FULL: u32 = 2;

fn reg_read(addr: usize) -> u32 {
    // SAFETY: `addr` is one of UART0's registers (word-aligned MMIO).
    #[allow(unsafe_code)]
    unsafe {
        core::ptr::read_volatile(addr as *const u32)
    }
}

fn reg_write(addr: usize, v: u32) {
    // SAFETY: `addr` is one of UART0's registers (word-aligned MMIO).
    #[allow(unsafe_code)]
    unsafe {
        core::ptr::write_volatile(addr as *mut u32, v)
    }
}

/// Enables UART0's transmitter and receiver.
fn uart_init() {
    reg_write(BAUDDIV, 16);
    reg_write(CTRL, 0b11);
}

/// Fills `buf` from UART0 (polling).
fn read_exact(buf: &mut [u8]) {
    for b in buf.iter_mut() {
        while reg_read(STATE) & STATE_RX_FULL == 0 {}
        *b = reg_read(DATA) as u8;
    }
}

/// Writes `bytes` to UART0 (polling).
fn write_all(bytes: &[u8]) {
    for &b in bytes {
        while reg_read(STATE) & STATE_TX_FULL != 0 {}
        reg_write(DATA, u32::from(b));
    }
}

/// A [`Write`] over UART0.
struct Uart;

impl Write for Uart {
    fn write_str(&mut self, s: &str) -> core::fmt::Result {
        write_all(s.as_bytes());
        Ok(())
    }
}

#[entry]
fn main() -> ! {
    let mut host = Host::new();
    let Ok(mut pil) = Pil::new() else {
        let _ = writeln!(host, "pil: cannot build the controller");
        exit(false)
    };
    uart_init();
    if hello_line(&mut Uart).is_err() {
        exit(false)
    }
    let mut buf = [0u8; REQUEST_BYTES];
    loop {
        // A request starts with its op byte: anything else before it (QEMU
        // can hand over a NUL before the host's first byte) is skipped.
        let mut op = [0u8; 1];
        read_exact(&mut op);
        if !matches!(op[0], OP_STEP | OP_HELD | OP_QUIT) {
            continue;
        }
        buf[0] = op[0];
        read_exact(&mut buf[1..]);
        let req = Request::decode(&buf);
        if req.op == OP_QUIT {
            exit(true)
        }
        let Some(reply) = pil.step(&req) else {
            let _ = writeln!(host, "pil: bad request op {} motor {}", req.op, req.motor);
            exit(false)
        };
        write_all(&reply.encode());
    }
}
