//! The deflection study of Lim, "Two Arms Design and Dynamic Analysis of Biped Walking Robot", M.S. thesis,
//! Korea Maritime University, 2007, ch. 5: the gripper deflection of the KUBIR-2 arm under 1–10 kg at the
//! gripper centre, computed by the finite-element model of [`crate::arm::structure`], against the thesis's FEM
//! (Table 5.3) and measured (Table 5.4) displacements; the servo part (Table 5.5) comes from the arm model's
//! servo-error chain ([`servo_from_table5_5`]), so FEM + servo is compared with the measurement (Fig. 5.3).
//!
//! Self weight is **not** in the reported deflection: Tables 5.3 and 5.4 are proportional to payload with no
//! offset at 0 kg, i.e. deflection is measured from the unloaded arm. The self-weight deflection is computed
//! and reported separately (summary).
//!
//! Calibration: the wall thickness of the two link tubes (`link_wall`) is the one parameter identified from
//! Table 5.3 (its least-squares slope through the origin); [`calibrate_link_wall`] re-runs that step.
//!
//! [`study`] returns a [`DeflectionStudy`]: its figures ([`DeflectionFigures`]) and, by
//! [`DeflectionStudy::files`], `deflection.csv`, `fig5_3.svg` / `.png`, `fig5_2.svg` / `.png` (the deformed
//! model, [`deformed_figure`]), `kubir2_10kg.vtu` and `summary.txt`.

use super::{Files, StudyError};
use crate::arm::io::{self as aio, DisplacementTables, SERVO_CORRECTION};
use crate::arm::structure::{slope_mm_per_kg, unit_loads, Geometry, Part};
use crate::arm::{servo, ArmModel};
use crate::io::plot::{Chart, Figure, Legend, Rgb, Series};
use fea::analysis::{solve_cases, Options, Solution};
use fea::beam::Section;
use fea::model::Model;
use fea::FeaError;
use nalgebra::{Matrix6, Vector3};
use serde::Serialize;
use std::fmt::Write;

/// The payloads of the study and of Tables 5.3–5.5 (kg): 1, 2, …, 10.
pub const PAYLOADS: usize = 10;

/// Servo-induced gripper displacement per payload (mm) and where it comes from.
#[derive(Debug, Clone)]
pub struct Servo {
    pub source: String,
    pub mm: Vec<f64>,
}

/// The displacement columns of Tables 5.3–5.5 at 1..10 kg (mm).
#[derive(Debug, Clone)]
pub struct Tables {
    /// Table 5.3, FEM.
    pub fem_mm: Vec<f64>,
    /// Table 5.4, measured.
    pub measured_mm: Vec<f64>,
    /// Table 5.5, servo part.
    pub servo_mm: Vec<f64>,
}

impl Tables {
    /// Tables 5.3–5.5 from `data/`; each must have the rows 1, 2, …, 10 kg.
    pub fn read() -> Result<Self, StudyError> {
        let DisplacementTables {
            fem,
            measured,
            servo,
        } = aio::displacement_tables()?;
        let column = |t: Vec<(f64, f64)>, table: &str| -> Result<Vec<f64>, StudyError> {
            let loads: Vec<f64> = t.iter().map(|p| p.0).collect();
            if loads != (1..=PAYLOADS).map(|k| k as f64).collect::<Vec<_>>() {
                return Err(StudyError::TableLoads {
                    table: table.into(),
                    rows: loads.len(),
                    expected: PAYLOADS,
                });
            }
            Ok(t.into_iter().map(|p| p.1).collect())
        };
        Ok(Tables {
            fem_mm: column(fem, "Table 5.3")?,
            measured_mm: column(measured, "Table 5.4")?,
            servo_mm: column(servo, "Table 5.5")?,
        })
    }

    /// Least-squares slope through the origin of Table 5.3, mm/kg.
    pub fn table5_3_slope(&self) -> f64 {
        let (mut num, mut den) = (0.0, 0.0);
        for (i, d) in self.fem_mm.iter().enumerate() {
            let m = (i + 1) as f64;
            num += m * d;
            den += m * m;
        }
        num / den
    }
}

/// Least-squares slope through the origin of Table 5.3 (read from `data/`), mm/kg.
pub fn table5_3_slope() -> Result<f64, StudyError> {
    Ok(Tables::read()?.table5_3_slope())
}

