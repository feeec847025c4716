//! The KUBIR-2 arm deflection study of seed 001 ch. 5 (spec `arm-model.md` §10), and the arm's compliance
//! at the gripper centre for the arm FMU.
//!
//! Model (every choice is in `data/kubir2_structure.toml`, commented there):
//! - the arm straight and horizontal along +x from the shoulder (worst case for a payload; the thesis does
//!   not give the posture, §12 item 21);
//! - joint housings (shoulder, elbow, wrist) as hex20 solid blocks, links as Timoshenko beams (Table 5.2:
//!   "mechanism parts SOLID, links BEAM"), each beam end rigidly coupled to the whole housing face it meets;
//! - AL6061 of Table 5.1 (E = 68.9 GPa, ν = 0.35, ρ = 2710 kg/m³);
//! - shoulder root face clamped in all directions ("shoulder fixed to a rigid body", §10.2);
//! - payload m·g (g = 9.80665 m/s²) downward at the gripper centre, 1..10 kg;
//! - self weight is **not** in the reported deflection: Tables 5.3 and 5.4 are proportional to payload with
//!   no offset at 0 kg, i.e. deflection is measured from the unloaded arm. The self-weight deflection is
//!   computed and reported separately (summary).
//!
//! Calibration: the wall thickness of the two link tubes (`link_wall`) is the one parameter identified from
//! Table 5.3 (its least-squares slope through the origin); [`calibrate_link_wall`] re-runs that step.
use crate::analysis::{solve_cases, Options, Solution};
use crate::beam::Section;
use crate::error::{FeaError, Result};
use crate::generate::{add_solid, GenElement, Generate, Shape};
use crate::material::Material;
use crate::model::{Element, Model, RigidCoupling, Support};
use nalgebra::{Matrix6, Vector3};
use serde::Deserialize;
use std::fmt::Write;
use std::path::Path;

/// Seed 001 Table 5.3, FEM displacement (mm) for 1..10 kg (spec/arm_table5_3_fem_deflection.csv).
pub const TABLE5_3_MM: [f64; 10] = [1.47, 2.94, 4.43, 5.93, 7.42, 8.92, 10.41, 11.9, 13.4, 14.76];
/// Seed 001 Table 5.4, measured displacement (mm) (spec/arm_table5_4_measured_deflection.csv).
pub const TABLE5_4_MM: [f64; 10] = [3.0, 6.0, 8.0, 11.5, 13.5, 16.0, 18.0, 21.0, 23.0, 26.0];
/// Seed 001 Table 5.5, servo-induced gripper displacement (mm) (spec/arm_table5_5_servo_correction.csv).
pub const TABLE5_5_GRIPPER_MM: [f64; 10] =
    [1.53, 3.05, 3.42, 4.94, 6.08, 6.84, 7.59, 9.1, 9.49, 11.0];

/// One part of the arm along +x, from the shoulder outwards.
#[derive(Debug, Clone, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Part {
    /// Joint housing: solid block `length` × `width` (y) × `height` (z), hex20 divisions [x, y, z].
    Housing {
        name: String,
        length: f64,
        width: f64,
        height: f64,
        divisions: [usize; 3],
    },
    /// Link: beam of `length` with a section; `calibrated = true` links use the wall `link_wall`.
    Link {
        name: String,
        length: f64,
        segments: usize,
        section: Section,
        #[serde(default)]
        calibrated: bool,
    },
}

/// Arm geometry of the study (SI).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Geometry {
    pub material: Material,
    /// Gravity used for kgf → N, m/s².
    pub g: f64,
    /// Arm length from the shoulder root face to the gripper centre, m (76 cm, seed 001 §2.3).
    pub total_length: f64,
    /// Wall thickness of the calibrated link tubes, m.
    pub link_wall: f64,
    pub parts: Vec<Part>,
}

/// Servo-induced gripper displacement per payload (mm) and where it comes from.
#[derive(Debug, Clone)]
pub struct Servo {
    pub source: String,
    pub mm: Vec<f64>,
}

/// Built model with its special nodes.
pub struct ArmModel {
    pub model: Model,
    /// Gripper centre (load point) node.
    pub gripper: usize,
}

