//! The documentation is tested (issue 16 item 1).
//!
//! - Every ```toml and ```csv block of README.md and docs/formats.md is a file of `data/examples/`, quoted
//!   verbatim, and every TOML file there is quoted; each example runs through the library (gait configurations
//!   are planned and simulated, the fea model is solved, CSV files are read as their command reads them).
//! - Every shell block (```sh or a bare ```) is either run here, command by command, in a scratch directory
//!   that holds `data/` and `target/release/biped-cosim`, or its first line marks it as not run here:
//!   `# long run`, `# benchmark` or `# needs .venv` (the Python peers of scripts/setup.sh, run by
//!   tests/python/). Output shown in the docs is a ```text block. A `cargo build --release --workspace` line
//!   is skipped: the tests run after that build (the FMU commands package its FMI library).
//! - The `--help` of the commands that read a documented file names a section of docs/formats.md that exists.
//! - The load-torque figures the README quotes are the ones the load-torque study computes.
use std::path::{Path, PathBuf};
use std::process::Command;

const DOCS: [&str; 2] = ["README.md", "docs/formats.md"];
const NOT_RUN: [&str; 3] = ["# long run", "# benchmark", "# needs .venv"];

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn read(rel: &str) -> String {
    std::fs::read_to_string(root().join(rel)).unwrap_or_else(|e| panic!("{rel}: {e}"))
}

/// A fenced block: the document, the line of its opening fence, the info string and the text.
struct Block {
    doc: &'static str,
    line: usize,
    lang: String,
    text: String,
}

fn blocks() -> Vec<Block> {
    let mut out = Vec::new();
    for doc in DOCS {
        let text = read(doc);
        let mut open: Option<(usize, String, String)> = None;
        for (i, l) in text.lines().enumerate() {
            let fence = l.strip_prefix("```");
            if open.is_none() {
                if let Some(info) = fence {
                    open = Some((i + 1, info.trim().to_string(), String::new()));
                }
            } else if fence == Some("") {
                let (line, lang, text) = open.take().unwrap();
                out.push(Block {
                    doc,
                    line,
                    lang,
                    text,
                });
            } else if let Some((_, _, body)) = open.as_mut() {
                body.push_str(l);
                body.push('\n');
            }
        }
        assert!(open.is_none(), "{doc}: unclosed code block");
    }
    out
}