/// Servo-induced gripper displacement per payload 1..10 kg, mm, from the arm model's servo-error chain
/// ([`crate::arm::servo`]): Table 5.5's recorded encoder counts of the shoulder, elbow and wrist motors →
/// ball-screw strokes → joint errors → gripper displacement through the arm's forward kinematics, with the
/// encoder resolution identified by the arm model from Table 5.5 (`fit_encoder_resolution`). Labelled in
/// deflection.csv (`servo_source`).
pub fn servo_from_table5_5(m: &ArmModel) -> Result<Servo, StudyError> {
    let rows = aio::servo_rows_from_table(&SERVO_CORRECTION.table()?, SERVO_CORRECTION.path)?;
    if rows.len() != PAYLOADS {
        return Err(StudyError::TableLoads {
            table: "Table 5.5".into(),
            rows: rows.len(),
            expected: PAYLOADS,
        });
    }
    let q0 = m.test_posture;
    let fit = servo::fit_encoder_resolution(m, &q0, &rows)?;
    Ok(Servo {
        source: format!("arm_servo_chain_table5_5_counts_N{:.1}", fit.counts_per_rev),
        mm: fit.predicted.iter().map(|d| d * 1e3).collect(),
    })
}

/// Identifies the link wall thickness so that the FEM slope equals Table 5.3's (Illinois regula falsi on
/// log t between 0.2 mm and just below half the tube size). Returns the wall, m.
pub fn calibrate_link_wall(geo: &Geometry) -> Result<f64, StudyError> {
    let target = table5_3_slope()?;
    let tmax = geo
        .parts
        .iter()
        .filter_map(|p| match p {
            Part::Link {
                section: Section::RectTube { b, h, .. },
                calibrated: true,
                ..
            } => Some(0.499 * b.min(*h)),
            Part::Link {
                section: Section::RoundTube { d, .. },
                calibrated: true,
                ..
            } => Some(0.499 * d),
            _ => None,
        })
        .fold(f64::INFINITY, f64::min);
    if !tmax.is_finite() {
        return Err(FeaError::Invalid("no link is marked `calibrated = true`".into()).into());
    }
    let f = |t: f64| -> Result<f64, FeaError> {
        let mut g = geo.clone();
        g.link_wall = t;
        Ok((slope_mm_per_kg(&g)? / target).ln())
    };
    let (mut a, mut b) = (2e-4f64.ln(), tmax.ln());
    let (mut fa, mut fb) = (f(a.exp())?, f(b.exp())?);
    if fa * fb > 0.0 {
        return Err(FeaError::Invalid(format!(
            "Table 5.3 slope {target:.4} mm/kg is not reachable by the link wall between 0.2 mm and {:.2} mm (slopes {:.4} .. {:.4} mm/kg)",
            tmax * 1e3,
            target * fb.exp(),
            target * fa.exp()
        ))
        .into());
    }
    let mut side = 0;
    for _ in 0..60 {
        let c = (a * fb - b * fa) / (fb - fa);
        let fc = f(c.exp())?;
        if fc.abs() < 1e-12 || (b - a).abs() < 1e-12 {
            return Ok(c.exp());
        }
        if fc * fb > 0.0 {
            b = c;
            fb = fc;
            if side == -1 {
                fa /= 2.0;
            }
            side = -1;
        } else {
            a = c;
            fa = fc;
            if side == 1 {
                fb /= 2.0;
            }
            side = 1;
        }
    }
    Ok(((a + b) / 2.0).exp())
}

/// The figures of the study (the lines of `summary.txt`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DeflectionFigures {
    /// The calibrated wall of the link tubes (mm).
    pub link_wall_mm: f64,
    pub fem_slope_mm_per_kg: f64,
    pub table5_3_slope_mm_per_kg: f64,
    pub rms_fem_vs_table5_3_mm: f64,
    pub rms_fem_plus_servo_vs_table5_4_mm: f64,
    pub self_weight_deflection_mm: f64,
    /// Diagonal of the translational gripper compliance, x, y, z (m/N).
    pub compliance_diag_m_per_n: [f64; 3],
}

/// The study's result.
#[derive(Debug, Clone)]
pub struct DeflectionStudy {
    pub link_wall: f64,
    /// Downward gripper deflection under 1..10 kg (mm).
    pub fem_mm: Vec<f64>,
    pub servo: Servo,
    pub self_weight_mm: f64,
    /// Tables 5.3–5.5 the results are compared with.
    pub tables: Tables,
    /// The FE model with the 10 kg load, and its solution.
    pub model: Model,
    pub solution_10kg: Solution,
    /// Gripper compliance, 6×6 (see [`crate::arm::structure::gripper_compliance`]).
    pub compliance: Matrix6<f64>,
}

