//! The FMUs as shipped load on glibc 2.28 (README, "Portability"): no packaged binary needs a `GLIBC_` symbol
//! version above [`package::GLIBC_BASELINE`], as its dynamic symbol table says (`objdump -T`).
//!
//! The binaries are those the CLI of this build packages ([`package::default_cdylib`]): the glibc 2.28 build of
//! `scripts/build_fmu.sh` (cargo-zigbuild) when it is current. Without it (cargo-zigbuild missing or failed, or
//! sources changed since it ran) the host build is packaged, which needs the build machine's glibc
//! (`hypot@GLIBC_2.35` on Debian 12's successors), and this test fails naming the symbols.
use biped_cosim::cosim::package;
use std::io::Read;
use std::process::Command;

mod fmu_common;
use fmu_common::cdylib;

/// A `GLIBC_` version a binary needs, or `None` for GLIBC_PRIVATE (tied to one glibc build).
type Version = Option<(u32, u32)>;

/// Every `GLIBC_x.y[.z]` and `GLIBC_PRIVATE` that `objdump -T` output names, with the symbol (last column).
fn glibc_needs(objdump_t: &str) -> Vec<(Version, String)> {
    let mut needs = Vec::new();
    for line in objdump_t.lines() {
        let Some(at) = line.find("GLIBC_") else {
            continue;
        };
        let rest = &line[at + "GLIBC_".len()..];
        let symbol = line.split_whitespace().last().unwrap_or("").to_string();
        if rest.starts_with("PRIVATE") {
            needs.push((None, symbol));
            continue;
        }
        let digits: String = rest
            .chars()
            .take_while(|c| c.is_ascii_digit() || *c == '.')
            .collect();
        let mut parts = digits.split('.').map(|p| p.parse::<u32>());
        if let (Some(Ok(major)), Some(Ok(minor))) = (parts.next(), parts.next()) {
            needs.push((Some((major, minor)), symbol));
        }
    }
    needs
}

/// The needs above [`package::GLIBC_BASELINE`] (GLIBC_PRIVATE included).
fn above_baseline(needs: &[(Version, String)]) -> Vec<String> {
    needs
        .iter()
        .filter(|(v, _)| v.is_none_or(|v| v > package::GLIBC_BASELINE))
        .map(|(v, s)| match v {
            Some((a, b)) => format!("{s}@GLIBC_{a}.{b}"),
            None => format!("{s}@GLIBC_PRIVATE"),
        })
        .collect()
}

#[test]
fn the_version_parser_reads_objdump_lines_and_flags_what_is_newer_than_2_28() {
    let sample = "\
libbiped_cosim_fmu.so:     file format elf64-x86-64

DYNAMIC SYMBOL TABLE:
0000000000000000      DF *UND*\t0000000000000000 (GLIBC_2.35) hypot
0000000000000000      DF *UND*\t0000000000000000  GLIBC_2.2.5 free
0000000000000000      DF *UND*\t0000000000000000 (GLIBC_2.28) fcntl64
0000000000000000  w   DF *UND*\t0000000000000000 (GLIBC_2.2.5) __cxa_finalize
0000000000000000      DF *UND*\t0000000000000000  GLIBC_PRIVATE _dl_x
00000000000a1b20 g    DF .text\t0000000000000010  Base        fmi2DoStep
";
    let needs = glibc_needs(sample);
    assert_eq!(needs.len(), 5, "{needs:?}");
    assert_eq!(needs[0], (Some((2, 35)), "hypot".to_string()));
    assert_eq!(needs[1], (Some((2, 2)), "free".to_string()));
    assert_eq!(
        above_baseline(&needs),
        ["hypot@GLIBC_2.35", "_dl_x@GLIBC_PRIVATE"]
    );
}

#[test]
fn no_packaged_binary_needs_a_glibc_newer_than_2_28() {
    let lib = cdylib();
    let out = tempfile::Builder::new()
        .prefix("biped-cosim-glibc-")
        .tempdir()
        .unwrap();
    let fmus = package::package_all(&lib, out.path()).unwrap();
    let mut checked = 0;
    let mut too_new = Vec::new();
    for fmu in &fmus {
        let mut zip = zip::ZipArchive::new(std::fs::File::open(fmu).unwrap()).unwrap();
        let names: Vec<String> = zip
            .file_names()
            .filter(|n| n.starts_with("binaries/") && n.ends_with(".so"))
            .map(str::to_string)
            .collect();
        assert!(!names.is_empty(), "{}: no binary", fmu.display());
        for name in names {
            let mut bytes = Vec::new();
            zip.by_name(&name).unwrap().read_to_end(&mut bytes).unwrap();
            let so = out.path().join("binary.so");
            std::fs::write(&so, &bytes).unwrap();
            let o = Command::new("objdump")
                .arg("-T")
                .arg(&so)
                .output()
                .unwrap_or_else(|e| {
                    panic!("objdump: {e} (Debian package binutils; scripts/setup.sh installs it)")
                });
            assert!(
                o.status.success(),
                "objdump -T {}: {}",
                name,
                String::from_utf8_lossy(&o.stderr)
            );
            let table = String::from_utf8_lossy(&o.stdout);
            let needs = glibc_needs(&table);
            assert!(
                !needs.is_empty(),
                "{} {name}: objdump -T names no GLIBC_ version; the check would prove nothing:\n{table}",
                fmu.display()
            );
            for need in above_baseline(&needs) {
                too_new.push(format!(
                    "{} {name}: {need}",
                    fmu.file_name().unwrap().to_string_lossy()
                ));
            }
            checked += 1;
        }
    }
    assert_eq!(checked, 4, "one binary in each of the four FMUs");
    let (major, minor) = package::GLIBC_BASELINE;
    assert!(
        too_new.is_empty(),
        "the FMUs packaged from {} need a glibc newer than {major}.{minor}:\n  {}\n\
         Build the portable library with scripts/build_fmu.sh (cargo-zigbuild from .venv, scripts/setup.sh) \
         after the last `cargo build`; packaging takes it while it is at least as new as the host build.",
        lib.display(),
        too_new.join("\n  ")
    );
}
