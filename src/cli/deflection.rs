//! `biped-cosim deflection --out DIR`: the KUBIR-2 deflection study of Lim, "Two Arms Design and Dynamic
//! Analysis of Biped Walking Robot", M.S. thesis, Korea Maritime University, 2007, ch. 5 (Tables 5.3–5.5,
//! Fig. 5.3; [`biped_cosim::studies::deflection`]). This file only parses, calls and publishes.
use super::CliResult;
use biped_cosim::arm::{io as aio, structure::Geometry};
use biped_cosim::io::publish_staged;
use biped_cosim::studies::deflection;
use std::path::PathBuf;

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
    publish_staged(&a.out, &study.files()?)?;
    print!("{}", study.summary());
    Ok(())
}