/// Runs the study of `geo` for 1..10 kg with the servo part `servo`.
pub fn study(geo: &Geometry, servo: &Servo) -> Result<DeflectionStudy, StudyError> {
    if servo.mm.len() != PAYLOADS {
        return Err(FeaError::Invalid(format!(
            "servo column needs 10 rows (1..10 kg), got {}",
            servo.mm.len()
        ))
        .into());
    }
    let tables = Tables::read()?;
    let arm = geo.build()?;
    let mut sets = Vec::new();
    for kg in 1..=PAYLOADS {
        let mut l = vec![[0.0; 6]; arm.model.nodes.len()];
        l[arm.gripper][2] = -(kg as f64) * geo.g;
        sets.push(l);
    }
    sets.extend(unit_loads(&arm.model, arm.gripper));
    let mut sols = solve_cases(&arm.model, &Options::default(), Some(sets))?;
    let mut compliance = Matrix6::zeros();
    for (j, s) in sols[PAYLOADS..].iter().enumerate() {
        for i in 0..6 {
            compliance[(i, j)] = s.u[arm.gripper][i];
        }
    }
    let fem_mm: Vec<f64> = sols[..PAYLOADS]
        .iter()
        .map(|s| -s.u[arm.gripper][2] * 1e3)
        .collect();
    let mut sw = arm.model.clone();
    sw.gravity = Some(Vector3::new(0.0, 0.0, -geo.g));
    let self_weight_mm = -fea::analysis::solve(&sw, &Options::default())?.u[arm.gripper][2] * 1e3;
    let mut model = arm.model;
    model.loads = vec![fea::model::PointLoad {
        node: arm.gripper,
        force: Vector3::new(0.0, 0.0, -10.0 * geo.g),
        moment: Vector3::zeros(),
    }];
    Ok(DeflectionStudy {
        link_wall: geo.link_wall,
        fem_mm,
        servo: servo.clone(),
        self_weight_mm,
        tables,
        model,
        solution_10kg: sols.swap_remove(PAYLOADS - 1),
        compliance,
    })
}

