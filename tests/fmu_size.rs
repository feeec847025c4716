//! The FMUs as shipped: each binary inside is at most 3 MiB (the release profile strips the FMI library,
//! Cargo.toml) and each FMU carries its license texts. The binaries are those the CLI packages
//! (`package::default_cdylib`): the glibc 2.28 build of `scripts/build_fmu.sh` when it is current, 2,292,704
//! bytes when measured (issue 14; the host build 2,279,144).
use biped_cosim::cosim::package;
use std::io::Read;

mod fmu_common;
use fmu_common::cdylib;

/// At most this many bytes per packaged binary.
const MAX_BINARY: u64 = 3 * 1024 * 1024;

#[test]
fn every_packaged_binary_is_at_most_3_mib_and_every_fmu_carries_its_licenses() {
    let out = tempfile::tempdir().unwrap();
    let fmus = package::package_all(&cdylib(), out.path()).unwrap();
    assert_eq!(fmus.len(), 4);
    for fmu in fmus {
        let mut zip = zip::ZipArchive::new(std::fs::File::open(&fmu).unwrap()).unwrap();
        let names: Vec<String> = zip.file_names().map(str::to_string).collect();
        let binaries: Vec<&String> = names
            .iter()
            .filter(|n| n.starts_with("binaries/"))
            .collect();
        assert!(!binaries.is_empty(), "{}: no binary", fmu.display());
        for name in binaries {
            let size = zip.by_name(name).unwrap().size();
            assert!(
                size <= MAX_BINARY,
                "{} {name}: {size} bytes > 3 MiB",
                fmu.display()
            );
        }
        for (license, text) in package::LICENSE_TEXTS {
            let mut got = String::new();
            zip.by_name(&format!("documentation/licenses/{license}"))
                .unwrap()
                .read_to_string(&mut got)
                .unwrap();
            assert_eq!(got, text, "{}: {license}", fmu.display());
        }
        assert!(names.contains(&"documentation/licenses/license.txt".to_string()));
    }
}
