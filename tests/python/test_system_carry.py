"""The walking biped that carries: data/walks/carry.toml with 10 kg in two KubirArm arms, as the SSP of
`biped-cosim cosim system --config`, in ecos and libcosim (FMI 2; FMI 3 is refused up front: ecospy 0.7.2
cannot read the FMI 3 arrays the summary records, which the last test shows).

Asserted from the masters' own result tables (independently of the summary, which is checked against them):
- the system stands from the first step on: the actual ZMP inside the support polygon with >= 10 mm margin,
  every foot's contact feasible (BipedGait's contact_feasible), the arms' motors within their ratings;
- re-planned in up to two more whole-system runs in the CLI's own process (`--replan 2`: the actual ZMP's error
  taken off the trunk's ZMP target, shipped in the SSP), the error falls at every run, the master's run of the
  shipped plan has the error of the in-process run it came from, and the actual ZMP stays within 5 mm of the
  plan; the SSP that ran carries the correction;
- the arms start at rest: after the first step (in which KubirArm settles again under the inputs the master
  has connected by then) the gripper moves less than 1 mm/s over the next 10 ms.
"""
import io
import json
import os
import zipfile
import subprocess
import sys

import numpy as np
import pytest


def load(path):
    with open(path) as f:
        names = [h.split(" [")[0] for h in f.readline().strip().split(",")]
    return names, np.genfromtxt(path, delimiter=",", skip_header=1)


