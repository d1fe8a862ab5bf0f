//! The `extern "C"` functions declared in `include/sph.h`: the only
//! `unsafe` code of sph (raw pointers from C). Every function checks its
//! pointers for NULL and the state for the init marker before use, and
//! never unwinds.
//!
//! # Safety (all functions)
//!
//! Non-NULL pointers must be valid and properly aligned for the pointed-to
//! type (`sph_sph_t` is 8-byte aligned); a state passed to anything but
//! `sph_sph_init` must have been initialised by it (a zero-filled state is
//! also accepted and reported as not initialised). A state must not be
//! used from two threads or interrupt levels at once.
#![allow(unsafe_code)]

use core::ffi::c_char;
use core::ptr::{addr_of, addr_of_mut};

use crate::{
    code, CoeffsC, Config, Controller, FaultC, SampleC, SignalsC, State, ABI_VERSION, STATE_SIZE,
};

/// The controller of an initialised `state`, or `None`.
///
/// # Safety
/// `state` is NULL or valid for reads and writes of a `State`.
unsafe fn controller<'a>(state: *mut State) -> Option<&'a mut Controller> {
    if state.is_null() {
        return None;
    }
    // Read the marker alone before forming a reference to the whole state,
    // so an uninitialised (e.g. zeroed) state is never viewed as a `State`.
    let magic = unsafe { addr_of!((*state).controller.magic).read() };
    if magic != crate::MAGIC {
        return None;
    }
    Some(unsafe { (*state).controller_mut() })
}

/// The controller of an initialised `state`, read-only, or `None`.
///
/// # Safety
/// `state` is NULL or valid for reads of a `State`.
unsafe fn controller_ref<'a>(state: *const State) -> Option<&'a Controller> {
    if state.is_null() {
        return None;
    }
    let magic = unsafe { addr_of!((*state).controller.magic).read() };
    if magic != crate::MAGIC {
        return None;
    }
    Some(unsafe { (*state).controller() })
}

/// `uint32_t sph_abi_version(void)`: [`ABI_VERSION`].
#[no_mangle]
pub extern "C" fn sph_abi_version() -> u32 {
    ABI_VERSION
}

/// `size_t sph_capacity(void)`: samples the controller's delay line holds
/// ([`DELAY_LINE`](crate::DELAY_LINE): 16, or 32 / 64 with the
/// `delay-line-32` / `delay-line-64` feature of the build).
#[no_mangle]
pub extern "C" fn sph_capacity() -> usize {
    crate::DELAY_LINE
}

/// `int32_t sph_delay_samples(double delay_s, double ts_s, uint32_t *out)`:
/// the samples a model delay of `delay_s` at sample time `ts_s` needs the
/// delay line to hold, `⌈delay_s/ts_s⌉` (compare with `sph_capacity()`).
///
/// # Safety
/// `out` is NULL or valid for writes of a `uint32_t`.
#[no_mangle]
pub unsafe extern "C" fn sph_delay_samples(delay_s: f64, ts_s: f64, out: *mut u32) -> i32 {
    if out.is_null() {
        return code::NULL_POINTER;
    }
    match crate::delay_samples(delay_s, ts_s) {
        Ok(n) => {
            unsafe { out.write(n) };
            code::OK
        }
        Err(e) => e,
    }
}

/// `size_t sph_sph_state_size(void)`: `sizeof(sph_sph_t)` as Rust sees it.
#[no_mangle]
pub extern "C" fn sph_sph_state_size() -> usize {
    STATE_SIZE
}

/// `size_t sph_sph_state_used(void)`: bytes of the state in use (the rest
/// is padding for future growth).
#[no_mangle]
pub extern "C" fn sph_sph_state_used() -> usize {
    crate::USED_STATE_SIZE
}

/// `const char *sph_strerror(int32_t code)`: static description of a result code.
#[no_mangle]
pub extern "C" fn sph_strerror(code: i32) -> *const c_char {
    crate::code_name(code).as_ptr().cast()
}

