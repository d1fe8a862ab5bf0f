//! The plant: a rigid Mecanum chassis on an inclined plane, four motors,
//! each with its own continuous input delay, saturation, viscous and
//! Coulomb friction and stiction, under perfect grip.
//!
//! One file per idea:
//!
//! | file | idea |
//! |---|---|
//! | `model.rs` | the parameters ([`RobotModel`], [`MotorModel`]), the wheel matrix `K`, gravity |
//! | `dynamics.rs` | the plant in its present inputs (`Plant`): the forces, the constrained acceleration and the static friction in given wheel modes |
//! | `state.rs` | the physics state and the wheel modes ([`WheelMode`]: stuck, slipping forward or backward) |
//! | `friction.rs` | the choice of wheel modes at an event: which wheels stick or slip |
//! | `backlash.rs` | the dead zone between each motor and its wheel: rotors out of contact, impacts, separation; contacts and wheel modes chosen together |
//! | `integrate.rs` | the choice of integrator ([`Integrator`]), the events of a state and their hand-over to `friction`, the RK4 reference |
//! | `exponential.rs` | the default integrator: exact exponential steps, Lawson RK4 while turning |
//! | `robot.rs` | the simulated robot ([`Robot`], all of its methods): delayed commands, `advance_to` |
//! | `linalg.rs` | small dense linear algebra: the solve, 3×3 products, the step matrices `e^{Ah}`, `φ₁`, `φ₂` |
//! | `trig.rs` | sine and cosine of small angles |
//!
//! # Model
//!
//! **Coordinates.** World (plane) pose `(x, y, ψ)`; body-frame velocity
//! `v = (u, w, r)` (forward m/s, left m/s, yaw rate rad/s). Perfect grip ties
//! the motor-shaft speeds to the chassis by the Mecanum inverse kinematics
//! (docs/frames-and-units.md), `ω = K·v` with `K` the 4×3 matrix of
//! [`Mecanum::inverse`](sph_core::Mecanum::inverse) (rows FL,
//! FR, BL, BR, entries `±n/R`, `±n·l/R`).
//!
//! **Dynamics.** Each motor (eq. 3–4, motor frame) delivers to its wheel
//! `τ_i = K_m,i·V_i − ν_i·ω_i − f_i − J_m,i·ω̇_i`; by virtual work the four
//! wheel torques act on the chassis as the generalised force `Kᵀτ`. With
//! the rigid body's Newton–Euler equations in the body frame this gives
//!
//! ```text
//! (M_rb + Kᵀ·J_m·K)·v̇ = Kᵀ(K_m∘V − ν∘ω − f) + M·(r·w, −r·u, 0) + F_g(ψ)
//! ```
//!
//! with `M_rb = diag(M, M, I_z)` and `F_g` gravity along the slope,
//! `−M·g·sin α·(cos(β−ψ), sin(β−ψ), 0)` in the body frame (β the ascent
//! heading). For straight travel along x with four identical motors the
//! first row, multiplied by `R/(4n)`, is exactly eq. 7 in the motor frame:
//! `(J_m + M·R²/(4n²))·θ̈ + ν·θ̇ + f + R·M·g·sin α/(4n) = K_m·V`.
//! (The rotors' gyroscopic torques are out of the plane and taken by the
//! ground.) The payload is a point mass at the centre: it adds to `M`, not
//! to `I_z`.
//!
//! **Friction: per-wheel stick/slip, event-driven.** Each motor's friction
//! acts on the *net* torque at its shaft (drive minus its share of the
//! slope load). A wheel is either *slipping* (`f_i = F_k,i·sign`, sign fixed
//! until its speed crosses zero) or *stuck* (`ω_i = 0` is a constraint and
//! `f_i` is the constraint force, allowed while `|f_i| ≤ F_s,i`). Because
//! any three rows of `K` are independent, three stuck wheels stop the
//! chassis: then **the chassis sticks as a whole**, and it stays at rest as
//! long as *some* distribution of static friction over the four wheels
//! within their limits balances the net force (`Kᵀf = Q` has a one-parameter
//! family of solutions `f = f_p + t·(1, 1, −1, −1)`; rest holds while the
//! interval of admissible `t` is non-empty). With two wheels stuck the
//! chassis moves in the one direction they allow (diagonal travel keeps the
//! idle pair stuck), with one in a plane.
//!
//! Transitions are events, located to 1 ps:
//! a slipping wheel's speed crossing zero, or a stuck wheel's required
//! friction reaching its limit. At an event, and whenever a delayed voltage
//! switches while a wheel is at rest, the wheels at rest are assigned
//! stuck / slipping forward / slipping backward. The rigid friction problem
//! can have several self-consistent answers (a symmetric load just above
//! break-away also admits "pivot about one side"), so sph takes the one a
//! very stiff compliant contact would reach: all at-rest wheels stuck, then
//! release the most overloaded wheels (ties together), each slipping the
//! way its friction pushed, until the rest hold; it must then be
//! self-consistent (released wheels accelerate the way their kinetic
//! friction assumes). If it is not, the first consistent assignment with
//! the most stuck wheels is used. No `sign(ω)` chatter, no regularisation
//! band.
//!
//! **Backlash** (`backlash.rs`, off when every `backlash_rad` is 0, and
//! then the rigid physics bit for bit): a motor out of contact with its
//! wheel turns its rotor alone (and the encoder with it), engages at the
//! gap's edge in a plastic impact conserving momentum, and separates when
//! its contact torque would pull. Coulomb friction and stiction are the
//! wheel's, the viscous loss the rotor's. At an event the contacts and the
//! wheel modes are chosen together, in one enumeration of the combinations
//! consistent with both complementarity conditions.
//!
//! **Delay.** The voltage commanded at `t_k` reaches motor `i` at
//! `t_k + L_i` exactly: integration segments end at every switch instant
//! (the input switches mid-sample).
//!
//! **Integrator.** By default ([`Integrator::Exponential`]) each segment
//! between switch instants and events is integrated exactly: with the
//! modes and voltages fixed and the chassis not turning, the motion is
//! linear with constant input, `v(h) = e^{Ah}·v₀ + φ₁·b`; the matrices of
//! each set of stuck wheels are factorised once and the step matrices
//! cached. While the chassis turns, the yaw-dependent terms (gravity
//! turning in the body frame, Coriolis, the world-frame rotation) are added
//! by a Lawson RK4 whose integrating factor is that exact flow, on steps
//! over which the yaw moves at most 1 mrad. The reference
//! ([`Integrator::Rk4`]) is classical RK4 with equal steps of at most
//! `h_max_s` in every segment, events by bisection; the two agree to
//! ~1e-11 pulse on straight runs and ~1e-6 pulse on turning ones
//! (`tests/accuracy.rs`). While the chassis is stuck nothing moves and no
//! step is taken. Nothing allocates once the robot runs.

mod backlash;
mod dynamics;
mod exponential;
mod friction;
mod integrate;
mod linalg;
mod model;
mod robot;
mod state;
mod trig;

pub use integrate::Integrator;
pub use model::{MotorModel, RobotModel};
pub use robot::Robot;
pub use state::WheelMode;
