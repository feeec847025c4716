//! The safe API of the importer: [`Fmu`] (a `.fmu` unzipped into a temporary directory, its description read
//! and its Linux x86-64 binary loaded) and [`Instance`] (one Co-Simulation instance driven through the
//! standard's C functions, freed on drop). Every failing call becomes a [`HostError`] carrying the status and
//! the messages the FMU logged.
use std::ffi::{c_char, c_int, CString};
use std::io::Read;
use std::path::{Path, PathBuf};

use crate::description::{ModelDescription, ScalarVariable};
use crate::error::HostError;
use crate::ffi::{self, Api, Component, LogMessage, Logger, Status};

/// Platform folder of the binaries this host loads.
pub const PLATFORM: &str = "linux64";

/// An FMU unpacked into a temporary directory (removed on drop) with its binary loaded.
pub struct Fmu {
    path: PathBuf,
    description: ModelDescription,
    resource_uri: CString,
    // Field order = drop order: the library is unloaded before the directory holding it is removed.
    api: Api,
    dir: tempfile::TempDir,
}

impl std::fmt::Debug for Fmu {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Fmu")
            .field("path", &self.path)
            .field("model", &self.description.model_name)
            .field("dir", &self.dir.path())
            .finish()
    }
}

/// `file://` URI of an absolute path, percent-encoding every byte outside RFC 3986's unreserved set and `/`.
fn file_uri(path: &Path) -> String {
    use std::os::unix::ffi::OsStrExt;
    let mut s = String::from("file://");
    for &b in path.as_os_str().as_bytes() {
        if b.is_ascii_alphanumeric() || b"-._~/".contains(&b) {
            s.push(b as char);
        } else {
            s.push_str(&format!("%{b:02X}"));
        }
    }
    s
}

impl Fmu {
    /// Unzips `path` into a new temporary directory, reads its description and loads its Linux x86-64 binary.
    pub fn load(path: &Path) -> Result<Fmu, HostError> {
        let file = std::fs::File::open(path).map_err(|source| HostError::Read {
            path: path.into(),
            source,
        })?;
        let zerr = |source| HostError::Zip {
            path: path.into(),
            source,
        };
        let mut zip = zip::ZipArchive::new(file).map_err(zerr)?;
        let dir = tempfile::Builder::new()
            .prefix("biped-cosim-fmu-")
            .tempdir()
            .map_err(|source| HostError::Extract {
                path: std::env::temp_dir(),
                source,
            })?;
        for i in 0..zip.len() {
            let mut entry = zip.by_index(i).map_err(zerr)?;
            // Entries that would escape the directory (absolute, `..`) are refused, not extracted.
            let Some(rel) = entry.enclosed_name() else {
                return Err(HostError::Invalid {
                    path: path.into(),
                    message: format!("entry {:?} points outside the archive", entry.name()),
                });
            };
            let out = dir.path().join(rel);
            let xerr = |source| HostError::Extract {
                path: out.clone(),
                source,
            };
            if entry.is_dir() {
                std::fs::create_dir_all(&out).map_err(xerr)?;
                continue;
            }
            if let Some(p) = out.parent() {
                std::fs::create_dir_all(p).map_err(xerr)?;
            }
            let mut bytes = Vec::with_capacity(entry.size() as usize);
            entry
                .read_to_end(&mut bytes)
                .map_err(|source| HostError::ZipEntry {
                    path: path.into(),
                    entry: entry.name().into(),
                    source,
                })?;
            std::fs::write(&out, bytes).map_err(xerr)?;
        }
        let md_path = dir.path().join("modelDescription.xml");
        let md_text =
            std::fs::read_to_string(&md_path).map_err(|source| HostError::NoDescription {
                path: path.into(),
                source,
            })?;
        let description = ModelDescription::parse(&md_text, path)?;
        if description.fmi_version != "2.0" {
            return Err(HostError::Unsupported {
                path: path.into(),
                message: format!("fmiVersion is {:?}", description.fmi_version),
            });
        }
        if description.model_identifier.is_empty() {
            return Err(HostError::Unsupported {
                path: path.into(),
                message: "no CoSimulation element in modelDescription.xml".into(),
            });
        }
        let bin = dir
            .path()
            .join("binaries")
            .join(PLATFORM)
            .join(format!("{}.so", description.model_identifier));
        if !bin.is_file() {
            let present: Vec<String> = std::fs::read_dir(dir.path().join("binaries"))
                .map(|rd| {
                    rd.filter_map(|e| e.ok())
                        .map(|e| e.file_name().to_string_lossy().into_owned())
                        .collect()
                })
                .unwrap_or_default();
            return Err(HostError::Invalid {
                path: path.into(),
                message: format!(
                    "no binary binaries/{PLATFORM}/{}.so (platforms in the FMU: {})",
                    description.model_identifier,
                    if present.is_empty() {
                        "none".into()
                    } else {
                        present.join(", ")
                    }
                ),
            });
        }
        let api = Api::load(&bin)?;
        // SAFETY: fmi2GetVersion takes no argument and returns a static NUL-terminated string (FMI 2.0 §2.1.4).
        let version = unsafe { ffi::text((api.get_version)()) };
        if version != "2.0" {
            return Err(HostError::Unsupported {
                path: path.into(),
                message: format!("the binary's fmi2GetVersion() is {version:?}"),
            });
        }
        let resources = dir.path().join("resources");
        let resource_uri = CString::new(file_uri(&resources)).map_err(|source| HostError::Nul {
            function: "Fmu::load",
            what: format!("the resource URI of {}", path.display()),
            source,
        })?;
        Ok(Fmu {
            path: path.into(),
            description,
            resource_uri,
            api,
            dir,
        })
    }