/// `int32_t sph_config_paper_exact(sph_config_t *out)`: the default design.
///
/// # Safety
/// `out` is NULL or valid for writes of a `sph_config_t`.
#[no_mangle]
pub unsafe extern "C" fn sph_config_paper_exact(out: *mut Config) -> i32 {
    if out.is_null() {
        return code::NULL_POINTER;
    }
    unsafe { out.write(Config::paper_exact()) };
    code::OK
}

/// `int32_t sph_config_paper(sph_config_t *out)`: the `paper` preset
/// (2-sample model delay of eq. 37).
///
/// # Safety
/// `out` is NULL or valid for writes of a `sph_config_t`.
#[no_mangle]
pub unsafe extern "C" fn sph_config_paper(out: *mut Config) -> i32 {
    if out.is_null() {
        return code::NULL_POINTER;
    }
    unsafe { out.write(Config::paper()) };
    code::OK
}

/// `int32_t sph_sph_init(sph_sph_t *state, const sph_config_t *config)`:
/// builds the controller into `state` (which may be uninitialised memory).
/// On error `state` is marked not initialised.
///
/// # Safety
/// `state` is NULL or valid for writes of a `sph_sph_t`; `config` is NULL
/// or valid for reads of a `sph_config_t`.
#[no_mangle]
pub unsafe extern "C" fn sph_sph_init(state: *mut State, config: *const Config) -> i32 {
    if state.is_null() {
        return code::NULL_POINTER;
    }
    if config.is_null() {
        unsafe { addr_of_mut!((*state).controller.magic).write(0) };
        return code::NULL_POINTER;
    }
    let config = unsafe { config.read() };
    match Controller::new(&config) {
        Ok(c) => {
            unsafe { state.write(State::new(c)) };
            code::OK
        }
        Err(e) => {
            unsafe { addr_of_mut!((*state).controller.magic).write(0) };
            e
        }
    }
}

/// `int32_t sph_sph_coeffs(const sph_config_t *config, sph_sph_coeffs_t *out)`:
/// the run-time coefficients of `config` (the `double` design work; a host
/// computes them once, a target only stores them).
///
/// # Safety
/// `config` is NULL or valid for reads of a `sph_config_t`; `out` is NULL
/// or valid for writes of a `sph_sph_coeffs_t`.
#[no_mangle]
pub unsafe extern "C" fn sph_sph_coeffs(config: *const Config, out: *mut CoeffsC) -> i32 {
    if config.is_null() || out.is_null() {
        return code::NULL_POINTER;
    }
    match CoeffsC::design(&unsafe { config.read() }) {
        Ok(c) => {
            unsafe { out.write(c) };
            code::OK
        }
        Err(e) => e,
    }
}

/// `int32_t sph_sph_init_coeffs(sph_sph_t *state, const sph_sph_coeffs_t *coeffs)`:
/// builds the controller into `state` from run-time coefficients, with
/// `float` operations only (no `double`, no division, no libm). On error
/// `state` is marked not initialised.
///
/// # Safety
/// `state` is NULL or valid for writes of a `sph_sph_t`; `coeffs` is NULL
/// or valid for reads of a `sph_sph_coeffs_t`.
#[no_mangle]
pub unsafe extern "C" fn sph_sph_init_coeffs(state: *mut State, coeffs: *const CoeffsC) -> i32 {
    if state.is_null() {
        return code::NULL_POINTER;
    }
    if coeffs.is_null() {
        unsafe { addr_of_mut!((*state).controller.magic).write(0) };
        return code::NULL_POINTER;
    }
    match Controller::from_coeffs(&unsafe { coeffs.read() }) {
        Ok(c) => {
            unsafe { state.write(State::new(c)) };
            code::OK
        }
        Err(e) => {
            unsafe { addr_of_mut!((*state).controller.magic).write(0) };
            e
        }
    }
}

