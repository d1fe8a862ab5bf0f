//! What the models get in eq. 38's minimum-kick row (docs/model-inputs.md):
//! the command `V_r` (`friction.kick_model_input = "command"`, sph's
//! default) against what reaches the plant's linear part,
//! `V_c − V_f^K·sign(V_c)` (`"plant"`), on draws of the operating envelope
//! (docs/envelope.md) replayed one by one.
//!
//! Why `V_r` is better: the kick row is the final approach, where the motor
//! is at or near rest and stiction takes most of the kick. Told that
//! `±(V_f^min − V_f^K)` (0.61 V) reached the plant, the models predict a
//! motion that does not happen; the prediction they feed back is wrong by
//! that much for the whole approach, and the loop stops short or hunts
//! outside its band. `V_r` is what the loop's linear design assumed, and
//! the scheme drives it toward zero as the error closes.

use sph_sim::envelope::{meets_chassis_criterion, EnvelopeSpec};
use sph_sim::SchemeName;
use sph_sim::{simulate, KickModelChoice, Metrics, Scenario};

fn replay(
    spec: &EnvelopeSpec,
    heading_deg: f64,
    run: usize,
    scheme: SchemeName,
    input: KickModelChoice,
) -> Metrics {
    let mut s = spec.scenario(heading_deg, run).unwrap();
    s.friction.kick_model_input = input;
    simulate(&s, Some(scheme)).unwrap().metrics
}

#[test]
fn the_key_reaches_the_drive_and_bad_values_are_refused() {
    let s = Scenario::paper()
        .with_assignments(&["friction.kick_model_input=plant".to_string()])
        .unwrap();
    let f = s.friction_params(SchemeName::SpH).unwrap().unwrap();
    assert_eq!(f.kick_model_input, sph_core::KickModelInput::Plant);
    assert_eq!(
        Scenario::paper()
            .friction_params(SchemeName::SpH)
            .unwrap()
            .unwrap()
            .kick_model_input,
        sph_core::KickModelInput::Command
    );
    let e = Scenario::paper()
        .with_assignments(&["friction.kick_model_input=applied".to_string()])
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("friction.kick_model_input") && e.contains("plant"),
        "{e}"
    );
}

/// SP-H draws that end outside the band with the plant input (the only
/// such draws among the first 250 of every heading) and inside it with the
/// command.
#[test]
fn sp_h_ends_in_band_with_the_command_where_the_plant_input_misses() {
    let spec = EnvelopeSpec::new(Scenario::paper(), 1000);
    let pulse_mm = Scenario::paper().pulse_mm().unwrap();
    for (heading, run) in [(0.0, 13), (0.0, 39), (0.0, 49)] {
        let cmd = replay(
            &spec,
            heading,
            run,
            SchemeName::SpH,
            KickModelChoice::Command,
        );
        let plant = replay(&spec, heading, run, SchemeName::SpH, KickModelChoice::Plant);
        assert!(
            meets_chassis_criterion(&cmd, pulse_mm),
            "{heading}° {run}: {cmd:?}"
        );
        assert!(
            !meets_chassis_criterion(&plant, pulse_mm),
            "{heading}° {run}: {plant:?}"
        );
    }
}

/// sp-pid's worst stops with the plant input lie far outside
/// the rest-state window (`Scenario::rest_window`) that bounds its stops
/// with the command.
#[test]
fn sp_pid_stops_inside_its_rest_window_only_with_the_command() {
    let spec = EnvelopeSpec::new(Scenario::paper(), 1000);
    for (heading, run) in [(90.0, 308), (180.0, 172), (270.0, 358)] {
        let s = spec.scenario(heading, run).unwrap();
        let w = s.rest_window().unwrap().unwrap();
        let cmd = replay(
            &spec,
            heading,
            run,
            SchemeName::SpPid,
            KickModelChoice::Command,
        );
        let plant = replay(
            &spec,
            heading,
            run,
            SchemeName::SpPid,
            KickModelChoice::Plant,
        );
        // The chassis' measured error is bounded by its wheels' rest errors.
        let bound_mm = w.position_min_mm.abs().max(w.position_max_mm.abs());
        assert!(
            cmd.encoder_sse_mm <= bound_mm,
            "{heading}° {run}: {cmd:?} {w:?}"
        );
        assert!(
            plant.encoder_sse_mm > 2.0 * bound_mm,
            "{heading}° {run}: {plant:?} {w:?}"
        );
    }
}

/// The envelope (8 headings × 250 draws, both schemes) run both ways: the
/// command input keeps every SP-H run in the chassis criterion's band (per
/// wheel, run 178 at 180° ends 2.5 pulses out, not yet walked in at the end
/// of the hold), and at every heading sp-pid's worst stop with
/// it is under half the plant input's. Release only (`scripts/test` runs
/// it): 8,000 runs.
#[test]
#[ignore = "8,000 robot runs: cargo test --release -p sph-sim --test kick_model_input -- --ignored"]
fn the_envelope_favours_the_command_input() {
    let run = |input: KickModelChoice| {
        let mut s = Scenario::paper();
        s.friction.kick_model_input = input;
        EnvelopeSpec::new(s, 250).run(2, None).unwrap()
    };
    let (cmd, plant) = (run(KickModelChoice::Command), run(KickModelChoice::Plant));
    let in_band = |e: &sph_sim::envelope::Envelope, scheme: SchemeName| -> f64 {
        e.cells
            .iter()
            .filter(|c| c.scheme == scheme)
            .map(|c| c.chassis_criterion_fraction)
            .sum::<f64>()
    };
    assert_eq!(in_band(&cmd, SchemeName::SpH), 8.0, "{cmd:?}");
    assert!(in_band(&plant, SchemeName::SpH) < 8.0);
    for (c, p) in cmd.cells.iter().zip(&plant.cells) {
        assert_eq!(
            (c.scheme.as_str(), c.ascent_heading_deg),
            (p.scheme.as_str(), p.ascent_heading_deg)
        );
        if c.scheme == SchemeName::SpPid {
            assert!(
                2.0 * c.worst_encoder_sse_mm < p.worst_encoder_sse_mm,
                "{}°: {} vs {}",
                c.ascent_heading_deg,
                c.worst_encoder_sse_mm,
                p.worst_encoder_sse_mm
            );
        }
    }
}
