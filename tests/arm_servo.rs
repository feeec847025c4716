//! Servo error (Lim 2007, Table 5.5): the identification of the encoder resolution and of the servo gains
//! (re-run here and compared with data/kubir2.toml), the count → joint → gripper chain, the forward model, and
//! the Table 5.4 − 5.5 − 5.3 residuals. Tables: data/lim2007_table5_{3,4,5}_*.csv (origin in
//! their first line).

mod arm_common;
use arm_common::model;
use biped_cosim::arm::io::{deflection_from_table, read_csv, servo_rows_from_table};
use biped_cosim::arm::servo::{
    droop_signs, fit_encoder_resolution, fit_servo_gain, joint_error_of_counts, payload_sag,
    ServoRow,
};
use biped_cosim::arm::ArmError;
use std::path::Path;

fn fixture(name: &str) -> biped_cosim::arm::io::Table {
    read_csv(
        &Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("data")
            .join(name),
    )
    .unwrap()
}

fn table5_5() -> Vec<ServoRow> {
    servo_rows_from_table(&fixture("lim2007_table5_5_servo_correction.csv"), "5.5").unwrap()
}

#[test]
fn table5_5_displacement_is_reproduced_from_its_counts() {
    let m = model();
    let rows = table5_5();
    assert_eq!(rows.len(), 10);
    let fit = fit_encoder_resolution(&m, &m.test_posture, &rows).unwrap();
    println!(
        "encoder resolution {:.2} counts/rev (linear estimate {:.2}); RMS {:.4} mm, max {:.4} mm",
        fit.counts_per_rev,
        fit.linear_estimate,
        fit.rms * 1e3,
        fit.max_abs * 1e3
    );
    for (r, e) in rows.iter().zip(&fit.residual) {
        println!(
            "  {:4.1} kg: table {:6.3} mm, residual {:+.4} mm",
            r.load,
            r.displacement * 1e3,
            e * 1e3
        );
    }
    assert!(
        fit.rms <= 0.05e-3,
        "RMS {} mm above the 0.05 mm target",
        fit.rms * 1e3
    );
    // The data file carries the identified value (rounded to 0.1 count/rev).
    assert!(
        (m.encoder_counts_per_rev - fit.counts_per_rev).abs() < 0.1,
        "data/kubir2.toml encoder_counts_per_rev = {} but the fit gives {}: re-run `biped-cosim arm servo`",
        m.encoder_counts_per_rev,
        fit.counts_per_rev
    );
    // Gauss–Newton moves little from the linearised start: the angles are small.
    assert!((fit.linear_estimate / fit.counts_per_rev - 1.0).abs() < 1e-3);
}

#[test]
fn count_chain_is_consistent_with_the_slider_crank() {
    // counts → stroke change l_b n/(A N) → joint change: the stroke at the drooped posture differs from the
    // stroke at the test posture by that amount (to first order).
    let m = model();
    let q0 = m.test_posture;
    let signs = droop_signs(&m, &q0, 10.0);
    let counts = [100.0, 50.0, 20.0];
    let dq = joint_error_of_counts(&m, &q0, &counts, m.encoder_counts_per_rev, &signs).unwrap();
    let s0 = m.strokes(&q0).unwrap();
    let s1 = m.strokes(&(q0 + dq)).unwrap();
    for k in 0..3 {
        let d = &m.screws[k];
        let dd = d.lead * counts[k] / (d.reduction * m.encoder_counts_per_rev);
        assert!(
            ((s1[k].d - s0[k].d).abs() - dd).abs() < 1e-3 * dd,
            "joint {k}"
        );
    }
    // all three pitch joints droop (the arm is stretched forward)
    assert!(dq[1] < 0.0 && dq[2] < 0.0 && dq[3] < 0.0, "{dq}");
}

