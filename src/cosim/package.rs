//! Packaging of `.fmu` files: a zip with `modelDescription.xml`, the shared library under
//! `binaries/<platform>/<modelIdentifier>.so`, the robot TOML under `resources/`, and `documentation/index.html`.
//!
//! One cdylib (`libbiped_cosim_fmu.so`) serves every model and both standards: it recognises the model by the
//! GUID / instantiationToken at instantiation, so the same file is copied into every `.fmu`.
use super::error::CosimError;
use super::model::ModelKind;
use super::vars::{Causality, ModelInfo, VarType};
use super::{xml, FmiVersion};
use std::io::Write;
use std::path::{Path, PathBuf};

/// File name of the FMI cdylib built by `cargo build --release --workspace`.
pub const CDYLIB_NAME: &str = "libbiped_cosim_fmu.so";

/// Where the checked-in description of a model lives, relative to the repository root.
pub fn description_path(kind: ModelKind, version: FmiVersion) -> PathBuf {
    PathBuf::from("modelDescription")
        .join(version.dir_name())
        .join(format!("{}.xml", kind.identifier()))
}

/// Writes `modelDescription/<fmi2|fmi3>/<Model>.xml` for every model under `root`.
pub fn write_descriptions(root: &Path) -> Result<Vec<PathBuf>, CosimError> {
    let mut written = Vec::new();
    for kind in ModelKind::ALL {
        let info = kind.info();
        for version in FmiVersion::ALL {
            let path = root.join(description_path(kind, version));
            let text = xml::model_description(&info, version)?;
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

/// Writes one `.fmu` to `path` with the cdylib bytes `lib`.
pub fn write_fmu(
    kind: ModelKind,
    version: FmiVersion,
    lib: &[u8],
    path: &Path,
) -> Result<(), CosimError> {
    let info = kind.info();
    let zerr = |e: zip::result::ZipError| CosimError::Zip {
        path: path.into(),
        message: e.to_string(),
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
    for (name, text) in kind.resources()? {
        add(format!("resources/{name}"), text.as_bytes(), opts)?;
    }
    add(
        "documentation/index.html".into(),
        documentation(kind, &info, version).as_bytes(),
        opts,
    )?;
    z.finish().map_err(zerr)?;
    Ok(())
}

/// Writes `out/fmi2/<Model>.fmu` and `out/fmi3/<Model>.fmu` for every model, with the cdylib at `lib_path`.
pub fn package_all(lib_path: &Path, out: &Path) -> Result<Vec<PathBuf>, CosimError> {
    let lib = std::fs::read(lib_path).map_err(|source| CosimError::Io {
        path: lib_path.into(),
        source,
    })?;
    let mut written = Vec::new();
    for version in FmiVersion::ALL {
        for kind in ModelKind::ALL {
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

/// Equations and notes of each model, as shown in its documentation.
fn equations(kind: ModelKind) -> &'static str {
    match kind {
        ModelKind::BipedGait => {
            "<p>The seed 000 gait model of <code>biped_cosim::gait</code> (Kim &amp; Kim), solved once when
initialisation ends and evaluated at every communication point:</p>
<ul>
<li>Plan: foot and hip trajectories of eqs. (2.4)&ndash;(2.10) from the ten walking parameters and T_d, T_s, T_p;
<code>continuous</code>: the periodic two-step cycle (3.6), repeated with its displacement (turning walks go
round); otherwise <code>n_steps</code> steps (left support first) between two standing phases of T_stand, trunk at
rest at both ends, then standing still. Desired ZMP 25 mm ahead of and 40 mm inward of each foot base origin,
moved by a C&sup2; cycloid between the feet.</li>
<li>Legs: closed-form 6-DOF IK of Table 2 with rates and accelerations from the geometric Jacobian.</li>
<li>Trunk: the ZMP equation (3.5), K<sub>1</sub>(q<sub>T</sub>) q&#776;<sub>T</sub> + K<sub>2</sub> = &phi;,
solved without linearisation by RK4 + multiple shooting + Newton on a 1 ms grid, for the robot carrying
<code>payload_expected</code> (half at each shoulder, at <code>payload_offset</code>); between grid points the angles
and rates are quintic Hermite interpolants and the accelerations come from (3.5) itself.</li>
<li>Loads: the shoulder wrench inputs act on the trunk; ground reaction = &Sigma; m (r&#776; &minus; g) (+ the
rate of angular momentum) &minus; shoulder wrenches; actual ZMP where its horizontal moment vanishes; shared by the
feet by (4.2); joint torques by Newton&ndash;Euler (4.3)&ndash;(4.4); ZMP margin = signed distance of the actual
ZMP to the support polygon.</li>
<li>Shoulder outputs, shoulder frame: acc = R<sup>T</sup>(r&#776; &minus; g) + (0, 0, &minus;|g|) (gravity tilt
folded in for an arm that applies |g| along its own &minus;z), &omega;, &alpha;.</li>
</ul>"
        }
        ModelKind::KubirArm => {
            "<p>The servo-driven arm of <code>biped_cosim::arm::sim</code> (seed 001):</p>
<ul>
<li>Standard DH of Table 3.1, A = Rz(&theta;) Tz(d) Tx(a) Rx(&alpha;), lengths and masses from
<code>resources/kubir2.toml</code>.</li>
<li>Screw joints 2&ndash;4: stroke d(q) of the slider-crank (eq. 3.8); encoder error
e = (d<sub>set</sub> &minus; d) A N / l<sub>b</sub> counts; motor torque &tau;<sub>m</sub> = k<sub>p</sub> e &minus;
b<sub>m</sub> &omega;<sub>m</sub>; screw force F = 2&pi; &eta; A &tau;<sub>m</sub> / l<sub>b</sub> (eq. 4.5);
joint torque &tau; = F &part;d/&part;q. Joints 1 and 5: joint-space PD.</li>
<li>Rigid-body dynamics on the moving shoulder (base acceleration, angular velocity and acceleration),
integrated by the method of <code>servo.integrator</code> (default <code>etd2</code>: the linearised servo loops
solved exactly through a matrix exponential, the rest explicitly, one internal step per 1 ms); shoulder reaction
wrench by Newton&ndash;Euler.</li>
<li>Deflection &delta; = C m<sub>payload</sub> (g &minus; a<sub>base</sub>), C the translational gripper
compliance computed by the fea crate at packaging (<code>resources/kubir2_compliance.toml</code>, load-test
posture, calibrated to Table 5.3).</li>
</ul>"
        }
    }
}

/// `documentation/index.html`: variables with units, equations, an example.
pub fn documentation(kind: ModelKind, info: &ModelInfo, version: FmiVersion) -> String {
    let mut rows = String::new();
    for v in &info.variables {
        let start = match (v.causality, v.start, v.ty) {
            (Causality::Output | Causality::Independent, _, _) | (_, None, _) => String::new(),
            (_, Some(s), VarType::Boolean) => (s != 0.0).to_string(),
            (_, Some(s), _) => s.to_string(),
        };
        rows.push_str(&format!(
            "<tr><td>{}</td><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            v.vr,
            esc(&v.name),
            v.causality.as_str(),
            v.ty.name(),
            v.unit.unwrap_or(""),
            v.display_unit.unwrap_or(""),
            start,
            esc(&v.description)
        ));
    }
    let id = kind.identifier();
    let dir = version.dir_name();
    let example = match kind {
        ModelKind::BipedGait => "import numpy as np\nfrom fmpy import simulate_fmu\nres = simulate_fmu('BipedGait.fmu', stop_time=3.4, output_interval=1e-3,\n                   start_values={'S_x': 0.3, 'n_steps': 4, 'payload_expected': 10.0},\n                   output=['hip.x', 'zmp.actual.x', 'tau_L3', 'shoulder_L.acc.x'])\nprint(res['zmp.actual.x'][-1])",
        ModelKind::KubirArm => "import numpy as np\nfrom fmpy import simulate_fmu\nsig = np.array([(0.0, 0.0, 0.0), (2.0, 0.3, 2.0)],\n               dtype=[('time', float), ('q_set[2]', float), ('payload.mass', float)])\nres = simulate_fmu('KubirArm.fmu', stop_time=2.0, output_interval=1e-3, input=sig,\n                   output=['q[2]', 'ballscrew.shoulder.servo_error', 'gripper.total.z', 'shoulder.force.z'])\nprint(res['q[2]'][-1])",
    };
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{id} ({dir})</title>\n<style>body{{font-family:sans-serif;max-width:70em;margin:auto}}table{{border-collapse:collapse}}td,th{{border:1px solid #ccc;padding:2px 6px;font-size:90%}}</style></head>\n<body>\n<h1>{id}</h1>\n<p>{}</p>\n<p>FMI {} Co-Simulation, generated by {}. Robot data: <code>resources/{}</code> (TOML; edit it to change the robot without rebuilding). SI units inside; angles are displayed in deg, deflections in mm.</p>\n<h2>Equations</h2>\n{}\n<h2>Variables</h2>\n<table><tr><th>vr</th><th>name</th><th>causality</th><th>type</th><th>unit</th><th>display</th><th>start</th><th>description</th></tr>\n{rows}</table>\n<h2>Example (FMPy)</h2>\n<pre>{}</pre>\n</body></html>\n",
        esc(info.description),
        if version == FmiVersion::Fmi2 { "2.0" } else { "3.0" },
        xml::GENERATION_TOOL,
        info.resource_file,
        equations(kind),
        esc(example)
    )
}
