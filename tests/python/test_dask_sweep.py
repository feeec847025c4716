"""The Dask design-sweep example (examples/dask_sweep/sweep.py): a tiny sweep on a LocalCluster of 2 worker
processes gives the same rows as FMPy runs of the same cases done serially in this process; the trunk
parameters written into the extracted BipedGait.toml take effect; the script writes its CSV and rejects bad
input."""
import csv
import json
import pathlib
import subprocess
import sys
import tomllib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "dask_sweep"
sys.path.insert(0, str(EXAMPLE))
import sweep  # noqa: E402

TABLE = ROOT / "data" / "biped.toml"


@pytest.fixture(scope="module")
def fmus(cli, tmp_path_factory):
    out = tmp_path_factory.mktemp("fmus")
    subprocess.run([str(cli), "fmu", "--out", str(out)], check=True, capture_output=True)
    d = out / "fmi2"
    return (d / "BipedGait.fmu").read_bytes(), (d / "KubirArm.fmu").read_bytes(), d


def test_edit_trunk_sets_the_values_and_keeps_the_comments(tmp_path):
    p = tmp_path / "BipedGait.toml"
    p.write_text(TABLE.read_text())
    sweep.edit_trunk(p, 36.5, 0.38)
    text = p.read_text()
    data = tomllib.loads(text)
    assert data["trunk"]["mass"] == 36.5 and data["trunk"]["com_distance"] == 0.38
    # Everything else as it was, comments included.
    before = tomllib.loads(TABLE.read_text())
    before["trunk"].update(mass=36.5, com_distance=0.38)
    assert data == before
    assert "# Table 3, TRUNK" in text
    with pytest.raises(ValueError, match=r"mass = -1.0: must be a finite number > 0"):
        sweep.edit_trunk(p, -1.0, 0.4)
    (tmp_path / "old.toml").write_text("[mass]\ntrunk = 30.8\n")
    with pytest.raises(ValueError, match=r"no \[trunk\] table"):
        sweep.edit_trunk(tmp_path / "old.toml", 30.0, 0.4)


def test_local_cluster_rows_equal_serial_fmpy_runs(fmus):
    from distributed import Client, LocalCluster

    biped, arm, _ = fmus
    # Same payload and step length, other trunk: the edit of resources/BipedGait.toml must show in the results.
    cases = [sweep.Case(0, 4.0, 0.3, 30.8, 0.45), sweep.Case(1, 4.0, 0.3, 36.0, 0.40)]
    opts = sweep.Options()
    seen = []
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        assert len(client.scheduler_info()["workers"]) == 2
        rows = sweep.run_sweep(client, cases, biped, arm, opts, progress=lambda d, n, r: seen.append((d, n)))
    assert sorted(seen) == [(1, 2), (2, 2)]
    # The serial runs go to a child process: FMPy's native logger proxy keeps the last custom logger callback in a
    # process-wide variable, so after run_case (which passes its own logger) has returned, any later FMU in this
    # process that logs through FMPy's default callbacks would call the freed callback and crash the process.
    code = ("import json, sys; sys.path.insert(0, sys.argv[1]); import sweep; d = sys.argv[2]; "
            "b = open(d + '/BipedGait.fmu', 'rb').read(); a = open(d + '/KubirArm.fmu', 'rb').read(); "
            "print(json.dumps([sweep.run_case(sweep.Case(*c), b, a, sweep.Options()) for c in json.loads(sys.argv[3])]))")
    spec = json.dumps([[c.case, c.payload_kg, c.step_length_m, c.trunk_mass_kg, c.trunk_com_distance_m] for c in cases])
    r = subprocess.run([sys.executable, "-c", code, str(EXAMPLE), str(fmus[2]), spec], capture_output=True, text=True,
                       timeout=900)
    assert r.returncode == 0, r.stderr
    serial = json.loads(r.stdout.strip().splitlines()[-1])
    for r, s in zip(rows, serial):
        assert r["status"] == "ok", r
        for k in sweep.CASE_COLUMNS + sweep.RESULT_COLUMNS:
            assert r[k] == s[k], (k, r, s)
        assert r["peak_leg_torque_Nm"] > 0 and 0 < r["peak_arm_torque_ratio"] < 10
    assert rows[0]["peak_leg_torque_Nm"] != rows[1]["peak_leg_torque_Nm"]


def test_script_writes_the_csv_and_rejects_bad_input(fmus, tmp_path):
    _, _, d = fmus
    out = tmp_path / "sweep.csv"
    run = lambda *a: subprocess.run([sys.executable, str(EXAMPLE / "sweep.py"), *a], capture_output=True,
                                    text=True, timeout=600)
    case = ("--fmus", str(d), "--payload", "2", "--step-length", "0.3", "--n-steps", "1")
    # Its own LocalCluster ...
    r = run(*case, "--workers", "1", "--out", str(out))
    assert r.returncode == 0, r.stderr
    assert "on 1 workers (LocalCluster)" in r.stderr and "[1/1] case 0" in r.stderr
    rows = list(csv.DictReader(open(out)))
    assert list(rows[0]) == sweep.COLUMNS and len(rows) == 1 and rows[0]["status"] == "ok"
    plot = out.with_suffix(".svg").read_text()
    assert plot.startswith("<svg") and "min ZMP margin (mm)" in plot and "<polyline" in plot
    # ... and a running cluster, reached by its scheduler's address (here on the loopback interface), that has
    # neither the FMUs nor sweep.py: both are shipped by the client.
    from distributed import LocalCluster

    out2 = tmp_path / "sweep2.csv"
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=None,
                      host="127.0.0.1") as cluster:
        r = run(*case, "--scheduler", cluster.scheduler_address, "--out", str(out2))
    assert r.returncode == 0, r.stderr
    assert cluster.scheduler_address in r.stderr
    rows2 = list(csv.DictReader(open(out2)))
    assert [{k: v for k, v in x.items() if k != "wall_time_s"} for x in rows2] == \
        [{k: v for k, v in x.items() if k != "wall_time_s"} for x in rows]
    r = run("--fmus", str(tmp_path / "nowhere"), "--out", str(tmp_path / "x.csv"))
    assert r.returncode == 2 and "BipedGait.fmu not found" in r.stderr
    r = run("--fmus", str(d), "--payload", "1,abc", "--out", str(tmp_path / "x.csv"))
    assert r.returncode == 2 and "'1,abc' is not a comma-separated list" in r.stderr
    assert not (tmp_path / "x.csv").exists()
