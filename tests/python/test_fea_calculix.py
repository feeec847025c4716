"""The fea solid elements against CalculiX (ccx) on identical meshes: a tet10 bar, a hex20 bar and a hex20 round
tube, clamped at the root (every root node, all three directions, in both codes), tip load spread equally over
the tip nodes. `biped-cosim fea` writes the identical mesh, supports and nodal loads as model.inp; ccx solves it;
the mean tip deflection must agree within 0.5 % (issue 4). Measured differences are printed (pytest -s)."""
import csv
import pathlib
import shutil
import subprocess

import pytest

CASES = {
    "tet10_bar": 'generate = { shape = "bar", element = "tet10", length = 1.0, width = 0.1, height = 0.1, divisions = [10, 2, 2] }',
    "hex20_bar": 'generate = { shape = "bar", element = "hex20", length = 1.0, width = 0.1, height = 0.1, divisions = [20, 2, 2] }',
    "hex20_tube": 'generate = { shape = "tube", element = "hex20", length = 0.8, d = 0.06, t = 0.006, divisions = [16, 12, 1] }',
}

MODEL = """
[mesh]
{gen}
material = "al"

[materials.al]
e = 68.9e9
nu = 0.35
density = 2710.0

[[supports]]
group = "root"
dofs = "all"

[[loads]]
group = "tip"
force = [0.0, -1000.0, 0.0]

[output]
calculix = true
vtu = false
"""


def ccx_mean(dat: pathlib.Path, nset: str, comp: int) -> float:
    """Mean displacement component `comp` (0=x) over the nodes printed for `nset` in a ccx .dat file."""
    vals, on = [], False
    for line in dat.read_text().splitlines():
        if "displacements" in line:
            on = f"set {nset} " in (line + " ")
            continue
        f = line.split()
        if on and len(f) == 4:
            vals.append(float(f[1 + comp]))
    assert vals, f"no displacements of {nset} in {dat}"
    return sum(vals) / len(vals)


def rust_mean(groups_csv: pathlib.Path, group: str, comp: int) -> float:
    with groups_csv.open() as fh:
        for row in csv.DictReader(fh):
            if row["group"] == group:
                return float(row[["mean_ux_m", "mean_uy_m", "mean_uz_m"][comp]])
    raise AssertionError(f"group {group} not in {groups_csv}")


@pytest.mark.skipif(shutil.which("ccx") is None, reason="CalculiX (ccx) not installed: scripts/setup.sh installs it")
@pytest.mark.parametrize("case", sorted(CASES))
def test_tip_deflection_matches_calculix(cli, tmp_path, case):
    model = tmp_path / "model.toml"
    model.write_text(MODEL.format(gen=CASES[case]))
    out = tmp_path / "out"
    subprocess.run([str(cli), "fea", str(model), "--out", str(out)], check=True, capture_output=True, text=True)
    ours = rust_mean(out / "groups.csv", "tip", 1)
    run = subprocess.run(["ccx", "model"], cwd=out, capture_output=True, text=True, timeout=600)
    assert run.returncode == 0 and "ERROR" not in run.stdout, run.stdout[-2000:]
    theirs = ccx_mean(out / "model.dat", "N_TIP", 1)
    rel = abs(ours / theirs - 1.0)
    print(f"{case}: fea {ours:.6e} m, ccx {theirs:.6e} m, relative difference {rel:.2e}")
    assert rel < 5e-3
