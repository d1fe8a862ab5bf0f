//! From the scheme's command to the voltage at the motor: the
//! [`Actuator`](crate::Actuator) trait, saturation, the friction
//! compensator of eq. 38 and its design rules, and the
//! [`Drive`](crate::Drive) that composes them.

pub(crate) mod actuator;
pub(crate) mod drive;
pub(crate) mod friction;
pub(crate) mod friction_design;
pub(crate) mod saturation;
