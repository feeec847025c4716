//! `biped-cosim deflection --out DIR`: the KUBIR-2 deflection study of Lim, "Two Arms Design and Dynamic
//! Analysis of Biped Walking Robot", M.S. thesis, Korea Maritime University, 2007, ch. 5 (Tables 5.3–5.5,
//! Fig. 5.3; [`biped_cosim::studies::deflection`]); with `--solid` also on the solid model of Table 5.2 (housings
//! meshed by Gmsh through scripts/mesh_kubir2.py). This file only parses, calls and publishes.
use super::CliResult;
use biped_cosim::arm::{io as aio, structure::Geometry};
use biped_cosim::io::publish_staged;
use biped_cosim::studies::deflection;
use std::path::{Path, PathBuf};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Output directory.
    #[arg(long)]
    pub out: PathBuf,
    /// Arm geometry file (TOML); default data/kubir2_structure.toml.
    #[arg(long)]
    pub geometry: Option<PathBuf>,
    /// Re-run the calibration of the link wall thickness against Table 5.3 and print the value.
    #[arg(long)]
    pub calibrate: bool,
    /// Also run the payload on the solid model of Table 5.2 (Gmsh tet10 housings, 360 beams) and write
    /// deflection_solid.csv / summary_solid.txt beside the beam/hex model's results.
    #[arg(long)]
    pub solid: bool,
    /// Solid mesh to use (Gmsh .msh 4.1 from scripts/mesh_kubir2.py); default: mesh it into DIR.
    #[arg(long, requires = "solid")]
    pub mesh: Option<PathBuf>,
    /// Target number of solid elements when meshing (Table 5.2: 104642).
    #[arg(long, default_value_t = 104_642, requires = "solid")]
    pub elements: usize,
    /// No progress line on stderr.
    #[arg(long)]
    pub quiet: bool,
    /// Print the solid solve's details on stderr (the solver choice, per multigrid level the equations,
    /// non-zeros, set-up and solve times, the CG iterations).
    #[arg(long, requires = "solid")]
    pub verbose: bool,
}

pub fn run(a: Args) -> CliResult {
    let path = a.geometry.clone().unwrap_or_else(|| {
        PathBuf::from(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/data/kubir2_structure.toml"
        ))
    });
    let mut geo = Geometry::read(&path)?;
    if a.calibrate {
        let t = deflection::calibrate_link_wall(&geo)?;
        println!(
            "calibrated link_wall = {:.6} mm (was {:.6} mm in {})",
            t * 1e3,
            geo.link_wall * 1e3,
            path.display()
        );
        geo.link_wall = t;
    }
    let servo = deflection::servo_from_table5_5(&aio::builtin_model()?)?;
    let study = deflection::study(&geo, &servo)?;
    let mut files = study.files()?;
    let mut summary = study.summary();
    if a.solid {
        let mesh_path = match &a.mesh {
            Some(p) => p.clone(),
            None => mesh_housings(&path, &a.out, a.elements)?,
        };
        let mesh = fea::io::msh::read(&mesh_path)?;
        let opts = fea::analysis::Options {
            progress: !a.quiet,
            verbose: a.verbose,
            ..Default::default()
        };
        let cmp = deflection::solid_comparison(&geo, &mesh, 360, &opts)?;
        files.extend(cmp.files()?);
        summary += &cmp.summary();
    }
    publish_staged(&a.out, &files)?;
    print!("{summary}");
    Ok(())
}

/// Runs scripts/mesh_kubir2.py (Gmsh) on the geometry file; the mesh goes to DIR/kubir2_solid.msh.
fn mesh_housings(geometry: &Path, out: &Path, elements: usize) -> Result<PathBuf, super::CliError> {
    let python = biped_cosim::studies::system::find_python(None)?;
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("scripts/mesh_kubir2.py");
    std::fs::create_dir_all(out)?;
    let msh = out.join("kubir2_solid.msh");
    let st = std::process::Command::new(&python)
        .arg(&script)
        .arg("--geometry")
        .arg(geometry)
        .arg("--elements")
        .arg(elements.to_string())
        .arg("--out")
        .arg(&msh)
        .status()?;
    if !st.success() {
        return Err(format!(
            "{} {} failed ({st}); is gmsh installed (scripts/requirements.txt)?",
            python.display(),
            script.display()
        )
        .into());
    }
    Ok(msh)
}