fn examples() -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(root().join("data/examples"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    v.sort();
    v
}

/// The example file a quoted block equals.
fn quoted_file(b: &Block) -> PathBuf {
    examples()
        .into_iter()
        .find(|p| std::fs::read_to_string(p).ok().as_deref() == Some(b.text.as_str()))
        .unwrap_or_else(|| {
            panic!(
                "{}:{}: this ```{} block is not a file of data/examples/ quoted verbatim:\n{}",
                b.doc, b.line, b.lang, b.text
            )
        })
}

fn run_gait(path: &Path) {
    use biped_cosim::studies::gait;
    let case = gait::prepare(&gait::GaitInput::Config(path.to_path_buf()))
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let study = gait::run(case).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let s = &study.summary;
    assert!(s.samples > 100, "{}: {} samples", path.display(), s.samples);
    assert!(s.max_zmp_error_m < 1e-3, "{}: ZMP off plan", path.display());
    assert!(s.min_zmp_margin_m > 0.0, "{}: ZMP outside", path.display());
}

/// Solves a model file; returns the vertical displacement of its `hand` point.
fn solve_fea(path: &Path) -> f64 {
    let mf = fea::io::toml_model::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let s = fea::analysis::solve(&mf.model, &mf.options)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    s.u[mf.model.groups["hand"][0]][2]
}

fn run_example(path: &Path) {
    let name = path.file_name().unwrap().to_str().unwrap();
    match name {
        n if n.starts_with("gait_") => run_gait(path),
        n if n.starts_with("fea_") => {
            let uz = solve_fea(path);
            // The 0.3 m tube cantilever alone (PL³/3EI) sags 0.74 mm; the bar and self weight add to it.
            assert!((-3e-3..-0.74e-3).contains(&uz), "{name}: hand uz = {uz} m");
        }
        "arm_states.csv" => {
            let t = biped_cosim::arm::io::read_csv(path).unwrap();
            let states = biped_cosim::arm::io::states_from_table(&t, name).unwrap();
            assert_eq!(states.len(), 2);
        }
        "kubir_arm_inputs.csv" => {
            let s = biped_cosim::cosim::reference::Signals::parse_csv(&read(
                "data/examples/kubir_arm_inputs.csv",
            ))
            .unwrap();
            let info = biped_cosim::cosim::ModelKind::KubirArm.info();
            for n in &s.names {
                assert!(
                    info.vr_of(n).is_some(),
                    "{name}: `{n}` is no KubirArm variable"
                );
            }
        }
        other => panic!("data/examples/{other}: no check for this example"),
    }
}

#[test]
fn toml_and_csv_blocks_are_shipped_examples_that_run() {
    let mut quoted = Vec::new();
    for b in blocks()
        .iter()
        .filter(|b| b.lang == "toml" || b.lang == "csv")
    {
        let p = quoted_file(b);
        run_example(&p);
        quoted.push(p);
    }
    for p in examples() {
        let ext = p.extension().and_then(|e| e.to_str());
        if matches!(ext, Some("toml") | Some("csv")) {
            assert!(
                quoted.contains(&p),
                "{} is not quoted in {DOCS:?}",
                p.display()
            );
        }
    }
}

#[test]
fn solid_material_groups_of_the_gmsh_example_take_effect() {
    // The example's steel insert (physical volume `insert`) stiffens the bar: all-aluminium sags more.
    let dir = tempfile::tempdir().unwrap();
    let text = read("data/examples/fea_model.toml").replace(
        "[[solids]]                  # ... unless a physical volume group says otherwise (Gmsh meshes only)\ngroup = \"insert\"\nmaterial = \"steel\"\n",
        "",
    );
    assert!(!text.contains("group = \"insert\""));
    std::fs::write(dir.path().join("m.toml"), text).unwrap();
    std::fs::copy(
        root().join("data/examples/bar_insert.msh"),
        dir.path().join("bar_insert.msh"),
    )
    .unwrap();
    let with_insert = solve_fea(&root().join("data/examples/fea_model.toml"));
    let all_al = solve_fea(&dir.path().join("m.toml"));
    assert!(
        all_al < with_insert,
        "all-Al {all_al} m, with insert {with_insert} m"
    );
}

#[test]
fn robot_and_arm_data_files_parse() {
    let text = read("data/biped.toml");
    biped_cosim::gait::BipedRobot::from_toml(&text, "data/biped.toml").unwrap();
    biped_cosim::arm::io::load_model(&root().join("data/kubir2.toml")).unwrap();
}

/// Commands of a shell block: continuation lines joined, comments and blank lines dropped.
fn commands(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut cur = String::new();
    for l in text.lines() {
        let l = l.trim();
        if cur.is_empty() && (l.is_empty() || l.starts_with('#')) {
            continue;
        }
        match l.strip_suffix('\\') {
            Some(head) => cur.push_str(head),
            None => {
                // A trailing `# comment` after two spaces is documentation.
                let cmd = l.split("  #").next().unwrap().trim_end();
                cur.push_str(cmd);
                out.push(std::mem::take(&mut cur));
            }
        }
    }
    out
}

#[test]
fn shell_blocks_run_or_are_marked_as_long_runs() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::os::unix::fs::symlink(root().join("data"), d.join("data")).unwrap();
    std::fs::create_dir_all(d.join("target/release")).unwrap();
    std::os::unix::fs::symlink(
        env!("CARGO_BIN_EXE_biped-cosim"),
        d.join("target/release/biped-cosim"),
    )
    .unwrap();
    let mut ran = 0;
    for b in blocks() {
        if !(b.lang.is_empty() || b.lang == "sh") {
            continue;
        }
        let first = b.text.lines().next().unwrap_or("");
        if NOT_RUN.iter().any(|m| first.starts_with(m)) {
            continue;
        }
        for cmd in commands(&b.text) {
            if cmd == "cargo build --release --workspace" {
                continue; // the build this test runs after (the FMI library of the FMU commands)
            }
            assert!(
                cmd.starts_with("target/release/biped-cosim "),
                "{}:{}: `{cmd}`: a block run by this test calls target/release/biped-cosim; mark it \
                 with one of {NOT_RUN:?} on its first line if it is not cheap",
                b.doc,
                b.line
            );
            let out = Command::new("sh")
                .arg("-c")
                .arg(&cmd)
                .current_dir(d)
                .output()
                .unwrap();
            assert!(
                out.status.success(),
                "{}:{}: `{cmd}` failed ({}):\n{}",
                b.doc,
                b.line,
                out.status,
                String::from_utf8_lossy(&out.stderr)
            );
            ran += 1;
        }
    }
    assert!(ran >= 5, "only {ran} commands ran");
}

#[test]
fn help_points_to_existing_sections_of_the_format_reference() {
    let formats = read("docs/formats.md");
    for args in [
        &["gait", "--help"][..],
        &["fea", "--help"],
        &["arm", "dynamics", "--help"],
        &["fmu", "--help"],
        &["ssp", "--help"],
        &["cosim", "system", "--help"],
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_biped-cosim"))
            .args(args)
            .output()
            .unwrap();
        let help = String::from_utf8_lossy(&out.stdout).replace('\n', " ");
        let help = help.split_whitespace().collect::<Vec<_>>().join(" ");
        let refs: Vec<&str> = help.split("docs/formats.md, \"").skip(1).collect();
        assert!(!refs.is_empty(), "{args:?}: no pointer to docs/formats.md");
        for r in refs {
            let section = r.split('"').next().unwrap();
            assert!(
                formats.contains(&format!("\n## {section}\n")),
                "{args:?} points to section `{section}`, which docs/formats.md does not have"
            );
        }
    }
}

#[test]
fn readme_load_torque_figures_are_the_computed_ones() {
    let m = biped_cosim::arm::io::builtin_model().unwrap();
    let s = biped_cosim::studies::load_torque::run(&m).unwrap();
    let f = |v: &dyn Fn(&biped_cosim::studies::load_torque::JointLoad) -> f64| {
        s.joints
            .iter()
            .map(|j| format!("{:.3}", v(j)))
            .collect::<Vec<_>>()
            .join(" / ")
    };
    let ours = f(&|j| 1.0 - j.margin);
    let lumped_lift = f(&|j| j.max_ratio_lumped_lift);
    let lumped_range = f(&|j| j.max_ratio_lumped_range);
    let readme = read("README.md")
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ");
    for (what, fig) in [
        ("ours", &ours),
        ("lumped, lift", &lumped_lift),
        ("lumped, range", &lumped_range),
    ] {
        assert!(
            readme.contains(fig.as_str()),
            "README.md does not quote the load-torque figures {what}: {fig}"
        );
    }
}