/// `float sph_sph_step(sph_sph_t *state, float reference_rad, float measured_rad)`:
/// one sample from absolute motor angles (rad); returns the voltage to
/// apply (V). 0 if `state` is NULL or not initialised.
///
/// # Safety
/// See the module documentation.
#[no_mangle]
pub unsafe extern "C" fn sph_sph_step(
    state: *mut State,
    reference_rad: f32,
    measured_rad: f32,
) -> f32 {
    match unsafe { controller(state) } {
        Some(c) => c.step(reference_rad, measured_rad),
        None => 0.0,
    }
}

/// `float sph_sph_step_counts(sph_sph_t *state, int64_t reference_counts,
/// float reference_frac, int64_t measured_counts, float rad_per_count)`:
/// one sample from encoder pulses (reference = `reference_counts +
/// reference_frac` pulses), exact over any distance; returns the voltage to
/// apply (V). 0 if `state` is NULL or not initialised, or the sample is
/// refused (see `sph_sph_fault`).
///
/// # Safety
/// See the module documentation.
#[no_mangle]
pub unsafe extern "C" fn sph_sph_step_counts(
    state: *mut State,
    reference_counts: i64,
    reference_frac: f32,
    measured_counts: i64,
    rad_per_count: f32,
) -> f32 {
    match unsafe { controller(state) } {
        Some(c) => c.step_counts(
            reference_counts,
            reference_frac,
            measured_counts,
            rad_per_count,
        ),
        None => 0.0,
    }
}

/// `int32_t sph_sph_fault(const sph_sph_t *state, sph_fault_t *out)`: the
/// fault state of the input stage.
///
/// # Safety
/// See the module documentation; `out` is NULL or valid for writes.
#[no_mangle]
pub unsafe extern "C" fn sph_sph_fault(state: *const State, out: *mut FaultC) -> i32 {
    if state.is_null() || out.is_null() {
        return code::NULL_POINTER;
    }
    match unsafe { controller_ref(state) } {
        Some(c) => {
            unsafe { out.write(c.fault()) };
            code::OK
        }
        None => code::NOT_INITIALISED,
    }
}

/// `float sph_sph_step_sample(sph_sph_t *state, const sph_sample_t *sample)`:
/// one prepared sample straight into the control law (no input stage: no
/// NaN or jump guard); returns the voltage to apply (V). 0 if a pointer is
/// NULL or the state is not initialised.
///
/// # Safety
/// See the module documentation; `sample` is NULL or valid for reads.
#[no_mangle]
pub unsafe extern "C" fn sph_sph_step_sample(state: *mut State, sample: *const SampleC) -> f32 {
    if sample.is_null() {
        return 0.0;
    }
    let s = unsafe { sample.read() };
    match unsafe { controller(state) } {
        Some(c) => c.step_sample(&s),
        None => 0.0,
    }
}

/// `int32_t sph_sph_reset(sph_sph_t *state)`: back to the state after init.
///
/// # Safety
/// See the module documentation.
#[no_mangle]
pub unsafe extern "C" fn sph_sph_reset(state: *mut State) -> i32 {
    if state.is_null() {
        return code::NULL_POINTER;
    }
    match unsafe { controller(state) } {
        Some(c) => {
            c.reset();
            code::OK
        }
        None => code::NOT_INITIALISED,
    }
}

/// `int32_t sph_sph_signals(const sph_sph_t *state, sph_signals_t *out)`:
/// internal signals of the last step.
///
/// # Safety
/// See the module documentation; `out` is NULL or valid for writes.
#[no_mangle]
pub unsafe extern "C" fn sph_sph_signals(state: *const State, out: *mut SignalsC) -> i32 {
    if state.is_null() || out.is_null() {
        return code::NULL_POINTER;
    }
    match unsafe { controller_ref(state) } {
        Some(c) => {
            unsafe { out.write(c.signals()) };
            code::OK
        }
        None => code::NOT_INITIALISED,
    }
}
