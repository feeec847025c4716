//! Packaging of `.fmu` files: a zip with `modelDescription.xml`, the shared library under
//! `binaries/<platform>/<modelIdentifier>.so`, the robot TOML under `resources/`, `documentation/index.html` and
//! the license texts under `documentation/licenses/` (the FMI 3 layout, used for FMI 2 as well).
//!
//! One cdylib (`libbiped_cosim_fmu.so`) serves every model and both standards: it recognises the model by the
//! GUID / instantiationToken at instantiation, so the same file is copied into every `.fmu`.
use super::error::CosimError;
use super::registry::ModelKind;
use super::vars::{Causality, ModelInfo, VarType};
use super::{xml, FmiVersion};
use std::io::Write;
use std::path::{Path, PathBuf};

/// File name of the FMI cdylib built by `cargo build --release --workspace`.
pub const CDYLIB_NAME: &str = "libbiped_cosim_fmu.so";

/// Rust target triple of the portable FMI library: `scripts/build_fmu.sh` builds it with
/// `cargo zigbuild --target x86_64-unknown-linux-gnu.2.28` into `target/x86_64-unknown-linux-gnu/<profile>/`.
pub const PORTABLE_TRIPLE: &str = "x86_64-unknown-linux-gnu";

/// The oldest glibc the shipped binaries load on (major, minor): the portable build links against glibc 2.28
/// (RHEL 8, Debian 10, Ubuntu 20.04 and later), and `tests/fmu_glibc.rs` fails on any packaged binary that
/// needs a newer `GLIBC_` symbol version.
pub const GLIBC_BASELINE: (u32, u32) = (2, 28);

/// The FMI library to package by default, given the cargo profile directory of the running executable
/// (`target/release`, where `cargo build` puts the CLI and the host build of the library): the portable build
/// `target/x86_64-unknown-linux-gnu/<profile>/libbiped_cosim_fmu.so` when it exists and is at least as new as
/// the host build, else the host build `target/<profile>/libbiped_cosim_fmu.so` (which may not exist; callers
/// check). A host build linked after the portable one is the newer code (sources changed, `cargo build` run
/// without `scripts/build_fmu.sh`), so it wins over a stale portable build; its binaries then need the build
/// machine's glibc, and the glibc check of the test command fails and says so.
pub fn default_cdylib(profile_dir: &Path) -> PathBuf {
    let host = profile_dir.join(CDYLIB_NAME);
    let portable = match (profile_dir.parent(), profile_dir.file_name()) {
        (Some(target), Some(profile)) => {
            target.join(PORTABLE_TRIPLE).join(profile).join(CDYLIB_NAME)
        }
        _ => return host,
    };
    let modified = |p: &Path| std::fs::metadata(p).and_then(|m| m.modified()).ok();
    match (modified(&portable), modified(&host)) {
        (Some(p), Some(h)) if p >= h => portable,
        (Some(_), None) => portable,
        _ => host,
    }
}

/// Whether `lib` is the glibc 2.28 build of [`default_cdylib`] (under `target/<PORTABLE_TRIPLE>/`), judged by
/// its path.
pub fn is_portable_build(lib: &Path) -> bool {
    lib.components().any(|c| c.as_os_str() == PORTABLE_TRIPLE)
}

/// The license texts in `documentation/licenses/` of every FMU, beside `license.txt` ([`license_summary`]).
pub const LICENSE_TEXTS: [(&str, &str); 2] = [
    ("LICENSE-MIT.txt", include_str!("../../LICENSE-MIT")),
    ("LICENSE-APACHE.txt", include_str!("../../LICENSE-APACHE")),
];

/// `documentation/licenses/license.txt`, the entry point FMI 3 names: copyright, license and where the texts are.
pub fn license_summary() -> String {
    let texts: Vec<&str> = LICENSE_TEXTS.iter().map(|(name, _)| *name).collect();
    format!(
        "{}\nLicensed under {} (SPDX), at your option: {}.\n",
        xml::COPYRIGHT,
        xml::LICENSE,
        texts.join(", ")
    )
}

