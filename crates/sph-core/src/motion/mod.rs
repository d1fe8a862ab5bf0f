//! What the robot is asked to do: reference trajectories and the Mecanum
//! kinematics that turn a body motion into wheel angles.

pub(crate) mod kinematics;
pub(crate) mod trajectory;
