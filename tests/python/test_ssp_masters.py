"""The walking system of `biped-cosim ssp` in two existing co-simulation masters: ecospy 0.7.2 (FMI 2 and FMI 3)
and libcosimpy 0.0.6 (Open Simulation Platform libcosim, FMI 2 only), through scripts/cosim_system.py.

- the .ssd and .ssv files validate against the SSP 1.0 XSDs (the normative schemas FMPy ships);
- the FMI 2 system runs in both masters and the FMI 3 system in ecospy, and every output agrees with a
  reference run at a ten times smaller step within the coupling error of the step (tolerance below);
- bad parameter values edited into the SSP reach the user as the FMUs' own messages from the master's log, with
  exit code 1 and no result file, never as a crash of the test process (each master runs in a subprocess);
- `biped-cosim cosim system` writes its CSV, plots and summary; libcosim refuses FMI 3 with a clear message.
"""
import json
import os
import pathlib
import re
import subprocess
import sys
import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
DRIVER = ROOT / "scripts" / "cosim_system.py"
H = 1e-3  # communication step of the system (s)
N_STEPS = 2  # steps of the walk in these tests (the full experiment runs in the main job)


def driver(*args, timeout=900):
    """Runs the master driver in a subprocess: a master that crashes cannot take pytest with it."""
    return subprocess.run([sys.executable, str(DRIVER), *map(str, args)], capture_output=True, text=True,
                          timeout=timeout)