fn rms(v: impl Iterator<Item = f64>) -> f64 {
    let v: Vec<f64> = v.collect();
    (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt()
}

impl DeflectionStudy {
    /// FEM slope (mm/kg) by least squares through the origin.
    pub fn slope(&self) -> f64 {
        let (mut n, mut d) = (0.0, 0.0);
        for (i, v) in self.fem_mm.iter().enumerate() {
            n += (i + 1) as f64 * v;
            d += ((i + 1) * (i + 1)) as f64;
        }
        n / d
    }

    /// RMS of (FEM + servo) − Table 5.4, mm.
    pub fn rms_vs_table5_4(&self) -> f64 {
        let t = &self.tables.measured_mm;
        rms((0..PAYLOADS).map(|i| self.fem_mm[i] + self.servo.mm[i] - t[i]))
    }

    /// RMS of FEM − Table 5.3, mm.
    pub fn rms_vs_table5_3(&self) -> f64 {
        let t = &self.tables.fem_mm;
        rms((0..PAYLOADS).map(|i| self.fem_mm[i] - t[i]))
    }

    /// The figures of the study.
    pub fn figures(&self) -> DeflectionFigures {
        let c = &self.compliance;
        DeflectionFigures {
            link_wall_mm: self.link_wall * 1e3,
            fem_slope_mm_per_kg: self.slope(),
            table5_3_slope_mm_per_kg: self.tables.table5_3_slope(),
            rms_fem_vs_table5_3_mm: self.rms_vs_table5_3(),
            rms_fem_plus_servo_vs_table5_4_mm: self.rms_vs_table5_4(),
            self_weight_deflection_mm: self.self_weight_mm,
            compliance_diag_m_per_n: [c[(0, 0)], c[(1, 1)], c[(2, 2)]],
        }
    }

    /// The files: `deflection.csv`, `fig5_3.svg` / `.png`, `fig5_2.svg` / `.png` (the deformed model at
    /// 10 kg, [`deformed_figure`]), `kubir2_10kg.vtu`, `summary.txt`.
    pub fn files(&self) -> Result<Files, StudyError> {
        let mut files: Files = vec![("deflection.csv".into(), self.csv().into_bytes())];
        files.extend(self.figure().files("fig5_3")?);
        files.extend(
            deformed_figure(
                "Beam/hex model of the KUBIR-2 arm at 10 kg",
                &self.model,
                &self.solution_10kg.u,
            )
            .files("fig5_2")?,
        );
        files.extend([
            (
                "kubir2_10kg.vtu".into(),
                fea::io::vtu::vtu(&self.model, Some(&self.solution_10kg)).into_bytes(),
            ),
            ("summary.txt".into(), self.summary().into_bytes()),
        ]);
        Ok(files)
    }

    /// deflection.csv.
    pub fn csv(&self) -> String {
        let t = &self.tables;
        let mut o = String::from("payload_kg,fem_mm,servo_mm,fem_plus_servo_mm,table5_3_mm,table5_4_mm,table5_5_mm,servo_source\n");
        for i in 0..PAYLOADS {
            let _ = writeln!(
                o,
                "{},{:.4},{:.4},{:.4},{},{},{},{}",
                i + 1,
                self.fem_mm[i],
                self.servo.mm[i],
                self.fem_mm[i] + self.servo.mm[i],
                t.fem_mm[i],
                t.measured_mm[i],
                t.servo_mm[i],
                self.servo.source
            );
        }
        o
    }

    /// Fig. 5.3: FEM, measured, measured − servo, FEM + servo against the payload, a dot at every payload (the
    /// title is part of the published figure and is kept as written).
    pub fn figure(&self) -> Figure {
        let t = &self.tables;
        let kg = |i: usize| (i + 1) as f64;
        let curve = |f: &dyn Fn(usize) -> f64| (0..PAYLOADS).map(|i| (kg(i), f(i))).collect();
        let line = |label: &str, f: &dyn Fn(usize) -> f64, c: Rgb| {
            Series::rgb(label, curve(f), c).markers()
        };
        Chart::new(
            "KUBIR-2 gripper deflection vs payload (Lim 2007, Fig. 5.3)",
            "payload [kg]",
            "gripper deflection [mm]",
        )
        .from_zero()
        .legend(Legend::UpperLeft)
        .with(line(
            "FEM (this model)",
            &|i| self.fem_mm[i],
            (0x1f, 0x77, 0xb4),
        ))
        .with(line("FEM, Table 5.3", &|i| t.fem_mm[i], (0x17, 0xbe, 0xcf)).dashed())
        .with(line(
            "measured, Table 5.4",
            &|i| t.measured_mm[i],
            (0xd6, 0x27, 0x28),
        ))
        .with(line(
            "measured − servo (5.4 − servo)",
            &|i| t.measured_mm[i] - self.servo.mm[i],
            (0x2c, 0xa0, 0x2c),
        ))
        .with(
            line(
                "FEM + servo",
                &|i| self.fem_mm[i] + self.servo.mm[i],
                (0x94, 0x67, 0xbd),
            )
            .dashed(),
        )
        .figure(700, 460)
    }

    /// Human-readable summary with residuals.
    pub fn summary(&self) -> String {
        let f = self.figures();
        let mut o = String::new();
        let _ = writeln!(o, "calibrated parameter: link_wall = {:.4} mm (wall of the upper-arm and forearm tubes, fitted to the Table 5.3 slope)", f.link_wall_mm);
        let _ = writeln!(o, "fem_slope_mm_per_kg {:.5}", f.fem_slope_mm_per_kg);
        let _ = writeln!(
            o,
            "table5_3_slope_mm_per_kg {:.5}",
            f.table5_3_slope_mm_per_kg
        );
        let _ = writeln!(
            o,
            "slope_rel_diff {:+.4e}",
            f.fem_slope_mm_per_kg / f.table5_3_slope_mm_per_kg - 1.0
        );
        let _ = writeln!(o, "rows (kg: fem - table5_3 mm, relative):");
        for i in 0..PAYLOADS {
            let r = self.fem_mm[i] - self.tables.fem_mm[i];
            let _ = writeln!(
                o,
                "  {:2}: {:+.3} mm {:+.2} %",
                i + 1,
                r,
                100.0 * r / self.tables.fem_mm[i]
            );
        }
        let _ = writeln!(o, "rms_fem_vs_table5_3_mm {:.4}", f.rms_fem_vs_table5_3_mm);
        let _ = writeln!(o, "servo_source {}", self.servo.source);
        let _ = writeln!(
            o,
            "rms_fem_plus_servo_vs_table5_4_mm {:.4}",
            f.rms_fem_plus_servo_vs_table5_4_mm
        );
        let _ = writeln!(
            o,
            "self_weight_deflection_mm {:.4} (not included in fem_mm, see module docs)",
            f.self_weight_deflection_mm
        );
        let [cx, cy, cz] = f.compliance_diag_m_per_n;
        let _ = writeln!(
            o,
            "gripper compliance (m/N) diag x,y,z: {cx:.4e} {cy:.4e} {cz:.4e}"
        );
        o
    }
}

/// The solid model of Table 5.2 (Lim 2007: mechanism parts 104,642 SOLID elements, links 360 BEAM elements)
/// beside the beam/hex model and Table 5.3: the gripper deflection under 1..10 kg, and the vertical
/// deflection and rotation at every link end (where the two models can differ: only the housings are meshed
/// differently, the links share their sections).
#[derive(Debug, Clone)]
pub struct SolidComparison {
    pub solid_elements: usize,
    pub beam_elements: usize,
    pub nodes: usize,
    pub equations: usize,
    pub solver: String,
    pub solve_s: f64,
    pub solid_mm: Vec<f64>,
    pub beam_hex_mm: Vec<f64>,
    pub table5_3_mm: Vec<f64>,
    /// Per link end (name): (solid uz mm, beam/hex uz mm, solid ry mrad, beam/hex ry mrad) at 10 kg.
    pub stations: Vec<(String, [f64; 4])>,
    /// The solid model with the 10 kg load and its solution (for the .vtu).
    pub model: Model,
    pub solution_10kg: Solution,
}

/// Runs the payload study on the solid model built from `mesh` (see
/// [`crate::arm::structure::Geometry::build_solid`]) and on the beam/hex model of the same geometry. The
/// statics are linear, so each model is solved once for 10 kg and the 1..9 kg rows are scaled from it.
pub fn solid_comparison(
    geo: &Geometry,
    mesh: &fea::io::msh::Mesh,
    beams: usize,
    opts: &Options,
) -> Result<SolidComparison, StudyError> {
    let tables = Tables::read()?;
    let solid = geo.build_solid(mesh, beams)?;
    let hex = geo.build()?;
    let load = |arm: &crate::arm::structure::StructureModel| {
        let mut m = arm.model.clone();
        m.loads = vec![fea::model::PointLoad {
            node: arm.gripper,
            force: Vector3::new(0.0, 0.0, -(PAYLOADS as f64) * geo.g),
            moment: Vector3::zeros(),
        }];
        m
    };
    let (ms, mh) = (load(&solid), load(&hex));
    let ss = fea::analysis::solve(&ms, opts)?;
    let sh = fea::analysis::solve(&mh, &Options::default())?;
    let rows = |u: f64| -> Vec<f64> {
        (1..=PAYLOADS)
            .map(|kg| -u * 1e3 * kg as f64 / PAYLOADS as f64)
            .collect()
    };
    let mut stations = Vec::new();
    for p in &geo.parts {
        if let Part::Link { name, .. } = p {
            let g = format!("{name}_end");
            let (a, b) = (ms.group(&g)?[0], mh.group(&g)?[0]);
            stations.push((
                g,
                [
                    ss.u[a][2] * 1e3,
                    sh.u[b][2] * 1e3,
                    ss.u[a][4] * 1e3,
                    sh.u[b][4] * 1e3,
                ],
            ));
        }
    }
    let n_solid = ms
        .elements
        .iter()
        .filter(|e| matches!(e, fea::model::Element::Solid { .. }))
        .count();
    Ok(SolidComparison {
        solid_elements: n_solid,
        beam_elements: ms.elements.len() - n_solid,
        nodes: ms.nodes.len(),
        equations: ss.n_eq,
        solver: format!("{:?}", ss.solver),
        solve_s: ss.t_solve,
        solid_mm: rows(ss.u[solid.gripper][2]),
        beam_hex_mm: rows(sh.u[hex.gripper][2]),
        table5_3_mm: tables.fem_mm,
        stations,
        model: ms,
        solution_10kg: ss,
    })
}

impl SolidComparison {
    /// `deflection_solid.csv`, `summary_solid.txt`, `fig5_2_solid.svg` / `.png` (the deformed solid model at
    /// 10 kg, [`deformed_figure`]), `kubir2_solid_10kg.vtu`.
    pub fn files(&self) -> Result<Files, StudyError> {
        let mut files = vec![
            ("deflection_solid.csv".into(), self.csv().into_bytes()),
            ("summary_solid.txt".into(), self.summary().into_bytes()),
            (
                "kubir2_solid_10kg.vtu".into(),
                fea::io::vtu::vtu(&self.model, Some(&self.solution_10kg)).into_bytes(),
            ),
        ];
        files.extend(
            deformed_figure(
                "Solid model of the KUBIR-2 arm at 10 kg",
                &self.model,
                &self.solution_10kg.u,
            )
            .files("fig5_2_solid")?,
        );
        Ok(files)
    }

    /// Relative difference solid / beam-hex − 1 of the gripper deflection.
    pub fn rel_diff_vs_beam_hex(&self) -> f64 {
        self.solid_mm[PAYLOADS - 1] / self.beam_hex_mm[PAYLOADS - 1] - 1.0
    }

    /// deflection_solid.csv.
    pub fn csv(&self) -> String {
        let mut o = String::from(
            "payload_kg,solid_mm,beam_hex_mm,table5_3_mm,solid_vs_beam_hex_pct,solid_vs_table5_3_pct\n",
        );
        for i in 0..PAYLOADS {
            let (s, h, t) = (self.solid_mm[i], self.beam_hex_mm[i], self.table5_3_mm[i]);
            let _ = writeln!(
                o,
                "{},{s:.4},{h:.4},{t},{:+.3},{:+.3}",
                i + 1,
                100.0 * (s / h - 1.0),
                100.0 * (s / t - 1.0)
            );
        }
        o
    }

    /// summary_solid.txt.
    pub fn summary(&self) -> String {
        let mut o = String::new();
        let _ = writeln!(o, "solid model (Lim 2007, Table 5.2: 104642 SOLID + 360 BEAM elements): {} tet10 + {} beam elements, {} nodes, {} equations", self.solid_elements, self.beam_elements, self.nodes, self.equations);
        let _ = writeln!(o, "solver {} solve_s {:.2}", self.solver, self.solve_s);
        let i = PAYLOADS - 1;
        let _ = writeln!(
            o,
            "gripper deflection at 10 kg: solid {:.4} mm, beam/hex {:.4} mm, Table 5.3 {} mm",
            self.solid_mm[i], self.beam_hex_mm[i], self.table5_3_mm[i]
        );
        let _ = writeln!(
            o,
            "solid_vs_beam_hex_rel_diff {:+.4e}",
            self.rel_diff_vs_beam_hex()
        );
        let _ = writeln!(
            o,
            "solid_vs_table5_3_rel_diff {:+.4e}",
            self.solid_mm[i] / self.table5_3_mm[i] - 1.0
        );
        let _ = writeln!(
            o,
            "at each link end, 10 kg (uz mm solid / beam-hex, ry mrad solid / beam-hex):"
        );
        for (name, [a, b, c, d]) in &self.stations {
            let _ = writeln!(o, "  {name}: uz {a:+.4} / {b:+.4}, ry {c:+.4} / {d:+.4}");
        }
        o
    }
}

/// The deformed structure, coloured by the magnitude of its displacement (the view of Lim 2007, Fig. 5.2): the
/// outer faces of the solid elements (their corner nodes) and the beams, displaced by `u` magnified so that the
/// largest displacement shows as about a tenth of the structure's size, in side (x–z) and top (x–y) views, drawn
/// far to near. The colour of a face is the mean |u| of its corners (mm, scale on the colour bar).
pub fn deformed_figure(title: &str, model: &Model, u: &[[f64; 6]]) -> Figure {
    use crate::io::plot::{viridis, ColorBar};
    use fea::model::Element;
    use fea::solid::SolidKind;
    use std::collections::HashMap;
    const TET: [&[usize]; 4] = [&[0, 2, 1], &[0, 1, 3], &[1, 2, 3], &[0, 3, 2]];
    const HEX: [&[usize]; 6] = [
        &[0, 3, 2, 1],
        &[4, 5, 6, 7],
        &[0, 1, 5, 4],
        &[1, 2, 6, 5],
        &[2, 3, 7, 6],
        &[3, 0, 4, 7],
    ];
    // outer faces: those of one element only
    let mut faces: HashMap<Vec<usize>, (usize, Vec<usize>)> = HashMap::new();
    let mut beams = Vec::new();
    for e in &model.elements {
        match e {
            Element::Solid { kind, nodes, .. } => {
                let local: &[&[usize]] = match kind {
                    SolidKind::Tet10 => &TET,
                    SolidKind::Hex20 => &HEX,
                };
                for f in local {
                    let face: Vec<usize> = f.iter().map(|&i| nodes[i]).collect();
                    let mut key = face.clone();
                    key.sort_unstable();
                    faces.entry(key).or_insert((0, face)).0 += 1;
                }
            }
            Element::Beam { nodes, .. } => beams.push(*nodes),
        }
    }
    let outer: Vec<Vec<usize>> = faces
        .into_values()
        .filter(|(n, _)| *n == 1)
        .map(|(_, f)| f)
        .collect();
    let used: Vec<usize> = outer
        .iter()
        .flatten()
        .copied()
        .chain(beams.iter().flatten().copied())
        .collect();
    let mag = |i: usize| Vector3::new(u[i][0], u[i][1], u[i][2]).norm();
    let umax = used.iter().map(|&i| mag(i)).fold(0.0, f64::max);
    let (lo, hi) = used.iter().fold(
        (
            Vector3::repeat(f64::INFINITY),
            Vector3::repeat(f64::NEG_INFINITY),
        ),
        |(lo, hi), &i| (lo.inf(&model.nodes[i]), hi.sup(&model.nodes[i])),
    );
    let size = (hi - lo).max();
    // a round magnification: 1, 2 or 5 × 10^k
    let scale = if umax > 0.0 && size.is_finite() {
        let raw = 0.1 * size / umax;
        let p = 10f64.powf(raw.log10().floor());
        [5.0, 2.0, 1.0]
            .iter()
            .map(|m| m * p)
            .find(|s| *s <= raw)
            .unwrap_or(p)
    } else {
        1.0
    };
    let at = |i: usize| model.nodes[i] + scale * Vector3::new(u[i][0], u[i][1], u[i][2]);
    let colour = |f: &[usize]| {
        let m = f.iter().map(|&i| mag(i)).sum::<f64>() / f.len() as f64;
        viridis(if umax > 0.0 { m / umax } else { 0.0 })
    };
    // the axes (horizontal, vertical, depth) of a view, and the sign of the depth axis towards the viewer
    let view = |name: &str, ylabel: &str, axes: [usize; 3], towards: f64| {
        let mut drawn: Vec<(f64, Series)> = outer
            .iter()
            .map(|f| {
                let pts: Vec<Vector3<f64>> = f.iter().map(|&i| at(i)).collect();
                let depth =
                    towards * pts.iter().map(|p| p[axes[2]]).sum::<f64>() / pts.len() as f64;
                let mut xy: Vec<(f64, f64)> =
                    pts.iter().map(|p| (p[axes[0]], p[axes[1]])).collect();
                xy.push(xy[0]);
                (depth, Series::rgb("", xy, colour(f)).width(1).filled(1.0))
            })
            .collect();
        // far to near
        drawn.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut c = Chart::new(name, "x [m]", ylabel).legend(Legend::None);
        c.equal_aspect = true;
        c.series = drawn.into_iter().map(|(_, s)| s).collect();
        for b in &beams {
            let xy = b
                .iter()
                .map(|&i| (at(i)[axes[0]], at(i)[axes[1]]))
                .collect();
            c.series.push(Series::rgb("", xy, colour(b)).width(3));
        }
        c
    };
    let mut fig = Figure::grid(
        &format!("{title}: deformed ×{scale} (cf. Lim 2007, Fig. 5.2)"),
        vec![
            // side view from −y, top view from +z
            view("side view", "z [m]", [0, 2, 1], -1.0),
            view("top view", "y [m]", [0, 1, 2], 1.0),
        ],
        1,
        1000,
        900,
    );
    for (_, area) in fig.panels.iter_mut() {
        area[2] = 0.84;
    }
    fig.colorbar = Some((
        ColorBar {
            label: "displacement |u| [mm]".into(),
            range: (0.0, umax * 1e3),
        },
        [0.85, 0.1, 1.0, 0.9],
    ));
    fig
}