impl Geometry {
    /// Reads the geometry TOML.
    pub fn read(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| FeaError::io(path, e))?;
        let g: Geometry = toml::from_str(&text).map_err(|e| FeaError::Parse {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        g.material.validate("kubir2 material")?;
        Ok(g)
    }

    /// Builds the FE model.
    pub fn build(&self) -> Result<ArmModel> {
        let len: f64 = self
            .parts
            .iter()
            .map(|p| match p {
                Part::Housing { length, .. } | Part::Link { length, .. } => *length,
            })
            .sum();
        if (len - self.total_length).abs() > 1e-9 {
            return Err(FeaError::Invalid(format!(
                "arm parts add up to {:.4} m, total_length is {:.4} m",
                len, self.total_length
            )));
        }
        let mut m = Model::default();
        m.materials.push(("AL6061".into(), self.material.clone()));
        let mut x = 0.0;
        // Node at the end of the previous part (beam node) or the previous housing's tip face group.
        enum Prev {
            None,
            Face(Vec<usize>),
            Node(usize),
        }
        let mut prev = Prev::None;
        let mut first = true;
        for p in &self.parts {
            match p {
                Part::Housing {
                    name,
                    length,
                    width,
                    height,
                    divisions,
                } => {
                    let g = Generate {
                        shape: Shape::Bar {
                            length: *length,
                            width: *width,
                            height: *height,
                            x0: x,
                        },
                        element: GenElement::Hex20,
                        divisions: *divisions,
                    };
                    add_solid(&mut m, &g, 0, &format!("{name}_"));
                    let root = m.group(&format!("{name}_root"))?.to_vec();
                    let tip = m.group(&format!("{name}_tip"))?.to_vec();
                    match prev {
                        Prev::Node(n) => m.couplings.push(RigidCoupling {
                            master: n,
                            slaves: root,
                        }),
                        Prev::None if first => m.supports.push(Support {
                            nodes: root,
                            dofs: [true; 6],
                        }),
                        _ => {
                            return Err(FeaError::Invalid(format!(
                                "housing `{name}` follows another housing; put a link between"
                            )))
                        }
                    }
                    prev = Prev::Face(tip);
                    x += length;
                }
                Part::Link {
                    name,
                    length,
                    segments,
                    section,
                    calibrated,
                } => {
                    let sec = match (section, calibrated) {
                        (Section::RectTube { b, h, .. }, true) => Section::RectTube {
                            b: *b,
                            h: *h,
                            t: self.link_wall,
                        },
                        (Section::RoundTube { d, .. }, true) => Section::RoundTube {
                            d: *d,
                            t: self.link_wall,
                        },
                        (_, true) => {
                            return Err(FeaError::Invalid(format!(
                                "link `{name}`: only tube sections can be calibrated"
                            )))
                        }
                        (s, false) => s.clone(),
                    };
                    m.sections.push((name.clone(), sec));
                    let si = m.sections.len() - 1;
                    let start = match prev {
                        // Link after link: continue from the shared node.
                        Prev::Node(n) => n,
                        Prev::Face(f) => {
                            m.nodes.push(Vector3::new(x, 0.0, 0.0));
                            let n = m.nodes.len() - 1;
                            m.couplings.push(RigidCoupling {
                                master: n,
                                slaves: f,
                            });
                            n
                        }
                        Prev::None => {
                            m.nodes.push(Vector3::new(x, 0.0, 0.0));
                            let n = m.nodes.len() - 1;
                            m.supports.push(Support {
                                nodes: vec![n],
                                dofs: [true; 6],
                            });
                            n
                        }
                    };
                    let mut a = start;
                    for s in 1..=*segments {
                        m.nodes.push(Vector3::new(
                            x + length * s as f64 / *segments as f64,
                            0.0,
                            0.0,
                        ));
                        let b = m.nodes.len() - 1;
                        m.elements.push(Element::Beam {
                            nodes: [a, b],
                            material: 0,
                            section: si,
                            up: None,
                        });
                        a = b;
                    }
                    m.groups.insert(format!("{name}_end"), vec![a]);
                    prev = Prev::Node(a);
                    x += length;
                }
            }
            first = false;
        }
        let gripper = match prev {
            Prev::Node(n) => n,
            _ => {
                return Err(FeaError::Invalid(
                    "the arm must end with a link whose end is the gripper centre".into(),
                ))
            }
        };
        m.groups.insert("gripper_centre".into(), vec![gripper]);
        Ok(ArmModel { model: m, gripper })
    }
}

fn unit_loads(m: &Model, node: usize) -> Vec<Vec<[f64; 6]>> {
    (0..6)
        .map(|d| {
            let mut l = vec![[0.0; 6]; m.nodes.len()];
            l[node][d] = 1.0;
            l
        })
        .collect()
}

/// Compliance of the arm at the gripper centre, 6×6, global frame, rows/columns [ux uy uz rx ry rz] per
/// [Fx Fy Fz Mx My Mz]: units m/N, m/(N·m), rad/N, rad/(N·m). Symmetric positive definite.
pub fn gripper_compliance(geo: &Geometry) -> Result<Matrix6<f64>> {
    let arm = geo.build()?;
    let sols = solve_cases(
        &arm.model,
        &Options::default(),
        Some(unit_loads(&arm.model, arm.gripper)),
    )?;
    let mut c = Matrix6::zeros();
    for (j, s) in sols.iter().enumerate() {
        for i in 0..6 {
            c[(i, j)] = s.u[arm.gripper][i];
        }
    }
    Ok(c)
}

/// Downward gripper deflection per kg of payload, mm/kg.
pub fn slope_mm_per_kg(geo: &Geometry) -> Result<f64> {
    let arm = geo.build()?;
    let mut l = vec![[0.0; 6]; arm.model.nodes.len()];
    l[arm.gripper][2] = -geo.g;
    let s = solve_cases(&arm.model, &Options::default(), Some(vec![l]))?;
    Ok(-s[0].u[arm.gripper][2] * 1e3)
}

/// Least-squares slope through the origin of Table 5.3, mm/kg.
pub fn table5_3_slope() -> f64 {
    let (mut num, mut den) = (0.0, 0.0);
    for (i, d) in TABLE5_3_MM.iter().enumerate() {
        let m = (i + 1) as f64;
        num += m * d;
        den += m * m;
    }
    num / den
}

/// Identifies the link wall thickness so that the FEM slope equals Table 5.3's (Illinois regula falsi on
/// log t between 0.2 mm and just below half the tube size). Returns the wall, m.
pub fn calibrate_link_wall(geo: &Geometry) -> Result<f64> {
    let target = table5_3_slope();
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
        return Err(FeaError::Invalid(
            "no link is marked `calibrated = true`".into(),
        ));
    }
    let f = |t: f64| -> Result<f64> {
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
        )));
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

