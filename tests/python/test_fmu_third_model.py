"""The example model Oscillator (src/cosim/oscillator.rs: one file plus one registry line) packaged as FMI 2 and
FMI 3 FMUs by `biped-cosim fmu --model Oscillator`, validated by FMPy and simulated by FMPy against the closed-form
solution of m x'' + c x' + k x = F computed here, independently of the Rust code. The default `biped-cosim fmu`
still packages the shipped models only."""
import subprocess

import numpy as np
import pytest
import fmpy
from fmpy.validation import validate_fmu

VERSIONS = ["fmi2", "fmi3"]


@pytest.fixture(scope="session")
def oscillator(cli, tmp_path_factory):
    out = tmp_path_factory.mktemp("oscillator")
    subprocess.run([str(cli), "fmu", "--out", str(out), "--model", "Oscillator"],
                   check=True, capture_output=True, text=True)
    assert sorted(p.relative_to(out).as_posix() for p in out.rglob("*.fmu")) == \
        ["fmi2/Oscillator.fmu", "fmi3/Oscillator.fmu"]
    return {v: out / v / "Oscillator.fmu" for v in VERSIONS}


def exact(t, m, c, k, x0, v0, f):
    """x(t), v(t) of m x'' + c x' + k x = f (constant) from x0, v0 at t = 0: the roots of m s^2 + c s + k
    (complex when under-damped; the critically damped case is not used here)."""
    disc = np.sqrt(complex(c * c - 4.0 * m * k))
    s1, s2 = (-c + disc) / (2.0 * m), (-c - disc) / (2.0 * m)
    y0 = x0 - f / k
    b = (v0 - s1 * y0) / (s2 - s1)
    a = y0 - b
    x = f / k + a * np.exp(s1 * t) + b * np.exp(s2 * t)
    v = a * s1 * np.exp(s1 * t) + b * s2 * np.exp(s2 * t)
    return x.real, v.real


@pytest.mark.parametrize("version", VERSIONS)
def test_fmpy_validates_the_oscillator(oscillator, version):
    assert validate_fmu(str(oscillator[version])) == []
    md = fmpy.read_model_description(str(oscillator[version]))
    names = {v.name: v for v in md.modelVariables}
    assert names["stiffness"].unit == "N/m" and names["damping"].unit == "N.s/m"
    assert names["a"].causality == "output" and names["force"].causality == "input"


CASES = {
    # under-damped, zeta = 0.1, omega = 10 rad/s (the start values)
    "default": {},
    # under-damped with a constant force and an initial velocity
    "forced": {"force": 30.0, "v0": -0.5, "x0": 0.0},
    # over-damped: zeta = 2
    "overdamped": {"damping": 40.0, "x0": 0.2, "v0": 1.0},
    # stiff and light: omega = 1000 rad/s, sub-steps below 1e-4 s
    "stiff": {"mass": 0.01, "stiffness": 1e4, "damping": 0.5},
}


@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("case", CASES)
def test_simulated_motion_equals_the_closed_form_solution(oscillator, version, case):
    p = {"mass": 1.0, "damping": 2.0, "stiffness": 100.0, "x0": 0.1, "v0": 0.0, "force": 0.0}
    p.update(CASES[case])
    res = fmpy.simulate_fmu(str(oscillator[version]), stop_time=2.0, output_interval=1e-3,
                            start_values=CASES[case], output=["x", "v", "a"])
    t = res["time"]
    assert len(t) == 2001 and abs(t[-1] - 2.0) < 1e-12
    x, v = exact(t, p["mass"], p["damping"], p["stiffness"], p["x0"], p["v0"], p["force"])
    scale = max(np.max(np.abs(x)), 1e-3)
    # RK4 with sub-steps of at most 1e-4 s and 1e-3 / r, r = c/m + sqrt(k/m): global error of order
    # (r dt)^4 r t / 120 < 1e-10 of the amplitude here (r t <= 2100); 1e-8 leaves room for the rounding of 2e6
    # sub-steps, and a wrong sign, step count or hold of the input is off by orders of magnitude more.
    assert np.max(np.abs(res["x"] - x)) < 1e-8 * scale, np.max(np.abs(res["x"] - x))
    vscale = max(np.max(np.abs(v)), 1e-3)
    assert np.max(np.abs(res["v"] - v)) < 1e-8 * vscale
    # the acceleration output is the equation of motion itself
    a = (p["force"] - p["damping"] * res["v"] - p["stiffness"] * res["x"]) / p["mass"]
    assert np.allclose(res["a"], a, rtol=0, atol=1e-9 * max(np.max(np.abs(a)), 1.0))


def test_the_default_packaging_leaves_the_example_out(cli, tmp_path):
    subprocess.run([str(cli), "fmu", "--out", str(tmp_path)], check=True, capture_output=True, text=True)
    assert sorted(p.relative_to(tmp_path).as_posix() for p in tmp_path.rglob("*.fmu")) == [
        "fmi2/BipedGait.fmu", "fmi2/KubirArm.fmu", "fmi3/BipedGait.fmu", "fmi3/KubirArm.fmu"]
