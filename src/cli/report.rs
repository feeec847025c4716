//! `biped-cosim report OUT`: writes `OUT/report.md` from the results in OUT ([`biped_cosim::studies::report`]).
use super::CliResult;
use biped_cosim::io::write_atomic;
use biped_cosim::studies::report;
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The output directory of scripts/reproduce.sh.
    #[arg(default_value = "out")]
    pub out: PathBuf,
}

pub fn run(a: Args) -> CliResult {
    let md = report::write(&a.out)?;
    let path = a.out.join("report.md");
    write_atomic(&path, md.as_bytes())?;
    println!("report: {}", path.display());
    Ok(())
}
