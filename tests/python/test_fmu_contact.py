"""BipedGait in FMPy flags a walk the ground cannot stand (Kim & Kim's experiment 1: a foot's centre of pressure
off its toe line, friction needed far above the ground's): `contact_feasible` goes false and the run's first
violation is logged once as logStatusWarning, while every call still returns OK so the master runs on. The
carrying walk of data/walks/carry.toml stays feasible and logs nothing.

Each run is a child process: FMPy keeps a custom logger callback in a process-wide variable (see
test_dask_sweep.py), so runs with their own logger must not share the pytest process."""
import json
import subprocess
import sys
import tomllib

import pytest

from test_fmu_fmpy import fmus  # noqa: F401  (the packaged FMUs)

CHILD = r"""
import json, sys
from fmpy import simulate_fmu
path, stop, starts = sys.argv[1], float(sys.argv[2]), json.loads(sys.argv[3])
messages = []
def logger(*args):
    # FMI 2: (env, instanceName, status, category, message); FMI 3: (env, status, category, message)
    status, category, message = args[-3:]
    text = lambda b: b.decode() if isinstance(b, bytes) else str(b)
    messages.append((int(status), text(category), text(message)))
res = simulate_fmu(path, stop_time=stop, output_interval=1e-3, start_values=starts, logger=logger,
                   output=['contact_feasible', 'contact_L.friction_needed', 'contact_R.friction_needed',
                           'contact_L.normal_force', 'contact_R.normal_force'])
print(json.dumps({
    'warnings': [m for m in messages if m[1] == 'logStatusWarning'],
    'feasible': [bool(x) for x in res['contact_feasible']],
    'friction_max': float(max(res['contact_L.friction_needed'].max(), res['contact_R.friction_needed'].max())),
    'normal_min': float(min(res['contact_L.normal_force'].min(), res['contact_R.normal_force'].min())),
}))
"""

# FMU names of the walking parameters (`biped-cosim` WALK table) and the gait configuration's keys
WALK = {"S_x": "s_x", "S_theta": "s_theta", "H_a": "h_a", "H_b": "h_b", "H_theta": "h_theta", "H_h": "h_h",
        "alpha_d": "alpha_d", "alpha_p": "alpha_p", "g_theta": "g_theta", "S_h": "s_h", "T_d": "t_d",
        "T_s": "t_s", "T_p": "t_p"}


def run(path, stop, starts):
    r = subprocess.run([sys.executable, "-c", CHILD, str(path), str(stop), json.dumps(starts)],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout.strip().splitlines()[-1])


@pytest.mark.parametrize("version", ["fmi2", "fmi3"])
def test_paper_walk_is_flagged_once_and_runs_on(fmus, version):  # noqa: F811
    out = run(fmus[(version, "BipedGait")], 3.4, {})
    assert not all(out["feasible"]), "experiment 1 asks more friction than mu = 0.6 somewhere"
    warns = [w for w in out["warnings"] if "contact infeasible" in w[2]]
    assert len(warns) == 1, out["warnings"]
    assert "ground mu = 0.6" in warns[0][2] and "t = " in warns[0][2], warns[0]
    assert out["friction_max"] > 0.6


@pytest.mark.parametrize("version", ["fmi2", "fmi3"])
def test_carry_walk_is_feasible_and_silent(fmus, root, version):  # noqa: F811
    cfg = tomllib.loads((root / "data" / "walks" / "carry.toml").read_text())
    starts = {fmu: cfg["walk"][key] for fmu, key in WALK.items()}
    starts.update({"n_steps": len(cfg["mode"]["steps"]), "T_stand": cfg["mode"]["stand"]})
    stop = 2 * cfg["mode"]["stand"] + len(cfg["mode"]["steps"]) * (cfg["walk"]["t_d"] + cfg["walk"]["t_s"]
                                                                      + cfg["walk"]["t_p"])
    out = run(fmus[(version, "BipedGait")], stop, starts)
    assert all(out["feasible"]), "carry.toml: contact feasible at every communication point"
    assert out["warnings"] == [], out["warnings"]
    assert out["friction_max"] <= 0.5 and out["normal_min"] >= 0.0, out
