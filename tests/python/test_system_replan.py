"""Kim & Kim's experiments 1 (flat) and 3 (turning) of Table 4, carrying 10 kg in two KubirArm arms (Lim 2007),
re-planned against the arms (`cosim system --replan 12`: whole-system runs in the CLI's own process, coupled as
the master couples them, then one run of the re-planned SSP in the master).

Targets: the actual ZMP within 10 mm of plan and inside the support polygon at every judged communication point
(from the first step on), in ecos (FMI 2 and 3) and libcosim (FMI 2); the master's error equals the in-process
run's it was shipped from. The paper's walks still ask for more than the ground can give (a foot's centre of
pressure outside its sole, under the paper's distribution (4.2)); that must be flagged, not hidden.
"""
import json
import os
import subprocess
import sys

import numpy as np
import pytest


def load(path):
    with open(path) as f:
        names = [h.split(" [")[0] for h in f.readline().strip().split(",")]
    return names, np.genfromtxt(path, delimiter=",", skip_header=1)


@pytest.mark.parametrize("experiment", [1, 3])
# FMI 3 is refused up front: ecospy 0.7.2 cannot read the FMI 3 arrays the summary records (tested in
# test_system_carry.py).
@pytest.mark.parametrize("master,fmi", [("ecospy", "2"), ("libcosim", "2")])
def test_replanned_experiment_follows_its_plan_in_existing_masters(cli, tmp_path, master, fmi, experiment):
    out = tmp_path / "system"
    env = dict(os.environ, BIPED_COSIM_PYTHON=sys.executable)
    r = subprocess.run([str(cli), "cosim", "system", "--out", str(out), "--master", master, "--fmi", fmi,
                        "--experiment", str(experiment), "--replan", "12"],
                       capture_output=True, text=True, env=env, timeout=1200)
    assert r.returncode == 0, r.stderr
    s = json.loads((out / "summary.json").read_text())
    names, y = load(out / "outputs_payload.csv")
    col = {n: y[:, k] for k, n in enumerate(names)}
    keep = np.arange(len(col["time"])) >= 1  # the first row precedes the first transfer (see summary.json)
    err = np.hypot(col["gait.zmp.actual.x"] - col["gait.zmp.planned.x"],
                   col["gait.zmp.actual.y"] - col["gait.zmp.planned.y"])[keep]
    what = f"experiment {experiment} in {master} FMI {fmi}"
    assert err.max() <= 0.010, f"{what}: actual ZMP {err.max() * 1e3:.2f} mm from plan"
    margin = col["gait.zmp.margin"][keep]
    assert margin.min() > 0.0, f"{what}: ZMP {-margin.min() * 1e3:.1f} mm outside the support polygon"
    assert np.isclose(margin.min(), s["zmp_margin_min_m"]["payload"])
    rp = s["replan"][0]
    assert rp["scheme"] == ("jacobi" if master == "libcosim" else "sequential")
    runs = rp["zmp_error_max_m"]
    assert runs[0] > 0.1 and min(runs) <= 0.010, runs
    assert np.isclose(rp["master_zmp_error_max_m"], err.max(), rtol=0, atol=1e-12)
    # the in-process run it was shipped from predicts the master's run
    assert abs(rp["master_zmp_error_max_m"] - min(runs)) <= 1e-6, (rp["master_zmp_error_max_m"], min(runs))
    assert not any("ZMP" in f for f in s["flags"]), s["flags"]
    assert not s["contact"]["feasible"] and any("contact infeasible" in f for f in s["flags"]), s["flags"]
    assert "contact infeasible" in r.stderr
