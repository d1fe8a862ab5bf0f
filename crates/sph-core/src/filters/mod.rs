//! The discrete-time building blocks of the schemes: exact ZOH
//! discretisation, the delay line, the filters H(z) and C(z) and the
//! fixed-order filters of the comparison schemes.

pub(crate) mod biquad;
pub(crate) mod compensator;
pub(crate) mod controller;
pub(crate) mod delay;
pub(crate) mod iir;
pub(crate) mod zoh;