@pytest.fixture(scope="session")
def ssps(cli, tmp_path_factory):
    out = tmp_path_factory.mktemp("ssp")
    r = subprocess.run([str(cli), "ssp", "--out", str(out), "--n-steps", str(N_STEPS), "--step", str(H)],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    paths = {"fmi2": out / "CarryPayload.ssp", "fmi3": out / "CarryPayload_fmi3.ssp"}
    for p in paths.values():
        assert p.is_file(), p
    return paths


def load(csv):
    with open(csv) as f:
        names = [h.split(" [")[0] for h in f.readline().strip().split(",")]
    return names, np.atleast_2d(np.loadtxt(csv, delimiter=",", skiprows=1))


@pytest.fixture(scope="session")
def runs(ssps, tmp_path_factory):
    out = tmp_path_factory.mktemp("runs")
    cases = {
        "ecospy-fmi2": ("ecospy", ssps["fmi2"], H, 1),
        "libcosim-fmi2": ("libcosim", ssps["fmi2"], H, 1),
        "ecospy-fmi3": ("ecospy", ssps["fmi3"], H, 1),
        # reference: the same system at a ten times smaller step, recorded on the same grid
        "reference": ("ecospy", ssps["fmi2"], H / 10, 10),
    }
    res = {}
    for name, (master, ssp, h, every) in cases.items():
        csv = out / f"{name}.csv"
        r = driver("run", "--master", master, "--ssp", ssp, "--out", csv, "--step", h, "--record-every", every)
        assert r.returncode == 0, f"{name}: {r.stderr}"
        res[name] = load(csv)
    return res


def test_ssd_and_ssv_validate_against_the_ssp_1_0_schemas(ssps):
    from lxml import etree
    import fmpy

    schema_dir = pathlib.Path(fmpy.__file__).parent / "ssp" / "schema"
    ssd = etree.XMLSchema(etree.parse(str(schema_dir / "SystemStructureDescription.xsd")))
    ssv = etree.XMLSchema(etree.parse(str(schema_dir / "SystemStructureParameterValues.xsd")))
    for variant, path in ssps.items():
        with zipfile.ZipFile(path) as z:
            checked = 0
            for n in z.namelist():
                if n.endswith((".ssd", ".ssv")):
                    schema = ssd if n.endswith(".ssd") else ssv
                    doc = etree.fromstring(z.read(n))
                    assert schema.validate(doc), f"{variant} {n}: {schema.error_log}"
                    checked += 1
            assert checked == 4, variant


def test_every_fmu_of_each_variant_has_its_fmi_version(ssps):
    import io

    for variant, path in ssps.items():
        with zipfile.ZipFile(path) as z:
            for fmu in ("resources/BipedGait.fmu", "resources/KubirArm.fmu"):
                with zipfile.ZipFile(io.BytesIO(z.read(fmu))) as f:
                    md = ET.fromstring(f.read("modelDescription.xml"))
                assert md.get("fmiVersion") == {"fmi2": "2.0", "fmi3": "3.0"}[variant]


@pytest.fixture(scope="session")
def gait_alone(ssps, tmp_path_factory):
    """BipedGait alone in FMPy (a third host) with the ParameterSet of the SSP and no arms (wrench inputs 0):
    the part of every gait output that does not come from the arms."""
    from fmpy import simulate_fmu

    d = tmp_path_factory.mktemp("gait_alone")
    with zipfile.ZipFile(ssps["fmi2"]) as z:
        (d / "BipedGait.fmu").write_bytes(z.read("resources/BipedGait.fmu"))
        ssv = ET.fromstring(z.read("resources/gait.ssv"))
        stop = float(ET.fromstring(z.read("SystemStructure.ssd")).find(
            "{http://ssp-standard.org/SSP1/SystemStructureDescription}DefaultExperiment").get("stopTime"))
    starts = {}
    for p in ssv.iter("{http://ssp-standard.org/SSP1/SystemStructureParameterValues}Parameter"):
        v = p[0]
        kind = v.tag.split("}")[1]
        starts[p.get("name")] = {"Real": float, "Integer": int}.get(kind, lambda x: x == "true")(v.get("value"))
    res = simulate_fmu(str(d / "BipedGait.fmu"), stop_time=stop, step_size=H, output_interval=H,
                       start_values=starts, fmi_type="CoSimulation")
    return res


# Tolerance. The masters hold every coupled input constant over a step (zero-order hold) and order their steps
# differently: ecos hands the outputs of step k to the inputs before the gait's direct-feedthrough outputs are
# read; libcosim's observer reads them before the transfer, so those gait outputs carry the arms' wrench of the
# previous step. Either way a signal y differs from the converged solution (the reference at h/10) by about one
# step of its rate. For the gait outputs the rate that counts for the lag is the one of their arm-driven part
# y_w = y - y_free (y_free: the gait alone, gait_alone), which the total rate can hide: the trunk plan is made to
# balance the arms' load, so plan and load change fast in opposite directions while y changes slowly. Hence
#     |y - y_ref| <= C·h·(max|dy/dt| + max|dy_w/dt|) + 1e-9·(1 + max|y|),  C = 2,
# the rates taken from the reference on the communication grid, separately over two windows: the first
# SETTLE s, in which the arms, released at rest, catch their load (their servo loops start from zero error, a
# transient much faster than the walk), and the rest of the run.
C = 2.0
SETTLE = 0.1
# FMI 2 names of the elements of the FMI 3 arrays, without the index: q_L1 .. tau_T2 of the gait, q[1] .. of an arm
ARRAY_ELEMENTS = {f"{v}_{j}" for v in ("q", "qd", "tau") for j in
                  [f"L{i}" for i in range(1, 7)] + [f"R{i}" for i in range(1, 7)] + ["T1", "T2"]} | {
    "q0", "q_set", "q", "qd", "joint_torque", "torque_ratio"}


def tolerances(names, y, ref, free, h=H):
    """Per output column: the tolerance at every sample of y (by its window) and |y - y_ref| there."""
    tr = ref[:, 0]
    idx = np.searchsorted(tr, y[:, 0] - 1e-9)
    assert np.all(np.abs(tr[idx] - y[:, 0]) < 1e-9), "run and reference are not on the same grid"
    out = {}
    for j, n in enumerate(names[1:], start=1):
        yr = ref[:, j]
        yf = np.interp(tr, free["time"], free[n[5:]]) if n.startswith("gait.") else yr
        tol = np.zeros(len(y))
        for lo, hi in ((-1.0, SETTLE), (SETTLE, np.inf)):
            m = (tr > lo + 1e-9) & (tr <= hi + 1e-9)
            my = (y[:, 0] > lo + 1e-9) & (y[:, 0] <= hi + 1e-9)
            rate = np.max(np.abs(np.diff(yr[m]))) / h
            rate_w = np.max(np.abs(np.diff(yr[m] - yf[m]))) / h
            tol[my] = C * h * (rate + rate_w) + 1e-9 * (1 + np.max(np.abs(yr[m])))
        out[n] = (tol, np.abs(y[:, j] - yr[idx]))
    return out


def check_against(names, y, ref, free):
    """Per output column: (worst err / tolerance, that err, its tolerance)."""
    res = {}
    for n, (tol, err) in tolerances(names, y, ref, free).items():
        k = int(np.argmax(err / tol))
        res[n] = (err[k] / tol[k], err[k], tol[k])
    return res


@pytest.mark.parametrize("run", ["ecospy-fmi2", "libcosim-fmi2", "ecospy-fmi3"])
def test_master_agrees_with_the_reference_within_the_coupling_error(runs, gait_alone, run):
    names, y = runs[run]
    rnames, ref = runs["reference"]
    if run.endswith("fmi3"):
        # the FMI 3 SSP has no connectors for the elements of the FMI 3 arrays (joint angles, rates, torques,
        # set-points: SSP 1.0 connectors are scalars), so its run records every other column of the reference
        missing = [n for n in rnames if n not in names]
        assert missing and all(n.split(".", 1)[1].split("[")[0] in ARRAY_ELEMENTS for n in missing), missing
        ref = ref[:, [rnames.index(n) for n in names]]
    else:
        assert names == rnames
    assert abs(y[-1, 0] - ref[-1, 0]) < 1e-9, (y[-1, 0], ref[-1, 0])
    assert len(y) >= len(ref) - 1  # libcosim has no row at t = 0
    assert np.all(np.isfinite(y))
    res = check_against(names, y, ref, gait_alone)
    worst = max(res.items(), key=lambda kv: kv[1][0])
    print(f"{run}: worst column {worst[0]}: |err| {worst[1][1]:.3e} = {worst[1][0]:.2f} of the tolerance")
    bad = {n: v for n, v in res.items() if v[0] > 1.0}
    assert not bad, {n: f"err {e:.3e} > tol {t:.3e}" for n, (_, e, t) in list(bad.items())[:10]}
    # the coupling is real: each arm holds its 5 kg and its own weight, pulling its shoulder down
    for arm in ("left", "right"):
        fz = y[:, names.index(f"{arm}.shoulder.force.z")]
        assert np.median(fz) < -5 * 9.8 * 0.5, f"{arm} arm does not pull the shoulder down: median {np.median(fz)} N"
    # and the gait feels it: its ground reaction differs from the gait alone's
    j = names.index("gait.grf_L.z")
    assert np.max(np.abs(y[:, j] - np.interp(y[:, 0], gait_alone["time"], gait_alone["grf_L.z"]))) > 1.0


def test_the_two_masters_agree_with_each_other(runs, gait_alone):
    names, a = runs["ecospy-fmi2"]
    _, b = runs["libcosim-fmi2"]
    _, ref = runs["reference"]
    a = a[1:]  # ecos's row at t = 0 (libcosim has none)
    np.testing.assert_allclose(a[:, 0], b[:, 0], atol=1e-9)
    ta = tolerances(names, a, ref, gait_alone)
    tb = tolerances(names, b, ref, gait_alone)
    for j, n in enumerate(names[1:], start=1):
        tol = ta[n][0] + tb[n][0]
        diff = np.abs(a[:, j] - b[:, j])
        k = int(np.argmax(diff / tol))
        assert diff[k] <= tol[k], f"{n}: ecospy vs libcosim {diff[k]:.3e} > {tol[k]:.3e} at t = {a[k, 0]} s"
    # and they do order their steps differently: the gait's feedthrough outputs differ, its plan does not
    assert np.max(np.abs(a[:, names.index("gait.zmp.actual.x")] - b[:, names.index("gait.zmp.actual.x")])) > 0.0
    j = names.index("gait.zmp.planned.x")
    assert np.max(np.abs(a[:, j] - b[:, j])) < 1e-9


def edited(src, dst, member, name, value):
    """A copy of the SSP with one parameter value of one .ssv replaced (what a user editing the SSP does)."""
    with zipfile.ZipFile(src) as zi, zipfile.ZipFile(dst, "w", zipfile.ZIP_DEFLATED) as zo:
        for it in zi.infolist():
            data = zi.read(it.filename)
            if it.filename == member:
                text = data.decode()
                new = re.sub(r'(<ssv:Parameter name="%s"[^>]*>\s*<ssv:\w+ value=")[^"]*' % re.escape(name),
                             r"\g<1>" + value, text)
                assert new != text, f"{name} not in {member}"
                data = new.encode()
            zo.writestr(it, data)
    return dst


BAD = {
    # (member, parameter, value, what the FMU's message must say)
    "negative payload": ("resources/left.ssv", "payload.mass", "-5", ["payload.mass", "-5", "outside [0, 50]"]),
    "unreachable step length": ("resources/gait.ssv", "S_x", "1.5", []),
}


@pytest.mark.parametrize("master,variant", [("ecospy", "fmi2"), ("libcosim", "fmi2"), ("ecospy", "fmi3")])
@pytest.mark.parametrize("case", list(BAD))
def test_bad_parameter_in_the_ssp_reaches_the_user_as_the_fmu_error(ssps, tmp_path, master, variant, case):
    member, name, value, words = BAD[case]
    bad = edited(ssps[variant], tmp_path / "bad.ssp", member, name, value)
    csv = tmp_path / "result.csv"
    r = driver("run", "--master", master, "--ssp", bad, "--out", csv)
    assert r.returncode == 1, f"exit code {r.returncode} (negative: killed by a signal)\n{r.stderr}"
    assert "the FMUs reported, through the master's log:" in r.stderr, r.stderr
    reported = r.stderr.split("the FMUs reported, through the master's log:")[1].strip().splitlines()[0]
    for w in words:
        assert w in reported, f"{w!r} not in {reported!r}"
    if case == "unreachable step length":
        # the gait's own message: which quantity cannot be reached, with the numbers
        assert re.search(r"reach", reported, re.I) and re.search(r"\d", reported), reported
    assert "Traceback" not in r.stderr.split("the FMUs reported")[0], r.stderr
    assert not csv.exists(), "a failed run must not leave a result file"
    assert not list(tmp_path.glob(".cosim_system-*")), "temporary result left behind"


def test_libcosim_refuses_fmi3_before_loading_it(ssps, tmp_path):
    r = driver("run", "--master", "libcosim", "--ssp", ssps["fmi3"], "--out", tmp_path / "x.csv")
    assert r.returncode == 2, r.stderr
    assert "FMI 3.0 FMU" in r.stderr and "libcosim supports FMI 2.0 only" in r.stderr, r.stderr


def test_missing_master_is_a_clear_error(ssps, tmp_path):
    # -S: no site-packages, so neither master can be found
    r = subprocess.run([sys.executable, "-S", str(DRIVER), "run", "--master", "ecospy", "--ssp", str(ssps["fmi2"]),
                        "--out", str(tmp_path / "x.csv")], capture_output=True, text=True, timeout=120)
    assert r.returncode == 2, r.stderr
    assert "master ecospy is not installed" in r.stderr and "pip install ecospy==0.7.2" in r.stderr, r.stderr


def test_cosim_system_cli_writes_csv_plots_and_summary(cli, tmp_path):
    out = tmp_path / "system"
    env = dict(os.environ, BIPED_COSIM_PYTHON=sys.executable)
    r = subprocess.run([str(cli), "cosim", "system", "--out", str(out), "--master", "libcosim", "--experiment", "1",
                        "--n-steps", str(N_STEPS)], capture_output=True, text=True, env=env, timeout=900)
    assert r.returncode == 0, r.stderr
    for f in ["system.csv", "outputs_payload.csv", "outputs_no_payload.csv", "zmp_margin.svg", "leg_torques.svg",
              "trunk_torques.svg", "arm_torque_ratio.svg", "summary.json", "CarryPayload.ssp"]:
        assert (out / f).is_file(), f
    for f in out.glob("*.svg"):
        ET.parse(f)  # well-formed
    assert not list(out.glob(".cosim-system-*"))
    names, y = load(out / "system.csv")
    assert names[0] == "time"
    for n in ["zmp_margin_payload", "zmp_margin_no_payload", "tau_L3_payload", "tau_T1_no_payload",
              "left_torque_ratio2_payload", "right_torque_ratio4_payload"]:
        assert n in names, n
    s = json.loads((out / "summary.json").read_text())
    assert s["master"] == "libcosim" and s["payload_kg"] == 10.0
    # the payload loads the arms' screw drives and changes the ZMP
    _, w = load(out / "outputs_payload.csv")
    nn, wo = load(out / "outputs_no_payload.csv")
    j = nn.index("left.torque_ratio[2]")
    assert np.max(np.abs(w[:, j])) > np.max(np.abs(wo[:, j]))
    assert np.max(np.abs(y[:, names.index("zmp_margin_payload")] - y[:, names.index("zmp_margin_no_payload")])) > 1e-4


def test_cosim_system_cli_refuses_libcosim_with_fmi3(cli, tmp_path):
    env = dict(os.environ, BIPED_COSIM_PYTHON=sys.executable)
    r = subprocess.run([str(cli), "cosim", "system", "--out", str(tmp_path / "o"), "--master", "libcosim", "--fmi",
                        "3"], capture_output=True, text=True, env=env, timeout=60)
    assert r.returncode == 1 and "FMI 2 FMUs only" in r.stderr, r.stderr
    assert not (tmp_path / "o").exists()


def test_cosim_system_cli_reports_a_missing_master(cli, tmp_path):
    # a Python without site-packages stands for one where the masters are not installed
    py = tmp_path / "python-without-masters"
    py.write_text(f"#!/bin/sh\nexec {sys.executable} -S \"$@\"\n")
    py.chmod(0o755)
    env = dict(os.environ, BIPED_COSIM_PYTHON=str(py))
    r = subprocess.run([str(cli), "cosim", "system", "--out", str(tmp_path / "o"), "--n-steps", "1"],
                       capture_output=True, text=True, env=env, timeout=300)
    assert r.returncode == 1, r.stderr
    assert "master ecospy is not installed" in r.stderr and "pip install ecospy==0.7.2" in r.stderr, r.stderr
    assert not list((tmp_path / "o").glob("*")), "nothing may be written when the master is missing"