    /// The parsed description.
    pub fn description(&self) -> &ModelDescription {
        &self.description
    }

    /// The `.fmu` file this was loaded from.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The directory the FMU is unpacked in (its `resources/` is what the instances read).
    pub fn unpacked_dir(&self) -> &Path {
        self.dir.path()
    }

    /// The variable called `name`.
    pub fn variable(&self, name: &str) -> Result<&ScalarVariable, HostError> {
        if let Some(v) = self.description.variables.iter().find(|v| v.name == name) {
            return Ok(v);
        }
        // Suggest names sharing the first dotted segment (or a case-insensitive match).
        let head = name.split(['.', '[']).next().unwrap_or(name).to_lowercase();
        let close: Vec<&str> = self
            .description
            .variables
            .iter()
            .map(|v| v.name.as_str())
            .filter(|n| n.eq_ignore_ascii_case(name) || n.to_lowercase().starts_with(&head))
            .take(8)
            .collect();
        let hint = if close.is_empty() {
            format!(" ({} variables declared)", self.description.variables.len())
        } else {
            format!(" (similar: {})", close.join(", "))
        };
        Err(HostError::UnknownVariable {
            model: self.description.model_name.clone(),
            name: name.into(),
            hint,
        })
    }

    /// Value reference of the Real variable `name`.
    pub fn real_vr(&self, name: &str) -> Result<u32, HostError> {
        self.typed_vr(name, "Real")
    }

    /// Value reference of the Integer variable `name`.
    pub fn integer_vr(&self, name: &str) -> Result<u32, HostError> {
        self.typed_vr(name, "Integer")
    }

    /// Value reference of the Boolean variable `name`.
    pub fn boolean_vr(&self, name: &str) -> Result<u32, HostError> {
        self.typed_vr(name, "Boolean")
    }

    fn typed_vr(&self, name: &str, ty: &'static str) -> Result<u32, HostError> {
        let v = self.variable(name)?;
        if v.ty != ty {
            return Err(HostError::WrongType {
                model: self.description.model_name.clone(),
                name: name.into(),
                actual: v.ty.clone(),
                requested: ty,
            });
        }
        Ok(v.value_reference)
    }