# FMI 3 is refused up front (test_cosim_system_refuses_fmi3_arrays_ecospy_cannot_read below).
@pytest.mark.parametrize("master,fmi", [("ecospy", "2"), ("libcosim", "2")])
def test_carry_walk_stands_in_existing_masters(cli, root, tmp_path, master, fmi):
    out = tmp_path / "system"
    env = dict(os.environ, BIPED_COSIM_PYTHON=sys.executable)
    # a relative --out, as a user types it (the master's files must still get absolute paths)
    r = subprocess.run([str(cli), "cosim", "system", "--out", "system", "--master", master, "--fmi", fmi,
                        "--config", str(root / "data" / "walks" / "carry.toml"), "--replan", "2"],
                       capture_output=True, text=True, env=env, timeout=1200, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "cosim system: warning:" not in r.stderr, r.stderr  # no flag (re-planning may not reach 0.5 mm)
    s = json.loads((out / "summary.json").read_text())
    assert s["flags"] == [], s["flags"]
    names, y = load(out / "outputs_payload.csv")
    col = {n: y[:, k] for k, n in enumerate(names)}
    t = col["time"]
    # the first row precedes the master's first transfer of the arms' wrenches to the gait (ecos: t = 0; libcosim:
    # its observer reads the gait's outputs of the first step before the transfer)
    keep = np.arange(len(t)) >= 1
    margin = col["gait.zmp.margin"][keep]
    assert margin.min() >= 0.010, f"{master} FMI {fmi}: min ZMP margin {margin.min() * 1e3:.1f} mm"
    assert np.isclose(margin.min(), s["zmp_margin_min_m"]["payload"])
    assert col["gait.contact_feasible"][keep].min() == 1.0
    err = np.hypot(col["gait.zmp.actual.x"] - col["gait.zmp.planned.x"],
                   col["gait.zmp.actual.y"] - col["gait.zmp.planned.y"])[keep]
    assert err.max() <= 0.005, f"{master} FMI {fmi}: actual ZMP {err.max() * 1e3:.2f} mm from plan"
    rp = s["replan"][0]
    runs = rp["zmp_error_max_m"]
    assert len(runs) == 3 and all(b < a for a, b in zip(runs, runs[1:])), runs
    assert np.isclose(rp["master_zmp_error_max_m"], err.max(), rtol=0, atol=1e-12), (rp, err.max())
    assert abs(err.max() - runs[-1]) <= 1e-6, (runs, err.max())
    with zipfile.ZipFile(out / ("CarryPayload_fmi3.ssp" if fmi == "3" else "CarryPayload.ssp")) as z:
        with zipfile.ZipFile(io.BytesIO(z.read("resources/BipedGait.fmu"))) as g:
            assert "resources/zmp_correction.csv" in g.namelist()
    for arm in ["left", "right"]:
        ratio = np.max([np.abs(col[f"{arm}.torque_ratio[{i}]"]).max() for i in range(1, 6)])
        assert ratio <= 1.0, f"{arm} arm at {ratio:.3f} of its rating"
        g = np.stack([col[f"{arm}.gripper.rigid.{k}"] for k in "xyz"], axis=1)[keep]
        tk = t[keep]
        speed = np.linalg.norm(np.diff(g[:11], axis=0), axis=1) / np.diff(tk[:11])
        assert speed.max() < 1e-3, f"{arm} gripper {speed.max() * 1e3:.3f} mm/s over the first 10 ms"
    c = s["contact"]
    assert c["feasible"] and c["friction_required_max"] <= 0.5 and c["cop_margin_min_m"] >= 0.010, c


ECOSPY_GET_ARRAY = """
import sys
from ecospy import EcosLib, EcosSimulation, EcosSimulationStructure
EcosLib.set_log_level("debug")
ss = EcosSimulationStructure()
ss.add_model("arm", sys.argv[1])
with EcosSimulation(structure=ss, step_size=1e-3) as sim:
    assert sim.init()
    sim.step(1)
    print("value", sim.get_real("arm::" + sys.argv[2]), flush=True)
    for ident in sys.argv[3:]:
        try:
            sim.get_real("arm::" + ident)
            print("found", ident, flush=True)
        except Exception as e:
            print("not found", ident, e, flush=True)
    sim.terminate()
"""


def test_cosim_system_refuses_fmi3_arrays_ecospy_cannot_read(cli, root, tmp_path):
    """`cosim system --fmi 3` stops before anything runs, naming the arrays and ecospy's limit, and the limit is
    ecospy's own: asked for an FMI 3 array (KubirArm torque_ratio) it calls fmi3GetFloat64 with nValues = 1,
    which the FMU refuses (nValues counts the 5 elements), and it knows no element name. Once an ecospy reads
    the arrays, this test fails and the refusal must give way to the recording."""
    env = dict(os.environ, BIPED_COSIM_PYTHON=sys.executable)
    r = subprocess.run([str(cli), "cosim", "system", "--out", str(tmp_path / "o"), "--master", "ecospy", "--fmi", "3",
                        "--config", str(root / "data" / "walks" / "carry.toml")],
                       capture_output=True, text=True, env=env, timeout=60)
    assert r.returncode == 1, r.stderr
    for w in ["gait.tau[14]", "left.torque_ratio[5]", "right.torque_ratio[5]", "ecospy 0.7.2", "nValues = 1",
              "use --fmi 2"]:
        assert w in r.stderr, (w, r.stderr)
    assert not (tmp_path / "o").exists()
    r = subprocess.run([str(cli), "fmu", "--out", str(tmp_path / "fmus")], capture_output=True, text=True,
                       timeout=300)
    assert r.returncode == 0, r.stderr
    arm = tmp_path / "fmus" / "fmi3" / "KubirArm.fmu"
    with zipfile.ZipFile(arm) as z:
        assert '<Float64 name="torque_ratio"' in z.read("modelDescription.xml").decode()
    r = subprocess.run([sys.executable, "-c", ECOSPY_GET_ARRAY, str(arm), "torque_ratio", "torque_ratio[1]",
                        "torque_ratio[0]"], capture_output=True, text=True, timeout=120)
    log = r.stdout + r.stderr
    assert r.returncode == 0, log
    assert "fmi3GetFloat64: nValues = 1, the 1 value references denote 5 values" in log, log
    assert "not found torque_ratio[1]" in log and "not found torque_ratio[0]" in log, log