/// Result of the payload study.
pub struct Study {
    pub link_wall: f64,
    pub fem_mm: Vec<f64>,
    pub servo: Servo,
    pub self_weight_mm: f64,
    pub model: Model,
    pub solution_10kg: Solution,
    pub compliance: Matrix6<f64>,
}

/// Runs the study for 1..10 kg.
pub fn study(geo: &Geometry, servo: &Servo) -> Result<Study> {
    if servo.mm.len() != 10 {
        return Err(FeaError::Invalid(format!(
            "servo column needs 10 rows (1..10 kg), got {}",
            servo.mm.len()
        )));
    }
    let arm = geo.build()?;
    let mut sets = Vec::new();
    for kg in 1..=10 {
        let mut l = vec![[0.0; 6]; arm.model.nodes.len()];
        l[arm.gripper][2] = -(kg as f64) * geo.g;
        sets.push(l);
    }
    sets.extend(unit_loads(&arm.model, arm.gripper));
    let mut sols = solve_cases(&arm.model, &Options::default(), Some(sets))?;
    let mut compliance = Matrix6::zeros();
    for (j, s) in sols[10..].iter().enumerate() {
        for i in 0..6 {
            compliance[(i, j)] = s.u[arm.gripper][i];
        }
    }
    let fem_mm: Vec<f64> = sols[..10]
        .iter()
        .map(|s| -s.u[arm.gripper][2] * 1e3)
        .collect();
    let mut sw = arm.model.clone();
    sw.gravity = Some(Vector3::new(0.0, 0.0, -geo.g));
    let self_weight_mm = -crate::analysis::solve(&sw, &Options::default())?.u[arm.gripper][2] * 1e3;
    let mut model = arm.model;
    model.loads = vec![crate::model::PointLoad {
        node: arm.gripper,
        force: Vector3::new(0.0, 0.0, -10.0 * geo.g),
        moment: Vector3::zeros(),
    }];
    Ok(Study {
        link_wall: geo.link_wall,
        fem_mm,
        servo: servo.clone(),
        self_weight_mm,
        model,
        solution_10kg: sols.swap_remove(9),
        compliance,
    })
}