    /// Creates a Co-Simulation instance called `name`; `logging_on` asks the FMU for its debug messages too
    /// (errors are logged either way by well-behaved FMUs).
    pub fn instantiate(&self, name: &str, logging_on: bool) -> Result<Instance<'_>, HostError> {
        let cname = CString::new(name).map_err(|source| HostError::Nul {
            function: "fmi2Instantiate",
            what: format!("instance name {name:?}"),
            source,
        })?;
        let guid =
            CString::new(self.description.guid.as_str()).map_err(|source| HostError::Nul {
                function: "fmi2Instantiate",
                what: "the GUID".into(),
                source,
            })?;
        let logger = Logger::new();
        const CO_SIMULATION: c_int = 1;
        // SAFETY: fmi2Instantiate with valid NUL-terminated strings that outlive the call, and the callbacks of
        // `logger`, which the returned `Instance` owns and so outlive the component (FMI 2.0 lets the FMU keep
        // the callbacks pointer; `Logger` boxes everything it points to).
        let c = unsafe {
            (self.api.instantiate)(
                cname.as_ptr(),
                CO_SIMULATION,
                guid.as_ptr(),
                self.resource_uri.as_ptr(),
                logger.callbacks(),
                0,
                c_int::from(logging_on),
            )
        };
        if c.is_null() {
            return Err(HostError::Instantiate {
                model: self.description.model_name.clone(),
                instance: name.into(),
                log: logger.messages(),
            });
        }
        Ok(Instance {
            fmu: self,
            name: name.into(),
            component: c,
            logger,
        })
    }
}

/// One instance of an FMU. Freed (`fmi2FreeInstance`) on drop.
pub struct Instance<'a> {
    fmu: &'a Fmu,
    name: String,
    component: Component,
    /// Dropped after the body of `Drop::drop` has freed the component.
    logger: Logger,
}