/// Where the checked-in description of a model lives, relative to the repository root.
pub fn description_path(kind: ModelKind, version: FmiVersion) -> PathBuf {
    PathBuf::from("modelDescription")
        .join(version.dir_name())
        .join(format!("{}.xml", kind.identifier()))
}

/// Writes `modelDescription/<fmi2|fmi3>/<Model>.xml` for every shipped model under `root`.
pub fn write_descriptions(root: &Path) -> Result<Vec<PathBuf>, CosimError> {
    let mut written = Vec::new();
    for kind in ModelKind::ALL {
        let info = kind.info();
        for version in FmiVersion::ALL {
            let path = root.join(description_path(kind, version));
            let text = xml::model_description_at(&info, version, xml::RELEASE_DATE)?;
            if let Some(dir) = path.parent() {
                std::fs::create_dir_all(dir).map_err(|source| CosimError::Io {
                    path: dir.into(),
                    source,
                })?;
            }
            std::fs::write(&path, text).map_err(|source| CosimError::Io {
                path: path.clone(),
                source,
            })?;
            written.push(path);
        }
    }
    Ok(written)
}

/// Writes one `.fmu` to `path` with the cdylib bytes `lib` (any registered model, shipped or example).
pub fn write_fmu(
    kind: ModelKind,
    version: FmiVersion,
    lib: &[u8],
    path: &Path,
) -> Result<(), CosimError> {
    write_fmu_with(kind, version, lib, path, &[])
}

/// [`write_fmu`] with further files in `resources/` (name, contents), e.g. a learned correction.
pub fn write_fmu_with(
    kind: ModelKind,
    version: FmiVersion,
    lib: &[u8],
    path: &Path,
    extra_resources: &[(String, String)],
) -> Result<(), CosimError> {
    let info = kind.info();
    let zerr = |source: zip::result::ZipError| CosimError::Zip {
        path: path.into(),
        source,
    };
    let ioerr = |source: std::io::Error| CosimError::Io {
        path: path.into(),
        source,
    };
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).map_err(|source| CosimError::Io {
            path: dir.into(),
            source,
        })?;
    }
    let file = std::fs::File::create(path).map_err(ioerr)?;
    let mut z = zip::ZipWriter::new(file);
    let opts = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .unix_permissions(0o644);
    let bin_opts = opts.unix_permissions(0o755);
    let id = kind.identifier();
    let mut add =
        |name: String, bytes: &[u8], o: zip::write::SimpleFileOptions| -> Result<(), CosimError> {
            z.start_file(name, o).map_err(zerr)?;
            z.write_all(bytes).map_err(ioerr)
        };
    add(
        "modelDescription.xml".into(),
        xml::model_description(&info, version)?.as_bytes(),
        opts,
    )?;
    add(
        format!("binaries/{}/{id}.so", version.platform_dir()),
        lib,
        bin_opts,
    )?;
    for (name, text) in kind.resources()?.iter().chain(extra_resources) {
        add(format!("resources/{name}"), text.as_bytes(), opts)?;
    }
    add(
        "documentation/index.html".into(),
        documentation(kind, &info, version).as_bytes(),
        opts,
    )?;
    add(
        "documentation/licenses/license.txt".into(),
        license_summary().as_bytes(),
        opts,
    )?;
    for (name, text) in LICENSE_TEXTS {
        add(
            format!("documentation/licenses/{name}"),
            text.as_bytes(),
            opts,
        )?;
    }
    z.finish().map_err(zerr)?;
    Ok(())
}

/// Writes `out/fmi2/<Model>.fmu` and `out/fmi3/<Model>.fmu` for every shipped model, with the cdylib at
/// `lib_path`.
pub fn package_all(lib_path: &Path, out: &Path) -> Result<Vec<PathBuf>, CosimError> {
    package(&ModelKind::ALL, lib_path, out)
}

