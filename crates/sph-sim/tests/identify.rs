//! Identification on simulated motors with known, different parameters and a
//! truncating 4-pulse encoder. The motor here is simulated independently of
//! sph-sim's physics: exact closed-form motion between events (input
//! switches through the delay, velocity zero crossings), stiction at rest,
//! Coulomb friction in motion.

use sph_design::identify::identify;

struct Motor {
    a: f64,
    b: f64,
    l: f64,
    vs: f64,
    vk: f64,
}

/// Exact response to the command `cmd(t)` (piecewise constant on a grid of
/// `dt_cmd`), sampled every `dt` with a truncating encoder of pulse `q`.
fn simulate(
    m: &Motor,
    cmd: &dyn Fn(f64) -> f64,
    t_end: f64,
    dt_cmd: f64,
    dt: f64,
    q: f64,
) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let (mut th, mut om, mut stuck) = (0.0f64, 0.0f64, true);
    let mut t = 0.0f64;
    let (mut ts, mut vs, mut ys) = (Vec::new(), Vec::new(), Vec::new());
    let n = (t_end / dt).round() as usize;
    let k = m.a / m.b;
    for i in 0..=n {
        let t_sample = i as f64 * dt;
        // Advance to t_sample through the input switch instants j·dt_cmd + L.
        while t < t_sample - 1e-12 {
            let j = ((t - m.l) / dt_cmd + 1e-9).floor();
            let next_switch = (j + 1.0) * dt_cmd + m.l;
            let t1 = next_switch.min(t_sample);
            let v = if t - m.l + 1e-12 < 0.0 {
                0.0
            } else {
                cmd(j.max(0.0) * dt_cmd)
            };
            let mut tau_left = t1 - t;
            while tau_left > 0.0 {
                if stuck {
                    if v.abs() > m.vs {
                        stuck = false;
                        om = 0.0;
                    } else {
                        break;
                    }
                }
                let s = if om != 0.0 { om.signum() } else { v.signum() };
                let w_inf = k * (v - m.vk * s);
                // Velocity reaches zero if w_inf points the other way.
                let tau_zero = if w_inf * s < 0.0 {
                    ((om - w_inf) / (-w_inf)).ln() / m.b
                } else {
                    f64::INFINITY
                };
                let tau = tau_left.min(tau_zero);
                let e = (-m.b * tau).exp();
                th += w_inf * tau + (om - w_inf) * (1.0 - e) / m.b;
                om = w_inf + (om - w_inf) * e;
                tau_left -= tau;
                if tau == tau_zero {
                    om = 0.0;
                    if v.abs() <= m.vs {
                        stuck = true;
                    }
                }
            }
            t = t1;
        }
        ts.push(t_sample);
        vs.push(cmd(t_sample));
        ys.push((th / q).floor() * q);
    }
    (ts, vs, ys)
}

/// The paper's step tests: several voltages, both directions, then slow
/// ramps for the break-away voltage.
fn protocol(t: f64) -> f64 {
    let levels = [
        1.5, -1.5, 2.0, -2.0, 2.5, -2.5, 3.0, -3.0, 3.5, -3.5, 4.0, -4.0, 5.0, -5.0, 6.0, -6.0,
    ];
    let period = 1.4;
    // Steps start at 0.2 s, after a moment at rest.
    let t = t - 0.2;
    if t < 0.0 {
        return 0.0;
    }
    let steps_end = levels.len() as f64 * period;
    if t < steps_end {
        let i = (t / period) as usize;
        return if t - i as f64 * period < 0.6 {
            levels[i]
        } else {
            0.0
        };
    }
    let r = t - steps_end;
    if r < 4.0 {
        1.3 * r / 4.0
    } else if r < 5.0 {
        0.0
    } else if r < 9.0 {
        -1.3 * (r - 5.0) / 4.0
    } else {
        0.0
    }
}

#[test]
fn least_squares_recovers_a_b_l_and_friction() {
    let q = core::f64::consts::FRAC_PI_2;
    let motors = [
        Motor {
            a: 1631.32,
            b: 19.97,
            l: 0.0539,
            vs: 0.85,
            vk: 0.2898,
        },
        Motor {
            a: 1362.0,
            b: 16.7,
            l: 0.047,
            vs: 0.7,
            vk: 0.35,
        },
        Motor {
            a: 2100.0,
            b: 28.0,
            l: 0.061,
            vs: 1.0,
            vk: 0.2,
        },
    ];
    for m in &motors {
        // Logged at 1 kHz (at 25 ms the fit degrades to ≈ 4 %: see identify.rs).
        let (t, v, y) = simulate(m, &protocol, 33.6, 0.001, 0.001, q);
        let id = identify(&t, &v, &y, q).unwrap();
        let ea = (id.a - m.a) / m.a;
        let eb = (id.b - m.b) / m.b;
        let el = id.delay_s - m.l;
        eprintln!(
            "true A {:.1} B {:.2} L {:.4} | LS A {:.1} ({:+.2} %) B {:.2} ({:+.2} %) L {:.4} ({:+.2} ms) Vk {:.3} Vs {:.3} | eq10 A {:.1} ({:+.1} %) B {:.2} ({:+.1} %) L {:.4}",
            m.a, m.b, m.l, id.a, 100.0 * ea, id.b, 100.0 * eb, id.delay_s, 1e3 * el, id.coulomb_v, id.stiction_v,
            id.eq10.a, 100.0 * (id.eq10.a - m.a) / m.a, id.eq10.b, 100.0 * (id.eq10.b - m.b) / m.b, id.eq10.delay_s
        );
        assert!(ea.abs() < 0.02, "A off by {:.2} %", 100.0 * ea);
        assert!(eb.abs() < 0.02, "B off by {:.2} %", 100.0 * eb);
        assert!(el.abs() < 0.002, "L off by {:.2} ms", 1e3 * el);
        assert!((id.coulomb_v - m.vk).abs() < 0.03, "Vk {}", id.coulomb_v);
        assert!((id.stiction_v - m.vs).abs() < 0.03, "Vs {}", id.stiction_v);
        assert_eq!(id.steps, 16);
        // The paper's eq. 10 method is reported beside it, and is worse.
        let ea10 = (id.eq10.a - m.a) / m.a;
        assert!(id.eq10.a.is_finite() && ea10.abs() > ea.abs());
    }
}

#[test]
fn bad_input_is_an_error_not_a_panic() {
    assert!(identify(&[0.0; 3], &[0.0; 3], &[0.0; 2], 1.0).is_err());
    let t: Vec<f64> = (0..20).map(|i| i as f64).collect();
    let mut y = vec![0.0; 20];
    assert!(identify(&t, &t, &y, 0.0).is_err());
    y[3] = f64::NAN;
    assert!(identify(&t, &t, &y, 1.0).is_err());
    // No motion at all.
    assert!(identify(&t, &[1.0; 20], &[0.0; 20], 1.0).is_err());
}
