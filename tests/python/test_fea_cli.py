"""`biped-cosim deflection` and `biped-cosim fea` from the outside: the KUBIR-2 table and figures, and bad input
that must fail with a clear message and leave no output directory behind."""
import csv
import pathlib
import subprocess

COLUMNS = ["payload_kg", "fem_mm", "servo_mm", "fem_plus_servo_mm", "table5_3_mm", "table5_4_mm", "table5_5_mm"]


def test_deflection_study_outputs(cli, tmp_path):
    out = tmp_path / "defl"
    r = subprocess.run([str(cli), "deflection", "--out", str(out)], capture_output=True, text=True, check=True)
    assert "link_wall" in r.stdout
    with (out / "deflection.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    assert [int(r["payload_kg"]) for r in rows] == list(range(1, 11))
    assert all(c in rows[0] for c in COLUMNS)
    for r in rows:
        fem, t53 = float(r["fem_mm"]), float(r["table5_3_mm"])
        assert abs(fem / t53 - 1) < 0.02, r
        assert abs(float(r["fem_plus_servo_mm"]) - fem - float(r["servo_mm"])) < 1e-3
    rms = (sum((float(r["fem_plus_servo_mm"]) - float(r["table5_4_mm"])) ** 2 for r in rows) / 10) ** 0.5
    print(f"RMS fem+servo vs Table 5.4: {rms:.4f} mm")
    assert rms < 0.63
    svg = (out / "fig5_3.svg").read_text()
    assert svg.startswith("<svg")
    for label in ["FEM (this model)", "FEM, Table 5.3", "measured, Table 5.4", "FEM + servo"]:
        assert label in svg, label
    assert (out / "fig5_3.png").read_bytes().startswith(b"\x89PNG\r\n\x1a\n")
    vtu = (out / "kubir2_10kg.vtu").read_text()
    assert "UnstructuredGrid" in vtu and 'Name="displacement"' in vtu


def _fails(cli, tmp_path, text, *needles):
    model = tmp_path / "m.toml"
    model.write_text(text)
    out = tmp_path / "out"
    r = subprocess.run([str(cli), "fea", str(model), "--out", str(out)], capture_output=True, text=True)
    assert r.returncode != 0
    for n in needles:
        assert n in r.stderr, r.stderr
    assert not out.exists(), "no partial output on failure"
    assert not any(p.name.startswith(".out.tmp") for p in tmp_path.iterdir())


# Materials, supports and loads of a generated bar, shared with fea/tests/bad_input.rs.
BASE = (pathlib.Path(__file__).resolve().parents[2] / "fea" / "tests" / "data" / "bar_base.toml").read_text()
GEN = '[mesh]\ngenerate = { shape = "bar", element = "hex20", length = 1.0, width = 0.1, height = 0.1, divisions = [2, 1, 1] }\nmaterial = "al"\n'


def test_bad_input_fails_cleanly(cli, tmp_path):
    _fails(cli, tmp_path, '[mesh]\nfile = "missing.msh"\nmaterial = "al"\n' + BASE, "missing.msh")
    _fails(cli, tmp_path, GEN + BASE.replace('group = "tip"', 'group = "tipp"'), "unknown node group `tipp`")
    _fails(cli, tmp_path, GEN + BASE.replace("e = 68.9e9", "e = -1.0"), "elastic modulus must be positive")
    _fails(cli, tmp_path, GEN + BASE.replace('dofs = "all"', 'dofs = ["ux"]'), "under-constrained", "translation y")
    _fails(cli, tmp_path, "[mesh\n", "cannot parse model")


def test_fea_run_writes_tables(cli, tmp_path):
    model = tmp_path / "m.toml"
    model.write_text(GEN + BASE)
    out = tmp_path / "res"
    subprocess.run([str(cli), "fea", str(model), "--out", str(out)], check=True, capture_output=True)
    for f in ["displacements.csv", "reactions.csv", "groups.csv", "model.vtu", "summary.txt"]:
        assert (out / f).exists(), f
    with (out / "reactions.csv").open() as fh:
        fy = sum(float(r["fy_n"]) for r in csv.DictReader(fh))
    assert abs(fy - 10.0) < 1e-6