/// Writes `out/fmi2/<Model>.fmu` and `out/fmi3/<Model>.fmu` for each of `kinds`, with the cdylib at `lib_path`.
pub fn package(
    kinds: &[ModelKind],
    lib_path: &Path,
    out: &Path,
) -> Result<Vec<PathBuf>, CosimError> {
    let lib = std::fs::read(lib_path).map_err(|source| CosimError::Io {
        path: lib_path.into(),
        source,
    })?;
    let mut written = Vec::new();
    for version in FmiVersion::ALL {
        for &kind in kinds {
            let path = out
                .join(version.dir_name())
                .join(format!("{}.fmu", kind.identifier()));
            write_fmu(kind, version, &lib, &path)?;
            written.push(path);
        }
    }
    Ok(written)
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// `documentation/index.html`: variables with units, equations, an example.
pub fn documentation(kind: ModelKind, info: &ModelInfo, version: FmiVersion) -> String {
    let mut rows = String::new();
    // FMI 3: an array is one row (its name with [N], the elements' starts), FMI 2: every scalar
    for v in info.variables.iter().filter(|v| match version {
        FmiVersion::Fmi2 => true,
        FmiVersion::Fmi3 => info.fmi3_len(v.vr).is_some(),
    }) {
        let elements: &[super::Variable] = match (&v.array, version) {
            (Some(a), FmiVersion::Fmi3) => &info.variables[v.vr as usize..v.vr as usize + a.len],
            _ => std::slice::from_ref(v),
        };
        let start = |e: &super::Variable| match (e.causality, e.start, e.ty) {
            (Causality::Output | Causality::Independent, _, _) | (_, None, _) => String::new(),
            (_, Some(s), VarType::Boolean) => (s != 0.0).to_string(),
            (_, Some(s), _) => s.to_string(),
        };
        let starts: Vec<String> = elements.iter().map(start).collect();
        let ranges: Vec<String> = elements
            .iter()
            .filter_map(|e| match (e.min, e.max) {
                (None, None) => None,
                (lo, hi) => Some(format!(
                    "[{}, {}]",
                    lo.map_or("-inf".into(), |x| x.to_string()),
                    hi.map_or("inf".into(), |x| x.to_string())
                )),
            })
            .collect();
        let (name, description) = match (&v.array, version) {
            (Some(a), FmiVersion::Fmi3) => {
                (format!("{}[{}]", a.name, a.len), a.description.as_str())
            }
            _ => (v.name.clone(), v.description.as_str()),
        };
        rows.push_str(&format!(
            "<tr><td>{}</td><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            v.vr,
            esc(&name),
            v.causality.as_str(),
            v.ty.name(),
            v.unit.unwrap_or(""),
            v.display_unit.unwrap_or(""),
            starts.join(" ").trim(),
            ranges.join(" "),
            esc(description)
        ));
    }
    let id = kind.identifier();
    let dir = version.dir_name();
    let references = match kind.references() {
        [] => String::new(),
        papers => {
            let items: String = papers
                .iter()
                .map(|p| format!("<li>{}</li>\n", esc(p)))
                .collect();
            format!("<h2>References</h2>\n<ol>\n{items}</ol>\n")
        }
    };
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{id} ({dir})</title>\n<style>body{{font-family:sans-serif;max-width:70em;margin:auto}}table{{border-collapse:collapse}}td,th{{border:1px solid #ccc;padding:2px 6px;font-size:90%}}</style></head>\n<body>\n<h1>{id}</h1>\n<p>{}</p>\n<p>FMI {} Co-Simulation, generated by {}.{} SI units inside; angles are displayed in deg, deflections in mm.</p>\n<h2>Equations</h2>\n{}\n<h2>Variables</h2>\n<table><tr><th>vr</th><th>name</th><th>causality</th><th>type</th><th>unit</th><th>display</th><th>start</th><th>range</th><th>description</th></tr>\n{rows}</table>\n<h2>Example (FMPy)</h2>\n<pre>{}</pre>\n{references}<h2>License</h2>\n<p>{}. Licensed under {}: see <code>documentation/licenses/</code>.</p>\n</body></html>\n",
        esc(info.description),
        if version == FmiVersion::Fmi2 { "2.0" } else { "3.0" },
        xml::GENERATION_TOOL,
        match info.resource_file {
            Some(file) => format!(" Robot data: <code>resources/{file}</code> (TOML; edit it to change the robot without rebuilding)."),
            None => String::new(),
        },
        kind.equations(),
        esc(&kind.example(version)),
        esc(xml::COPYRIGHT),
        xml::LICENSE,
    )
}