impl Instance<'_> {
    /// Instance name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Everything the FMU has logged so far.
    pub fn log(&self) -> Vec<LogMessage> {
        self.logger.messages()
    }

    fn check(&self, function: &'static str, status: c_int) -> Result<Status, HostError> {
        let s = Status::from_raw(status);
        match s {
            Status::Ok | Status::Warning => Ok(s),
            _ => Err(HostError::Call {
                function,
                status: s,
                instance: self.name.clone(),
                log: self.log(),
            }),
        }
    }

    /// `fmi2SetDebugLogging`: debug messages on or off, for `categories` (empty: all of them).
    pub fn set_debug_logging(
        &mut self,
        logging_on: bool,
        categories: &[&str],
    ) -> Result<Status, HostError> {
        let owned: Vec<CString> = categories
            .iter()
            .map(|c| {
                CString::new(*c).map_err(|source| HostError::Nul {
                    function: "fmi2SetDebugLogging",
                    what: format!("category {c:?}"),
                    source,
                })
            })
            .collect::<Result<_, _>>()?;
        let ptrs: Vec<*const c_char> = owned.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: `ptrs` holds `ptrs.len()` NUL-terminated strings that outlive the call; the component is live.
        let s = unsafe {
            (self.fmu.api.set_debug_logging)(
                self.component,
                c_int::from(logging_on),
                ptrs.len(),
                ptrs.as_ptr(),
            )
        };
        self.check("fmi2SetDebugLogging", s)
    }

    /// `fmi2SetupExperiment`.
    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Result<Status, HostError> {
        // SAFETY: `component` is a live instance of this FMU (freed only in Drop).
        let s = unsafe {
            (self.fmu.api.setup_experiment)(
                self.component,
                c_int::from(tolerance.is_some()),
                tolerance.unwrap_or(0.0),
                start,
                c_int::from(stop.is_some()),
                stop.unwrap_or(0.0),
            )
        };
        self.check("fmi2SetupExperiment", s)
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization_mode(&mut self) -> Result<Status, HostError> {
        // SAFETY: as in `setup_experiment`.
        let s = unsafe { (self.fmu.api.enter_initialization_mode)(self.component) };
        self.check("fmi2EnterInitializationMode", s)
    }

    /// `fmi2ExitInitializationMode`.
    pub fn exit_initialization_mode(&mut self) -> Result<Status, HostError> {
        // SAFETY: as in `setup_experiment`.
        let s = unsafe { (self.fmu.api.exit_initialization_mode)(self.component) };
        self.check("fmi2ExitInitializationMode", s)
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> Result<Status, HostError> {
        // SAFETY: as in `setup_experiment`.
        let s = unsafe { (self.fmu.api.terminate)(self.component) };
        self.check("fmi2Terminate", s)
    }

    /// `fmi2Reset`.
    pub fn reset(&mut self) -> Result<Status, HostError> {
        // SAFETY: as in `setup_experiment`.
        let s = unsafe { (self.fmu.api.reset)(self.component) };
        self.check("fmi2Reset", s)
    }

    fn same_len(function: &'static str, vrs: usize, values: usize) -> Result<(), HostError> {
        if vrs != values {
            return Err(HostError::Argument {
                function,
                message: format!("{vrs} value references but {values} values"),
            });
        }
        Ok(())
    }

    /// `fmi2SetReal`.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<Status, HostError> {
        Self::same_len("fmi2SetReal", vrs.len(), values.len())?;
        // SAFETY: both arrays hold `vrs.len()` elements and outlive the call; the component is live.
        let s = unsafe {
            (self.fmu.api.set_real)(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr())
        };
        self.check("fmi2SetReal", s)
    }

    /// `fmi2GetReal`.
    pub fn get_real(&mut self, vrs: &[u32]) -> Result<Vec<f64>, HostError> {
        let mut out = vec![0.0; vrs.len()];
        self.get_real_into(vrs, &mut out)?;
        Ok(out)
    }

    /// `fmi2GetReal` into a caller's buffer (no allocation).
    pub fn get_real_into(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<Status, HostError> {
        Self::same_len("fmi2GetReal", vrs.len(), out.len())?;
        // SAFETY: both arrays hold `vrs.len()` elements and outlive the call; the component is live.
        let s = unsafe {
            (self.fmu.api.get_real)(self.component, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
        };
        self.check("fmi2GetReal", s)
    }

    /// `fmi2SetInteger`.
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<Status, HostError> {
        Self::same_len("fmi2SetInteger", vrs.len(), values.len())?;
        // SAFETY: both arrays hold `vrs.len()` elements and outlive the call; the component is live.
        let s = unsafe {
            (self.fmu.api.set_integer)(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr())
        };
        self.check("fmi2SetInteger", s)
    }

    /// `fmi2GetInteger`.
    pub fn get_integer(&mut self, vrs: &[u32]) -> Result<Vec<i32>, HostError> {
        let mut out = vec![0; vrs.len()];
        // SAFETY: both arrays hold `vrs.len()` elements and outlive the call; the component is live.
        let s = unsafe {
            (self.fmu.api.get_integer)(self.component, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
        };
        self.check("fmi2GetInteger", s)?;
        Ok(out)
    }

    /// `fmi2SetBoolean`.
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<Status, HostError> {
        Self::same_len("fmi2SetBoolean", vrs.len(), values.len())?;
        let raw: Vec<c_int> = values.iter().map(|&b| c_int::from(b)).collect();
        // SAFETY: both arrays hold `vrs.len()` elements and outlive the call; the component is live.
        let s = unsafe {
            (self.fmu.api.set_boolean)(self.component, vrs.as_ptr(), vrs.len(), raw.as_ptr())
        };
        self.check("fmi2SetBoolean", s)
    }

    /// `fmi2GetBoolean`.
    pub fn get_boolean(&mut self, vrs: &[u32]) -> Result<Vec<bool>, HostError> {
        let mut raw: Vec<c_int> = vec![0; vrs.len()];
        // SAFETY: both arrays hold `vrs.len()` elements and outlive the call; the component is live.
        let s = unsafe {
            (self.fmu.api.get_boolean)(self.component, vrs.as_ptr(), vrs.len(), raw.as_mut_ptr())
        };
        self.check("fmi2GetBoolean", s)?;
        Ok(raw.into_iter().map(|b| b != 0).collect())
    }

    /// `fmi2DoStep` from communication point `t` over `h` (a new step: `noSetFMUStatePriorToCurrentPoint`
    /// true). Discard, Error and Fatal become errors.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<Status, HostError> {
        // SAFETY: as in `setup_experiment`.
        let s = unsafe { (self.fmu.api.do_step)(self.component, t, h, 1) };
        self.check("fmi2DoStep", s)
    }
}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        // SAFETY: the component is live and freed exactly once, here; the logger it may call during
        // FreeInstance is still alive (fields drop after this body).
        unsafe { (self.fmu.api.free_instance)(self.component) };
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Write;

    #[test]
    fn file_uri_percent_encodes() {
        assert_eq!(
            file_uri(Path::new("/tmp/a b/résumé")),
            "file:///tmp/a%20b/r%C3%A9sum%C3%A9"
        );
    }

    /// A zip at `path` with the given (name, contents) entries.
    fn zip_with(path: &Path, entries: &[(&str, &str)]) {
        let mut z = zip::ZipWriter::new(std::fs::File::create(path).unwrap());
        for (name, text) in entries {
            z.start_file(*name, zip::write::SimpleFileOptions::default())
                .unwrap();
            z.write_all(text.as_bytes()).unwrap();
        }
        z.finish().unwrap();
    }

    fn description(fmi_version: &str, co_simulation: &str) -> String {
        format!(
            r#"<fmiModelDescription fmiVersion="{fmi_version}" modelName="M" guid="{{g}}">{co_simulation}
  <ModelVariables><ScalarVariable name="x" valueReference="0"><Real/></ScalarVariable></ModelVariables>
</fmiModelDescription>"#
        )
    }

    /// Each way a file can fail to be an FMU this host runs gets its own error, with the cause as `source`,
    /// before any library is loaded.
    #[test]
    fn load_refuses_what_is_not_a_runnable_fmu() {
        use std::error::Error;
        let dir = tempfile::tempdir().unwrap();
        let at = |name: &str| dir.path().join(name);

        let e = Fmu::load(&at("missing.fmu")).unwrap_err();
        assert!(matches!(e, HostError::Read { .. }), "{e:?}");
        assert!(e.source().is_some());

        std::fs::write(at("garbage.fmu"), b"PK not really").unwrap();
        let e = Fmu::load(&at("garbage.fmu")).unwrap_err();
        assert!(matches!(e, HostError::Zip { .. }), "{e:?}");
        assert!(e.source().is_some());

        zip_with(&at("empty.fmu"), &[("readme.txt", "hello")]);
        let e = Fmu::load(&at("empty.fmu")).unwrap_err();
        assert!(matches!(e, HostError::NoDescription { .. }), "{e:?}");

        zip_with(
            &at("bad_xml.fmu"),
            &[("modelDescription.xml", "<fmiModelDescription")],
        );
        let e = Fmu::load(&at("bad_xml.fmu")).unwrap_err();
        assert!(matches!(e, HostError::Description { .. }), "{e:?}");
        assert!(e.source().is_some());

        let cs = r#"<CoSimulation modelIdentifier="M"/>"#;
        zip_with(
            &at("v3.fmu"),
            &[("modelDescription.xml", &description("3.0", cs))],
        );
        let e = Fmu::load(&at("v3.fmu")).unwrap_err();
        assert!(matches!(e, HostError::Unsupported { .. }), "{e:?}");
        assert!(e.to_string().contains("\"3.0\""), "{e}");

        zip_with(
            &at("me.fmu"),
            &[("modelDescription.xml", &description("2.0", ""))],
        );
        let e = Fmu::load(&at("me.fmu")).unwrap_err();
        assert!(e.to_string().contains("no CoSimulation element"), "{e}");

        zip_with(
            &at("nobin.fmu"),
            &[
                ("modelDescription.xml", &description("2.0", cs)),
                ("binaries/win64/M.dll", ""),
            ],
        );
        let e = Fmu::load(&at("nobin.fmu")).unwrap_err();
        assert!(matches!(e, HostError::Invalid { .. }), "{e:?}");
        assert!(
            e.to_string()
                .contains("no binary binaries/linux64/M.so (platforms in the FMU: win64)"),
            "{e}"
        );

        // Not a shared library: dlopen's message is the source.
        zip_with(
            &at("notlib.fmu"),
            &[
                ("modelDescription.xml", &description("2.0", cs)),
                ("binaries/linux64/M.so", "not an ELF file"),
            ],
        );
        let e = Fmu::load(&at("notlib.fmu")).unwrap_err();
        assert!(matches!(e, HostError::Library { .. }), "{e:?}");
        assert!(e.source().is_some());
    }
}
