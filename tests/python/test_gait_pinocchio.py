"""Joint torques of the Kim & Kim gait against Pinocchio's floating-base RNEA on the exported URDF.

For every 25th sample of experiment 3 (turning) and 2 (slope), Pinocchio gets the hip (root) pose, velocity and
acceleration, the 14 joint angles, rates and accelerations and the two foot wrenches as external forces, all
read from gait.csv; its floating-base generalised forces must be zero on the base (the feet carry the motion)
and equal our joint torques on the joints.
"""
import csv
import json
import subprocess

import numpy as np
import pinocchio as pin
import pytest

JOINTS = [f"L{i}" for i in range(1, 7)] + [f"R{i}" for i in range(1, 7)] + ["T1", "T2"]


def col(row, name):
    for k, v in row.items():
        if k.split(" [")[0] == name:
            return float(v)
    raise KeyError(name)


@pytest.mark.parametrize("experiment", [2, 3])
def test_torques_equal_pinocchio_floating_base_rnea(cli, tmp_path, experiment):
    urdf = subprocess.run([str(cli), "urdf", "biped"], check=True, capture_output=True, text=True).stdout
    (tmp_path / "biped.urdf").write_text(urdf)
    out = tmp_path / "gait"
    subprocess.run([str(cli), "gait", "--experiment", str(experiment), "--out", str(out)], check=True, capture_output=True)
    gravity = json.loads((out / "summary.json").read_text())["gravity"]
    model = pin.buildModelFromUrdf(str(tmp_path / "biped.urdf"), pin.JointModelFreeFlyer())
    model.gravity.linear = np.array(gravity)
    data = model.createData()
    rows = list(csv.DictReader(open(out / "gait.csv")))
    worst_tau, worst_base, peak = 0.0, 0.0, 0.0
    for row in rows[::25]:
        rpy = [col(row, "hip_roll"), col(row, "hip_pitch"), col(row, "hip_yaw")]
        r = pin.rpy.rpyToMatrix(*rpy)
        p = np.array([col(row, f"hip_{c}") for c in "xyz"])
        vw = np.array([col(row, f"hip_v{c}") for c in "xyz"])
        ww = np.array([col(row, f"hip_w{c}") for c in "xyz"])
        aw = np.array([col(row, f"hip_a{c}") for c in "xyz"])
        dww = np.array([col(row, f"hip_dw{c}") for c in "xyz"])
        q = np.zeros(model.nq)
        v = np.zeros(model.nv)
        a = np.zeros(model.nv)
        q[:3] = p
        q[3:7] = pin.Quaternion(r).coeffs()
        vl, wl = r.T @ vw, r.T @ ww
        v[:3], v[3:6] = vl, wl
        # Pinocchio's free-flyer acceleration is the spatial one in the local frame
        a[:3] = r.T @ aw - np.cross(wl, vl)
        a[3:6] = r.T @ dww
        for j in JOINTS:
            jid = model.getJointId(j)
            q[model.joints[jid].idx_q] = col(row, f"q_{j}")
            v[model.joints[jid].idx_v] = col(row, f"qd_{j}")
            a[model.joints[jid].idx_v] = col(row, f"qdd_{j}")
        pin.forwardKinematics(model, data, q)
        fext = [pin.Force.Zero() for _ in range(model.njoints)]
        for side, joint in (("left", "L1"), ("right", "R1")):
            f = np.array([col(row, f"{side}_f{c}") for c in "xyz"])
            m_foot = np.array([col(row, f"{side}_m{c}") for c in "xyz"])
            jid = model.getJointId(joint)
            foot = data.oMi[jid]
            origin = np.array([col(row, f"{side}_foot_{c}") for c in "xyz"])
            world = pin.Force(f, m_foot + np.cross(origin, f))  # moment about the world origin
            fext[jid] = foot.actInv(world)
        tau = pin.rnea(model, data, q, v, a, fext)
        worst_base = max(worst_base, np.abs(tau[:6]).max())
        for j in JOINTS:
            jid = model.getJointId(j)
            ours = col(row, f"tau_{j}")
            peak = max(peak, abs(ours))
            worst_tau = max(worst_tau, abs(tau[model.joints[jid].idx_v] - ours))
    print(f"experiment {experiment}: max |tau| {peak:.1f} N m, Pinocchio difference {worst_tau:.2e}, base residual {worst_base:.2e}")
    assert worst_tau < 1e-6 * peak
    assert worst_base < 1e-6 * peak
