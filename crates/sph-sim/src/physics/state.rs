//! The physics state: where the robot is ([`State`]) and what each wheel's
//! friction is doing ([`WheelMode`]). A leaf: every other physics module
//! uses it, it uses none of them.

/// The integrated state.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(super) struct State {
    /// World pose x (m), y (m), yaw (rad).
    pub(super) pose: [f64; 3],
    /// Body velocity u (m/s), w (m/s), r (rad/s).
    pub(super) vel: [f64; 3],
    /// Motor-shaft (rotor, encoder) angles, rad.
    pub(super) theta: [f64; 4],
    /// The speeds of the rotors out of contact with their wheels (backlash),
    /// rad/s; unused while a motor is engaged.
    pub(super) rotor: [f64; 4],
    /// Each rotor's place in its backlash gap: rotor angle minus wheel
    /// angle (both motor-shaft rad), in `[−b/2, b/2]`; 0 without backlash.
    pub(super) gap: [f64; 4],
}

impl State {
    /// `self + h·d`, component by component.
    pub(super) fn add_scaled(&self, d: &State, h: f64) -> State {
        let mut s = *self;
        for i in 0..3 {
            s.pose[i] += h * d.pose[i];
            s.vel[i] += h * d.vel[i];
        }
        for i in 0..4 {
            s.theta[i] += h * d.theta[i];
            s.rotor[i] += h * d.rotor[i];
            s.gap[i] += h * d.gap[i];
        }
        s
    }

    /// True if every component is finite.
    pub(super) fn is_finite(&self) -> bool {
        self.pose
            .iter()
            .chain(&self.vel)
            .chain(&self.theta)
            .chain(&self.rotor)
            .chain(&self.gap)
            .all(|x| x.is_finite())
    }
}

/// What a wheel's friction is doing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WheelMode {
    /// At rest, held by stiction.
    Stuck,
    /// Turning (or just released) forward: kinetic friction `+F_k`.
    Forward,
    /// Turning (or just released) backward: kinetic friction `−F_k`.
    Backward,
}

impl WheelMode {
    /// The sign of the kinetic friction: +1 forward, −1 backward, 0 stuck.
    pub(super) fn sign(self) -> f64 {
        match self {
            WheelMode::Stuck => 0.0,
            WheelMode::Forward => 1.0,
            WheelMode::Backward => -1.0,
        }
    }
}

/// The bit mask of the stuck wheels (bit `i` for wheel `i`).
pub(super) fn stuck_mask(modes: &[WheelMode; 4]) -> usize {
    let mut m = 0;
    for (i, w) in modes.iter().enumerate() {
        if *w == WheelMode::Stuck {
            m |= 1 << i;
        }
    }
    m
}

/// The indices `i` with `mask[i]`, in order, and how many there are.
pub(super) fn indices(mask: &[bool; 4]) -> ([usize; 4], usize) {
    let mut out = [0; 4];
    let mut n = 0;
    for (i, &m) in mask.iter().enumerate() {
        if m {
            out[n] = i;
            n += 1;
        }
    }
    (out, n)
}