fn rms(v: impl Iterator<Item = f64>) -> f64 {
    let v: Vec<f64> = v.collect();
    (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt()
}

impl Study {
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
        rms((0..10).map(|i| self.fem_mm[i] + self.servo.mm[i] - TABLE5_4_MM[i]))
    }
    /// deflection.csv.
    pub fn csv(&self) -> String {
        let mut o = String::from("payload_kg,fem_mm,servo_mm,fem_plus_servo_mm,table5_3_mm,table5_4_mm,table5_5_mm,servo_source\n");
        for i in 0..10 {
            let _ = writeln!(
                o,
                "{},{:.4},{:.4},{:.4},{},{},{},{}",
                i + 1,
                self.fem_mm[i],
                self.servo.mm[i],
                self.fem_mm[i] + self.servo.mm[i],
                TABLE5_3_MM[i],
                TABLE5_4_MM[i],
                TABLE5_5_GRIPPER_MM[i],
                self.servo.source
            );
        }
        o
    }
    /// Fig. 5.3: FEM, measured, measured − servo.
    pub fn svg(&self) -> String {
        use crate::io::svg::{line_chart, Series};
        let kg = |i: usize| (i + 1) as f64;
        let s = [
            Series {
                label: "FEM (this model)",
                color: "#1f77b4",
                points: (0..10).map(|i| (kg(i), self.fem_mm[i])).collect(),
                dashed: false,
            },
            Series {
                label: "FEM, Table 5.3",
                color: "#17becf",
                points: (0..10).map(|i| (kg(i), TABLE5_3_MM[i])).collect(),
                dashed: true,
            },
            Series {
                label: "measured, Table 5.4",
                color: "#d62728",
                points: (0..10).map(|i| (kg(i), TABLE5_4_MM[i])).collect(),
                dashed: false,
            },
            Series {
                label: "measured − servo (5.4 − servo)",
                color: "#2ca02c",
                points: (0..10)
                    .map(|i| (kg(i), TABLE5_4_MM[i] - self.servo.mm[i]))
                    .collect(),
                dashed: false,
            },
            Series {
                label: "FEM + servo",
                color: "#9467bd",
                points: (0..10)
                    .map(|i| (kg(i), self.fem_mm[i] + self.servo.mm[i]))
                    .collect(),
                dashed: true,
            },
        ];
        line_chart(
            "KUBIR-2 gripper deflection vs payload (seed 001 Fig. 5.3)",
            "payload (kg)",
            "deflection (mm)",
            &s,
        )
    }
    /// Human-readable summary with residuals.
    pub fn summary(&self) -> String {
        let mut o = String::new();
        let t = table5_3_slope();
        let _ = writeln!(o, "calibrated parameter: link_wall = {:.4} mm (wall of the upper-arm and forearm tubes, fitted to the Table 5.3 slope)", self.link_wall * 1e3);
        let _ = writeln!(o, "fem_slope_mm_per_kg {:.5}", self.slope());
        let _ = writeln!(o, "table5_3_slope_mm_per_kg {:.5}", t);
        let _ = writeln!(o, "slope_rel_diff {:+.4e}", self.slope() / t - 1.0);
        let _ = writeln!(o, "rows (kg: fem - table5_3 mm, relative):");
        for i in 0..10 {
            let r = self.fem_mm[i] - TABLE5_3_MM[i];
            let _ = writeln!(
                o,
                "  {:2}: {:+.3} mm {:+.2} %",
                i + 1,
                r,
                100.0 * r / TABLE5_3_MM[i]
            );
        }
        let _ = writeln!(
            o,
            "rms_fem_vs_table5_3_mm {:.4}",
            rms((0..10).map(|i| self.fem_mm[i] - TABLE5_3_MM[i]))
        );
        let _ = writeln!(o, "servo_source {}", self.servo.source);
        let _ = writeln!(
            o,
            "rms_fem_plus_servo_vs_table5_4_mm {:.4}",
            self.rms_vs_table5_4()
        );
        let _ = writeln!(
            o,
            "self_weight_deflection_mm {:.4} (not included in fem_mm, see module docs)",
            self.self_weight_mm
        );
        let c = &self.compliance;
        let _ = writeln!(
            o,
            "gripper compliance (m/N) diag x,y,z: {:.4e} {:.4e} {:.4e}",
            c[(0, 0)],
            c[(1, 1)],
            c[(2, 2)]
        );
        o
    }
}
