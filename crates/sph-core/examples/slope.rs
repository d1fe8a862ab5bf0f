//! SP versus SP-H on the paper's slope disturbance, linear plant, no friction:
//! the robot (7.08 kg, 15° ramp → 1.31 V load per motor) drives the paper's
//! 1 m trajectory; the standard SP ends short by its analytic offset, SP-H
//! reaches the target and learns the slope.
//!
//! `cargo run --release -p sph-core --example slope`

use sph_core::DiscreteModel;
use sph_core::Trapezoid;
use sph_core::{AnyScheme, MotorPhysics, Scheme, SmithConfig};

fn main() -> Result<(), sph_core::Error> {
    let physics = MotorPhysics::paper();
    let mass_kg = 7.08;
    let slope_rad = 15f64.to_radians();
    let plant = physics.plant(mass_kg, 0.0539)?;
    let load_v = physics.slope_load_v(mass_kg, slope_rad)?;
    let ts = 0.025;
    let traj = Trapezoid::new(1.0, 0.1, 0.2, 3.0)?;
    let m_per_rad = physics.travel_m_per_rad();
    println!(
        "plant A = {:.1}, B = {:.2}, L = {} s; slope load {load_v:.3} V",
        plant.a, plant.b, plant.delay_s
    );
    println!(
        "{:<8} {:>12} {:>14}",
        "scheme", "end err mm", "slope est deg"
    );
    for name in ["sp", "sp-h"] {
        // The controller's model is the nominal 3.8 kg plant of Table 1.
        let mut c = AnyScheme::<f64, 4>::by_name(name, &SmithConfig::paper_exact())?;
        let m = DiscreteModel::new(plant, ts)?;
        let (mut th, mut om) = (0.0f64, 0.0f64);
        let mut hist = [0.0f64; 8];
        let n = (traj.total_s() / ts) as usize;
        for k in 0..n {
            let r = traj.position(k as f64 * ts) / m_per_rad;
            let u = c.step(r, th);
            hist.rotate_right(1);
            hist[0] = u - load_v;
            let w = m.split.whole;
            let (ua, ub) = (hist[w], hist[w + 1]);
            th += m.full.phi12 * om + m.gamma_a.0 * ua + m.gamma_b.0 * ub;
            om = m.full.phi22 * om + m.gamma_a.1 * ua + m.gamma_b.1 * ub;
        }
        let err_mm = (traj.distance() - th * m_per_rad) * 1e3;
        let d_hat = c.signals().disturbance_estimate_v;
        // The standard SP has no disturbance estimator (d̂ stays 0).
        let slope = match physics.slope_from_disturbance_rad(d_hat, mass_kg) {
            Ok(s) if d_hat != 0.0 => format!("{:.2}", s.to_degrees()),
            _ => "-".to_string(),
        };
        println!("{name:<8} {err_mm:>12.3} {slope:>14}");
    }
    Ok(())
}
