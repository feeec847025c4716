"""KUBIR-2 arm (Lim, "Two Arms Design and Dynamic Analysis of Biped Walking Robot", 2007): the Rust model against Pinocchio on the exported URDF.

`biped-cosim urdf arm` prints the URDF; `biped-cosim arm dynamics` evaluates 100 random states inside the joint
ranges; Pinocchio (RNEA, CRBA, generalized gravity) on the URDF must agree to 1e-9 (N m, kg m^2).
The binary is `target/release/biped-cosim` (conftest) unless BIPED_COSIM_BIN names another.
"""
import csv
import os
import pathlib
import subprocess
import tomllib

import numpy as np
import pytest

pin = pytest.importorskip("pinocchio")

TOL = 1e-9


@pytest.fixture(scope="module")
def binary(request, root):
    env = os.environ.get("BIPED_COSIM_BIN")
    if env:
        return pathlib.Path(env)
    return request.getfixturevalue("cli")


def _arm_data(root):
    with open(root / "data" / "kubir2.toml", "rb") as f:
        return tomllib.load(f)


def test_pinocchio_agrees_on_100_random_states(binary, root, tmp_path):
    data = _arm_data(root)
    urdf = subprocess.run([str(binary), "urdf", "arm"], capture_output=True, text=True, check=True).stdout
    (tmp_path / "arm.urdf").write_text(urdf)
    model = pin.buildModelFromXML(urdf)
    assert model.nq == 5 and model.nv == 5
    assert [model.names[i] for i in range(1, 6)] == ["q1", "q2", "q3", "q4", "q5"]
    model.gravity.linear = np.array([0.0, 0.0, -data["gravity"]])
    pdata = model.createData()

    rng = np.random.default_rng(20070201)
    lo = np.radians([l["q_range_deg"][0] for l in data["link"]])
    hi = np.radians([l["q_range_deg"][1] for l in data["link"]])
    n = 100
    q = rng.uniform(lo, hi, size=(n, 5))
    qd = rng.uniform(-2.0, 2.0, size=(n, 5))
    qdd = rng.uniform(-5.0, 5.0, size=(n, 5))
    states = tmp_path / "states.csv"
    with open(states, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow([f"q{i}" for i in range(1, 6)] + [f"qd{i}" for i in range(1, 6)] + [f"qdd{i}" for i in range(1, 6)])
        for k in range(n):
            w.writerow([repr(float(x)) for x in np.concatenate([q[k], qd[k], qdd[k]])])
    out = tmp_path / "out.csv"
    subprocess.run([str(binary), "arm", "dynamics", "--states", str(states), "--out", str(out)], check=True)
    with open(out) as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == n

    worst = {"tau": 0.0, "M": 0.0, "g": 0.0}
    for k, r in enumerate(rows):
        tau = np.array([float(r[f"tau{i}"]) for i in range(1, 6)])
        mm = np.array([[float(r[f"m{i}{j}"]) for j in range(1, 6)] for i in range(1, 6)])
        g = np.array([float(r[f"g{i}"]) for i in range(1, 6)])
        tau_p = pin.rnea(model, pdata, q[k], qd[k], qdd[k])
        m_p = pin.crba(model, pdata, q[k])
        m_p = np.triu(m_p) + np.triu(m_p, 1).T
        g_p = pin.computeGeneralizedGravity(model, pdata, q[k])
        worst["tau"] = max(worst["tau"], np.abs(tau - tau_p).max())
        worst["M"] = max(worst["M"], np.abs(mm - m_p).max())
        worst["g"] = max(worst["g"], np.abs(g - g_p).max())
        # the gripper_centre frame is the model's gripper centre (frame 5 origin) -- FK check
    print(f"Pinocchio vs biped-cosim, 100 states: max |dtau| {worst['tau']:.3e} N m, "
          f"max |dM| {worst['M']:.3e} kg m^2, max |dg| {worst['g']:.3e} N m")
    for key, v in worst.items():
        assert v < TOL, f"{key}: {v}"


def test_gripper_frame_reaches_the_arm_length(binary, root):
    urdf = subprocess.run([str(binary), "urdf", "arm"], capture_output=True, text=True, check=True).stdout
    model = pin.buildModelFromXML(urdf)
    pdata = model.createData()
    q = np.radians(_arm_data(root)["servo"]["test_posture_deg"])
    pin.framesForwardKinematics(model, pdata, q)
    p = pdata.oMf[model.getFrameId("gripper_centre")].translation
    assert np.allclose(p, [0.76, 0.0, 0.0], atol=1e-12), p


def test_dynamics_cli_rejects_bad_states_files(binary, tmp_path):
    """Wrong column names, wrong counts, NaN and unreachable angles end with a clear message and exit code 1."""
    good = [f"q{i}" for i in range(1, 6)] + [f"qd{i}" for i in range(1, 6)] + [f"qdd{i}" for i in range(1, 6)]
    row = ["0", "0", "0", "1.5707963", "0"] + ["0"] * 10
    cases = {
        "names": (",".join(good).replace("qd2", "qdot2"), ",".join(row), "missing column `qd2`"),
        "count": (",".join(good[:-1]), ",".join(row[:-1]), "14 columns, expected 15"),
        "fields": (",".join(good), ",".join(row + ["0"]), "16 fields, header has 15"),
        "nan": (",".join(good), ",".join(["NaN"] + row[1:]), "non-finite input"),
        "range": (",".join(good), ",".join(["0", "1.4"] + row[2:]), "outside range [-60.000, 60.000] deg"),
    }
    for name, (head, line, msg) in cases.items():
        p = tmp_path / f"{name}.csv"
        p.write_text(head + "\n" + line + "\n")
        r = subprocess.run([str(binary), "arm", "dynamics", "--states", str(p), "--out", str(tmp_path / "o.csv")],
                           capture_output=True, text=True)
        assert r.returncode == 1, (name, r.stderr)
        assert msg in r.stderr, (name, r.stderr)
    assert not (tmp_path / "o.csv").exists()
