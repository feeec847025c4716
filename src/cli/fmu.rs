//! `biped-cosim fmu --out DIR`: packages the FMI 2 and FMI 3 Co-Simulation FMUs of BipedGait and KubirArm;
//! `biped-cosim fmu --write-descriptions` regenerates the checked-in `modelDescription/` files;
//! `biped-cosim fmu --reference MODEL ...` writes the library's own computation of a case as CSV (what host
//! tests compare an FMU run against).
use super::CliResult;
use biped_cosim::cosim::{package, reference, ModelKind};
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Output directory: writes DIR/fmi2/<Model>.fmu and DIR/fmi3/<Model>.fmu.
    #[arg(long, required_unless_present_any = ["write_descriptions", "reference"])]
    pub out: Option<PathBuf>,
    /// Package only MODEL (repeatable; any registered model, e.g. the example Oscillator). Default: the shipped
    /// models.
    #[arg(long = "model", value_parser = parse_model)]
    pub models: Vec<ModelKind>,
    /// The FMI shared library to package (default: the glibc 2.28 build
    /// ../x86_64-unknown-linux-gnu/release/libbiped_cosim_fmu.so when it is current, else libbiped_cosim_fmu.so
    /// next to this executable; README, "Portability").
    #[arg(long)]
    pub lib: Option<PathBuf>,
    /// Regenerate modelDescription/fmi2/*.xml and modelDescription/fmi3/*.xml under --root.
    #[arg(long)]
    pub write_descriptions: bool,
    /// Repository root for --write-descriptions.
    #[arg(long, default_value = ".")]
    pub root: PathBuf,
    /// Run the library's own computation of MODEL (any registered model) and write it to --csv.
    #[arg(long, value_parser = parse_model, requires = "csv")]
    pub reference: Option<ModelKind>,
    /// Stop time of --reference (s).
    #[arg(long, default_value_t = 1.0)]
    pub stop_time: f64,
    /// Communication interval of --reference (s).
    #[arg(long, default_value_t = 1e-3)]
    pub interval: f64,
    /// Start value NAME=VALUE of a parameter or input for --reference (repeatable).
    #[arg(long = "start", value_parser = parse_start)]
    pub starts: Vec<(String, f64)>,
    /// Input signals for --reference: CSV with a time column, then one column per input, linear in between
    /// (format: docs/formats.md, "Reference-input CSV").
    #[arg(long)]
    pub input_csv: Option<PathBuf>,
    /// Robot-data directory for --reference (default: the data the FMUs ship in resources/).
    #[arg(long)]
    pub resources: Option<PathBuf>,
    /// Output CSV of --reference.
    #[arg(long)]
    pub csv: Option<PathBuf>,
}

fn parse_model(s: &str) -> Result<ModelKind, String> {
    ModelKind::find(s).ok_or_else(|| {
        let known: Vec<&str> = ModelKind::registered().map(|k| k.identifier()).collect();
        format!("unknown model {s:?}: {}", known.join(", "))
    })
}

fn parse_start(s: &str) -> Result<(String, f64), String> {
    super::parse_assignment(s, "NAME=VALUE")
}

pub fn run(a: Args) -> CliResult {
    if a.write_descriptions {
        for p in package::write_descriptions(&a.root)? {
            println!("wrote {}", p.display());
        }
    }
    if let (Some(kind), Some(csv)) = (a.reference, &a.csv) {
        let signals = match &a.input_csv {
            Some(p) => reference::Signals::parse_csv(
                &std::fs::read_to_string(p).map_err(|e| format!("{}: {e}", p.display()))?,
            )?,
            None => reference::Signals::default(),
        };
        // The packaged resources in a temporary directory, removed when the run ends.
        let tmp;
        let res = match &a.resources {
            Some(r) => r.clone(),
            None => {
                tmp = tempfile::Builder::new()
                    .prefix("biped-cosim-reference-")
                    .tempdir()
                    .map_err(|e| format!("temporary directory: {e}"))?;
                kind.write_resources(tmp.path())?;
                tmp.path().to_path_buf()
            }
        };
        let traj = reference::run(kind, &res, &a.starts, &signals, a.stop_time, a.interval)?;
        biped_cosim::io::write_atomic(csv, traj.to_csv().as_bytes())?;
        println!("wrote {} ({} samples)", csv.display(), traj.rows.len());
    }
    let Some(out) = a.out else { return Ok(()) };
    let lib = super::shipped_library("fmu", a.lib.as_deref())?;
    let models = if a.models.is_empty() {
        ModelKind::ALL.to_vec()
    } else {
        a.models
    };
    for p in package::package(&models, &lib, &out)? {
        println!("wrote {}", p.display());
    }
    Ok(())
}