#[test]
fn servo_gains_are_identified_and_the_forward_model_reproduces_the_table() {
    let m = model();
    let rows = table5_5();
    let g = fit_servo_gain(&m, &m.test_posture, &rows, m.encoder_counts_per_rev).unwrap();
    for k in 0..3 {
        println!(
            "joint {}: gain {:.5} N mm/count, stiffness {:.0} N m/rad, count RMS {:.1} ({:.1} %)",
            k + 2,
            g.gain[k] * 1e3,
            g.joint_stiffness[k],
            g.rms[k],
            100.0 * g.rel_rms[k]
        );
        let file = m.screws[k].servo_gain;
        assert!(
            (file / g.gain[k] - 1.0).abs() < 1e-3,
            "data file gain {file} vs fit {}",
            g.gain[k]
        );
        // Table 5.5 counts are not proportional to load (spec §10.3); a proportional servo fits them to ~6 %.
        assert!(g.rel_rms[k] < 0.10);
    }
    // forward model payload → counts → sag against the displacement column
    // The table's counts per kg fall from ~4n to ~2.9n with load (spec §10.3), which a proportional servo cannot
    // follow: the 1 kg row is the worst (~27 %); the overall RMS is what the count fit gives (~6 %).
    let (mut worst, mut se, mut sy) = (0.0f64, 0.0, 0.0);
    for r in &rows {
        let (_, _, sag) = payload_sag(
            &m,
            &m.test_posture,
            r.load,
            &g.gain,
            m.encoder_counts_per_rev,
        )
        .unwrap();
        worst = worst.max((sag - r.displacement).abs() / r.displacement);
        se += (sag - r.displacement).powi(2);
        sy += r.displacement.powi(2);
    }
    let rel_rms = (se / sy).sqrt();
    println!(
        "forward sag vs Table 5.5 displacement: RMS {:.3} mm ({:.1} % of RMS displacement), worst row {:.1} %",
        (se / rows.len() as f64).sqrt() * 1e3,
        100.0 * rel_rms,
        100.0 * worst
    );
    assert!(rel_rms < 0.10);
    let (_, _, zero) =
        payload_sag(&m, &m.test_posture, 0.0, &g.gain, m.encoder_counts_per_rev).unwrap();
    assert_eq!(zero, 0.0);
}

#[test]
fn measured_minus_servo_minus_fem_residuals_as_printed() {
    let rows = table5_5();
    let (l3, fem) =
        deflection_from_table(&fixture("lim2007_table5_3_fem_deflection.csv"), "5.3").unwrap();
    let (l4, meas) =
        deflection_from_table(&fixture("lim2007_table5_4_measured_deflection.csv"), "5.4").unwrap();
    let mut res = Vec::new();
    for (n, r) in rows.iter().enumerate() {
        assert_eq!((l3[n], l4[n]), (r.load, r.load));
        res.push(meas[n] - r.displacement * 1e3 - fem[n]);
    }
    println!(
        "Table 5.4 - 5.5 - 5.3 residuals (mm): {:?}",
        res.iter()
            .map(|x| (x * 100.0).round() / 100.0)
            .collect::<Vec<_>>()
    );
    // spec §10.3: 0 … 0.63 mm, never negative, exactly 0 at 1, 5, 7, 8 kg, the maximum at 4 kg
    assert!(res.iter().all(|x| *x > -1e-9));
    for kg in [1, 5, 7, 8] {
        assert!(res[kg - 1].abs() < 1e-9);
    }
    let (imax, max) = res
        .iter()
        .enumerate()
        .fold((0, 0.0f64), |a, (i, x)| if *x > a.1 { (i, *x) } else { a });
    assert_eq!(imax, 3);
    assert!((max - 0.63).abs() < 1e-9);
}

#[test]
fn fits_reject_empty_data() {
    let m = model();
    assert!(matches!(
        fit_encoder_resolution(&m, &m.test_posture, &[]),
        Err(ArmError::Fit { .. })
    ));
    assert!(matches!(
        fit_servo_gain(&m, &m.test_posture, &[], 2000.0),
        Err(ArmError::Fit { .. })
    ));
    let e =
        servo_rows_from_table(&fixture("lim2007_table5_3_fem_deflection.csv"), "5.3").unwrap_err();
    assert!(
        e.to_string().contains("missing column `wrist_pulse`"),
        "{e}"
    );
}
