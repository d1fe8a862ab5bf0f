//! From the measurement to a control sample: encoders and the count
//! extender, and the input stage ([`Tracker`](crate::Tracker)) that turns
//! absolute angles into increments and refuses bad input with a fault.

pub(crate) mod encoder;
pub(crate) mod input;
