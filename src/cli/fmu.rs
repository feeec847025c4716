//! `biped-cosim fmu --out DIR`: packages the FMI 2 and FMI 3 Co-Simulation FMUs of BipedGait and KubirArm;
//! `biped-cosim fmu --write-descriptions` regenerates the checked-in `modelDescription/` files.
use super::CliResult;
use biped_cosim::cosim::package;
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Output directory: writes DIR/fmi2/<Model>.fmu and DIR/fmi3/<Model>.fmu.
    #[arg(long, required_unless_present = "write_descriptions")]
    pub out: Option<PathBuf>,
    /// The FMI shared library to package (default: libbiped_cosim_fmu.so next to this executable).
    #[arg(long)]
    pub lib: Option<PathBuf>,
    /// Regenerate modelDescription/fmi2/*.xml and modelDescription/fmi3/*.xml under --root.
    #[arg(long)]
    pub write_descriptions: bool,
    /// Repository root for --write-descriptions.
    #[arg(long, default_value = ".")]
    pub root: PathBuf,
}

pub fn run(a: Args) -> CliResult {
    if a.write_descriptions {
        for p in package::write_descriptions(&a.root)? {
            println!("wrote {}", p.display());
        }
    }
    let Some(out) = a.out else { return Ok(()) };
    let lib = match a.lib {
        Some(l) => l,
        None => {
            let exe = std::env::current_exe()?;
            exe.parent()
                .map(|d| d.join(package::CDYLIB_NAME))
                .ok_or("cannot locate the directory of this executable")?
        }
    };
    if !lib.is_file() {
        return Err(format!(
            "FMI library {} not found: build it with `cargo build --release --workspace` (the cdylib is built only \
             when the biped-cosim-fmu package is built), or pass --lib PATH",
            lib.display()
        )
        .into());
    }
    for p in package::package_all(&lib, &out)? {
        println!("wrote {}", p.display());
    }
    Ok(())
}
